"""`zmp.load_model` and `zmp.sim_defaults`: the values the benchmarks against MuJoCo and
Pinocchio build their legs from, checked against the URDF read independently here (with
xml.etree), against the zmp-core chain, and the MJCF of `benches/compare_mujoco.py` against
both (no MuJoCo needed)."""

from __future__ import annotations

import importlib.util
import xml.etree.ElementTree as ET

import numpy as np
import pytest

import zmp
from conftest import ROOT

URDF = ROOT / "models" / "leg.urdf"


def floats(text: str) -> list[float]:
    return [float(v) for v in text.split()]


def lists(x):
    """Tuples (as pythonize gives fixed-size arrays) as lists, recursively."""
    return [lists(v) for v in x] if isinstance(x, (list, tuple)) else x


def lists_in(d):
    """A dict (of lists of dicts) with every tuple a list."""
    if isinstance(d, dict):
        return {k: lists_in(v) for k, v in d.items()}
    if isinstance(d, (list, tuple)) and any(isinstance(v, dict) for v in d):
        return [lists_in(v) for v in d]
    return lists(d)


def urdf_values(path):
    """Masses, COMs, inertias, joint origins and corner origins straight from the XML."""
    robot = ET.parse(path).getroot()
    links = {}
    for link in robot.findall("link"):
        inertial = link.find("inertial")
        if inertial is not None:
            i = inertial.find("inertia").attrib
            links[link.get("name")] = {
                "mass": float(inertial.find("mass").get("value")),
                "com": floats(inertial.find("origin").get("xyz")),
                "inertia": [
                    [float(i["ixx"]), float(i["ixy"]), float(i["ixz"])],
                    [float(i["ixy"]), float(i["iyy"]), float(i["iyz"])],
                    [float(i["ixz"]), float(i["iyz"]), float(i["izz"])],
                ],
            }
    joints = {j.get("name"): j for j in robot.findall("joint")}
    return links, joints


def test_load_model_equals_the_urdf():
    model = lists_in(zmp.load_model(URDF))
    links, joints = urdf_values(URDF)
    assert model["name"] == "desktop_leg"
    assert [b["name"] for b in model["bodies"]] == ["foot", "shank", "upper"]
    for body in model["bodies"]:
        want = links[body["name"]]
        assert body["mass"] == want["mass"]
        assert body["com"] == want["com"]
        assert body["inertia"] == want["inertia"]
    assert [j["name"] for j in model["joints"]] == ["ankle", "knee"]
    for joint in model["joints"]:
        xml = joints[joint["name"]]
        assert joint["origin"] == floats(xml.find("origin").get("xyz"))
        limit = xml.find("limit")
        assert joint["limits"] == [float(limit.get("lower")), float(limit.get("upper"))]
        assert joint["effort"] == float(limit.get("effort"))
        dynamics = xml.find("dynamics")
        assert joint["damping"] == float(dynamics.get("damping"))
        assert joint["friction"] == float(dynamics.get("friction"))
    for k, corner in enumerate(model["corners"]):
        x, y, z = floats(joints[f"corner_{k}_joint"].find("origin").get("xyz"))
        assert corner == [x, y]
        assert z == -model["ankle_height"]
    points = {p["name"]: p for p in model["points"]}
    assert sorted(points) == ["A", "B", "C"]
    for name, point in points.items():
        assert point["body"] == 2
        assert point["offset"] == floats(joints[f"point_{name}_joint"].find("origin").get("xyz"))


def test_load_model_agrees_with_the_chain():
    model = lists_in(zmp.load_model(URDF))
    leg = lists_in(zmp.Leg.from_urdf(URDF).to_dict())
    foot, body0 = leg["foot"], model["bodies"][0]
    assert foot["mass"] == body0["mass"]
    assert foot["com"] == [body0["com"][0], body0["com"][2]]
    assert foot["ankle_height"] == model["ankle_height"]
    s = model["sole"]
    assert foot["sole"] == [s["heel"], s["toe"], s["right"], s["left"]]
    assert foot["corners"] == model["corners"]
    for link, body, joint in zip(leg["links"], model["bodies"][1:], model["joints"]):
        assert link["mass"] == body["mass"]
        assert link["inertia"] == body["inertia"][1][1]
        assert link["com"] == [body["com"][0], body["com"][2]]
        assert link["joint"] == [joint["origin"][0], joint["origin"][2]]


