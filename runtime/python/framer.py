"""Packets out of a byte stream: the framer of the pure-Python IMC codec.

A ``Framer`` is fed bytes in chunks of any size (one byte at a time included) and
yields, in stream order, each packet it finds (``Frame``: its stream offset and its
bytes, header to CRC) and each range of bytes it skipped (``Skipped``: offset,
length and why). It resynchronises as DUNE does: it looks for the synchronisation
number in either byte order, reads the size field, checks the CRC-16, and on any
failure moves ONE byte on, so a good packet after garbage, a bad CRC or a packet
cut short is never lost.

The rules, byte for byte (every backend's framer follows them, and the conformance
suite's stream vectors pin them down):

- A candidate starts where the two bytes are the sync number in either byte order.
  Its size field (bytes 4-5, in the sync's byte order) gives the packet length
  ``20 + size + 2``; a candidate longer than ``max_packet`` is not a packet (its
  first byte is skipped). A candidate whose CRC matches is a packet: it is yielded
  and the scan goes on after it. One whose CRC does not match is rejected
  (``bad_crc``) and the scan goes on at its second byte. At the end of the stream a
  candidate that has not all its bytes (even a lone last byte that starts a sync)
  is rejected (``truncated``).
- A rejected candidate claims its extent (to its announced end; for ``truncated``
  to the end of the stream): a skipped byte inside a claim has the claim's reason,
  any other skipped byte is ``garbage``. A candidate rejected inside a claim extends
  it and keeps its reason; a packet ends the claim.
- Adjacent skipped bytes of one reason are one ``Skipped`` range. A range is
  yielded when it is complete (a packet or a byte of another reason follows, or the
  stream ends), so the events do not depend on how the stream was cut into chunks.

The framer holds at most ``max_packet`` bytes: the bytes of a candidate whose
end has not arrived yet.
"""

from __future__ import annotations

import re
from collections.abc import Iterable, Iterator
from dataclasses import dataclass
from typing import BinaryIO

from .runtime import MAX_PACKET_SIZE, SYNC, crc16

__all__ = ["SKIP_REASONS", "Frame", "Framer", "Skipped", "frames"]

#: The reasons a ``Skipped`` range can give.
SKIP_REASONS = ("garbage", "bad_crc", "truncated")

_HEADER = 20
_FOOTER = 2
#: bytes of a candidate needed to read its size field
_SIZE_END = 6


@dataclass(frozen=True, slots=True)
class Frame:
    """A packet found in the stream: its stream offset and its bytes, header to CRC
    (``imc.decode(frame.data)`` decodes it)."""

    offset: int
    data: bytes

    @property
    def length(self) -> int:
        return len(self.data)


@dataclass(frozen=True, slots=True)
class Skipped:
    """Bytes the framer skipped: ``reason`` is one of ``SKIP_REASONS``."""

    offset: int
    length: int
    reason: str


