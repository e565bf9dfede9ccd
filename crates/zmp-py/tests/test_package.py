"""The package: stubs and py.typed ship, stubs match the module, everything is documented."""

from __future__ import annotations

import ast
from pathlib import Path

import numpy as np

import zmp
import zmp._zmp as native

PKG = Path(zmp.__file__).parent


def test_stubs_and_py_typed_ship():
    assert (PKG / "py.typed").exists()
    assert (PKG / "_zmp.pyi").exists()


def _stub_names():
    tree = ast.parse((PKG / "_zmp.pyi").read_text())
    out = {}
    for node in tree.body:
        if isinstance(node, ast.ClassDef):
            out[node.name] = {
                n.name if isinstance(n, ast.FunctionDef) else n.target.id
                for n in node.body
                if isinstance(n, ast.FunctionDef)
                or (isinstance(n, ast.AnnAssign) and isinstance(n.target, ast.Name))
            }
        elif isinstance(node, ast.AnnAssign) and isinstance(node.target, ast.Name):
            out[node.target.id] = None
        elif isinstance(node, ast.FunctionDef):
            out[node.name] = None
    return out


def test_stubs_match_the_module():
    stubs = _stub_names()
    public = {n for n in dir(native) if not n.startswith("_")} | {"__version__"}
    assert set(stubs) == public
    for cls, members in stubs.items():
        if members is None:
            continue
        obj = getattr(native, cls)
        runtime = {m for m in dir(obj) if not m.startswith("_")}
        if isinstance(obj, type) and issubclass(obj, BaseException):
            continue
        # Dunder methods (`__len__`, `__iter__`) are protocol, not public members.
        assert {m for m in members if not m.startswith("_")} == runtime, cls


def test_everything_is_documented():
    for name in zmp.__all__:
        obj = getattr(zmp, name)
        if isinstance(obj, type):
            assert obj.__doc__, name
            if issubclass(obj, BaseException) or obj is zmp.Status:
                continue
            for m in vars(obj):
                if not m.startswith("_"):
                    assert getattr(obj, m).__doc__, f"{name}.{m}"
    for m in ("zmp", "angular_momentum", "center_of_pressure", "ankle_torque"):
        doc = getattr(zmp.Leg, m).__doc__
        assert "eq" in doc or "Section" in doc, m
    assert "eq. 14" in zmp.MomentumController.__doc__


def test_lists_numbers_and_arrays_agree():
    leg = zmp.Leg.desktop()
    q, qd = [0.1, -0.3], [0.5, 2]
    a = leg.angular_momentum(q, qd)
    assert a == leg.angular_momentum(np.array(q), np.array(qd, float))
    assert a == leg.angular_momentum(tuple(q), tuple(qd))
    assert a == leg.angular_momentum(np.array([q]), np.array([qd]))[0]
    assert leg.ankle_torque(0.01, 0, 10) == leg.ankle_torque(np.float64(0.01), np.array(0.0), 10.0)


def test_from_urdf():
    from conftest import ROOT

    leg = zmp.Leg.from_urdf(ROOT / "models" / "leg.urdf")
    assert leg == zmp.Leg.desktop()  # the simulator's loader gives zmp-core's DESKTOP_LEG
    pendulum = zmp.Leg.from_urdf(str(ROOT / "models" / "pendulum.urdf"))
    assert pendulum.n_joints == 1 and pendulum.total_mass > 0


def test_missing_urdf_raises_model_error(tmp_path):
    import pytest

    missing = tmp_path / "nope.urdf"
    with pytest.raises(zmp.ModelError, match="nope.urdf"):
        zmp.Leg.from_urdf(missing)
    bad = tmp_path / "bad.urdf"
    bad.write_text("<robot name='x'><link name='a'/></robot")
    with pytest.raises(zmp.ModelError):
        zmp.Leg.from_urdf(bad)


def test_wheel_metadata_and_licences():
    """The installed distribution: PEP 639 licence metadata, the licence texts byte for byte
    the repository's, the typing classifier, the readme, Python >= 3.10."""
    from importlib import metadata

    from conftest import ROOT

    meta = metadata.metadata("zmp")
    assert meta["License-Expression"] == "MIT OR Apache-2.0"
    assert sorted(meta.get_all("License-File") or []) == ["LICENSE-APACHE", "LICENSE-MIT"]
    classifiers = meta.get_all("Classifier") or []
    assert "Typing :: Typed" in classifiers
    assert not [c for c in classifiers if c.startswith("License ::")]  # PEP 639: the expression
    assert meta["Requires-Python"] == ">=3.10"
    assert "zmp.types" in (meta.get_payload() or "")  # the readme is the long description
    files = {f.name: f for f in metadata.distribution("zmp").files or [] if "licenses" in str(f)}
    for name in ("LICENSE-MIT", "LICENSE-APACHE"):
        assert name in files, sorted(files)
        assert files[name].locate().read_bytes() == (ROOT / name).read_bytes()
    for module in ("_status.py", "types.py", "_dataframe.py", "py.typed", "_zmp.pyi"):
        assert (PKG / module).exists(), module
