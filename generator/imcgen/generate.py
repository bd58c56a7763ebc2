"""`imcgen generate`: render backends into an output folder."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from . import backends
from .render import write_tree
from .spec import load

DEFAULT_SPEC = "spec/IMC.xml"
DEFAULT_OUT = "generated"


def generate(
    spec_path: str | Path, out: str | Path, names: list[str] | None = None, quiet: bool = True
) -> list[str]:
    """Generate the named backends (all by default) into out/<backend>/.
    Returns the paths written or removed, relative to out."""
    spec = load(spec_path)
    mods = backends.available()
    selected = names or list(mods)
    changed: list[str] = []
    for name in selected:
        mod = mods[name]
        files = mod.render(spec)
        log = None if quiet else (lambda s: print(s, file=sys.stderr))
        for rel in write_tree(Path(out) / name, files, log=log):
            changed.append(f"{name}/{rel}")
    return changed


def add_arguments(p: argparse.ArgumentParser) -> None:
    names = ", ".join(backends.available()) or "none"
    p.add_argument(
        "--spec", default=DEFAULT_SPEC, help=f"the IMC.xml to read (default: {DEFAULT_SPEC})"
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
        "-v", "--verbose", action="store_true", help="list every file written or removed"
    )


def run(args: argparse.Namespace) -> int:
    mods = backends.available()
    for name in args.backend or []:
        if name not in mods:
            print(
                f"imcgen generate: unknown backend {name!r} (known: {', '.join(mods)})",
                file=sys.stderr,
            )
            return 1
    try:
        changed = generate(args.spec, args.out, args.backend, quiet=not args.verbose)
    except (RuntimeError, OSError) as e:
        # a backend's formatter missing or failing, an unwritable --out: say what, no traceback
        print(f"imcgen generate: {e}", file=sys.stderr)
        return 1
    print(f"{len(changed)} file(s) changed under {args.out}")
    return 0
