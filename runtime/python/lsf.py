"""LSF logs: DUNE's log files, read and written.

DUNE logs into a folder ``log/<system>/<date>/<time>[_<label>]/`` holding
``Data.lsf.gz`` (the packets back to back, no file header; the gzip stream is made of
many members), ``IMC.xml.gz`` (the spec DUNE was built with), ``Config.ini`` and
``Output.txt``. This module opens such a folder or a data file (``.lsf``, ``.lsf.gz``
with any number of members, ``.lsf.bz2``; the compression is told by the first bytes,
not the name) and gives its packets, raw or decoded, and tables of one message::

    from imc import lsf
    with lsf.open("log/lauv-xplore-1/20261217/082435_rows") as log:
        for msg in log.messages("EstimatedState", src=0x1E, start=t0, end=t1):
            ...
        table = log.table("EstimatedState", fields=["x", "y", "depth"])  # numpy columns
    lsf.read_table(path, "EstimatedState").to_pandas()

Nothing is lost silently:

- Bytes that are not packets (garbage, a bad CRC, a packet cut short) are skipped
  with the rules of ``imc.Framer`` and counted in ``log.stats.skipped``.
- A gzip stream cut short yields every packet before the cut and a ``LogWarning``
  (``log.problems`` keeps it); a corrupt one raises ``LogError`` after every packet
  before the damage has been yielded.
- A packet whose id this package does not know, or whose layout differs between
  the log's own spec and this package (compared through the wire fingerprints), is
  given as a raw ``Packet`` and counted in ``log.stats.raw``; one warning names the
  messages of the log's spec that this package will not decode.

This module is the same in both implementations of the package (pure Python and
compiled): it uses the package's API (decode, encode, the message classes and their
``_FIELDS``, the framer, the wire fingerprints), which both have. Reading is fastest with numpy
installed (packets are then found and checked vectorised, and fixed-size messages
become columns without one Python object per message); without numpy it uses
``imc.Framer``. ``Table.to_arrow()`` needs pyarrow and ``Table.to_pandas()`` pandas.
"""

from __future__ import annotations

import builtins
import bz2
import gzip
import hashlib
import importlib
import json
import os
import struct
import sys
import warnings
import zlib
from collections import Counter
from collections.abc import Iterable, Iterator, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, BinaryIO, NamedTuple, Self
from xml.etree import ElementTree

from . import (
    MESSAGES,
    SPEC_MD5,
    SPEC_VERSION,
    WIRE_FINGERPRINTS,
    Frame,
    Framer,
    IMCError,
    Message,
    Skipped,
    crc16,
    decode,
    encode,
)
from ._pure._spec import SYNC

#: the spec's synchronisation number as a packet's first byte: little-endian (0x54 for
#: IMC 5.4.x) and big-endian (0xFE); the scans below look for these
_SYNC_LO, _SYNC_HI = SYNC & 0xFF, SYNC >> 8


def _optional(name: str) -> Any:
    """An optional module, or None when it is not installed."""
    try:
        return importlib.import_module(name)
    except ImportError:
        return None


#: numpy is optional: without it reading falls back to imc.Framer, and tables fail
_np: Any = _optional("numpy")

__all__ = [
    "LogError",
    "LogReader",
    "LogSpec",
    "LogStats",
    "LogWarning",
    "LogWriter",
    "Packet",
    "Table",
    "open",
    "read_table",
]

HEADER_SIZE = 20
FOOTER_SIZE = 2
MAX_PACKET_SIZE = 65535
#: names of a log folder's data file, in the order they are looked for
DATA_NAMES = ("Data.lsf.gz", "Data.lsf", "Data.lsf.bz2")
SPEC_NAMES = ("IMC.xml.gz", "IMC.xml")
#: decompressed bytes indexed at once (a block); a packet may span two blocks
BLOCK_SIZE = 8 << 20
_READ_SIZE = 1 << 20
_HEADER = (struct.Struct("<HHHdHBHB"), struct.Struct(">HHHdHBHB"))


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


# -- the log's own spec ----------------------------------------------------------------


@dataclass
class LogSpec:
    """What this module reads of an IMC.xml (a log's own spec): message names, field
    types, enumeration names, and each message's wire fingerprint (the format of
    ``imcgen.fingerprint``, computed here with the standard library)."""

    version: str
    md5: str
    #: id -> abbrev
    names: dict[int, str]
    #: id -> wire fingerprint
    fingerprints: dict[int, str]
    #: abbrev -> field abbrev -> {value: name} for enumerated and bitfield fields
    enums: dict[str, dict[str, dict[int, str]]]
    #: the XML itself
    xml: bytes = b""
    #: id -> the ids its inline fields may hold (None: any message), for those with any
    inline: dict[int, frozenset[int] | None] = field(default_factory=dict)

    @classmethod
    def parse(cls, xml: bytes) -> LogSpec:
        if b"<!DOCTYPE" in xml[:4096] or b"<!ENTITY" in xml:
            raise LogError("the spec holds a DTD or entity declaration")
        try:
            root = ElementTree.fromstring(xml)
        except ElementTree.ParseError as e:
            raise LogError(f"the spec is not well-formed XML ({e})") from None
        if root.tag != "messages":
            raise LogError(f"the spec's root element is <{root.tag}>, not <messages>")
        ids: dict[str, int] = {}
        for m in root.findall("message"):
            try:
                ids[m.get("abbrev", "")] = int(m.get("id", ""), 0)
            except ValueError:
                raise LogError(f"message {m.get('abbrev')!r} has no numeric id") from None
        groups = {
            g.get("abbrev", ""): [t.get("abbrev", "") for t in g.findall("message-type")]
            for g in root.findall("message-groups/message-group")
        }
        defs: dict[str, dict[int, str]] = {}
        for kind in ("enumerations", "bitfields"):
            for d in root.findall(f"{kind}/def"):
                defs[f"{kind}:{d.get('abbrev')}"] = _values(d)
        names: dict[int, str] = {}
        prints: dict[int, str] = {}
        inline: dict[int, frozenset[int] | None] = {}
        enums: dict[str, dict[str, dict[int, str]]] = {}
        for m in root.findall("message"):
            abbrev = m.get("abbrev", "")
            ident = ids[abbrev]
            names[ident] = abbrev
            lines = ["imc-layout/1", f"message {ident}"]
            for f in m.findall("field"):
                wire = f.get("type", "")
                if wire in ("message", "message-list"):
                    c = _constraint(f.get("message-type"), ids, groups)
                    lines.append(f"field {wire} {c}")
                    held = None if c == "*" else frozenset(int(i) for i in c[1:-1].split(",") if i)
                    before = inline.get(ident, frozenset())
                    inline[ident] = None if held is None or before is None else before | held
                else:
                    lines.append(f"field {wire}")
                values = _values(f)
                if f.get("enum-def"):
                    values = defs.get(f"enumerations:{f.get('enum-def')}", {})
                elif f.get("bitfield-def"):
                    values = defs.get(f"bitfields:{f.get('bitfield-def')}", {})
                if values:
                    enums.setdefault(abbrev, {})[f.get("abbrev", "")] = values
            text = "".join(line + "\n" for line in lines)
            prints[ident] = hashlib.sha256(text.encode("utf-8")).hexdigest()[:16]
        return cls(
            version=root.get("version", "?"),
            md5=hashlib.md5(xml).hexdigest(),
            names=names,
            fingerprints=prints,
            inline=inline,
            enums=enums,
            xml=xml,
        )

    @classmethod
    def load(cls, path: str | os.PathLike[str]) -> LogSpec:
        data = Path(path).read_bytes()
        if data[:2] == b"\x1f\x8b":
            try:
                data = gzip.decompress(data)
            except (OSError, EOFError, zlib.error) as e:
                raise LogError(f"{path}: corrupt gzip ({e})") from None
        return cls.parse(data)


