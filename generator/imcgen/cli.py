"""The `imcgen` command line."""

from __future__ import annotations

import argparse
import importlib
import os
import sys
import warnings
from collections.abc import Sequence

from imcgen import __version__, report
from imcgen.spec.diagnostics import SpecError

#: subcommand -> (module, one-line help). Each module has add_arguments(p) and run(args) -> int.
COMMANDS: dict[str, tuple[str, str]] = {
    "check": (
        "imcgen.commands.check",
        "check an IMC.xml and print every problem as file:line: error: message",
    ),
    "generate": (
        "imcgen.commands.generate",
        "generate code from an IMC.xml (default: spec/IMC.xml into generated/)",
    ),
    "docs": ("imcgen.commands.docs", "write documentation for spec editors (Markdown or HTML)"),
    "diff": ("imcgen.commands.diff", "compare two IMC.xml versions for wire and API compatibility"),
    "log": (
        "imcgen.commands.log",
        (
            "read LSF logs: info, dump, export (CSV, JSON lines, Parquet, NetCDF, MAT, KML, "
            "GPX, GeoJSON), cat, decode, pcap (for Wireshark), mcap (for Foxglove), rosbag "
            "(ROS 2), usd (an OpenUSD stage), plot (a map and depth)"
        ),
    ),
    "preview": (
        "imcgen.commands.preview",
        "serve live HTML docs of a spec on localhost, rebuilt on every change",
    ),
    "conformance": (
        "imcgen.commands.conformance",
        "run the conformance corpus against any implementation (--testee-command)",
    ),
    "net": ("imcgen.commands.net", "talk to IMC systems over UDP and TCP: listen, peers, send"),
}

#: the exit status of every command, for its --help and the top-level one (README too)
EXIT_STATUS: dict[str, str] = {
    "check": "0 no spec has an error (warnings do not fail it), 1 one has",
    "generate": "0 generated, 1 an error (a broken spec: every diagnostic; else one line)",
    "docs": "0 written, 1 an error (a broken spec: every diagnostic; else one line)",
    "diff": "0 compatible (or breaking with the version bumped), 1 a broken spec or bad "
    "arguments, 2 wire-breaking without a version bump",
    "log": "0 done, 1 an error (one line), 3 read in part (a cut or corrupt log: what was "
    "before the fault is written); decode: 1 a packet did not decode",
    "preview": "0 stopped, 1 an error (one line)",
    "conformance": "0 every check passed or is a listed failure, 1 a miss, 2 bad arguments",
    "net": "0 done, 1 an error (one line), 2 bad arguments, 130 interrupted",
}
#: commands that print progress or notes on stderr: they take --quiet
QUIET = ("generate", "docs", "conformance", "preview")  # net, log: on each subcommand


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
        epilog="Exit status, by command: "
        + "; ".join(f"{k}: {v}" for k, v in EXIT_STATUS.items())
        + ". Every command: 2 for arguments it does not take (argparse), 130 interrupted.",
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
        if name in QUIET:
            p.add_argument(
                "-q",
                "--quiet",
                action="store_true",
                help="no progress or notes on stderr, only warnings and errors (default: off)",
            )
        _complete_help(p, f"Exit status: {EXIT_STATUS[name]}.")
        p.set_defaults(_run=mod.run)
    return parser


def _complete_help(p: argparse.ArgumentParser, status: str) -> None:
    """The exit status in the epilog of a command and of each of its subcommands that
    does not give it; a flag (an option that takes no value) whose help does not give
    its default: off."""
    if not p.epilog or "xit status" not in p.epilog:
        p.epilog = f"{p.epilog} {status}" if p.epilog else status
    for a in p._actions:
        if isinstance(a, argparse._SubParsersAction):
            for sp in a.choices.values():
                _complete_help(sp, status)
        elif (
            a.option_strings
            and a.nargs == 0
            and a.help
            and "default" not in a.help
            and not isinstance(a, (argparse._HelpAction, argparse._VersionAction))
        ):
            a.help += " (default: off)"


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
    report.reset(f"imcgen {args.command}", bool(getattr(args, "quiet", False)))
    warnings.showwarning = report.show_warning  # one clean line each, once
    try:
        return int(args._run(args))
    except SpecError as e:
        for d in e.diagnostics:
            print(d, file=sys.stderr)
        return 1
    except KeyboardInterrupt:
        return 130
    except Exception as e:
        # a failure nobody foresaw is still one line; IMCGEN_TRACEBACK=1 shows where
        if os.environ.get("IMCGEN_TRACEBACK"):
            raise
        return report.error(
            f"{type(e).__name__}: {e} (an imcgen bug: please report it; "
            "IMCGEN_TRACEBACK=1 shows the traceback)"
        )


if __name__ == "__main__":
    sys.exit(main())
