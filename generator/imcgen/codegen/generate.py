"""`imcgen generate`: render backends into an output folder."""

from __future__ import annotations

import argparse
import gc
import os
import sys
from collections.abc import Callable
from pathlib import Path
from typing import Any

from imcgen.codegen import backends
from imcgen.codegen.layout import Layout
from imcgen.codegen.render import write_tree
from imcgen.forked import Link, Worker
from imcgen.spec.loader import load

DEFAULT_SPEC = "spec/IMC.xml"
DEFAULT_OUT = "generated"


#: backends rendered together in one process: they read one context (the PyO3 crate
#: wraps the Rust crate), which each process would otherwise build again
TOGETHER = (("rust", "pyo3"),)


def _batches(selected: list[str]) -> list[tuple[str, ...]]:
    """The selected backends in the groups one process renders together."""
    batches: list[tuple[str, ...]] = []
    left = list(selected)
    for group in TOGETHER:
        both = tuple(n for n in group if n in left)
        if len(both) > 1:
            batches.append(both)
            left = [n for n in left if n not in both]
    return batches + [(n,) for n in left]


def _split(batches: list[tuple[str, ...]]) -> list[tuple[str, ...]]:
    """The batches with each backend that renders in parts (its PARTS: folders of its
    own, such as the docs' markdown/ and html/) alone as one batch per part,
    "name/part", so that the processes get shares of more even time."""
    out: list[tuple[str, ...]] = []
    for batch in batches:
        parts = backends.get(batch[0]).PARTS if len(batch) == 1 else ()
        out.extend([(f"{batch[0]}/{part}",) for part in parts] if parts else [batch])
    return out


def _cost(unit: str) -> float:
    """A unit's share of its backend's COST (the processes get shares of about equal
    time, longest first)."""
    name, _, part = unit.partition("/")
    mod = backends.get(name)
    return mod.COST / len(mod.PARTS) if part else mod.COST


def _shares(batches: list[tuple[str, ...]], count: int) -> list[list[str]]:
    """The batches dealt to `count` processes, the longest first to the least loaded."""
    shares: list[list[str]] = [[] for _ in range(count)]
    load = [0.0] * count
    cost = {b: sum(_cost(n) for n in b) for b in batches}
    for batch in sorted(batches, key=lambda b: -cost[b]):
        i = load.index(min(load))
        shares[i].extend(batch)
        load[i] += cost[batch]
    return [s for s in shares if s]


#: what one process made of its backends: each one's paths written or removed, and
#: its log lines (for --verbose)
Done = dict[str, tuple[list[str], list[str]]]


#: what one process rendered: each unit with the files it makes (relative to its folder)
Rendered = list[tuple[str, dict[str, str | bytes]]]


def _render(lay: Layout, units: list[str]) -> Rendered:
    """Render each backend, or part of one ("name/part": the files of the backend's
    folder `part`), in memory: nothing is written until every unit has rendered."""
    rendered: Rendered = []
    for unit in units:
        name, _, part = unit.partition("/")
        mod = backends.get(name)
        if part:
            prefix = part + "/"
            files = mod.render_part(lay, part)
            assert all(rel.startswith(prefix) for rel in files), unit
            rendered.append((unit, {rel[len(prefix) :]: data for rel, data in files.items()}))
        else:
            rendered.append((unit, mod.render(lay)))
    return rendered


def _write(rendered: Rendered, out: Path) -> Done:
    """Write what `_render` made (a part written and pruned in its own folder)."""
    done: Done = {}
    for unit, files in rendered:
        name, _, part = unit.partition("/")
        lines: list[str] = []
        if part:
            changed = [
                part + "/" + rel for rel in write_tree(out / name / part, files, log=lines.append)
            ]
        else:
            changed = write_tree(out / name, files, log=lines.append)
        _add(done, name, changed, lines)
    return done


def _add(done: Done, name: str, paths: list[str], lines: list[str]) -> None:
    """`name`'s paths and log lines added to what `done` holds of it (a backend rendered
    in parts has several)."""
    have = done.setdefault(name, ([], []))
    have[0].extend(paths)
    have[1].extend(lines)