def _holds(targets: frozenset[int] | None, ids: set[int]) -> bool:
    """Whether an inline field of these targets (None: any message) may hold one of ids."""
    return targets is None or bool(targets & ids)


def _values(el: ElementTree.Element) -> dict[int, str]:
    out: dict[int, str] = {}
    for v in el.findall("value"):
        try:
            out[int(v.get("id", ""), 0)] = v.get("abbrev", "")
        except ValueError:
            continue
    return out


def _constraint(target: str | None, ids: dict[str, int], groups: dict[str, list[str]]) -> str:
    if target is None:
        return "*"
    if target in groups and target not in ids:
        members = sorted({ids[a] for a in groups[target] if a in ids})
    elif target in ids:
        members = [ids[target]]
    else:
        members = []
    return "{" + ",".join(str(i) for i in members) + "}"


# -- bytes: files, gzip members, bz2 streams ------------------------------------------------


def _chunks(path: Path, problems: list[str]) -> Iterator[bytes]:
    """The decompressed bytes of a data file, in pieces. A cut compressed stream
    ends the data with a problem noted; a corrupt one raises LogError (after the
    bytes before it were given)."""
    with builtins.open(path, "rb") as f:
        head = f.read(3)
        f.seek(0)
        if head[:2] == b"\x1f\x8b":
            yield from _gzip_chunks(f, path, problems)
        elif head == b"BZh":
            yield from _bz2_chunks(f, path, problems)
        else:
            while chunk := f.read(_READ_SIZE * 8):
                yield chunk


def _gzip_chunks(f: BinaryIO, path: Path, problems: list[str]) -> Iterator[bytes]:
    """Every member of a gzip stream, one after the other (DUNE starts a new member
    about every 128 KiB and at each flush)."""
    d = zlib.decompressobj(31)
    member, fed, consumed = 1, False, 0
    while data := f.read(_READ_SIZE):
        while data:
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


# -- finding packets --------------------------------------------------------------------------


class _Block(NamedTuple):
    """The packets found in one block of decompressed bytes: packet i is
    ``buf[offsets[i] : offsets[i] + lengths[i]]``, at stream offset
    ``positions[i]`` (``base + offsets[i]`` when positions is None)."""

    base: int
    buf: bytes
    offsets: Any  # numpy int64 array, or a list of ints
    lengths: Any
    positions: list[int] | None = None
    #: the header columns, once computed
    cache: dict[str, Any] | None = None


class _Scanner:
    """Turns decompressed bytes into blocks of packets, with ``imc.Framer``'s rules.

    With numpy, a block is checked vectorised: the chain of packets that follow each
    other back to back from where the last one ended (each next one starting with the
    synchronisation number), and their CRCs, in batches. Where that chain breaks (no
    sync where the next packet should start, a bad CRC, a candidate longer than the
    data) an ``imc.Framer`` takes over until it finds the next good packet, so every
    packet and skipped range is what the framer alone would give. Without numpy the
    framer does all of it."""

    def __init__(self, use_numpy: bool | None = None, verify_crc: bool = True) -> None:
        self.verify_crc = verify_crc
        self.np = _np is not None if use_numpy is None else use_numpy and _np is not None
        self.skipped: list[Skipped] = []
        self._carry = b""
        self._base = 0  # stream offset of the carry's first byte
        self._framer: Framer | None = None  # set while the framer has the stream
        self._fed = 0  # bytes of the carry the framer holds already

    def feed(self, data: bytes, final: bool) -> _Block:
        if not self.np:
            return self._framer_block(data, final)
        np = _np
        assert np is not None
        buf = self._carry + data if self._carry else data
        base = self._base
        n = len(buf)
        offs: list[Any] = []
        lens: list[Any] = []
        pos = 0
        fpos = self._fed
        while True:
            if self._framer is not None:
                pos = self._with_framer(base, buf, fpos, final, offs, lens)
                if self._framer is not None:
                    break
            o, ln, stop, broken = _fast_chain(buf, pos, final, self.verify_crc)
            offs.append(o)
            lens.append(ln)
            pos = stop
            if not broken:
                break
            self._framer = Framer()
            # the framer counts stream offsets from where it starts
            self._framer_start = base + pos
            fpos = pos
        if self._framer is not None:
            held = self._framer.buffered
            self._carry = buf[n - held :] if held else b""
            self._fed = held
            self._base = base + n - held
        else:
            self._carry = buf[pos:]
            self._fed = 0
            self._base = base + pos
        return _Block(
            base,
            buf,
            np.concatenate([np.asarray(x, np.int64) for x in offs])
            if offs
            else np.zeros(0, np.int64),
            np.concatenate([np.asarray(x, np.int64) for x in lens])
            if lens
            else np.zeros(0, np.int64),
            None,
            {},
        )

    _framer_start = 0

    def _with_framer(
        self, base: int, buf: bytes, fpos: int, final: bool, offs: list[Any], lens: list[Any]
    ) -> int:
        """Feeds the framer from buf[fpos:] until it yields a packet; returns where the
        fast path goes on (after that packet), or len(buf) if it found none."""
        framer = self._framer
        assert framer is not None
        n = len(buf)
        step = 1 << 16
        shift = self._framer_start - base  # buffer index of the framer's offset 0
        events: list[Frame | Skipped] = []
        while fpos < n or final:
            if fpos < n:
                events = framer.feed(buf[fpos : fpos + step])
                fpos = min(n, fpos + step)
            else:
                events = framer.finish()
                final = False  # finish once
            for ev in events:
                if isinstance(ev, Skipped):
                    self.skipped.append(
                        Skipped(ev.offset + self._framer_start, ev.length, ev.reason)
                    )
                    continue
                o = ev.offset + shift
                offs.append([o])
                lens.append([len(ev.data)])
                self._framer = None
                return o + len(ev.data)
            if fpos >= n and not final:
                break
        return n

    def _framer_block(self, data: bytes, final: bool) -> _Block:
        if self._framer is None:
            self._framer = Framer()
        events = self._framer.feed(data)
        if final:
            events += self._framer.finish()
        frames_: list[Frame] = []
        for ev in events:
            if isinstance(ev, Skipped):
                self.skipped.append(ev)
            else:
                frames_.append(ev)
        offs: list[int] = []
        lens: list[int] = []
        pos = 0
        for f in frames_:
            offs.append(pos)
            lens.append(len(f.data))
            pos += len(f.data)
        data = b"".join(f.data for f in frames_)
        return _Block(0, data, offs, lens, [f.offset for f in frames_], {})


# CRC-16/ARC tables for the vectorised check: _ZTAB[k][v] is the CRC of byte v followed
# by k zero bytes (the CRC is linear, init 0 and no final xor: a packet's CRC is the
# XOR over its bytes of each one's entry).
_ZTAB: Any = None


def _ztab(rows: int) -> Any:
    global _ZTAB
    assert _np is not None
    if _ZTAB is None or len(_ZTAB) < rows:
        have = 0 if _ZTAB is None else len(_ZTAB)
        size = max(rows, 2 * have, 256)
        table = _np.zeros((size, 256), _np.uint16)
        if have:
            table[:have] = _ZTAB
        else:
            base = []
            for i in range(256):
                c = i
                for _ in range(8):
                    c = (c >> 1) ^ 0xA001 if c & 1 else c >> 1
                base.append(c)
            table[0] = base
            have = 1
        first = table[0].astype(_np.uint32)
        for k in range(have, size):
            prev = table[k - 1].astype(_np.uint32)
            table[k] = (prev >> 8) ^ first[prev & 0xFF]
        _ZTAB = table
    return _ZTAB


