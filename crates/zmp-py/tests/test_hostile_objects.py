"""Python that cannot crash (issue 31, item 4): every conversion from Python objects has a
depth limit and a cycle check (a ConfigError naming the path, where a self-referential or
10,000-deep dict was a SIGSEGV); a bool is no number; a pickled controller carries a version
and a digest and is validated like a fresh one; sweeps are lazy and share the CLI's limits.

The cases that once crashed the interpreter run in a child process, so that a crash fails
its test instead of ending the test run."""

from __future__ import annotations

import math
import subprocess
import sys
import textwrap

import pytest

import zmp


def _child(code: str) -> subprocess.CompletedProcess:
    return subprocess.run(
        [sys.executable, "-c", textwrap.dedent(code)],
        capture_output=True,
        text=True,
        timeout=300,
    )


def _raises_in_child(code: str, error: str, *needles: str) -> None:
    body = textwrap.indent(textwrap.dedent(code).strip(), "    ")
    script = (
        "import sys, zmp\n"
        "try:\n"
        f"{body}\n"
        f"except zmp.{error} as e:\n"
        "    print('RAISED', e)\n"
        "    sys.exit(0)\n"
        "print('NO ERROR')\n"
    )
    out = _child(script)
    assert out.returncode == 0, f"exit {out.returncode}: {out.stderr[-2000:]}"
    assert out.stdout.startswith("RAISED"), out.stdout
    for n in needles:
        assert n in out.stdout, out.stdout


def test_a_self_referential_dict_is_refused_with_its_path():
    _raises_in_child(
        """
        x = {}
        x["a"] = x
        zmp.MomentumController(zmp.Leg.desktop(), fault_detection=x)
        """,
        "ConfigError",
        "`controller.fault_detection.a`",
        "cycle",
    )


def test_a_self_referential_list_in_a_leg_is_refused():
    _raises_in_child(
        """
        d = zmp.Leg.desktop().to_dict()
        loop = []
        loop.append(loop)
        d["links"][0]["com"] = loop
        zmp.Leg.from_dict(d)
        """,
        "ModelError",
        "`links[0].com[0]`",
        "cycle",
    )


def test_a_dict_nested_ten_thousand_deep_is_refused():
    _raises_in_child(
        """
        deep = {}
        node = deep
        for _ in range(10_000):
            node["a"] = {}
            node = node["a"]
        scenario = {
            "scenario": {"name": "deep", "description": "d"},
            "sim": {"model": "builtin:leg", "duration": 0.01, "k_ref": deep},
        }
        zmp.run_scenario(scenario)
        """,
        "ConfigError",
        "`sim.k_ref.a.a.a",
        "nested more than 64 levels",
    )


def test_a_shared_object_is_no_cycle():
    # The same dict twice, side by side: converted (not refused as a cycle).
    thresholds = {"cell_tolerance": 2.0}
    ctl = zmp.MomentumController(zmp.Leg.desktop(), fault_detection=thresholds)
    same = zmp.MomentumController(zmp.Leg.desktop(), fault_detection=dict(thresholds))
    assert ctl.config == same.config


def test_a_bool_is_no_number():
    leg = zmp.Leg.desktop()
    with pytest.raises(zmp.ConfigError, match=r"`controller.gain`: invalid type: boolean"):
        zmp.MomentumController(leg, gain=True)
    # (An untagged enum, True or a table: serde names the key, not the field inside it.)
    with pytest.raises(zmp.ConfigError, match=r"`controller.fault_detection`"):
        zmp.MomentumController(leg, fault_detection={"cell_tolerance": True})
    d = leg.to_dict()
    d["links"][0]["mass"] = True
    with pytest.raises(zmp.ModelError, match=r"`links\[0\].mass`: invalid type: boolean"):
        zmp.Leg.from_dict(d)
    # A bool where a bool is meant still is one.
    assert zmp.MomentumController(leg, fault_detection=True).config["fault_detection"]


def _reduced(ctl):
    ctor, args = ctl.__reduce__()
    return ctor, list(args)


def test_a_pickle_round_trips():
    import pickle

    ctl = zmp.MomentumController(zmp.Leg.desktop(), gain=3.0)
    ctl.step([0.05, 0.0], [0.1, 0.0], [2.5, 2.5, 2.5, 2.5], 0.001)
    back = pickle.loads(pickle.dumps(ctl))
    assert back.config == ctl.config


@pytest.mark.parametrize(
    "edit, needle",
    [
        (lambda a: a[1].__setitem__("gain", 5.0), "digest"),
        (lambda a: a[1].__setitem__("dt", 0.002), "digest"),
        (lambda a: a[2].__setitem__("tangential_force", 0.5), "digest"),
        (lambda a: a[2].__setitem__("tangential_force", math.nan), "not a finite number"),
        (lambda a: a[2].__setitem__("previous_momentum", math.inf), "not a finite number"),
        (lambda a: a.__setitem__(3, 2), "version 2"),
        (lambda a: a.__setitem__(4, a[4] ^ 1), "digest"),
    ],
)
def test_a_tampered_pickle_is_refused(edit, needle):
    ctl = zmp.MomentumController(zmp.Leg.desktop(), gain=3.0)
    ctl.step([0.05, 0.0], [0.1, 0.0], [2.5, 2.5, 2.5, 2.5], 0.001)
    ctor, args = _reduced(ctl)
    ctor(*args)  # untouched: loads
    edit(args)
    with pytest.raises(zmp.ConfigError, match=needle):
        ctor(*args)


def test_a_pickle_without_a_version_is_refused():
    ctor, args = _reduced(zmp.MomentumController(zmp.Leg.desktop()))
    with pytest.raises(TypeError):
        ctor(*args[:3])


def test_the_sweep_limits_are_the_clis():
    assert zmp.SWEEP_LIMITS == {"seeds": 1_000_000, "keys": 32, "points": 1_000_000}
    points = zmp._zmp.sweep_points("momentum-zero", {}, seeds=range(1, 1_000_001))
    assert len(points) == 1_000_000
    assert points[999_999]["seed"] == 1_000_000 and points[-1]["index"] == 999_999
    with pytest.raises(zmp.ConfigError, match="more than 1000000 seeds"):
        zmp._zmp.sweep_points("momentum-zero", {}, seeds=range(0, 1_000_001))
    import itertools

    with pytest.raises(zmp.ConfigError, match="more than 1000000 seeds"):
        zmp._zmp.sweep_points("momentum-zero", {}, seeds=itertools.count())
    with pytest.raises(zmp.ConfigError, match="points, more than 1000000"):
        zmp._zmp.sweep_points(
            "momentum-zero", {"sim.controller.gain": [1.0, 2.0]}, seeds=range(600_000)
        )


def test_a_million_point_sweep_stays_small_before_its_first_row():
    # The peak resident memory (VmHWM) of a child that plans a million points and makes the
    # first (what a worker then runs): the plan is lazy, so it stays far below the 100 MB the
    # issue allows (the plan of a list of a million points took 1.85 GB).
    out = _child(
        """
        import zmp
        points = zmp._zmp.sweep_points("momentum-zero", {}, seeds=range(1, 1_000_001))
        first = next(iter(points))
        assert first["seed"] == 1
        status = open("/proc/self/status").read()
        print(len(points), [l for l in status.splitlines() if l.startswith("VmHWM")][0])
        """
    )
    assert out.returncode == 0, out.stderr[-2000:]
    count, line = out.stdout.split(" ", 1)
    assert count == "1000000"
    kb = int(line.split()[1])
    assert kb < 100_000, line
