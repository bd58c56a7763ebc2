"""The runtime of the pure-Python IMC codec: packet header and footer, CRC-16/ARC,
byte order, buffer reading and writing, canonical JSON and errors.

The generated ``messages`` module describes the messages of one spec; this module
holds everything that is the same for every spec.

Values and their Python types:

- integer fields are ``int``. An enumerated field reads back as the member of its
  ``IntEnum`` when its value is one the enumeration defines, and as a plain ``int``
  when it is not, so nothing is lost; a bitfield reads back as its ``IntFlag`` when
  every set bit (or combination) is one a flag defines (0 as the empty flag), and as
  a plain ``int`` when any bit is undefined. Setting takes an ``int`` or a member
  (both are ``int``); a value that is not an ``int`` at all reads back as it was set
  and fails at encode, as any other field's.
- ``fp32_t``/``fp64_t`` fields are ``float``; an fp32 value is rounded to single
  precision when it is written (and in ``to_json``).
- ``rawdata`` fields are ``bytes``.
- ``plaintext`` fields are ``str``. IMC text is a byte string, so the mapping must
  be lossless: bytes are decoded as UTF-8 with the ``surrogateescape`` error
  handler and encoded back the same way. Valid UTF-8 reads naturally; every byte
  that is not part of valid UTF-8 becomes a lone surrogate U+DC80..U+DCFF and is
  written back as the same byte, so decoding and re-encoding gives the bytes that
  were read, whatever they were.
- inline ``message`` fields hold a message or ``None``; ``message-list`` fields a
  ``list`` whose elements may be ``None`` (a null element on the wire).

Canonical JSON (the form of the conformance suite): integers as JSON integers,
floats as numbers of the exact value of their width or the strings "NaN",
"Infinity", "-Infinity"; rawdata as lowercase hex; plaintext as the raw bytes read
as Latin-1 (one code point per byte).
"""

from __future__ import annotations

import bisect
import enum
import functools
import json
import math
import reprlib
import struct
import sys
from collections.abc import Sequence
from typing import Any, ClassVar, NamedTuple, Self, TypeVar

from ._spec import SYNC

__all__ = [
    "DEFAULT_MAX_DEPTH",
    "ERROR_KINDS",
    "MAX_PACKET_SIZE",
    "SYNC",
    "BadCrc",
    "BadInline",
    "BadPayload",
    "BadSync",
    "BadValue",
    "FieldInfo",
    "IMCError",
    "Message",
    "OutOfRange",
    "Registry",
    "TooDeep",
    "TooLong",
    "Truncated",
    "UnknownMessage",
    "crc16",
    "encode",
]

# SYNC, the synchronisation number of the spec's header (0xFE54 for IMC 5.4.x,
# 0xFE55 for 5.5.x), comes from the generated _spec module.
#: The synchronisation number as read when the writer used the other byte order.
SYNC_SWAPPED = ((SYNC & 0xFF) << 8) | (SYNC >> 8)
#: The first and second byte of a little-endian packet (a big-endian one swaps them).
_SYNC_LOW, _SYNC_HIGH = SYNC & 0xFF, SYNC >> 8
HEADER_SIZE = 20
FOOTER_SIZE = 2
MAX_PACKET_SIZE = 65535
MAX_PAYLOAD_SIZE = MAX_PACKET_SIZE - HEADER_SIZE - FOOTER_SIZE
NULL_ID = 0xFFFF
#: Default nesting limit: a top-level message is at depth 1, a message inlined in
#: it at depth 2, and so on; a message deeper than this is an error.
DEFAULT_MAX_DEPTH = 32

# -- errors -----------------------------------------------------------------------

#: The closed set of error kinds.
ERROR_KINDS = (
    "bad_sync",
    "truncated",
    "bad_crc",
    "unknown_message",
    "bad_payload",
    "bad_inline",
    "too_deep",
    "out_of_range",
    "too_long",
    "bad_value",
)


class IMCError(Exception):
    """Every error of this package; ``kind`` is one of ``ERROR_KINDS``."""

    kind: ClassVar[str] = "bad_value"

    def __init__(self, detail: str) -> None:
        super().__init__(detail)
        self.detail = detail

    def __str__(self) -> str:
        return f"{self.kind}: {self.detail}"


class BadSync(IMCError):
    """The packet does not start with the synchronisation number."""

    kind = "bad_sync"


class Truncated(IMCError):
    """The buffer is shorter than the header, or than its header says."""

    kind = "truncated"


class BadCrc(IMCError):
    """The CRC-16 of the packet does not match its footer."""

    kind = "bad_crc"


class UnknownMessage(IMCError):
    """A top-level message id or abbreviation that the spec does not define."""

    kind = "unknown_message"


class BadPayload(IMCError):
    """A length, count or inline id runs past the payload, or (strict) bytes are left over."""

    kind = "bad_payload"


class BadInline(IMCError):
    """An inline message of an unknown id or of a type the field does not allow."""

    kind = "bad_inline"


class TooDeep(IMCError):
    """Inline messages nested deeper than the limit."""

    kind = "too_deep"


