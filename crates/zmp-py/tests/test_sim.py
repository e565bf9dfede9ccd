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
        "long-stand", "sensor-faults",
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


def with_sim(extra: str) -> str:
    """SCENARIO with `extra` lines added to its [sim] table."""
    return SCENARIO.replace("seed = 11", "seed = 11\n" + extra)


@pytest.mark.parametrize("change, key", [
    ("duration = 1e9", "sim.duration"),
    ("duration = 1e300", "sim.duration"),
    ("dt = 1e-300", "sim.dt"),
    ("substeps = 1000000", "sim.substeps"),
])
def test_too_long_a_run_is_a_config_error(change, key):
    """It aborted the interpreter allocating 376 TB, raised PanicException ("capacity
    overflow") or hung."""
    text = SCENARIO.replace("duration = 0.25", change) if change.startswith("duration") else with_sim(change)
    with pytest.raises(zmp.ConfigError, match=rf"`{key}`.*over the limit of 100000000"):
        zmp.run_scenario(text)


def test_a_run_of_no_tick_is_a_config_error():
    """`dt = 100` with a short duration ran no tick and passed every expectation."""
    with pytest.raises(zmp.ConfigError, match=r"`sim\.dt`.*no tick"):
        zmp.run_scenario(with_sim("dt = 100.0"))


def test_max_steps_moves_the_limit():
    # 250 ticks × 4 substeps = 1000 physics steps.
    with pytest.raises(zmp.ConfigError, match="over the limit of 999"):
        zmp.run_scenario(SCENARIO, max_steps=999)
    assert len(zmp.run_scenario(SCENARIO, max_steps=1000)["samples"]["sim.time"]) == 250


@pytest.mark.parametrize("keyword, value", [
    ("seed", -1), ("seed", 2**64), ("seed", 1.5), ("seed", "3"),
    ("every", 0), ("every", -2), ("every", 2**70),
    ("max_steps", 0), ("max_steps", -1), ("max_steps", 2**64),
])
def test_out_of_range_counts_are_config_errors(keyword, value):
    """A negative or too large seed raised OverflowError."""
    with pytest.raises(zmp.ConfigError, match=rf"`{keyword}` must be an integer"):
        zmp.run_scenario(SCENARIO, **{keyword: value})


def test_columns_and_decimation():
    full = zmp.run_scenario(SCENARIO)
    part = zmp.run_scenario(SCENARIO, columns=["sim.time", "joints.knee.angle"], every=10)
    assert list(part["samples"]) == ["sim.time", "joints.knee.angle"]
    for k, v in part["samples"].items():
        assert len(v) == 25
        np.testing.assert_array_equal(v, full["samples"][k][::10], err_msg=k)
    # The summary is over every tick whatever is returned.
    assert part["summary"] == full["summary"]
    assert len(zmp.run_scenario(SCENARIO, every=1000)["samples"]["sim.time"]) == 1
    with pytest.raises(zmp.InputError, match=r"no column `joints\.hip\.angle`.*joints\.knee\.angle"):
        zmp.run_scenario(SCENARIO, columns=["joints.hip.angle"])


def test_memory_is_documented():
    doc = zmp.run_scenario.__doc__
    assert "**Memory**" in doc and "8 bytes per column per kept tick" in doc


def test_ctrl_c_interrupts_a_long_run(tmp_path):
    """A 600 s run (about a minute) stops at SIGINT and raises KeyboardInterrupt, the log
    finished."""
    import signal
    import threading
    import time

    sent = []

    def interrupt():
        time.sleep(0.5)
        sent.append(time.monotonic())
        os.kill(os.getpid(), signal.SIGINT)

    log = tmp_path / "stopped.mcap"
    # Python's own SIGINT handler, as a terminal's Ctrl-C finds it (pytest started from a
    # process that ignores SIGINT, a background job of a non-interactive shell, inherits the
    # ignoring); the previous one is put back after.
    previous = signal.signal(signal.SIGINT, signal.default_int_handler)
    try:
        threading.Thread(target=interrupt, daemon=True).start()
        with pytest.raises(KeyboardInterrupt):
            zmp.run_scenario(SCENARIO.replace("duration = 0.25", "duration = 600.0"),
                             columns=["sim.time"], mcap=str(log))
    finally:
        signal.signal(signal.SIGINT, previous)
    latency = time.monotonic() - sent[0]
    # 10 ms between looks for a signal; the margin is for a loaded machine.
    assert latency < 0.5, f"{latency:.3f} s from SIGINT to KeyboardInterrupt"
    assert log.stat().st_size > 0
