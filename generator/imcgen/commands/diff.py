"""`imcgen diff OLD NEW`: the command line over `imcgen.diff.engine` (the engine) and
`imcgen.diff.format` (the formats).

OLD (or NEW) is a file, or `REV:PATH`, a spec as git has it at revision REV (read
with `git cat-file`, as `git show REV:PATH` shows it, in the repository the command
runs in; PATH is relative to the repository's top unless it starts with `./`), or
`:PATH`, the spec as it is staged for the next commit. `--git REV NEW` compares
NEW with the same file at REV. Diagnostics name a spec from git as `REV:PATH:line`.

`--fail-on unbumped` (for a pre-commit hook or a CI gate) exits 2 only when a
wire-breaking change keeps the old version; the default, `--fail-on wire-breaking`,
on any wire-breaking change.

Broken specs. A file the loader cannot read exits 1 with its diagnostics. A
checker error only in OLD is what the change may be fixing: it is printed as a
warning and the specs are compared. So is one that both specs share, an old bug the
change did not touch (LSTS's files have such: AcousticStatus UNSUPPORTED = 666 in a
uint8_t, from 2019 to 2023). A checker error in NEW that OLD has not exits 1: each
is printed as `file:line: error: ...`, then a line saying that `--no-check`
compares anyway. `--strict` exits 1 on any checker error of either spec; `--no-check`
compares whatever the checker says.

Exit status: 0 when nothing is wire-breaking (with `--fail-on unbumped`: nothing is
wire-breaking under an unchanged version), 2 when something is, 1 when a spec is
refused as above or on a usage error.
"""

from __future__ import annotations

import argparse
import os
import re
import subprocess
import sys
from collections.abc import Sequence
from dataclasses import dataclass, replace
from pathlib import Path
from typing import Literal, NoReturn

from imcgen.diff.engine import diff_specs
from imcgen.diff.format import FORMATS, format_kinds
from imcgen.spec.check import check_spec
from imcgen.spec.diagnostics import Diagnostic
from imcgen.spec.loader import parse, parse_bytes
from imcgen.spec.model import Spec
from imcgen.spec.source import MAX_SPEC_BYTES

CheckMode = Literal["strict", "shared", "off"]
#: How long one git command may take.
GIT_TIMEOUT = 60.0


@dataclass(frozen=True)
class Source:
    """Where a spec is read from: a file, or a path at a git revision."""

    path: str
    rev: str | None = None
    #: how to name it, when not as `name` says
    label: str | None = None

    @property
    def name(self) -> str:
        """How diagnostics and the output name it: the path, or REV:PATH."""
        if self.label is not None:
            return self.label
        return self.path if self.rev is None else f"{self.rev}:{self.path}"

    @classmethod
    def of(cls, text: str) -> Source:
        """A command-line argument: an existing file as it is; otherwise REV:PATH when
        it has a colon (not a Windows drive); otherwise a file (that will not read)."""
        rev, colon, path = text.partition(":")
        if Path(text).exists() or not colon or not path or len(rev) == 1:
            return cls(text)
        return cls(path, rev)  # rev "" is git's index: the staged file


class Refused(Exception):
    """The specs are not compared: `diagnostics` say why, `hint` what to do."""

    def __init__(self, diagnostics: list[Diagnostic], hint: str | None = None) -> None:
        super().__init__("\n".join(str(d) for d in diagnostics))
        self.diagnostics = diagnostics
        self.hint = hint


