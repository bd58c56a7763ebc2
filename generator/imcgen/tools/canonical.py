"""The canonical JSON text of a packet made straight from its bytes, for the exports
that write millions of them (`imcgen log mcap`).

For each message whose payload has a fixed size and holds only numbers (integers,
enumerations, bitfields, fp32 and fp64: most of what a vehicle logs), the layout layer
gives one struct format for the header and the payload together and one text template
with the keys in the canonical order (ARCHITECTURE.md): abbrev, timestamp, src, src_ent,
dst, dst_ent, then the fields in spec order. A packet is then one ``unpack_from`` and
one ``%`` on a bytes template: integers in decimal (``%d``), floats as Python's repr (``%r``: the shortest
text that reads back to the double the field's width gives, as the package's
``json.dumps`` writes it; -0.0 stays -0.0).

A message of numbers with text or bytes fields (EntityState, LogBookEntry, ...) is
read run by run: a struct a run of numbers, each text its length and bytes (a JSON
string of the bytes as Latin-1, escaped by ``json.dumps`` as the package's text is;
bytes as lowercase hex).

``text`` gives None, so that the caller takes the general path (the package's
decoder and its canonical JSON), for everything else: a message with an inline
message or a list of them, a payload longer than the layout's (leftover bytes become
``extra``) or shorter, and a float that is not finite (``"NaN"``, ``"Infinity"``).
"""

from __future__ import annotations

import json
import math
import struct
from typing import Any

from imcgen.codegen.backends.python import STRUCT_CHARS
from imcgen.codegen.layout import Layout, MessageLayout

#: the synchronisation number's first byte of a little-endian packet
_SYNC_LITTLE = 0x54
#: an LSF/IMC header: sync, id, size, timestamp, src, src_ent, dst, dst_ent
_HEADER = "HHHdHBHB"
_NUMBER_SHAPES = frozenset(("int", "float", "enum", "bitfield"))


def _key(text: str) -> str:
    """A JSON string in a %-template."""
    return json.dumps(text).replace("%", "%%")


class _Plan:
    """One message's formats (little-, big-endian) and template."""

    __slots__ = ("size", "structs", "template")

    def __init__(self, m: MessageLayout) -> None:
        chars = "".join(STRUCT_CHARS[f.wire.name] for f in m.fields)
        # the sync, id and size are not written: three pad words
        self.structs = (
            struct.Struct("<6x" + _HEADER[3:] + chars),
            struct.Struct(">6x" + _HEADER[3:] + chars),
        )
        self.size = m.fixed_size
        head = (
            '{"abbrev":'
            + _key(m.abbrev)
            + ',"timestamp":%r,"src":%d,"src_ent":%d,"dst":%d,"dst_ent":%d,'
        )
        parts = [_key(f.abbrev) + (":%r" if f.wire.is_float else ":%d") for f in m.fields]
        # bytes: %r of a float is its ascii(), the repr; no text to encode after
        self.template = (head + '"fields":{' + ",".join(parts) + "}}").encode()


def _plannable(m: MessageLayout) -> bool:
    return m.fixed_size is not None and all(
        f.shape in _NUMBER_SHAPES and f.wire.name in STRUCT_CHARS for f in m.fields
    )


_HEAD = (struct.Struct("<6x" + _HEADER[3:]), struct.Struct(">6x" + _HEADER[3:]))
_U16 = (struct.Struct("<H"), struct.Struct(">H"))
_TEXTS = frozenset(("plaintext", "rawdata"))


def _plannable_text(m: MessageLayout) -> bool:
    """Numbers and at least one text or bytes field, no inline message."""
    shapes = {f.shape for f in m.fields}
    return bool(shapes & _TEXTS) and all(
        f.shape in _TEXTS or (f.shape in _NUMBER_SHAPES and f.wire.name in STRUCT_CHARS)
        for f in m.fields
    )


