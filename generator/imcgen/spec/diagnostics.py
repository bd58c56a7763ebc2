"""Diagnostics: every problem found in a spec, as `file:line: severity: message`.

An error means the spec cannot be laid out on the wire or generated; a warning is
suspicious but generable (see the table in docs/spec-editors.md). Each warning names
its `rule`, so that many of one kind can be summarised (`summarise`) and `--strict`
can turn them into errors (`strict`)."""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass, replace
from typing import Literal

#: warnings of one rule shown before the rest are summarised in one line
SHOWN_PER_RULE = 3


@dataclass(frozen=True, order=True)
class Diagnostic:
    path: str
    line: int
    message: str
    severity: Literal["error", "warning"] = "error"
    #: the rule a warning comes from (e.g. "category"), for summaries; "" for errors
    rule: str = ""

    def __str__(self) -> str:
        return f"{self.path}:{self.line}: {self.severity}: {self.message}"


class SpecError(Exception):
    """Raised when a spec cannot be used: carries every diagnostic found."""

    def __init__(self, diagnostics: list[Diagnostic]) -> None:
        self.diagnostics = diagnostics
        super().__init__("\n".join(str(d) for d in diagnostics))


def strict(diags: Iterable[Diagnostic]) -> list[Diagnostic]:
    """The diagnostics with every warning made an error (`--strict`)."""
    return sorted(
        replace(d, severity="error", message=f"{d.message} (a warning; --strict)")
        if d.severity == "warning"
        else d
        for d in diags
    )


def summarise(diags: Iterable[Diagnostic], shown: int = SHOWN_PER_RULE) -> list[str]:
    """The lines to print for the diagnostics, in line order: every error, and of
    each rule's warnings the first `shown`, then one line per rule with more saying
    how many more of that kind there are (all of them when that would be one)."""
    ordered = sorted(diags)
    count: dict[tuple[str, str], int] = {}
    first: dict[tuple[str, str], Diagnostic] = {}
    for d in ordered:
        if d.severity == "warning" and d.rule:
            key = (d.path, d.rule)
            count[key] = count.get(key, 0) + 1
            first.setdefault(key, d)
    out: list[str] = []
    printed: dict[tuple[str, str], int] = {}
    for d in ordered:
        key = (d.path, d.rule)
        if d.severity == "warning" and d.rule and count[key] > shown + 1:
            printed[key] = printed.get(key, 0) + 1
            if printed[key] > shown:
                continue
        out.append(str(d))
    for key, n in count.items():
        if n > shown + 1:
            path, rule = key
            out.append(
                f"{path}: warning: ... and {n - shown} more of this kind"
                f" ({rule}, like line {first[key].line})"
            )
    return out