def _crc_ok(b: Any, offs: Any, length: int) -> Any:
    """Whether each packet of one length at offsets ``offs`` in the byte array ``b``
    has a good CRC (numpy; both byte orders).

    The CRC is linear (initial value 0, no final xor), so the CRC of the XOR of
    several packets of one length is the XOR of their CRCs: packets are checked in
    groups, each group's XOR against the XOR of its footers. Each packet is in two
    groups: the B consecutive packets around it, and the B packets at its index
    modulo B among B*B consecutive ones (B is 64, or less for fewer packets). A bad packet makes both its groups fail,
    unless the other errors of a group cancel its own; two packets share at most
    one group, so equal errors in two packets (a stuck bit) cannot hide. A group
    of several bad packets passes with a chance of 2^-16, the CRC-16's own odds
    against random damage. The packets of a failing group are checked one by one,
    and so are those in no whole group."""
    np = _np
    assert np is not None
    n = len(offs)
    ok = np.ones(n, bool)
    if n == 0:
        return ok
    body = length - FOOTER_SIZE
    contiguous = n > 1 and bool(offs[-1] - offs[0] == (n - 1) * length)
    if contiguous and bool(np.all(np.diff(offs) == length)):
        rows = np.ndarray((n, length), np.uint8, buffer=b, offset=int(offs[0]), strides=(length, 1))
    else:
        rows = _rows(b, offs, length)
    big = rows[:, 0] == _SYNC_HI
    lo = rows[:, body].astype(np.uint16)
    hi = rows[:, body + 1].astype(np.uint16)
    foot = np.where(big, lo << 8 | hi, hi << 8 | lo)
    batch = next((k for k in (64, 32, 16, 8, 4) if k * k <= n), 1)
    square = batch * batch
    full = n - n % square if batch > 1 else 0
    tab = _ztab(body)
    suspects = np.zeros(n, bool)
    suspects[full:] = True
    if full:
        sb = full // square
        grid = rows[:full].reshape(sb, batch, batch, length)
        feet = foot[:full].reshape(sb, batch, batch)
        # consecutive groups: (super block, batch); residue groups: (super block, residue)
        for axis in (2, 1):
            x = np.bitwise_xor.reduce(grid, axis=axis).reshape(-1, length)
            expect = np.bitwise_xor.reduce(feet, axis=axis).reshape(-1)
            bad = np.flatnonzero(_crc_rows(x, body, tab) != expect)
            if len(bad):
                s_, g = bad // batch, bad % batch
                if axis == 2:  # batch g of square s_: rows s_*B*B + g*B + j
                    idx = (s_ * square + g * batch)[:, None] + np.arange(batch)
                else:  # residue g: rows s_*B*B + j*B + g
                    idx = (s_ * square + g)[:, None] + batch * np.arange(batch)
                suspects[idx.reshape(-1)] = True
    check = np.flatnonzero(suspects)
    if len(check) * body < 4096:
        for i in check.tolist():
            ok[i] = crc16(rows[i, :body].tobytes()) == int(foot[i])
    elif len(check):
        ok[check] = _crc_rows(rows[check], body, tab) == foot[check]
    return ok


#: bytes of a span given to the runtime's CRC at once (its fastest size, measured)
_SPAN_CHUNK = 16384
#: whether _chain_ok checks by spans (else by XOR groups, by length)
_USE_SPANS = True


def _chain_ok(b: Any, buf: bytes, offs: Any, lens: Any) -> Any:
    """Whether each packet of a chain has a good CRC.

    A long run of one length is checked in XOR groups (``_crc_ok``). Otherwise the
    little-endian packets are checked by spans of packets that follow each other:
    a packet followed by its CRC written little-endian has a CRC-16/ARC of 0, and so
    has a span of such packets (the CRC is linear, with initial value 0), so one
    CRC over a span's bytes (the runtime's, a few KiB at a time) checks every packet
    in it; a span whose CRC is not 0 is halved until the bad packets are found. A
    span hides its bad packets only if their errors cancel, a chance of 2^-16 for
    two or more (the CRC-16's own odds); one bad packet is always found.
    Big-endian packets are checked in XOR groups, by length."""
    np = _np
    n = len(offs)
    if n >= 4096 and lens[0] == lens[-1] and bool((lens == lens[0]).all()):
        return _crc_ok(b, offs, int(lens[0]))
    ok = np.ones(n, bool)
    big = b[offs] == _SYNC_HI
    parts: list[tuple[Any, str]] = [(np.arange(n), "groups")]
    if _USE_SPANS:
        parts = [(np.flatnonzero(big), "groups"), (np.flatnonzero(~big), "spans")]
    for which, check in parts:
        if not len(which):
            continue
        o, ln = offs[which], lens[which]
        if check == "groups":
            order = np.argsort(ln, kind="stable")
            cuts = np.flatnonzero(np.diff(ln[order])) + 1
            for sel in np.split(order, cuts):
                ok[which[sel]] = _crc_ok(b, o[sel], int(ln[sel[0]]))
            continue
        view = memoryview(buf)
        ends = o + ln
        cuts = (np.flatnonzero(o[1:] != ends[:-1]) + 1).tolist()
        starts, stops = o.tolist(), ends.tolist()
        todo = list(zip([0, *cuts], [*cuts, len(o)], strict=True))
        while todo:
            lo, hi = todo.pop()
            start, stop = starts[lo], stops[hi - 1]
            crc = 0
            for at in range(start, stop, _SPAN_CHUNK):
                crc = crc16(view[at : min(stop, at + _SPAN_CHUNK)], crc)
            if crc == 0:
                continue
            if hi - lo == 1:
                ok[which[lo]] = False
                continue
            mid = (lo + hi) // 2
            todo += [(lo, mid), (mid, hi)]
    return ok


def _rows(b: Any, offs: Any, width: int) -> Any:
    """The ``width`` bytes at each offset, as the rows of a new array."""
    np = _np
    if not len(offs):
        return np.zeros((0, width), np.uint8)
    return np.lib.stride_tricks.sliding_window_view(b, width)[offs]


def _crc_rows(rows: Any, body: int, tab: Any) -> Any:
    """The CRC-16 of the first ``body`` bytes of each row, a column at a time."""
    np = _np
    crc = np.zeros(len(rows), np.uint16)
    for i in range(body):
        crc ^= tab[body - 1 - i][rows[:, i]]
    return crc


def _fast_chain(
    buf: bytes, start: int, final: bool, verify_crc: bool = True
) -> tuple[Any, Any, int, bool]:
    """The packets back to back from ``start``, checked: (offsets, lengths, where the
    chain stops, whether it stopped at a break rather than at the data's end)."""
    np = _np
    assert np is not None
    b = np.frombuffer(buf, np.uint8)
    n = len(b)
    offs, lens, stop = _probe_chain(b, start, n)
    broken = stop < n
    if broken and n - stop >= 6 and _is_sync(b, stop):
        length = _length_at(b, stop)
        if stop + length > n and not final and length <= MAX_PACKET_SIZE:
            broken = False  # the rest of this packet is in the next block
    elif broken and n - stop < 6 and not final and _maybe_sync(b, stop):
        broken = False
    if len(offs):
        # CRCs, by length
        ok = _chain_ok(b, buf, offs, lens) if verify_crc else None
        if ok is not None and not ok.all():
            first = int(np.argmin(ok))
            stop = int(offs[first])
            offs, lens = offs[:first], lens[:first]
            broken = True
    return offs, lens, stop, broken


