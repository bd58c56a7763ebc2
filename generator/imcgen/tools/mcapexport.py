"""A log as an MCAP file for Foxglove (the ``mcap`` library: the optional extra ``mcap``).

- a channel per message type and source system, ``/imc/<src as 4 hex digits>/<Abbrev>``
  (the rosbag2 export's topics), and per entity where the log has several,
  ``/imc/<src>/<Abbrev>/<entity label>`` (`Topics`), ``json`` messages whose schema (``jsonschema``
  encoding) is the message's JSON Schema (`imcgen.codegen.backends.jsonschema`,
  self-contained), the payload the message's canonical JSON; log and publish time
  the IMC timestamp (ns; 0 for a negative or non-finite one);
- beside them Foxglove's well-known schemas, so that its map, 3D and log panels need
  no setup: ``foxglove.LocationFix`` from each EstimatedState (its lat/lon/height
  displaced by x, y, z along the NED axes, on WGS-84 exactly as the OpenUSD export
  places it: `imcgen.tools.log.geodesy`) on ``/imc/<src>/fix``, the vehicle's pose as
  ``foxglove.FrameTransform`` from frame ``world`` (east, north, up at the first
  EstimatedState's reference point) to the system's frame on ``/imc/<src>/tf``, the
  same pose as ``foxglove.PoseInFrame`` in frame ``world`` on ``/imc/<src>/pose``, and
  ``foxglove.Log`` from each LogBookEntry on ``/imc/<src>/log``;
- the log's spec as an attachment (``IMC.xml``), its name, version and MD5 as
  metadata (``imc``); chunked, zstd (or lz4, or none).

A log's export (`export_log`) reads its packets, not decoded messages: the payload of
most messages is made from the packet's bytes (`imcgen.tools.canonical`, the same text
as the package's), the file written by imcgen's chunk writer (`imcgen.tools.mcapwrite`,
mcap's record classes), in a forked worker when a core is idle (`default_jobs`).
"""

from __future__ import annotations

import contextlib
import json
import math
import os
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, BinaryIO

from imcgen import __version__, forked
from imcgen.codegen.backends import jsonschema
from imcgen.codegen.layout import Layout
from imcgen.tools.log import geodesy
from imcgen.tools.log.opening import is_log_error


class McapError(Exception):
    """No MCAP to write (a missing library): the message says why."""


def _writer_module() -> Any:
    try:
        import mcap.writer
    except ImportError:
        raise McapError("mcap is not installed: pip install 'imcgen[mcap]'") from None
    return mcap.writer


_TIME = {
    "type": "object",
    "title": "time",
    "properties": {"sec": {"type": "integer", "minimum": 0}, "nsec": {"type": "integer"}},
    "required": ["sec", "nsec"],
}

#: Foxglove's foxglove.LocationFix, as its JSON Schema (the fields this export writes)
LOCATION_FIX = {
    "$schema": jsonschema.DIALECT,
    "title": "foxglove.LocationFix",
    "description": "A navigation satellite fix for any Global Navigation Satellite System",
    "type": "object",
    "properties": {
        "timestamp": _TIME,
        "frame_id": {"type": "string"},
        "latitude": {"type": "number", "description": "Latitude in degrees"},
        "longitude": {"type": "number", "description": "Longitude in degrees"},
        "altitude": {"type": "number", "description": "Altitude in meters (WGS-84)"},
        "position_covariance": {
            "type": "array",
            "items": {"type": "number"},
            "minItems": 9,
            "maxItems": 9,
        },
        "position_covariance_type": {"type": "integer", "enum": [0, 1, 2, 3]},
    },
    "required": ["timestamp", "frame_id", "latitude", "longitude", "altitude"],
}

#: Foxglove's foxglove.Log, as its JSON Schema
LOG = {
    "$schema": jsonschema.DIALECT,
    "title": "foxglove.Log",
    "description": "A log message",
    "type": "object",
    "properties": {
        "timestamp": _TIME,
        "level": {"type": "integer", "enum": [0, 1, 2, 3, 4, 5]},
        "message": {"type": "string"},
        "name": {"type": "string"},
        "file": {"type": "string"},
        "line": {"type": "integer", "minimum": 0},
    },
    "required": ["timestamp", "level", "message", "name", "file", "line"],
}

