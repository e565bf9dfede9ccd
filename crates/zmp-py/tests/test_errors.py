"""Bad inputs raise the documented exception types; a Rust panic does not abort."""

from __future__ import annotations

import math
import subprocess
import sys

import numpy as np
import pytest

import zmp


def test_hierarchy():
    for cls in (zmp.ConfigError, zmp.ModelError, zmp.InputError):
        assert issubclass(cls, zmp.ZmpError)
        assert issubclass(cls, ValueError)
    assert issubclass(zmp.ZmpError, Exception)
    assert zmp.ZmpError.__module__ == "zmp"


@pytest.mark.parametrize(
    "q",
    [np.zeros(3), np.zeros((4, 3)), np.zeros((2, 2, 2)), 0.5, "ab", [[0.0, 0.0], [1.0]]],
)
def test_bad_shapes(q):
    leg = zmp.Leg.desktop()
    with pytest.raises(zmp.InputError):
        leg.center_of_mass(q)


def test_shape_message_is_clear():
    with pytest.raises(zmp.InputError, match=r"q must have shape \(2,\) .* \(T, 2\).*\(4, 3\)"):
        zmp.Leg.desktop().zmp(np.zeros((4, 3)))


def test_mismatched_lengths():
    leg = zmp.Leg.desktop()
    with pytest.raises(zmp.InputError, match="same length"):
        leg.zmp(np.zeros((4, 2)), np.zeros((5, 2)))


@pytest.mark.parametrize("bad", [math.nan, math.inf, -math.inf])
def test_non_finite_states_raise(bad):
    leg = zmp.Leg.desktop()
    q = np.zeros((6, 2))
    q[4, 1] = bad
    with pytest.raises(zmp.InputError, match=r"q\[4, 1\]"):
        leg.zmp(q)
    with pytest.raises(zmp.InputError):
        leg.angular_momentum([0.0, 0.0], [bad, 0.0])
    with pytest.raises(zmp.InputError):
        leg.center_of_pressure([1.0, bad, 1.0, 1.0])
    with pytest.raises(zmp.InputError):
        leg.ankle_torque(0.0, bad, 10.0)
    with pytest.raises(zmp.InputError):
        leg.angular_momentum([0.0, 0.0], [0.0, 0.0], phi1=bad)


def test_zmp_for_torque_needs_load():
    with pytest.raises(zmp.InputError, match="normal must be > 0"):
        zmp.Leg.desktop().zmp_for_ankle_torque(0.1, 0.0, np.array([1.0, 0.0]))


def _desktop_dict():
    return zmp.Leg.desktop().to_dict()


@pytest.mark.parametrize(
    "edit",
    [
        lambda d: d["foot"].__setitem__("mass", -1.0),
        lambda d: d["links"][0].__setitem__("mass", 0.0),
        lambda d: d["links"][1].__setitem__("inertia", -1e-3),
        lambda d: d["links"][0].__setitem__("joint", (0.0, 0.1)),
        lambda d: d["foot"].__setitem__("sole", (0.1, -0.1, -0.04, 0.04)),
        lambda d: d["foot"].__setitem__("ankle_height", math.nan),
        lambda d: d["foot"]["corners"].__setitem__(0, (0.5, 0.0)),
        lambda d: d["foot"].__setitem__("corners", [(0.0, 0.0)] * 3),
        lambda d: d["foot"].__setitem__("color", "red"),
        lambda d: d["foot"].pop("com"),
        lambda d: d.__setitem__("links", []),
        lambda d: d.__setitem__("links", d["links"] * 4),
        lambda d: d.__setitem__("gravity", 0.0),
    ],
)
def test_bad_models(edit):
    d = _desktop_dict()
    edit(d)
    with pytest.raises(zmp.ModelError):
        zmp.Leg.from_dict(d)


def test_model_errors_name_the_key():
    d = _desktop_dict()
    d["foot"]["com"] = "abc"
    with pytest.raises(zmp.ModelError, match=r"foot\.com"):
        zmp.Leg.from_dict(d)
    d = _desktop_dict()
    d["links"][1]["mass"] = "heavy"
    with pytest.raises(zmp.ModelError, match=r"links\[1\]\.mass"):
        zmp.Leg.from_dict(d)
    d = _desktop_dict()
    d["foot"]["colour"] = "red"
    with pytest.raises(zmp.ModelError, match="colour"):
        zmp.Leg.from_dict(d)
    d = _desktop_dict()
    links = [dict(d["links"][0], joint=(0.0,)), d["links"][1]]
    with pytest.raises(zmp.ModelError, match=r"links\[0\]\.joint"):
        zmp.Leg(d["foot"], links)


def test_config_errors_name_the_keyword():
    with pytest.raises(zmp.ConfigError, match="gian"):
        zmp.MomentumController(zmp.Leg.desktop(), gian=1.0)
    with pytest.raises(zmp.ConfigError, match="gain"):
        zmp.MomentumController(zmp.Leg.desktop(), gain="high")
    with pytest.raises(zmp.ConfigError, match="calibration_offset"):
        zmp.MomentumController(zmp.Leg.desktop(), calibration_offset=[0.0, 0.0])


