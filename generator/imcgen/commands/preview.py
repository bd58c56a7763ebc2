"""`imcgen preview`: the command line over ``imcgen.tools.preview``."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from imcgen.tools.preview import HOST, serve


def add_arguments(p: argparse.ArgumentParser) -> None:
    p.epilog = (
        "Listens on 127.0.0.1 only. FILE (and OLD) are watched: on every save the docs are"
        " rebuilt and open pages reload by themselves. While a spec fails `imcgen check`,"
        " the page shows its diagnostics (file:line) instead of stale docs. Ctrl-C stops."
    )
    p.add_argument(
        "--spec", required=True, type=Path, metavar="FILE", help="the IMC.xml to preview and watch"
    )
    p.add_argument(
        "--compare",
        type=Path,
        metavar="OLD",
        help="mark the changes against this older IMC.xml (default: none)",
    )
    p.add_argument(
        "--port",
        type=int,
        default=8000,
        help="port on 127.0.0.1 (default 8000; 0 picks a free one)",
    )


def run(args: argparse.Namespace) -> int:
    if not 0 <= args.port <= 65535:
        print(f"imcgen preview: port {args.port} is not in 0..65535", file=sys.stderr)
        return 1
    try:
        serve(args.spec, args.compare, args.port)
    except OSError as e:
        print(f"imcgen preview: cannot listen on {HOST}:{args.port}: {e.strerror}", file=sys.stderr)
        return 1
    except KeyboardInterrupt:
        pass
    return 0