class OutOfRange(IMCError):
    """A number outside the range of its wire type."""

    kind = "out_of_range"


class TooLong(IMCError):
    """The packet would be longer than 65535 bytes."""

    kind = "too_long"


class BadValue(IMCError):
    """A value of the wrong type, or an unknown key."""

    kind = "bad_value"


# -- byte order and fixed-size values ------------------------------------------------

#: A struct pair indexed by byte order: 0 little-endian, 1 big-endian.
StructPair = tuple[struct.Struct, struct.Struct]


def pair(fmt: str) -> StructPair:
    """The little- and big-endian structs of a format without a byte-order mark."""
    return (struct.Struct("<" + fmt), struct.Struct(">" + fmt))


_HEADER = pair("HHHdHBHB")
_U16 = pair("H")
_F32 = struct.Struct("<f")
#: u16 writer and reader by byte order (lengths, counts and ids)
U16_PACK = (_U16[0].pack, _U16[1].pack)
U16_UNPACK = (_U16[0].unpack_from, _U16[1].unpack_from)
_NULL = (_U16[0].pack(NULL_ID), _U16[1].pack(NULL_ID))

_ORDERS = {"little": 0, "big": 1}

#: struct format character and (min, max) or None per fixed wire type
_INT_RANGES = {
    "int8_t": (-(1 << 7), (1 << 7) - 1),
    "uint8_t": (0, (1 << 8) - 1),
    "int16_t": (-(1 << 15), (1 << 15) - 1),
    "uint16_t": (0, (1 << 16) - 1),
    "int32_t": (-(1 << 31), (1 << 31) - 1),
    "uint32_t": (0, (1 << 32) - 1),
    "int64_t": (-(1 << 63), (1 << 63) - 1),
}

# -- CRC-16/ARC ---------------------------------------------------------------------


def _crc_byte_table() -> list[int]:
    table = []
    for i in range(256):
        c = i
        for _ in range(8):
            c = (c >> 1) ^ 0xA001 if c & 1 else c >> 1
        table.append(c)
    return table


_CRC_BYTE = _crc_byte_table()
# Two bytes at a time: after two steps the register depends only on
# crc ^ (b0 | b1 << 8), so one lookup in a 65536-entry table replaces two.
_CRC_WORD = [
    (c >> 8) ^ _CRC_BYTE[c & 0xFF] for c in [(v >> 8) ^ _CRC_BYTE[v & 0xFF] for v in range(1 << 16)]
]
_LITTLE_HOST = sys.byteorder == "little"


# Longer inputs: with the bits of each byte reversed, the message is a polynomial M(x)
# over GF(2) (bit k of the integer is the coefficient of x^k) and the CRC is
# M(x)·x^16 mod P(x), P = x^16 + x^15 + x^2 + 1, with its 16 bits reversed. A Python
# loop over the words costs one step per two bytes; instead M is folded with a few
# big-integer operations. Writing M = H·x^h + L, M ≡ H·r + L (mod P) with
# r = x^h mod P, and for many h that r has only three terms (x^240 ≡ x^2 + x + 1),
# so one fold is two shifts, three more shifts and three XORs, and it halves M's
# length. Folds go on until M has at most 32 bits, which two table lookups finish.
# x^32767 ≡ 1 (mod P) (x^15 + x + 1, the other factor, is primitive), so a longer M
# is first folded onto 32767 bits by XOR alone.
_CRC_POLY = 0x18005
_CRC_PERIOD = 32767
_CRC_FOLD_FROM = 100  # bytes from which folding beats the word loop (measured)
_BIT_REVERSED = bytes(int(f"{b:08b}"[::-1], 2) for b in range(256))


def _times_x(v: int, k: int) -> int:
    """v(x)·x^k mod P, for v of degree < 16."""
    for _ in range(k):
        v <<= 1
        if v >> 16:
            v ^= _CRC_POLY
    return v


def _crc_final_table(k: int) -> list[int]:
    """Entry v: the reversed bits of v(x)·x^k mod P (linear in v, so built by XOR)."""
    table = [0]
    for bit in range(16):
        image = int(f"{_times_x(1 << bit, k):016b}"[::-1], 2)
        table += [t ^ image for t in table]
    return table


class _FoldTables(NamedTuple):
    #: the h in [17, 32767) for which x^h mod P has three terms, ascending
    sparse: list[int]
    #: the exponents of those three terms, lowest first
    terms: list[tuple[int, int, int]]
    #: m < 2^32, m = H·x^16 + L: CRC = reverse(m·x^16 mod P) = high[H] ^ low[L]
    low: list[int]
    high: list[int]


@functools.cache
def _fold_tables() -> _FoldTables:
    """Built on first use (a few milliseconds; the tables take about 5 MB), complete
    before any caller sees them."""
    sparse, terms = [], []
    r = _times_x(1, 16)
    for h in range(17, _CRC_PERIOD):
        r <<= 1  # r = x^h mod P: _times_x(r, 1), inline over these 32,750 steps
        if r >> 16:
            r ^= _CRC_POLY
        if r.bit_count() == 3:
            a, b, c = (k for k in range(16) if r >> k & 1)
            sparse.append(h)
            terms.append((a, b, c))
    return _FoldTables(sparse, terms, _crc_final_table(16), _crc_final_table(32))