def _is_sync(b: Any, i: int) -> bool:
    lo, hi = b[i], b[i + 1]
    return bool((lo == _SYNC_LO and hi == _SYNC_HI) or (lo == _SYNC_HI and hi == _SYNC_LO))


def _maybe_sync(b: Any, i: int) -> bool:
    n = len(b)
    if i >= n:
        return False
    if n - i == 1:
        return bool(b[i] in (_SYNC_LO, _SYNC_HI))
    return _is_sync(b, i)


def _length_at(b: Any, i: int) -> int:
    if b[i] == _SYNC_LO:
        size = int(b[i + 4]) | int(b[i + 5]) << 8
    else:
        size = int(b[i + 4]) << 8 | int(b[i + 5])
    return HEADER_SIZE + size + FOOTER_SIZE


def _probe_chain(b: Any, start: int, n: int) -> tuple[Any, Any, int]:
    """Offsets and lengths of the packets that follow each other from ``start``,
    each starting with a sync and ending within the data (CRCs not checked)."""
    np = _np
    assert np is not None
    if n - start < 6 or not _is_sync(b, start):
        return np.zeros(0, np.int64), np.zeros(0, np.int64), start
    # a run of packets of one length, probed at its stride
    length = _length_at(b, start)
    if length > MAX_PACKET_SIZE:
        return np.zeros(0, np.int64), np.zeros(0, np.int64), start
    count = (n - start) // length
    if count >= 64:
        # the sync and size of every packet-length step, read through a strided view
        probe = _np.ndarray(
            (count,),
            _np.dtype({"names": ["sync", "size"], "formats": ["<u2", "<u2"], "offsets": [0, 4]}),
            buffer=b,
            offset=start,
            strides=(length,),
        )
        same = (probe["sync"] == probe["sync"][0]) & (probe["size"] == probe["size"][0])
        run = count if bool(same.all()) else int(np.argmin(same))
        if run >= 64:
            offs = start + length * np.arange(run, dtype=np.int64)
            rest_o, rest_l, stop = _probe_chain(b, start + run * length, n)
            return (
                np.concatenate([offs, rest_o]),
                np.concatenate([np.full(run, length, np.int64), rest_l]),
                stop,
            )
    # any lengths: every sync candidate, each one's successor, and the path from start
    # found by pointer doubling
    view = b[start:]
    lo = np.flatnonzero((view[:-1] == _SYNC_LO) & (view[1:] == _SYNC_HI))
    hi = np.flatnonzero((view[:-1] == _SYNC_HI) & (view[1:] == _SYNC_LO))
    cand = (lo if not len(hi) else np.sort(np.concatenate([lo, hi]))).astype(np.int64) + start
    cand = cand[cand <= n - 6]
    little = b[cand] == _SYNC_LO
    s4 = b[cand + 4].astype(np.int64)
    s5 = b[cand + 5].astype(np.int64)
    size = np.where(little, s4 | s5 << 8, s4 << 8 | s5)
    length_a = size + HEADER_SIZE + FOOTER_SIZE
    nxt = cand + length_a
    m = len(cand)
    k = np.searchsorted(cand, nxt)
    k_clipped = np.minimum(k, m - 1)
    linked = (k < m) & (cand[k_clipped] == nxt) & (length_a <= MAX_PACKET_SIZE)
    sink = m
    succ = np.where(linked, k, sink)
    # a candidate that ends exactly at the data's end ends the chain well
    ends = (nxt == n) & (length_a <= MAX_PACKET_SIZE)
    succ = np.append(succ, sink)
    on = np.zeros(m + 1, bool)
    on[0] = True
    jump = succ.copy()
    count_on = 1
    while True:
        idx = np.flatnonzero(on)
        on[jump[idx]] = True
        new = int(on.sum())
        if new == count_on:
            break
        count_on = new
        jump = jump[jump]
    path = np.flatnonzero(on[:m])
    last = int(path[-1])
    if succ[last] == sink and not ends[last]:
        # the last one's successor is not a sync: the chain breaks after it (or at
        # it, when it runs past the data or is too long)
        if nxt[last] > n or length_a[last] > MAX_PACKET_SIZE:
            path = path[:-1]
            stop = int(cand[last])
        else:
            stop = int(nxt[last])
    else:
        stop = int(nxt[last])
    return cand[path], length_a[path], stop


# -- reading -----------------------------------------------------------------------------------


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

    @property
    def skipped_bytes(self) -> int:
        return sum(s.length for s in self.skipped)


_BY_ID: dict[int, type[Message]] = {cls.ID: cls for cls in MESSAGES}
_BY_ABBREV: dict[str, type[Message]] = {cls.ABBREV: cls for cls in MESSAGES}


