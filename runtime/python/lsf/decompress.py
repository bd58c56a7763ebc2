"""A data file's decompressed bytes: plain, gzip of any number of members (as DUNE
writes), or bz2; told by the first bytes, not the name.
"""

from __future__ import annotations

import builtins
import bz2
import zlib
from collections.abc import Iterator
from pathlib import Path
from typing import BinaryIO

from .base import LogError, LogStats

_READ_SIZE = 1 << 20


# -- bytes: files, gzip members, bz2 streams ------------------------------------------------


def _chunks(path: Path, problems: list[str], stats: LogStats | None = None) -> Iterator[bytes]:
    """The decompressed bytes of a data file, in pieces. A cut compressed stream
    ends the data with a problem noted; a corrupt one raises LogError (after the
    bytes before it were given). ``stats.gzip_members`` counts the gzip members
    begun as they are read (it stays None for a file that is not gzip)."""
    with builtins.open(path, "rb") as f:
        head = f.read(3)
        f.seek(0)
        if head[:2] == b"\x1f\x8b":
            yield from _gzip_chunks(f, path, problems, stats)
        elif head == b"BZh":
            yield from _bz2_chunks(f, path, problems)
        else:
            while chunk := f.read(_READ_SIZE * 8):
                yield chunk


def _gzip_chunks(
    f: BinaryIO, path: Path, problems: list[str], stats: LogStats | None = None
) -> Iterator[bytes]:
    """Every member of a gzip stream, one after the other (DUNE starts a new member
    about every 128 KiB and at each flush); the members begun (a last one cut short
    or corrupt included, as the Rust reader counts them) go into ``stats``."""
    d = zlib.decompressobj(31)
    member, fed, consumed = 1, False, 0
    while data := f.read(_READ_SIZE):
        while data:
            if not fed and stats is not None:
                stats.gzip_members = member
            try:
                out = d.decompress(data)
            except zlib.error as e:
                raise LogError(
                    f"{path}: corrupt gzip in member {member} near compressed byte {consumed}: {e}"
                ) from None
            fed = True
            if out:
                yield out
            if not d.eof:
                consumed += len(data)
                break
            rest = d.unused_data
            consumed += len(data) - len(rest)
            data = rest
            d = zlib.decompressobj(31)
            member += 1
            fed = False
            if data and not b"\x1f\x8b".startswith(data[:2]):
                problems.append(
                    f"{path}: {len(data) + len(f.read())} bytes after the last gzip "
                    "member are not gzip: ignored"
                )
                return
    if fed and not d.eof:
        tail = d.flush()
        if tail:
            yield tail
        problems.append(
            f"{path}: the gzip stream is cut short in member {member}: "
            "every packet before the cut was read"
        )


def _bz2_chunks(f: BinaryIO, path: Path, problems: list[str]) -> Iterator[bytes]:
    d = bz2.BZ2Decompressor()
    started = False
    while True:
        data = f.read(_READ_SIZE)
        if not data:
            break
        while data:
            try:
                out = d.decompress(data)
            except OSError as e:
                raise LogError(f"{path}: corrupt bz2 ({e})") from None
            started = True
            if out:
                yield out
            if not d.eof:
                break
            data = d.unused_data
            d = bz2.BZ2Decompressor()
            started = bool(data)
    if started and not d.eof:
        problems.append(f"{path}: the bz2 stream is cut short: every packet before it was read")
