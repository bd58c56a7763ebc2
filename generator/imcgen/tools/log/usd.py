"""A log's vehicles as a time-sampled OpenUSD stage: the library under ``imcgen log usd``.

What it builds (``write_stage``), from the EstimatedState of one log or several:

- Stage metadata: ``upAxis`` Z, ``metersPerUnit`` 1, ``timeCodesPerSecond`` (and
  ``framesPerSecond``) the rate, ``startTimeCode`` 0, ``endTimeCode`` the last sample;
  time code = (t - t0) x rate, t0 the first EstimatedState of all vehicles.
  ``customLayerData["imc"]`` holds t0, the rate, the origin and the logs.
- ``/World`` (the default prim) and under it ``/World/NED``, whose constant transform
  takes IMC's navigation frame (x north, y east, z down) to the stage's Z-up ENU frame
  (x east, y north, z up). Everything under it is in IMC's own axes and metres,
  relative to one local origin: the first vehicle's first position, or one given.
- ``/World/NED/Vehicles/<name>`` per vehicle (header ``src``; ``name`` its Announce
  ``sys_name`` made a valid prim name): one time-sampled ``xformOp:transform`` (a 4x4
  matrix a sample: the rotation of IMC's Z-Y-X Euler angles, R = Rz(psi) Ry(theta)
  Rx(phi), body to NED, and the position in the origin's NED frame: one time sample a
  sample for the pose rather than a translate's and an orient's, time samples being
  what a stage costs to write), and
  time-sampled ``imc:depth``, ``imc:altitude`` and ``imc:speedOverGround``
  (|(u, v, w)|). The raw EstimatedState values are custom array attributes
  ``imc:EstimatedState:<field>``, one element per time sample in time-sample order
  (with ``imc:EstimatedState:timestamp`` and ``imc:timeCode``): a time sample per
  value would cost as much again per field. A child ``Proxy`` (a capsule along the
  body's x axis and a fin on its top) shows the vehicle in any viewer.
- ``/World/NED/Tracks/<name>``: the track as linear ``BasisCurves``, one curve per run
  of samples without a gap longer than ``gap`` seconds.
- ``/World/NED/Plans/<name>_<plan>``: the waypoints of each plan the vehicle
  executed (a PlanControlState EXECUTING naming a PlanSpecification the log holds),
  as ``Points`` and a linear curve in maneuver order.

Positions are exact WGS-84: each sample's own (lat, lon, height) to ECEF, plus its
(x, y, z) displacement along the NED axes at that (lat, lon), then to the NED frame at
the origin, so a reference point that moves mid-mission (DUNE may move it) does not
move the track. The attitude is IMC's (phi, theta, psi) as it is: the tilt between a
vehicle's own NED frame and the origin's (0.009 degrees a kilometre apart) is left out.

The samples are numpy arrays (``Vehicle``) and the layer is written through the Sdf API
inside one ``Sdf.ChangeBlock``: arrays in one call each, time samples in one
``Sdf.Layer.SetTimeSample`` call each (driven by ``map``, not a Python loop), since
usd-core's Python API has no bulk setter of time samples (docs/logs.md has the
measurements). That is for one process: a ``.usdz`` stage is a package (one
uncompressed zip) of a small root layer (the stage's metadata, /World, /World/NED, the
plans) whose subLayers are a crate layer per vehicle (its prim and its track), those
written and saved by forked worker processes side by side (``_write_package``), and the
composed stage is the single layer's, prim for prim and sample for sample.
usd-core is needed only by ``write_stage`` (``pip install 'imcgen[usd]'``).
"""

from __future__ import annotations

import math
import os
import re
import signal
from collections import deque
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from itertools import repeat
from pathlib import Path
from typing import Any

from imcgen.tools.log import reader as lib

#: WGS-84 semi-major axis (m) and flattening
WGS84_A = 6378137.0
WGS84_F = 1.0 / 298.257223563
WGS84_E2 = WGS84_F * (2.0 - WGS84_F)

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

USD_HINT = "imcgen log usd needs usd-core: pip install 'imcgen[usd]' (or pip install usd-core)"


def _np(command: str = "usd") -> Any:
    """numpy, or the one line that names the extra to install for ``command``."""
    try:
        import numpy
    except ImportError:
        raise lib.LogCommandError(
            f"imcgen log {command} needs numpy: pip install 'imcgen[{command}]'"
        ) from None
    return numpy


# -- the samples -----------------------------------------------------------------------------------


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


def read_mission(paths: Sequence[Path], spec: Path | None = None, command: str = "usd") -> Mission:
    """The EstimatedState of every vehicle in the logs (folders, data files or trees of
    log folders), merged in time order; their Announce names; the executed plans.
    ``command`` (usd or plot) names the extra to install when numpy is missing."""
    np = _np(command)
    logs = lib.find_logs(paths)
    names: dict[int, str] = {}
    pieces: dict[int, list[dict[str, Any]]] = {}
    specs: dict[tuple[int, str], list[Waypoint]] = {}
    executed: list[tuple[int, str]] = []
    mission = Mission([], logs=[str(p) for p in logs])
    for path in logs:
        opened = lib.open_log(path, spec)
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
        cols = {k: np.concatenate([p[k] for p in parts]) for k in parts[0]}
        order = np.argsort(cols["timestamp"], kind="stable")
        cols = {k: v[order] for k, v in cols.items()}
        t = cols["timestamp"]
        dup = np.zeros(len(t), dtype=bool)
        dup[1:] = t[1:] == t[:-1]
        if dup.any():
            mission.warnings.append(
                f"0x{s:04X}: {int(dup.sum())} EstimatedState stamped like the one before "
                "dropped (one time sample per time)"
            )
            cols = {k: v[~dup] for k, v in cols.items()}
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