@pytest.mark.parametrize(
    "kw",
    [
        {"gain": -1.0},
        {"gain": math.nan},
        {"phi1": math.inf},
        {"sole_margin": 1.0},
        {"torque_limit": 0.0},
        {"min_normal_force": -1.0},
        {"dt": 0.0},
        {"ft_cutoff": 0.0},
        {"tangential_force": "zero", "ft_cutoff": 10.0},
        {"tangential_force": "magic"},
        {"calibration_gain": [1.0, 1.0, math.nan, 1.0]},
        {"calibration_offset": [0.0, 0.0]},
        {"gian": 1.0},
    ],
)
def test_bad_configs(kw):
    with pytest.raises(zmp.ConfigError):
        zmp.MomentumController(zmp.Leg.desktop(), **kw)


def test_step_takes_one_tick():
    ctl = zmp.MomentumController(zmp.Leg.desktop())
    with pytest.raises(zmp.InputError, match="run"):
        ctl.step(np.zeros((3, 2)), np.zeros((3, 2)), np.ones((3, 4)))
    with pytest.raises(zmp.InputError, match="step"):
        ctl.run(np.zeros(2), np.zeros(2), np.ones(4))
    with pytest.raises(zmp.InputError):
        ctl.step([0.0], [0.0, 0.0], [1.0] * 4)


def test_controller_accepts_nan_inputs_with_flags():
    ctl = zmp.MomentumController(zmp.Leg.desktop())
    r = ctl.step([math.nan, 0.0], [0.0, 0.0], [3.0] * 4)
    assert r.ankle_torque == 0.0 and "invalid_joint" in r.flags and not r.law_applied
    r = ctl.step([0.0, 0.0], [0.0, 0.0], [3.0] * 4, k_ref=math.nan)
    assert zmp.Status(r.status) & zmp.Status.INVALID_REFERENCE


def test_rig_errors():
    leg = zmp.Leg.desktop()
    with pytest.raises(zmp.InputError):
        zmp.FixedFootRig(leg, [0.0])
    rig = zmp.FixedFootRig(leg, [0.0, 0.0])
    with pytest.raises(zmp.InputError):
        rig.advance([0.0, math.nan], 0.001)
    with pytest.raises(zmp.InputError):
        rig.advance([0.0, 0.0], -1.0)


@pytest.mark.parametrize("detached", [False, True])
def test_panic_is_a_zmp_error(detached):
    """A Rust panic (with the GIL held or released) is zmp.InternalError, a ZmpError and a
    RuntimeError, never pyo3's PanicException (a BaseException), and the interpreter lives on."""
    code = (
        "import zmp, zmp._zmp as z\n"
        "try:\n"
        f"    z._panic_for_tests(detached={detached})\n"
        "except zmp.ZmpError as e:\n"
        "    print('caught', type(e).__name__, isinstance(e, RuntimeError), e)\n"
        "print('alive', zmp.Leg.desktop().total_mass > 0)\n"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=60)
    assert out.returncode == 0, out.stderr
    assert "caught InternalError True" in out.stdout, out
    assert "deliberate panic for the test suite" in out.stdout
    assert "alive True" in out.stdout
    assert issubclass(zmp.InternalError, zmp.ZmpError)


@pytest.mark.parametrize(
    "substeps, words",
    [
        (0, "from 1 to"),
        (-1, "got -1"),
        (2**64, "got 18446744073709551616"),
        (10**400, "from 1 to"),
        (10**9, "got 1000000000"),
        (1.5, "float"),
        (True, "bool"),
        ("3", "str"),
    ],
)
def test_rig_substeps_out_of_range(substeps, words):
    rig = zmp.FixedFootRig(zmp.Leg.desktop(), [0.1, 0.2])
    before = rig.q.copy()
    with pytest.raises(zmp.InputError, match="substeps") as e:
        rig.advance([0.0, 0.0], 0.001, substeps)
    assert words in str(e.value)
    np.testing.assert_array_equal(rig.q, before)
    rig.advance([0.0, 0.0], 0.001, np.int64(3))  # numpy integers are integers
    rig.advance([0.0, 0.0], 0.001)


@pytest.mark.parametrize("status", [-1, 2**32, 2**70, 1.0])
def test_step_result_status_out_of_range(status):
    with pytest.raises(zmp.InputError, match="status"):
        zmp.StepResult(*([0.0] * 12), status)


@pytest.mark.parametrize(
    "gains, index",
    [([0.0] * 4, 0), ([1.0, -1.0, 1.0, 1.0], 1), ([1.0, 1.0, math.nan, 1.0], 2), ([1.0, 1.0, 1.0, math.inf], 3)],
)
def test_calibration_gain_must_be_positive(gains, index):
    with pytest.raises(zmp.ConfigError, match=rf"calibration_gain\[{index}\].*> 0"):
        zmp.MomentumController(zmp.Leg.desktop(), calibration_gain=gains)
    zmp.MomentumController(zmp.Leg.desktop(), calibration_gain=[0.5, 1.0, 2.0, 1e3])


def test_corner_forces_for_refuses_a_negative_normal_force():
    leg = zmp.Leg.desktop()
    with pytest.raises(zmp.InputError, match=r"normal is -1\b.*>= 0"):
        leg.corner_forces_for(-1.0, 0.0, 0.0)
    with pytest.raises(zmp.InputError, match=r"normal\[2\] is -0.5"):
        leg.corner_forces_for(np.array([1.0, 2.0, -0.5]), 0.0, 0.0)
    np.testing.assert_array_equal(leg.corner_forces_for(0.0, 0.01, 0.0), np.zeros(4))
