"""`imcgen log mcap`: a genuine log as MCAP, read back with mcap's own reader: counts
per channel equal `imcgen log info`'s, every schema is valid JSON Schema and every
payload validates against its channel's schema, LocationFix where WGS-84 puts it,
foxglove.Log from LogBookEntry, the spec attached."""

from __future__ import annotations

import gzip
import json
import math
import os
import subprocess
import sys
from collections import Counter
from pathlib import Path
from typing import Any

import pytest
from conftest import ROOT, SHARED
from imcgen.tools.log import geodesy

mcap_reader = pytest.importorskip("mcap.reader")
jsonschema = pytest.importorskip("jsonschema")

IDLE = SHARED / "logs" / "lauv-xplore-1" / "20261217" / "082353"
ROWS = SHARED / "logs" / "lauv-xplore-1" / "20261217" / "082435_rows"


def log(*args: str) -> subprocess.CompletedProcess[str]:
    env = dict(os.environ, PYTHONPATH=str(ROOT / "generator"))
    return subprocess.run(
        [sys.executable, "-m", "imcgen", "log", *args],
        capture_output=True,
        text=True,
        env=env,
        timeout=600,
        check=False,
    )


def read(path: Path) -> tuple[Any, list[tuple[Any, Any, Any]]]:
    with path.open("rb") as f:
        r = mcap_reader.make_reader(f)
        summary = r.get_summary()
        rows = list(r.iter_messages())
        attachments = list(r.iter_attachments())
        metadata = list(r.iter_metadata())
    return (summary, attachments, metadata), rows


def validate(rows: list[tuple[Any, Any, Any]], every: int = 1) -> int:
    """Each schema checked as JSON Schema, each `every`th payload of each channel
    validated against it; the count validated."""
    validators: dict[int, Any] = {}
    seen: Counter[int] = Counter()
    done = 0
    for schema, channel, message in rows:
        assert schema.encoding == "jsonschema" and channel.message_encoding == "json"
        v = validators.get(schema.id)
        if v is None:
            doc = json.loads(schema.data)
            jsonschema.Draft202012Validator.check_schema(doc)
            v = validators[schema.id] = jsonschema.Draft202012Validator(doc)
        if seen[channel.id] % every == 0:
            v.validate(json.loads(message.data))
            done += 1
        seen[channel.id] += 1
    return done


KEEP = ("EstimatedState", "LogBookEntry", "EntityInfo", "Announce", "PlanControlState")


def test_an_mcap_of_a_genuine_log(tmp_path: Path) -> None:
    out = tmp_path / "idle.mcap"
    picks = [x for name in KEEP for x in ("-m", name)]
    r = log("mcap", str(IDLE), "-o", str(out), *picks)
    assert r.returncode == 0, r.stderr
    (summary, attachments, metadata), rows = read(out)
    info = json.loads(log("info", "--json", str(IDLE)).stdout)
    # a channel per message type and source; the counts are the log's
    by_message: Counter[str] = Counter()
    by_topic: Counter[str] = Counter()
    for _, channel, _ in rows:
        by_topic[channel.topic] += 1
        if "message" in channel.metadata:
            by_message[channel.metadata["message"]] += 1
    assert dict(by_message) == {k: v for k, v in info["counts"].items() if k in KEEP}
    assert by_topic["/imc/001e/fix"] == by_topic["/imc/001e/EstimatedState"] > 800
    # LogBookEntry comes from many entities: a channel each, named by its label
    books = {t: n for t, n in by_topic.items() if t.startswith("/imc/001e/LogBookEntry/")}
    assert by_topic["/imc/001e/log"] == sum(books.values()) > 0
    assert "/imc/001e/LogBookEntry/Plan_Engine" in books
    assert summary.statistics.message_count == len(rows)
    assert {c.topic for c in summary.channels.values()} == set(by_topic)
    # every payload valid against its schema; the Foxglove ones by name
    assert validate(rows) == len(rows)
    names = {s.name for s in summary.schemas.values()}
    assert {
        "foxglove.LocationFix",
        "foxglove.FrameTransform",
        "foxglove.Log",
        "imc.EstimatedState",
    } <= names
    assert by_topic["/imc/001e/tf"] == by_topic["/imc/001e/EstimatedState"]
    assert by_topic["/imc/001e/pose"] == by_topic["/imc/001e/EstimatedState"]
    assert "foxglove.PoseInFrame" in names
    # the spec attached, its name and MD5 as metadata
    xml = gzip.decompress((IDLE / "IMC.xml.gz").read_bytes())
    assert [(a.name, a.data) for a in attachments] == [("IMC.xml", xml)]
    (meta,) = metadata
    assert meta.name == "imc" and meta.metadata["spec_md5"] == "22407368013bd2a0edb929a3c736d20d"
    # log time is the IMC timestamp; the payload the canonical JSON
    for _, channel, message in rows:
        if channel.topic.endswith("/EstimatedState"):
            data = json.loads(message.data)
            assert message.log_time == round(data["timestamp"] * 1e9)
            assert set(data) >= {"abbrev", "timestamp", "src", "fields"}
    # foxglove.Log levels from LogBookEntry types
    levels = {0: 2, 1: 3, 2: 4, 3: 5, 4: 1}
    entries = [
        json.loads(m.data) for _, c, m in rows if c.metadata.get("message") == "LogBookEntry"
    ]
    logs = [json.loads(m.data) for _, c, m in rows if c.topic.endswith("/log")]
    assert [e["level"] for e in logs] == [levels[e["fields"]["type"]] for e in entries]
    assert [e["message"] for e in logs] == [e["fields"]["text"] for e in entries]


