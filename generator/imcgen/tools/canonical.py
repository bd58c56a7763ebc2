"""The canonical JSON text of a packet made straight from its bytes, for the exports
that write millions of them (`imcgen log mcap`).

For each message whose payload has a fixed size and holds only numbers (integers,
enumerations, bitfields, fp32 and fp64: most of what a vehicle logs), the layout layer
gives one struct format for the header and the payload together and one text template
with the keys in the canonical order (ARCHITECTURE.md): abbrev, timestamp, src, src_ent,
dst, dst_ent, then the fields in spec order. A packet is then one ``unpack_from`` and
one ``%``: integers in decimal (``%d``), floats as Python's repr (``%r``: the shortest
text that reads back to the double the field's width gives, as the package's
``json.dumps`` writes it; -0.0 stays -0.0).

``text`` gives None, so that the caller takes the general path (the package's
decoder and its canonical JSON), for everything else: a message with a variable
field (text, bytes, inline messages), a payload longer than the layout's (leftover
bytes become ``extra``), and a float that is not finite (``"NaN"``, ``"Infinity"``).
"""

from __future__ import annotations

import json
import math
import struct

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
        self.template = head + '"fields":{' + ",".join(parts) + "}}"


def _plannable(m: MessageLayout) -> bool:
    return m.fixed_size is not None and all(
        f.shape in _NUMBER_SHAPES and f.wire.name in STRUCT_CHARS for f in m.fields
    )


class Texts:
    """Canonical JSON texts of the packets of one spec's messages, by id (`text`)."""

    def __init__(self, lay: Layout, ids: frozenset[int] | set[int] | None = None) -> None:
        """`ids`: the ids the fast path may serve (default: every message the layout
        can); the others always take the general path."""
        self._plans: dict[int, _Plan] = {}
        for m in lay.by_id:
            if _plannable(m) and (ids is None or m.id in ids):
                self._plans[m.id] = _Plan(m)

    def covers(self, mgid: int) -> bool:
        return mgid in self._plans

    def text(self, mgid: int, size: int, data: bytes) -> str | None:
        """The canonical JSON of a whole packet ``data`` (header, payload and footer,
        its CRC checked by the caller) of id ``mgid`` whose header gives the payload
        ``size``; None when the general path must make it."""
        plan = self._plans.get(mgid)
        if plan is None or size != plan.size:
            return None
        values = plan.structs[data[0] != _SYNC_LITTLE].unpack_from(data)
        if not math.isfinite(sum(values)):
            # NaN or an infinity somewhere (the timestamp too): the general path spells
            # them; a sum of finite values is finite unless it overflows (then the
            # general path is merely slower)
            return None
        return plan.template % values