_VECTOR = {
    "type": "object",
    "properties": {k: {"type": "number"} for k in ("x", "y", "z")},
    "required": ["x", "y", "z"],
}

#: Foxglove's foxglove.FrameTransform, as its JSON Schema
FRAME_TRANSFORM = {
    "$schema": jsonschema.DIALECT,
    "title": "foxglove.FrameTransform",
    "description": "A transform between two reference frames in 3D space",
    "type": "object",
    "properties": {
        "timestamp": _TIME,
        "parent_frame_id": {"type": "string"},
        "child_frame_id": {"type": "string"},
        "translation": _VECTOR,
        "rotation": {
            "type": "object",
            "properties": {k: {"type": "number"} for k in ("x", "y", "z", "w")},
            "required": ["x", "y", "z", "w"],
        },
    },
    "required": ["timestamp", "parent_frame_id", "child_frame_id", "translation", "rotation"],
}

_QUATERNION = {
    "type": "object",
    "properties": {k: {"type": "number"} for k in ("x", "y", "z", "w")},
    "required": ["x", "y", "z", "w"],
}

#: Foxglove's foxglove.PoseInFrame, as its JSON Schema
POSE_IN_FRAME = {
    "$schema": jsonschema.DIALECT,
    "title": "foxglove.PoseInFrame",
    "description": "A timestamped pose for an object or reference frame in 3D space",
    "type": "object",
    "properties": {
        "timestamp": _TIME,
        "frame_id": {"type": "string"},
        "pose": {
            "type": "object",
            "properties": {"position": _VECTOR, "orientation": _QUATERNION},
            "required": ["position", "orientation"],
        },
    },
    "required": ["timestamp", "frame_id", "pose"],
}

#: the frame every vehicle's FrameTransform is in: east, north, up at the origin (the
#: first EstimatedState's reference point), as ROS and Foxglove have a world frame
WORLD_FRAME = "world"

#: LogBookEntry's type (INFO, WARNING, ERROR, CRITICAL, DEBUG) as foxglove.Log's level
#: (1 DEBUG, 2 INFO, 3 WARNING, 4 ERROR, 5 FATAL)
LOG_LEVELS = {0: 2, 1: 3, 2: 4, 3: 5, 4: 1}


#: the largest timestamp (s) whose nanoseconds fit MCAP's unsigned 64 bits
_MAX_SECONDS = 18_446_744_073.0


def topic(abbrev: str, src: int) -> str:
    return f"/imc/{src:04x}/{abbrev}"


def nanoseconds(t: Any) -> int:
    """An IMC timestamp (s) as MCAP's log time (ns); 0 when negative, not finite or
    past what MCAP's 64 bits hold."""
    if not isinstance(t, (int, float)) or not math.isfinite(t) or t <= 0 or t >= _MAX_SECONDS:
        return 0
    return round(t * 1e9)


