"""A log as an MCAP file for Foxglove (the ``mcap`` library: the optional extra ``mcap``).

- a channel per message type and source system, ``/imc/<src as 4 hex digits>/<Abbrev>``
  (the rosbag2 export's topics), ``json`` messages whose schema (``jsonschema``
  encoding) is the message's JSON Schema (`imcgen.codegen.backends.jsonschema`,
  self-contained), the payload the message's canonical JSON; log and publish time
  the IMC timestamp (ns; 0 for a negative or non-finite one);
- beside them Foxglove's well-known schemas, so that its map, 3D and log panels need
  no setup: ``foxglove.LocationFix`` from each EstimatedState (its lat/lon/height
  displaced by x, y, z along the NED axes, on WGS-84 exactly as the OpenUSD export
  places it: `imcgen.tools.log.geodesy`) on ``/imc/<src>/fix``, the vehicle's pose as
  ``foxglove.FrameTransform`` from frame ``world`` (east, north, up at the first
  EstimatedState's reference point) to the system's frame on ``/imc/<src>/tf``, and
  ``foxglove.Log`` from each LogBookEntry on ``/imc/<src>/log``;
- the log's spec as an attachment (``IMC.xml``), its name, version and MD5 as
  metadata (``imc``); chunked, zstd (or lz4, or none).
"""

from __future__ import annotations

import json
import math
from collections.abc import Iterator
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, BinaryIO

from imcgen import __version__
from imcgen.codegen.backends import jsonschema
from imcgen.codegen.layout import Layout
from imcgen.tools.log import geodesy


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

#: the frame every vehicle's FrameTransform is in: east, north, up at the origin (the
#: first EstimatedState's reference point), as ROS and Foxglove have a world frame
WORLD_FRAME = "world"

#: LogBookEntry's type (INFO, WARNING, ERROR, CRITICAL, DEBUG) as foxglove.Log's level
#: (1 DEBUG, 2 INFO, 3 WARNING, 4 ERROR, 5 FATAL)
LOG_LEVELS = {0: 2, 1: 3, 2: 4, 3: 5, 4: 1}


def topic(abbrev: str, src: int) -> str:
    return f"/imc/{src:04x}/{abbrev}"


def nanoseconds(t: Any) -> int:
    """An IMC timestamp (s) as MCAP's log time (ns); 0 when negative or not finite."""
    if not isinstance(t, (int, float)) or not math.isfinite(t) or t <= 0:
        return 0
    return round(t * 1e9)


