"""`imcgen generate`: the command line over ``imcgen.codegen.generate``."""

from __future__ import annotations

import argparse
import sys

from imcgen.codegen import backends
from imcgen.codegen.generate import DEFAULT_OUT, DEFAULT_SPEC, generate


def add_arguments(p: argparse.ArgumentParser) -> None:
    names = ", ".join(backends.names()) or "none"
    p.add_argument(
        "--spec",
        default=DEFAULT_SPEC,
        help=f"the IMC.xml (or IMC.xml.gz) to read (default: {DEFAULT_SPEC})",
    )
    p.add_argument(
        "--out",
        default=DEFAULT_OUT,
        help=f"output folder; each backend writes into OUT/NAME/ (default: {DEFAULT_OUT})",
    )
    p.add_argument(
        "--backend",
        action="append",
        metavar="NAME",
        help=f"a backend to generate; repeat for several (default: all of {names})",
    )
    p.add_argument(
        "-j",
        "--jobs",
        type=int,
        metavar="N",
        help="render backends in up to N processes (default: one per core; 1: in this one)",
    )
    p.add_argument(
        "-v",
        "--verbose",
        action="store_true",
        help="list every file written or removed (default: only the count)",
    )
    p.add_argument(
        "--strict",
        action="store_true",
        help="make the spec's warnings errors: generate nothing from a spec with any",
    )


def run(args: argparse.Namespace) -> int:
    mods = backends.names()
    if args.jobs is not None and args.jobs < 1:
        print(f"imcgen generate: --jobs must be at least 1, not {args.jobs}", file=sys.stderr)
        return 1
    for name in args.backend or []:
        if name not in mods:
            print(
                f"imcgen generate: unknown backend {name!r} (known: {', '.join(mods)})",
                file=sys.stderr,
            )
            return 1
    try:
        changed = generate(
            args.spec,
            args.out,
            args.backend,
            quiet=not args.verbose,
            jobs=args.jobs,
            strict=args.strict,
        )
    except (RuntimeError, OSError) as e:
        # a backend's formatter missing or failing, an unwritable --out: say what, no traceback
        print(f"imcgen generate: {e}", file=sys.stderr)
        return 1
    if not getattr(args, "quiet", False):
        print(f"{len(changed)} file(s) changed under {args.out}")
    return 0
