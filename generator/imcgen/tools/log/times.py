"""The times ``--from`` and ``--to`` take: ISO 8601 (UTC unless it says otherwise),
``+S`` seconds since the log's first packet, or seconds since the epoch."""

from __future__ import annotations

from datetime import UTC, datetime
from typing import Any, Self


class When(float):
    """A time given on the command line: seconds since the epoch, or since the log's
    first packet (``relative``). A float, so that code which does not ``resolve`` it
    still compares it (as seconds since the epoch)."""

    relative: bool

    def __new__(cls, value: float, relative: bool = False) -> Self:
        self = super().__new__(cls, value)
        self.relative = relative
        return self

    def __eq__(self, other: object) -> bool:
        if isinstance(other, When):
            return float(self) == float(other) and self.relative == other.relative
        return float(self) == other

    def __hash__(self) -> int:
        return hash((float(self), self.relative))

    def __repr__(self) -> str:
        return f"When({float(self)!r}, relative={self.relative})"

    def __reduce__(self) -> tuple[Any, ...]:
        return (When, (float(self), self.relative))

    def at(self, start: float) -> float:
        """The timestamp: seconds since the epoch."""
        return float(self) + start if self.relative else float(self)


#: a plain number below this is seconds since the log's start, not since the epoch (2001)
EPOCH_FLOOR = 1e9


def parse_when(text: str) -> When:
    """``--from``/``--to``: ISO 8601 (UTC unless it names an offset, e.g.
    2026-12-17T08:24:35Z), ``+S`` seconds since the log's first packet, or a number: S
    since the epoch, or since the log's first packet when below 1e9 (2001)."""
    t = text.strip()
    try:
        if t.startswith("+"):
            return When(float(t[1:]), True)
        v = float(t)
        return When(v, abs(v) < EPOCH_FLOOR)
    except ValueError:
        pass
    try:
        d = datetime.fromisoformat(t)
    except ValueError:
        import argparse

        raise argparse.ArgumentTypeError(
            f"{text!r}: not a time (ISO 8601 such as 2026-12-17T08:24:35Z, +S seconds since "
            "the log's start, or seconds since the epoch)"
        ) from None
    if d.tzinfo is None:
        d = d.replace(tzinfo=UTC)
    return When(d.timestamp(), False)


def resolve(filters: dict[str, Any], start: float) -> dict[str, Any]:
    """The filters with --from/--to as timestamps (relative ones from ``start``)."""
    out = dict(filters)
    for k in ("start", "end"):
        v = out.get(k)
        if isinstance(v, When):
            out[k] = v.at(start)
    return out
