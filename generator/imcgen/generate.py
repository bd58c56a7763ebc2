"""`imcgen generate`: render backends into an output folder."""

from __future__ import annotations

import argparse
import os
import sys
from pathlib import Path

from . import backends
from .model import Spec
from .render import write_tree
from .spec import load

DEFAULT_SPEC = "spec/IMC.xml"
DEFAULT_OUT = "generated"


#: backends rendered together in one worker: they read one context (the PyO3 crate
#: wraps the Rust crate), which each process would otherwise build again
TOGETHER = (("rust", "pyo3"),)

_SPEC: Spec | None = None  # the spec a forked worker renders (set before the fork)


def _render(names: tuple[str, ...]) -> dict[str, dict[str, str | bytes]]:
    assert _SPEC is not None
    return {name: backends.get(name).render(_SPEC) for name in names}


def _batches(selected: list[str]) -> list[tuple[str, ...]]:
    """The selected backends in the groups a worker renders together."""
    batches: list[tuple[str, ...]] = []
    left = list(selected)
    for group in TOGETHER:
        both = tuple(n for n in group if n in left)
        if len(both) > 1:
            batches.append(both)
            left = [n for n in left if n not in both]
    return batches + [(n,) for n in left]


def render_backends(
    spec: Spec, names: list[str], jobs: int | None = None
) -> dict[str, dict[str, str | bytes]]:
    """Each named backend's files, rendered in parallel by up to `jobs` forked workers
    that share the loaded spec (default: one per core) when there are several
    backends, in this process otherwise. Rendering is deterministic either way."""
    global _SPEC
    batches = _batches(names)
    workers = min(len(batches), jobs or os.cpu_count() or 1)
    if workers < 2:
        return {name: backends.get(name).render(spec) for name in names}
    import multiprocessing  # here: one backend, or --jobs 1, forks nothing
    from concurrent.futures import ProcessPoolExecutor

    if "fork" not in multiprocessing.get_all_start_methods():
        return {name: backends.get(name).render(spec) for name in names}
    _SPEC = spec
    try:
        ctx = multiprocessing.get_context("fork")
        with ProcessPoolExecutor(max_workers=workers, mp_context=ctx) as pool:
            done: dict[str, dict[str, str | bytes]] = {}
            for part in pool.map(_render, batches):
                done.update(part)
    finally:
        _SPEC = None
    return {name: done[name] for name in names}


def generate(
    spec_path: str | Path,
    out: str | Path,
    names: list[str] | None = None,
    quiet: bool = True,
    jobs: int | None = None,
) -> list[str]:
    """Generate the named backends (all by default) into out/<backend>/, rendered by
    up to `jobs` processes (default: one per core; 1 renders in this process).
    Returns the paths written or removed, relative to out."""
    spec = load(spec_path)
    selected = names or backends.names()
    rendered = render_backends(spec, selected, jobs)
    changed: list[str] = []
    log = None if quiet else (lambda s: print(s, file=sys.stderr))
    for name in selected:
        for rel in write_tree(Path(out) / name, rendered[name], log=log):
            changed.append(f"{name}/{rel}")
    return changed


def add_arguments(p: argparse.ArgumentParser) -> None:
    names = ", ".join(backends.names()) or "none"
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
        "-j",
        "--jobs",
        type=int,
        metavar="N",
        help="render backends in up to N processes (default: one per core; 1: in this one)",
    )
    p.add_argument(
        "-v", "--verbose", action="store_true", help="list every file written or removed"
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
            args.spec, args.out, args.backend, quiet=not args.verbose, jobs=args.jobs
        )
    except (RuntimeError, OSError) as e:
        # a backend's formatter missing or failing, an unwritable --out: say what, no traceback
        print(f"imcgen generate: {e}", file=sys.stderr)
        return 1
    print(f"{len(changed)} file(s) changed under {args.out}")
    return 0