class Framer:
    """Finds packets in a byte stream fed in chunks of any size.

    ``feed(data)`` returns the events that data completes, ``finish()`` those of the
    end of the stream; ``offset`` is the number of bytes fed so far and
    ``buffered`` the number held (at most ``max_packet``).
    """

    __slots__ = (
        "_base",
        "_buf",
        "_claim_end",
        "_claim_reason",
        "_first",
        "_hi",
        "_lo",
        "_max",
        "_offset",
        "_pending_len",
        "_pending_reason",
        "_pending_start",
        "_sync_re",
    )

    def __init__(self, *, max_packet: int = MAX_PACKET_SIZE) -> None:
        if not _HEADER + _FOOTER <= max_packet <= MAX_PACKET_SIZE:
            raise ValueError(
                f"max_packet must be {_HEADER + _FOOTER}..{MAX_PACKET_SIZE}, not {max_packet}"
            )
        self._max = max_packet
        self._lo = SYNC & 0xFF
        self._hi = SYNC >> 8
        little, big = bytes((self._lo, self._hi)), bytes((self._hi, self._lo))
        self._sync_re = re.compile(re.escape(little) + b"|" + re.escape(big))
        self._first = frozenset((self._lo, self._hi))
        self._buf = bytearray()
        self._base = 0  # stream offset of self._buf[0]
        self._offset = 0
        self._claim_end = 0
        self._claim_reason = "garbage"
        # the skipped range not yet yielded (length 0: none)
        self._pending_start = 0
        self._pending_len = 0
        self._pending_reason = "garbage"

    @property
    def offset(self) -> int:
        """Bytes fed so far: the stream offset of the next byte fed."""
        return self._offset

    @property
    def buffered(self) -> int:
        """Bytes held, not yet decided (at most ``max_packet``)."""
        return len(self._buf)

    def feed(self, data: bytes | bytearray | memoryview) -> list[Frame | Skipped]:
        """The events the bytes ``data`` complete, in stream order."""
        view = memoryview(data).cast("B")
        self._offset += len(view)
        out: list[Frame | Skipped] = []
        pos = 0
        while pos < len(view):
            if not self._buf:
                # nothing held: scan the caller's bytes where they are, keep the tail
                rest = view[pos:]
                used = self._scan(rest, self._base, False, out)
                self._buf = bytearray(rest[used:])
                self._base += used
                break
            take = min(len(view) - pos, self._max - len(self._buf))
            self._buf += view[pos : pos + take]
            pos += take
            used = self._scan(self._buf, self._base, False, out)
            del self._buf[:used]
            self._base += used
        return out

    def finish(self) -> list[Frame | Skipped]:
        """The events of the end of the stream: what is held is scanned once more, a
        candidate without all its bytes is ``truncated``. The framer is then empty
        (a further ``feed`` goes on at the same offset)."""
        out: list[Frame | Skipped] = []
        used = self._scan(self._buf, self._base, True, out)
        assert used == len(self._buf)
        self._base += used
        self._buf = bytearray()
        self._flush(out)
        self._claim_end = 0
        return out

    # -- the scan ----------------------------------------------------------------------

    def _scan(
        self, v: bytes | bytearray | memoryview, base: int, final: bool, out: list[Frame | Skipped]
    ) -> int:
        """Decides what it can of ``v`` (at stream offset ``base``); returns the index
        of the first byte not decided (``len(v)`` when ``final``)."""
        n = len(v)
        lo, hi, limit = self._lo, self._hi, self._max
        search = self._sync_re.search
        i = 0
        while i < n:
            if n - i >= 2 and v[i] in self._first and v[i + 1] == (hi if v[i] == lo else lo):
                j = i
            else:
                m = search(v, i)
                if m is None:
                    last = n - 1
                    if v[last] in self._first:
                        # the last byte may start a sync
                        self._skip(base + i, base + last, out)
                        if not final:
                            return last
                        self._reject(base + last, "truncated", base + n, out)
                    else:
                        self._skip(base + i, base + n, out)
                    return n
                j = m.start()
                self._skip(base + i, base + j, out)
            little = v[j] == lo
            avail = n - j
            if avail < _SIZE_END:
                if not final:
                    return j
                self._reject(base + j, "truncated", base + n, out)
                i = j + 1
                continue
            size = v[j + 4] | v[j + 5] << 8 if little else v[j + 4] << 8 | v[j + 5]
            total = _HEADER + size + _FOOTER
            if total > limit:
                self._skip(base + j, base + j + 1, out)
                i = j + 1
                continue
            if avail < total:
                if not final:
                    return j
                self._reject(base + j, "truncated", base + n, out)
                i = j + 1
                continue
            end = j + _HEADER + size
            footer = v[end] | v[end + 1] << 8 if little else v[end] << 8 | v[end + 1]
            if crc16(v[j:end]) == footer:
                self._flush(out)
                out.append(Frame(base + j, bytes(v[j : j + total])))
                self._claim_end = 0
                i = j + total
            else:
                self._reject(base + j, "bad_crc", base + j + total, out)
                i = j + 1
        return n

    def _reject(self, at: int, reason: str, end: int, out: list[Frame | Skipped]) -> None:
        """The candidate at stream offset ``at`` is no packet: it claims up to ``end``."""
        if at < self._claim_end:
            self._claim_end = max(self._claim_end, end)
        else:
            self._claim_reason = reason
            self._claim_end = end
        self._skip(at, at + 1, out)

    def _skip(self, start: int, stop: int, out: list[Frame | Skipped]) -> None:
        """Bytes ``start..stop`` (stream offsets) are skipped."""
        if start >= stop:
            return
        claim = self._claim_end
        if start < claim:
            cut = min(stop, claim)
            self._add(start, cut, self._claim_reason, out)
            start = cut
        if start < stop:
            self._add(start, stop, "garbage", out)

    def _add(self, start: int, stop: int, reason: str, out: list[Frame | Skipped]) -> None:
        if (
            self._pending_len
            and self._pending_reason == reason
            and self._pending_start + self._pending_len == start
        ):
            self._pending_len += stop - start
            return
        self._flush(out)
        self._pending_start = start
        self._pending_len = stop - start
        self._pending_reason = reason

    def _flush(self, out: list[Frame | Skipped]) -> None:
        if self._pending_len:
            out.append(Skipped(self._pending_start, self._pending_len, self._pending_reason))
            self._pending_len = 0


def frames(
    stream: BinaryIO | Iterable[bytes], chunk_size: int = 1 << 16, *, max_packet: int = 65535
) -> Iterator[Frame | Skipped]:
    """Every event of a stream: a binary file (read ``chunk_size`` bytes at a time)
    or an iterable of byte chunks; the end of the stream is its end."""
    framer = Framer(max_packet=max_packet)
    read = getattr(stream, "read", None)
    if read is not None:
        while True:
            chunk = read(chunk_size)
            if not chunk:
                break
            yield from framer.feed(chunk)
    else:
        for chunk in stream:
            yield from framer.feed(chunk)
    yield from framer.finish()
