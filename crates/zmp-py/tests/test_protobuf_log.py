"""The protobuf log read by an independent decoder: the `mcap-protobuf-support` package
(protobuf's own message classes built from the FileDescriptorSet in each schema record) decodes
every message of a run logged with ``encoding="protobuf"``, and each equals the JSON log of
the same run field by field, every float bit for bit; ``[output] encoding`` in the scenario
does the same; a bad encoding name is a ConfigError."""

from __future__ import annotations

import json
import math
import struct
from typing import Any, Dict, List, Tuple

import pytest
from mcap.reader import make_reader
from mcap_protobuf.decoder import DecoderFactory

import zmp

SCENARIO = """
[scenario]
name = "py-protobuf"

[sim]
model = "builtin:leg"
duration = 0.3
seed = 5

[[sim.disturbances]]
kind = "pulse"
point = "A"
time = 0.1
duration = 0.02
force = [0.5, 0.0, 0.0]
"""

TIME_TYPES = ("google.protobuf.Timestamp", "google.protobuf.Duration")


def _json_messages(path) -> Dict[str, List[Tuple[int, Any]]]:
    out: Dict[str, List[Tuple[int, Any]]] = {}
    with open(path, "rb") as f:
        reader = make_reader(f)
        for schema, channel, message in reader.iter_messages():
            assert channel.message_encoding == "json" and schema.encoding == "jsonschema"
            out.setdefault(channel.topic, []).append((message.log_time, json.loads(message.data)))
    return out


def _proto_messages(path) -> Dict[str, List[Tuple[int, Any]]]:
    out: Dict[str, List[Tuple[int, Any]]] = {}
    with open(path, "rb") as f:
        reader = make_reader(f, decoder_factories=[DecoderFactory()])
        for schema, channel, message, decoded in reader.iter_decoded_messages():
            assert channel.message_encoding == "protobuf" and schema.encoding == "protobuf"
            assert decoded.DESCRIPTOR.full_name == schema.name
            out.setdefault(channel.topic, []).append((message.log_time, decoded))
    return out


def _same(j: Any, p: Any, at: str) -> None:
    """The JSON value `j` equals the protobuf value `p`: objects field by field (the message
    has exactly the JSON's fields; times as sec/nsec), floats bit for bit (a JSON null is a
    NaN), integers, enums, booleans and strings equal."""
    if isinstance(j, dict):
        name = p.DESCRIPTOR.full_name
        if name in TIME_TYPES:
            assert (j["sec"], j["nsec"]) == (p.seconds, p.nanos), at
            return
        assert sorted(f.name for f in p.DESCRIPTOR.fields) == sorted(j), f"{at}: {name}"
        for key, value in j.items():
            _same(value, getattr(p, key), f"{at}.{key}")
    elif isinstance(j, list):
        assert len(j) == len(p), at
        for i, (a, b) in enumerate(zip(j, p)):
            _same(a, b, f"{at}[{i}]")
    elif j is None:
        assert isinstance(p, float) and math.isnan(p), at
    elif isinstance(j, bool):
        assert p is j, at
    elif isinstance(j, float):
        assert struct.pack("<d", j) == struct.pack("<d", p), f"{at}: {j!r} vs {p!r}"
    else:
        assert type(p) is type(j) and p == j, f"{at}: {j!r} vs {p!r}"


def _compare(json_log, proto_log) -> Dict[str, int]:
    a, b = _json_messages(json_log), _proto_messages(proto_log)
    assert sorted(a) == sorted(b)
    counts = {}
    for topic, messages in a.items():
        assert len(messages) == len(b[topic]), topic
        for i, ((t, j), (u, p)) in enumerate(zip(messages, b[topic])):
            assert t == u, f"{topic} {i}"
            _same(j, p, f"{topic}[{i}]")
        counts[topic] = len(messages)
    return counts


def test_an_independent_decoder_reads_the_protobuf_log(tmp_path):
    json_log, proto_log = tmp_path / "run.json.mcap", tmp_path / "run.proto.mcap"
    zmp.run_scenario(SCENARIO, mcap=str(json_log))
    zmp.run_scenario(SCENARIO, mcap=str(proto_log), encoding="protobuf")
    counts = _compare(json_log, proto_log)
    # Every channel of the run, each with messages: 300 ticks on the analysis channels, the
    # views at 100 Hz, the tap's two events, the URDF once.
    assert counts["/joints"] == 300 and counts["/controller_status"] == 300
    assert counts["/tf"] == 30 and counts["/joint_states"] == 30
    assert counts["/events"] >= 2 and counts["/robot_description"] == 1
    assert all(n > 0 for n in counts.values()), counts
    assert proto_log.stat().st_size < json_log.stat().st_size
    # The metadata names the encoding.
    with open(proto_log, "rb") as f:
        meta = {m.name: m.metadata for m in make_reader(f).iter_metadata()}
    assert meta["zmp"]["encoding"] == "protobuf"


def test_the_scenario_key_chooses_protobuf(tmp_path):
    json_log, proto_log = tmp_path / "a.mcap", tmp_path / "b.mcap"
    zmp.run_scenario(SCENARIO, mcap=str(json_log))
    zmp.run_scenario(SCENARIO + '\n[output]\nencoding = "protobuf"\n', mcap=str(proto_log))
    _compare(json_log, proto_log)


def test_an_unknown_encoding_is_a_config_error(tmp_path):
    with pytest.raises(zmp.ConfigError, match="unknown log encoding `cbor`"):
        zmp.run_scenario(SCENARIO, mcap=str(tmp_path / "x.mcap"), encoding="cbor")
    with pytest.raises(zmp.ConfigError, match="output.encoding"):
        zmp.run_scenario(SCENARIO + '\n[output]\nencoding = "cbor"\n')
