"""Every function of zmp agrees with zmp-core called directly (the Rust `reference`
example) on the same inputs."""

from __future__ import annotations

import numpy as np
import pytest

import zmp
from conftest import LEGS, random_states

T = 40
RTOL, ATOL = 1e-12, 1e-14


def close(a, b):
    np.testing.assert_allclose(np.asarray(a, float), np.asarray(b, float), rtol=RTOL, atol=ATOL)


@pytest.fixture(scope="module")
def cases(reference):
    out = {}
    for name, make in LEGS.items():
        leg = make()
        q, qd, qdd = random_states(leg, T, seed=len(name))
        rng = np.random.default_rng(7)
        forces = rng.uniform(0.0, 5.0, (T, 4))
        forces[3] = [0.1, 0.0, 0.0, 0.1]  # unloaded
        forces[5] = [-1.0, 2.0, 3.0, 0.0]  # a negative cell counts as 0
        ankle = np.column_stack(
            [rng.uniform(-0.05, 0.1, T), rng.uniform(-3, 3, T), rng.uniform(1, 20, T),
             rng.uniform(-1, 1, T)]
        )
        cfg = {"gain": 7.0, "phi1": 0.01, "torque_limit": 1.5, "ft_cutoff": 20.0}
        k_ref = rng.uniform(-0.01, 0.01, T)
        cq, cqd = q * 0.3, qd * 0.3
        cforces = forces.copy()
        cforces[9, 2] = np.nan  # an invalid cell: flagged, not raised
        cq[11, 0] = np.inf  # an invalid encoder
        inputs = {
            "leg": "desktop" if name == "desktop" else leg.to_dict(),
            "q": q, "qd": qd, "qdd": qdd, "point": [0.02, -0.1], "phi1": 0.025,
            "forces": forces, "min_normal_force": 0.5, "ankle": ankle,
            "controller": {"config": cfg, "q": cq, "qd": cqd, "forces": cforces, "k_ref": k_ref},
        }
        out[name] = (leg, inputs, reference(inputs))
    return out


@pytest.mark.parametrize("name", sorted(LEGS))
def test_kinematics_and_momenta(cases, name):
    leg, x, ref = cases[name]
    q, qd, qdd = x["q"], x["qd"], x["qdd"]
    close(leg.center_of_mass(q), ref["com"])
    close(leg.linear_momentum(q, qd), ref["linear_momentum"])
    close(leg.angular_momentum(q, qd, phi1=x["phi1"]), ref["k_psi"])
    close(leg.angular_momentum_about(q, qd, x["point"]), ref["k_about"])
    close(leg.gravity_moment(q), ref["gravity_moment"])
    fk = leg.forward_kinematics(q, qd, qdd)
    for key in ["joint", "com", "com_vel", "com_acc", "pitch", "pitch_rate", "pitch_acc"]:
        close(fk[key], [[link[key] for link in sample] for sample in ref["fk"]])


@pytest.mark.parametrize("name", sorted(LEGS))
def test_reaction_zmp_dynamics(cases, name):
    leg, x, ref = cases[name]
    q, qd, qdd = x["q"], x["qd"], x["qdd"]
    close(leg.ground_reaction(q, qd, qdd), ref["reaction"])
    close(leg.zmp(q, qd, qdd), ref["zmp"])
    close(leg.inverse_dynamics(q, qd, qdd), ref["inverse_dynamics"])


@pytest.mark.parametrize("name", sorted(LEGS))
def test_cop_and_ankle(cases, name):
    leg, x, ref = cases[name]
    close(leg.center_of_pressure(x["forces"], min_normal_force=x["min_normal_force"]), ref["cop"])
    p, ft, fn, tau = np.asarray(x["ankle"]).T
    close(leg.ankle_torque(p, ft, fn), ref["ankle_torque"])
    close(leg.ankle_torque_for_point_p(p, ft, fn, phi1=x["phi1"]), ref["ankle_torque_point_p"])
    close(leg.zmp_for_ankle_torque(tau, ft, fn), ref["zmp_for_ankle_torque"])


@pytest.mark.parametrize("name", sorted(LEGS))
def test_controller(cases, name):
    leg, x, ref = cases[name]
    c = x["controller"]
    ctl = zmp.MomentumController(leg, **c["config"])
    run = ctl.run(c["q"], c["qd"], c["forces"], c["k_ref"])
    ticks = ref["controller"]
    for key in ticks[0]:
        close(run[key], [t[key] for t in ticks])
    assert run["status"][9] & zmp.Status.INVALID_FORCE
    assert run["status"][11] & zmp.Status.INVALID_JOINT


def test_desktop_is_zmp_core_reference(reference):
    """Leg.desktop() is DESKTOP_LEG: the reference given the Leg's dict and given "desktop"
    computes the same numbers."""
    leg = zmp.Leg.desktop()
    q, qd, qdd = random_states(leg, 5)
    base = {"q": q, "qd": qd, "qdd": qdd, "point": [0, 0], "phi1": 0.04, "forces": [],
            "min_normal_force": 0.5, "ankle": []}
    a = reference({**base, "leg": "desktop"})
    b = reference({**base, "leg": leg.to_dict()})
    assert a == b