class LogReader:
    """An LSF log: a folder (with its own spec) or a data file.

    ``packets()``, ``messages()`` and ``table()`` read the log from its start each
    time they are called; each takes the same filters, applied to the header
    before anything is decoded: ``message`` (an abbrev, id or class, or several),
    ``src``, ``src_ent`` (one or several), ``start`` and ``end`` (timestamps,
    inclusive, exclusive).

    ``spec``: the log's spec (a path or a ``LogSpec``) when it is not beside the data.
    ``use_numpy``: False reads with ``imc.Framer`` alone (the default uses numpy when
    it is installed). ``verify_crc=False`` trusts the log: with numpy, packets that
    follow each other back to back are taken without checking their CRCs (a packet
    that does not start where the last one ended is still found by the framer, CRC
    checked). ``fingerprints``: the wire fingerprints to compare the log's spec with
    (default this package's ``WIRE_FINGERPRINTS``)."""

    def __init__(
        self,
        source: str | os.PathLike[str] | bytes,
        *,
        spec: str | os.PathLike[str] | LogSpec | None = None,
        use_numpy: bool | None = None,
        verify_crc: bool = True,
        fingerprints: dict[int, str] | None = None,
    ) -> None:
        self._spec_problems: list[str] = []
        self._read_problems: list[str] = []
        self.stats = LogStats()
        self._use_numpy = use_numpy
        self._verify_crc = verify_crc
        self._bytes: bytes | None = None
        self.folder: Path | None = None
        self.data_path: Path | None = None
        self.spec_path: Path | None = None
        if isinstance(source, (bytes, bytearray, memoryview)):
            self._bytes = bytes(source)
            self.name = "<bytes>"
        else:
            path = Path(source)
            self.name = str(path)
            if path.is_dir():
                self.folder = path
                found = [path / n for n in DATA_NAMES if (path / n).is_file()]
                if not found:
                    raise LogError(f"{path}: not a log folder (no {' or '.join(DATA_NAMES)})")
                self.data_path = found[0]
                specs = [path / n for n in SPEC_NAMES if (path / n).is_file()]
                self.spec_path = specs[0] if specs else None
            elif path.is_file():
                self.data_path = path
                for n in SPEC_NAMES:
                    if (path.parent / n).is_file():
                        self.spec_path = path.parent / n
                        break
            else:
                raise LogError(f"{path}: no such file or folder")
        self.log_spec: LogSpec | None = None
        if isinstance(spec, LogSpec):
            self.log_spec = spec
        elif spec is not None:
            self.log_spec = LogSpec.load(spec)
        elif self.spec_path is not None:
            try:
                self.log_spec = LogSpec.load(self.spec_path)
            except (LogError, OSError) as e:
                raise LogError(f"{self.spec_path}: unreadable spec: {e}") from None
        self.package_fingerprints = WIRE_FINGERPRINTS if fingerprints is None else fingerprints
        #: ids this package decodes in this log
        self.decodable: frozenset[int]
        #: message names of the log's spec whose layout differs from this package's
        self.differ: list[str] = []
        #: message names of the log's spec this package does not have
        self.missing: list[str] = []
        self._compare()

    # -- the log's spec against this package --

    def _compare(self) -> None:
        mine = self.package_fingerprints
        ls = self.log_spec
        if ls is None:
            self.decodable = frozenset(i for i in _BY_ID if i in mine or not mine)
            return
        ok = set()
        for ident, fp in sorted(ls.fingerprints.items()):
            theirs = mine.get(ident)
            if ident not in _BY_ID or theirs is None:
                self.missing.append(ls.names[ident])
            elif theirs != fp:
                self.differ.append(ls.names[ident])
            else:
                ok.add(ident)
        # a message that may hold one laid out differently inline is not decoded either
        # (a message this package lacks inline fails to decode: that packet comes out raw)
        through: list[str] = []
        bad = {i for i in ls.fingerprints if i not in ok and ls.names[i] in self.differ}
        while bad:
            more = {i for i in ok if i in ls.inline and _holds(ls.inline[i], bad)}
            ok -= more
            through += [ls.names[i] for i in sorted(more)]
            bad = more
        self.differ += through
        self.decodable = frozenset(ok)
        if self.differ or self.missing:
            parts = []
            if self.differ:
                direct = self.differ[: len(self.differ) - len(through)]
                text = f"laid out differently: {', '.join(direct)}"
                if through:
                    text += f" (and, holding those inline: {', '.join(through)})"
                parts.append(text)
            if self.missing:
                parts.append(f"not in this package: {', '.join(self.missing)}")
            text = (
                f"{self.name}: the log's spec (IMC {ls.version}, MD5 {ls.md5}) and this "
                f"package (IMC {SPEC_VERSION}, MD5 {SPEC_MD5}) differ; these messages come "
                f"out raw: {'; '.join(parts)}"
            )
            self._spec_problems.append(text)
            warnings.warn(text, LogWarning, stacklevel=3)

    @property
    def problems(self) -> list[str]:
        """What was read around: the spec comparison's warning, and those of the last
        read (a cut gzip stream, ...)."""
        return self._spec_problems + self._read_problems

    @property
    def compatible(self) -> bool:
        """Whether every message of the log's spec decodes with this package."""
        return not self.differ and not self.missing

    def name_of(self, mgid: int) -> str:
        """The message's abbrev (the log's spec first), or its id as text."""
        if self.log_spec is not None and mgid in self.log_spec.names:
            return self.log_spec.names[mgid]
        cls = _BY_ID.get(mgid)
        return cls.ABBREV if cls is not None else str(mgid)

    def id_of(self, message: str | int | type[Message]) -> int:
        if isinstance(message, int):
            return message
        if isinstance(message, type):
            return int(message.ID)
        if self.log_spec is not None:
            for i, a in self.log_spec.names.items():
                if a == message:
                    return i
        cls = _BY_ABBREV.get(message)
        if cls is None:
            if message.isdigit():
                return int(message)
            raise LogError(f"no message {message!r} in the log's spec or this package")
        return int(cls.ID)

    # -- blocks --

    def _raw_chunks(self) -> Iterator[bytes]:
        if self._bytes is not None:
            yield self._bytes
            return
        assert self.data_path is not None
        yield from _chunks(self.data_path, self._read_problems)

    def load(self) -> Self:
        """Reads the log once and keeps its packets in memory: later reads do not
        read or decompress the file again."""
        if self._kept is None:
            blocks = list(self._blocks())
            self._kept = (blocks, self.stats, list(self._read_problems))
        return self

    _kept: tuple[list[_Block], LogStats, list[str]] | None = None

    def _blocks(self) -> Iterator[_Block]:
        """Blocks of found packets; resets and fills ``stats``."""
        if self._kept is not None:
            blocks, st, problems = self._kept
            self.stats = LogStats(
                st.packets,
                Counter(st.counts),
                Counter(),
                list(st.skipped),
                st.first_time,
                st.last_time,
                st.min_time,
                st.max_time,
            )
            self._read_problems[:] = problems
            yield from blocks
            return
        self.stats = LogStats()
        self._read_problems.clear()
        scanner = _Scanner(self._use_numpy, self._verify_crc)
        pending: list[bytes] = []
        size = 0
        chunks = self._raw_chunks()
        done = False
        while not done:
            try:
                chunk = next(chunks)
            except StopIteration:
                done = True
                chunk = b""
            except LogError:
                # what came before the damage is still given, then the error
                yield self._count(scanner, scanner.feed(b"".join(pending), True))
                self.stats.skipped = scanner.skipped
                raise
            if chunk:
                pending.append(chunk)
                size += len(chunk)
            if size >= BLOCK_SIZE or done:
                data = pending[0] if len(pending) == 1 else b"".join(pending)
                pending, size = [], 0
                yield self._count(scanner, scanner.feed(data, done))
        self.stats.skipped = scanner.skipped
        for text in self._read_problems:
            warnings.warn(text, LogWarning, stacklevel=4)

    def _count(self, scanner: _Scanner, block: _Block) -> _Block:
        st = self.stats
        st.skipped = scanner.skipped
        n = len(block.offsets)
        if not n:
            return block
        st.packets += n
        h = _headers(block)
        if _np is not None and not isinstance(h["mgid"], list):
            per_id = _np.bincount(h["mgid"], minlength=1)
            ids = _np.flatnonzero(per_id)
            st.counts.update({int(i): int(per_id[i]) for i in ids})
            t = h["timestamp"]
            tmin, tmax = float(t.min()), float(t.max())
            first, last = float(t[0]), float(t[-1])
        else:
            st.counts.update(h["mgid"])
            t = h["timestamp"]
            tmin, tmax, first, last = min(t), max(t), t[0], t[-1]
        if st.first_time is None:
            st.first_time = first
        st.last_time = last
        st.min_time = tmin if st.min_time is None else min(st.min_time, tmin)
        st.max_time = tmax if st.max_time is None else max(st.max_time, tmax)
        return block

    def _selected(self, block: _Block, h: dict[str, Any], f: _Filter) -> Any:
        """Indices of the block's packets that pass the filter."""
        n = len(block.offsets)
        if _np is not None and not isinstance(h["mgid"], list):
            keep = _np.ones(n, bool)
            for key, wanted in (("mgid", f.ids), ("src", f.src), ("src_ent", f.src_ent)):
                if wanted is None:
                    continue
                if len(wanted) == 1:
                    keep &= h[key] == next(iter(wanted))
                else:
                    keep &= _np.isin(h[key], list(wanted))
            if f.start is not None:
                keep &= h["timestamp"] >= f.start
            if f.end is not None:
                keep &= h["timestamp"] < f.end
            return _np.flatnonzero(keep)
        return [
            i
            for i in range(n)
            if (f.ids is None or h["mgid"][i] in f.ids)
            and (f.src is None or h["src"][i] in f.src)
            and (f.src_ent is None or h["src_ent"][i] in f.src_ent)
            and (f.start is None or h["timestamp"][i] >= f.start)
            and (f.end is None or h["timestamp"][i] < f.end)
        ]

    def _filter(
        self,
        message: Any,
        src: int | Iterable[int] | None,
        src_ent: int | Iterable[int] | None,
        start: float | None,
        end: float | None,
    ) -> _Filter:
        ids = None
        if message is not None:
            items = [message] if isinstance(message, (str, int, type)) else list(message)
            ids = frozenset(self.id_of(m) for m in items)
        return _Filter(ids, _set(src), _set(src_ent), start, end)

    # -- the public readers --

    def packets(
        self,
        message: Any = None,
        *,
        src: int | Iterable[int] | None = None,
        src_ent: int | Iterable[int] | None = None,
        start: float | None = None,
        end: float | None = None,
    ) -> Iterator[Packet]:
        """The packets that pass the filters, raw, in log order."""
        f = self._filter(message, src, src_ent, start, end)
        for block in self._blocks():
            h = _headers(block)
            sel = self._selected(block, h, f)
            buf, base = block.buf, block.base
            offs, lens = block.offsets, block.lengths
            mg, ts, sr, se, ds, de = (
                h["mgid"],
                h["timestamp"],
                h["src"],
                h["src_ent"],
                h["dst"],
                h["dst_ent"],
            )
            if _np is not None and not isinstance(mg, list):
                sel = sel.tolist()
                offs, lens = offs.tolist(), lens.tolist()
                mg, ts, sr, se, ds, de = (
                    mg.tolist(),
                    ts.tolist(),
                    sr.tolist(),
                    se.tolist(),
                    ds.tolist(),
                    de.tolist(),
                )
            where = block.positions
            for i in sel:
                o = offs[i]
                yield Packet(
                    base + o if where is None else where[i],
                    mg[i],
                    ts[i],
                    sr[i],
                    se[i],
                    ds[i],
                    de[i],
                    buf[o : o + lens[i]],
                )

    def messages(
        self,
        message: Any = None,
        *,
        src: int | Iterable[int] | None = None,
        src_ent: int | Iterable[int] | None = None,
        start: float | None = None,
        end: float | None = None,
    ) -> Iterator[Message | Packet]:
        """The messages that pass the filters, decoded; a packet this package does
        not decode (unknown id, a layout that differs from the log's spec, or a
        payload that does not decode) is given as a raw ``Packet`` and counted in
        ``stats.raw``."""
        ok = self.decodable
        for p in self.packets(message, src=src, src_ent=src_ent, start=start, end=end):
            if p.mgid in ok:
                try:
                    yield decode(p.data)
                    continue
                except IMCError:
                    pass
            self.stats.raw[p.mgid] += 1
            yield p

    def table(
        self,
        message: str | int | type[Message],
        fields: Sequence[str] | None = None,
        *,
        src: int | Iterable[int] | None = None,
        src_ent: int | Iterable[int] | None = None,
        start: float | None = None,
        end: float | None = None,
        header: bool = True,
    ) -> Table:
        """The packets of one message as columns (see ``read_table``)."""
        return _table(self, message, fields, src, src_ent, start, end, header)

    def __iter__(self) -> Iterator[Message | Packet]:
        return self.messages()

    def __enter__(self) -> Self:
        return self

    def __exit__(self, *exc: object) -> None:
        return None

    def close(self) -> None:
        return None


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


