"""A log's tracks for maps: ``imcgen log export --format kml|gpx|geojson``.

- **KML** (Google Earth, QGIS): a ``Placemark`` per vehicle holding a ``gx:Track``
  (a ``when``, a ``gx:coord`` and a ``gx:angles`` (heading, tilt, roll: yaw, pitch and
  roll in degrees) per EstimatedState, so Google Earth's time slider plays it), its depth per sample as ``gx:SimpleArrayData`` (schema ``imc_track``), and a
  folder per executed plan with a ``Point`` placemark per waypoint, in maneuver order.
- **GPX 1.1**: a ``trk`` per vehicle, one ``trkseg`` of ``trkpt`` (``time`` to the
  microsecond; depth, speed and course in Garmin's ``TrackPointExtension`` v2, the
  extension GPX readers know), and the plans' waypoints as ``wpt``.
- **GeoJSON** (RFC 7946): a ``FeatureCollection`` with a ``LineString`` feature per
  vehicle (a ``Point`` for a vehicle with one sample) whose properties hold the times
  (``times``: ISO 8601; ``timestamps``: s since the epoch) and depths, one per
  position, and a ``Point`` feature per plan waypoint. Positions are longitude,
  latitude in degrees (WGS-84), two elements; the bounding box is given.

Every position is the one the NetCDF export writes (``tracks``: each EstimatedState's
lat/lon/height displaced by its x/y/z, exact on WGS-84), written in the shortest form that
reads back to the same double. KML and GPX elevations are -depth (metres, the sea surface
at zero); KML tracks are clamped to the ground for drawing.

All three are written with the standard library (``xml.etree.ElementTree``, ``json``):
each is a few elements of a fixed schema, and a writer library (simplekml, gpxpy)
would add a dependency for what is a loop over arrays. The tests read them back with
the formats' own libraries (fastkml, gpxpy, shapely), so the files are checked by code
that is not this module.
"""

from __future__ import annotations

import json
import xml.etree.ElementTree as ET
from pathlib import Path
from typing import Any

from imcgen.tools.log import geodesy
from imcgen.tools.log import reader as lib
from imcgen.tools.log.tracks import LogTracks, Track, iso, read_tracks

KML_NS = "http://www.opengis.net/kml/2.2"
GX_NS = "http://www.google.com/kml/ext/2.2"
GPX_NS = "http://www.topografix.com/GPX/1/1"
TPX_NS = "http://www.garmin.com/xmlschemas/TrackPointExtension/v2"

#: KML colours (aabbggrr), one a vehicle in turn
_COLOURS = ("ff0000ff", "ffff0000", "ff00aa00", "ff00ffff", "ffff00ff", "ffffff00", "ff0080ff")


def _f(v: float) -> str:
    """A number in the shortest text that reads back to the same double."""
    return repr(float(v))


def export_map(
    fmt: str,
    log: Path,
    out: Path,
    spec: Path | None = None,
    filters: dict[str, Any] | None = None,
) -> list[str]:
    """One log's tracks into one KML, GPX or GeoJSON file; the warnings."""
    data = read_tracks(log, spec, filters)
    if not data.tracks:
        raise lib.LogCommandError(f"{log}: no EstimatedState: no track to write")
    if fmt == "kml":
        text = kml_text(data)
    elif fmt == "gpx":
        text = gpx_text(data)
    elif fmt == "geojson":
        text = json.dumps(geojson(data), allow_nan=False, separators=(",", ":"))
    else:
        raise lib.LogCommandError(f"unknown map format {fmt!r}")
    out.parent.mkdir(parents=True, exist_ok=True)
    tmp = out.with_name(f".{out.name}.tmp")
    try:
        tmp.write_text(text, encoding="utf-8")
        tmp.replace(out)
    finally:
        tmp.unlink(missing_ok=True)
    return data.warnings


def _sub(parent: ET.Element, tag: str, text: str | None = None, **attrs: str) -> ET.Element:
    e = ET.SubElement(parent, tag, attrs)
    if text is not None:
        e.text = text
    return e


def _valid(np: Any, tr: Track) -> Any:
    """The samples with a finite position (the others cannot be drawn)."""
    return np.isfinite(tr.lat) & np.isfinite(tr.lon)


# -- KML -------------------------------------------------------------------------------------------


