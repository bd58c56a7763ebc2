"""IMC to ROS 2 and back without loss (imcgen.tools.ros, with rosbags), and
`imcgen log rosbag`: every corpus message round-trips to the same bytes; a bag
written from a genuine log reads back with the same messages."""

from __future__ import annotations

import gzip
import json
import os
import subprocess
import sys
from functools import cache
from pathlib import Path
from types import ModuleType
from typing import Any

import pytest
from conftest import EDGE_SPEC, IMC_5_4_31, PROJECT_SPEC, ROOT, SHARED
from imcgen.codegen.layout import Layout
from imcgen.spec.loader import load
from imcgen.tools import packages

rosbags = pytest.importorskip("rosbags")

from imcgen.tools.ros import RosConverter, RosError, read_rosbag

CORPUS = ROOT / "conformance" / "corpus"
IDLE = SHARED / "logs" / "lauv-xplore-1" / "20261217" / "082353"


@cache
def converter(spec: Path) -> tuple[RosConverter, ModuleType]:
    imc = packages.package(spec.read_bytes(), path=spec)
    return RosConverter(Layout(load(spec)), imc), imc


def round_trip(conv: RosConverter, data: dict[str, Any]) -> dict[str, Any]:
    """IMC to ROS 2, through its CDR bytes, and back."""
    ros = conv.to_ros(data)
    return conv.from_ros(conv.deserialize(conv.serialize(ros), ros.__msgtype__))


@pytest.mark.parametrize(
    ("spec", "corpus"),
    [(IMC_5_4_31, "IMC-5.4.31"), (EDGE_SPEC, "edge"), (PROJECT_SPEC, "imc")],
    ids=["IMC-5.4.31", "edge", "imc"],
)
def test_every_corpus_message_round_trips_to_the_same_bytes(spec: Path, corpus: str) -> None:
    conv, imc = converter(spec)
    done = 0
    for case in sorted((CORPUS / corpus).glob("*.json")):
        vector = json.loads(case.read_text())
        if vector.get("op") != "decode" or "message" not in vector:
            continue
        packet = case.with_suffix(".bin").read_bytes()
        msg = imc.decode(packet)
        back = round_trip(conv, msg.to_dict())
        assert back == msg.to_dict(), case.name
        again = imc.encode(imc.from_dict(back), byte_order=vector.get("byte_order", "little"))
        assert again == packet, case.name
        done += 1
    assert done > (500 if corpus == "IMC-5.4.31" else 10)


def test_nulls_groups_and_extra_as_ros2_has_them() -> None:
    conv, imc = converter(EDGE_SPEC)
    lay = conv.layout
    # a message with a list of one type, a list of any type and an inline of a set
    listed = [
        (m, f)
        for m in lay.messages
        for f in m.fields
        if f.shape == "list" and f.target is not None and not f.target.nests_messages
    ]
    assert listed
    m, f = listed[0]
    item = {"abbrev": f.target.abbrev if f.target else "", "fields": {}}
    data = {
        "abbrev": m.abbrev,
        "timestamp": 1.5,
        "src": 7,
        "fields": {f.abbrev: [None, item, None]},
    }
    ros = conv.to_ros(data)
    names = conv.ros.names
    assert len(getattr(ros, names.fields[m.abbrev][f.abbrev])) == 1
    assert list(getattr(ros, names.nulls[m.abbrev][f.abbrev])) == [0, 2]
    assert ros.header.src == 7 and ros.header.timestamp == 1.5
    back = round_trip(conv, data)
    canonical = imc.from_dict(data).to_dict()
    assert back == canonical and back["fields"][f.abbrev][1] is not None
    # the header's leftover bytes
    data = {"abbrev": m.abbrev, "fields": {}, "extra": "a1b2"}
    assert bytes(conv.to_ros(data).header.extra) == b"\xa1\xb2"
    assert round_trip(conv, data)["extra"] == "a1b2"


def test_an_any_field_holds_the_inline_bytes() -> None:
    conv, imc = converter(IMC_5_4_31)
    inner = {"abbrev": "EstimatedState", "fields": {"lat": 0.5, "depth": 3.0}}
    data = {"abbrev": "PlanControl", "fields": {"arg": inner, "plan_id": "p\u00e9"}}
    ros = conv.to_ros(data)
    packet = imc.encode(imc.from_dict(inner))
    assert ros.arg.mgid == 350 and bytes(ros.arg.data) == packet[20:-2]
    assert bytes(ros.plan_id) == b"p\xe9"  # plaintext: its bytes (Latin-1 in the JSON)
    assert conv.to_ros({"abbrev": "PlanControl", "fields": {}}).arg.mgid == 0xFFFF
    back = round_trip(conv, data)
    assert back["fields"]["arg"]["fields"]["depth"] == 3.0
    assert back["fields"]["plan_id"] == "p\u00e9"
    # bytes that are no message of that id, a null that holds bytes, an unknown id
    for mgid, raw in ((350, b"\x01\x02"), (0xFFFF, b"\x00"), (4321, b"")):
        ros.arg.mgid = mgid
        ros.arg.data = conv._bytes(raw)
        with pytest.raises(RosError):
            conv.from_ros(ros)
    with pytest.raises(RosError, match="no message"):
        conv.to_ros({"abbrev": "NoSuchThing", "fields": {}})


