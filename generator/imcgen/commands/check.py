"""`imcgen check SPEC`: every problem in one run, exit 1 on any error."""

from __future__ import annotations

import argparse
import sys

from imcgen.codegen.layout import layout
from imcgen.spec.check import check_spec
from imcgen.spec.diagnostics import strict, summarise
from imcgen.spec.loader import parse


def add_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument("spec", nargs="+", metavar="SPEC", help="IMC.xml file(s) to check")
    p.add_argument(
        "--fingerprints",
        action="store_true",
        help="after the ok line, print each message's wire fingerprint: ID ABBREV FINGERPRINT",
    )
    p.add_argument(
        "--strict",
        action="store_true",
        help="make every warning an error (for spec editors and CI)",
    )
    p.add_argument(
        "--all-warnings",
        action="store_true",
        help="print every warning (default: of each rule the first few, then how many more)",
    )
    p.description = (
        "Check IMC.xml specs: the loader's problems (unreadable file, malformed XML,"
        " missing or non-integer attributes) and the checker's consistency rules"
        " (see imcgen.spec.check). An error means the spec cannot be laid out or"
        " generated; a warning is suspicious but generable (docs/spec-editors.md"
        " lists each rule's level)."
    )
    p.epilog = (
        "Every problem of every SPEC is reported in one run, on stderr, as"
        " FILE:LINE: error: MESSAGE or FILE:LINE: warning: MESSAGE, sorted by line"
        " (line 0: the file itself could not be read); of each rule's warnings the first"
        " few, then FILE: warning: ... and N more of this kind (--all-warnings prints"
        " them all); then FILE: N error(s) for a SPEC"
        " with errors. For each SPEC without errors, one line FILE: ok: NAME VERSION,"
        " counts, MD5 and wire fingerprint"
        " (a hash of every byte layout: see imcgen.spec.fingerprint) goes to stdout. Exit status 0 when no SPEC has an error (warnings"
        " do not fail a spec, except with --strict), 1 otherwise."
    )


def run(args: argparse.Namespace) -> int:
    status = 0
    for path in args.spec:
        spec, diags = parse(path)
        if spec is not None:
            diags = diags + check_spec(spec)
        if args.strict:
            diags = strict(diags)
        if args.all_warnings:
            lines = [str(d) for d in sorted(diags)]
        else:
            lines = summarise(diags)
        for line in lines:
            print(line, file=sys.stderr)
        errors = sum(1 for d in diags if d.severity == "error")
        if errors or spec is None:
            print(f"{path}: {errors} error(s)", file=sys.stderr)
            status = 1
            continue
        warnings = len(diags) - errors
        lay = layout(spec)
        print(
            f"{path}: ok: {spec.name} {spec.version}, {len(spec.messages)} messages"
            f" ({len(spec.deprecated)} deprecated), {len(spec.groups)} groups,"
            f" md5 {spec.md5}, wire fingerprint {lay.wire_fingerprint}"
            + (f", {warnings} warning(s)" if warnings else "")
        )
        if args.fingerprints:
            for m in sorted(spec.messages, key=lambda m: m.id):
                print(f"  {m.id} {m.abbrev} {lay.wire_fingerprints[m.id]}")
    return status