def test_location_fix_is_where_wgs84_puts_it(tmp_path: Path) -> None:
    out = tmp_path / "rows.mcap"
    r = log("mcap", str(ROWS), "-o", str(out), "-m", "EstimatedState", "--compression", "lz4")
    assert r.returncode == 0, r.stderr
    _, rows = read(out)
    states = [json.loads(m.data) for _, c, m in rows if c.topic.endswith("/EstimatedState")]
    fixes = [json.loads(m.data) for _, c, m in rows if c.topic.endswith("/fix")]
    assert len(states) == len(fixes) > 1000
    moved = 0
    for s, fix in zip(states, fixes):
        f = s["fields"]
        base = geodesy.ecef(f["lat"], f["lon"], f["height"])
        here = geodesy.ecef(
            math.radians(fix["latitude"]), math.radians(fix["longitude"]), fix["altitude"]
        )
        # the fix is the state's NED offset away from its reference point, to 1 mm
        offset = math.sqrt(f["x"] ** 2 + f["y"] ** 2 + f["z"] ** 2)
        assert abs(math.dist(base, here) - offset) < 1e-3
        # north of the reference when x > 0, east when y > 0
        if offset > 1.0:
            moved += 1
            north = (fix["latitude"] - math.degrees(f["lat"])) * f["x"]
            east = (fix["longitude"] - math.degrees(f["lon"])) * f["y"]
            assert north >= 0 and east >= 0
        assert fix["timestamp"]["sec"] == int(s["timestamp"])
    assert moved > 100
    # the pose: the same place in the world frame (east, north, up at the first
    # state's reference point), the vehicle's forward axis along its heading
    tfs = [json.loads(m.data) for _, c, m in rows if c.topic.endswith("/tf")]
    poses = [json.loads(m.data) for _, c, m in rows if c.topic.endswith("/pose")]
    assert len(tfs) == len(states) == len(poses)
    # the PoseInFrame is the FrameTransform's pose, in the world frame
    for tf, p in zip(tfs, poses):
        assert p["frame_id"] == "world" and p["timestamp"] == tf["timestamp"]
        assert p["pose"] == {"position": tf["translation"], "orientation": tf["rotation"]}
    first = states[0]["fields"]
    origin = geodesy.Origin(first["lat"], first["lon"], first["height"])
    for s, fix, tf in zip(states, fixes, tfs):
        assert tf["parent_frame_id"] == "world" and tf["child_frame_id"] == "lauv-xplore-1"
        here = geodesy.ecef(
            math.radians(fix["latitude"]), math.radians(fix["longitude"]), fix["altitude"]
        )
        n, e, d = (here - origin.point) @ origin.axes.T
        t = tf["translation"]
        assert math.dist((t["x"], t["y"], t["z"]), (e, n, -d)) < 1e-3
        q = tf["rotation"]
        x, y, z, w = q["x"], q["y"], q["z"], q["w"]
        assert abs(x * x + y * y + z * z + w * w - 1) < 1e-9
        # the body's x axis rotated by q, against the heading and pitch
        fwd = (1 - 2 * (y * y + z * z), 2 * (x * y + w * z), 2 * (x * z - w * y))
        psi, theta = s["fields"]["psi"], s["fields"]["theta"]
        want = (
            math.sin(psi) * math.cos(theta),
            math.cos(psi) * math.cos(theta),
            math.sin(theta),
        )
        assert math.dist(fwd, want) < 1e-6


def test_a_corrupt_log_keeps_what_came_before(tmp_path: Path) -> None:
    folder = tmp_path / "corrupt"
    folder.mkdir()
    (folder / "IMC.xml.gz").write_bytes((IDLE / "IMC.xml.gz").read_bytes())
    data = bytearray((IDLE / "Data.lsf.gz").read_bytes())
    mid = len(data) // 2
    data[mid : mid + 200] = bytes(200)
    (folder / "Data.lsf.gz").write_bytes(bytes(data))
    out = tmp_path / "cut.mcap"
    r = log("mcap", str(folder), "-o", str(out), "-m", "EstimatedState")
    assert r.returncode == 3  # read in part, as log export says it
    err = r.stderr.strip().splitlines()
    assert "corrupt gzip" in err[-1] and "Traceback" not in r.stderr
    _, rows = read(out)
    assert 100 < sum(1 for _, c, _ in rows if c.topic.endswith("/EstimatedState")) < 838
    # no spec, no log
    r = log("mcap", str(tmp_path / "nothing"), "-o", str(out))
    assert r.returncode == 1 and "Traceback" not in r.stderr


@pytest.mark.slow
def test_every_payload_of_a_whole_log_validates(tmp_path: Path) -> None:
    out = tmp_path / "idle.mcap"
    r = log("mcap", str(IDLE), "-o", str(out))
    assert r.returncode == 0, r.stderr
    _, rows = read(out)
    info = json.loads(log("info", "--json", str(IDLE)).stdout)
    counts: Counter[str] = Counter()
    for _, c, _ in rows:
        if "message" in c.metadata:
            counts[c.metadata["message"]] += 1
    assert dict(counts) == info["counts"]
    assert validate(rows) == len(rows)
