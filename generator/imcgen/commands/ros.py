"""`imcgen log rosbag`: a log as a rosbag2 of its spec's ROS 2 messages (the thin layer
over ``imcgen.tools.ros``).

imcgen log rosbag LOG -o BAG [--storage mcap|sqlite3] [-m NAME] [--from T] [--to T] [--src ID]

A topic per message type and source system (``/imc/<src hex>/<abbrev>``), CDR, the
types those of the interface package ``imcgen generate --backend ros2`` writes for the
log's spec. A cut or corrupt log: everything before the fault is in the bag, the
problem is one line on stderr and the exit status that of ``log export`` (3: read in
part).
"""

from __future__ import annotations

import argparse
from collections.abc import Callable
from pathlib import Path
from typing import Any

from imcgen import report
from imcgen.tools.log import reader as lib


def add_arguments(
    sub: Any, common: Callable[..., None], filters: Callable[[argparse.ArgumentParser], None]
) -> None:
    q = sub.add_parser(
        "rosbag", help="a rosbag2 (MCAP storage, CDR) of the spec's ROS 2 messages (rosbags)"
    )
    common(q)
    filters(q)
    q.add_argument(
        "--out", "-o", type=Path, required=True, help="the bag: a folder, which must not exist"
    )
    q.add_argument(
        "--storage",
        choices=("mcap", "sqlite3"),
        default="mcap",
        help="rosbag2's storage: mcap or sqlite3 (default: mcap)",
    )


def run(args: argparse.Namespace, log: lib.OpenLog, filters: dict[str, Any]) -> int:
    """The bag of ``log`` (opened by ``imcgen log``, with a spec that fits it), with the
    exit status and the one line for every problem of ``log export``."""
    from imcgen.codegen.layout import Layout
    from imcgen.spec.loader import load
    from imcgen.tools import packages
    from imcgen.tools import ros as librs

    if args.out.exists():
        return report.error(f"{args.out}: already exists (a bag is written into a new folder)")
    pkg = log.pkg
    try:
        conv = librs.RosConverter(Layout(load(packages.spec_file(pkg.xml))), pkg.module)
    except librs.RosError as e:
        return report.error(str(e))
    progress = lib.Progress("rosbag")
    messages = lib.Decoded(log, args.message, filters, progress)

    faults: list[str] = []
    counts: dict[str, int] = {}
    args.out.parent.mkdir(parents=True, exist_ok=True)
    try:
        counts = librs.write_rosbag(args.out, conv, iter(messages), storage=args.storage)
    except log.lsf.LogError as e:
        faults.append(str(e))
    except librs.RosError as e:
        return report.error(str(e))
    finally:
        progress.done()
    if messages.skipped:
        report.warn(f"{messages.skipped} packet(s) the spec cannot decode left out")
    faults = log.faults() + faults
    if not faults:
        report.note(f"{sum(counts.values()):,} messages on {len(counts)} topics into {args.out}")
    return report.finish(log.reader.problems, faults, lib.PARTIAL)
