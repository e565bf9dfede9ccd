"""Every batch method reads its arrays row by row whatever their memory layout: C and Fortran
order, strided rows, a column slice of a wider array, reversed (negative strides) and
non-native byte order all give the row-by-row result of the one-state form, exactly. Arrays
that do not hold real numbers (bool, complex, object, text) are refused, naming the argument.

The batch methods are enumerated from the type stub (every method with an ``ArrayLike``
parameter; test_package.py checks the stub against the runtime classes), so that a new
method must be added to SPEC below to pass."""

from __future__ import annotations

import ast
from pathlib import Path

import numpy as np
import pytest

import zmp
from conftest import LEGS

STUB = Path(zmp.__file__).with_name("_zmp.pyi")
if not STUB.exists():  # an installed copy: the stub of the checkout
    STUB = Path(__file__).resolve().parents[1] / "python" / "zmp" / "_zmp.pyi"

T = 9

# The argument kinds of each batch method, in order: "q" joint angles (T, n) in rad, "v" joint
# rates/accelerations/torques (T, n), "p2" a point (T, 2), "f4" corner forces (T, 4), "s" a
# (T,) series, "pos" a (T,) series of positive values (normal forces).
SPEC = {
    ("Leg", "forward_kinematics"): ["q", "v", "v"],
    ("Leg", "center_of_mass"): ["q"],
    ("Leg", "linear_momentum"): ["q", "v"],
    ("Leg", "angular_momentum"): ["q", "v"],
    ("Leg", "angular_momentum_about"): ["q", "v", "p2"],
    ("Leg", "gravity_moment"): ["q"],
    ("Leg", "ground_reaction"): ["q", "v", "v"],
    ("Leg", "zmp"): ["q", "v", "v"],
    ("Leg", "momentum_and_zmp"): ["q", "v", "v"],
    ("Leg", "center_of_pressure"): ["f4"],
    ("Leg", "corner_forces_for"): ["pos", "s", "s"],
    ("Leg", "ankle_torque"): ["s", "s", "pos"],
    ("Leg", "ankle_torque_for_point_p"): ["s", "s", "pos"],
    ("Leg", "zmp_for_ankle_torque"): ["s", "s", "pos"],
    ("Leg", "inverse_dynamics"): ["q", "v", "v"],
    ("Leg", "forward_dynamics"): ["q", "v", "v"],
    ("MomentumController", "run"): ["q", "v", "f4", "s", "v"],
}
# Methods with ArrayLike parameters that take one state only (checked with 1-D layouts).
SINGLE = {
    ("MomentumController", "step"): ["q", "v", "f4", "v"],
    ("FixedFootRig", "__new__"): ["q", "v", "v"],
    ("FixedFootRig", "advance"): ["v"],
}


#: The stub's (zmp.types') aliases of array arguments.
ARRAY_TYPES = ("ArrayLike", "Scalars", "State", "Trajectory")


def stub_methods():
    """(class, method) -> number of array parameters (annotated with one of ARRAY_TYPES), from
    the stub; of an overloaded method, the most any of its overloads has."""
    tree = ast.parse(STUB.read_text())
    found = {}
    for cls in (n for n in tree.body if isinstance(n, ast.ClassDef)):
        for fn in (n for n in cls.body if isinstance(n, ast.FunctionDef)):
            args = fn.args.args + fn.args.kwonlyargs
            arrays = [
                a for a in args
                if a.annotation is not None
                and any(t in ast.unparse(a.annotation) for t in ARRAY_TYPES)
            ]
            if arrays:
                key = (cls.name, fn.name)
                found[key] = max(found.get(key, 0), len(arrays))
    return found


def test_spec_covers_every_batch_method_of_the_stub():
    found = stub_methods()
    assert set(found) == set(SPEC) | set(SINGLE)
    for key, kinds in {**SPEC, **SINGLE}.items():
        assert found[key] == len(kinds), key


def base_arrays(leg, kinds, t, seed=7):
    """C-contiguous float64 arrays, one per kind, with distinct values everywhere."""
    rng = np.random.default_rng(seed)
    n = leg.n_joints
    shapes = {"q": (t, n), "v": (t, n), "p2": (t, 2), "f4": (t, 4), "s": (t,), "pos": (t,)}
    out = []
    for k in kinds:
        a = rng.uniform(-0.6, 0.6, shapes[k])
        if k == "v":
            a *= 5.0
        if k == "p2":
            a = a * 0.1 + np.array([0.0, -0.2])
        if k == "f4":
            a = np.abs(a) * 8.0 + 0.5
        if k == "pos":
            a = np.abs(a) * 20.0 + 1.0
        if k == "s":
            a *= 0.1
        out.append(np.ascontiguousarray(a))
    return out


def _strided_rows(a):
    b = np.zeros((2 * a.shape[0],) + a.shape[1:])
    b[::2] = a
    b[1::2] = 99.0
    return b[::2]


