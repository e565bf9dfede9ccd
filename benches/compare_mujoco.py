#!/usr/bin/env python3
"""Side by side (a benchmark, not a test): the zmp simulator against MuJoCo on the same leg.

    pip install ./crates/zmp-py mujoco
    python benches/compare_mujoco.py [--model models/leg.urdf] [--seconds 4] [--repeats 7]

The MuJoCo leg is built from the values zmp-sim loads (`zmp.load_model`: masses, COMs,
inertias, joint origins, limits, joint damping and Coulomb friction, the corner sensors) and
its default configuration (`zmp.sim_defaults`: ground friction, corner ball radius, gravity,
the control period `dt` and `substeps`), so no value is typed twice: a free foot on four
corner spheres on a plane, the chain on hinges about +y, `implicitfast`, a physics step of
`dt / substeps` (0.25 ms), stepped by `mujoco.rollout` only (physics and nothing else): each
joint has a position actuator with the knee servo's gains of the zmp run (`SERVO`), the
knee's control is the same sine (`KNEE`) and the ankle's is 0 (without it the leg, an
inverted pendulum on the ankle, topples within seconds). zmp runs momentum-zero's leg (the
knee servo on that sine, the momentum controller on the FSR and encoder models, 1 ms control
ticks with 4 solver substeps each, ground truth and the online summary) through
`zmp.run_scenario` with one sample column kept (no log written): the simulator, not I/O.
zmp thus does more per step than MuJoCo does (sensors, the controller, the summary).

Runs alternate A B A B (zmp, MuJoCo, zmp, ...) so that the load of the machine hits both
alike; prints the median control steps per second of each, by CPU time
(`time.process_time`) and by wall clock, the spread (the slowest and fastest run, k steps/s)
and the ratio zmp / MuJoCo (> 1: zmp is faster) of the medians, with the range of the ratios
of the runs paired in alternation.
"""

from __future__ import annotations

import argparse
import os
import statistics
import time
from pathlib import Path

import zmp

ROOT = Path(__file__).resolve().parents[1]
#: The knee servo of the zmp run (momentum-zero's), also the gains of MuJoCo's actuators:
#: kp in N m/rad, kd in N m s/rad.
SERVO = {"kp": 8.0, "kd": 0.3}
#: The knee's reference, rad: amplitude × sin(2 pi frequency t), frequency in Hz.
KNEE = {"kind": "sine", "amplitude": 0.3, "frequency": 0.5}


def num(v: float) -> str:
    """A float as MJCF text that reads back to the same float."""
    return repr(float(v))


def nums(vs) -> str:
    return " ".join(num(v) for v in vs)


def mjcf(model: dict, sim: dict) -> str:
    """The MJCF of the leg of `model` (`zmp.load_model`) in the world of `sim`
    (`zmp.sim_defaults`), a position actuator with `SERVO`'s gains on each joint. Plain text:
    imports without MuJoCo (the tests check it)."""
    h = model["ankle_height"]
    r, mu = sim["ground"]["corner_radius"], sim["ground"]["friction"]
    timestep = sim["dt"] / sim["substeps"]

    def inertial(body: dict) -> str:
        i = body["inertia"]
        full = [i[0][0], i[1][1], i[2][2], i[0][1], i[0][2], i[1][2]]
        return (
            f'<inertial pos="{nums(body["com"])}" mass="{num(body["mass"])}" '
            f'fullinertia="{nums(full)}"/>'
        )

    foot = model["bodies"][0]
    corners = "\n".join(
        f'      <geom name="corner_{k}" type="sphere" size="{num(r)}" '
        f'pos="{nums([x, y, -h + r])}" friction="{num(mu)} 0.005 0.0001"/>'
        for k, (x, y) in enumerate(model["corners"])
    )
    # The chain, innermost first: each body on its hinge about +y at the joint's origin.
    chain = ""
    for body, joint in reversed(list(zip(model["bodies"][1:], model["joints"]))):
        limits = joint["limits"]
        limit = f'range="{nums(limits)}" limited="true"' if limits else 'limited="false"'
        chain = (
            f'<body name="{body["name"]}" pos="{nums(joint["origin"])}">'
            f"{inertial(body)}"
            f'<joint name="{joint["name"]}" type="hinge" axis="0 1 0" {limit} '
            f'damping="{num(joint["damping"])}" frictionloss="{num(joint["friction"])}"/>'
            f"{chain}</body>"
        )
    actuators = "\n".join(
        f'    <position name="{j["name"]}" joint="{j["name"]}" kp="{num(SERVO["kp"])}" '
        f'kv="{num(SERVO["kd"])}"/>'
        for j in model["joints"]
    )
    return f"""<mujoco model="{model['name']}">
  <compiler angle="radian" inertiafromgeom="false"/>
  <option timestep="{num(timestep)}" gravity="{nums([0.0, 0.0, -sim['gravity']])}"
          integrator="implicitfast"/>
  <worldbody>
    <geom name="ground" type="plane" size="5 5 0.1" friction="{num(mu)} 0.005 0.0001"/>
    <body name="{foot['name']}" pos="{nums([0.0, 0.0, h])}">
      <freejoint/>
      {inertial(foot)}
{corners}
      {chain}
    </body>
  </worldbody>
  <actuator>
{actuators}
  </actuator>
</mujoco>
"""


