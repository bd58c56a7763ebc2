"""The command line of the conformance runner, shared by conformance/run (in a
checkout) and `imcgen conformance` (installed): the arguments and what they do.
The checks themselves are in runner.py."""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

import runner


def add_arguments(ap: argparse.ArgumentParser) -> None:
    ap.add_argument(
        "--spec",
        action="append",
        type=Path,
        metavar="PATH",
        help="a spec to check (repeatable; default: those of spec/IMC.xml, spec/tests/edge.xml, "
        "../shared/imc/IMC-5.4.30.xml and ../shared/imc/IMC-5.4.31.xml that exist); a spec "
        "finds its corpus by path or by MD5",
    )
    ap.add_argument(
        "--backend",
        action="append",
        metavar="B",
        help="an imcgen backend (repeatable; default: all of "
        f"{', '.join(runner.discover_backends())}, unless --testee-command or --peer is given)",
    )
    ap.add_argument(
        "--testee-command",
        metavar="'PROGRAM ARGS'",
        help="run this program as a testee (any language; the JSON-lines protocol of "
        "conformance/README.md); '{spec}' in it is replaced by the spec's path, and "
        "IMC_SPEC is set to it (default: none, imcgen's own backends)",
    )
    ap.add_argument(
        "--name", default="testee", help="the --testee-command's row name (default: testee)"
    )
    ap.add_argument(
        "--failures",
        type=Path,
        metavar="FILE",
        help="the --testee-command's failure list (default: none, every check must pass)",
    )
    ap.add_argument(
        "--peer",
        action="append",
        metavar="P",
        help="an outside implementation with an adapter in conformance/peers/ (repeatable; "
        f"known: {', '.join(runner.discover_peers())}); default: all of them, on the specs "
        "they apply to, when no --backend/--testee-command is given",
    )
    ap.add_argument("--no-peers", action="store_true", help="leave the peers out")
    ap.add_argument(
        "--random",
        type=int,
        default=20,
        metavar="N",
        help="random messages per message (default 20)",
    )
    ap.add_argument(
        "--seed", type=int, default=1, metavar="S", help="seed of the random messages (default 1)"
    )
    ap.add_argument(
        "--timeout", type=float, default=10.0, metavar="SEC", help="per-reply timeout (default 10)"
    )
    ap.add_argument("--no-imcpy", action="store_true", help="leave imcpy's serializer row out")
    ap.add_argument(
        "--json",
        type=Path,
        metavar="OUT",
        help="also write the results as JSON to OUT (default: none)",
    )
    ap.add_argument(
        "--report",
        type=Path,
        metavar="DIR",
        help="also write report.md and report.html (self-contained) into DIR (default: none)",
    )
    ap.add_argument(
        "--max-failures", type=int, default=20, metavar="K", help="misses to print (default 20)"
    )


def run(args: argparse.Namespace, prog: str) -> int:
    known = runner.discover_backends()
    peers_known = runner.discover_peers()
    outside = args.testee_command is not None or args.peer
    backends = args.backend if args.backend is not None else ([] if outside else known)
    unknown = [b for b in backends if b not in known]
    if unknown:
        print(
            f"{prog}: unknown backend {', '.join(unknown)} (known: {', '.join(known)})",
            file=sys.stderr,
        )
        return 2
    peers = args.peer if args.peer else ([] if args.no_peers or outside else peers_known)
    unknown = [p for p in peers if p not in peers_known]
    if unknown:
        print(
            f"{prog}: unknown peer {', '.join(unknown)} (known: {', '.join(peers_known)})",
            file=sys.stderr,
        )
        return 2
    if args.failures is not None and args.testee_command is None:
        print(f"{prog}: --failures goes with --testee-command", file=sys.stderr)
        return 2
    if args.failures is not None and not args.failures.is_file():
        print(f"{prog}: no such failure list: {args.failures}", file=sys.stderr)
        return 2
    rows = [runner.backend_row(b) for b in backends]
    rows += [runner.peer_row(p) for p in peers]
    if args.testee_command is not None:
        if args.name in [r.name for r in rows]:
            print(f"{prog}: --name {args.name} is taken", file=sys.stderr)
            return 2
        rows.append(runner.command_row(args.name, args.testee_command, args.failures))
    if not rows:
        print(f"{prog}: nothing to run (no backend, peer or testee command)", file=sys.stderr)
        return 2
    specs = args.spec or [s for s in runner.DEFAULT_SPECS if s.is_file()]
    if not specs:
        print(f"{prog}: no default spec here: give --spec PATH", file=sys.stderr)
        return 2
    for s in specs:
        if not s.is_file():
            print(f"{prog}: no such spec: {s}", file=sys.stderr)
            return 2
    if args.random < 0:
        print(f"{prog}: --random must be >= 0", file=sys.stderr)
        return 2

    t0 = time.monotonic()
    result = runner.run_rows(
        specs,
        rows,
        args.random,
        args.seed,
        args.timeout,
        not args.no_imcpy,
        log=(
            (lambda s: None)
            if getattr(args, "quiet", False)  # imcgen conformance --quiet
            else (lambda s: print(s, file=sys.stderr, flush=True))
        ),
    )
    seconds = time.monotonic() - t0
    print(runner.format_matrix(result, args.max_failures))
    print(f"({seconds:.1f} s)")
    argv = {
        "spec": [str(s) for s in specs],
        "rows": [r.name for r in rows],
        "random": args.random,
        "seed": args.seed,
    }
    if args.json:
        args.json.write_text(runner.to_json(result, seconds, argv), encoding="utf-8")
    if args.report:
        import report

        for path in report.write(result, args.report, argv):
            print(f"report: {path}")
    return 0 if runner.run_ok(result) else 1