def _column_slice(a):
    if a.ndim == 1:
        w = np.full((a.shape[0], 3), 99.0)
        w[:, 1] = a
        return w[:, 1]
    w = np.full((a.shape[0], a.shape[1] + 3), 99.0)
    w[:, 1 : 1 + a.shape[1]] = a
    return w[:, 1 : 1 + a.shape[1]]


def _swapped(a):
    return a.astype(a.dtype.newbyteorder())


LAYOUTS = {
    "C": lambda a: a.copy(order="C"),
    "F": np.asfortranarray,
    "transposed": lambda a: np.ascontiguousarray(a.T).T,
    "strided_rows": _strided_rows,
    "column_slice": _column_slice,
    "reversed_rows": lambda a: a[::-1].copy()[::-1],
    "reversed_columns": lambda a: a[..., ::-1].copy()[..., ::-1],
    "reversed_F": lambda a: np.asfortranarray(a[::-1])[::-1],
    "byteswapped": _swapped,
    "byteswapped_F": lambda a: np.asfortranarray(_swapped(a)),
}


def test_layouts_keep_values_and_are_what_they_say():
    a = np.arange(12.0).reshape(4, 3)
    for name, make in LAYOUTS.items():
        b = make(a)
        np.testing.assert_array_equal(b, a)
        assert b.shape == a.shape
    assert LAYOUTS["F"](a).flags.f_contiguous and not LAYOUTS["F"](a).flags.c_contiguous
    assert LAYOUTS["reversed_rows"](a).strides[0] < 0
    assert LAYOUTS["reversed_columns"](a).strides[1] < 0
    assert not LAYOUTS["byteswapped"](a).dtype.isnative
    assert not LAYOUTS["column_slice"](a).flags.contiguous


def call(leg, key, args):
    cls, method = key
    if cls == "Leg":
        return getattr(leg, method)(*args)
    ctl = zmp.MomentumController(leg)
    return getattr(ctl, method)(*args)


def rowwise(leg, key, arrays):
    """The method applied to each row (one-state form), stacked; a fresh controller steps."""
    cls, method = key
    t = len(arrays[0])
    if cls == "MomentumController":
        ctl = zmp.MomentumController(leg)
        steps = [ctl.step(arrays[0][i], arrays[1][i], arrays[2][i], float(arrays[3][i])) for i in range(t)]
        out = {k: np.array([s.to_dict()[k] for s in steps]) for k in steps[0].to_dict() if k != "flags"}
        return out
    rows = [getattr(leg, method)(*(a[i] if a.ndim > 1 else float(a[i]) for a in arrays)) for i in range(t)]
    if isinstance(rows[0], dict):
        return {k: np.array([r[k] for r in rows]) for k in rows[0]}
    if isinstance(rows[0], tuple):  # several results per sample: a tuple of (T,) arrays
        return tuple(np.array(col) for col in zip(*rows))
    return np.array(rows)


def assert_same(got, want, label):
    if isinstance(want, dict):
        assert set(got) == set(want), label
        for k in want:
            np.testing.assert_array_equal(np.asarray(got[k], dtype=float), want[k], err_msg=f"{label}: {k}")
    elif isinstance(want, tuple):
        assert isinstance(got, tuple) and len(got) == len(want), label
        for j, (g, w) in enumerate(zip(got, want)):
            np.testing.assert_array_equal(g, w, err_msg=f"{label}: result {j}")
    else:
        np.testing.assert_array_equal(got, want, err_msg=label)


@pytest.mark.parametrize("key", sorted(SPEC), ids=lambda k: f"{k[0]}.{k[1]}")
@pytest.mark.parametrize("leg_name", sorted(LEGS))
def test_every_layout_gives_the_row_by_row_result(key, leg_name):
    leg = LEGS[leg_name]()
    arrays = base_arrays(leg, SPEC[key], T)
    want = rowwise(leg, key, arrays)
    for name, make in LAYOUTS.items():
        got = call(leg, key, [make(a) for a in arrays])
        assert_same(got, want, f"{key[1]} with {name} arrays")
    # Layouts mixed across the arguments of one call.
    names = list(LAYOUTS)
    for shift in range(len(names)):
        mixed = [LAYOUTS[names[(shift + j) % len(names)]](a) for j, a in enumerate(arrays)]
        assert_same(call(leg, key, mixed), want, f"{key[1]} with mixed layouts {shift}")


def test_fortran_order_gravity_moment_regression():
    """The issue's case: a (T, 2) array built column-wise is Fortran-ordered."""
    leg = zmp.Leg.desktop()
    ankle, knee = np.linspace(-0.3, 0.3, 50), np.linspace(0.5, -0.1, 50)
    q = np.vstack([ankle, knee]).T
    assert q.flags.f_contiguous and not q.flags.c_contiguous
    want = np.array([leg.gravity_moment([a, k]) for a, k in zip(ankle, knee)])
    np.testing.assert_array_equal(leg.gravity_moment(q), want)


