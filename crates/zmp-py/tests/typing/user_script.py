"""A user's script, type-checked with `mypy --strict` by tests/test_typing.py and also run by
it: every annotation below is what zmp's stubs and `zmp.types` must let a user write, and the
script's own checks (asserts) hold at run time.

It uses the status flags as `zmp.Status` members, the TypedDicts of `zmp.types` for the dicts
zmp returns and takes, and the physics overloads (one state gives a float, a list of states
an array).
"""

from __future__ import annotations

import pickle
import sys
from typing import List, Optional

import numpy as np
import numpy.typing as npt

import zmp
from zmp.types import (
    ControllerConfig,
    ControllerRun,
    Event,
    Foot,
    LegParams,
    Link,
    RigReading,
    RunResult,
    Signal,
    StepDict,
    Summary,
    Verdict,
)

SCENARIO = {
    "scenario": {"name": "typed"},
    "sim": {"model": "builtin:leg", "duration": 0.3},
}


def physics(leg: zmp.Leg) -> float:
    """One state gives floats, a list of states an array (the overloads)."""
    k: float = leg.angular_momentum([0.1, -0.3], [0.5, 2.0])
    p: float = leg.zmp([0.1, -0.3], [0.5, 2.0], [0.0, 0.0])
    g: float = leg.gravity_moment([0.1, -0.3])
    tau: float = leg.ankle_torque(0.01, 0.0, 10.0)
    back: float = leg.zmp_for_ankle_torque(tau, 0.0, 10.0)
    ks: npt.NDArray[np.float64] = leg.angular_momentum([[0.1, -0.3], [0.0, 0.0]], [[0.5, 2.0], [0.0, 0.0]])
    taus: npt.NDArray[np.float64] = leg.ankle_torque([0.01, 0.02], 0.0, 10.0)
    assert ks.shape == (2,) and ks[0] == k and taus.shape == (2,)
    assert abs(back - 0.01) < 1e-12
    # A numpy argument may be one state or a trajectory: the type says either; narrow it.
    q = np.zeros((100, 2))
    qd = np.full((100, 2), 0.1)
    trajectory = leg.angular_momentum(q, qd)
    assert isinstance(trajectory, np.ndarray) and trajectory.shape == (100,)
    com: npt.NDArray[np.float64] = leg.center_of_mass(q)
    assert com.shape == (100, 2)
    return k + p + g


def model() -> zmp.Leg:
    """A leg from typed parameters, and its dict back."""
    params: LegParams = zmp.Leg.desktop().to_dict()
    foot: Foot = params["foot"]
    links: List[Link] = list(params["links"])
    gravity: Optional[float] = params.get("gravity")
    leg = zmp.Leg(foot, links, gravity)
    assert leg == zmp.Leg.desktop()
    return zmp.Leg.from_dict(params)


def control(leg: zmp.Leg) -> zmp.Status:
    """Status members, StepResult.status as a Status, the run() dict typed."""
    ctl = zmp.MomentumController(
        leg, gain=10.0, tangential_force="zero", posture={"x_ref": 0.0}, fault_detection=True
    )
    config: ControllerConfig = ctl.config
    assert config["tangential_force"] == "zero" and "ft_cutoff" not in config
    posture = config["posture"]
    assert posture is not None and posture.get("x_ref") == 0.0
    again = zmp.MomentumController.from_config(leg, config)
    rig = zmp.FixedFootRig(leg, [0.05, 0.0])
    reading: RigReading = rig.read()
    r = again.step(reading["q"], reading["qd"], reading["corner_forces"], k_ref=0.0)
    status: zmp.Status = r.status
    assert isinstance(status, zmp.Status) and isinstance(status, int)
    assert zmp.Status.UNLOADED not in status and r.law_applied
    unloaded = again.step([0.0, 0.0], [0.0, 0.0], [0.0, 0.0, 0.0, 0.0])
    assert zmp.Status.UNLOADED in unloaded.status
    assert unloaded.status & zmp.Status.UNLOADED == zmp.Status.UNLOADED
    d: StepDict = unloaded.to_dict()
    assert d["status"] == unloaded.status and "unloaded" in d["flags"]
    assert pickle.loads(pickle.dumps(unloaded)).status == unloaded.status
    forces = np.tile(reading["corner_forces"], (50, 1))
    run: ControllerRun = ctl.run(np.zeros((50, 2)), np.zeros((50, 2)), forces)
    bits: npt.NDArray[np.uint32] = run["status"]
    flags = zmp.Status(int(bits[0]))
    assert zmp.Status.SATURATED not in flags
    return unloaded.status


def simulate() -> RunResult:
    """run_scenario typed: samples, summary, events narrowed by kind, verdicts, metadata."""
    run: RunResult = zmp.run_scenario(SCENARIO, seed=2, columns=["sim.time", "momentum.true", "sim.status", "sim.fallen"])
    summary: Summary = run["summary"]
    ticks: int = summary["ticks"]
    rms: Optional[float] = summary["rms_zmp_error"]
    assert ticks == len(run["samples"]["sim.time"]) and (rms is None or rms >= 0.0)
    fell: bool = summary["fell"]
    assert not fell and run["fall_time"] is None
    status = run["samples"]["sim.status"]
    fallen = run["samples"]["sim.fallen"]
    assert status.dtype == np.uint32 and fallen.dtype == np.bool_
    assert not fallen.any()
    events: List[Event] = run["events"]
    for e in events:
        if e["kind"] == "fall":
            print("fell at", e["time"], "because", e["reason"])
        elif e["kind"] in ("disturbance_start", "disturbance_end"):
            print("tap", e["kind"])
    verdicts: List[Verdict] = run["expectations"]
    assert all(v["ok"] for v in verdicts)
    seed: str = run["metadata"]["seed"]
    assert seed == "2"
    table: List[Signal] = zmp.signals(run["joint_names"])
    assert {c["kind"] for c in table} == {"float", "integer", "boolean"}
    return run


def main() -> int:
    leg = model()
    print(f"physics {physics(leg):.6f}")
    print(f"status {control(leg)!r}")
    run = simulate()
    print(f"ticks {run['summary']['ticks']}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
