"""Typing: `mypy --strict` accepts a realistic user script and the example scripts and refuses
what the types must refuse; `stubtest` finds the stubs equal to the native module; every
`zmp.types` TypedDict matches the dicts zmp returns on several scenarios; `zmp.Status` has
zmp-core's flags and bits.

mypy runs with `--python-version 3.10`, the oldest Python the package supports
(`requires-python`), so the stubs are checked as that version reads them.
"""

from __future__ import annotations

import pickle
import re
import subprocess
import sys
import typing
from pathlib import Path
from typing import Any

import numpy as np
import pytest

import zmp
import zmp._zmp as native
from conftest import ROOT
from zmp import types as zt

HERE = Path(__file__).resolve().parent
TYPING = HERE / "typing"
#: The Python example scripts the issue names (crates/zmp-py/examples) and the repository's
#: (examples/momentum_step.py): all of them must pass `mypy --strict`.
EXAMPLES = sorted((ROOT / "crates" / "zmp-py" / "examples").glob("*.py")) + sorted(
    (ROOT / "examples").glob("*.py")
)


@pytest.fixture(scope="module")
def mypy_cache(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """One mypy cache for this module's runs (numpy's stubs are read once), outside the tree."""
    return tmp_path_factory.mktemp("mypy-cache")


def mypy(cache: Path, *args: str) -> subprocess.CompletedProcess[str]:
    return subprocess.run(
        [
            sys.executable, "-m", "mypy", "--strict", "--python-version", "3.10",
            "--cache-dir", str(cache), "--no-color-output", "--show-error-codes", *args,
        ],
        cwd=ROOT, capture_output=True, text=True, timeout=900,
    )


def test_mypy_strict_accepts_the_package_the_user_script_and_the_examples(mypy_cache):
    assert EXAMPLES, "no example script found to type-check"
    files = [str(TYPING / "user_script.py"), *map(str, EXAMPLES)]
    # The installed package itself (its stubs' overloads, the TypedDicts), then the scripts.
    for args in (["-p", "zmp"], files):
        proc = mypy(mypy_cache, *args)
        assert proc.returncode == 0, proc.stdout + proc.stderr
        assert "Success: no issues found" in proc.stdout


def test_the_user_script_runs():
    proc = subprocess.run(
        [sys.executable, str(TYPING / "user_script.py")],
        capture_output=True, text=True, timeout=600,
    )
    assert proc.returncode == 0, proc.stderr
    assert re.search(r"^status <Status\.UNLOADED: 4>$", proc.stdout, re.M), proc.stdout
    assert re.search(r"^ticks 300$", proc.stdout, re.M), proc.stdout


def test_mypy_strict_refuses_what_the_types_refuse(mypy_cache):
    """Each `# E: <code>` line of typing/negative.py is an error of that code, and nothing
    else is."""
    path = TYPING / "negative.py"
    expected = {
        (i, m.group(1))
        for i, line in enumerate(path.read_text().splitlines(), start=1)
        if (m := re.search(r"# E: ([a-z-]+)$", line))
    }
    assert len(expected) >= 10
    proc = mypy(mypy_cache, str(path))
    assert proc.returncode == 1, proc.stdout + proc.stderr
    found = {
        (int(m.group(1)), m.group(2))
        for m in re.finditer(r"^[^:\n]*negative\.py:(\d+): error: .*\[([a-z-]+)\]$", proc.stdout, re.M)
    }
    assert found == expected, proc.stdout


def test_stubtest_finds_the_stubs_equal_to_the_module(mypy_cache):
    """`python -m mypy.stubtest zmp`: every name, signature and type of the stubs against the
    built module, with the allowlist of pyo3's artefacts (each entry says why; stubtest also
    fails on an entry that is no longer needed)."""
    allowlist = TYPING / "stubtest-allowlist.txt"
    proc = subprocess.run(
        [
            sys.executable, "-m", "mypy.stubtest", "zmp", "--allowlist", str(allowlist),
        ],
        cwd=HERE, capture_output=True, text=True, timeout=900,
    )
    assert proc.returncode == 0, proc.stdout + proc.stderr
    for line in allowlist.read_text().splitlines():
        if line.strip() and not line.startswith("#"):
            assert "#" in line, f"allowlist entry without its reason: {line}"


# --- zmp.Status ----------------------------------------------------------------------------


def test_status_members_are_zmp_cores_flags():
    members = {m.name: m.value for m in zmp.Status.__members__.values() if m.value}
    rust = {name.upper(): bit for name, bit in native.STATUS_FLAGS}
    assert members == rust
    assert zmp.Status.OK == 0 and len(rust) == 25
    assert all(bin(bit).count("1") == 1 for bit in rust.values())


def test_status_is_an_int_flag_and_step_result_status_is_one():
    leg = zmp.Leg.desktop()
    r = zmp.MomentumController(leg).step([0.0, 0.0], [0.0, 0.0], [0.0, 0.0, 0.0, 0.0])
    assert type(r.status) is zmp.Status and isinstance(r.status, int)
    assert r.status == zmp.Status.UNLOADED == 4 and r.status & 4
    assert r.to_dict()["status"] is not None and type(r.to_dict()["status"]) is zmp.Status
    assert pickle.loads(pickle.dumps(r.status)) is zmp.Status.UNLOADED
    # Bits without a flag are kept, as zmp-core keeps them.
    assert int(zmp.Status(1 << 15 | 1)) == (1 << 15 | 1)


# --- the TypedDicts against the dicts zmp returns ---------------------------------------


def conforms(value: Any, tp: Any, where: str) -> None:
    """Raises AssertionError naming `where` unless `value` has type `tp` (a TypedDict, a
    Union/Optional, Literal, List, Tuple, Dict, an ndarray type, or a class)."""
    origin, args = typing.get_origin(tp), typing.get_args(tp)
    if tp is Any:
        return
    if typing.is_typeddict(tp):
        assert type(value) is dict, f"{where}: {type(value).__name__}, not a dict"
        hints = typing.get_type_hints(tp)
        keys = set(value)
        assert tp.__required_keys__ <= keys, f"{where}: missing {tp.__required_keys__ - keys}"
        assert keys <= set(hints), f"{where}: keys {keys - set(hints)} not in {tp.__name__}"
        for k in keys:
            conforms(value[k], hints[k], f"{where}[{k!r}]")
        return
    if origin is typing.Union:
        errors = []
        for member in args:
            try:
                conforms(value, member, where)
                return
            except AssertionError as e:
                errors.append(str(e))
        raise AssertionError(f"{where}: {value!r} is none of {args}: {errors}")
    if origin is typing.Literal:
        assert value in args, f"{where}: {value!r} not in {args}"
        return
    if origin is list:
        assert type(value) is list, f"{where}: {type(value).__name__}, not a list"
        for i, v in enumerate(value):
            conforms(v, args[0], f"{where}[{i}]")
        return
    if origin is tuple:
        assert type(value) is tuple and len(value) == len(args), f"{where}: {value!r}"
        for i, (v, a) in enumerate(zip(value, args)):
            conforms(v, a, f"{where}[{i}]")
        return
    if origin is dict:
        assert type(value) is dict, f"{where}: {type(value).__name__}, not a dict"
        for k, v in value.items():
            conforms(k, args[0], f"{where} key")
            conforms(v, args[1], f"{where}[{k!r}]")
        return
    if origin is np.ndarray:
        assert isinstance(value, np.ndarray), f"{where}: {type(value).__name__}, not an array"
        (scalar,) = typing.get_args(args[1])
        if scalar is not Any:
            assert value.dtype == np.dtype(scalar), f"{where}: dtype {value.dtype}"
        return
    if tp is float:
        assert type(value) is float, f"{where}: {value!r} is not a float"
        return
    if tp is int:
        assert type(value) is int, f"{where}: {value!r} is not an int"
        return
    if tp is type(None):
        assert value is None, f"{where}: {value!r} is not None"
        return
    assert isinstance(value, tp), f"{where}: {value!r} is not a {tp}"


LEG = {"model": "builtin:leg", "seed": 3}
KNEE = {"knee": {"servo": {"kp": 8.0, "kd": 0.3}}}
SCENARIOS = {
    # A tap (disturbance events), the default sensors, expectations that hold.
    "tap": {
        "scenario": {"name": "typed-tap"},
        "expect": {"fell": False, "min_taps_survived": 0},
        "sim": {
            **LEG, "duration": 0.3, "joints": KNEE,
            "disturbances": [
                {"kind": "pulse", "point": "A", "time": 0.1, "duration": 0.02, "force": [0.5, 0.0, 0.0]}
            ],
        },
    },
    # Injected faults with detection (fault events), a tight torque limit (saturation events).
    "faults": {
        "scenario": {"name": "typed-faults"},
        "sim": {
            **LEG, "duration": 0.4, "joints": KNEE,
            "controller": {"gain": 10.0, "fault_detection": True, "torque_limit": 0.01},
            "faults": [
                {"kind": "cell_dead", "cell": 1, "start": 0.1, "end": 0.2},
                {"kind": "encoder_stale", "joint": "knee", "start": 0.25, "end": 0.3},
            ],
        },
    },
    # A shove that topples the leg (a fall event, `fall_time`), an expectation that fails.
    "fall": {
        "scenario": {"name": "typed-fall"},
        "expect": {"fell": False},
        "sim": {
            **LEG, "duration": 1.5, "joints": KNEE,
            "disturbances": [
                {"kind": "pulse", "point": "A", "time": 0.05, "duration": 0.1, "force": [30.0, 0.0, 0.0]}
            ],
        },
    },
    # The one-joint pendulum rig: other joints, other columns.
    "pendulum": {"scenario": {"name": "typed-pendulum"}, "sim": {"model": "builtin:pendulum", "duration": 0.1}},
}


@pytest.fixture(scope="module")
def runs() -> dict[str, Any]:
    return {name: zmp.run_scenario(s) for name, s in SCENARIOS.items()}


def test_run_scenario_results_are_run_results(runs):
    kinds = set()
    for name, run in runs.items():
        conforms(run, zt.RunResult, name)
        kinds |= {e["kind"] for e in run["events"]}
        samples = run["samples"]
        assert samples["sim.status"].dtype == np.uint32 and samples["sim.fallen"].dtype == np.bool_
        others = {k for k, v in samples.items() if v.dtype != np.float64}
        assert others == {"sim.status", "sim.fallen"}, name
    # Every kind of event was seen, so every member of the Event union was checked.
    assert kinds >= {
        "disturbance_start", "disturbance_end", "fault_start", "fault_end", "saturation_start", "fall"
    }, kinds
    assert runs["fall"]["fall_time"] is not None and runs["fall"]["samples"]["sim.fallen"][-1]
    assert not all(v["ok"] for v in runs["fall"]["expectations"])
    # The status column decodes to zmp.Status members (the faults run flags its faults).
    bits = np.bitwise_or.reduce(runs["faults"]["samples"]["sim.status"])
    assert zmp.Status.CELL1_EXCLUDED in zmp.Status(int(bits)), zmp.Status(int(bits))


def test_signals_and_builtin_scenarios_are_typed(runs):
    for run in runs.values():
        conforms(zmp.signals(run["joint_names"]), typing.List[zt.Signal], "signals")
    conforms(native.builtin_scenarios(), typing.List[typing.Tuple[str, str]], "builtin_scenarios")


def test_leg_controller_and_rig_dicts_are_typed():
    from conftest import one_link_leg, three_link_leg

    for leg in (zmp.Leg.desktop(), one_link_leg(), three_link_leg()):
        params = leg.to_dict()
        conforms(params, zt.LegParams, "to_dict")
        n = leg.n_joints
        conforms(leg.forward_kinematics(np.zeros(n), np.zeros(n)), zt.Kinematics, "fk")
        conforms(leg.forward_kinematics(np.zeros((5, n))), zt.Kinematics, "fk batch")
        rig = zmp.FixedFootRig(leg, np.zeros(n))
        conforms(rig.read(), zt.RigReading, "read")
    leg = zmp.Leg.desktop()
    configs = [
        {},
        {"tangential_force": "zero"},
        {"tangential_force": "model", "estimator": {}},
        {"posture": {}, "observer": {"rate": 20.0}, "fault_detection": True},
        {"fault_detection": {"stale_time": 0.02}, "posture": {"x_ref": 0.01, "rate": 2.0}},
    ]
    for kw in configs:
        ctl = zmp.MomentumController(leg, **kw)
        conforms(ctl.config, zt.ControllerConfig, f"config {kw}")
        r = ctl.step([0.1, 0.0], [0.0, 0.0], [2.5, 2.5, 2.5, 2.5])
        conforms(r.to_dict(), zt.StepDict, "to_dict")
        run = ctl.run(np.zeros((4, 2)), np.zeros((4, 2)), np.full((4, 4), 2.5))
        conforms(run, zt.ControllerRun, "run")
    # Each optional part's TypedDict was seen with every key it declares.
    full = zmp.MomentumController(leg, **configs[3], estimator={}).config
    for key, td in (("posture", zt.PostureConfig), ("estimator", zt.EstimatorConfig),
                    ("observer", zt.ObserverConfig), ("fault_detection", zt.FaultConfig)):
        assert set(full[key]) == set(typing.get_type_hints(td)), key


def test_the_sweep_row_is_the_summary_and_its_own_keys():
    """A real row of `zmp.sweep` is a `SweepRow` plus the swept keys."""
    hints = typing.get_type_hints(zt.SweepRow)
    assert set(hints) == set(typing.get_type_hints(zt.Summary)) | {"index", "seed", "expectations_ok"}
    grid = {"sim.duration": [0.05], "sim.controller.gain": [5.0, 10.0]}
    rows = zmp.sweep("momentum-zero", grid, seeds=[1])
    assert len(rows) == 2
    for i, row in enumerate(rows):
        swept = {k: v for k, v in row.items() if k in grid}
        assert set(swept) == set(grid), row.keys()
        conforms({k: v for k, v in row.items() if k not in grid}, zt.SweepRow, f"row {i}")