_HEADER_DTYPES: dict[bool, Any] = {}


def _header_dtype(big: bool) -> Any:
    assert _np is not None
    if big not in _HEADER_DTYPES:
        e = ">" if big else "<"
        _HEADER_DTYPES[big] = _np.dtype(
            {
                "names": ["sync", "mgid", "size", "timestamp", "src", "src_ent", "dst", "dst_ent"],
                "formats": [e + "u2", e + "u2", e + "u2", e + "f8", e + "u2", "u1", e + "u2", "u1"],
                "offsets": [0, 2, 4, 6, 14, 16, 17, 19],
                "itemsize": 20,
            }
        )
    return _HEADER_DTYPES[big]


HEADER_COLUMNS = ("timestamp", "src", "src_ent", "dst", "dst_ent")
_HEADER_TYPES = {"timestamp": "f8", "src": "u2", "src_ent": "u1", "dst": "u2", "dst_ent": "u1"}
#: the header columns' numpy types and offsets in the packet
_HEADER_LAYOUT = (
    ("timestamp", "f8", 6),
    ("src", "u2", 14),
    ("src_ent", "u1", 16),
    ("dst", "u2", 17),
    ("dst_ent", "u1", 19),
)


def _headers(block: _Block) -> dict[str, Any]:
    """Header columns of a block's packets (numpy arrays, or lists without numpy)."""
    if block.cache is not None and "mgid" in block.cache:
        return block.cache
    found = _headers_of(block)
    if block.cache is not None:
        block.cache.update(found)
    return found


def _headers_of(block: _Block) -> dict[str, Any]:
    offs = block.offsets
    if _np is None or isinstance(offs, list):
        cols: dict[str, list[Any]] = {k: [] for k in ("mgid", *HEADER_COLUMNS)}
        for o in offs:
            big = block.buf[o] == _SYNC_HI
            _, mgid, _, ts, src, se, dst, de = _HEADER[big].unpack_from(block.buf, o)
            for k, v in zip(("mgid", *HEADER_COLUMNS), (mgid, ts, src, se, dst, de), strict=True):
                cols[k].append(v)
        return cols
    return _gather_headers(block.buf, offs)


def _gather_headers(buf: bytes, offs: Any) -> dict[str, Any]:
    np = _np
    assert np is not None
    b = np.frombuffer(buf, np.uint8)
    n = len(offs)
    if n == 0:
        rec = np.zeros(0, _header_dtype(False))
    elif n > 1 and bool(np.all(np.diff(offs) == offs[1] - offs[0])) and offs[1] > offs[0]:
        # evenly spaced: a strided view over the packets, no copy
        rec = np.ndarray(
            (n,),
            _header_dtype(False),
            buffer=buf,
            offset=int(offs[0]),
            strides=(int(offs[1] - offs[0]),),
        )
    else:
        rec = _rows(b, offs, HEADER_SIZE).view(_header_dtype(False)).reshape(n)
    big = np.flatnonzero(b[offs] == _SYNC_HI) if n else np.zeros(0, np.int64)
    out = {k: rec[k] for k in ("mgid", *HEADER_COLUMNS)}
    if len(big):
        out = {k: v.copy() for k, v in out.items()}
        swapped = _rows(b, offs[big], HEADER_SIZE).view(_header_dtype(True))
        for k in out:
            out[k][big] = swapped[k].reshape(len(big))
    return out


# -- tables ------------------------------------------------------------------------------------

_NUMPY_TYPES = {
    "int8_t": "i1",
    "uint8_t": "u1",
    "int16_t": "i2",
    "uint16_t": "u2",
    "int32_t": "i4",
    "uint32_t": "u4",
    "int64_t": "i8",
    "fp32_t": "f4",
    "fp64_t": "f8",
}
_SIZES = {"i1": 1, "u1": 1, "i2": 2, "u2": 2, "i4": 4, "u4": 4, "i8": 8, "f4": 4, "f8": 8}