@functools.lru_cache(maxsize=512)
def _crc_folds(bits: int) -> tuple[tuple[int, int, int, int, int], ...]:
    """The folds (h, mask of h bits, exponents of x^h mod P) that take a polynomial of
    at most `bits` bits down to 32 bits or fewer, each leaving the fewest bits."""
    sparse, terms = _fold_tables()[:2]
    folds = []
    while bits > 32:
        # the best h is near half of bits: M's two parts are then about equal
        i = bisect.bisect_left(sparse, (bits + 16) // 2)
        left, j = min(
            (max(sparse[j], bits - sparse[j] + terms[j][2] + 1), j)
            for j in range(max(0, i - 8), min(i + 8, len(sparse)))
            if sparse[j] < bits
        )
        if left >= bits:
            raise AssertionError(f"no fold shortens {bits} bits")  # not reached: tested
        h = sparse[j]
        folds.append((h, (1 << h) - 1, *terms[j]))
        bits = left
    return tuple(folds)


def _crc16_fold(data: bytes) -> int:
    m = int.from_bytes(data.translate(_BIT_REVERSED), "big")
    bits = 8 * len(data)
    if bits > _CRC_PERIOD:
        folded, period = 0, (1 << _CRC_PERIOD) - 1
        while m:
            folded ^= m & period
            m >>= _CRC_PERIOD
        m, bits = folded, _CRC_PERIOD
    for h, mask, a, b, c in _crc_folds(bits):
        high = m >> h
        m = (m & mask) ^ (high << a) ^ (high << b) ^ (high << c)
    tables = _fold_tables()
    return tables.high[m >> 16] ^ tables.low[m & 0xFFFF]


def crc16(data: bytes | bytearray | memoryview, crc: int = 0) -> int:
    """CRC-16/ARC (polynomial 0x8005 reflected, initial value 0, no final xor);
    ``crc`` continues an earlier CRC."""
    view = memoryview(data).cast("B")
    n = len(view)
    if n >= _CRC_FOLD_FROM:
        if crc:
            # a reflected CRC that starts from crc is one that starts from 0 over
            # the same bytes with crc XORed into the first two
            head = (view[0] ^ crc & 0xFF, view[1] ^ crc >> 8)
            return _crc16_fold(bytes(head) + view[2:].tobytes())
        return _crc16_fold(data if isinstance(data, bytes) else view.tobytes())
    if _LITTLE_HOST:
        table = _CRC_WORD
        for word in view[: n & ~1].cast("H"):
            crc = table[crc ^ word]
        if n & 1:
            crc = (crc >> 8) ^ _CRC_BYTE[(crc ^ view[n - 1]) & 0xFF]
        return crc
    for b in view:
        crc = (crc >> 8) ^ _CRC_BYTE[(crc ^ b) & 0xFF]
    return crc


# -- the message base class -----------------------------------------------------------


class FieldInfo(NamedTuple):
    """What the generic code (JSON, repr, checks) knows of a field."""

    #: the Python attribute
    attr: str
    #: the spec's abbrev: the JSON key
    key: str
    #: the wire type name (``uint8_t``, ``plaintext``, ``message-list``, ...)
    wire: str
    #: for inline fields: the abbrev of the message or group allowed; None means any
    target: str | None = None


class Registry(NamedTuple):
    """The messages of a spec, by id and abbrev, and the groups by abbrev."""

    by_id: dict[int, type[Message]]
    by_abbrev: dict[str, type[Message]]
    groups: dict[str, type[Message]]

    def target(self, abbrev: str | None) -> type[Message]:
        """The class an inline field of this target holds."""
        if abbrev is None:
            return Message
        return self.by_abbrev.get(abbrev) or self.groups[abbrev]


class Message:
    """Base of every message class. Holds the header fields of a top-level message
    (unused when the message is inlined) and any leftover payload bytes."""

    __slots__ = ("dst", "dst_ent", "extra", "src", "src_ent", "timestamp")

    #: identification number
    ID: ClassVar[int]
    #: abbreviated name, as in the spec and the JSON
    ABBREV: ClassVar[str]
    #: long name
    NAME: ClassVar[str]
    #: payload size in bytes if every field has a fixed size, else None
    FIXED_SIZE: ClassVar[int | None]
    #: smallest payload size in bytes
    MIN_SIZE: ClassVar[int]
    #: the spec's flags, e.g. ("periodic",)
    FLAGS: ClassVar[tuple[str, ...]] = ()
    DEPRECATED: ClassVar[bool] = False
    _FIELDS: ClassVar[tuple[FieldInfo, ...]] = ()
    _registry: ClassVar[Registry]

    timestamp: float
    src: int
    src_ent: int
    dst: int
    dst_ent: int
    #: payload bytes after the last field, as read; written back after the fields
    extra: bytes

    def __init__(self) -> None:
        raise TypeError(f"{type(self).__name__} is abstract: instantiate a message class")

    # generated per message
    def _read(self, p: bytes, pos: int, o: int, budget: int) -> int:
        raise NotImplementedError

    def _write(self, out: list[bytes], o: int, budget: int) -> None:
        raise NotImplementedError

    def __eq__(self, other: object) -> bool:
        if type(other) is not type(self):
            return NotImplemented
        assert isinstance(other, Message)
        return (
            self.extra == other.extra
            and all(getattr(self, a) == getattr(other, a) for a in _HEADER_ATTRS)
            and all(getattr(self, f.attr) == getattr(other, f.attr) for f in self._FIELDS)
        )

    __hash__ = None  # type: ignore[assignment]

    @reprlib.recursive_repr()
    def __repr__(self) -> str:
        parts = [f"{f.attr}={getattr(self, f.attr)!r}" for f in self._FIELDS]
        parts += [
            f"{a}={getattr(self, a)!r}"
            for a, default in zip(_HEADER_ATTRS, _HEADER_DEFAULTS, strict=True)
            if getattr(self, a) != default
        ]
        if self.extra:
            parts.append(f"extra={self.extra!r}")
        return f"{type(self).__name__}({', '.join(parts)})"

    def to_dict(self) -> dict[str, Any]:
        """The canonical JSON form of this message as a top-level message, as a dict
        (what ``json.loads`` makes of ``to_json()``'s text)."""
        out: dict[str, Any] = {"abbrev": self.ABBREV}
        out["timestamp"] = _float_json(_check_float(self.timestamp, "fp64_t", "timestamp"))
        for attr in _HEADER_ATTRS[1:]:
            out[attr] = _check_int(getattr(self, attr), _HEADER_TYPES[attr], attr)
        out["fields"] = _fields_json(self, DEFAULT_MAX_DEPTH - 1)
        extra = _check_bytes(self.extra, "extra")
        if extra:
            out["extra"] = extra.hex()
        return out

    def to_json(self) -> str:
        """The canonical JSON text of this message as a top-level message: the same
        bytes the C++ and Rust codecs write (compact, keys in spec order, floats as
        ``repr`` writes them, every code point past U+007E escaped)."""
        return _CANONICAL.encode(self.to_dict())

    @classmethod
    def from_dict(cls, data: Any) -> Self:
        """A message from its canonical JSON form as a dict (missing values take
        defaults)."""
        msg = _message_from_json(data, cls._registry)
        if not isinstance(msg, cls):
            raise BadValue(f"{msg.ABBREV} is not a {cls.__name__}")
        return msg

    @classmethod
    def from_json(cls, text: str | bytes | bytearray) -> Self:
        """A message from its canonical JSON text (missing values take defaults)."""
        return cls.from_dict(parse_json(text))


def parse_json(text: Any) -> Any:
    """The value of a JSON text, as from_json reads it: bad_value for anything but a
    JSON text (a dict is from_dict's), for NaN or Infinity as bare words (the
    canonical JSON writes them as strings) and for input that is not JSON;
    too_deep for arrays or objects nested past the parser's recursion limit."""
    if not isinstance(text, (str, bytes, bytearray)):
        hint = " (for a dict use from_dict)" if isinstance(text, dict) else ""
        raise BadValue(f"from_json takes the JSON text, not {type(text).__name__}{hint}")
    try:
        return json.loads(text, parse_constant=_no_json_constant)
    except RecursionError:
        raise TooDeep("the JSON text is nested too deep") from None
    except ValueError as e:  # JSONDecodeError, UnicodeDecodeError, too many digits
        raise BadValue(f"not a JSON text: {e}") from None


def _no_json_constant(name: str) -> Any:
    raise ValueError(f"{name} is not JSON (the canonical JSON writes it as a string)")


#: the canonical text's encoder: compact, dict order kept, ASCII only (json escapes
#: every code point outside U+0020..U+007E), floats by repr
_CANONICAL = json.JSONEncoder(separators=(",", ":"), ensure_ascii=True, allow_nan=False)


_HEADER_ATTRS = ("timestamp", "src", "src_ent", "dst", "dst_ent")
_HEADER_DEFAULTS = (-1.0, 0xFFFF, 0xFF, 0xFFFF, 0xFF)
_HEADER_TYPES = {
    "timestamp": "fp64_t",
    "src": "uint16_t",
    "src_ent": "uint8_t",
    "dst": "uint16_t",
    "dst_ent": "uint8_t",
}

M = TypeVar("M", bound=Message)
E = TypeVar("E", bound=enum.Enum)
F = TypeVar("F", bound=enum.IntFlag)


# -- enumerated and bitfield values -------------------------------------------------------


# A field of enumerated or bitfield values is a property over a slot holding the value
# as set or decoded. Its getter looks a plain int up in the class's own value -> member
# dict (value_members; a module global, as looking it up on the class costs more than
# the rest); a miss is the int itself, or for a bitfield read_flags. Any other value
# (a member, a bool, a wrong type) is returned as it is.


def value_members(cls: type[E]) -> dict[int, E]:
    """The class's value -> member dict (enum's own, which for an IntFlag also gains
    each combination of flags made)."""
    return cls._value2member_map_  # type: ignore[return-value]


def read_flags(value: int, cls: type[F]) -> F | int:
    """A bitfield's value as read: its ``IntFlag`` when every set bit is one of
    ``cls``'s flags (0 too: no flag set), the value as it is otherwise (always, for a
    class whose every value the spec's checker left out: it has no flag)."""
    if type(value) is int:
        member = cls._value2member_map_.get(value)
        if member is not None:
            return member  # type: ignore[return-value]
        if value >= 0 and cls.__members__ and not value & ~_flag_bits(cls):
            return cls(value)  # a combination: enum keeps it for the next lookup
    return value


@functools.cache
def _flag_bits(cls: type[enum.IntFlag]) -> int:
    """Every bit some flag of ``cls`` sets."""
    bits = 0
    for member in cls.__members__.values():
        bits |= member.value
    return bits


# -- reading ----------------------------------------------------------------------

# Generated ``_read`` methods read plaintext and rawdata inline, without
# checking each length against the payload: a slice past the end is just short, and
# the position then lies past the payload, so the next read raises struct.error (or
# IndexError, for a lone uint8_t read as p[pos]) and the decoder checks the final
# position. Either way the packet is bad_payload.


def read_inline(
    p: bytes, pos: int, o: int, budget: int, allowed: dict[int, type[M]]
) -> tuple[M | None, int]:
    """An inline message at pos (or None for the null id) and the position after it.
    ``budget`` is how many levels may still be nested below the current message."""
    ident = U16_UNPACK[o](p, pos)[0]
    if ident == NULL_ID:
        return None, pos + 2
    cls = allowed.get(ident)
    if cls is None:
        raise BadInline(f"inline message id {ident} is not allowed here")
    if budget <= 0:
        raise TooDeep("inline messages nested too deep")
    msg = cls.__new__(cls)
    # the header of an inline message is unused: DUNE's defaults, set inline for speed
    msg.timestamp = -1.0
    msg.src = 0xFFFF
    msg.src_ent = 0xFF
    msg.dst = 0xFFFF
    msg.dst_ent = 0xFF
    msg.extra = b""
    return msg, msg._read(p, pos + 2, o, budget - 1)


def read_list(
    p: bytes, pos: int, o: int, budget: int, allowed: dict[int, type[M]]
) -> tuple[list[M | None], int]:
    """A message-list at pos and the position after it (read_inline's steps, inlined
    in the loop for speed)."""
    unpack = U16_UNPACK[o]
    count = unpack(p, pos)[0]
    pos += 2
    if 2 * count > len(p) - pos:
        raise BadPayload(f"a list of {count} messages runs past the payload")
    items: list[M | None] = []
    append = items.append
    for _ in range(count):
        ident = unpack(p, pos)[0]
        pos += 2
        if ident == NULL_ID:
            append(None)
            continue
        cls = allowed.get(ident)
        if cls is None:
            raise BadInline(f"inline message id {ident} is not allowed here")
        if budget <= 0:
            raise TooDeep("inline messages nested too deep")
        msg = cls.__new__(cls)
        msg.timestamp = -1.0
        msg.src = 0xFFFF
        msg.src_ent = 0xFF
        msg.dst = 0xFFFF
        msg.dst_ent = 0xFF
        msg.extra = b""
        pos = msg._read(p, pos, o, budget - 1)
        append(msg)
    return items, pos


def decode(
    buf: bytes | bytearray | memoryview,
    by_id: dict[int, type[Message]],
    strict: bool = False,
    max_depth: int = DEFAULT_MAX_DEPTH,
) -> Message:
    """One packet: checks sync, length, CRC, message id, then the payload."""
    if not isinstance(buf, bytes):
        if not isinstance(buf, (bytearray, memoryview)):
            raise BadValue(f"expected bytes, got {type(buf).__name__}")
        buf = bytes(buf)
    n = len(buf)
    if n < 2:
        raise Truncated(f"{n} bytes: shorter than the synchronisation number")
    if buf[0] == _SYNC_LOW and buf[1] == _SYNC_HIGH:
        o = 0
    elif buf[0] == _SYNC_HIGH and buf[1] == _SYNC_LOW:
        o = 1
    else:
        raise BadSync(f"synchronisation number {buf[0]:02x}{buf[1]:02x}")
    if n < HEADER_SIZE:
        raise Truncated(f"{n} bytes: shorter than the {HEADER_SIZE}-byte header")
    _, ident, size, timestamp, src, src_ent, dst, dst_ent = _HEADER[o].unpack_from(buf)
    end = HEADER_SIZE + size
    if n < end + FOOTER_SIZE:
        raise Truncated(f"{n} bytes: the header announces {end + FOOTER_SIZE}")
    expected = U16_UNPACK[o](buf, end)[0]
    if crc16(memoryview(buf)[:end]) != expected:
        raise BadCrc(f"CRC mismatch (footer {expected:#06x})")
    cls = by_id.get(ident)
    if cls is None:
        raise UnknownMessage(f"message id {ident}")
    msg = cls.__new__(cls)
    msg.timestamp = timestamp
    msg.src = src
    msg.src_ent = src_ent
    msg.dst = dst
    msg.dst_ent = dst_ent
    p = buf[HEADER_SIZE:end]
    try:
        pos = msg._read(p, 0, o, max_depth - 1)
    except (struct.error, IndexError):
        raise BadPayload(f"{cls.ABBREV}: a field runs past the {size}-byte payload") from None
    if pos > size:
        raise BadPayload(f"{cls.ABBREV}: a length runs past the {size}-byte payload")
    if pos < size:
        if strict:
            raise BadPayload(f"{cls.ABBREV}: {size - pos} bytes left after the last field")
        msg.extra = p[pos:]
    else:
        msg.extra = b""
    return msg


# -- writing -------------------------------------------------------------------------


def write_inline(
    out: list[bytes], o: int, budget: int, value: Message | None, allowed: type[Message]
) -> None:
    if value is None:
        out.append(_NULL[o])
        return
    if not isinstance(value, allowed):
        raise BadInline(f"{type(value).__name__} is not allowed here (expected {allowed.__name__})")
    if budget <= 0:
        raise TooDeep("inline messages nested too deep")
    out.append(U16_PACK[o](value.ID))
    value._write(out, o, budget - 1)


def write_list(
    out: list[bytes],
    o: int,
    budget: int,
    items: Sequence[Message | None],
    allowed: type[Message],
) -> None:
    """A message-list (write_inline's steps, inlined in the loop for speed)."""
    if len(items) > MAX_PAYLOAD_SIZE // 2:
        raise TooLong(f"a list of {len(items)} messages")
    pack = U16_PACK[o]
    out.append(pack(len(items)))
    for item in items:
        if item is None:
            out.append(_NULL[o])
            continue
        if not isinstance(item, allowed):
            raise BadInline(
                f"{type(item).__name__} is not allowed here (expected {allowed.__name__})"
            )
        if budget <= 0:
            raise TooDeep("inline messages nested too deep")
        out.append(pack(item.ID))
        item._write(out, o, budget - 1)


def check_inline(value: M | None, allowed: type[Message], where: str) -> M | None:
    """The value of an inline field, if the field may hold it."""
    if value is not None and not isinstance(value, allowed):
        raise BadInline(
            f"{where}: {type(value).__name__} is not allowed (expected {allowed.__name__})"
        )
    return value


_ENCODE_ERRORS = (struct.error, TypeError, AttributeError, ValueError, OverflowError)


def encode(msg: Message, byte_order: str = "little", max_depth: int = DEFAULT_MAX_DEPTH) -> bytes:
    """The packet of a top-level message, little-endian unless byte_order="big"."""
    o = _ORDERS.get(byte_order)
    if o is None:
        raise BadValue(f"byte_order must be 'little' or 'big', not {byte_order!r}")
    if not isinstance(msg, Message) or not hasattr(type(msg), "ID"):
        raise BadValue(f"expected a message, got {type(msg).__name__}")
    out: list[bytes] = []
    try:
        msg._write(out, o, max_depth - 1)
        if msg.extra:
            out.append(msg.extra)
        payload = b"".join(out)
        size = len(payload)
        if size > MAX_PAYLOAD_SIZE:
            raise TooLong(f"a {msg.ABBREV} packet of {HEADER_SIZE + size + FOOTER_SIZE} bytes")
        body = (
            _HEADER[o].pack(
                SYNC, msg.ID, size, msg.timestamp, msg.src, msg.src_ent, msg.dst, msg.dst_ent
            )
            + payload
        )
    except _ENCODE_ERRORS as e:
        raise _diagnose(msg, e) from None
    return body + U16_PACK[o](crc16(body))


def _diagnose(msg: Message, error: Exception) -> IMCError:
    """The error a failed fast write stands for: the first bad value, found slowly."""
    try:
        for attr in _HEADER_ATTRS:
            _check_value(getattr(msg, attr), _HEADER_TYPES[attr], None, f"{msg.ABBREV}.{attr}", msg)
        _check_bytes(msg.extra, f"{msg.ABBREV}.extra")
        _check_fields(msg, f"{msg.ABBREV}", DEFAULT_MAX_DEPTH)
    except IMCError as found:
        return found
    return BadValue(f"{msg.ABBREV}: {error}")


def _check_fields(msg: Message, where: str, budget: int) -> None:
    for f in msg._FIELDS:
        _check_value(getattr(msg, f.attr), f.wire, f.target, f"{where}.{f.key}", msg, budget)


def _check_value(
    value: Any, wire: str, target: str | None, where: str, owner: Message, budget: int = 0
) -> None:
    if wire in _INT_RANGES:
        _check_int(value, wire, where)
    elif wire in ("fp32_t", "fp64_t"):
        _check_float(value, wire, where)
    elif wire == "plaintext":
        _text_bytes(value, where)
    elif wire == "rawdata":
        _check_bytes(value, where)
    elif wire == "message":
        _check_inline_value(value, target, where, owner, budget)
    elif wire == "message-list":
        if not isinstance(value, list):
            raise BadValue(f"{where}: expected a list, got {type(value).__name__}")
        if len(value) > MAX_PAYLOAD_SIZE // 2:
            raise TooLong(f"{where}: a list of {len(value)} messages")
        for i, item in enumerate(value):
            _check_inline_value(item, target, f"{where}[{i}]", owner, budget)


def _check_allowed(value: Any, target: str | None, where: str, owner: Message) -> Message:
    allowed = owner._registry.target(target)
    if not isinstance(value, allowed) or not hasattr(type(value), "ID"):
        raise BadInline(f"{where}: {type(value).__name__} is not allowed")
    return value


def _check_inline_value(
    value: Any, target: str | None, where: str, owner: Message, budget: int
) -> None:
    if value is None:
        return
    _check_allowed(value, target, where, owner)
    if budget <= 1:
        raise TooDeep(f"{where}: inline messages nested too deep")
    _check_fields(value, where, budget - 1)


def _check_int(value: Any, wire: str, where: str) -> int:
    if not isinstance(value, int):  # bool too, as encode takes it: True is 1
        raise BadValue(f"{where}: expected an integer, got {type(value).__name__}")
    lo, hi = _INT_RANGES[wire]
    if not lo <= value <= hi:
        raise OutOfRange(f"{where}: {value} is outside {wire} ({lo}..{hi})")
    return int(value)


def _check_float(value: Any, wire: str, where: str) -> float:
    if not isinstance(value, (int, float)):
        raise BadValue(f"{where}: expected a number, got {type(value).__name__}")
    try:
        number = float(value)
        if wire == "fp32_t":
            number = _F32.unpack(_F32.pack(number))[0]
    except OverflowError:
        raise OutOfRange(f"{where}: {value} is outside {wire}") from None
    return number


def _check_bytes(value: Any, where: str) -> bytes:
    if not isinstance(value, (bytes, bytearray)):
        raise BadValue(f"{where}: expected bytes, got {type(value).__name__}")
    if len(value) > MAX_PAYLOAD_SIZE:
        raise TooLong(f"{where}: {len(value)} bytes")
    return bytes(value)


def _text_bytes(value: Any, where: str) -> bytes:
    if not isinstance(value, str):
        raise BadValue(f"{where}: expected str, got {type(value).__name__}")
    try:
        data = value.encode("utf-8", "surrogateescape")
    except UnicodeEncodeError:
        raise BadValue(f"{where}: text that no byte string maps to") from None
    if len(data) > MAX_PAYLOAD_SIZE:
        raise TooLong(f"{where}: a text of {len(data)} bytes")
    return data


# -- canonical JSON ------------------------------------------------------------------


def _float_json(value: float) -> float | str:
    if math.isnan(value):
        return "NaN"
    if math.isinf(value):
        return "Infinity" if value > 0 else "-Infinity"
    return value


def _value_json(value: Any, f: FieldInfo, where: str, owner: Message, budget: int) -> Any:
    wire = f.wire
    if wire in _INT_RANGES:
        return _check_int(value, wire, where)
    if wire in ("fp32_t", "fp64_t"):
        return _float_json(_check_float(value, wire, where))
    if wire == "plaintext":
        return _text_bytes(value, where).decode("latin-1")
    if wire == "rawdata":
        return _check_bytes(value, where).hex()
    if wire == "message":
        return _inline_json(value, f.target, where, owner, budget)
    if not isinstance(value, list):
        raise BadValue(f"{where}: expected a list, got {type(value).__name__}")
    return [
        _inline_json(item, f.target, f"{where}[{i}]", owner, budget) for i, item in enumerate(value)
    ]


def _inline_json(
    value: Any, target: str | None, where: str, owner: Message, budget: int
) -> dict[str, Any] | None:
    if value is None:
        return None
    _check_allowed(value, target, where, owner)
    if budget <= 0:
        raise TooDeep(f"{where}: inline messages nested too deep")
    return {"abbrev": value.ABBREV, "fields": _fields_json(value, budget - 1)}


def _fields_json(msg: Message, budget: int) -> dict[str, Any]:
    return {
        f.key: _value_json(getattr(msg, f.attr), f, f"{msg.ABBREV}.{f.key}", msg, budget)
        for f in msg._FIELDS
    }


_TOP_KEYS = frozenset(("abbrev", "fields", "extra", *_HEADER_ATTRS))
_INLINE_KEYS = frozenset(("abbrev", "fields"))
_SPECIAL_FLOATS = {"NaN": math.nan, "Infinity": math.inf, "-Infinity": -math.inf}


#: the JSON default of each numeric wire type
_ZERO: dict[str, int | float] = {
    **{wire: 0 for wire in _INT_RANGES},
    "fp32_t": 0.0,
    "fp64_t": 0.0,
}


def _message_from_json(data: Any, registry: Registry) -> Message:
    if not isinstance(data, dict):
        hint = " (for the JSON text use from_json)" if isinstance(data, (str, bytes)) else ""
        raise BadValue(f"a message must be an object, not {type(data).__name__}{hint}")
    unknown = sorted(str(k) for k in data if k not in _TOP_KEYS)
    if unknown:
        raise BadValue(f"unknown key {unknown[0]!r}")
    abbrev = data.get("abbrev")
    if not isinstance(abbrev, str):
        raise BadValue("a message needs its abbrev as a string")
    cls = registry.by_abbrev.get(abbrev)
    if cls is None:
        raise UnknownMessage(f"no message {abbrev!r}")
    msg = _fill(cls, data, abbrev, DEFAULT_MAX_DEPTH - 1, registry)
    for attr in _HEADER_ATTRS:
        if attr in data:
            value = data[attr]
            wire = _HEADER_TYPES[attr]
            setattr(msg, attr, _number_from_json(value, wire, attr))
    if "extra" in data:
        msg.extra = _hex_from_json(data["extra"], "extra")
    return msg


def _fill(
    cls: type[Message], data: dict[str, Any], where: str, budget: int, registry: Registry
) -> Message:
    msg = cls()
    fields = data.get("fields", {})
    if not isinstance(fields, dict):
        raise BadValue(f"{where}: fields must be an object")
    known = {f.key: f for f in cls._FIELDS}
    # In the canonical JSON a missing field is 0, empty or null, as in a DUNE message
    # never set, not the spec's `value` that the keyword constructor defaults to.
    for info in cls._FIELDS:
        if info.key not in fields and info.wire in _ZERO:
            setattr(msg, info.attr, _ZERO[info.wire])
    for key, value in fields.items():
        f = known.get(key)
        if f is None:
            raise BadValue(f"{where}: unknown field {key!r}")
        setattr(msg, f.attr, _field_from_json(value, f, f"{where}.{key}", budget, registry))
    return msg


def _field_from_json(value: Any, f: FieldInfo, where: str, budget: int, registry: Registry) -> Any:
    wire = f.wire
    if wire in _INT_RANGES or wire in ("fp32_t", "fp64_t"):
        return _number_from_json(value, wire, where)
    if wire == "plaintext":
        if not isinstance(value, str):
            raise BadValue(f"{where}: expected a string")
        try:
            return value.encode("latin-1").decode("utf-8", "surrogateescape")
        except UnicodeEncodeError:
            raise BadValue(f"{where}: a character above U+00FF") from None
    if wire == "rawdata":
        return _hex_from_json(value, where)
    allowed = registry.target(f.target)
    if wire == "message":
        return _inline_from_json(value, allowed, where, budget, registry)
    if not isinstance(value, list):
        raise BadValue(f"{where}: expected a list")
    if len(value) > MAX_PAYLOAD_SIZE // 2:
        raise TooLong(f"{where}: a list of {len(value)} messages")
    return [
        _inline_from_json(item, allowed, f"{where}[{i}]", budget, registry)
        for i, item in enumerate(value)
    ]


def _inline_from_json(
    value: Any, allowed: type[Message], where: str, budget: int, registry: Registry
) -> Message | None:
    if value is None:
        return None
    if not isinstance(value, dict):
        raise BadValue(f"{where}: an inline message must be an object or null")
    unknown = sorted(str(k) for k in value if k not in _INLINE_KEYS)
    if unknown:
        raise BadValue(f"{where}: unknown key {unknown[0]!r}")
    abbrev = value.get("abbrev")
    if not isinstance(abbrev, str):
        raise BadValue(f"{where}: an inline message needs its abbrev as a string")
    cls = registry.by_abbrev.get(abbrev)
    if cls is None or not issubclass(cls, allowed):
        raise BadInline(f"{where}: {abbrev} is not allowed here")
    if budget <= 0:
        raise TooDeep(f"{where}: inline messages nested too deep")
    return _fill(cls, value, f"{where}.{abbrev}", budget - 1, registry)


def _number_from_json(value: Any, wire: str, where: str) -> int | float:
    if wire in _INT_RANGES:
        if type(value) is not int:
            raise BadValue(f"{where}: expected an integer")
        return _check_int(value, wire, where)
    if isinstance(value, str):
        special = _SPECIAL_FLOATS.get(value)
        if special is None:
            raise BadValue(f"{where}: {value!r} is not a number")
        return special
    if type(value) is not float and type(value) is not int:
        raise BadValue(f"{where}: expected a number")
    try:
        return float(value)
    except OverflowError:
        raise OutOfRange(f"{where}: {value} is outside {wire}") from None


def _hex_from_json(value: Any, where: str) -> bytes:
    if not isinstance(value, str):
        raise BadValue(f"{where}: expected a hex string")
    try:
        data = bytes.fromhex(value)
    except ValueError:
        raise BadValue(f"{where}: not a hex string") from None
    if len(data) * 2 != len(value):
        raise BadValue(f"{where}: not a hex string")
    return data
