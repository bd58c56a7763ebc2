"""`imcgen log mcap`: a log as an MCAP file for Foxglove (the thin layer over
``imcgen.tools.mcapexport``).

imcgen log mcap LOG -o mission.mcap [--compression zstd|lz4|none] [-m NAME] [--from T]
                [--to T] [--src ID] [--src-ent ID]

A channel per message type and source system (and entity, where the log has several)
with the message's JSON Schema and its canonical JSON, foxglove.LocationFix,
FrameTransform and PoseInFrame from EstimatedState and foxglove.Log from LogBookEntry,
the spec attached. A cut or corrupt log: the file holds everything
before the fault, the problem is one line on stderr and the exit status that of
``log export`` (3: read in part).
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
        "mcap", help="an MCAP file for Foxglove: JSON channels with schemas, map and log panels"
    )
    common(q)
    filters(q)
    q.add_argument("--out", "-o", type=Path, required=True, help="the .mcap file")
    q.add_argument(
        "--compression",
        choices=("zstd", "lz4", "none"),
        default="zstd",
        help="the chunks' compression: zstd, lz4 or none (default: zstd)",
    )


def run(args: argparse.Namespace, log: lib.OpenLog, filters: dict[str, Any]) -> int:
    """The export of ``log`` (opened by ``imcgen log``, with a spec that fits it) as
    ``log export`` does it: its exit status and one line for every problem."""
    from imcgen.codegen.layout import Layout
    from imcgen.spec.loader import load
    from imcgen.tools import mcapexport as lib_mcap
    from imcgen.tools import packages

    try:
        lib_mcap._writer_module()
    except lib_mcap.McapError as e:
        return report.error(str(e))
    pkg = log.pkg
    lay = Layout(load(packages.spec_file(pkg.xml)))
    lib.read_all(log)  # once into memory, for the export's passes; a fault is one of log.faults()
    try:
        systems = lib.system_name(log.reader, pkg.module)
    except log.lsf.LogError:
        systems = {}  # the export below meets the fault and says so
    progress = lib.Progress("mcap")
    result = lib_mcap.Result()
    faults: list[str] = []
    args.out.parent.mkdir(parents=True, exist_ok=True)
    try:
        lib_mcap.export_log(
            args.out,
            lay,
            pkg.xml,
            log.reader,
            pkg.module.decode,
            message=args.message,
            filters=filters,
            systems=systems,
            compression=args.compression,
            result=result,
            progress=progress,
        )
    except log.lsf.LogError as e:
        faults.append(str(e))
    finally:
        progress.done()
    if result.skipped:
        report.warn(f"{result.skipped} packet(s) the spec cannot decode left out")
    faults = log.faults() + faults
    if not faults:
        report.note(
            f"{result.messages:,} messages on {len(result.counts)} channels into {args.out}"
        )
    return report.finish(log.reader.problems, faults, lib.PARTIAL)
