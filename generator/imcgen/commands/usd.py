"""`imcgen log usd` and `imcgen log plot`: the thin layer over ``logusd`` and ``logplot``.

imcgen log usd LOG... -o mission.usda|.usdc|.usd|.usdz [--rate R] [--origin LAT,LON,H] [--gap S]
                [--jobs N]
imcgen log plot LOG... -o tracks.png|.svg [--origin LAT,LON,H] [--gap S]
"""

from __future__ import annotations

import argparse
import os
from collections.abc import Callable
from pathlib import Path
from typing import Any

from imcgen import report
from imcgen.tools.log import reader as lib
from imcgen.tools.log import stage
from imcgen.tools.log import usd as logusd
from imcgen.tools.log.geodesy import need_numpy


def add_arguments(sub: Any, common: Callable[..., None]) -> None:
    q = sub.add_parser("usd", help="the vehicles as a time-sampled OpenUSD stage (usd-core)")
    common(q, many=True)
    q.add_argument(
        "--out",
        "-o",
        type=Path,
        required=True,
        help="the stage: .usda, .usdc or .usd (crate), one layer written by one process; "
        ".usdz, a package of a root layer and a crate layer per vehicle, written in parallel",
    )
    q.add_argument(
        "--rate",
        type=float,
        help="time codes per second (default: that of the densest EstimatedState stream)",
    )
    q.add_argument(
        "--jobs",
        "-j",
        type=int,
        metavar="N",
        help="for .usdz: the processes writing the vehicles' layers, at most one a vehicle "
        f"(default: one a core, {os.cpu_count() or 1} here); .usda/.usdc/.usd take 1 only",
    )
    _frame(q)
    q = sub.add_parser("plot", help="a map of the tracks and depth over time (matplotlib)")
    common(q, many=True)
    q.add_argument("--out", "-o", type=Path, required=True, help="the picture: .png or .svg")
    _frame(q)


def _frame(q: argparse.ArgumentParser) -> None:
    q.add_argument(
        "--origin",
        metavar="LAT,LON,HEIGHT",
        help="the local origin, degrees, degrees, metres (default: the first position)",
    )
    q.add_argument(
        "--gap",
        type=float,
        default=30.0,
        metavar="S",
        help="split a track where EstimatedState stops longer than S seconds (default 30)",
    )


def run(args: argparse.Namespace) -> int:
    origin = logusd.Origin.parse(args.origin) if args.origin else None
    command = args.log_command
    need_numpy(command)  # a missing dependency is said before the logs are read
    if command == "usd":
        logusd.check_jobs(args.out, args.jobs)
        stage._pxr()
    else:
        from imcgen.tools.log import plot as logplot

        logplot.matplotlib_pyplot()
    mission = logusd.read_mission(args.logs, args.spec, command)
    args.out.parent.mkdir(parents=True, exist_ok=True)
    if command == "usd":
        progress = lib.Progress("usd", total=sum(len(v) for v in mission.vehicles))
        try:
            info = logusd.write_stage(
                mission,
                args.out,
                rate=args.rate,
                origin=origin,
                gap=args.gap,
                jobs=args.jobs,
                progress=progress.update,
            )
        finally:
            progress.done()
        total = sum(info.vehicles.values())
        if not mission.faults:  # else the fault's line is the one line
            report.note(
                f"{total:,} samples of {len(info.vehicles)} vehicle(s) "
                f"({', '.join(info.vehicles)}) at {info.rate:g} time codes per second, "
                f"{info.plans} plan(s), into {info.path}"
            )
    else:
        logplot.plot(mission, args.out, origin=origin, gap=args.gap)
        if not mission.faults:
            report.note(f"{len(mission.vehicles)} track(s) into {args.out}")
    return report.finish(mission.warnings, mission.faults, lib.PARTIAL)
