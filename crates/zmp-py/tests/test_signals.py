"""One signal table: the keys of `run_scenario`'s samples, the fields of the MCAP log it
writes, and `zmp.signals` are the same names, derived from zmp-sim's table."""

from __future__ import annotations

import json

import mcap.reader as mcap_reader  # PyPI `mcap` (scripts/test installs it)
import numpy as np

import zmp

SCENARIO = {
    "scenario": {"name": "signals"},
    "sim": {"model": "builtin:leg3", "duration": 0.05},
}


def _leaves(prefix, value, out):
    """The signal table's naming rule: objects join with '.', arrays index with [k]."""
    if isinstance(value, dict):
        for k, v in value.items():
            _leaves(f"{prefix}.{k}", v, out)
    elif isinstance(value, list):
        for i, v in enumerate(value):
            _leaves(f"{prefix}[{i}]", v, out)
    else:
        out[prefix] = float(value)


def test_samples_mcap_fields_and_the_table_agree(tmp_path):
    log = tmp_path / "run.mcap"
    run = zmp.run_scenario(SCENARIO, mcap=log)
    assert run["joint_names"] == ["ankle", "knee", "hip"]
    table = zmp.signals(run["joint_names"])
    paths = [c["path"] for c in table]
    assert len(paths) == len(set(paths))
    # Python columns: exactly the table's paths, in its order.
    assert list(run["samples"]) == paths
    for c in table:
        assert c["unit"] and c["description"] and c["kind"] in ("float", "integer", "boolean")
        assert c["path"] == c["topic"].lstrip("/") + "." + c["field"]
    # MCAP: every message of a table topic, flattened by the same rule, gives the same names
    # and, tick by tick, the same values as the Python columns.
    topics = {c["topic"] for c in table}
    ticks: dict[str, list[dict[str, float]]] = {t: [] for t in topics}
    with open(log, "rb") as f:
        for _, channel, message in mcap_reader.make_reader(f).iter_messages():
            if channel.topic in topics:
                leaves: dict[str, float] = {}
                _leaves(channel.topic.lstrip("/"), json.loads(message.data), leaves)
                ticks[channel.topic].append(leaves)
    names = set()
    for topic, messages in ticks.items():
        assert len(messages) == len(run["samples"]["sim.time"]), topic
        names |= set(messages[0])
        for k in messages[0]:
            logged = np.array([m[k] for m in messages])
            np.testing.assert_array_equal(logged, run["samples"][k], err_msg=k)
    assert names == set(paths)


def test_a_misspelt_or_unknown_joint_gives_no_silent_columns():
    two = [c["path"] for c in zmp.signals(["ankle", "knee"])]
    assert "joints.knee.angle" in two and "joints.hip.angle" not in two
    assert "torques.ankle.applied" in two
