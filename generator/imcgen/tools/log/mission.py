"""A log's mission as numpy samples: each vehicle's EstimatedState columns (``Vehicle``),
its name from Announce, and the plans it executed with their waypoints (``Mission``,
``read_mission``); where a track has gaps (``segments``) and the densest sample rate."""

from __future__ import annotations

import math
import re
from collections.abc import Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from imcgen.tools.log import reader as lib
from imcgen.tools.log.geodesy import Origin, ecef, ecef_positions, geodetic, need_numpy

#: the EstimatedState fields kept as raw values (the header's timestamp too)
FIELDS = (
    "lat",
    "lon",
    "height",
    "x",
    "y",
    "z",
    "phi",
    "theta",
    "psi",
    "u",
    "v",
    "w",
    "vx",
    "vy",
    "vz",
    "p",
    "q",
    "r",
    "depth",
    "alt",
)


#: PlanControlState.state EXECUTING; ZUnits
_EXECUTING = 3


_Z_DEPTH, _Z_ALTITUDE, _Z_HEIGHT = 1, 2, 3


@dataclass
class Vehicle:
    """One system's EstimatedState samples, in time order: ``columns`` maps the
    timestamp and each field of ``FIELDS`` to a numpy array."""

    src: int
    name: str
    columns: dict[str, Any]
    #: the name as announced (``name`` is made a valid prim name from it)
    label: str = ""

    def __len__(self) -> int:
        return len(self.columns["timestamp"])


@dataclass
class Waypoint:
    maneuver_id: str
    maneuver: str
    lat: float
    lon: float
    z: float
    z_units: int


@dataclass
class Plan:
    src: int
    plan_id: str
    waypoints: list[Waypoint]


@dataclass
class Mission:
    vehicles: list[Vehicle]
    plans: list[Plan] = field(default_factory=list)
    logs: list[str] = field(default_factory=list)
    #: what was dropped or could not be read, one line each
    warnings: list[str] = field(default_factory=list)
    #: faults met in reading (a cut or corrupt stream): the samples before them are kept
    faults: list[str] = field(default_factory=list)


def prim_name(text: str) -> str:
    """A valid USD prim name for a text: letters, digits and underscores, not starting
    with a digit."""
    name = re.sub(r"[^A-Za-z0-9_]", "_", text)
    if not name or name[0].isdigit():
        name = "_" + name
    return name


def time_ordered(cols: dict[str, Any]) -> tuple[dict[str, Any], int]:
    """One vehicle's columns in time order (stable), a sample stamped like the one before
    it dropped (a stage, a track and a trajectory have one sample a time); and how many
    were dropped."""
    np = need_numpy()
    order = np.argsort(cols["timestamp"], kind="stable")
    cols = {k: v[order] for k, v in cols.items()}
    t = cols["timestamp"]
    dup = np.zeros(len(t), dtype=bool)
    dup[1:] = t[1:] == t[:-1]
    if not dup.any():
        return cols, 0
    return {k: v[~dup] for k, v in cols.items()}, int(dup.sum())


def read_mission(paths: Sequence[Path], spec: Path | None = None, command: str = "usd") -> Mission:
    """The EstimatedState of every vehicle in the logs (folders, data files or trees of
    log folders), merged in time order; their Announce names; the executed plans.
    ``command`` (usd or plot) names the extra to install when numpy is missing."""
    np = need_numpy(command)
    logs = lib.find_logs(paths)
    names: dict[int, str] = {}
    pieces: dict[int, list[dict[str, Any]]] = {}
    specs: dict[tuple[int, str], list[Waypoint]] = {}
    executed: list[tuple[int, str]] = []
    mission = Mission([], logs=[str(p) for p in logs])
    for path in logs:
        opened = lib.opened_log(path, spec)
        reader, imc = opened.reader, opened.pkg.module
        faults = lib.read_all(opened)  # read once, what is before a fault kept
        mission.faults += faults
        try:
            names.update(lib.system_name(reader, imc))
            if not hasattr(imc, "EstimatedState"):
                mission.warnings.append(f"{path}: its package has no EstimatedState")
                continue
            table = reader.table("EstimatedState", list(FIELDS))
            _plans(reader, imc, specs, executed)
        except opened.lsf.LogError as e:
            raise lib.LogCommandError(f"{path}: {e}") from None
        for p in reader.problems:
            if p not in faults:
                mission.warnings.append(p if p.startswith(str(path)) else f"{path}: {p}")
        src = table["src"]
        for s in sorted(set(src.tolist())):
            keep = src == s
            pieces.setdefault(s, []).append(
                {k: np.asarray(table[k][keep], dtype=np.float64) for k in ("timestamp", *FIELDS)}
            )
    for s, parts in sorted(pieces.items()):
        cols, dropped = time_ordered({k: np.concatenate([p[k] for p in parts]) for k in parts[0]})
        if dropped:
            mission.warnings.append(
                f"0x{s:04X}: {dropped} EstimatedState stamped like the one before "
                "dropped (one time sample per time)"
            )
        label = names.get(s, f"0x{s:04X}")
        mission.vehicles.append(Vehicle(s, names.get(s, f"system_0x{s:04X}"), cols, label))
    _unique_names(mission.vehicles)
    seen: set[tuple[int, str]] = set()
    for key in executed:
        if key in seen:
            continue
        seen.add(key)
        if specs.get(key):
            mission.plans.append(Plan(key[0], key[1], specs[key]))
    return mission


