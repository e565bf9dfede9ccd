"""Each line marked `# E: <code>` must be an error of that mypy code (tests/test_typing.py
checks that mypy --strict reports exactly these, line by line): what the types must refuse."""

from __future__ import annotations

import zmp
from zmp.types import RunResult

leg = zmp.Leg.desktop()
flag = zmp.Status.NOT_A_FLAG  # E: attr-defined
name: str = leg.angular_momentum([0.1, 0.2], [0.0, 0.0])  # E: assignment
one: float = leg.angular_momentum([[0.1, 0.2]], [[0.0, 0.0]])  # E: assignment
torque: str = leg.ankle_torque(0.01, 0.0, 10.0)  # E: assignment
run: RunResult = zmp.run_scenario("taps")
figure = run["summary"]["not_a_figure"]  # E: typeddict-item
taps: str = run["summary"]["taps"]  # E: assignment
status: str = zmp.MomentumController(leg).step([0, 0], [0, 0], [1, 1, 1, 1]).status  # E: assignment
zmp.MomentumController(leg, tangential_force="sideways")  # E: arg-type
zmp.MomentumController(leg, posture={"x_ref": "front"})  # E: arg-type
zmp.Leg({"mass": 1.0}, [])  # E: typeddict-item
config = zmp.MomentumController(leg).config["gian"]  # E: typeddict-item
seed: int = run["metadata"]["seed"]  # E: assignment
result = zmp.MomentumController(leg).step([0, 0], [0, 0], [1, 1, 1, 1])
result.ankle_torque = 1.0  # E: misc
result.status = zmp.Status.OK  # E: misc
