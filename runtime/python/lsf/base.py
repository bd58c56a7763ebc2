"""What every part of the log reader shares: the packet's sizes and synchronisation
bytes, numpy (optional), the errors, the raw ``Packet``, the reading statistics and
the header filter.
"""

from __future__ import annotations

import importlib
from collections import Counter
from collections.abc import Iterable
from dataclasses import dataclass, field
from typing import Any, NamedTuple

from .. import MESSAGES, Message, Skipped
from .._pure._spec import SYNC

#: the spec's synchronisation number as a packet's first byte: little-endian (0x54 for
#: IMC 5.4.x) and big-endian (0xFE); the scans look for these
_SYNC_LO, _SYNC_HI = SYNC & 0xFF, SYNC >> 8


def _optional(name: str) -> Any:
    """An optional module, or None when it is not installed."""
    try:
        return importlib.import_module(name)
    except ImportError:
        return None


#: numpy is optional: without it reading falls back to imc.Framer, and tables fail
_np: Any = _optional("numpy")


HEADER_SIZE = 20
FOOTER_SIZE = 2
MAX_PACKET_SIZE = 65535


class LogError(Exception):
    """A log that cannot be read on: not a log, corrupt compression, unreadable spec."""


class LogWarning(UserWarning):
    """Something in a log that was read around: a cut gzip stream, messages of the
    log's spec this package does not decode."""


class Packet(NamedTuple):
    """One packet of a log, not decoded: its header fields and its bytes."""

    #: offset of the packet in the (decompressed) data
    offset: int
    mgid: int
    timestamp: float
    src: int
    src_ent: int
    dst: int
    dst_ent: int
    #: the whole packet, header to CRC
    data: bytes

    @property
    def payload(self) -> bytes:
        return self.data[HEADER_SIZE:-FOOTER_SIZE]

    @property
    def big_endian(self) -> bool:
        return self.data[0] == _SYNC_HI


@dataclass
class LogStats:
    """What reading a log found (filled in as it is read)."""

    packets: int = 0
    #: packets by message id
    counts: Counter[int] = field(default_factory=Counter)
    #: packets given raw (not decoded), by message id
    raw: Counter[int] = field(default_factory=Counter)
    #: skipped byte ranges (garbage, bad CRC, cut packets)
    skipped: list[Skipped] = field(default_factory=list)
    first_time: float | None = None
    last_time: float | None = None
    min_time: float | None = None
    max_time: float | None = None
    #: the gzip members begun (a last one cut short or corrupt included); None when
    #: the data is not gzip
    gzip_members: int | None = None

    @property
    def skipped_bytes(self) -> int:
        return sum(s.length for s in self.skipped)


_BY_ID: dict[int, type[Message]] = {cls.ID: cls for cls in MESSAGES}
_BY_ABBREV: dict[str, type[Message]] = {cls.ABBREV: cls for cls in MESSAGES}


class _Filter(NamedTuple):
    ids: frozenset[int] | None
    src: frozenset[int] | None
    src_ent: frozenset[int] | None
    start: float | None
    end: float | None


def _set(v: int | Iterable[int] | None) -> frozenset[int] | None:
    if v is None:
        return None
    if isinstance(v, int):
        return frozenset((v,))
    return frozenset(v)
