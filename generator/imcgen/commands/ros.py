"""`imcgen log rosbag`: a log as a rosbag2 of its spec's ROS 2 messages (the thin layer
over ``imcgen.tools.ros``).

imcgen log rosbag LOG -o BAG [--storage mcap|sqlite3] [-m NAME] [--from T] [--to T] [--src ID]

A topic per message type and source system (``/imc/<src hex>/<abbrev>``), CDR, the
types those of the interface package ``imcgen generate --backend ros2`` writes for the
log's spec. A cut or corrupt log: everything before the fault is in the bag, the
problem is one line on stderr and the exit status 1.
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
        help="rosbag2's storage (default: mcap)",
    )


def _fail(text: str) -> int:
    print(f"imcgen log: {text}", file=sys.stderr)
    return 1


def run(args: argparse.Namespace) -> int:
    from imcgen.codegen.layout import Layout
    from imcgen.spec.loader import load
    from imcgen.tools import packages
    from imcgen.tools import ros as librs

    if args.out.exists():
        return _fail(f"{args.out}: already exists (a bag is written into a new folder)")
    spec_path = args.spec or lib.find_spec(args.log)
    if spec_path is None and args.log.exists():
        return _fail(f"{args.log}: the log has no spec (IMC.xml): pass --spec")
    pkg, reader = lib.open_log(args.log, args.spec)
    assert spec_path is not None
    try:
        conv = librs.RosConverter(
            Layout(load(packages.spec_file(lib.spec_bytes(spec_path)))), pkg.module
        )
    except librs.RosError as e:
        return _fail(str(e))
    filters = {"src": args.src, "src_ent": args.src_ent, "start": args.start, "end": args.end}
    progress = lib.Progress("rosbag")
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

    status = 0
    try:
        counts = librs.write_rosbag(args.out, conv, messages(), storage=args.storage)
    except pkg.lsf.LogError as e:
        progress.done()
        return _fail(f"{e} (the bag holds every message before it)")
    except librs.RosError as e:
        progress.done()
        return _fail(str(e))
    progress.done()
    for p in reader.problems:
        print(f"imcgen log: warning: {p}", file=sys.stderr)
    print(
        f"{sum(counts.values()):,} messages on {len(counts)} topics into {args.out}"
        + (f" ({skipped} undecodable packets left out)" if skipped else ""),
        file=sys.stderr,
    )
    return status
