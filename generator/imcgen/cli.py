"""The `imcgen` command line."""

from __future__ import annotations

import argparse
import importlib
import sys
from collections.abc import Sequence

from . import __version__
from .diagnostics import SpecError

#: subcommand -> (module, one-line help). Each module has add_arguments(p) and run(args) -> int.
COMMANDS: dict[str, tuple[str, str]] = {
    "check": (
        "imcgen.check_cmd",
        "check an IMC.xml and print every problem as file:line: error: message",
    ),
    "generate": (
        "imcgen.generate",
        "generate code from an IMC.xml (default: spec/IMC.xml into generated/)",
    ),
    "docs": ("imcgen.docs", "write documentation for spec editors (Markdown or HTML)"),
    "diff": ("imcgen.diff_cmd", "compare two IMC.xml versions for wire and API compatibility"),
    "log": (
        "imcgen.log_cmd",
        "read LSF logs: info, dump, export (CSV, JSON lines, Parquet), cat, decode",
    ),
    "preview": (
        "imcgen.preview",
        "serve live HTML docs of a spec on localhost, rebuilt on every change",
    ),
    "conformance": (
        "imcgen.conformance_cmd",
        "run the conformance corpus against any implementation (--testee-command)",
    ),
    "net": ("imcgen.net_cmd", "talk to IMC systems over UDP and TCP: listen, peers, send"),
}


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="imcgen",
        description="Code generator for the IMC (Inter-Module Communication) protocol: "
        "reads an IMC.xml, checks it, and emits codecs and documentation.",
    )
    parser.add_argument("--version", action="version", version=f"imcgen {__version__}")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND")
    for name, (modname, help_) in COMMANDS.items():
        try:
            mod = importlib.import_module(modname)
        except ModuleNotFoundError as e:
            if e.name != modname:
                raise
            continue
        p = sub.add_parser(name, help=help_, description=help_[0].upper() + help_[1:] + ".")
        mod.add_arguments(p)
        p.set_defaults(_run=mod.run)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    parser = build_parser()
    args = parser.parse_args(argv)
    if not getattr(args, "_run", None):
        parser.print_help()
        return 1
    try:
        return int(args._run(args))
    except SpecError as e:
        for d in e.diagnostics:
            print(d, file=sys.stderr)
        return 1
    except KeyboardInterrupt:
        return 130


if __name__ == "__main__":
    sys.exit(main())
