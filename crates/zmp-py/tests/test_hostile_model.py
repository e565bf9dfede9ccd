"""Hostile URDFs (issue 10, defects 1, 2 and 10): `zmp.Leg.from_urdf` raises
`zmp.ModelError` naming the problem, in bounded time; it does not kill the interpreter (a
cyclic URDF grew memory without bound, one nested 20,000 deep segfaulted).

Each call runs in a child interpreter, so that a crash fails the test instead of ending the
test run."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pytest

LEG = Path(__file__).resolve().parents[2] / "zmp-sim" / "models" / "leg.urdf"

CALL = """
import sys, zmp
try:
    zmp.Leg.from_urdf(sys.argv[1])
except zmp.ZmpError as e:
    print(type(e).__name__, e, sep=": ")
else:
    print("loaded")
"""


def from_urdf(path: Path) -> str:
    """What `zmp.Leg.from_urdf(path)` ends with in a child interpreter (within 30 s)."""
    done = subprocess.run(
        [sys.executable, "-c", CALL, str(path)],
        capture_output=True,
        text=True,
        timeout=30,
    )
    assert done.returncode == 0, f"the interpreter died ({done.returncode}): {done.stderr}"
    return done.stdout.strip()


def cyclic() -> str:
    joint = (
        '<joint name="spin" type="revolute"><parent link="upper"/><child link="upper"/>'
        '<axis xyz="0 1 0"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>'
    )
    return LEG.read_text().replace("</robot>", joint + "</robot>")


def deep() -> str:
    return '<robot name="deep">' + "<a>" * 20_000 + "</a>" * 20_000 + "</robot>"


@pytest.mark.parametrize(
    ("text", "says"),
    [
        (cyclic, "joint `spin` connects link `upper` to itself"),
        (deep, "elements nested more than 64 deep"),
    ],
    ids=["cycle", "deep"],
)
def test_hostile_urdf_is_a_model_error(tmp_path, text, says):
    path = tmp_path / "hostile.urdf"
    path.write_text(text())
    out = from_urdf(path)
    assert out.startswith("ModelError: "), out
    assert says in out


def test_a_directory_is_not_a_regular_file(tmp_path):
    out = from_urdf(tmp_path)
    assert out == f"ModelError: model file {tmp_path}: not a regular file (a directory)"


def test_the_leg_still_loads():
    assert from_urdf(LEG) == "loaded"