def _unique_names(vehicles: list[Vehicle]) -> None:
    used: set[str] = set()
    for v in vehicles:
        base = prim_name(v.name)
        name, n = base, 2
        while name in used:
            name, n = f"{base}_{n}", n + 1
        used.add(name)
        v.name = name


def _plans(
    reader: Any,
    imc: Any,
    specs: dict[tuple[int, str], list[Waypoint]],
    executed: list[tuple[int, str]],
) -> None:
    wanted = [getattr(imc, n) for n in ("PlanSpecification", "PlanControlState") if hasattr(imc, n)]
    if len(wanted) < 2:
        return
    spec_cls, state_cls = wanted
    for m in reader.messages(wanted):
        if isinstance(m, spec_cls):
            specs[(m.src, m.plan_id)] = _waypoints(m)
        elif isinstance(m, state_cls) and m.state == _EXECUTING and m.plan_id:
            executed.append((m.src, m.plan_id))


def _waypoints(spec: Any) -> list[Waypoint]:
    """The plan's maneuvers that have a position, from the start maneuver along the
    transitions, then any others in the plan's order."""
    mans = {pm.maneuver_id: pm for pm in spec.maneuvers}
    nexts: dict[str, str] = {}
    for t in getattr(spec, "transitions", []):
        nexts.setdefault(t.source_man, t.dest_man)
    order: list[str] = []
    cur = str(spec.start_man_id)
    while cur in mans and cur not in order:
        order.append(cur)
        cur = nexts.get(cur, "")
    order += [k for k in mans if k not in order]
    out: list[Waypoint] = []
    for k in order:
        data = mans[k].data
        if data is None or not all(hasattr(data, a) for a in ("lat", "lon")):
            continue
        out.append(
            Waypoint(
                k,
                data.ABBREV,
                float(data.lat),
                float(data.lon),
                float(getattr(data, "z", 0.0)),
                int(getattr(data, "z_units", 0)),
            )
        )
    return out


def first_origin(vehicles: Sequence[Vehicle]) -> Origin:
    """The first position of the vehicle sampled first."""
    first = min(vehicles, key=lambda v: (float(v.columns["timestamp"][0]), v.src))
    one = {k: v[:1] for k, v in first.columns.items()}
    lat, lon, h = geodetic(ecef_positions(one)[0])
    return Origin(lat, lon, h)


def segments(t: Any, gap: float) -> list[int]:
    """The lengths of the runs of samples with no step longer than ``gap`` seconds."""
    np = need_numpy()
    if not len(t):
        return []
    cuts = np.flatnonzero(np.diff(t) > gap) + 1
    edges = np.concatenate([[0], cuts, [len(t)]])
    return [int(n) for n in np.diff(edges)]


def densest_rate(vehicles: Sequence[Vehicle]) -> float:
    """Samples per second of the densest EstimatedState stream (from its median step),
    rounded to three significant digits; 1 for a single sample."""
    np = need_numpy()
    best = 0.0
    for v in vehicles:
        t = v.columns["timestamp"]
        if len(t) > 1:
            step = float(np.median(np.diff(t)))
            if step > 0:
                best = max(best, 1.0 / step)
    if best <= 0:
        return 1.0
    digits = 2 - math.floor(math.log10(best))
    return float(round(best, digits))


def waypoint_ned(plan: Plan, surface: float, origin: Origin) -> Any:
    """Waypoints in the origin's NED frame. A depth is taken below ``surface`` (the
    vehicle's first reference height), a height as it is; an altitude (the bottom is
    not known) or no z puts the point at the surface."""
    np = need_numpy()
    lat = np.array([w.lat for w in plan.waypoints])
    lon = np.array([w.lon for w in plan.waypoints])
    h = np.array(
        [
            surface - w.z if w.z_units == _Z_DEPTH else (w.z if w.z_units == _Z_HEIGHT else surface)
            for w in plan.waypoints
        ]
    )
    return np.asarray((ecef(lat, lon, h) - origin.point) @ origin.axes.T)
