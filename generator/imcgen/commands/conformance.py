"""`imcgen conformance`: run the IMC conformance suite (the corpus of binary
vectors and the runner that ship with imcgen) against any implementation that
speaks the testee protocol: `imcgen conformance --testee-command "PROGRAM ARGS"
--spec IMC.xml [--failures FILE] [--report DIR]`.

A thin shell: the runner and its command line are the suite's own library
(`conformance/lib/`, found with imcgen.resources.conformance_root()), the same
code conformance/run calls in a checkout.
"""

from __future__ import annotations

import argparse
import importlib
import sys
from types import ModuleType

from imcgen.resources import conformance_root


def _run_cli() -> ModuleType:
    lib = str(conformance_root() / "lib")
    if lib not in sys.path:
        sys.path.insert(0, lib)
    return importlib.import_module("run_cli")


def add_arguments(p: argparse.ArgumentParser) -> None:
    p.description = (
        "Run the IMC conformance suite against an implementation: any program that"
        " reads one JSON request per line on stdin and writes one JSON reply per line"
        " (the testee protocol of the suite's README), or imcgen's own backends."
        " The committed corpus of the spec (found by its MD5) and seeded random"
        " messages are decoded and encoded by the testee and compared byte for byte."
    )
    p.epilog = (
        "Exit status 0 when every check passed or is listed in the failure list, 1 on"
        " any miss (a listed failure that passes is a miss too), 2 on bad arguments."
        f" The suite: {_where()}."
    )
    p.formatter_class = argparse.RawDescriptionHelpFormatter
    try:
        _run_cli().add_arguments(p)
    except RuntimeError as e:  # the conformance folder is missing: say so when run
        p.set_defaults(_missing=str(e))


def _where() -> str:
    try:
        return str(conformance_root())
    except RuntimeError:
        return "missing"


def run(args: argparse.Namespace) -> int:
    missing = getattr(args, "_missing", None)
    if missing:
        print(f"imcgen conformance: {missing}", file=sys.stderr)
        return 2
    return int(_run_cli().run(args, "imcgen conformance"))