# -- WGS-84 and the local frame --------------------------------------------------------------------


def ecef(lat: Any, lon: Any, height: Any) -> Any:
    """Geodetic (rad, rad, m) to ECEF (m), rows of (X, Y, Z)."""
    np = _np()
    lat, lon, height = np.asarray(lat), np.asarray(lon), np.asarray(height)
    s, c = np.sin(lat), np.cos(lat)
    n = WGS84_A / np.sqrt(1.0 - WGS84_E2 * s * s)
    return np.stack(
        [
            (n + height) * c * np.cos(lon),
            (n + height) * c * np.sin(lon),
            (n * (1.0 - WGS84_E2) + height) * s,
        ],
        axis=-1,
    )


def ned_axes(lat: Any, lon: Any) -> Any:
    """The NED axes at (lat, lon) in ECEF: shape (..., 3 axes, 3), rows north, east, down."""
    np = _np()
    sl, cl = np.sin(lat), np.cos(lat)
    so, co = np.sin(lon), np.cos(lon)
    zero = np.zeros_like(sl)
    return np.stack(
        [
            np.stack([-sl * co, -sl * so, cl], axis=-1),
            np.stack([-so, co, zero], axis=-1),
            np.stack([-cl * co, -cl * so, -sl], axis=-1),
        ],
        axis=-2,
    )


def geodetic(p: Any) -> tuple[float, float, float]:
    """ECEF (m) to geodetic (rad, rad, m), by fixed-point iteration on the latitude."""
    x, y, z = (float(v) for v in p)
    lon = math.atan2(y, x)
    r = math.hypot(x, y)
    lat = math.atan2(z, r * (1.0 - WGS84_E2))
    h = 0.0
    for _ in range(10):
        n = WGS84_A / math.sqrt(1.0 - WGS84_E2 * math.sin(lat) ** 2)
        h = (
            r / math.cos(lat) - n
            if abs(lat) < math.pi / 4
            else z / math.sin(lat) - n * (1 - WGS84_E2)
        )
        lat = math.atan2(z, r * (1.0 - WGS84_E2 * n / (n + h)))
    return lat, lon, h


@dataclass
class Origin:
    """The stage's local origin: geodetic (rad, rad, m), its ECEF point and NED axes."""

    lat: float
    lon: float
    height: float

    def __post_init__(self) -> None:
        self.point = ecef(self.lat, self.lon, self.height)
        self.axes = ned_axes(self.lat, self.lon)

    @classmethod
    def parse(cls, text: str) -> Origin:
        """``LAT,LON,HEIGHT`` in degrees, degrees and metres."""
        try:
            lat, lon, h = (float(v) for v in text.split(","))
        except ValueError:
            raise lib.LogCommandError(
                f"--origin {text!r}: expected LAT,LON,HEIGHT (degrees, degrees, metres)"
            ) from None
        if not (abs(lat) <= 90 and abs(lon) <= 360 and math.isfinite(h)):
            raise lib.LogCommandError(f"--origin {text!r}: latitude or longitude out of range")
        return cls(math.radians(lat), math.radians(lon), h)


def ecef_positions(cols: dict[str, Any]) -> Any:
    """Each sample's position in ECEF: its (lat, lon, height) displaced by (x, y, z)
    along the NED axes there."""
    np = _np()
    base = ecef(cols["lat"], cols["lon"], cols["height"])
    axes = ned_axes(cols["lat"], cols["lon"])
    d = np.stack([cols["x"], cols["y"], cols["z"]], axis=-1)
    return base + np.einsum("ni,nij->nj", d, axes)


def first_origin(vehicles: Sequence[Vehicle]) -> Origin:
    """The first position of the vehicle sampled first."""
    first = min(vehicles, key=lambda v: (float(v.columns["timestamp"][0]), v.src))
    one = {k: v[:1] for k, v in first.columns.items()}
    lat, lon, h = geodetic(ecef_positions(one)[0])
    return Origin(lat, lon, h)


def local_ned(cols: dict[str, Any], origin: Origin) -> Any:
    """Positions (n, 3) in the origin's NED frame, metres."""
    np = _np()
    return np.asarray((ecef_positions(cols) - origin.point) @ origin.axes.T)


def rotations(phi: Any, theta: Any, psi: Any) -> Any:
    """R = Rz(psi) Ry(theta) Rx(phi) (body to NED, column vectors), shape (n, 3, 3): IMC's
    Z-Y-X Euler angles."""
    np = _np()
    cf, sf = np.cos(phi), np.sin(phi)
    ct, st = np.cos(theta), np.sin(theta)
    cp, sp = np.cos(psi), np.sin(psi)
    r = np.empty((len(cf), 3, 3))
    r[:, 0, 0] = cp * ct
    r[:, 0, 1] = cp * st * sf - sp * cf
    r[:, 0, 2] = cp * st * cf + sp * sf
    r[:, 1, 0] = sp * ct
    r[:, 1, 1] = sp * st * sf + cp * cf
    r[:, 1, 2] = sp * st * cf - cp * sf
    r[:, 2, 0] = -st
    r[:, 2, 1] = ct * sf
    r[:, 2, 2] = ct * cf
    return r