@pytest.fixture(scope="module")
def env() -> dict[str, str]:
    e = dict(os.environ)
    e["PYTHONPATH"] = str(ROOT / "generator")
    return e


def log(env: dict[str, str], *args: str) -> subprocess.CompletedProcess[str]:
    return subprocess.run(
        [sys.executable, "-m", "imcgen", "log", *args],
        capture_output=True,
        text=True,
        env=env,
        timeout=600,
        check=False,
    )


KEEP = ("EstimatedState", "LogBookEntry", "PlanDB", "EntityInfo", "Announce")


def test_a_rosbag_of_a_genuine_log_reads_back(env: dict[str, str], tmp_path: Path) -> None:
    bag = tmp_path / "bag"
    picks = [x for name in KEEP for x in ("-m", name)]
    r = log(env, "rosbag", str(IDLE), "-o", str(bag), *picks)
    assert r.returncode == 0, r.stderr
    assert (bag / "metadata.yaml").is_file() and list(bag.glob("*.mcap"))
    spec = packages.spec_file(gzip.decompress((IDLE / "IMC.xml.gz").read_bytes()))
    conv, _ = converter(spec)
    # the log's messages, as the reader gives them
    from imcgen.tools.log import reader as lib

    _, reader = lib.open_log(IDLE)
    want = [m.to_dict() for m in reader.messages(message=list(KEEP))]
    assert len(want) > 500
    got = list(read_rosbag(bag, conv))

    # the same messages (a bag is read in time order; the log's timestamps step back)
    def key(m: dict[str, Any]) -> str:
        return json.dumps(m, sort_keys=True)

    assert sorted(key(m) for _, m in got) == sorted(key(m) for m in want)
    topics = {t for t, _ in got}
    assert "/imc/001e/EstimatedState" in topics
    # every connection is typed by the interface's own definition
    from rosbags.rosbag2 import Reader

    with Reader(bag) as rd:
        for c in rd.connections:
            abbrev = c.topic.rpartition("/")[2]
            assert c.msgtype == conv.type_of(abbrev)
            assert c.msgcount == sum(1 for t, _ in got if t == c.topic)
    # a reader with no types of its own reads the bag by the definitions it holds
    from rosbags.highlevel import AnyReader
    from rosbags.typesys import Stores, get_typestore

    seen = 0
    with AnyReader([bag], default_typestore=get_typestore(Stores.EMPTY)) as any_reader:
        for c, _, raw in any_reader.messages():
            msg = any_reader.deserialize(raw, c.msgtype)
            assert conv.from_ros(msg)["abbrev"] == c.topic.rpartition("/")[2]
            seen += 1
    assert seen == len(got)
    # a bag folder that exists is refused in one line
    r = log(env, "rosbag", str(IDLE), "-o", str(bag))
    assert r.returncode == 1 and "already exists" in r.stderr and "Traceback" not in r.stderr


def test_a_corrupt_log_keeps_what_came_before(env: dict[str, str], tmp_path: Path) -> None:
    folder = tmp_path / "corrupt"
    folder.mkdir()
    (folder / "IMC.xml.gz").write_bytes((IDLE / "IMC.xml.gz").read_bytes())
    data = bytearray((IDLE / "Data.lsf.gz").read_bytes())
    mid = len(data) // 2
    data[mid : mid + 200] = bytes(200)
    (folder / "Data.lsf.gz").write_bytes(bytes(data))
    bag = tmp_path / "bag"
    r = log(env, "rosbag", str(folder), "-o", str(bag), "-m", "EstimatedState")
    assert r.returncode == 3, r.stderr  # read in part, as log export says it
    last = r.stderr.strip().splitlines()[-1]
    assert "corrupt gzip" in last and "Traceback" not in r.stderr
    spec = packages.spec_file(gzip.decompress((IDLE / "IMC.xml.gz").read_bytes()))
    conv, _ = converter(spec)
    got = list(read_rosbag(bag, conv))
    assert 100 < len(got) < 838  # some of the log's 838 EstimatedState, not all
