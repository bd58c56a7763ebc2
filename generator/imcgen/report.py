"""What a command tells its user on stderr, one line each: notes (progress, what was
chosen; ``--quiet`` drops them), warnings (each text once, however often it comes up)
and errors. ``imcgen.cli`` routes Python warnings (a log reader's ``LogWarning``) here,
so that they are one clean line too, never a source line and a traceback-like path."""

from __future__ import annotations

import sys
from typing import TextIO

#: the program's name on every line ("imcgen log", "imcgen net", ...)
prog = "imcgen"
#: set by ``--quiet``: no notes
quiet = False
#: notes are for the command line: the library (imcgen used from Python) prints none
active = False
_said: set[str] = set()


def reset(name: str = "imcgen", be_quiet: bool = False) -> None:
    """A new command: its name, its --quiet, nothing said yet."""
    global prog, quiet, active
    prog, quiet, active = name, be_quiet, True
    _said.clear()


def note(text: str) -> None:
    """Progress or a choice made for the user (dropped by --quiet, and from Python)."""
    if active and not quiet:
        print(f"{prog}: {text}", file=sys.stderr)


def warn(text: str) -> None:
    """Something read around: one line, the first time this text comes up."""
    if text in _said:
        return
    _said.add(text)
    print(f"{prog}: warning: {text}", file=sys.stderr)


def error(text: str, status: int = 1) -> int:
    """One line for a failure; returns the exit status to give."""
    print(f"{prog}: error: {text}", file=sys.stderr)
    return status


def finish(problems: list[str], faults: list[str], partial: int) -> int:
    """The end of a command that read something: each problem (read around) as one
    warning line, each fault (what made the read partial) as one error line; the exit
    status, ``partial`` when there was a fault, else 0."""
    for p in problems:
        if p not in faults:
            warn(p)
    for f in dict.fromkeys(faults):
        error(f)
    return partial if faults else 0


def show_warning(
    message: Warning | str,
    category: type[Warning],
    filename: str,
    lineno: int,
    file: TextIO | None = None,
    line: str | None = None,
) -> None:
    """``warnings.showwarning`` for the command line: the text alone, once."""
    warn(str(message))