def transforms(pos: Any, rot: Any) -> Any:
    """USD's row-vector 4x4 matrices (n, 4, 4) of rotations ``rot`` (column-vector, as
    ``rotations`` gives them) then translations ``pos``: the rotation transposed in the
    upper 3x3, the translation in the last row."""
    np = _np()
    m = np.zeros((len(pos), 4, 4))
    m[:, :3, :3] = rot.transpose(0, 2, 1)
    m[:, 3, :3] = pos
    m[:, 3, 3] = 1.0
    return m


def segments(t: Any, gap: float) -> list[int]:
    """The lengths of the runs of samples with no step longer than ``gap`` seconds."""
    np = _np()
    if not len(t):
        return []
    cuts = np.flatnonzero(np.diff(t) > gap) + 1
    edges = np.concatenate([[0], cuts, [len(t)]])
    return [int(n) for n in np.diff(edges)]


def densest_rate(vehicles: Sequence[Vehicle]) -> float:
    """Samples per second of the densest EstimatedState stream (from its median step),
    rounded to three significant digits; 1 for a single sample."""
    np = _np()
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
    np = _np()
    lat = np.array([w.lat for w in plan.waypoints])
    lon = np.array([w.lon for w in plan.waypoints])
    h = np.array(
        [
            surface - w.z if w.z_units == _Z_DEPTH else (w.z if w.z_units == _Z_HEIGHT else surface)
            for w in plan.waypoints
        ]
    )
    return np.asarray((ecef(lat, lon, h) - origin.point) @ origin.axes.T)


# -- the stage -------------------------------------------------------------------------------------


@dataclass
class StageInfo:
    path: Path
    vehicles: dict[str, int]
    rate: float
    t0: float
    end: float
    origin: tuple[float, float, float]
    plans: int


#: row-vector (USD) matrix taking NED (x north, y east, z down) to ENU (x east, y north, z up)
NED_TO_ENU = (
    (0.0, 1.0, 0.0, 0.0),
    (1.0, 0.0, 0.0, 0.0),
    (0.0, 0.0, -1.0, 0.0),
    (0.0,) * 3 + (1.0,),
)

_COLOURS = (
    (0.12, 0.47, 0.71),
    (1.0, 0.5, 0.05),
    (0.17, 0.63, 0.17),
    (0.84, 0.15, 0.16),
    (0.58, 0.4, 0.74),
    (0.55, 0.34, 0.29),
    (0.89, 0.47, 0.76),
    (0.5, 0.5, 0.5),
)


def colour(i: int) -> tuple[float, float, float]:
    return _COLOURS[i % len(_COLOURS)]


def _pxr() -> Any:
    try:
        from pxr import Gf, Sdf, Vt
    except ImportError:
        raise lib.LogCommandError(USD_HINT) from None
    return Gf, Sdf, Vt


class _Specs:
    """The Sdf spec makers the writers share (usd-core imported once)."""

    def __init__(self) -> None:
        self.Gf, self.Sdf, self.Vt = _pxr()
        self.names = self.Sdf.ValueTypeNames

    def prim(self, parent: Any, name: str, type_name: str, *, over: bool = False) -> Any:
        Sdf = self.Sdf
        return Sdf.PrimSpec(
            parent, name, Sdf.SpecifierOver if over else Sdf.SpecifierDef, type_name
        )

    def attr(
        self,
        spec: Any,
        name: str,
        type_: Any,
        value: Any = None,
        *,
        custom: bool = False,
        uniform: bool = False,
    ) -> Any:
        Sdf = self.Sdf
        a = Sdf.AttributeSpec(
            spec,
            name,
            type_,
            Sdf.VariabilityUniform if uniform else Sdf.VariabilityVarying,
            custom,
        )
        if value is not None:
            a.default = value
        return a

    def drawn(self, spec: Any, points: Any, width: float, rgb: tuple[float, ...]) -> None:
        """What a viewer draws of a gprim ``spec``: its ``points`` (an (N, 3) array),
        one width and one colour for all, and their extent."""
        np = _np()
        Gf, Vt, names = self.Gf, self.Vt, self.names
        pts = Vt.Vec3fArray.FromNumpy(np.ascontiguousarray(points, dtype=np.float32))
        self.attr(spec, "points", names.Point3fArray, pts)
        w = self.attr(spec, "widths", names.FloatArray, Vt.FloatArray([width]))
        w.SetInfo("interpolation", "constant")
        colour_ = Vt.Vec3fArray([Gf.Vec3f(*rgb)])
        c = self.attr(spec, "primvars:displayColor", names.Color3fArray, colour_)
        c.SetInfo("interpolation", "constant")
        lo, hi = points.min(axis=0), points.max(axis=0)
        extent = Vt.Vec3fArray([Gf.Vec3f(*lo.tolist()), Gf.Vec3f(*hi.tolist())])
        self.attr(spec, "extent", names.Float3Array, extent)

    def ops(self, spec: Any, order: Sequence[str]) -> None:
        self.attr(
            spec,
            "xformOpOrder",
            self.names.TokenArray,
            self.Vt.TokenArray(list(order)),
            uniform=True,
        )


class _Clock:
    """Wall clock and this process's CPU per phase: ``lap(phase)`` adds the time since
    the last lap to ``phase`` (None: to none)."""

    def __init__(self, phases: Sequence[str]) -> None:
        import time

        self._time = time
        self.wall = dict.fromkeys(phases, 0.0)
        self.cpu = dict.fromkeys(phases, 0.0)
        self.mark = [time.perf_counter(), time.process_time()]

    def lap(self, phase: str | None) -> None:
        now = [self._time.perf_counter(), self._time.process_time()]
        if phase:
            self.wall[phase] += now[0] - self.mark[0]
            self.cpu[phase] += now[1] - self.mark[1]
        self.mark[:] = now

    def timings(self) -> dict[str, float]:
        return {**self.wall, **{f"{k} cpu": v for k, v in self.cpu.items()}}


