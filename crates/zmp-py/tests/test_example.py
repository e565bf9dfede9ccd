"""The example script runs with a non-interactive backend and tracks K_ref."""

from __future__ import annotations

import os
import re
import subprocess
import sys

from conftest import ROOT


def test_momentum_step_example(tmp_path):
    out = tmp_path / "k.png"
    env = dict(os.environ, MPLBACKEND="Agg")
    proc = subprocess.run(
        [sys.executable, str(ROOT / "examples" / "momentum_step.py"), "--out", str(out)],
        capture_output=True, text=True, env=env, timeout=300,
    )
    assert proc.returncode == 0, proc.stderr
    assert out.stat().st_size > 10_000
    err = float(re.search(r"<= ([0-9.e+-]+) N m s", proc.stdout).group(1))
    assert err < 0.1 * 0.005
