"""One log's vehicles as tracks: the part the NetCDF and map exports share.

A ``Track`` is one system's EstimatedState samples in time order (a sample stamped like
the one before it is dropped: one position a time), with each sample's own position in
degrees (``geodesy.positions_deg``: lat/lon/height displaced by x/y/z on WGS-84), its
depth and altitude, its attitude in degrees and its speed and course over ground.
``LogTracks`` adds what a map or a file's metadata needs: the system and entity names
(Announce, EntityInfo), the plans the vehicles executed (their waypoints, as the
OpenUSD stage draws them), the log's spec (the model, for units and descriptions).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from imcgen.tools.log import geodesy, mission
from imcgen.tools.log import reader as lib
from imcgen.tools.packages import Package

#: the EstimatedState fields a track reads
FIELDS = mission.FIELDS


@dataclass
class Track:
    src: int
    #: the Announce name (``0x%04X`` when the log has none)
    name: str
    #: seconds since the epoch, increasing
    time: Any
    lat: Any
    lon: Any
    #: height above the WGS-84 ellipsoid (m)
    height: Any
    #: the EstimatedState columns themselves (``FIELDS``), in the same order
    raw: dict[str, Any]

    def __len__(self) -> int:
        return len(self.time)

    @property
    def depth(self) -> Any:
        return self.raw["depth"]

    @property
    def altitude(self) -> Any:
        """EstimatedState.alt, NaN where it is negative (DUNE's -1: no bottom lock)."""
        np = geodesy.need_numpy()
        a = np.asarray(self.raw["alt"], dtype=np.float64)
        return np.where(a < 0, np.nan, a)

    @property
    def speed(self) -> Any:
        """Horizontal speed over ground (m/s): |(vx, vy)|, the NED ground velocity."""
        np = geodesy.need_numpy()
        return np.hypot(self.raw["vx"], self.raw["vy"])

    @property
    def course(self) -> Any:
        """Course over ground in degrees clockwise from north, [0, 360)."""
        np = geodesy.need_numpy()
        return np.mod(np.degrees(np.arctan2(self.raw["vy"], self.raw["vx"])), 360.0)

    def degrees(self, name: str) -> Any:
        """An EstimatedState angle (phi, theta, psi) in degrees."""
        np = geodesy.need_numpy()
        return np.degrees(self.raw[name])


@dataclass
class LogTracks:
    path: Path
    pkg: Package
    reader: Any
    tracks: list[Track]
    systems: dict[int, str]
    #: (system, entity id) -> label
    entities: dict[tuple[int, int], str]
    plans: list[mission.Plan] = field(default_factory=list)
    warnings: list[str] = field(default_factory=list)

    def system_label(self, src: int) -> str:
        return self.systems.get(src, f"0x{src:04X}")


def read_tracks(
    path: Path, spec: Path | None = None, filters: dict[str, Any] | None = None
) -> LogTracks:
    """The vehicles of one log (folder or data file), their names and executed plans;
    ``filters`` (src, src_ent, start, end) as ``imcgen log export`` takes them."""
    np = geodesy.need_numpy()
    filters = {k: v for k, v in (filters or {}).items() if v is not None}
    pkg, reader = lib.open_log(path, spec)
    imc = pkg.module
    out = LogTracks(path, pkg, reader, [], {}, {})
    try:
        reader.load()
        out.systems = lib.system_name(reader, imc)
        info = getattr(imc, "EntityInfo", None)
        if info is not None:
            for m in reader.messages(info):
                if isinstance(m, info):
                    out.entities[(m.src, m.id)] = m.label
        if not hasattr(imc, "EstimatedState") or (
            reader.id_of("EstimatedState") not in reader.stats.counts
        ):
            out.warnings.append(f"{path}: no EstimatedState: no track")
            table = None
        else:
            table = reader.table("EstimatedState", list(FIELDS), **filters)
        specs: dict[tuple[int, str], list[mission.Waypoint]] = {}
        executed: list[tuple[int, str]] = []
        mission._plans(reader, imc, specs, executed)
    except pkg.lsf.LogError as e:
        raise lib.LogCommandError(f"{path}: {e}") from None
    out.warnings += [f"{path}: {p}" for p in reader.problems]
    seen: set[tuple[int, str]] = set()
    for key in executed:
        if key not in seen and specs.get(key):
            seen.add(key)
            if filters.get("src") is None or key[0] in _as_set(filters["src"]):
                out.plans.append(mission.Plan(key[0], key[1], specs[key]))
    if table is None:
        return out
    src = np.asarray(table["src"])
    for s in sorted(set(src.tolist())):
        keep = src == s
        cols, dropped = mission.time_ordered(
            {k: np.asarray(table[k][keep], dtype=np.float64) for k in ("timestamp", *FIELDS)}
        )
        if dropped:
            out.warnings.append(
                f"{path}: 0x{s:04X}: {dropped} EstimatedState stamped like the one "
                "before dropped (one position a time)"
            )
        lat, lon, h = geodesy.positions_deg(cols)
        raw = {k: cols[k] for k in FIELDS}
        out.tracks.append(Track(s, out.system_label(s), cols["timestamp"], lat, lon, h, raw))
    return out


def _as_set(v: Any) -> set[int]:
    return {int(v)} if isinstance(v, int) else {int(x) for x in v}


def iso(t: float) -> str:
    """An epoch time as ISO 8601 UTC, to the microsecond."""
    import datetime
    import math

    if not math.isfinite(t):
        return ""
    try:
        d = datetime.datetime.fromtimestamp(t, tz=datetime.UTC)
    except (OverflowError, OSError, ValueError):
        return ""
    return d.strftime("%Y-%m-%dT%H:%M:%S.%fZ")
