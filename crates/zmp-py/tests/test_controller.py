"""The controller class: step == run, status flags, reset, and the closed loop (eq. 15)
on the analytic rig."""

from __future__ import annotations

import numpy as np

import zmp


def test_status_flags_come_from_the_core():
    names = [n for n, _ in zmp._zmp.STATUS_FLAGS]
    assert "clamped" in names and "unloaded" in names
    assert [f.name.lower() for f in zmp.Status] == names
    assert all(bit & (bit - 1) == 0 for _, bit in zmp._zmp.STATUS_FLAGS)


def test_step_equals_run():
    leg = zmp.Leg.desktop()
    rng = np.random.default_rng(2)
    t = 200
    q = rng.uniform(-0.3, 0.3, (t, 2))
    qd = rng.uniform(-1, 1, (t, 2))
    f = rng.uniform(0, 4, (t, 4))
    f[17] = 0.0
    k = rng.uniform(-0.01, 0.01, t)
    a = zmp.MomentumController(leg, gain=8.0)
    b = zmp.MomentumController(leg, gain=8.0)
    steps = [a.step(q[i], qd[i], f[i], k[i]) for i in range(t)]
    run = b.run(q, qd, f, k)
    for key in run:
        np.testing.assert_array_equal(run[key], [getattr(s, key) for s in steps])
    assert run["status"].dtype == np.uint32
    assert "unloaded" in steps[17].flags and steps[17].ankle_torque == 0.0
    # reset() forgets the F_T filter: the same inputs give the same outputs again.
    a.reset()
    again = a.step(q[0], qd[0], f[0], k[0])
    assert again == steps[0]


def test_defaults_are_the_cores():
    leg = zmp.Leg.desktop()
    cfg = zmp.MomentumController(leg).config
    assert cfg["phi1"] == leg.ankle_height  # for_chain puts Psi on the ground
    assert cfg["tangential_force"] == "momentum_derivative"
    c2 = zmp.MomentumController.from_config(leg, cfg).config
    assert c2 == cfg


def test_closed_loop_converges_at_rate_k():
    """On the fixed-foot rig with ideal sensors, K -> K_ref as exp(-k t) (paper eq. 15)."""
    leg = zmp.Leg.desktop()
    k, dt, k_ref = 10.0, 0.001, 0.005
    ctl = zmp.MomentumController(leg, gain=k, dt=dt, tangential_force="zero", phi1=0.0)
    rig = zmp.FixedFootRig(leg, [0.02, 0.0])
    ks = []
    for _ in range(300):
        s = rig.read()
        r = ctl.step(s["q"], s["qd"], s["corner_forces"], k_ref)
        ks.append(r.momentum)
        # The knee is held stiff by a PD loop; the ankle takes the law's torque.
        knee = -20.0 * s["q"][1] - 1.0 * s["qd"][1]
        rig.advance([r.ankle_torque, knee], dt, substeps=2)
    ks = np.array(ks)
    t = np.arange(len(ks)) * dt
    want = k_ref + (ks[0] - k_ref) * np.exp(-k * t)
    assert abs(ks[-1] - k_ref) < 0.1 * abs(ks[0] - k_ref)
    np.testing.assert_allclose(ks[100], want[100], atol=0.15 * abs(ks[0] - k_ref))