class Table:
    """The packets of one message as columns: ``table["x"]`` is a numpy array, one
    value per packet; the header columns (timestamp, src, src_ent, dst, dst_ent) come
    first. Enumerated and bitfield fields are integers; ``enums[field]`` maps their
    values to names (from the log's spec, when it has one)."""

    def __init__(
        self, message: str, columns: dict[str, Any], enums: dict[str, dict[int, str]]
    ) -> None:
        self.message = message
        self.columns = columns
        self.enums = enums

    @property
    def names(self) -> list[str]:
        return list(self.columns)

    def __len__(self) -> int:
        for v in self.columns.values():
            return len(v)
        return 0

    def __getitem__(self, name: str) -> Any:
        return self.columns[name]

    def __contains__(self, name: object) -> bool:
        return name in self.columns

    def __repr__(self) -> str:
        return f"Table({self.message!r}, {len(self)} rows, columns {self.names})"

    def names_of(self, field_: str) -> list[str | None]:
        """The enumeration names of a column's values (None where a value has none)."""
        names = self.enums.get(field_, {})
        return [names.get(int(v)) for v in self.columns[field_]]

    def to_arrow(self) -> Any:
        """A pyarrow Table (enumerated columns stay integers; their names are in the
        schema's metadata as JSON)."""
        pa = _optional("pyarrow")
        if pa is None:
            raise ImportError(
                "Table.to_arrow needs pyarrow: pip install pyarrow (or imcgen[parquet])"
            )
        arrays = {}
        for k, v in self.columns.items():
            if getattr(v, "dtype", None) is not None and v.dtype.kind in "iuf":
                arrays[k] = pa.array(_native(v))
            else:
                arrays[k] = pa.array([_plain(x) for x in v])
        meta = {"imc.message": self.message}
        if self.enums:
            meta["imc.enums"] = json.dumps(
                {f: {str(i): n for i, n in vals.items()} for f, vals in self.enums.items()}
            )
        return pa.table(arrays, metadata=meta)

    def to_pandas(self) -> Any:
        pd = _optional("pandas")
        if pd is None:
            raise ImportError("Table.to_pandas needs pandas: pip install pandas")
        return pd.DataFrame(
            {
                k: (_native(v) if getattr(v, "dtype", None) is not None else v)
                for k, v in self.columns.items()
            }
        )


def _native(a: Any) -> Any:
    """An array in the machine's byte order (arrow and pandas want it)."""
    if a.dtype.byteorder not in ("=", "|") and a.dtype.byteorder != (
        "<" if sys.byteorder == "little" else ">"
    ):
        return a.astype(a.dtype.newbyteorder("="))
    return a


def _plain(v: Any) -> Any:
    """A table cell as arrow takes it: inline messages as their JSON text; a text that
    is not UTF-8 as its bytes read as Latin-1 (one character per byte, as the
    canonical JSON writes texts), so that no byte is lost."""
    if isinstance(v, str):
        try:
            v.encode("utf-8")
        except UnicodeEncodeError:
            return v.encode("utf-8", "surrogateescape").decode("latin-1")
        return v
    if isinstance(v, Message):
        return json.dumps({"abbrev": v.ABBREV, "fields": v.to_json()["fields"]})
    if isinstance(v, list):
        return json.dumps(
            [
                None if x is None else {"abbrev": x.ABBREV, "fields": x.to_json()["fields"]}
                for x in v
            ]
        )
    return v


def _table(
    log: LogReader,
    message: str | int | type[Message],
    fields: Sequence[str] | None,
    src: Any,
    src_ent: Any,
    start: float | None,
    end: float | None,
    header: bool,
) -> Table:
    if _np is None:
        raise ImportError("read_table needs numpy: pip install numpy")
    np = _np
    ident = log.id_of(message)
    abbrev = log.name_of(ident)
    cls = _BY_ID.get(ident)
    if cls is None or ident not in log.decodable:
        raise LogError(
            f"{abbrev}: this package does not decode it in this log "
            f"({'not in the package' if cls is None else 'its layout differs from the log spec'})"
        )
    infos = list(cls._FIELDS)
    keys = [fi.key for fi in infos]
    if fields is None:
        wanted = keys
    else:
        wanted = list(fields)
        unknown = [f for f in wanted if f not in keys and f not in HEADER_COLUMNS]
        if unknown:
            raise LogError(f"{abbrev} has no field {unknown[0]!r} (fields: {', '.join(keys)})")
        wanted = [f for f in wanted if f not in HEADER_COLUMNS]
    hdr = list(HEADER_COLUMNS) if header else []
    enums = {}
    if log.log_spec is not None:
        enums = {k: v for k, v in log.log_spec.enums.get(abbrev, {}).items() if k in wanted}
    f = log._filter(ident, src, src_ent, start, end)
    fixed = cls.FIXED_SIZE
    pieces: dict[str, list[Any]] = {k: [] for k in (*hdr, *wanted)}
    if fixed is not None:
        layout = [(k, t, o) for k, t, o in _HEADER_LAYOUT if k in hdr]
        pos = HEADER_SIZE
        for fi in infos:
            t = _NUMPY_TYPES[fi.wire]
            layout.append((fi.key, t, pos))
            pos += _SIZES[t]
        native = _native_rows(log, ident, f, layout, HEADER_SIZE + fixed, [*hdr, *wanted])
        if native is not None:
            return Table(abbrev, native, enums)
        for found in log._blocks():
            block = found
            if isinstance(found.offsets, list):  # read by the framer alone
                block = found._replace(
                    offsets=np.asarray(found.offsets, np.int64),
                    lengths=np.asarray(found.lengths, np.int64),
                    cache={},
                )
            h = _headers(block)
            sel = log._selected(block, h, f)
            if not len(sel):
                continue
            every = len(sel) == len(block.offsets)
            offs = block.offsets if every else block.offsets[sel]
            lens = block.lengths if every else block.lengths[sel]
            good = lens >= HEADER_SIZE + fixed + FOOTER_SIZE
            if not good.all():
                log.stats.raw[ident] += int((~good).sum())
                sel, offs = sel[good], offs[good]
            if not len(offs):
                continue
            cols = _fixed_columns(block.buf, offs, layout, HEADER_SIZE + fixed, [*hdr, *wanted])
            for k, piece in pieces.items():
                col = cols[k]
                if piece:
                    # more than one block: copies, not views that keep whole blocks alive
                    if len(piece) == 1:
                        piece[0] = _native(piece[0]).copy()
                    col = _native(col).copy()
                piece.append(col)
    else:
        for p in log.packets(ident, src=src, src_ent=src_ent, start=start, end=end):
            try:
                msg = decode(p.data)
            except IMCError:
                log.stats.raw[ident] += 1
                continue
            for k in hdr:
                pieces[k].append(getattr(p, k))
            for fi in infos:
                if fi.key in pieces:
                    pieces[fi.key].append(getattr(msg, fi.attr))
        numeric: dict[str, str | None] = {fi.key: _NUMPY_TYPES.get(fi.wire) for fi in infos}
        numeric.update(_HEADER_TYPES)
        columns: dict[str, Any] = {}
        for k, v in pieces.items():
            kind = numeric.get(k)
            if kind:
                columns[k] = np.array(v, dtype=kind)
            else:
                arr = np.empty(len(v), dtype=object)
                arr[:] = v
                columns[k] = arr
        return Table(abbrev, columns, enums)
    types = dict(_HEADER_TYPES)
    for fi in infos:
        types[fi.key] = _NUMPY_TYPES[fi.wire]
    columns = {}
    for k, v in pieces.items():
        if len(v) == 1:
            columns[k] = v[0]
        elif v:
            columns[k] = np.concatenate([_native(x) for x in v])
        else:
            columns[k] = np.zeros(0, types[k])
    return Table(abbrev, columns, enums)


def _native_records() -> Any:
    """The compiled module's row gatherer (``imc._native._lsf_records``) when this
    package runs compiled, else None."""
    from . import IMPLEMENTATION

    if IMPLEMENTATION != "native":
        return None
    native = sys.modules.get(f"{__package__}._native")
    return getattr(native, "_lsf_records", None)


