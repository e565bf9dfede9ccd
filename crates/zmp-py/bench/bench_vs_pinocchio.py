#!/usr/bin/env python3
"""Side by side (a benchmark, not a test): K about Psi (eq. 8) and the ZMP from motion
(eqs. 3-4) over a trajectory, zmp's batch against Pinocchio called per sample from Python.

    pip install ./crates/zmp-py pin
    python crates/zmp-py/bench/bench_vs_pinocchio.py [--samples 100000] [--repeats 5]

The Pinocchio chain is built from the values zmp-sim loads (`zmp.load_model` of
`models/leg.urdf`: masses, COMs, inertias, joint origins; revolute joints about +y, the
ankle frame as the universe, the foot fixed and flat). Pinocchio gives the links' COM,
centroidal momentum and its rate (`computeCentroidalMomentumTimeVariation`), from which:

    K_Psi = h_G,y + [(c - Psi) x M v_c]_y                     Psi = (0, 0, -phi1), phi1 = h
    p     = (g (m_0 x_0 + M c_x) - dK_O/dt) / F_N             O = (0, 0, -h)
    dK_O/dt = hdot_G,y + [(c - O) x M a_c]_y,   F_N = m_0 g + M (a_c,z + g)

(M, c: the links' mass and COM; the still foot, m_0 at x_0, adds only its weight). Before
timing, every sample of both is compared: they must agree to 1e-12 (N m s, m).

Timed, alternated A B A B, medians by CPU time and wall clock, ns per sample:
- zmp `Leg.momentum_and_zmp` (one forward kinematics per sample) over the whole batch;
- zmp `Leg.angular_momentum` + `Leg.zmp` (two calls, the path before `momentum_and_zmp`);
- the issue's Pinocchio loop: per sample `centerOfMass` + `computeCentroidalMomentum` +
  `computeCentroidalMomentumTimeVariation`, and the quantities from them;
- a lean Pinocchio loop: `computeCentroidalMomentumTimeVariation` alone (it also fills the
  COM and its velocity), and the quantities.
"""

from __future__ import annotations

import argparse
import os
import statistics
import time
from pathlib import Path

import numpy as np

import zmp

ROOT = Path(__file__).resolve().parents[3]


def pinocchio_leg(pin, model: dict, gravity: float):
    """The chain of `model` (`zmp.load_model`) above the fixed foot, as a Pinocchio model."""
    m = pin.Model()
    m.gravity.linear = np.array([0.0, 0.0, -gravity])
    parent = 0
    for body, joint in zip(model["bodies"][1:], model["joints"]):
        placement = pin.SE3(np.eye(3), np.array(joint["origin"], dtype=float))
        parent = m.addJoint(parent, pin.JointModelRY(), placement, joint["name"])
        inertia = pin.Inertia(
            body["mass"], np.array(body["com"], dtype=float), np.array(body["inertia"])
        )
        m.appendBodyToJoint(parent, inertia, pin.SE3.Identity())
    return m


def cross_y(r, f) -> float:
    """The y component of r x f (3-vectors)."""
    return r[2] * f[0] - r[0] * f[2]


def make_loop(pin, pm, model: dict, gravity: float, issue: bool):
    """A Python loop over samples giving (K_Psi, p) with Pinocchio; `issue`: the three calls
    the issue names, else the one call that fills everything needed."""
    data = pm.createData()
    h = model["ankle_height"]
    foot = model["bodies"][0]
    m0, x0 = foot["mass"], foot["com"][0]
    mass = sum(b["mass"] for b in model["bodies"][1:])
    psi = np.array([0.0, 0.0, -h])  # phi1 = h: Psi is O, on the ground below the ankle
    com_of, momentum, rate = (
        pin.centerOfMass,
        pin.computeCentroidalMomentum,
        pin.computeCentroidalMomentumTimeVariation,
    )

    def loop(q, qd, qdd):
        out_k = np.empty(len(q))
        out_p = np.empty(len(q))
        for i in range(len(q)):
            a, b, c = q[i], qd[i], qdd[i]
            if issue:
                com_of(pm, data, a, b, c)
                momentum(pm, data, a, b)
            rate(pm, data, a, b, c)
            c = data.com[0]
            r = c - psi
            hg, dhg = data.hg, data.dhg
            lin, dlin = hg.linear, dhg.linear  # M v_c, M a_c
            out_k[i] = hg.angular[1] + cross_y(r, lin)
            normal = m0 * gravity + dlin[2] + mass * gravity
            dk = dhg.angular[1] + cross_y(r, dlin)
            out_p[i] = (gravity * (m0 * x0 + mass * c[0]) - dk) / normal
        return out_k, out_p

    return loop