def _stamp(ns: int) -> dict[str, int]:
    return {"sec": ns // 1_000_000_000, "nsec": ns % 1_000_000_000}


def location_fix(fields: dict[str, Any], ns: int, frame: str) -> dict[str, Any]:
    """An EstimatedState's position as a foxglove.LocationFix (degrees, metres above
    the WGS-84 ellipsoid)."""
    cols = {k: [float(fields.get(k, 0.0))] for k in ("lat", "lon", "height", "x", "y", "z")}
    lat, lon, h = geodesy.geodetic(geodesy.ecef_positions(cols)[0])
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


def frame_transform(
    fields: dict[str, Any], ns: int, origin: geodesy.Origin, child: str
) -> dict[str, Any]:
    """An EstimatedState's pose as a foxglove.FrameTransform from the world frame (east,
    north, up at `origin`) to the vehicle's (forward, left, up): its position in the
    origin's NED frame (exact on WGS-84: geodesy.local_ned) and its attitude (IMC's
    body-to-NED Euler angles), both turned to those axes."""
    np = geodesy.need_numpy()
    keys = ("lat", "lon", "height", "x", "y", "z", "phi", "theta", "psi")
    cols = {k: np.array([float(fields.get(k, 0.0))]) for k in keys}
    ned = geodesy.local_ned(cols, origin)[0]
    r = geodesy.rotations(cols["phi"], cols["theta"], cols["psi"])[0]
    enu_ned = np.array([[0.0, 1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, -1.0]])
    frd_flu = np.diag([1.0, -1.0, -1.0])
    return {
        "timestamp": _stamp(ns),
        "parent_frame_id": WORLD_FRAME,
        "child_frame_id": child,
        "translation": {"x": float(ned[1]), "y": float(ned[0]), "z": float(-ned[2])},
        "rotation": _quaternion((enu_ned @ r @ frd_flu).tolist()),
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
    """The messages of Foxglove's well-known schemas an IMC message gives (LocationFix
    and FrameTransform from EstimatedState, Log from LogBookEntry), as (topic, schema
    name, schema, payload): the MCAP export's and the live bridge's. It keeps the world
    frame's origin, the first EstimatedState's reference point."""

    def __init__(self) -> None:
        self.origin: geodesy.Origin | None = None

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
                    self.origin = geodesy.Origin(*ref)
                tf = frame_transform(f, ns, self.origin, system)
                out.append((topic("tf", src), "foxglove.FrameTransform", FRAME_TRANSFORM, tf))
        elif abbrev == "LogBookEntry":
            entry = foxglove_log(data, ns, system)
            out.append((topic("log", src), "foxglove.Log", LOG, entry))
        return out


@dataclass
class Result:
    """What an export wrote: messages per channel (topic)."""

    counts: dict[str, int] = field(default_factory=dict)

    @property
    def messages(self) -> int:
        return sum(self.counts.values())


def _dumps(obj: Any) -> bytes:
    return json.dumps(obj, separators=(",", ":"), allow_nan=False).encode()


def write_mcap(
    out: BinaryIO,
    lay: Layout,
    spec_xml: bytes,
    messages: Iterator[Any],
    systems: dict[int, str] | None = None,
    compression: str = "zstd",
    result: Result | None = None,
) -> Result:
    """The MCAP of a log's messages (the package's message objects or canonical
    dicts) into `out`. An error of `messages` (a cut or corrupt log) is raised after
    the file is finished with every message before it (`result` then holds the
    counts)."""
    mw = _writer_module()
    kinds = {"zstd": mw.CompressionType.ZSTD, "lz4": mw.CompressionType.LZ4}
    writer = mw.Writer(out, compression=kinds.get(compression, mw.CompressionType.NONE))
    writer.start(profile="", library=f"imcgen {__version__}")
    spec = lay.spec
    writer.add_metadata(
        "imc", {"spec_name": spec.name, "spec_version": spec.version, "spec_md5": spec.md5}
    )
    writer.add_attachment(
        create_time=0, log_time=0, name="IMC.xml", media_type="application/xml", data=spec_xml
    )
    names = systems or {}
    schemas: dict[str, int] = {}
    channels: dict[str, int] = {}
    result = result if result is not None else Result()
    counts = result.counts

    def channel(name: str, schema_name: str, schema: Any, meta: dict[str, str]) -> int:
        ch = channels.get(name)
        if ch is None:
            sid = schemas.get(schema_name)
            if sid is None:
                data = schema() if callable(schema) else schema
                sid = schemas[schema_name] = writer.register_schema(
                    name=schema_name, encoding="jsonschema", data=_dumps(data)
                )
            ch = channels[name] = writer.register_channel(
                topic=name, message_encoding="json", schema_id=sid, metadata=meta
            )
        return ch

    views = FoxgloveViews()
    failure: Exception | None = None
    try:
        while True:
            try:
                m = next(messages)
            except StopIteration:
                break
            except Exception as e:  # noqa: BLE001 (raised again once the file is finished)
                failure = e
                break
            data = m if isinstance(m, dict) else m.to_dict()
            abbrev = data["abbrev"]
            src = int(data.get("src", 0xFFFF))
            ns = nanoseconds(data.get("timestamp"))
            system = names.get(src, f"0x{src:04X}")
            meta = {"src": str(src), "system": system}
            name = topic(abbrev, src)
            ch = channel(
                name,
                f"imc.{abbrev}",
                lambda a=abbrev: jsonschema.message_schema(lay, a),
                {**meta, "message": abbrev},
            )
            writer.add_message(channel_id=ch, log_time=ns, data=_dumps(data), publish_time=ns)
            counts[name] = counts.get(name, 0) + 1
            extras = views.of(data, ns, system)
            for xname, sname, schema, payload in extras:
                ch = channel(xname, sname, schema, meta)
                writer.add_message(
                    channel_id=ch, log_time=ns, data=_dumps(payload), publish_time=ns
                )
                counts[xname] = counts.get(xname, 0) + 1
    finally:
        writer.finish()
    if failure is not None:
        raise failure
    return result


def export(path: Path, lay: Layout, spec_xml: bytes, messages: Iterator[Any], **kw: Any) -> Result:
    """`write_mcap` into a new file at `path`."""
    with path.open("wb") as f:
        return write_mcap(f, lay, spec_xml, messages, **kw)
