"""The trajectory forms equal the one-state forms, sample by sample, exactly."""

from __future__ import annotations

import numpy as np
import pytest

import zmp
from conftest import LEGS, random_states

T = 25


def each(f, *arrays):
    return np.array([f(*(a[i] for a in arrays)) for i in range(len(arrays[0]))])


@pytest.mark.parametrize("name", sorted(LEGS))
def test_joint_functions(name):
    leg = LEGS[name]()
    q, qd, qdd = random_states(leg, T, seed=3)
    for f, args in [
        (leg.center_of_mass, (q,)),
        (leg.gravity_moment, (q,)),
        (leg.linear_momentum, (q, qd)),
        (leg.angular_momentum, (q, qd)),
        (lambda a, b: leg.angular_momentum(a, b, phi1=0.1), (q, qd)),
        (lambda a, b: leg.angular_momentum_about(a, b, (0.01, -0.2)), (q, qd)),
        (leg.ground_reaction, (q, qd, qdd)),
        (leg.zmp, (q, qd, qdd)),
        (leg.inverse_dynamics, (q, qd, qdd)),
        (leg.forward_dynamics, (q, qd, qdd)),
    ]:
        batch = f(*args)
        single = each(f, *args)
        assert batch.shape == single.shape
        np.testing.assert_array_equal(batch, single)
    fk = leg.forward_kinematics(q, qd, qdd)
    for i in range(T):
        one = leg.forward_kinematics(q[i], qd[i], qdd[i])
        for k, v in one.items():
            np.testing.assert_array_equal(fk[k][i], v)


def test_scalar_types_and_shapes():
    leg = zmp.Leg.desktop()
    assert isinstance(leg.zmp([0.1, 0.2]), float)
    assert isinstance(leg.angular_momentum([0.1, 0.2], [0.0, 1.0]), float)
    assert leg.center_of_mass([0.1, 0.2]).shape == (2,)
    assert leg.center_of_mass(np.zeros((7, 2))).shape == (7, 2)
    assert leg.forward_kinematics([0.1, 0.2])["com"].shape == (2, 2)
    assert leg.forward_kinematics(np.zeros((3, 2)))["pitch"].shape == (3, 2)
    assert leg.center_of_mass(np.zeros((0, 2))).shape == (0, 2)
    # Lists, ints and non-contiguous or float32 arrays are accepted.
    q = np.random.default_rng(0).uniform(-1, 1, (10, 4))[:, ::2]
    np.testing.assert_array_equal(leg.center_of_mass(q), leg.center_of_mass(q.copy()))
    np.testing.assert_array_equal(leg.center_of_mass([0, 0]), leg.center_of_mass([0.0, 0.0]))
    assert leg.center_of_mass(q.astype(np.float32)).dtype == np.float64


def test_one_link_takes_a_float():
    from conftest import one_link_leg

    leg = one_link_leg()
    assert leg.zmp(0.1, 0.2, 0.3) == leg.zmp([0.1], [0.2], [0.3])


def test_cop_and_ankle_vectorised():
    leg = zmp.Leg.desktop()
    rng = np.random.default_rng(5)
    forces = rng.uniform(0, 4, (T, 4))
    forces[0] = 0.0
    np.testing.assert_array_equal(leg.center_of_pressure(forces), each(leg.center_of_pressure, forces))
    assert np.isnan(leg.center_of_pressure(forces)[0, :2]).all()
    p, ft, fn = rng.uniform(-0.04, 0.1, T), rng.uniform(-2, 2, T), rng.uniform(1, 20, T)
    for f in [leg.ankle_torque, leg.ankle_torque_for_point_p, leg.zmp_for_ankle_torque]:
        np.testing.assert_array_equal(f(p, ft, fn), each(f, p, ft, fn))
    # Scalars broadcast against arrays.
    np.testing.assert_array_equal(leg.ankle_torque(p, 0.0, 10.0), each(lambda a: leg.ankle_torque(a, 0.0, 10.0), p))
    cf = leg.corner_forces_for(fn, p, np.zeros(T))
    np.testing.assert_array_equal(cf, each(leg.corner_forces_for, fn, p, np.zeros(T)))
    # corner_forces_for inverts center_of_pressure inside the sensor rectangle.
    inside = (p > leg.corners[:, 0].min()) & (p < leg.corners[:, 0].max())
    np.testing.assert_allclose(leg.center_of_pressure(cf)[inside, 0], p[inside], atol=1e-12)


def test_ankle_torque_round_trip():
    leg = zmp.Leg.desktop()
    p = np.linspace(-0.04, 0.1, 50)
    tau = leg.ankle_torque(p, 0.3, 9.0)
    np.testing.assert_allclose(leg.zmp_for_ankle_torque(tau, 0.3, 9.0), p, atol=1e-14)


def test_large_batches_release_the_gil_and_agree():
    leg = zmp.Leg.desktop()
    t = 3 * zmp.DETACH_THRESHOLD
    q, qd, qdd = random_states(leg, t, seed=9)
    import threading

    results = {}

    def work(i):
        results[i] = leg.zmp(q, qd, qdd)

    threads = [threading.Thread(target=work, args=(i,)) for i in range(3)]
    for th in threads:
        th.start()
    for th in threads:
        th.join()
    for i in range(3):
        np.testing.assert_array_equal(results[i], results[0])
    np.testing.assert_array_equal(results[0][:10], each(leg.zmp, q[:10], qd[:10], qdd[:10]))
