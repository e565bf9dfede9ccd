"""`zmp.to_dataframe`: zmp's results as pandas DataFrames; a clear ImportError without pandas.

scripts/test installs pandas, so these run there; without pandas the pandas tests are skipped
with a loud reason (pytest's summary shows it), and the ImportError test runs in every case.
"""

from __future__ import annotations

import subprocess
import sys

import numpy as np
import pytest

import zmp

SCENARIO = {"scenario": {"name": "frame"}, "sim": {"model": "builtin:leg", "duration": 0.05}}


def _pandas():
    try:
        import pandas
    except ImportError:
        pytest.skip(
            "SKIPPED LOUDLY: pandas is not installed, to_dataframe was NOT tested "
            "(scripts/test installs it)"
        )
    return pandas


def test_run_scenario_as_a_dataframe():
    pd = _pandas()
    run = zmp.run_scenario(SCENARIO, columns=["sim.time", "momentum.true", "sim.status", "sim.fallen"])
    df = zmp.to_dataframe(run)
    assert isinstance(df, pd.DataFrame)
    assert list(df.columns) == ["sim.time", "momentum.true", "sim.status", "sim.fallen"]
    assert len(df) == run["summary"]["ticks"] == 50
    assert df["sim.status"].dtype == np.uint32 and df["sim.fallen"].dtype == np.bool_
    np.testing.assert_array_equal(df["momentum.true"].to_numpy(), run["samples"]["momentum.true"])
    assert df.attrs["summary"] == run["summary"] and df.attrs["joint_names"] == ["ankle", "knee"]
    # A copy: changing the frame leaves the result alone.
    df.loc[0, "momentum.true"] = 123.0
    assert run["samples"]["momentum.true"][0] != 123.0


def test_controller_run_and_rows_as_dataframes():
    pd = _pandas()
    leg = zmp.Leg.desktop()
    run = zmp.MomentumController(leg).run(np.zeros((7, 2)), np.zeros((7, 2)), np.full((7, 4), 2.5))
    df = zmp.to_dataframe(run)
    assert list(df.columns) == list(run) and len(df) == 7 and df["status"].dtype == np.uint32
    rows = [{"index": 0, "seed": 1, "gain": 5.0}, {"index": 1, "seed": 1, "gain": 10.0}]
    frame = zmp.to_dataframe(rows)
    assert isinstance(frame, pd.DataFrame) and list(frame["gain"]) == [5.0, 10.0]


def test_bad_input_is_a_clear_error():
    _pandas()
    with pytest.raises(ValueError, match="different lengths"):
        zmp.to_dataframe({"a": np.zeros(3), "b": np.zeros(4)})
    with pytest.raises(ValueError, match="1-D"):
        zmp.to_dataframe({"a": np.zeros((3, 2))})
    with pytest.raises(TypeError, match="not int"):
        zmp.to_dataframe(3)  # type: ignore[arg-type]
    with pytest.raises(TypeError, match="list of dicts"):
        zmp.to_dataframe([1, 2])  # type: ignore[list-item]


def test_without_pandas_the_error_says_what_to_install():
    """pandas hidden from the import system (a None in sys.modules), in a fresh interpreter."""
    code = (
        "import sys; sys.modules['pandas'] = None\n"
        "import numpy as np, zmp\n"
        "try:\n"
        "    zmp.to_dataframe({'a': np.zeros(2)})\n"
        "except ImportError as e:\n"
        "    print('ImportError:', e)\n"
    )
    proc = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120)
    assert proc.returncode == 0, proc.stderr
    assert "ImportError: zmp.to_dataframe needs pandas" in proc.stdout
    assert "pip install pandas" in proc.stdout