def _stamp(ns: int) -> dict[str, int]:
    return {"sec": ns // 1_000_000_000, "nsec": ns % 1_000_000_000}


def _ecef(lat: float, lon: float, height: float) -> tuple[float, float, float]:
    """Geodetic (rad, rad, m) to ECEF (m) on WGS-84 (geodesy.ecef, for one point)."""
    s, c = math.sin(lat), math.cos(lat)
    n = geodesy.WGS84_A / math.sqrt(1.0 - geodesy.WGS84_E2 * s * s)
    return (
        (n + height) * c * math.cos(lon),
        (n + height) * c * math.sin(lon),
        (n * (1.0 - geodesy.WGS84_E2) + height) * s,
    )


_Vec = tuple[float, float, float]


def _ned_axes(lat: float, lon: float) -> tuple[_Vec, _Vec, _Vec]:
    """The north, east and down axes at (lat, lon) in ECEF (geodesy.ned_axes)."""
    sl, cl, so, co = math.sin(lat), math.cos(lat), math.sin(lon), math.cos(lon)
    return (-sl * co, -sl * so, cl), (-so, co, 0.0), (-cl * co, -cl * so, -sl)


def _position(f: dict[str, Any]) -> _Vec:
    """An EstimatedState's position in ECEF: its (lat, lon, height) displaced by
    (x, y, z) along the NED axes there (geodesy.ecef_positions, for one sample)."""
    lat, lon = float(f.get("lat", 0.0)), float(f.get("lon", 0.0))
    base = _ecef(lat, lon, float(f.get("height", 0.0)))
    x, y, z = (float(f.get(k, 0.0)) for k in ("x", "y", "z"))
    n, e, d = _ned_axes(lat, lon)
    return (
        base[0] + x * n[0] + y * e[0] + z * d[0],
        base[1] + x * n[1] + y * e[1] + z * d[1],
        base[2] + x * n[2] + y * e[2] + z * d[2],
    )


class LocalFrame:
    """The world frame of the pose views: east, north, up at a geodetic origin (rad,
    rad, m): its ECEF point and NED axes."""

    def __init__(self, lat: float, lon: float, height: float) -> None:
        self.point = _ecef(lat, lon, height)
        self.axes = _ned_axes(lat, lon)

    def ned(self, p: _Vec) -> _Vec:
        """An ECEF point in the origin's NED frame (m)."""
        d = (p[0] - self.point[0], p[1] - self.point[1], p[2] - self.point[2])
        n, e, down = self.axes
        return (
            d[0] * n[0] + d[1] * n[1] + d[2] * n[2],
            d[0] * e[0] + d[1] * e[1] + d[2] * e[2],
            d[0] * down[0] + d[1] * down[1] + d[2] * down[2],
        )


def location_fix(fields: dict[str, Any], ns: int, frame: str) -> dict[str, Any]:
    """An EstimatedState's position as a foxglove.LocationFix (degrees, metres above
    the WGS-84 ellipsoid)."""
    lat, lon, h = geodesy.geodetic(_position(fields))
    return {
        "timestamp": _stamp(ns),
        "frame_id": frame,
        "latitude": math.degrees(lat),
        "longitude": math.degrees(lon),
        "altitude": h,
        "position_covariance": [0.0] * 9,
        "position_covariance_type": 0,
    }


def _quaternion(m: Any) -> dict[str, float]:
    """A rotation matrix's unit quaternion (w >= 0)."""
    t = m[0][0] + m[1][1] + m[2][2]
    if t > 0:
        k = math.sqrt(t + 1.0) * 2
        w, x, y, z = (
            k / 4,
            (m[2][1] - m[1][2]) / k,
            (m[0][2] - m[2][0]) / k,
            (m[1][0] - m[0][1]) / k,
        )
    elif m[0][0] > m[1][1] and m[0][0] > m[2][2]:
        k = math.sqrt(1.0 + m[0][0] - m[1][1] - m[2][2]) * 2
        w, x, y, z = (
            (m[2][1] - m[1][2]) / k,
            k / 4,
            (m[0][1] + m[1][0]) / k,
            (m[0][2] + m[2][0]) / k,
        )
    elif m[1][1] > m[2][2]:
        k = math.sqrt(1.0 + m[1][1] - m[0][0] - m[2][2]) * 2
        w, x, y, z = (
            (m[0][2] - m[2][0]) / k,
            (m[0][1] + m[1][0]) / k,
            k / 4,
            (m[1][2] + m[2][1]) / k,
        )
    else:
        k = math.sqrt(1.0 + m[2][2] - m[0][0] - m[1][1]) * 2
        w, x, y, z = (
            (m[1][0] - m[0][1]) / k,
            (m[0][2] + m[2][0]) / k,
            (m[1][2] + m[2][1]) / k,
            k / 4,
        )
    if w < 0:
        w, x, y, z = -w, -x, -y, -z
    return {"x": float(x), "y": float(y), "z": float(z), "w": float(w)}


def _rotation(phi: float, theta: float, psi: float) -> list[list[float]]:
    """IMC's attitude (body FRD to NED: R = Rz(psi) Ry(theta) Rx(phi), as
    geodesy.rotations) turned to body FLU in the world frame's ENU axes."""
    cf, sf = math.cos(phi), math.sin(phi)
    ct, st = math.cos(theta), math.sin(theta)
    cp, sp = math.cos(psi), math.sin(psi)
    r = (
        (cp * ct, cp * st * sf - sp * cf, cp * st * cf + sp * sf),
        (sp * ct, sp * st * sf + cp * cf, sp * st * cf - cp * sf),
        (-st, ct * sf, ct * cf),
    )
    # ENU <- NED swaps north and east and turns down to up; FRD -> FLU negates y, z
    rows = (r[1], r[0], tuple(-v for v in r[2]))
    return [[row[0], -row[1], -row[2]] for row in rows]


def pose(fields: dict[str, Any], origin: LocalFrame) -> tuple[dict[str, float], dict[str, float]]:
    """An EstimatedState's pose in the world frame (east, north, up at `origin`): its
    position (exact on WGS-84) and the vehicle's (forward, left, up) attitude, as
    Foxglove's Vector3 and Quaternion."""
    n, e, d = origin.ned(_position(fields))
    angles = (float(fields.get(k, 0.0)) for k in ("phi", "theta", "psi"))
    return {"x": e, "y": n, "z": -d}, _quaternion(_rotation(*angles))


def frame_transform(
    fields: dict[str, Any], ns: int, origin: LocalFrame, child: str
) -> dict[str, Any]:
    """An EstimatedState's pose as a foxglove.FrameTransform from the world frame to
    the vehicle's (`pose`)."""
    translation, rotation = pose(fields, origin)
    return {
        "timestamp": _stamp(ns),
        "parent_frame_id": WORLD_FRAME,
        "child_frame_id": child,
        "translation": translation,
        "rotation": rotation,
    }


def pose_in_frame(fields: dict[str, Any], ns: int, origin: LocalFrame) -> dict[str, Any]:
    """An EstimatedState's pose as a foxglove.PoseInFrame in the world frame (`pose`)."""
    position, orientation = pose(fields, origin)
    return {
        "timestamp": _stamp(ns),
        "frame_id": WORLD_FRAME,
        "pose": {"position": position, "orientation": orientation},
    }


def foxglove_log(data: dict[str, Any], ns: int, system: str) -> dict[str, Any]:
    f = data.get("fields", {})
    context = f.get("context", "")
    return {
        "timestamp": _stamp(ns),
        "level": LOG_LEVELS.get(int(f.get("type", 0)), 0),
        "message": f.get("text", ""),
        "name": f"{system}/{context}" if context else system,
        "file": "",
        "line": 0,
    }


class FoxgloveViews:
    """The messages of Foxglove's well-known schemas an IMC message gives (LocationFix,
    FrameTransform and PoseInFrame from EstimatedState, Log from LogBookEntry), as (topic, schema
    name, schema, payload): the MCAP export's and the live bridge's. It keeps the world
    frame's origin, the first EstimatedState's reference point."""

    def __init__(self) -> None:
        self.origin: LocalFrame | None = None

    def of(
        self, data: dict[str, Any], ns: int, system: str
    ) -> list[tuple[str, str, Any, dict[str, Any]]]:
        abbrev = data["abbrev"]
        src = int(data.get("src", 0xFFFF))
        out: list[tuple[str, str, Any, dict[str, Any]]] = []
        if abbrev == "EstimatedState":
            f = data.get("fields", {})
            fix = location_fix(f, ns, system)
            if all(math.isfinite(fix[k]) for k in ("latitude", "longitude", "altitude")):
                out.append((topic("fix", src), "foxglove.LocationFix", LOCATION_FIX, fix))
                if self.origin is None:
                    ref = [float(f.get(k, 0.0)) for k in ("lat", "lon", "height")]
                    self.origin = LocalFrame(*ref)
                tf = frame_transform(f, ns, self.origin, system)
                out.append((topic("tf", src), "foxglove.FrameTransform", FRAME_TRANSFORM, tf))
                at = pose_in_frame(f, ns, self.origin)
                out.append((topic("pose", src), "foxglove.PoseInFrame", POSE_IN_FRAME, at))
        elif abbrev == "LogBookEntry":
            entry = foxglove_log(data, ns, system)
            out.append((topic("log", src), "foxglove.Log", LOG, entry))
        return out


@dataclass
class Result:
    """What an export wrote: messages per channel (topic)."""

    counts: dict[str, int] = field(default_factory=dict)
    #: packets of the log the package does not decode, left out
    skipped: int = 0

    @property
    def messages(self) -> int:
        return sum(self.counts.values())


def _dumps(obj: Any) -> bytes:
    return json.dumps(obj, separators=(",", ":"), allow_nan=False).encode()


# -- the package's messages as canonical JSON --------------------------------------------


def message_dict(m: Any) -> dict[str, Any]:
    """A package message's canonical JSON as a dict."""
    data: dict[str, Any] = m.to_dict()
    return data


def message_text(m: Any) -> bytes:
    """A package message's canonical JSON text."""
    text: str = m.to_json()
    return text.encode()


#: the messages Foxglove's views are made of (FoxgloveViews): always decoded
VIEWED = frozenset(("EstimatedState", "LogBookEntry"))

#: LSF/IMC header and footer bytes around a payload
_FRAME = 22


def entity_label(label: str) -> str:
    """An entity's label as a topic's last part (letters, digits, - _ . kept)."""
    return "".join(c if c.isalnum() or c in "-_." else "_" for c in label.strip()) or "_"


class Topics:
    """The topic of each (message, source, entity): ``/imc/<src>/<Abbrev>``, and
    ``/imc/<src>/<Abbrev>/<entity>`` for a message a source sends from several
    entities (the entity's EntityInfo label as `entity_label` writes it, else
    ``entity<id>``). ``several``: the (message id, src) pairs known to come from
    several entities (the whole log, for an export; what has been seen so far, for the
    live bridge)."""

    def __init__(self) -> None:
        self.labels: dict[tuple[int, int], str] = {}
        self.several: set[tuple[int, int]] = set()

    def learn(self, data: dict[str, Any]) -> None:
        """An EntityInfo's label (one another entity of the system has already is
        followed by ``_<id>``)."""
        if data.get("abbrev") != "EntityInfo":
            return
        f = data.get("fields", {})
        src, ent = int(data.get("src", 0xFFFF)), int(f.get("id", 0))
        label = entity_label(str(f.get("label", "")))
        taken = {v for (s, e), v in self.labels.items() if s == src and e != ent}
        self.labels[(src, ent)] = label if label not in taken else f"{label}_{ent}"

    def of(self, mgid: int, abbrev: str, src: int, ent: int) -> str:
        if (mgid, src) not in self.several:
            return topic(abbrev, src)
        name = self.labels.get((src, ent)) or f"entity{ent}"
        return f"{topic(abbrev, src)}/{name}"


def entity_sets(reader: Any) -> set[tuple[int, int]]:
    """The (message id, src) pairs of a log (every packet, the filters aside) with
    more than one source entity: from the reader's header columns (``headers()``;
    vectorised with numpy, else one packet at a time). A fault of the log ends the count
    where it is (the export meets it again and says so)."""
    seen: dict[tuple[int, int], int] = {}
    several: set[tuple[int, int]] = set()

    def note(pair: tuple[int, int], ent: int) -> None:
        if seen.setdefault(pair, ent) != ent:
            several.add(pair)

    try:
        for h in reader.headers():
            mgid, src, ent = h["mgid"], h["src"], h["src_ent"]
            if isinstance(mgid, list):  # no numpy: the columns are lists
                for m, s, e in zip(mgid, src, ent, strict=True):
                    note((m, s), e)
                continue
            import numpy as np  # the reader gave numpy columns

            key = (mgid.astype(np.uint64) << 24) | (src.astype(np.uint64) << 8)
            key |= ent.astype(np.uint64)
            for k in np.unique(key).tolist():
                note((k >> 24, (k >> 8) & 0xFFFF), k & 0xFF)
    except Exception as e:
        # a fault of the log (the reader's LogError) ends the count where it is
        if not is_log_error(e):
            raise
    return several


def _decoded_dict(decode: Any, data: bytes) -> dict[str, Any] | None:
    """A packet's canonical dict, or None when the package does not decode it."""
    try:
        return message_dict(decode(data))
    except Exception:  # noqa: BLE001 (the package's IMCError)
        return None


def entity_labels(topics: Topics, reader: Any, decode: Any, info_id: int) -> None:
    """The labels of the log's EntityInfo messages into `topics` (up to a fault of the
    log, which the export meets again and says)."""
    with contextlib.suppress(Exception):
        for p in reader.packets([info_id]):
            data = _decoded_dict(decode, p.data)
            if data is not None:
                topics.learn(data)


def _open_writer(out: BinaryIO, lay: Layout, spec_xml: bytes, compression: str) -> Any:
    """The MCAP writer on `out` (`imcgen.tools.mcapwrite`: mcap's records, the
    messages packed into chunks in one step each), started: the header, the spec's
    metadata, the spec attached."""
    _writer_module()
    from imcgen.tools.mcapwrite import ChunkedWriter

    writer = ChunkedWriter(out, compression)
    writer.start(profile="", library=f"imcgen {__version__}")
    spec = lay.spec
    writer.add_metadata(
        "imc", {"spec_name": spec.name, "spec_version": spec.version, "spec_md5": spec.md5}
    )
    writer.add_attachment(
        create_time=0, log_time=0, name="IMC.xml", media_type="application/xml", data=spec_xml
    )
    return writer


class _Sink:
    """An MCAP file being written: channels registered as they are first used, the
    messages gathered in ``batch`` as (channel, log time, payload) and written by
    ``flush`` (the caller flushes every few thousand). Channel ids are the sink's own
    (1, 2, ...); ``counts`` holds the messages of each."""

    def __init__(self, lay: Layout, result: Result) -> None:
        self.lay = lay
        self.result = result
        self.schemas: dict[str, int] = {}
        self.channels: dict[str, int] = {}
        self.counts: list[int] = [0]
        self.topics: list[str] = [""]
        self.batch: list[tuple[int, int, bytes]] = []

    # what a sink does with its writer, here or in a worker
    def _schema(self, name: str, data: bytes) -> None:
        raise NotImplementedError

    def _channel(self, name: str, schema: int, meta: dict[str, str]) -> None:
        raise NotImplementedError

    def flush(self) -> None:
        raise NotImplementedError

    def close(self) -> None:
        raise NotImplementedError

    def channel(self, name: str, schema_name: str, schema: Any, meta: dict[str, str]) -> int:
        ch = self.channels.get(name)
        if ch is None:
            sid = self.schemas.get(schema_name)
            if sid is None:
                data = schema() if callable(schema) else schema
                sid = self.schemas[schema_name] = len(self.schemas) + 1
                self._schema(schema_name, _dumps(data))
            ch = self.channels[name] = len(self.channels) + 1
            self._channel(name, sid, meta)
            self.counts.append(0)
            self.topics.append(name)
        return ch

    def imc_channel(self, name: str, abbrev: str, src: int, ent: int | None, system: str) -> int:
        meta = {"src": str(src), "system": system, "message": abbrev}
        if ent is not None:
            meta["src_ent"] = str(ent)
        lay = self.lay
        return self.channel(
            name, f"imc.{abbrev}", lambda: jsonschema.message_schema(lay, abbrev), meta
        )

    def put(self, ch: int, ns: int, data: bytes) -> None:
        self.batch.append((ch, ns, data))
        self.counts[ch] += 1

    def views(self, views: FoxgloveViews, data: dict[str, Any], ns: int, system: str) -> None:
        meta = {"src": str(data.get("src", 0xFFFF)), "system": system}
        for xname, sname, schema, payload in views.of(data, ns, system):
            self.put(self.channel(xname, sname, schema, meta), ns, _dumps(payload))

    def finish(self) -> None:
        """Write what is left and the file's summary; the counts into the result."""
        self.flush()
        self.close()
        counts = self.result.counts
        for name, n in zip(self.topics, self.counts, strict=True):
            if n:
                counts[name] = counts.get(name, 0) + n


class _LocalSink(_Sink):
    """A sink whose writer is in this process (its ids are the sink's: both count from
    1 in the same order)."""

    def __init__(
        self, out: BinaryIO, lay: Layout, spec_xml: bytes, compression: str, result: Result
    ) -> None:
        super().__init__(lay, result)
        self.writer = _open_writer(out, lay, spec_xml, compression)

    def _schema(self, name: str, data: bytes) -> None:
        self.writer.register_schema(name=name, encoding="jsonschema", data=data)

    def _channel(self, name: str, schema: int, meta: dict[str, str]) -> None:
        self.flush()  # the messages before it keep their place
        self.writer.register_channel(
            topic=name, message_encoding="json", schema_id=schema, metadata=meta
        )

    def flush(self) -> None:
        self.writer.add_messages(self.batch)
        self.batch.clear()

    def close(self) -> None:
        self.writer.finish()


def _sink_worker(path: str, lay: Layout, spec_xml: bytes, compression: str) -> Any:
    """The body of a forked writer: the ops its parent sends, until "end"."""

    def run(link: Any) -> int:
        with open(path, "wb") as out:
            writer = _open_writer(out, lay, spec_xml, compression)
            while True:
                op = link.recv()
                if op is None or op[0] == "end":
                    break
                if op[0] == "batch":
                    writer.add_messages(op[1])
                elif op[0] == "schema":
                    writer.register_schema(name=op[2], encoding="jsonschema", data=op[3])
                else:
                    _, _, name, sid, meta = op
                    writer.register_channel(
                        topic=name, message_encoding="json", schema_id=sid, metadata=meta
                    )
            writer.finish()
        return 0

    return run


class _ForkedSink(_Sink):
    """A sink whose writer runs in a forked worker (`imcgen.forked`), fed batches over
    a pipe: the writer's work (records, chunks, zstd) on the other core. The pipe is
    bounded, so a slow writer holds the reader back."""

    def __init__(
        self, path: Path, lay: Layout, spec_xml: bytes, compression: str, result: Result
    ) -> None:
        super().__init__(lay, result)
        _writer_module()  # a missing library said here, not in the worker
        self.worker = forked.Worker(_sink_worker(str(path), lay, spec_xml, compression))

    def _schema(self, name: str, data: bytes) -> None:
        self.worker.send(("schema", len(self.schemas), name, data))

    def _channel(self, name: str, schema: int, meta: dict[str, str]) -> None:
        self.flush()
        self.worker.send(("channel", len(self.channels), name, schema, meta))

    def flush(self) -> None:
        if self.batch:
            self.worker.send(("batch", self.batch))
            self.batch = []

    def close(self) -> None:
        self.worker.send(("end",))
        outcome = None
        while True:
            word = self.worker.recv()
            if word is None:
                break
            outcome = word
        if outcome is None:
            raise McapError(f"the MCAP writer {self.worker.why()}")
        self.worker.wait()
        if outcome[0] == "error":
            raise outcome[1]

    def stop(self) -> None:
        self.worker.stop()


def write_log_mcap(
    out: BinaryIO,
    lay: Layout,
    spec_xml: bytes,
    reader: Any,
    decode: Any,
    *,
    compression: str = "zstd",
    result: Result | None = None,
    **kw: Any,
) -> Result:
    """The MCAP of a log's packets into `out` (``reader``: the package's LogReader,
    ``decode``: the package's decoder of the log's spec, whose layout is ``lay``): see
    `_write_log` for the rest, `export_log` for the same on two cores."""
    result = result if result is not None else Result()
    sink = _LocalSink(out, lay, spec_xml, compression, result)
    return _write_log(sink, lay, reader, decode, **kw)


def default_jobs() -> int:
    """2 (the writer forked) when the machine has a core to spare: two cores or more,
    ``fork``, and a load average below the cores less one; else 1. The file is the
    same either way; on a machine whose cores are all busy, the second process only
    adds the pipe's work."""
    cores = os.cpu_count() or 1
    if cores < 2 or not hasattr(os, "fork"):
        return 1
    try:
        load = os.getloadavg()[0]
    except OSError:
        return 2
    return 2 if load < cores - 0.5 else 1


def export_log(
    path: Path,
    lay: Layout,
    spec_xml: bytes,
    reader: Any,
    decode: Any,
    *,
    compression: str = "zstd",
    result: Result | None = None,
    jobs: int | None = None,
    **kw: Any,
) -> Result:
    """`write_log_mcap` into a new file at `path`; with ``jobs`` > 1 (default:
    `default_jobs`) the MCAP writer runs in a forked worker while this process reads
    the log and makes the payloads."""
    result = result if result is not None else Result()
    if jobs is None:
        jobs = default_jobs()
    if jobs > 1:
        path.write_bytes(b"")  # the worker opens it; a folder or a denied path fails here
        forked_sink = _ForkedSink(path, lay, spec_xml, compression, result)
        try:
            return _write_log(forked_sink, lay, reader, decode, **kw)
        except BaseException:
            forked_sink.stop()
            raise
    with path.open("wb") as f:
        return _write_log(
            _LocalSink(f, lay, spec_xml, compression, result), lay, reader, decode, **kw
        )


def _write_log(
    sink: _Sink,
    lay: Layout,
    reader: Any,
    decode: Any,
    *,
    message: Any = None,
    filters: dict[str, Any] | None = None,
    systems: dict[int, str] | None = None,
    progress: Any = None,
) -> Result:
    """The log's packets, the filters as ``reader.packets`` takes them, into `sink`: a
    channel per message type and source, and per entity where the log has several
    (`Topics`). The payload of a fixed-size message of numbers is made from its bytes
    (`imcgen.tools.canonical`), the others' by the package: the same text. A packet the
    package does not decode is left out and counted (``result.skipped``). An error of
    the reader (a cut or corrupt log) is raised after the file is finished with every
    message before it."""
    from imcgen.tools.canonical import Texts

    names = systems or {}
    result = sink.result
    decodable = frozenset(reader.decodable)
    fast = Texts(lay, decodable).text
    topics = Topics()
    topics.several = entity_sets(reader)
    info_id = lay.by_abbrev["EntityInfo"].id if "EntityInfo" in lay.by_abbrev else None
    if topics.several and info_id is not None:
        entity_labels(topics, reader, decode, info_id)
    by_id = {m.id: m.abbrev for m in lay.by_id}
    viewed = frozenset(m.id for m in lay.by_id if m.abbrev in VIEWED)
    views = FoxgloveViews()
    counts = sink.counts
    #: the sink's channel by (message id, src, src_ent); 0: a packet left out
    chans: dict[tuple[int, int, int], int] = {}
    failure: Exception | None = None
    n = 0
    try:
        try:
            put = sink.batch.append
            for p in reader.packets(message, **(filters or {})):
                n += 1
                if not n & 4095:
                    sink.flush()
                    put = sink.batch.append
                    if progress is not None:
                        progress.update(n)
                mgid, data, ts = p.mgid, p.data, p.timestamp
                key = (mgid, p.src, p.src_ent)
                ch = chans.get(key)
                if ch is None:
                    if mgid not in decodable:
                        ch = chans[key] = 0
                    else:
                        abbrev, src, ent = by_id[mgid], p.src, p.src_ent
                        several = (mgid, src) in topics.several
                        ch = chans[key] = sink.imc_channel(
                            topics.of(mgid, abbrev, src, ent),
                            abbrev,
                            src,
                            ent if several else None,
                            names.get(src, f"0x{src:04X}"),
                        )
                        put = sink.batch.append
                if not ch:
                    result.skipped += 1
                    continue
                text = fast(mgid, len(data) - _FRAME, data)
                if text is not None:
                    ns = round(ts * 1e9) if 0.0 < ts < _MAX_SECONDS else 0
                    put((ch, ns, text))
                    counts[ch] += 1
                    if mgid in viewed:  # the views' fields from the text: no decode
                        src = p.src
                        sink.views(views, json.loads(text), ns, names.get(src, f"0x{src:04X}"))
                        put = sink.batch.append
                    continue
                try:
                    m = decode(data)
                except Exception:  # noqa: BLE001 (the package's IMCError: left out)
                    result.skipped += 1
                    continue
                ns = nanoseconds(ts)
                sink.put(ch, ns, message_text(m))
                if mgid in viewed:
                    src = p.src
                    sink.views(views, message_dict(m), ns, names.get(src, f"0x{src:04X}"))
                put = sink.batch.append
        except Exception as e:  # noqa: BLE001 (raised again once the file is finished)
            failure = e
    finally:
        sink.finish()
    if failure is not None:
        raise failure
    return result
