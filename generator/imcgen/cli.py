"""The `imcgen` command line."""

from __future__ import annotations

import argparse
import importlib
import sys
from collections.abc import Sequence

from imcgen import __version__
from imcgen.spec.diagnostics import SpecError

#: subcommand -> (module, one-line help). Each module has add_arguments(p) and run(args) -> int.
COMMANDS: dict[str, tuple[str, str]] = {
    "check": (
        "imcgen.commands.check",
        "check an IMC.xml and print every problem as file:line: error: message",
    ),
    "generate": (
        "imcgen.codegen.generate",
        "generate code from an IMC.xml (default: spec/IMC.xml into generated/)",
    ),
    "docs": ("imcgen.codegen.docs", "write documentation for spec editors (Markdown or HTML)"),
    "diff": ("imcgen.commands.diff", "compare two IMC.xml versions for wire and API compatibility"),
    "log": (
        "imcgen.commands.log",
        "read LSF logs: info, dump, export (CSV, JSON lines, Parquet), cat, decode",
    ),
    "preview": (
        "imcgen.tools.preview",
        "serve live HTML docs of a spec on localhost, rebuilt on every change",
    ),
    "conformance": (
        "imcgen.commands.conformance",
        "run the conformance corpus against any implementation (--testee-command)",
    ),
    "net": ("imcgen.commands.net", "talk to IMC systems over UDP and TCP: listen, peers, send"),
}


class _PrintDir(argparse.Action):
    """--cmake-dir, --cargo-dir: print one of imcgen's data folders and exit."""

    def __call__(
        self,
        parser: argparse.ArgumentParser,
        namespace: argparse.Namespace,
        values: object,
        option_string: str | None = None,
    ) -> None:
        from imcgen import resources

        folder = resources.cmake_dir() if self.dest == "cmake_dir" else resources.cargo_dir()
        print(folder)
        parser.exit()


def build_parser(only: str | None = None) -> argparse.ArgumentParser:
    """The command line. Every command is listed; a command's module (and what it
    imports) is loaded only for `only`, the command being run, so that a build step's
    `imcgen generate` does not pay for the log, network and preview commands (None:
    every command's module, for a full parser)."""
    parser = argparse.ArgumentParser(
        prog="imcgen",
        description="Code generator for the IMC (Inter-Module Communication) protocol: "
        "reads an IMC.xml, checks it, and emits codecs and documentation.",
    )
    parser.add_argument("--version", action="version", version=f"imcgen {__version__}")
    parser.add_argument(
        "--cmake-dir",
        action=_PrintDir,
        nargs=0,
        help="print the folder of imcgenConfig.cmake (find_package(imcgen), imc_generate()) and exit",
    )
    parser.add_argument(
        "--cargo-dir",
        action=_PrintDir,
        nargs=0,
        help="print the folder of the crate imc that generates itself from $IMC_SPEC at build "
        "time (a path dependency) and exit",
    )
    sub = parser.add_subparsers(dest="command", metavar="COMMAND")
    for name, (modname, help_) in COMMANDS.items():
        p = sub.add_parser(name, help=help_, description=help_[0].upper() + help_[1:] + ".")
        if only is not None and name != only:
            continue
        mod = importlib.import_module(modname)
        mod.add_arguments(p)
        p.set_defaults(_run=mod.run)
    return parser


def command_of(argv: Sequence[str]) -> str:
    """The command an argument list runs ('' when it names none)."""
    for arg in argv:
        if not arg.startswith("-"):
            return arg if arg in COMMANDS else ""
    return ""


def main(argv: Sequence[str] | None = None) -> int:
    args_list = list(sys.argv[1:] if argv is None else argv)
    parser = build_parser(command_of(args_list))
    args = parser.parse_args(args_list)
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
