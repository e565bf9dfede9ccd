"""The additions to the paper's law from Python: the posture loop, the model-based estimator
(which reads the torques of the last hold) and the disturbance observer, as keyword dicts."""

from __future__ import annotations

import pickle

import numpy as np
import pytest

import zmp

ALL = {"posture": {}, "estimator": {}, "observer": {}, "tangential_force": "model"}


def trajectory(t: int = 40):
    q = np.zeros((t, 2)) + [0.05, -0.1]
    qd = np.zeros((t, 2))
    qd[:, 0] = np.linspace(0.0, 0.3, t)
    q[:, 0] += np.cumsum(qd[:, 0]) * 1e-3
    f = np.ones((t, 4)) * 2.5
    tau = np.zeros((t, 2)) + [0.01, -0.02]
    return q, qd, f, tau


def test_config_round_trips_with_the_additions():
    ctl = zmp.MomentumController(zmp.Leg.desktop(), posture={"x_ref": 0.01}, **{k: v for k, v in ALL.items() if k != "posture"})
    cfg = ctl.config
    assert cfg["posture"] == {"x_ref": 0.01, "rate": None}
    assert cfg["estimator"] == {"angle_noise": 1e-5, "acceleration_noise": 0.1, "friction": None}
    assert cfg["observer"] == {"rate": None}
    assert cfg["tangential_force"] == "model"
    assert zmp.MomentumController.from_config(zmp.Leg.desktop(), cfg).config == cfg
    plain = zmp.MomentumController(zmp.Leg.desktop()).config
    assert plain["posture"] is None and plain["estimator"] is None and plain["observer"] is None


def test_model_force_needs_the_estimator():
    with pytest.raises(zmp.ConfigError, match="estimator"):
        zmp.MomentumController(zmp.Leg.desktop(), tangential_force="model")
    with pytest.raises(zmp.ConfigError):
        zmp.MomentumController(zmp.Leg.desktop(), estimator={"angle_noise": -1.0})


def test_step_and_run_agree_and_read_the_torques():
    q, qd, f, tau = trajectory()
    a = zmp.MomentumController(zmp.Leg.desktop(), **ALL)
    b = zmp.MomentumController(zmp.Leg.desktop(), **ALL)
    batch = a.run(q, qd, f, 0.001, torques=tau)
    steps = [b.step(q[i], qd[i], f[i], 0.001, torques=tau[i]) for i in range(len(q))]
    for name in ("ankle_torque", "momentum", "tangential_force", "momentum_reference", "disturbance"):
        np.testing.assert_array_equal(batch[name], [getattr(s, name) for s in steps])
    assert np.any(batch["disturbance"] != 0.0)
    # The estimator's model reads the torques: other torques, another F_T.
    c = zmp.MomentumController(zmp.Leg.desktop(), **ALL).run(q, qd, f, 0.001, torques=tau * 10)
    assert not np.array_equal(c["tangential_force"], batch["tangential_force"])
    # A non-finite torque: flagged, the law still applied.
    bad = zmp.MomentumController(zmp.Leg.desktop(), **ALL)
    r = bad.step(q[0], qd[0], f[0], 0.0, torques=[np.nan, 0.0])
    assert "invalid_torque" in r.flags and r.law_applied
    assert zmp.Status.INVALID_TORQUE in zmp.Status(r.status)


def test_pickle_keeps_every_filter():
    q, qd, f, tau = trajectory()
    ctl = zmp.MomentumController(zmp.Leg.desktop(), **ALL)
    ctl.run(q, qd, f, 0.001, torques=tau)
    back = pickle.loads(pickle.dumps(ctl))
    a, b = ctl.run(q, qd, f, 0.001, torques=tau), back.run(q, qd, f, 0.001, torques=tau)
    for k in a:
        np.testing.assert_array_equal(a[k], b[k])
    fresh = zmp.MomentumController(zmp.Leg.desktop(), **ALL).run(q, qd, f, 0.001, torques=tau)
    assert not np.array_equal(fresh["momentum"], a["momentum"])


def test_fault_detection_from_python():
    """``fault_detection`` takes True, False or a dict; a dead cell (its partner reads 2.5 N)
    is excluded after the contact has settled, and its partner stands in for it."""
    leg = zmp.Leg.desktop()
    assert zmp.MomentumController(leg, fault_detection=False).config["fault_detection"] is None
    on = zmp.MomentumController(leg, fault_detection=True)
    assert on.config["fault_detection"]["stale_time"] == 0.015
    tuned = zmp.MomentumController(leg, fault_detection={"cell_tolerance": 0.3})
    assert tuned.config["fault_detection"]["cell_tolerance"] == 0.3
    assert zmp.MomentumController.from_config(leg, tuned.config).config == tuned.config
    with pytest.raises(zmp.ConfigError):
        zmp.MomentumController(leg, fault_detection={"stale_time": -1.0})
    q, qd, f, _ = trajectory(60)
    rng = np.random.default_rng(5)
    f = f + rng.normal(0.0, 0.01, f.shape)
    f[40:, 1] = 0.0
    run = on.run(q, qd, f, 0.0)
    flags = run["status"]
    dead = int(zmp.Status.CELL1_EXCLUDED)
    assert not np.any(flags[:40] & dead) and np.all(flags[40:] & dead)
    # The partner (cell 0) stands in: F_N as if the cell were alive.
    np.testing.assert_allclose(run["normal_force"][40:], 2 * f[40:, 0] + f[40:, 2] + f[40:, 3])


def test_estimator_friction_is_a_per_joint_table():
    friction = {"coulomb": [0.004, 0.002], "viscous": [5e-4, 5e-4]}
    ctl = zmp.MomentumController(zmp.Leg.desktop(), estimator={"friction": friction}, tangential_force="model")
    got = ctl.config["estimator"]["friction"]
    assert got["coulomb"][:2] == [0.004, 0.002] and got["coulomb"][2:] == [0.0] * 4
    assert got["viscous"][:2] == [5e-4, 5e-4]
    assert got["stiction_rate"] > 0
    with pytest.raises(zmp.ConfigError):
        zmp.MomentumController(zmp.Leg.desktop(), estimator={"friction": {"coulomb": [-1.0]}})
    with pytest.raises(zmp.ConfigError):
        zmp.MomentumController(zmp.Leg.desktop(), estimator={"friction": {"coulomb": [0.0] * 7}})