def kml_text(data: LogTracks) -> str:
    np = geodesy.need_numpy()
    k, gx = f"{{{KML_NS}}}", f"{{{GX_NS}}}"
    ET.register_namespace("", KML_NS)
    ET.register_namespace("gx", GX_NS)
    root = ET.Element(f"{k}kml")
    doc = _sub(root, f"{k}Document")
    _sub(doc, f"{k}name", f"IMC log {data.path.name}")
    for i, tr in enumerate(data.tracks):
        style = _sub(doc, f"{k}Style", id=f"vehicle{i}")
        line = _sub(style, f"{k}LineStyle")
        _sub(line, f"{k}color", _COLOURS[i % len(_COLOURS)])
        _sub(line, f"{k}width", "2")
    schema = _sub(doc, f"{k}Schema", id="imc_track", name="imc_track")
    field = _sub(schema, f"{gx}SimpleArrayField", name="depth", type="float")
    _sub(field, f"{k}displayName", "depth (m)")
    vehicles = _sub(doc, f"{k}Folder")
    _sub(vehicles, f"{k}name", "Vehicles")
    for i, tr in enumerate(data.tracks):
        ok = _valid(np, tr)
        pm = _sub(vehicles, f"{k}Placemark")
        _sub(pm, f"{k}name", tr.name)
        _sub(pm, f"{k}description", f"IMC system 0x{tr.src:04X}, {int(ok.sum())} positions")
        _sub(pm, f"{k}styleUrl", f"#vehicle{i}")
        track = _sub(pm, f"{gx}Track")
        _sub(track, f"{k}altitudeMode", "clampToGround")
        t, lat, lon, dep = tr.time[ok], tr.lat[ok], tr.lon[ok], tr.depth[ok]
        for when in t.tolist():
            _sub(track, f"{k}when", iso(when))
        for a, b, d in zip(lon.tolist(), lat.tolist(), dep.tolist(), strict=True):
            _sub(track, f"{gx}coord", f"{_f(a)} {_f(b)} {_f(-d)}")
        heading = np.mod(tr.degrees("psi")[ok], 360.0)
        angles = (heading, tr.degrees("theta")[ok], tr.degrees("phi")[ok])
        for h, p, r in zip(*(a.tolist() for a in angles), strict=True):
            _sub(track, f"{gx}angles", f"{_f(h)} {_f(p)} {_f(r)}")
        ext = _sub(track, f"{k}ExtendedData")
        sd = _sub(ext, f"{k}SchemaData", schemaUrl="#imc_track")
        arr = _sub(sd, f"{gx}SimpleArrayData", name="depth")
        for d in dep.tolist():
            _sub(arr, f"{gx}value", _f(d))
    if data.plans:
        plans = _sub(doc, f"{k}Folder")
        _sub(plans, f"{k}name", "Plans")
        for plan in data.plans:
            folder = _sub(plans, f"{k}Folder")
            _sub(folder, f"{k}name", f"{plan.plan_id} ({data.system_label(plan.src)})")
            for n, w in enumerate(plan.waypoints, 1):
                pm = _sub(folder, f"{k}Placemark")
                _sub(pm, f"{k}name", f"{n} {w.maneuver_id}")
                _sub(pm, f"{k}description", f"{w.maneuver}, z {w.z:g} (z_units {w.z_units})")
                pt = _sub(pm, f"{k}Point")
                lat, lon = _deg(w.lat), _deg(w.lon)
                _sub(pt, f"{k}coordinates", f"{_f(lon)},{_f(lat)}")
    ET.indent(root, space=" ")
    return '<?xml version="1.0" encoding="UTF-8"?>\n' + ET.tostring(root, encoding="unicode") + "\n"


def _deg(rad: float) -> float:
    import math

    return math.degrees(rad)


# -- GPX -------------------------------------------------------------------------------------------


