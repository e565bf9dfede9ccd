"""`zmp.sweep` (issue 13, item 3): the rows of a serial sweep equal those of a process pool and
of a Dask cluster of two worker processes, and the real `zmp sweep` binary's CSV, read back
with the csv module, equals them cell for cell."""

from __future__ import annotations

import csv
import json
import os
import subprocess
from concurrent.futures import ProcessPoolExecutor

import pytest

import zmp
from conftest import ROOT

SCENARIO = """
[scenario]
name = "py-sweep"
description = "a short leg run for the sweep tests"

[expect]
fell = false

[sim]
model = "builtin:leg"
duration = 0.1
seed = 11

[sim.joints.knee.servo]
kp = 8.0
kd = 0.3
reference = { kind = "sine", amplitude = 0.2, frequency = 1.0 }

[[sim.disturbances]]
kind = "pulse"
point = "A"
time = 0.05
duration = 0.02
force = [0.5, 0.0, 0.0]
"""

# 2 keys x 2 values x 2 seeds; one value holds commas (an array).
GRID = {
    "sim.controller.gain": [5.0, 20.0],
    "sim.disturbances.0.force": [[0.5, 0.0, 0.0], [2.0, 0.0, 0.0]],
}
SEEDS = [1, 2]


@pytest.fixture(scope="module")
def scenario_file(tmp_path_factory):
    path = tmp_path_factory.mktemp("sweep") / "sweep.toml"
    path.write_text(SCENARIO)
    return path


@pytest.fixture(scope="module")
def serial(scenario_file):
    return zmp.sweep(str(scenario_file), GRID, seeds=SEEDS)


def test_serial_rows_in_grid_order(serial):
    assert len(serial) == 8
    first = list(serial[0])
    assert first[:4] == ["index", "seed", "sim.controller.gain", "sim.disturbances.0.force"]
    assert first[-1] == "expectations_ok"
    for i, row in enumerate(serial):
        assert list(row) == first
        assert row["index"] == i
        assert row["seed"] == SEEDS[i % 2]
        assert row["sim.controller.gain"] == GRID["sim.controller.gain"][i // 4]
        assert row["sim.disturbances.0.force"] == GRID["sim.disturbances.0.force"][(i // 2) % 2]
        assert row["taps"] == 1 and row["max_abs_k_error"] > 0
    # The seed (noisy default sensors) and the values change the runs.
    figures = first[4:]
    assert [serial[0][f] for f in figures] != [serial[1][f] for f in figures]
    assert serial[0]["max_abs_k_error"] != serial[2]["max_abs_k_error"]


def test_a_process_pool_gives_the_serial_rows(scenario_file, serial):
    with ProcessPoolExecutor(2) as pool:
        assert zmp.sweep(str(scenario_file), GRID, seeds=SEEDS, executor=pool) == serial


def test_a_dask_cluster_of_two_worker_processes_gives_the_serial_rows(scenario_file, serial):
    # dask from PyPI: scripts/test installs it (no skip if it is missing: the test fails).
    from dask import distributed

    with distributed.LocalCluster(
        n_workers=2, threads_per_worker=1, processes=True, dashboard_address=":0"
    ) as cluster, distributed.Client(cluster) as client:
        rows = zmp.sweep(str(scenario_file), GRID, seeds=SEEDS, executor=client.get_executor())
        workers = client.run(os.getpid)
    assert len(set(workers.values())) == 2
    assert rows == serial


def _cell(value):
    """A row's value as `zmp sweep` writes it: empty for None, true/false, numbers that read
    back to the same float, arrays as JSON."""
    if value is None:
        return ""
    if isinstance(value, bool):
        return "true" if value else "false"
    return value


def _same(cell: str, value) -> bool:
    if value is None or isinstance(value, bool):
        return cell == _cell(value)
    if isinstance(value, (list, dict)):
        return json.loads(cell) == value
    if isinstance(value, int):
        return cell == str(value)
    if isinstance(value, float):
        return float(cell) == value
    return cell == value


def test_the_cli_csv_equals_the_rows_cell_for_cell(scenario_file, serial, tmp_path):
    # ZMP_CLI: a `zmp` binary built from this same commit (scripts/test sets it).
    zmp_cli = os.environ.get("ZMP_CLI")
    command = [zmp_cli] if zmp_cli else ["cargo", "run", "--quiet", "-p", "zmp-cli", "--"]
    out = tmp_path / "rows.csv"
    proc = subprocess.run(
        command
        + [
            "sweep", str(scenario_file),
            "--set", "sim.controller.gain=5.0,20.0",
            "--set", "sim.disturbances.0.force=[0.5, 0.0, 0.0],[2.0, 0.0, 0.0]",
            "--seeds", "1,2", "-j", "2", "-o", str(out),
        ],
        cwd=ROOT, capture_output=True, text=True, timeout=1800,
    )
    assert proc.returncode == 0, proc.stderr
    with out.open(newline="") as f:
        reader = csv.reader(f)
        header = next(reader)
        rows = list(reader)
    assert header == list(serial[0])
    assert len(rows) == 8
    for cells, row in zip(rows, serial):
        for name, cell in zip(header, cells):
            assert _same(cell, row[name]), (name, cell, row[name])


def test_bad_values_are_refused_before_anything_runs(scenario_file):
    with pytest.raises(zmp.ConfigError, match=r"sim\.dt=-1"):
        zmp.sweep(str(scenario_file), {"sim.dt": [0.001, -1.0]})
    with pytest.raises(zmp.ConfigError, match="seed"):
        zmp.sweep(str(scenario_file), {"sim.dt": [0.001]}, seeds=[-1])
    with pytest.raises(zmp.ConfigError, match="not a str"):
        zmp.sweep(str(scenario_file), {"sim.controller.gain": "5,10"})
