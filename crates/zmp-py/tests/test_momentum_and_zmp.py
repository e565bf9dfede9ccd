"""`Leg.momentum_and_zmp`: K_Psi and the ZMP from one forward kinematics per sample, bit for
bit the separate calls and the one-state forms."""

from __future__ import annotations

import numpy as np
import pytest

import zmp
from conftest import LEGS, random_states


@pytest.mark.parametrize("name", sorted(LEGS))
def test_equals_the_separate_calls_bit_for_bit(name):
    leg = LEGS[name]()
    q, qd, qdd = random_states(leg, 5000, seed=11)
    for phi1 in (None, 0.0, 0.1):
        k, p = leg.momentum_and_zmp(q, qd, qdd, phi1=phi1)
        assert k.shape == p.shape == (5000,)
        np.testing.assert_array_equal(k, leg.angular_momentum(q, qd, phi1=phi1))
        np.testing.assert_array_equal(p, leg.zmp(q, qd, qdd))
    # qdd defaults to zero, as in `zmp`.
    k, p = leg.momentum_and_zmp(q, qd)
    np.testing.assert_array_equal(p, leg.zmp(q, qd))
    np.testing.assert_array_equal(k, leg.angular_momentum(q, qd))


def test_vectorised_equals_one_state_bit_for_bit():
    leg = zmp.Leg.desktop()
    q, qd, qdd = random_states(leg, 40, seed=5)
    k, p = leg.momentum_and_zmp(q, qd, qdd)
    for i in range(len(q)):
        ki, pi = leg.momentum_and_zmp(q[i], qd[i], qdd[i])
        assert isinstance(ki, float) and isinstance(pi, float)
        assert ki == k[i] and pi == p[i]


def test_single_states_broadcast_and_lift_off_is_nan():
    leg = zmp.Leg.desktop()
    q, qd, _ = random_states(leg, 8, seed=2)
    k, p = leg.momentum_and_zmp(q, qd[0], np.zeros(2))
    np.testing.assert_array_equal(k, leg.angular_momentum(q, qd[0]))
    np.testing.assert_array_equal(p, leg.zmp(q, qd[0], np.zeros(2)))
    # The chain whirling about the ankle at 30 rad/s: its COM accelerates down faster than g
    # (F_N < 0), so no ZMP, as `zmp` says.
    k, p = leg.momentum_and_zmp([0.0, 0.0], [30.0, 0.0])
    assert np.isnan(p) and np.isnan(leg.zmp([0.0, 0.0], [30.0, 0.0]))
    assert k == leg.angular_momentum([0.0, 0.0], [30.0, 0.0]) and k != 0


def test_bad_input_is_refused():
    leg = zmp.Leg.desktop()
    with pytest.raises(zmp.InputError, match="phi1"):
        leg.momentum_and_zmp([0, 0], [0, 0], phi1=float("nan"))
    with pytest.raises(zmp.InputError, match="same length"):
        leg.momentum_and_zmp(np.zeros((3, 2)), np.zeros((4, 2)))
    with pytest.raises(zmp.InputError, match=r"qd\[1\]"):
        leg.momentum_and_zmp([0, 0], [0, float("inf")])
    with pytest.raises(zmp.InputError, match="shape"):
        leg.momentum_and_zmp(np.zeros((3, 3)), np.zeros((3, 3)))


@pytest.mark.parametrize("t", [1, 3, 3 * 4096 + 7])
def test_arrays_read_in_place_equal_copies_and_stay_unchanged(t):
    # C-ordered float64 arrays are read in place (no copy), others are copied: the same
    # bits either way, over several chunks of a released-interpreter batch (odd lengths: the
    # samples computed side by side end with a partial group), read-only arrays included,
    # and the inputs are left as they were.
    leg = zmp.Leg.desktop()
    q, qd, qdd = random_states(leg, t, seed=8)
    before = [a.copy() for a in (q, qd, qdd)]
    for a in (q, qd, qdd):
        a.flags.writeable = False
    k, p = leg.momentum_and_zmp(q, qd, qdd)
    kf, pf = leg.momentum_and_zmp(*(np.asfortranarray(a) for a in (q, qd, qdd)))
    np.testing.assert_array_equal(k, kf)
    np.testing.assert_array_equal(p, pf)
    for a, b in zip((q, qd, qdd), before):
        np.testing.assert_array_equal(a, b)
    for i in (0, t - 1):
        assert (k[i], p[i]) == leg.momentum_and_zmp(q[i], qd[i], qdd[i])
    bad = qdd.copy()
    bad[t - 1, 1] = np.nan
    with pytest.raises(zmp.InputError, match=rf"qdd\[{t - 1}, 1\]"):
        leg.momentum_and_zmp(q, qd, bad)
