"""Configurations and results pickle (for multiprocessing, Dask, Ray)."""

from __future__ import annotations

import pickle
from concurrent.futures import ProcessPoolExecutor

import numpy as np

import zmp
from conftest import three_link_leg


def test_leg():
    for leg in (zmp.Leg.desktop(), three_link_leg()):
        back = pickle.loads(pickle.dumps(leg))
        assert back == leg and back.to_dict() == leg.to_dict()


def test_controller_keeps_config_and_filter_state():
    ctl = zmp.MomentumController(zmp.Leg.desktop(), gain=3.0)
    q, qd, f = np.zeros((20, 2)) + 0.05, np.ones((20, 2)) * 0.1, np.ones((20, 4)) * 2.5
    qd[:, 0] = np.linspace(0.0, 0.5, 20)  # a changing momentum: the F_T filter holds state
    ctl.run(q, qd, f, 0.001)
    back = pickle.loads(pickle.dumps(ctl))
    assert back.config == ctl.config and back.leg == ctl.leg
    # Mid-run, the unpickled controller ticks on exactly as the original ...
    a, b = ctl.run(q, qd, f, 0.001), back.run(q, qd, f, 0.001)
    for k in a:
        np.testing.assert_array_equal(a[k], b[k])
    assert np.any(a["tangential_force"] != 0.0)
    # ... which a fresh controller would not.
    fresh = zmp.MomentumController(zmp.Leg.desktop(), gain=3.0).run(q, qd, f, 0.001)
    assert not np.array_equal(fresh["tangential_force"], a["tangential_force"])


def test_step_result():
    ctl = zmp.MomentumController(zmp.Leg.desktop())
    r = ctl.step([0.3, 0.0], [0.0, 0.0], [1.0, 1.0, 3.0, 3.0], k_ref=0.01)
    back = pickle.loads(pickle.dumps(r))
    assert back == r and back.to_dict() == r.to_dict() and back.flags == r.flags


def test_rig():
    rig = zmp.FixedFootRig(zmp.Leg.desktop(), [0.1, -0.2], [0.5, 0.0], [0.1, 0.2])
    back = pickle.loads(pickle.dumps(rig))
    for k in ("q", "qd", "tau"):
        np.testing.assert_array_equal(getattr(back, k), getattr(rig, k))
    np.testing.assert_array_equal(back.read()["qdd"], rig.read()["qdd"])


def _zmp_of(args):
    leg, q = args
    return leg.zmp(q)


def test_through_a_process_pool():
    leg = zmp.Leg.desktop()
    qs = [np.full((3, 2), v) for v in (0.0, 0.1, 0.2)]
    with ProcessPoolExecutor(max_workers=2) as pool:
        got = list(pool.map(_zmp_of, [(leg, q) for q in qs]))
    for g, q in zip(got, qs):
        np.testing.assert_array_equal(g, leg.zmp(q))