def _native_rows(
    log: LogReader,
    ident: int,
    f: _Filter,
    layout: list[tuple[str, str, int]],
    itemsize: int,
    wanted: list[str],
) -> dict[str, Any] | None:
    """The columns of a fixed-size message read in Rust (the compiled module): the log
    framed, filtered and each row's bytes gathered there, no Python object per
    message; the columns are views through one structured dtype (of the log's bytes
    themselves when the rows lie there evenly spaced and little-endian, as in the pure
    path, else of the rows copied once); plain, gzip and bzip2 logs alike. None when
    it does not apply (the pure implementation, a log kept in memory, numpy turned off)
    or when the read was not clean (a cut or corrupt stream, whose problems and error
    the pure path reports in its own words): the caller then reads the log itself."""
    np = _np
    records = _native_records()
    if np is None or records is None or log._kept is not None or log._use_numpy is False:
        return None
    source: Any = log._bytes if log._bytes is not None else str(log.data_path)
    # every multi-byte field of the row, header ones included, is swapped in a
    # big-endian packet
    swaps = [(o, _SIZES[t]) for _, t, o in layout if _SIZES[t] > 1]
    got = records(
        source,
        ident,
        itemsize,
        swaps,
        None if f.src is None else sorted(f.src),
        None if f.src_ent is None else sorted(f.src_ent),
        f.start,
        f.end,
        log._verify_crc,
    )
    rows_buf, rows, first, step, short, packets, counts, skipped, times, problems, error = got
    if problems or error is not None:
        return None
    st = LogStats(packets, Counter(counts), Counter(), [Skipped(*s) for s in skipped])
    if times is not None:
        st.first_time, st.last_time, st.min_time, st.max_time = times
    if short:
        st.raw[ident] += short
    log.stats = st
    log._read_problems.clear()
    want = [x for x in layout if x[0] in wanted]
    dtype = np.dtype(
        {
            "names": [k for k, _, _ in want],
            "formats": ["<" + t if _SIZES[t] > 1 else t for _, t, _ in want],
            "offsets": [o for _, _, o in want],
            "itemsize": itemsize,
        }
    )
    if rows_buf is not None:
        rec = np.frombuffer(rows_buf, dtype, count=rows)
    elif rows:
        # evenly spaced little-endian rows: a strided view of the log's bytes, no copy
        rec = np.ndarray((rows,), dtype, buffer=source, offset=first, strides=(step,))
    else:
        rec = np.zeros(0, dtype)
    return {k: rec[k] for k in wanted}


def _fixed_columns(
    buf: bytes, offs: Any, layout: list[tuple[str, str, int]], itemsize: int, wanted: list[str]
) -> dict[str, Any]:
    """Columns of fixed-size packets at ``offs``: a structured dtype over their bytes
    (a strided view when the packets are evenly spaced, else their bytes gathered),
    one per byte order."""
    np = _np
    assert np is not None
    b = np.frombuffer(buf, np.uint8)
    n = len(offs)
    want = [x for x in layout if x[0] in wanted]

    def dtype(e: str) -> Any:
        return np.dtype(
            {
                "names": [k for k, _, _ in want],
                "formats": [e + t if _SIZES[t] > 1 else t for _, t, _ in want],
                "offsets": [o for _, _, o in want],
                "itemsize": itemsize,
            }
        )

    big = b[offs] == _SYNC_HI
    out: dict[str, Any] = {}
    if not big.any() or big.all():
        e = ">" if big.any() else "<"
        step = int(offs[1] - offs[0]) if n > 1 else 0
        if n > 1 and step >= itemsize and bool(np.all(np.diff(offs) == step)):
            rec = np.ndarray((n,), dtype(e), buffer=buf, offset=int(offs[0]), strides=(step,))
        else:
            rec = _rows(b, offs, itemsize).view(dtype(e)).reshape(n)
        for k, _, _ in want:
            out[k] = rec[k]
        return out
    raw = _rows(b, offs, itemsize)
    little = raw[~big].view(dtype("<")).reshape(-1)
    swapped = raw[big].view(dtype(">")).reshape(-1)
    for k, t, _ in want:
        col = np.empty(n, np.dtype(t))
        col[~big] = little[k]
        col[big] = swapped[k]
        out[k] = col
    return out


def read_table(
    log: str | os.PathLike[str] | bytes | LogReader,
    message: str | int | type[Message],
    fields: Sequence[str] | None = None,
    **filters: Any,
) -> Table:
    """The packets of one message in a log as columns (numpy arrays): the header
    columns (timestamp, src, src_ent, dst, dst_ent) and the message's fields (all,
    or ``fields``); filters as ``LogReader.packets``. Fixed-size messages are read
    vectorised from the packets' bytes; others are decoded one by one."""
    reader = log if isinstance(log, LogReader) else LogReader(log)
    return reader.table(message, fields, **filters)


def open(source: str | os.PathLike[str] | bytes, **kwargs: Any) -> LogReader:
    """A log folder or data file (``Data.lsf``, ``.lsf.gz``, ``.lsf.bz2``), or the bytes
    of an uncompressed log."""
    return LogReader(source, **kwargs)


# -- writing -----------------------------------------------------------------------------------


class LogWriter:
    """Writes an LSF data file: messages (encoded), packets or packet bytes, back to
    back. ``compress``: "gzip", "bz2" or None; by default from the name's suffix.
    ``folder=True`` treats the path as a log folder: ``Data.lsf.gz`` inside it, and
    ``spec`` (the XML bytes of the spec) as its ``IMC.xml.gz``. A gzip file gets a new
    member every ``member_size`` bytes of data, as DUNE's do."""

    def __init__(
        self,
        path: str | os.PathLike[str] | BinaryIO,
        *,
        compress: str | None = "auto",
        byte_order: str = "little",
        folder: bool = False,
        spec: bytes | None = None,
        member_size: int = 128 << 10,
    ) -> None:
        self._own = False
        self.byte_order = byte_order
        self.packets = 0
        self._member_size = member_size
        self._member = 0
        if isinstance(path, (str, os.PathLike)):
            p = Path(path)
            if folder:
                p.mkdir(parents=True, exist_ok=True)
                if spec is not None:
                    (p / "IMC.xml.gz").write_bytes(gzip.compress(spec, mtime=0))
                p = p / ("Data.lsf.gz" if compress in ("auto", "gzip") else "Data.lsf")
                compress = "gzip" if compress in ("auto", "gzip") else compress
            if compress == "auto":
                compress = "gzip" if p.suffix == ".gz" else "bz2" if p.suffix == ".bz2" else None
            self.path: Path | None = p
            self._raw: BinaryIO = builtins.open(p, "wb")  # noqa: SIM115 - closed by close()
            self._own = True
        else:
            self.path = None
            self._raw = path
            if compress == "auto":
                compress = None
        self.compress = compress
        self._out: Any
        if compress == "gzip":
            self._out = gzip.GzipFile(fileobj=self._raw, mode="wb", mtime=0)
        elif compress == "bz2":
            self._out = bz2.BZ2File(self._raw, "wb")
        elif compress is None:
            self._out = self._raw
        else:
            raise ValueError(f"compress must be 'gzip', 'bz2' or None, not {compress!r}")

    def write(self, item: Message | Packet | bytes | Frame) -> None:
        if isinstance(item, (Packet, Frame)):
            data = item.data
        elif isinstance(item, (bytes, bytearray, memoryview)):
            data = bytes(item)
        else:
            data = encode(item, byte_order=self.byte_order)
        self._out.write(data)
        self.packets += 1
        if self.compress == "gzip":
            self._member += len(data)
            if self._member >= self._member_size:
                self._new_member()

    def _new_member(self) -> None:
        self._out.close()
        self._out = gzip.GzipFile(fileobj=self._raw, mode="wb", mtime=0)
        self._member = 0

    def write_all(self, items: Iterable[Message | Packet | bytes | Frame]) -> int:
        n = 0
        for item in items:
            self.write(item)
            n += 1
        return n

    def close(self) -> None:
        if self._out is not self._raw:
            self._out.close()
        if self._own:
            self._raw.close()
        else:
            self._raw.flush()

    def __enter__(self) -> Self:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()