@pytest.mark.parametrize("key", sorted(SPEC), ids=lambda k: f"{k[0]}.{k[1]}")
def test_chunked_batches_equal_small_batches(key):
    """A batch long enough to run in chunks (interpreter released, signals checked between
    chunks) equals the same rows computed in small batches, in Fortran order too."""
    leg = zmp.Leg.desktop()
    t = 3 * 4096 + 17
    arrays = base_arrays(leg, SPEC[key], t, seed=11)
    if key[0] == "MomentumController":
        ctl = zmp.MomentumController(leg)
        parts = [ctl.run(*(a[i : i + 1000] for a in arrays)) for i in range(0, t, 1000)]
        want = {k: np.concatenate([p[k] for p in parts]) for k in parts[0]}
    else:
        f = getattr(leg, key[1])
        parts = [f(*(a[i : i + 1000] for a in arrays)) for i in range(0, t, 1000)]
        if isinstance(parts[0], dict):
            want = {k: np.concatenate([p[k] for p in parts]) for k in parts[0]}
        elif isinstance(parts[0], tuple):
            want = tuple(np.concatenate(col) for col in zip(*parts))
        else:
            want = np.concatenate(parts)
    assert_same(call(leg, key, arrays), want, f"{key[1]} chunked")
    assert_same(call(leg, key, [np.asfortranarray(a) for a in arrays]), want, f"{key[1]} chunked F")


ONE_D = {k: v for k, v in LAYOUTS.items() if k in ("C", "strided_rows", "reversed_rows", "byteswapped", "column_slice")}


def test_single_state_methods_take_any_1d_layout():
    leg = LEGS["three_link"]()
    q, qd, f = (a[0] for a in base_arrays(leg, ["q", "v", "f4"], 1))
    want = zmp.MomentumController(leg).step(q.tolist(), qd.tolist(), f.tolist()).to_dict()
    rig_want = zmp.FixedFootRig(leg, q.tolist(), qd.tolist())
    rig_want.advance(qd.tolist(), 0.01, 4)
    for name, make in ONE_D.items():
        lay = [make(a) for a in (q, qd, f)]
        got = zmp.MomentumController(leg).step(*lay).to_dict()
        assert got == want, name
        rig = zmp.FixedFootRig(leg, lay[0], lay[1])
        rig.advance(lay[1], 0.01, 4)
        np.testing.assert_array_equal(rig.q, rig_want.q, err_msg=name)
        np.testing.assert_array_equal(rig.qd, rig_want.qd, err_msg=name)


NOT_REAL = {
    "bool array": lambda a: a > 0,
    "complex array": lambda a: a + 0j,
    "object array": lambda a: a.astype(object),
    "string array": lambda a: a.astype(str),
    "bytes array": lambda a: a.astype("S8"),
    "list of bools": lambda a: (a > 0).tolist(),
    "list of complex": lambda a: (a + 1j).tolist(),
    "list of strings": lambda a: [str(v) for v in a.ravel()],
}


@pytest.mark.parametrize("kind", sorted(NOT_REAL))
@pytest.mark.parametrize("key", sorted(SPEC), ids=lambda k: f"{k[0]}.{k[1]}")
def test_arrays_of_non_real_values_are_refused(key, kind):
    leg = zmp.Leg.desktop()
    arrays = base_arrays(leg, SPEC[key], 4)
    for j in range(len(arrays)):
        bad = list(arrays)
        bad[j] = NOT_REAL[kind](arrays[j])
        with pytest.raises(zmp.InputError, match="real numbers|must be a number"):
            call(leg, key, bad)


@pytest.mark.parametrize(
    "value", [True, np.bool_(True), 1j, np.complex128(1.0), "1.0", [True, False], (1.0, 2j)]
)
def test_scalars_that_are_not_real_are_refused(value):
    leg = zmp.Leg.desktop()
    with pytest.raises(zmp.InputError, match="tangential"):
        leg.ankle_torque(0.01, value, 10.0)
    with pytest.raises(zmp.InputError, match=r"\bq\b"):
        leg.gravity_moment([value, 0.0] if not isinstance(value, (list, tuple)) else value)


def test_refusal_names_the_argument_and_dtype():
    leg = zmp.Leg.desktop()
    with pytest.raises(zmp.InputError, match=r"corner_forces must hold real numbers.*complex128"):
        leg.center_of_pressure(np.ones((3, 4)) + 1j)
    with pytest.raises(zmp.InputError, match=r"qd must hold real numbers.*bool"):
        leg.zmp(np.zeros((3, 2)), np.zeros((3, 2), dtype=bool))
    with pytest.raises(zmp.InputError, match=r"corner_forces must hold real numbers"):
        zmp.MomentumController(leg).run(np.zeros((3, 2)), np.zeros((3, 2)), np.ones((3, 4), dtype=object))
    # Integers and other float widths are real numbers, converted exactly.
    q = np.array([[1, 0], [0, 1]], dtype=np.int16)
    np.testing.assert_array_equal(leg.gravity_moment(q), leg.gravity_moment(q.astype(float)))
    np.testing.assert_array_equal(leg.gravity_moment(q.astype(np.float32)), leg.gravity_moment(q.astype(float)))