def gpx_text(data: LogTracks) -> str:
    np = geodesy.need_numpy()
    g, x = f"{{{GPX_NS}}}", f"{{{TPX_NS}}}"
    ET.register_namespace("", GPX_NS)
    ET.register_namespace("gpxtpx", TPX_NS)
    root = ET.Element(f"{g}gpx", version="1.1", creator="imcgen")
    meta = _sub(root, f"{g}metadata")
    _sub(meta, f"{g}name", f"IMC log {data.path.name}")
    lats = np.concatenate([t.lat for t in data.tracks])
    lons = np.concatenate([t.lon for t in data.tracks])
    if np.isfinite(lats).any():
        _sub(
            meta,
            f"{g}bounds",
            minlat=_f(np.nanmin(lats)),
            minlon=_f(np.nanmin(lons)),
            maxlat=_f(np.nanmax(lats)),
            maxlon=_f(np.nanmax(lons)),
        )
    for plan in data.plans:
        for n, w in enumerate(plan.waypoints, 1):
            wpt = _sub(root, f"{g}wpt", lat=_f(_deg(w.lat)), lon=_f(_deg(w.lon)))
            _sub(wpt, f"{g}name", f"{plan.plan_id} {n} {w.maneuver_id}")
            _sub(wpt, f"{g}desc", f"{w.maneuver} of {data.system_label(plan.src)}")
    for tr in data.tracks:
        ok = _valid(np, tr)
        trk = _sub(root, f"{g}trk")
        _sub(trk, f"{g}name", tr.name)
        _sub(trk, f"{g}desc", f"IMC system 0x{tr.src:04X}")
        seg = _sub(trk, f"{g}trkseg")
        cols = (tr.time[ok], tr.lat[ok], tr.lon[ok], tr.depth[ok], tr.speed[ok], tr.course[ok])
        for t, lat, lon, d, sp, co in zip(*(c.tolist() for c in cols), strict=True):
            pt = _sub(seg, f"{g}trkpt", lat=_f(lat), lon=_f(lon))
            _sub(pt, f"{g}ele", _f(-d))
            _sub(pt, f"{g}time", iso(t))
            ext = _sub(_sub(pt, f"{g}extensions"), f"{x}TrackPointExtension")
            _sub(ext, f"{x}depth", _f(d))
            _sub(ext, f"{x}speed", _f(sp))
            _sub(ext, f"{x}course", _f(co))
    ET.indent(root, space=" ")
    return '<?xml version="1.0" encoding="UTF-8"?>\n' + ET.tostring(root, encoding="unicode") + "\n"


# -- GeoJSON ---------------------------------------------------------------------------------------


def geojson(data: LogTracks) -> dict[str, Any]:
    np = geodesy.need_numpy()
    features: list[dict[str, Any]] = []
    for tr in data.tracks:
        ok = _valid(np, tr)
        coords = [[a, b] for a, b in zip(tr.lon[ok].tolist(), tr.lat[ok].tolist(), strict=True)]
        if not coords:
            continue
        geometry: dict[str, Any] = (
            {"type": "LineString", "coordinates": coords}
            if len(coords) > 1
            else {"type": "Point", "coordinates": coords[0]}
        )
        t = tr.time[ok].tolist()
        features.append(
            {
                "type": "Feature",
                "geometry": geometry,
                "properties": {
                    "name": tr.name,
                    "system_id": tr.src,
                    "kind": "track",
                    "times": [iso(v) for v in t],
                    "timestamps": t,
                    "depth": [v if np.isfinite(v) else None for v in tr.depth[ok].tolist()],
                },
            }
        )
    for plan in data.plans:
        for n, w in enumerate(plan.waypoints, 1):
            features.append(
                {
                    "type": "Feature",
                    "geometry": {"type": "Point", "coordinates": [_deg(w.lon), _deg(w.lat)]},
                    "properties": {
                        "name": f"{plan.plan_id} {n} {w.maneuver_id}",
                        "kind": "waypoint",
                        "plan_id": plan.plan_id,
                        "system": data.system_label(plan.src),
                        "maneuver": w.maneuver,
                        "z": w.z,
                        "z_units": w.z_units,
                    },
                }
            )
    out: dict[str, Any] = {"type": "FeatureCollection", "features": features}
    lons = [c for f in features for c in _lons(f["geometry"])]
    lats = [c for f in features for c in _lats(f["geometry"])]
    if lons:
        out["bbox"] = [min(lons), min(lats), max(lons), max(lats)]
    return out


def _lons(geom: dict[str, Any]) -> list[float]:
    c = geom["coordinates"]
    return [c[0]] if geom["type"] == "Point" else [p[0] for p in c]


def _lats(geom: dict[str, Any]) -> list[float]:
    c = geom["coordinates"]
    return [c[1]] if geom["type"] == "Point" else [p[1] for p in c]
