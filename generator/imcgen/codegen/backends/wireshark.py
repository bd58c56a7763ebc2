"""The wireshark backend: a Lua dissector for Wireshark 4.0 or newer (Lua 5.2), one
file (`imc.lua`) to copy into Wireshark's personal plugins folder.

The file holds the spec as Lua tables (messages by id, each field with its display
filter name, wire type, shape, label, unit, description, value names, bits and
allowed ids) and, after them, the hand-written dissector that reads those tables
(`templates/wireshark/dissector.lua`): header in either byte order, CRC-16/ARC,
every field, inline messages and message-lists nested, expert info for every way a
packet can be wrong, UDP and TCP (reassembled) registration and a heuristic.

This module reads only the layout (imcgen.codegen.layout) and spells it in Lua:
filter names, string literals, value tables.
"""

from __future__ import annotations

import re
from dataclasses import dataclass

from imcgen.codegen import naming
from imcgen.codegen.layout import FieldLayout, Layout, MessageLayout
from imcgen.codegen.render import environment, render_backend
from imcgen.spec.model import Enumeration, Value

NAME = "wireshark"
DESCRIPTION = "a Wireshark Lua dissector (Wireshark 4.0+): one imc.lua for the plugins folder"

#: how long it renders a large spec, relative to the others (see `Backend`)
COST = 0.3

#: units that say what kind of value a field holds rather than measure it: they go
#: into the description, not after the value
KIND_UNITS = frozenset({"Enumerated", "Bitfield", "TupleList", "List"})


def lua_string(text: str) -> str:
    """A Lua 5.2 string literal of `text` (as UTF-8), ASCII only: quotes, backslashes
    and control characters escaped, every other byte above 0x7e as a decimal escape."""
    out = ['"']
    for b in text.encode("utf-8"):
        c = chr(b)
        if c in '"\\':
            out.append("\\" + c)
        elif c == "\n":
            out.append("\\n")
        elif 0x20 <= b <= 0x7E:
            out.append(c)
        else:
            out.append(f"\\{b:03d}")
    out.append('"')
    return "".join(out)


def one_line(text: str) -> str:
    """A description as one line: its whitespace runs made single spaces."""
    return re.sub(r"\s+", " ", text).strip()


def message_filters(lay: Layout) -> dict[str, str]:
    """Each message's display filter name (`imc.estimatedstate`), by abbrev
    (imcgen.codegen.naming: the abbrev lowercased, under the one escape rule)."""
    abbrevs = [m.abbrev for m in lay.by_id]
    return dict(zip(abbrevs, naming.wireshark_messages(abbrevs)))


def field_filter(message_filter: str, f: FieldLayout) -> str:
    """A field's display filter name: `imc.estimatedstate.depth` (the field's abbrev
    as the spec writes it, case kept)."""
    return naming.wireshark_field(message_filter, f.abbrev)


@dataclass(frozen=True)
class LuaBit:
    filter: str
    name: str
    mask: str


@dataclass(frozen=True)
class LuaField:
    abbrev: str
    filter: str
    wire: str
    shape: str
    name: str
    unit: str
    desc: str
    #: a Lua expression of its value names (`E.Boolean`, or a table), or None
    values: str | None
    bits: tuple[LuaBit, ...]
    #: a Lua table of the ids it may hold (inline and list shapes); None: any message
    allowed: str | None


@dataclass(frozen=True)
class LuaMessage:
    id: int
    abbrev: str
    name: str
    filter: str
    deprecated: bool
    desc: str
    fields: tuple[LuaField, ...]


@dataclass(frozen=True)
class LuaValues:
    """A global enumeration or bitfield: its Lua name and table."""

    ref: str
    kind: str
    table: str


def values_table(e: Enumeration) -> str:
    """`{ [0] = "Idle", [1] = "Active" }`: value names by value."""
    if not e.values:
        return "{}"
    items = ", ".join(f"[{v.id}] = {lua_string(v.name)}" for v in e.values)
    return "{ " + items + " }"


def id_set(ids: tuple[int, ...]) -> str:
    """`{ [450] = true, [451] = true }`: a set of message ids."""
    if not ids:
        return "{}"
    return "{ " + ", ".join(f"[{i}] = true" for i in ids) + " }"


def _values_ref(e: Enumeration) -> str:
    return f"E[{lua_string(e.kind + ':' + e.abbrev)}]"


def single_bits(e: Enumeration) -> list[Value]:
    """A bitfield's values that are one bit each (not NONE = 0, nor ALL = 0xFFFFFFFF):
    each is a flag of its own in the tree."""
    return [v for v in e.values if v.id > 0 and v.id & (v.id - 1) == 0]


def _description(f: FieldLayout) -> str:
    parts = [one_line(f.field.description)]
    if f.field.unit:
        parts.append(f"Unit: {f.field.unit}.")
    return " ".join(p for p in parts if p)


def _field(mfilter: str, f: FieldLayout) -> LuaField:
    ffilter = field_filter(mfilter, f)
    values: str | None = None
    e = f.values if f.values is not None else f.specials
    if e is not None:
        values = _values_ref(e) if e.is_global else values_table(e)
    bits: tuple[LuaBit, ...] = ()
    if f.shape == "bitfield" and f.values is not None:
        defined = single_bits(f.values)
        filters = naming.wireshark_bits(ffilter, [v.abbrev for v in defined])
        bits = tuple(LuaBit(n, v.name, f"0x{v.id:X}") for v, n in zip(defined, filters))
    unit = f.field.unit or ""
    if f.shape not in ("int", "float") or unit in KIND_UNITS:
        unit = ""
    return LuaField(
        abbrev=f.abbrev,
        filter=ffilter,
        wire=f.wire.name,
        shape=f.shape,
        name=f.field.name or f.abbrev,
        unit=unit,
        desc=_description(f),
        values=values,
        bits=bits,
        allowed=None if f.allowed_ids is None else id_set(f.allowed_ids),
    )


def _message(m: MessageLayout, mfilter: str) -> LuaMessage:
    return LuaMessage(
        id=m.id,
        abbrev=m.abbrev,
        name=m.message.name or m.abbrev,
        filter=mfilter,
        deprecated=m.deprecated,
        desc=one_line(m.message.description),
        fields=tuple(_field(mfilter, f) for f in m.fields),
    )


def context(lay: Layout) -> dict[str, object]:
    """What `imc.lua.j2` reads."""
    filters = message_filters(lay)
    spec = lay.spec
    return {
        "sync": f"0x{spec.sync:04X}",
        "enums": [
            LuaValues(_values_ref(e), e.kind, values_table(e))
            for e in (*spec.enumerations, *spec.bitfields)
        ],
        "messages": [_message(m, filters[m.abbrev]) for m in lay.by_id],
    }


def render(lay: Layout) -> dict[str, str | bytes]:
    env = environment(NAME, lay, lua=lua_string)
    return render_backend(env, {"imc.lua": ("imc.lua.j2", context(lay))})
