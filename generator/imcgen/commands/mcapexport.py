"""`imcgen log mcap`: a log as an MCAP file for Foxglove (the thin layer over
``imcgen.tools.mcapexport``).

imcgen log mcap LOG -o mission.mcap [--compression zstd|lz4|none] [-m NAME] [--from T]
                [--to T] [--src ID] [--src-ent ID]

A channel per message type and source system with the message's JSON Schema and its
canonical JSON, foxglove.LocationFix from EstimatedState and foxglove.Log from
LogBookEntry, the spec attached. A cut or corrupt log: the file holds everything
before the fault, the problem is one line on stderr and the exit status 1.
"""

from __future__ import annotations

import argparse
import sys
from collections.abc import Callable, Iterator
from pathlib import Path
from typing import Any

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
        help="the chunks' compression (default: zstd)",
    )


def _fail(text: str) -> int:
    print(f"imcgen log: {text}", file=sys.stderr)
    return 1


def run(args: argparse.Namespace) -> int:
    from imcgen.codegen.layout import Layout
    from imcgen.spec.loader import load
    from imcgen.tools import mcapexport as lib_mcap
    from imcgen.tools import packages

    spec_path = args.spec or lib.find_spec(args.log)
    if spec_path is None and args.log.exists():
        return _fail(f"{args.log}: the log has no spec (IMC.xml): pass --spec")
    pkg, reader = lib.open_log(args.log, args.spec)
    assert spec_path is not None
    xml = lib.spec_bytes(spec_path)
    lay = Layout(load(packages.spec_file(xml)))
    try:
        lib_mcap._writer_module()
        systems = lib.system_name(reader, pkg.module)
    except lib_mcap.McapError as e:
        return _fail(str(e))
    except pkg.lsf.LogError:
        systems = {}  # the export below meets the fault and says so
    filters = {"src": args.src, "src_ent": args.src_ent, "start": args.start, "end": args.end}
    progress = lib.Progress("mcap")
    skipped = 0

    def messages() -> Iterator[Any]:
        nonlocal skipped
        for n, m in enumerate(reader.messages(message=args.message, **filters), 1):
            if isinstance(m, pkg.lsf.Packet):
                skipped += 1  # a packet its spec cannot decode
                continue
            yield m
            if n % 1000 == 0:
                progress.update(n)

    result = lib_mcap.Result()
    try:
        lib_mcap.export(
            args.out,
            lay,
            xml,
            messages(),
            systems=systems,
            compression=args.compression,
            result=result,
        )
    except pkg.lsf.LogError as e:
        progress.done()
        return _fail(f"{e} (the file holds the {result.messages:,} messages before it)")
    except OSError as e:
        progress.done()
        return _fail(f"{args.out}: {e.strerror or e}")
    progress.done()
    for p in reader.problems:
        print(f"imcgen log: warning: {p}", file=sys.stderr)
    print(
        f"{result.messages:,} messages on {len(result.counts)} channels into {args.out}"
        + (f" ({skipped} undecodable packets left out)" if skipped else ""),
        file=sys.stderr,
    )
    return 0
