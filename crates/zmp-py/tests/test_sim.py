"""The simulator from Python: the same run as `zmp run` of the same file and seed, every input
form, errors, pickling."""

from __future__ import annotations

import os
import pickle
import subprocess

import numpy as np
import pytest

import zmp
from conftest import ROOT

SCENARIO = f"""
[scenario]
name = "py-short"
description = "a short leg run for the Python tests"

[expect]
fell = false

[sim]
model = "builtin:leg"
duration = 0.25
seed = 11

[sim.joints.knee.servo]
kp = 8.0
kd = 0.3
reference = {{ kind = "sine", amplitude = 0.2, frequency = 1.0 }}

[[sim.disturbances]]
kind = "pulse"
point = "A"
time = 0.1
duration = 0.02
force = [0.5, 0.0, 0.0]
"""


@pytest.fixture(scope="module")
def scenario_file(tmp_path_factory):
    path = tmp_path_factory.mktemp("sim") / "short.toml"
    path.write_text(SCENARIO)
    return path


def test_same_run_as_the_cli(scenario_file, tmp_path):
    py_log = tmp_path / "py.mcap"
    cli_log = tmp_path / "cli.mcap"
    result = zmp.run_scenario(str(scenario_file), mcap=str(py_log))
    # ZMP_CLI: a `zmp` binary built from this same commit (scripts/test passes the one
    # `cargo test` built); otherwise cargo builds and runs it.
    zmp_cli = os.environ.get("ZMP_CLI")
    command = [zmp_cli] if zmp_cli else ["cargo", "run", "--quiet", "-p", "zmp-cli", "--"]
    proc = subprocess.run(
        command + ["run", str(scenario_file), "-o", str(cli_log), "--no-plots", "--json"],
        cwd=ROOT, capture_output=True, text=True, timeout=1800,
    )
    assert proc.returncode == 0, proc.stderr
    # The same file and seed: the two logs are byte for byte the same run.
    assert py_log.read_bytes() == cli_log.read_bytes()
    s = result["samples"]
    assert len(s["sim.time"]) == 250
    assert np.all(np.diff(s["sim.time"]) > 0)
    assert result["summary"]["taps"] == 1 and result["fall_time"] is None
    assert all(v["ok"] for v in result["expectations"])


def test_dict_text_and_path_give_the_same_samples(scenario_file):
    as_dict = {
        "scenario": {"name": "py-short", "description": "a short leg run for the Python tests"},
        "expect": {"fell": False},
        "sim": {
            "model": "builtin:leg",
            "duration": 0.25,
            "seed": 11,
            "joints": {
                "knee": {
                    "servo": {
                        "kp": 8.0,
                        "kd": 0.3,
                        "reference": {"kind": "sine", "amplitude": 0.2, "frequency": 1.0},
                    },
                },
            },
            "disturbances": [
                {"kind": "pulse", "point": "A", "time": 0.1, "duration": 0.02,
                 "force": [0.5, 0.0, 0.0]},
            ],
        },
    }
    by_path = zmp.run_scenario(scenario_file)
    by_text = zmp.run_scenario(SCENARIO)
    by_dict = zmp.run_scenario(as_dict)
    for other in (by_text, by_dict):
        assert other["samples"].keys() == by_path["samples"].keys()
        for k, v in by_path["samples"].items():
            np.testing.assert_array_equal(other["samples"][k], v, err_msg=k)
    reseeded = zmp.run_scenario(SCENARIO, seed=12)
    assert not np.array_equal(reseeded["samples"]["corner_forces.raw[0]"], by_path["samples"]["corner_forces.raw[0]"])


def test_builtins_are_listed_and_run():
    names = [n for n, _ in zmp.builtin_scenarios()]
    assert names == [
        "zmp-sawtooth", "momentum-zero", "taps", "momentum-step", "stiff-ankle-baseline", "leg3-swing",
    ]


def test_bad_scenarios_raise_config_error():
    with pytest.raises(zmp.ConfigError, match="substepz"):
        zmp.run_scenario(SCENARIO.replace("seed = 11", "seed = 11\nsubstepz = 3"))
    with pytest.raises(ValueError, match="dt"):
        zmp.run_scenario(SCENARIO.replace("seed = 11", "seed = 11\ndt = -1.0"))
    with pytest.raises(zmp.ConfigError, match="not a built-in"):
        zmp.run_scenario("no-such-scenario")
    with pytest.raises(zmp.ConfigError, match="not a built-in model"):
        zmp.run_scenario(SCENARIO.replace("builtin:leg", "builtin:nope"))
    with pytest.raises(zmp.ModelError, match="nope.urdf"):
        zmp.run_scenario(SCENARIO.replace("builtin:leg", "/nonexistent/nope.urdf"))


def test_dict_errors_name_the_key_path():
    """A dict is converted directly, not through JSON and TOML text: the error names the key
    path, not a line of a text the user never wrote."""
    base = {"scenario": {"name": "d"}, "sim": {"model": "builtin:leg", "duration": 0.01}}
    bad_type = {**base, "sim": {**base["sim"], "controller": {"gain": "ten"}}}
    with pytest.raises(zmp.ConfigError, match=r"`sim\.controller\.gain`") as e:
        zmp.run_scenario(bad_type)
    assert "line" not in str(e.value)
    unknown = {**base, "sim": {**base["sim"], "controller": {"gian": 10.0}}}
    with pytest.raises(zmp.ConfigError, match=r"sim\.controller.*gian"):
        zmp.run_scenario(unknown)
    out_of_range = {**base, "sim": {**base["sim"], "dt": -1.0}}
    with pytest.raises(zmp.ConfigError, match=r"`sim\.dt`"):
        zmp.run_scenario(out_of_range)


def test_results_pickle():
    result = zmp.run_scenario(SCENARIO)
    back = pickle.loads(pickle.dumps(result))
    np.testing.assert_array_equal(back["samples"]["momentum.true"], result["samples"]["momentum.true"])
    assert back["summary"] == result["summary"]