@dataclass
class _Frame:
    """What every vehicle's prims need of the whole stage."""

    t0: float
    rate: float
    origin: Origin
    gap: float


def _check(
    mission: Mission, out: Path, rate: float | None, origin: Origin | None, gap: float
) -> tuple[list[Vehicle], _Frame, float]:
    """The vehicles with samples, the frame and the end time code; bad input refused."""
    vehicles = [v for v in mission.vehicles if len(v)]
    if not vehicles:
        where = ", ".join(mission.logs) or "the logs"
        raise lib.LogCommandError(f"{where}: no EstimatedState in it: no vehicle to place")
    if not out.name.endswith(STAGE_SUFFIXES):
        raise lib.LogCommandError(f"{out}: the stage's name ends in .usda, .usdc, .usd or .usdz")
    if rate is not None and not (rate > 0 and math.isfinite(rate)):
        raise lib.LogCommandError(f"--rate {rate}: expected a positive number")
    if not (gap > 0):
        raise lib.LogCommandError(f"--gap {gap}: expected a positive number of seconds")
    rate = rate or densest_rate(vehicles)
    origin = origin or first_origin(vehicles)
    t0 = min(float(v.columns["timestamp"][0]) for v in vehicles)
    end = max(float(v.columns["timestamp"][-1]) - t0 for v in vehicles) * rate
    return vehicles, _Frame(t0, rate, origin, gap), end


def check_jobs(out: Path, jobs: int | None) -> None:
    """Refuses a ``jobs`` that writing ``out`` cannot take: fewer than 1, or more than 1
    for a stage of one layer (only a .usdz package is written in parallel)."""
    if jobs is not None and jobs < 1:
        raise lib.LogCommandError(f"--jobs {jobs}: expected at least 1")
    if jobs not in (None, 1) and not out.name.endswith(".usdz"):
        raise lib.LogCommandError(
            f"--jobs {jobs}: only a .usdz stage is written in parallel "
            f"({out.name} is one layer, written by one process)"
        )


#: the names a stage may have: one layer (text or crate), or a package of layers
STAGE_SUFFIXES = (".usda", ".usdc", ".usd", ".usdz")


def write_stage(
    mission: Mission,
    out: Path,
    *,
    rate: float | None = None,
    origin: Origin | None = None,
    gap: float = 30.0,
    timings: dict[str, float] | None = None,
    jobs: int | None = None,
    progress: Callable[[int], None] | None = None,
) -> StageInfo:
    """The mission as a stage in ``out``: ``.usda``, ``.usdc`` or ``.usd`` (crate), one
    layer written by this process; or ``.usdz``, a package of a root layer and a layer
    per vehicle written by ``jobs`` processes (default: one a core; ``_write_package``).
    ``progress``, when given, is called with the samples written so far as each
    vehicle is done.
    ``timings``, when given, gets the seconds (wall clock, and the CPU as
    ``"<phase> cpu"``) spent computing the samples (``compute``), authoring their time
    samples (``samples``), authoring the rest (``author``) and saving the layers
    (``save``); for a package these are summed over the vehicles' layers, and
    ``workers`` (their wall clock, the CPU of the processes) and ``package`` (the root
    layer and the zip) are added."""
    vehicles, frame, end = _check(mission, out, rate, origin, gap)
    check_jobs(out, jobs)
    if out.name.endswith(".usdz"):
        return _write_package(mission, vehicles, frame, end, out, timings, jobs, progress)
    clock = _Clock(("compute", "samples", "author", "save"))
    s = _Specs()
    tmp = out.with_name(f".{out.name}.tmp{os.getpid()}{out.suffix}")
    layer = _new_layer(s, out, tmp)
    counts: dict[str, int] = {}
    try:
        with s.Sdf.ChangeBlock():
            ned = _world(s, layer)
            groups = {n: s.prim(ned, n, "Scope") for n in ("Vehicles", "Tracks")}
            for i, v in enumerate(vehicles):
                _vehicle(s, groups["Vehicles"], groups["Tracks"], v, i, frame, clock)
                counts[v.name] = len(v)
                if progress is not None:
                    progress(sum(counts.values()))
            plans = _plans_prims(s, ned, mission, vehicles, frame)
            _stage_metadata(s, layer, mission, frame, end)
        clock.lap(None)
        if not layer.Save():
            raise lib.LogCommandError(f"{out}: cannot write it")
        del layer
        clock.lap("save")
        if timings is not None:
            timings.update(clock.timings())
        os.replace(tmp, out)
    finally:
        if tmp.exists():
            tmp.unlink()
    return _info(out, counts, frame, end, plans)


def _info(out: Path, counts: dict[str, int], frame: _Frame, end: float, plans: int) -> StageInfo:
    o = frame.origin
    return StageInfo(
        out,
        counts,
        frame.rate,
        frame.t0,
        end,
        (math.degrees(o.lat), math.degrees(o.lon), o.height),
        plans,
    )


def _new_layer(s: _Specs, out: Path, tmp: Path) -> Any:
    try:
        out.parent.mkdir(parents=True, exist_ok=True)
        layer = s.Sdf.Layer.CreateNew(str(tmp))
    except (OSError, RuntimeError) as e:  # Tf.ErrorException is a RuntimeError
        raise lib.LogCommandError(f"{out}: cannot write it ({str(e).strip()[:200]})") from None
    if layer is None:
        raise lib.LogCommandError(f"{out}: cannot write it")
    return layer


