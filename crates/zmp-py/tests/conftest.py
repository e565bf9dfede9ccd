"""Shared fixtures: the zmp-core reference (a Rust example fed JSON) and test legs."""

from __future__ import annotations

import json
import math
import os
import subprocess
from pathlib import Path
from typing import Any

import numpy as np
import pytest

import zmp

ROOT = Path(__file__).resolve().parents[3]


def _jsonable(x: Any) -> Any:
    if isinstance(x, np.ndarray):
        return _jsonable(x.tolist())
    if isinstance(x, (list, tuple)):
        return [_jsonable(v) for v in x]
    if isinstance(x, dict):
        return {k: _jsonable(v) for k, v in x.items()}
    if isinstance(x, float) and not math.isfinite(x):
        return "nan" if math.isnan(x) else ("inf" if x > 0 else "-inf")
    return x


def _denull(x: Any) -> Any:
    if x is None:
        return math.nan
    if isinstance(x, list):
        return [_denull(v) for v in x]
    if isinstance(x, dict):
        return {k: _denull(v) for k, v in x.items()}
    return x


@pytest.fixture(scope="session")
def reference():
    """Runs zmp-py's `reference` example (zmp-core called directly) on a dict of inputs and
    returns its outputs, with JSON nulls turned back into NaN. The example is the binary named
    by `ZMP_REFERENCE` (scripts/test passes the one `cargo test --workspace` built from this
    commit, which saves compiling the simulator's dependencies once more for `cargo run -p
    zmp-py`, whose features differ), else `cargo run -p zmp-py --example reference`."""
    env = dict(os.environ)
    built = env.get("ZMP_REFERENCE")
    command = (
        [built]
        if built
        else ["cargo", "run", "--quiet", "-p", "zmp-py", "--example", "reference"]
    )

    def run(inputs: dict) -> dict:
        proc = subprocess.run(
            command,
            cwd=ROOT,
            input=json.dumps(_jsonable(inputs)),
            capture_output=True,
            text=True,
            env=env,
            timeout=900,
        )
        if proc.returncode != 0:
            raise RuntimeError(f"the Rust reference failed ({proc.returncode}):\n{proc.stderr}")
        return _denull(json.loads(proc.stdout))

    return run


def one_link_leg() -> zmp.Leg:
    """A pendulum on an ankle joint (the paper's Fig. 3 rig, made-up numbers)."""
    return zmp.Leg(
        foot={
            "mass": 0.4,
            "com": (0.01, -0.02),
            "ankle_height": 0.03,
            "sole": (-0.06, 0.09, -0.05, 0.05),
            "corners": [(-0.05, 0.04), (-0.05, -0.04), (0.08, 0.04), (0.08, -0.04)],
        },
        links=[{"mass": 0.8, "inertia": 2e-3, "com": (0.005, 0.2), "joint": (0.0, 0.0)}],
        gravity=9.80665,
    )


def three_link_leg() -> zmp.Leg:
    d = zmp.Leg.desktop().to_dict()
    d["links"].append({"mass": 0.2, "inertia": 3e-4, "com": (0.01, 0.05), "joint": (0.0, 0.2)})
    return zmp.Leg.from_dict(d)


LEGS = {"desktop": zmp.Leg.desktop, "one_link": one_link_leg, "three_link": three_link_leg}


@pytest.fixture(params=sorted(LEGS))
def leg_name(request) -> str:
    return request.param


def random_states(leg: zmp.Leg, t: int, seed: int = 1):
    rng = np.random.default_rng(seed)
    n = leg.n_joints
    q = rng.uniform(-0.6, 0.6, (t, n))
    qd = rng.uniform(-2.0, 2.0, (t, n))
    qdd = rng.uniform(-10.0, 10.0, (t, n))
    return q, qd, qdd