def git_blob(rev: str, path: str, cwd: str | None = None) -> bytes:
    """The file PATH at REV in the git repository around `cwd`; raises ValueError with
    a message for a person when there is no repository, revision or file."""

    def git(*args: str) -> subprocess.CompletedProcess[bytes]:
        try:
            return subprocess.run(
                ["git", *args],
                cwd=cwd,
                capture_output=True,
                timeout=GIT_TIMEOUT,
                check=False,
                stdin=subprocess.DEVNULL,
            )
        except FileNotFoundError:
            raise ValueError("git is not installed") from None
        except subprocess.TimeoutExpired:
            raise ValueError(f"git {args[0]} took longer than {GIT_TIMEOUT:.0f} s") from None

    def said(done: subprocess.CompletedProcess[bytes]) -> str:
        text = done.stderr.decode("utf-8", "replace").strip().splitlines()
        return re.sub(r"^(fatal|error): ", "", text[0]) if text else f"exit {done.returncode}"

    inside = git("rev-parse", "--is-inside-work-tree")
    if inside.returncode != 0 or inside.stdout.strip() != b"true":
        where = os.path.abspath(cwd or os.curdir)
        raise ValueError(f"not in a git repository (looked from {where})")
    if rev.startswith("-"):
        raise ValueError(f"{rev!r} is not a revision")
    obj = f"{rev}:{path}"
    kind = git("cat-file", "-t", obj)
    if kind.returncode != 0 and not rev:
        raise ValueError(f"{path!r} is not staged ({said(kind)})")
    if kind.returncode != 0:
        exists = git("rev-parse", "--verify", "--quiet", f"{rev}^{{commit}}")
        if exists.returncode != 0:
            raise ValueError(f"no revision {rev!r} in this repository")
        raise ValueError(f"no file {path!r} at {rev} ({said(kind)})")
    if kind.stdout.strip() != b"blob":
        raise ValueError(f"{obj} is a {kind.stdout.decode().strip()}, not a file")
    size = git("cat-file", "-s", obj)
    if size.returncode != 0 or int(size.stdout.strip() or 0) > MAX_SPEC_BYTES:
        raise ValueError(f"larger than {MAX_SPEC_BYTES} bytes")
    blob = git("cat-file", "blob", obj)
    if blob.returncode != 0:
        raise ValueError(said(blob))
    return blob.stdout


def read(source: Source) -> tuple[Spec | None, list[Diagnostic]]:
    """The loader's result for a file or a spec from git."""
    if source.rev is None:
        return parse(source.path)
    try:
        data = git_blob(source.rev, source.path)
    except ValueError as e:
        return None, [Diagnostic(source.name, 0, f"cannot read spec from git: {e}")]
    return parse_bytes(data, source.name)


def _problem(d: Diagnostic) -> str:
    """A checker error as it reads in either spec: without its line numbers."""
    return re.sub(r"\bline \d+", "line N", d.message)


def load_pair(
    old_source: Source | str, new_source: Source | str, check: CheckMode = "shared"
) -> tuple[Spec, Spec, list[Diagnostic]]:
    """Load and check both specs: (OLD, NEW, the checker errors let through, as
    warnings). Raises Refused with the diagnostics that stop the comparison (see the
    module docstring for which)."""
    sources = [s if isinstance(s, Source) else Source(s) for s in (old_source, new_source)]
    specs: list[Spec] = []
    unreadable: list[Diagnostic] = []
    checked: list[list[Diagnostic]] = []
    for source in sources:
        spec, diagnostics = read(source)
        errors = [d for d in diagnostics if d.severity == "error"]
        if spec is None or errors:
            unreadable.extend(errors)
            continue
        specs.append(spec)
        checked.append([d for d in check_spec(spec) if d.severity == "error"])
    if unreadable:
        raise Refused(sorted(unreadable))
    old_errors, new_errors = checked
    old_problems = {_problem(d) for d in old_errors}
    if check == "strict":
        stop = old_errors + new_errors
        why = "--strict refuses any checker error"
    elif check == "shared":
        stop = [d for d in new_errors if _problem(d) not in old_problems]
        why = f"NEW ({sources[1].name}) has checker errors that OLD has not"
    else:
        stop = []
        why = ""
    if stop:
        raise Refused(sorted(stop), f"imcgen diff: {why}; --no-check compares anyway")
    warned = [replace(d, severity="warning") for d in old_errors + new_errors]
    return specs[0], specs[1], sorted(warned)


def _warned_why(check: CheckMode, warned: list[Diagnostic], new: Spec) -> str:
    """Why checker errors were let through: --no-check, or (by default) because only
    OLD has them or both specs have them."""
    if check == "off":
        return "--no-check"
    if all(d.path != new.path for d in warned):
        return "only OLD has them"
    return "both specs have them"