def _world(s: _Specs, layer: Any) -> Any:
    """``/World`` (the default prim) and ``/World/NED``, which it returns."""
    layer.defaultPrim = "World"
    world = s.Sdf.PrimSpec(layer, "World", s.Sdf.SpecifierDef, "Xform")
    ned = s.prim(world, "NED", "Xform")
    s.attr(ned, "xformOp:transform", s.names.Matrix4d, s.Gf.Matrix4d(*NED_TO_ENU))
    s.ops(ned, ["xformOp:transform"])
    ned.customData = {"imc": {"frame": "NED (x north, y east, z down) at the origin"}}
    return ned


def _vehicle(
    s: _Specs, vehicles: Any, tracks: Any, v: Vehicle, i: int, frame: _Frame, clock: _Clock
) -> None:
    """The vehicle's prim under ``vehicles`` (its time samples, raw arrays and proxy)
    and its track under ``tracks``; ``i`` picks its colour."""
    np = _np()
    Gf, Vt, names = s.Gf, s.Vt, s.names
    prim, attr = s.prim, s.attr
    layer = vehicles.layer
    cols = v.columns
    t = cols["timestamp"]
    tc = ((t - frame.t0) * frame.rate).tolist()
    clock.lap(None)
    pos = local_ned(cols, frame.origin)
    mats = transforms(pos, rotations(cols["phi"], cols["theta"], cols["psi"]))
    speed = np.sqrt(cols["u"] ** 2 + cols["v"] ** 2 + cols["w"] ** 2)
    clock.lap("compute")
    vp = prim(vehicles, v.name, "Xform")
    vp.customData = {"imc": {"src": v.src, "sys_name": v.label or v.name, "samples": len(v)}}
    pose = attr(vp, "xformOp:transform", names.Matrix4d)
    s.ops(vp, ["xformOp:transform"])
    depth = attr(vp, "imc:depth", names.Float, custom=True)
    alt = attr(vp, "imc:altitude", names.Float, custom=True)
    sog = attr(vp, "imc:speedOverGround", names.Float, custom=True)
    st = layer.SetTimeSample
    for path, values in (
        (pose.path, Vt.Matrix4dArray.FromNumpy(mats)),
        (depth.path, cols["depth"].tolist()),
        (alt.path, cols["alt"].tolist()),
        (sog.path, speed.tolist()),
    ):
        # one Sdf call per sample, driven from C (map), not a Python loop:
        # usd-core's Python API has no bulk setter of time samples
        deque(map(st, repeat(path, len(tc)), tc, values), maxlen=0)
    clock.lap("samples")
    attr(
        vp,
        "imc:timeCode",
        names.DoubleArray,
        Vt.DoubleArray.FromNumpy(np.asarray(tc)),
        custom=True,
    )
    for k in ("timestamp", *FIELDS):
        typ, arr = (
            (names.DoubleArray, Vt.DoubleArray)
            if k in ("timestamp", "lat", "lon")
            else (names.FloatArray, Vt.FloatArray)
        )
        data = np.ascontiguousarray(
            cols[k], dtype=np.float64 if arr is Vt.DoubleArray else np.float32
        )
        attr(vp, f"imc:EstimatedState:{k}", typ, arr.FromNumpy(data), custom=True)
    _proxy(prim, attr, names, Vt, Gf, vp, colour(i))
    clock.lap("author")
    # the track
    counts_ = segments(t, frame.gap)
    tk = prim(tracks, v.name, "BasisCurves")
    attr(tk, "type", names.Token, "linear", uniform=True)
    attr(tk, "curveVertexCounts", names.IntArray, Vt.IntArray(counts_))
    tk.customData = {"imc": {"src": v.src}}
    s.drawn(tk, pos, 0.2, colour(i))


def _plans_prims(
    s: _Specs, ned: Any, mission: Mission, vehicles: Sequence[Vehicle], frame: _Frame
) -> int:
    """``Plans`` under ``ned`` (when a vehicle executed one): how many plans."""
    Vt, names = s.Vt, s.names
    prim, attr = s.prim, s.attr
    by_src = {v.src: (i, v) for i, v in enumerate(vehicles)}
    plans = [p for p in mission.plans if p.src in by_src]
    if not plans:
        return 0
    pg = prim(ned, "Plans", "Scope")
    used: set[str] = set()
    for p in plans:
        i, v = by_src[p.src]
        name = prim_name(f"{v.name}_{p.plan_id}")
        while name in used:
            name += "_"
        used.add(name)
        wp = waypoint_ned(p, float(v.columns["height"][0]), frame.origin)
        pp = prim(pg, name, "Xform")
        pp.customData = {"imc": {"src": p.src, "plan_id": p.plan_id}}
        ps = prim(pp, "Waypoints", "Points")
        s.drawn(ps, wp, 1.0, colour(i))
        attr(
            ps,
            "imc:maneuverId",
            names.StringArray,
            Vt.StringArray([w.maneuver_id for w in p.waypoints]),
            custom=True,
        )
        attr(
            ps,
            "imc:maneuver",
            names.StringArray,
            Vt.StringArray([w.maneuver for w in p.waypoints]),
            custom=True,
        )
        pc = prim(pp, "Path", "BasisCurves")
        attr(pc, "type", names.Token, "linear", uniform=True)
        attr(pc, "curveVertexCounts", names.IntArray, Vt.IntArray([len(p.waypoints)]))
        s.drawn(pc, wp, 0.1, colour(i))
    return len(plans)


def _time_metadata(layer: Any, frame: _Frame, end: float) -> None:
    layer.timeCodesPerSecond = frame.rate
    layer.framesPerSecond = frame.rate
    layer.startTimeCode = 0.0
    layer.endTimeCode = end


