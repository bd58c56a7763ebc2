"""`imcgen docs`: the command line over ``imcgen.codegen.docs``."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from imcgen.codegen.docs import DEFAULT_FORMAT, DEFAULT_SPEC, FORMATS, render_docs
from imcgen.codegen.render import write_tree
from imcgen.spec.loader import load


def add_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument(
        "--spec",
        default=DEFAULT_SPEC,
        help=f"the IMC.xml (or IMC.xml.gz) to read (default: {DEFAULT_SPEC})",
    )
    p.add_argument(
        "--out", required=True, metavar="DIR", help="folder to write the pages into (required)"
    )
    p.add_argument(
        "--format",
        choices=list(FORMATS),
        default=None,
        help=f"md: Markdown pages; html: self-contained HTML pages"
        f" (default: {DEFAULT_FORMAT}, or html with --compare)",
    )
    p.add_argument(
        "--compare",
        metavar="OLD",
        help="an older IMC.xml (default: none): mark every message changed since OLD (added, wire-breaking,"
        " compatible, docs only), show old and new field tables side by side, and add a"
        " changes page (HTML; implies --format html)",
    )
    p.add_argument(
        "-v",
        "--verbose",
        action="store_true",
        help="list every file written or removed (default: only the count)",
    )


def run(args: argparse.Namespace) -> int:
    spec = load(args.spec)
    old = load(args.compare) if args.compare else None
    if old is not None and args.format == "md":
        print("imcgen docs: --compare is shown in HTML only; use --format html", file=sys.stderr)
        return 1
    args.format = args.format or ("html" if old is not None else DEFAULT_FORMAT)
    files = render_docs(spec, args.format, compare=old)
    log = (lambda s: print(s, file=sys.stderr)) if args.verbose else None
    try:
        changed = write_tree(Path(args.out), files, log=log)
    except OSError as e:
        print(f"imcgen docs: cannot write {args.out}: {e.strerror or e}", file=sys.stderr)
        return 1
    if not getattr(args, "quiet", False):
        print(
            f"{len(files)} {args.format} page(s) for {spec.name} {spec.version}"
            f" ({len(spec.messages)} messages) in {args.out}, {len(changed)} changed"
        )
    return 0