def zmp_scenario(model_path: Path, seconds: float) -> dict:
    """momentum-zero's leg on `model_path` for `seconds` (s)."""
    return {
        "scenario": {"name": "compare-mujoco"},
        "sim": {
            "model": str(model_path),
            "duration": seconds,
            "seed": 1,
            "controller": {"gain": 10.0},
            "joints": {"knee": {"servo": {**SERVO, "reference": KNEE}}},
        },
    }


def timed(f) -> tuple[float, float]:
    """(CPU s, wall s) of `f()`."""
    c0, w0 = time.process_time(), time.perf_counter()
    f()
    return time.process_time() - c0, time.perf_counter() - w0


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--model", type=Path, default=ROOT / "models" / "leg.urdf")
    ap.add_argument("--seconds", type=float, default=4.0, help="simulated time per run, s")
    ap.add_argument("--repeats", type=int, default=7, help="runs of each, alternated")
    args = ap.parse_args()

    import mujoco
    import numpy as np
    from mujoco import rollout

    model, sim = zmp.load_model(args.model), zmp.sim_defaults()
    ticks = round(args.seconds / sim["dt"])
    substeps = sim["substeps"]

    scenario = zmp_scenario(args.model.resolve(), args.seconds)
    first = zmp.run_scenario(scenario, columns=["sim.time"])
    if first["fall_time"] is not None or len(first["samples"]["sim.time"]) != ticks:
        raise SystemExit(f"the zmp run did not stand for {ticks} ticks: {first['fall_time']}")

    m = mujoco.MjModel.from_xml_string(mjcf(model, sim))
    d = mujoco.MjData(m)
    spec = mujoco.mjtState.mjSTATE_FULLPHYSICS
    state0 = np.empty(mujoco.mj_stateSize(m, spec))
    mujoco.mj_getState(m, d, state0, spec)
    nstep = ticks * substeps
    # The controls of each physics step: the knee's sine, the ankle held at 0.
    t = np.arange(nstep) * m.opt.timestep
    control = np.zeros((1, nstep, m.nu))
    knee = [j["name"] for j in model["joints"]].index("knee")
    control[0, :, knee] = KNEE["amplitude"] * np.sin(2 * np.pi * KNEE["frequency"] * t)
    out = rollout.rollout(m, d, state0, control, nstep=nstep)[0]  # warm-up; buffer reused
    foot_z = out[0, -1, 1 + 2]  # FULLPHYSICS: time, then qpos (the foot's x, y, z first)
    if abs(foot_z - model["ankle_height"]) > 0.005:
        raise SystemExit(f"the MuJoCo foot did not stand: its height is {foot_z} m")

    runs = {"zmp": [], "mujoco": []}
    for _ in range(args.repeats):
        runs["zmp"].append(timed(lambda: zmp.run_scenario(scenario, columns=["sim.time"])))
        runs["mujoco"].append(timed(lambda: rollout.rollout(m, d, state0, control, nstep=nstep, state=out)))

    def rate(name: str, which: int) -> float:
        return ticks / statistics.median(t[which] for t in runs[name])

    def spread(name: str, which: int) -> str:
        rates = [ticks / t[which] / 1e3 for t in runs[name]]
        return f"[{min(rates):.1f}, {max(rates):.1f}]"

    def ratios(which: int) -> str:
        # Rate ratio of each pair = MuJoCo time / zmp time.
        r = [mj[which] / z[which] for z, mj in zip(runs["zmp"], runs["mujoco"])]
        return f"[{min(r):.2f}, {max(r):.2f}]"

    load = os.getloadavg()
    print(
        f"zmp {zmp.__version__} vs MuJoCo {mujoco.__version__}: {model['name']}, {ticks} control "
        f"steps of {sim['dt'] * 1e3:g} ms ({substeps} substeps; MuJoCo {nstep} steps of "
        f"{sim['dt'] / substeps * 1e3:g} ms), median of {args.repeats} alternated runs, "
        f"load average {load[0]:.2f} on {os.cpu_count()} CPUs"
    )
    print(f"{'':<10}{'zmp (k steps/s)':>18}{'MuJoCo (k steps/s)':>21}{'zmp / MuJoCo':>15}")
    for label, which in (("CPU time", 0), ("wall", 1)):
        z, mj = rate("zmp", which), rate("mujoco", which)
        print(f"{label:<10}{z / 1e3:>18.1f}{mj / 1e3:>21.1f}{z / mj:>14.2f}x")
        zs, ms = spread("zmp", which), spread("mujoco", which)
        print(f"{'  range':<10}{zs:>18}{ms:>21}{ratios(which):>15}")


if __name__ == "__main__":
    main()
