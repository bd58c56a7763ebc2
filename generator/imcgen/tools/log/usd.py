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

import os
from collections.abc import Callable
from pathlib import Path

from imcgen.tools.log import reader as lib
from imcgen.tools.log import stage
from imcgen.tools.log.geodesy import Origin, rotations, transforms
from imcgen.tools.log.mission import FIELDS, Mission, Vehicle, read_mission
from imcgen.tools.log.stage import (
    StageInfo,
    _check,
    _Clock,
    _info,
    _new_layer,
    _plans_prims,
    _Specs,
    _stage_metadata,
    _world,
    check_jobs,
    colour,
)
from imcgen.tools.log.usdz import _write_package, deal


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
                stage._vehicle(s, groups["Vehicles"], groups["Tracks"], v, i, frame, clock)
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


#: the OpenUSD export's API (its pieces live in mission, geodesy, stage and usdz)
__all__ = [
    "FIELDS",
    "Mission",
    "Origin",
    "StageInfo",
    "Vehicle",
    "check_jobs",
    "colour",
    "deal",
    "read_mission",
    "rotations",
    "transforms",
    "write_stage",
]