def _stage_metadata(s: _Specs, layer: Any, mission: Mission, frame: _Frame, end: float) -> None:
    root = layer.pseudoRoot
    root.SetInfo("upAxis", "Z")
    root.SetInfo("metersPerUnit", 1.0)
    _time_metadata(layer, frame, end)
    o = frame.origin
    layer.customLayerData = {
        "imc": {
            "t0": frame.t0,
            "rate": frame.rate,
            "origin": {
                "lat": math.degrees(o.lat),
                "lon": math.degrees(o.lon),
                "height": o.height,
            },
            "logs": s.Vt.StringArray(mission.logs),
            "gap": frame.gap,
        }
    }


# -- the package: a layer per vehicle, written in parallel -----------------------------------------

#: the root layer's name in a .usdz package, and the folder of the vehicles' layers
PACKAGE_ROOT = "root.usda"
PACKAGE_VEHICLES = "vehicles"


def _vehicle_layer(v: Vehicle) -> str:
    """A vehicle's layer's path in the package (and in the folder it is written to
    before it is zipped)."""
    return f"{PACKAGE_VEHICLES}/{v.name}.usdc"


def deal(sizes: Sequence[int], jobs: int) -> list[list[int]]:
    """The indexes of ``sizes`` dealt to at most ``jobs`` bins, longest first, each to
    the bin with the least so far (no empty bin)."""
    bins: list[list[int]] = [[] for _ in range(max(1, min(jobs, len(sizes))))]
    load = [0] * len(bins)
    for i in sorted(range(len(sizes)), key=lambda k: (-sizes[k], k)):
        b = load.index(min(load))
        bins[b].append(i)
        load[b] += sizes[i]
    return bins


def _vehicle_layers(
    vehicles: Sequence[Vehicle],
    which: Sequence[int],
    frame: _Frame,
    end: float,
    package: Path,
    done: Callable[[int], None],
) -> dict[str, float]:
    """The layers of the vehicles ``which`` (indexes into ``vehicles``), one a vehicle,
    at its place in the ``package`` folder: its prims under ``over`` specs of /World/NED/Vehicles and
    /World/NED/Tracks, and the root's time codes per second (a sublayer's own rate would
    scale its times). ``done`` is called with each vehicle's samples once its layer is
    saved. The phases' timings."""
    clock = _Clock(("compute", "samples", "author", "save"))
    s = _Specs()
    for i in which:
        v = vehicles[i]
        path = package / _vehicle_layer(v)
        layer = s.Sdf.Layer.CreateNew(str(path))
        if layer is None:
            raise lib.LogCommandError(f"{path}: cannot write it")
        with s.Sdf.ChangeBlock():
            world = s.Sdf.PrimSpec(layer, "World", s.Sdf.SpecifierOver)
            ned = s.prim(world, "NED", "", over=True)
            groups = [s.prim(ned, n, "", over=True) for n in ("Vehicles", "Tracks")]
            _vehicle(s, groups[0], groups[1], v, i, frame, clock)
            _time_metadata(layer, frame, end)
        clock.lap(None)
        if not layer.Save():
            raise lib.LogCommandError(f"{path}: cannot write it")
        del layer
        clock.lap("save")
        done(len(v))
    return clock.timings()


def _run_jobs(
    vehicles: Sequence[Vehicle],
    bins: list[list[int]],
    frame: _Frame,
    end: float,
    package: Path,
    progress: Callable[[int], None] | None,
) -> list[dict[str, float]]:
    """The bins' layers written by a forked process each (by this process for one bin):
    the timings of each. A process that fails or is killed: LogCommandError naming its
    vehicles, the others stopped at once. A worker sends a JSON line as each vehicle is
    done (``{"done": samples}``), then one with its timings or its error."""
    written = [0]

    def count(n: int) -> None:
        written[0] += n
        if progress is not None:
            progress(written[0])

    if len(bins) == 1:
        try:
            return [_vehicle_layers(vehicles, bins[0], frame, end, package, count)]
        except Exception as e:  # noqa: BLE001 - what a forked worker would report
            raise lib.LogCommandError(_failed(vehicles, bins[0], _why(e))) from None
    import json
    import selectors

    children: dict[int, tuple[int, list[int]]] = {}
    results: list[dict[str, float]] = []
    try:
        for b in bins:
            r, w = os.pipe()
            pid = os.fork()
            if pid == 0:  # the worker: it never returns into the caller's code
                code = 1
                try:
                    signal.signal(signal.SIGTERM, signal.SIG_DFL)  # the parent's stop
                    os.close(r)

                    def send(msg: dict[str, Any], w: int = w) -> None:
                        line = (json.dumps(msg) + "\n").encode()
                        while line:
                            line = line[os.write(w, line) :]

                    try:
                        timings = _vehicle_layers(
                            vehicles, b, frame, end, package, lambda n: send({"done": n})
                        )
                        msg: dict[str, Any] = {"timings": timings}
                        code = 0
                    except BaseException as e:  # noqa: BLE001 - Ctrl-C too: reported, exit 1
                        msg = {"error": _why(e)}
                    send(msg)
                finally:
                    os._exit(code)
            os.close(w)
            children[pid] = (r, b)
        sel = selectors.DefaultSelector()
        data: dict[int, bytes] = {}
        last: dict[int, dict[str, Any]] = {}
        for pid, (r, _) in children.items():
            sel.register(r, selectors.EVENT_READ, pid)
            data[pid] = b""
            last[pid] = {}
        while children:
            for key, _ in sel.select():
                pid = key.data
                r, b = children[pid]
                chunk = os.read(r, 65536)
                if chunk:
                    *lines, data[pid] = (data[pid] + chunk).split(b"\n")
                    for line in lines:
                        try:
                            got = json.loads(line)
                        except ValueError:
                            got = {}
                        if isinstance(got, dict) and isinstance(got.get("done"), int):
                            count(got["done"])
                        elif isinstance(got, dict):
                            last[pid] = got
                    continue
                sel.unregister(r)  # EOF: the worker is done
                os.close(r)
                _, status = os.waitpid(pid, 0)
                del children[pid]
                msg = last[pid]
                if status == 0 and "timings" in msg:
                    results.append(msg["timings"])
                    continue
                if "error" in msg:
                    why = str(msg["error"])
                elif os.WIFSIGNALED(status):
                    why = f"ended by signal {os.WTERMSIG(status)}"
                else:
                    why = f"exit status {os.waitstatus_to_exitcode(status)}"
                sel.close()
                raise lib.LogCommandError(_failed(vehicles, b, why))
    finally:
        for pid, (r, _) in children.items():  # left by an error or Ctrl-C: stopped
            os.close(r)
            try:
                os.kill(pid, signal.SIGTERM)
            except ProcessLookupError:
                pass
            os.waitpid(pid, 0)
    return results


