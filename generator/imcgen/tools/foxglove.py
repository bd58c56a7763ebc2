"""Foxglove's well-known schemas from IMC messages, shared by the MCAP export
(`imcgen.tools.mcapexport`) and the live bridge (`imcgen.tools.fxbridge`):
``foxglove.LocationFix`` from each EstimatedState (its lat/lon/height displaced by x, y, z
along the NED axes, on WGS-84 exactly as the OpenUSD export places it:
`imcgen.tools.log.geodesy`), the vehicle's pose as ``foxglove.FrameTransform`` from frame
``world`` (east, north, up at the first EstimatedState's reference point) to the system's
frame and as ``foxglove.PoseInFrame`` in frame ``world``, and ``foxglove.Log`` from each
LogBookEntry (`FoxgloveViews`); the topics and the timestamps (ns) both use."""

from __future__ import annotations

import math
from typing import Any

from imcgen.codegen.backends import jsonschema
from imcgen.tools.log import geodesy
from imcgen.tools.ros import topic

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
MAX_SECONDS = 18_446_744_073.0


def nanoseconds(t: Any) -> int:
    """An IMC timestamp (s) as MCAP's log time (ns); 0 when negative, not finite or
    past what MCAP's 64 bits hold."""
    if not isinstance(t, (int, float)) or not math.isfinite(t) or t <= 0 or t >= MAX_SECONDS:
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