def add_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument(
        "old", metavar="OLD", nargs="?", help="the IMC.xml before the change (a file or REV:PATH)"
    )
    p.add_argument(
        "new", metavar="NEW", nargs="?", help="the IMC.xml after the change (a file or REV:PATH)"
    )
    p.add_argument(
        "--git",
        metavar="REV",
        help="OLD is NEW's file as git has it at REV (`imcgen diff --git HEAD IMC.xml`; "
        "default: OLD is a path)",
    )
    p.add_argument(
        "--format",
        choices=sorted(FORMATS),
        default="text",
        help="text (default; grouped by message), md (Markdown tables) or json",
    )
    checks = p.add_mutually_exclusive_group()
    checks.add_argument(
        "--strict",
        action="store_true",
        help="exit 1 on any error `imcgen check` finds in either spec, even one only OLD has",
    )
    checks.add_argument(
        "--no-check",
        action="store_true",
        help="compare specs whatever `imcgen check` says of them (its errors are printed "
        "as warnings); a file the loader cannot read still exits 1",
    )
    p.add_argument(
        "--fail-on",
        choices=("wire-breaking", "unbumped"),
        default="wire-breaking",
        help="exit 2 on any wire-breaking change (default), or only on one that keeps "
        "the old version (unbumped: for a pre-commit hook or a CI gate)",
    )
    p.add_argument(
        "--list-kinds",
        action="store_true",
        help="print every kind of change with its wire and API classes, and exit",
    )
    p.epilog = (
        "OLD or NEW may be REV:PATH, a spec as git has it at revision REV in the repository "
        "the command runs in, or :PATH, the spec staged for the next commit. Exit status: 0 when nothing is wire-breaking, 2 when something "
        "is, 1 on a broken spec (one the loader cannot read, or a checker error in NEW that "
        "OLD has not; one only in OLD is a warning) or a usage error. "
        "`imcgen diff --list-kinds` lists every kind of change."
    )

    def usage_error(message: str) -> NoReturn:  # exit 1, not argparse's 2 (2 means breaking)
        p.print_usage(sys.stderr)
        print(f"{p.prog}: error: {message}", file=sys.stderr)
        raise SystemExit(1)

    p.error = usage_error  # type: ignore[method-assign]

    # argparse hands arguments a subcommand does not know to the top-level parser,
    # which exits 2; claim them here so that they too exit 1
    parse_known = p.parse_known_args

    def parse_known_args(
        args: Sequence[str] | None = None, namespace: argparse.Namespace | None = None
    ) -> tuple[argparse.Namespace, list[str]]:
        ns, extras = parse_known(args, namespace)
        if extras:
            usage_error(f"unrecognized arguments: {' '.join(extras)}")
        return ns, extras

    p.parse_known_args = parse_known_args  # type: ignore[method-assign,assignment]


def _write(text: str) -> None:
    """UTF-8 on stdout whatever the locale says (names and details may be non-ASCII)."""
    buffer = getattr(sys.stdout, "buffer", None)
    if buffer is None:
        sys.stdout.write(text)
        return
    sys.stdout.flush()
    buffer.write(text.encode("utf-8"))
    buffer.flush()


def _sources(args: argparse.Namespace) -> tuple[Source, Source] | str:
    """The two specs the arguments name, or what is wrong with them."""
    if args.git is not None:
        if args.old is None or args.new is not None:
            return "--git REV takes one spec, NEW (OLD is NEW's file at REV)"
        path = args.old
        rel = os.path.relpath(path) if os.path.isabs(path) else path
        git_path = rel if rel.startswith(("./", "../")) else f"./{rel}"
        return Source(git_path, args.git, f"{args.git}:{path}"), Source(path)
    if args.old is None or args.new is None:
        return "OLD and NEW are required (or --git REV NEW, or --list-kinds)"
    return Source.of(args.old), Source.of(args.new)


def run(args: argparse.Namespace) -> int:
    if args.list_kinds:
        _write(format_kinds())
        return 0
    sources = _sources(args)
    if isinstance(sources, str):
        print(f"imcgen diff: error: {sources}", file=sys.stderr)
        return 1
    mode: CheckMode = "strict" if args.strict else "off" if args.no_check else "shared"
    try:
        old, new, warned = load_pair(*sources, check=mode)
    except Refused as e:
        for d in e.diagnostics:
            print(d, file=sys.stderr)
        if e.hint:
            print(e.hint, file=sys.stderr)
        return 1
    for d in warned:
        print(d, file=sys.stderr)
    if warned:
        print(
            f"imcgen diff: {len(warned)} checker error(s) shown as warnings"
            f" ({_warned_why(mode, warned, new)}); compared anyway (--strict refuses)",
            file=sys.stderr,
        )
    result = diff_specs(old, new)
    _write(FORMATS[args.format](result))
    if args.fail_on == "unbumped":
        return 2 if result.wire_breaking and not result.version_bumped else 0
    return result.exit_status


__all__ = [
    "CheckMode",
    "Refused",
    "Source",
    "add_arguments",
    "git_blob",
    "load_pair",
    "read",
    "run",
]