def test_builtin_and_errors(tmp_path):
    assert zmp.load_model("builtin:leg") == zmp.load_model(URDF)
    assert len(zmp.load_model("builtin:leg3")["joints"]) == 3
    with pytest.raises(zmp.ModelError, match="nope.urdf"):
        zmp.load_model(tmp_path / "nope.urdf")
    bad = tmp_path / "cycle.urdf"
    bad.write_text("<robot name='x'><link name='a'/></robot")
    with pytest.raises(zmp.ModelError):
        zmp.load_model(bad)


def test_sim_defaults_run_as_a_scenario():
    sim = zmp.sim_defaults()
    assert sim["ground"]["corner_radius"] > 0 and sim["ground"]["friction"] > 0
    assert sim["dt"] > 0 and sim["substeps"] >= 1 and sim["gravity"] > 0
    # The dict is the [sim] table: it runs unchanged (briefly) and gives the same samples
    # as a scenario that names only the model and the duration.
    sim["duration"] = 0.02
    name = {"name": "defaults"}
    a = zmp.run_scenario({"scenario": name, "sim": sim}, columns=["momentum.true"])
    b = zmp.run_scenario(
        {"scenario": name, "sim": {"model": sim["model"], "duration": 0.02}},
        columns=["momentum.true"],
    )
    assert len(a["samples"]["momentum.true"]) == 20
    np.testing.assert_array_equal(a["samples"]["momentum.true"], b["samples"]["momentum.true"])


def load_compare_mujoco():
    spec = importlib.util.spec_from_file_location(
        "compare_mujoco", ROOT / "benches" / "compare_mujoco.py"
    )
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_the_mujoco_leg_is_built_from_the_model():
    bench = load_compare_mujoco()  # imports without MuJoCo
    model, sim = lists_in(zmp.load_model(URDF)), zmp.sim_defaults()
    root = ET.fromstring(bench.mjcf(model, sim))
    opt = root.find("option")
    assert float(opt.get("timestep")) == sim["dt"] / sim["substeps"]
    assert floats(opt.get("gravity")) == [0.0, 0.0, -sim["gravity"]]
    assert opt.get("integrator") == "implicitfast"
    bodies = {b.get("name"): b for b in root.iter("body")}
    assert list(bodies) == [b["name"] for b in model["bodies"]]
    for spec in model["bodies"]:
        inertial = bodies[spec["name"]].find("inertial")
        assert float(inertial.get("mass")) == spec["mass"]
        assert floats(inertial.get("pos")) == spec["com"]
        i = spec["inertia"]
        assert floats(inertial.get("fullinertia")) == [
            i[0][0], i[1][1], i[2][2], i[0][1], i[0][2], i[1][2]
        ]
    foot = bodies["foot"]
    assert foot.find("freejoint") is not None
    assert floats(foot.get("pos")) == [0.0, 0.0, model["ankle_height"]]
    r, mu = sim["ground"]["corner_radius"], sim["ground"]["friction"]
    spheres = [g for g in foot.findall("geom") if g.get("type") == "sphere"]
    assert len(spheres) == 4
    for geom, (x, y) in zip(spheres, model["corners"]):
        assert float(geom.get("size")) == r
        assert floats(geom.get("pos")) == [x, y, -model["ankle_height"] + r]
        assert floats(geom.get("friction"))[0] == mu
    floor = root.find("worldbody/geom")
    assert floor.get("type") == "plane" and floats(floor.get("friction"))[0] == mu
    for spec, child in zip(model["joints"], [b["name"] for b in model["bodies"][1:]]):
        body = bodies[child]
        assert floats(body.get("pos")) == spec["origin"]
        hinge = body.find("joint")
        assert hinge.get("name") == spec["name"] and floats(hinge.get("axis")) == [0, 1, 0]
        assert floats(hinge.get("range")) == spec["limits"]
        assert float(hinge.get("damping")) == spec["damping"]
        assert float(hinge.get("frictionloss")) == spec["friction"]
    actuators = root.findall("actuator/position")
    assert [a.get("joint") for a in actuators] == [j["name"] for j in model["joints"]]
    for a in actuators:
        assert float(a.get("kp")) == bench.SERVO["kp"] and float(a.get("kv")) == bench.SERVO["kd"]
    # The zmp run's knee servo is the one MuJoCo's actuators copy.
    knee = bench.zmp_scenario(URDF, 1.0)["sim"]["joints"]["knee"]["servo"]
    assert (knee["kp"], knee["kd"], knee["reference"]) == (
        bench.SERVO["kp"], bench.SERVO["kd"], bench.KNEE
    )