class _TextPlan:
    """A message of numbers with text (plaintext: a JSON string of the bytes read as
    Latin-1, escaped as the package's json.dumps escapes it) or bytes (rawdata: a
    lowercase hex string) fields: runs of numbers read with one struct each, each
    text field its u16 length and bytes."""

    __slots__ = ("steps", "template")

    def __init__(self, m: MessageLayout) -> None:
        #: (None, "plaintext" | "rawdata") or (the run's structs, "")
        self.steps: list[tuple[tuple[struct.Struct, struct.Struct] | None, str]] = []
        run = ""
        for f in m.fields:
            if f.shape in _TEXTS:
                if run:
                    self.steps.append(((struct.Struct("<" + run), struct.Struct(">" + run)), ""))
                    run = ""
                self.steps.append((None, f.shape))
            else:
                run += STRUCT_CHARS[f.wire.name]
        if run:
            self.steps.append(((struct.Struct("<" + run), struct.Struct(">" + run)), ""))
        head = (
            '{"abbrev":'
            + _key(m.abbrev)
            + ',"timestamp":%r,"src":%d,"src_ent":%d,"dst":%d,"dst_ent":%d,'
        )
        parts = [
            _key(f.abbrev) + (":%s" if f.shape in _TEXTS else ":%r" if f.wire.is_float else ":%d")
            for f in m.fields
        ]
        self.template = head + '"fields":{' + ",".join(parts) + "}}"

    def text(self, size: int, data: bytes) -> bytes | None:
        o = data[0] != _SYNC_LITTLE
        values: list[Any] = list(_HEAD[o].unpack_from(data))
        total = values[0]
        pos, end = 20, 20 + size
        try:
            for structs, kind in self.steps:
                if structs is not None:
                    st = structs[o]
                    run = st.unpack_from(data, pos)
                    pos += st.size
                    values.extend(run)
                    total += sum(run)
                    continue
                (n,) = _U16[o].unpack_from(data, pos)
                raw = data[pos + 2 : pos + 2 + n]
                pos += 2 + n
                values.append(
                    json.dumps(raw.decode("latin-1")) if kind == "plaintext" else f'"{raw.hex()}"'
                )
        except struct.error:
            return None  # a field past the packet: the package's decoder says why
        if pos != end or not math.isfinite(total):
            return None  # leftover bytes (extra), a length past the payload, NaN, infinity
        return (self.template % tuple(values)).encode()


class Texts:
    """Canonical JSON texts of the packets of one spec's messages, by id (`text`)."""

    def __init__(self, lay: Layout, ids: frozenset[int] | set[int] | None = None) -> None:
        """`ids`: the ids the fast path may serve (default: every message the layout
        can); the others always take the general path."""
        self._plans: dict[int, _Plan] = {}
        self._text_plans: dict[int, _TextPlan] = {}
        for m in lay.by_id:
            if ids is not None and m.id not in ids:
                continue
            if _plannable(m):
                self._plans[m.id] = _Plan(m)
            elif _plannable_text(m):
                self._text_plans[m.id] = _TextPlan(m)

    def covers(self, mgid: int) -> bool:
        return mgid in self._plans or mgid in self._text_plans

    def text(self, mgid: int, size: int, data: bytes) -> bytes | None:
        """The canonical JSON text (UTF-8, all ASCII) of a whole packet ``data`` (header, payload and footer,
        its CRC checked by the caller) of id ``mgid`` whose header gives the payload
        ``size``; None when the general path must make it."""
        plan = self._plans.get(mgid)
        if plan is None:
            other = self._text_plans.get(mgid)
            return None if other is None else other.text(size, data)
        if size != plan.size:
            return None
        values = plan.structs[data[0] != _SYNC_LITTLE].unpack_from(data)
        if not math.isfinite(sum(values)):
            # NaN or an infinity somewhere (the timestamp too): the general path spells
            # them; a sum of finite values is finite unless it overflows (then the
            # general path is merely slower)
            return None
        return plan.template % values