def _render_write(lay: Layout, units: list[str], out: Path) -> Done:
    return _write(_render(lay, units), out)


def _prune_beside_parts(names: list[str], out: Path, done: Done) -> None:
    """For a backend rendered in parts, what its parts' folders do not hold: the
    stale generated files beside them."""
    for name in names:
        parts = backends.get(name).PARTS
        if parts and name in done:
            paths, logs = done[name]
            paths.extend(write_tree(out / name, {}, log=logs.append, keep=parts))


def _share(lay: Layout, units: list[str], out: Path) -> Callable[[Link], Done | None]:
    """A forked share's work: render ``units``, say so (``"rendered"``), and write them
    only when the parent says that every process has rendered (so a failure anywhere
    leaves the output untouched)."""

    def work(link: Link) -> Done | None:
        rendered = _render(lay, units)
        link.send("rendered")
        return _write(rendered, out) if link.recv() == "write" else None

    return work


def _failure(
    w: Worker[Done | None], word: tuple[str, Any] | None, units: list[str]
) -> BaseException:
    """What a share that did not do as asked says went wrong."""
    if word is not None and word[0] == "error" and isinstance(word[1], BaseException):
        return word[1]
    return RuntimeError(f"the process rendering {', '.join(units)} {w.why()}")


def render_and_write(lay: Layout, names: list[str], out: Path, jobs: int | None = None) -> Done:
    """Render each named backend into out/<name>/ in up to `jobs` processes (default:
    one per core): this one and forked children that share the loaded spec and its
    layout (built once, here, and passed to every backend), each writing its own
    backends' files once every process has rendered, so a backend that fails leaves
    `out` as it was. Rendering is deterministic either way."""
    most = jobs or os.cpu_count() or 1
    if most < 2 or not hasattr(os, "fork"):
        return _render_write(lay, names, out)
    units = _split(_batches(names))
    count = min(len(units), most)
    if count < 2:
        return _render_write(lay, names, out)
    shares = _shares(units, count)
    children = [(Worker(_share(lay, share, out)), share) for share in shares[1:]]
    done: Done = {}

    def merge(part: Done) -> None:
        for name, (paths, lines) in part.items():
            _add(done, name, paths, lines)

    try:
        errors: list[BaseException] = []
        try:
            mine = _render(lay, shares[0])
        except BaseException as e:  # noqa: BLE001 - raised below, after every child
            errors.append(e)
        # every process renders before any writes: a failure leaves `out` as it was
        for child, share in children:
            word = child.recv()
            if word != ("message", "rendered"):
                errors.append(_failure(child, word, share))
        for child, _ in children:
            child.send("write" if not errors else "stop")
        if errors:
            raise errors[0]
        merge(_write(mine, out))
        for child, share in children:
            word = child.recv()
            if word is not None and word[0] == "result" and isinstance(word[1], dict):
                merge(word[1])
            else:
                errors.append(_failure(child, word, share))
        if errors:
            raise errors[0]
    finally:
        for child, _ in children:
            child.stop()
    _prune_beside_parts(names, out, done)
    return done


def generate(
    spec_path: str | Path,
    out: str | Path,
    names: list[str] | None = None,
    quiet: bool = True,
    jobs: int | None = None,
) -> list[str]:
    """Generate the named backends (all by default) into out/<backend>/, rendered by
    up to `jobs` processes (default: one per core; 1 renders in this process).
    Returns the paths written or removed, relative to out, each backend's in order."""
    # the one layout of the run, passed to every backend
    lay = Layout(load(spec_path))
    selected = names or backends.names()
    # What is loaded by now (the model, the modules) stays: the garbage collector need
    # not scan it again and again while the backends render (and in a forked child its
    # pages then stay shared with this process).
    gc.freeze()
    try:
        done = render_and_write(lay, selected, Path(out), jobs)
    finally:
        gc.unfreeze()
    changed: list[str] = []
    for name in selected:
        paths, lines = done[name]
        changed.extend(f"{name}/{rel}" for rel in sorted(paths))
        if not quiet:
            for line in lines:
                print(line, file=sys.stderr)
    return changed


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
    if not getattr(args, "quiet", False):
        print(f"{len(changed)} file(s) changed under {args.out}")
    return 0
