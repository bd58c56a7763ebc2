"""The pieces of an OpenUSD stage of a mission, written through usd-core's Sdf API: the
world and its NED frame, a vehicle's prim, proxy and track, the plans, the stage's
metadata, and the checks of what a stage is asked to be (``imcgen.tools.log.usd`` has
the stage's full description)."""

from __future__ import annotations

import math
from collections import deque
from collections.abc import Sequence
from dataclasses import dataclass
from itertools import repeat
from pathlib import Path
from typing import Any

from imcgen.tools.log import reader as lib
from imcgen.tools.log.geodesy import Origin, local_ned, need_numpy, rotations, transforms
from imcgen.tools.log.mission import (
    FIELDS,
    Mission,
    Vehicle,
    densest_rate,
    first_origin,
    prim_name,
    segments,
    waypoint_ned,
)

USD_HINT = "imcgen log usd needs usd-core: pip install 'imcgen[usd]' (or pip install usd-core)"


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
        np = need_numpy()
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
    np = need_numpy()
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