def _why(e: BaseException) -> str:
    text = str(e).strip()
    if not isinstance(e, lib.LogCommandError):
        text = f"{type(e).__name__}: {text}" if text else type(e).__name__
    return text[:500]


def _failed(vehicles: Sequence[Vehicle], which: Sequence[int], why: str) -> str:
    names = ", ".join(vehicles[i].name for i in which)
    return f"the worker writing the layer(s) of {names} failed: {why}"


def zip_stored(dest: Path, files: Sequence[tuple[Path, str]]) -> None:
    """A zip of ``files`` ((path, name in the archive), in that order) as a usdz package
    wants it: stored (no compression), each file's data on a 64-byte boundary (padded
    by the local header's extra field). The data is copied by the kernel
    (``os.copy_file_range``) and checksummed once: 0.3 s of CPU for 256 MB of layers,
    where ``Sdf.ZipFileWriter`` takes 1.1 s (usd-core 26.11). No zip64: past 4 GiB,
    LogCommandError."""
    import struct
    import time
    import zlib

    now = time.localtime()
    dos_time = (now.tm_hour << 11) | (now.tm_min << 5) | (now.tm_sec // 2)
    dos_date = ((now.tm_year - 1980) << 9) | (now.tm_mon << 5) | now.tm_mday
    central = []
    with open(dest, "wb") as z:
        for path, name in files:
            raw = name.encode("ascii")
            with open(path, "rb") as src:
                size = os.fstat(src.fileno()).st_size
                offset = z.tell()
                pad = -(offset + 30 + len(raw)) % 64
                if 0 < pad < 4:  # an extra field is at least its 4-byte header
                    pad += 64
                if offset + 30 + len(raw) + pad + size >= 1 << 32:
                    raise lib.LogCommandError(
                        f"{dest.name}: over 4 GiB, more than a zip without zip64 holds "
                        "(write a .usdc stage)"
                    )
                crc = 0
                while chunk := src.read(1 << 24):
                    crc = zlib.crc32(chunk, crc)
                extra = struct.pack("<HH", 0x1986, pad - 4) + bytes(pad - 4) if pad else b""
                fixed = (20, 0, 0, dos_time, dos_date, crc, size, size, len(raw))
                z.write(struct.pack("<IHHHHHIIIHH", 0x04034B50, *fixed, len(extra)))
                z.write(raw + extra)
                z.flush()
                src.seek(0)
                _copy(src, z, size)
            central.append(
                struct.pack(
                    "<IHHHHHHIIIHHHHHII",
                    0x02014B50,
                    (3 << 8) | 20,  # made by: Unix, zip 2.0
                    *fixed,
                    0,  # extra field
                    0,  # comment
                    0,  # disk
                    0,  # internal attributes
                    0o100644 << 16,  # a regular file, rw-r--r--
                    offset,
                )
                + raw
            )
        start = z.tell()
        z.writelines(central)
        end = z.tell()
        n = len(central)
        z.write(struct.pack("<IHHHHIIH", 0x06054B50, 0, 0, n, n, end - start, start, 0))


def _copy(src: Any, dst: Any, size: int) -> None:
    """``size`` bytes from ``src`` to ``dst`` at their offsets, by the kernel where it
    can (else through this process)."""
    import errno
    import shutil

    done = 0
    try:
        while done < size:
            n = os.copy_file_range(src.fileno(), dst.fileno(), size - done)
            if n <= 0:
                raise OSError(errno.EIO, f"{src.name}: shorter than it was")
            done += n
    except OSError as e:
        if e.errno not in (errno.EXDEV, errno.ENOSYS, errno.EINVAL, errno.EOPNOTSUPP) or done:
            raise
        shutil.copyfileobj(src, dst)
    dst.seek(0, os.SEEK_END)


def _on_sigterm() -> Any:
    """SIGTERM (``timeout``, ``kill``) made SystemExit(143) in the main thread while the
    package is written, so the workers are stopped and the temporary layers removed as
    on Ctrl-C: the handler it replaced (None off the main thread)."""
    import threading

    if threading.current_thread() is not threading.main_thread():
        return None

    def stop(signum: int, _frame: Any) -> None:
        raise SystemExit(128 + signum)

    return signal.signal(signal.SIGTERM, stop)


def _write_package(
    mission: Mission,
    vehicles: list[Vehicle],
    frame: _Frame,
    end: float,
    out: Path,
    timings: dict[str, float] | None,
    jobs: int | None,
    progress: Callable[[int], None] | None = None,
) -> StageInfo:
    """The stage as a .usdz package (uncompressed zip, the root layer first): the root
    layer (the stage's metadata, /World, /World/NED, empty Vehicles and Tracks scopes
    whose ``primOrder`` keeps the vehicles' order, the plans) with the vehicles' layers
    as its subLayers, those written in parallel by ``jobs`` processes (vehicles dealt
    longest first). The layers are written to a temporary folder beside ``out`` that
    goes away whatever happens; ``out`` appears only once complete."""
    import importlib.util
    import shutil
    import tempfile
    import time

    if importlib.util.find_spec("pxr") is None:  # said before any work, as _Specs says it
        raise lib.LogCommandError(USD_HINT)
    jobs = jobs or os.cpu_count() or 1
    bins = deal([len(v) for v in vehicles], jobs)
    try:
        out.parent.mkdir(parents=True, exist_ok=True)
        tmpdir = Path(tempfile.mkdtemp(prefix=f".{out.name}.", dir=out.parent))
    except OSError as e:
        raise lib.LogCommandError(f"{out}: cannot write it ({e.strerror})") from None
    old = _on_sigterm()
    try:
        (tmpdir / PACKAGE_VEHICLES).mkdir()
        wall, cpu0, child0 = time.perf_counter(), time.process_time(), os.times()
        parts = _run_jobs(vehicles, bins, frame, end, tmpdir, progress)
        child1 = os.times()
        workers_wall = time.perf_counter() - wall
        workers_cpu = (
            time.process_time()
            - cpu0
            + child1.children_user
            + child1.children_system
            - child0.children_user
            - child0.children_system
        )
        # usd-core is used here only once the workers are done: a fork is safe before
        # it has started threads of its own (it does at its first layer)
        s = _Specs()
        clock = _Clock(("package",))
        root = _new_layer(s, out, tmpdir / PACKAGE_ROOT)
        with s.Sdf.ChangeBlock():
            ned = _world(s, root)
            for n in ("Vehicles", "Tracks"):
                g = s.prim(ned, n, "Scope")
                g.nameChildrenOrder = [v.name for v in vehicles]
            plans = _plans_prims(s, ned, mission, vehicles, frame)
            _stage_metadata(s, root, mission, frame, end)
            layers = [_vehicle_layer(v) for v in vehicles]
            root.subLayerPaths[:] = layers
        if not root.Save():
            raise lib.LogCommandError(f"{out}: cannot write it")
        del root
        zipped = tmpdir / f"package{out.suffix}"
        zip_stored(zipped, [(tmpdir / n, n) for n in [PACKAGE_ROOT, *layers]])
        os.replace(zipped, out)
        clock.lap("package")
    except RuntimeError as e:  # Tf.ErrorException
        raise lib.LogCommandError(f"{out}: cannot write it ({str(e).strip()[:300]})") from None
    except OSError as e:
        raise lib.LogCommandError(f"{out}: cannot write it ({e.strerror})") from None
    finally:
        shutil.rmtree(tmpdir, ignore_errors=True)
        if old is not None:
            signal.signal(signal.SIGTERM, old)
    if timings is not None:
        for k in ("compute", "samples", "author", "save"):
            for c in ("", " cpu"):
                timings[k + c] = sum(p[k + c] for p in parts)
        timings.update({"workers": workers_wall, "workers cpu": workers_cpu})
        timings.update(clock.timings())
    return _info(out, {v.name: len(v) for v in vehicles}, frame, end, plans)


def _proxy(
    prim: Any, attr: Any, names: Any, Vt: Any, Gf: Any, parent: Any, rgb: tuple[float, float, float]
) -> None:
    """A capsule 1.6 m long along the body's x axis and a fin on its top (body -z)."""
    colr = Vt.Vec3fArray([Gf.Vec3f(*rgb)])
    proxy = prim(parent, "Proxy", "Xform")
    body = prim(proxy, "Body", "Capsule")
    attr(body, "axis", names.Token, "X", uniform=True)
    attr(body, "height", names.Double, 1.4)
    attr(body, "radius", names.Double, 0.1)
    attr(
        body,
        "extent",
        names.Float3Array,
        Vt.Vec3fArray([Gf.Vec3f(-0.8, -0.1, -0.1), Gf.Vec3f(0.8, 0.1, 0.1)]),
    )
    attr(body, "primvars:displayColor", names.Color3fArray, colr).SetInfo(
        "interpolation", "constant"
    )
    fin = prim(proxy, "Fin", "Cube")
    attr(fin, "size", names.Double, 1.0)
    attr(fin, "xformOp:translate", names.Double3, Gf.Vec3d(-0.5, 0.0, -0.17))
    attr(fin, "xformOp:scale", names.Float3, Gf.Vec3f(0.2, 0.02, 0.15))
    attr(
        fin,
        "xformOpOrder",
        names.TokenArray,
        Vt.TokenArray(["xformOp:translate", "xformOp:scale"]),
        uniform=True,
    )
    attr(
        fin,
        "extent",
        names.Float3Array,
        Vt.Vec3fArray([Gf.Vec3f(-0.5, -0.5, -0.5), Gf.Vec3f(0.5, 0.5, 0.5)]),
    )
    attr(fin, "primvars:displayColor", names.Color3fArray, colr).SetInfo(
        "interpolation", "constant"
    )