def timed(f) -> tuple[float, float]:
    """(CPU s, wall s) of `f()`."""
    c0, w0 = time.process_time(), time.perf_counter()
    f()
    return time.process_time() - c0, time.perf_counter() - w0


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--model", type=Path, default=ROOT / "models" / "leg.urdf")
    ap.add_argument("--samples", type=int, default=100_000)
    ap.add_argument("--repeats", type=int, default=5, help="runs of each, alternated")
    args = ap.parse_args()

    import pinocchio as pin

    model = zmp.load_model(args.model)
    leg = zmp.Leg.from_urdf(args.model)
    g = leg.gravity
    pm = pinocchio_leg(pin, model, g)
    n = leg.n_joints
    rng = np.random.default_rng(0)
    t = args.samples
    q = rng.uniform(-0.6, 0.6, (t, n))
    qd = rng.uniform(-2.0, 2.0, (t, n))
    qdd = rng.uniform(-10.0, 10.0, (t, n))

    loops = {
        "Pinocchio loop, the issue's 3 calls": make_loop(pin, pm, model, g, issue=True),
        "Pinocchio loop, 1 call": make_loop(pin, pm, model, g, issue=False),
    }
    # Agreement first, on every sample.
    k, p = leg.momentum_and_zmp(q, qd, qdd)
    for name, loop in loops.items():
        pk, pp = loop(q, qd, qdd)
        dk, dp = np.max(np.abs(pk - k)), np.max(np.abs(pp - p))
        if not (dk <= 1e-12 and dp <= 1e-12):
            raise SystemExit(f"{name} disagrees with zmp: |dK| {dk:.3g} N m s, |dp| {dp:.3g} m")
        print(f"{name}: agrees with zmp, max |dK| {dk:.2g} N m s, max |dp| {dp:.2g} m")

    cases = {
        "zmp momentum_and_zmp (batch)": lambda: leg.momentum_and_zmp(q, qd, qdd),
        "zmp angular_momentum + zmp (batch)": lambda: (
            leg.angular_momentum(q, qd),
            leg.zmp(q, qd, qdd),
        ),
        **{name: (lambda f=f: f(q, qd, qdd)) for name, f in loops.items()},
    }
    runs: dict[str, list[tuple[float, float]]] = {name: [] for name in cases}
    for _ in range(args.repeats):
        for name, f in cases.items():
            runs[name].append(timed(f))

    def ns(name: str, which: int) -> float:
        return statistics.median(r[which] for r in runs[name]) / t * 1e9

    load = os.getloadavg()
    print(
        f"zmp {zmp.__version__} vs Pinocchio {pin.__version__}: {model['name']}, {t} samples, "
        f"median of {args.repeats} alternated runs, load average {load[0]:.2f} on "
        f"{os.cpu_count()} CPUs; ns per sample (CPU time / wall)"
    )
    base = "zmp momentum_and_zmp (batch)"
    for name in cases:
        cpu, wall = ns(name, 0), ns(name, 1)
        ratio = f"{cpu / ns(base, 0):>8.1f}x {wall / ns(base, 1):>6.1f}x"
        print(f"  {name:<38}{cpu:>10.1f}{wall:>10.1f}   {ratio} of the zmp batch")


if __name__ == "__main__":
    main()
