"""`run_scenario(..., mcap=PATH)` by the rules `zmp run -o` follows (docs/outputs.md): never
over the scenario or the model, over an existing file only with `overwrite=True` and only if it
is a finished log, written beside and renamed (a failed or killed run loses nothing), one
writer at a time; and a run whose physics turns non-finite raises SimulationError with its log
kept."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import threading
import time

import pytest

import zmp
from conftest import ROOT

MAGIC = b"\x89MCAP0\r\n"
STAGES = ["locked", "created", "written", "synced", "renamed"]

SCENARIO = """
[scenario]
name = "py-outputs"

[sim]
model = "builtin:leg"
duration = 0.05
"""


def finished(path) -> bool:
    data = path.read_bytes()
    return data.startswith(MAGIC) and data.endswith(MAGIC)


def leftovers(directory) -> list[str]:
    return sorted(p.name for p in directory.iterdir() if ".partial" in p.name or p.name.endswith(".lock"))


def test_never_over_the_scenario_or_the_model(tmp_path):
    scenario = tmp_path / "s.toml"
    urdf = tmp_path / "my.urdf"
    urdf.write_bytes((ROOT / "crates/zmp-sim/models/leg.urdf").read_bytes())
    scenario.write_text(SCENARIO.replace("builtin:leg", "my.urdf"))
    text, model = scenario.read_bytes(), urdf.read_bytes()
    with pytest.raises(zmp.ConfigError, match="is the scenario file of this run"):
        zmp.run_scenario(str(scenario), mcap=str(scenario), overwrite=True)
    os.symlink("s.toml", tmp_path / "link.mcap")
    with pytest.raises(zmp.ConfigError, match="is the scenario file of this run"):
        zmp.run_scenario(scenario, mcap=tmp_path / "link.mcap", overwrite=True)
    with pytest.raises(zmp.ConfigError, match="is the model file of this run"):
        zmp.run_scenario(scenario, mcap=urdf, overwrite=True)
    assert scenario.read_bytes() == text and urdf.read_bytes() == model
    assert leftovers(tmp_path) == []


def test_an_existing_file_is_replaced_only_with_overwrite_and_only_a_finished_log(tmp_path):
    log = tmp_path / "x.mcap"
    log.write_bytes(b"my notes")
    with pytest.raises(zmp.ConfigError, match=r"already exists: refusing to replace it \(overwrite=True"):
        zmp.run_scenario(SCENARIO, mcap=log)
    with pytest.raises(zmp.ConfigError, match="is not a finished MCAP log"):
        zmp.run_scenario(SCENARIO, mcap=log, overwrite=True)
    assert log.read_bytes() == b"my notes"
    log.unlink()
    zmp.run_scenario(SCENARIO, mcap=log, seed=1)
    first = log.read_bytes()
    assert finished(log)
    zmp.run_scenario(SCENARIO, mcap=log, seed=2, overwrite=True)
    assert finished(log) and log.read_bytes() != first
    assert leftovers(tmp_path) == []


def test_a_failed_write_keeps_the_earlier_log_and_leaves_nothing(tmp_path):
    """A write that fails mid-run (the file-size limit, SIGXFSZ ignored, as on a full disk)
    raises FileError naming the file; the earlier log is as it was."""
    log = tmp_path / "x.mcap"
    zmp.run_scenario(SCENARIO, mcap=log)
    earlier = log.read_bytes()
    long = SCENARIO.replace("duration = 0.05", "duration = 60.0")
    code = ("import resource, signal, zmp\n"
            "signal.signal(signal.SIGXFSZ, signal.SIG_IGN)\n"
            "resource.setrlimit(resource.RLIMIT_FSIZE, (200 * 1024, 200 * 1024))\n"
            f"zmp.run_scenario({long!r}, columns=['sim.time'], mcap={str(log)!r}, overwrite=True)\n")
    proc = subprocess.run([sys.executable, "-c", code], cwd=ROOT, capture_output=True, text=True,
                          timeout=600)
    assert proc.returncode == 1, proc.stderr
    assert "FileError" in proc.stderr and "File too large" in proc.stderr, proc.stderr
    assert log.read_bytes() == earlier
    assert leftovers(tmp_path) == []


def test_a_second_writer_of_the_same_log_is_refused(tmp_path):
    """Two threads write one log: the second gets FileError at once, naming this process."""
    log = tmp_path / "same.mcap"
    temp = tmp_path / f"same.mcap.{os.getpid()}.partial"
    seen: list[BaseException] = []

    def second():
        deadline = time.monotonic() + 120
        while not (temp.exists() and temp.stat().st_size > 100_000):
            if time.monotonic() > deadline:
                seen.append(TimeoutError("the first run never got going"))
                break
            time.sleep(0.05)
        try:
            zmp.run_scenario(SCENARIO, mcap=log, overwrite=True)
        except BaseException as e:  # noqa: BLE001 - the test inspects it
            seen.append(e)
        os.kill(os.getpid(), signal.SIGINT)

    previous = signal.signal(signal.SIGINT, signal.default_int_handler)
    try:
        threading.Thread(target=second, daemon=True).start()
        with pytest.raises(KeyboardInterrupt):
            zmp.run_scenario(SCENARIO.replace("duration = 0.05", "duration = 600.0"),
                             columns=["sim.time"], mcap=log)
    finally:
        signal.signal(signal.SIGINT, previous)
    assert len(seen) == 1 and isinstance(seen[0], zmp.FileError), seen
    assert f"another writer (process {os.getpid()}) is writing it now" in str(seen[0])
    assert finished(log)
    assert leftovers(tmp_path) == []


def test_an_interrupted_run_never_replaces_an_earlier_log(tmp_path):
    log = tmp_path / "x.mcap"
    zmp.run_scenario(SCENARIO, mcap=log)
    earlier = log.read_bytes()
    previous = signal.signal(signal.SIGINT, signal.default_int_handler)
    try:
        threading.Timer(1.0, lambda: os.kill(os.getpid(), signal.SIGINT)).start()
        with pytest.raises(KeyboardInterrupt):
            zmp.run_scenario(SCENARIO.replace("duration = 0.05", "duration = 600.0"),
                             columns=["sim.time"], mcap=log, overwrite=True)
    finally:
        signal.signal(signal.SIGINT, previous)
    assert log.read_bytes() == earlier
    kept = tmp_path / f"x.mcap.{os.getpid()}.partial"
    assert finished(kept), "the interrupted run's own log, finished, beside the earlier one"


@pytest.mark.parametrize("stage", STAGES)
def test_a_writer_killed_at_any_stage_loses_nothing(tmp_path, stage):
    log = tmp_path / "x.mcap"
    zmp.run_scenario(SCENARIO, mcap=log, seed=1)
    earlier = log.read_bytes()
    code = (f"import zmp; zmp.run_scenario({SCENARIO!r}, mcap={str(log)!r}, seed=2, "
            "overwrite=True)")
    env = dict(os.environ, ZMP_TEST_KILL_AT=stage)
    proc = subprocess.run([sys.executable, "-c", code], env=env, cwd=ROOT, timeout=600)
    assert proc.returncode == -signal.SIGKILL
    assert finished(log), f"a kill at {stage} left the log unfinished"
    assert (log.read_bytes() == earlier) == (stage != "renamed")
    # The next writer is not blocked by what the killed one left.
    zmp.run_scenario(SCENARIO, mcap=log, seed=3, overwrite=True)
    assert finished(log)


def test_too_large_a_force_is_a_config_error_at_its_key():
    tap = SCENARIO + """
[[sim.disturbances]]
kind = "pulse"
point = "A"
time = 0.01
duration = 0.02
force = [1e308, 0.0, 0.0]
"""
    with pytest.raises(zmp.ConfigError, match=r"sim\.disturbances\.0\.force.*over the bound of 1e6 N"):
        zmp.run_scenario(tap)
