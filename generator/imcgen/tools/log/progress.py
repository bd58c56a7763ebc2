"""A one-line progress report on stderr, for the long log commands."""

from __future__ import annotations

import sys
import time
from typing import TextIO

from imcgen import report


class Progress:
    """A one-line progress report on stderr, when it is a terminal and the work has
    taken longer than a second."""

    def __init__(self, what: str, total: int | None = None, stream: TextIO | None = None) -> None:
        self.what = what
        self.total = total
        self.stream = stream or sys.stderr
        self.start = time.monotonic()
        self.last = 0.0
        self.shown = False
        tty = bool(getattr(self.stream, "isatty", lambda: False)())
        self.enabled = tty and not report.quiet

    def update(self, done: int) -> None:
        if not self.enabled:
            return
        now = time.monotonic()
        if now - self.start < 1.0 or now - self.last < 0.2:
            return
        self.last = now
        if self.total:
            width = 30
            k = min(width, width * done // max(1, self.total))
            bar = "#" * k + "." * (width - k)
            text = f"\r{self.what} [{bar}] {done}/{self.total}"
        else:
            text = f"\r{self.what}: {done:,} ({now - self.start:.1f} s)"
        self.stream.write(text)
        self.stream.flush()
        self.shown = True

    def done(self) -> None:
        if self.shown:
            self.stream.write("\n")
            self.stream.flush()
