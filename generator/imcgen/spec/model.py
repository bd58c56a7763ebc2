"""The immutable model of an IMC specification.

Every wire fact is computed here, once, when the model is built: sizes, which
messages an inline field may hold, the value ranges of the wire types. Names are
kept exactly as the spec writes them (the wire/JSON names); backends derive their
identifiers from them.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property
from typing import Literal

#: Bytes before the payload (sync, mgid, size, timestamp, src, src_ent, dst, dst_ent).
HEADER_SIZE = 20
#: Bytes after the payload (the CRC-16).
FOOTER_SIZE = 2
#: The largest packet the 16-bit size field and the transports allow.
MAX_PACKET_SIZE = 65535
#: The largest payload a packet can carry.
MAX_PAYLOAD_SIZE = MAX_PACKET_SIZE - HEADER_SIZE - FOOTER_SIZE
#: The id an inline message field carries when it holds nothing.
NULL_MESSAGE_ID = 0xFFFF
#: The synchronisation number of IMC 5.4.x: what `Spec.sync` is for a spec whose
#: header does not say (the checker rejects such a spec; IMC 5.5.x has 0xFE55).
IMC54_SYNC = 0xFE54
#: The id of a message whose `id` attribute is missing, not an integer or negative;
#: the loader (imcgen.spec.loader) has reported it, so the checker does not again.
UNREAD_ID = -1
#: Default nesting limit for inline messages.
DEFAULT_MAX_DEPTH = 32

TypeKind = Literal["int", "float", "plaintext", "rawdata", "message", "message-list"]
ValuesKind = Literal["enum", "bitfield", "special"]


@dataclass(frozen=True)
class WireType:
    """One of IMC's wire types. The set is closed: these are all IMC has."""

    name: str
    kind: TypeKind
    size: int | None  # bytes on the wire; None for variable-length types
    signed: bool = False

    @property
    def is_integer(self) -> bool:
        return self.kind == "int"

    @property
    def is_float(self) -> bool:
        return self.kind == "float"

    @property
    def is_variable(self) -> bool:
        return self.size is None

    @property
    def is_inline(self) -> bool:
        return self.kind in ("message", "message-list")

    @property
    def min_value(self) -> int | None:
        if self.kind != "int" or self.size is None:
            return None
        return -(1 << (8 * self.size - 1)) if self.signed else 0

    @property
    def max_value(self) -> int | None:
        if self.kind != "int" or self.size is None:
            return None
        bits = 8 * self.size
        return (1 << (bits - 1)) - 1 if self.signed else (1 << bits) - 1

    @property
    def bits(self) -> int:
        return 8 * (self.size or 0)


WIRE_TYPES: dict[str, WireType] = {
    t.name: t
    for t in (
        WireType("int8_t", "int", 1, True),
        WireType("uint8_t", "int", 1, False),
        WireType("int16_t", "int", 2, True),
        WireType("uint16_t", "int", 2, False),
        WireType("int32_t", "int", 4, True),
        WireType("uint32_t", "int", 4, False),
        WireType("int64_t", "int", 8, True),
        WireType("fp32_t", "float", 4, True),
        WireType("fp64_t", "float", 8, True),
        WireType("rawdata", "rawdata", None),
        WireType("plaintext", "plaintext", None),
        WireType("message", "message", None),
        WireType("message-list", "message-list", None),
    )
}

#: The minimum bytes a variable-length type takes (its u16 length, count or id).
VARIABLE_PREFIX_SIZE = 2


@dataclass(frozen=True)
class TypeDecl:
    """A `<types>/<type>` or `<serialization>/<type>` entry as the spec declares it."""

    name: str
    size: int | None
    description: str
    line: int


@dataclass(frozen=True)
class Unit:
    abbrev: str
    name: str
    description: str
    line: int


@dataclass(frozen=True)
class Flag:
    abbrev: str
    name: str
    description: str
    line: int


@dataclass(frozen=True)
class Category:
    name: str
    line: int


@dataclass(frozen=True)
class Value:
    """One value of an enumeration or bitfield."""

    id: int
    id_text: str  # as written, e.g. "0x0001"
    name: str
    abbrev: str
    description: str
    line: int


@dataclass(frozen=True)
class Enumeration:
    """An enumeration or bitfield: global (`enumerations/def`, `bitfields/def`) or
    inline in a field (then `owner` is the message abbrev and `abbrev` the field's).

    kind "special" is a list of special values of a plain field (StateReport.depth
    0xFFFF); it has no prefix and names no type of its own.
    """

    kind: ValuesKind
    name: str
    abbrev: str
    prefix: str | None
    values: tuple[Value, ...]
    description: str
    line: int
    owner: str | None = None  # message abbrev for inline ones; None for global
    #: values the spec lists whose id does not fit the field's integer type (for a
    #: global definition: the widest field it types): out of `values`, so that no
    #: backend generates them; the checker warns about each
    unfit: tuple[Value, ...] = ()

    @property
    def is_global(self) -> bool:
        return self.owner is None

    @property
    def is_bitfield(self) -> bool:
        return self.kind == "bitfield"

    def value_by_id(self, ident: int) -> Value | None:
        for v in self.values:
            if v.id == ident:
                return v
        return None


@dataclass(frozen=True)
class Group:
    """A `message-groups/message-group`: a name for a set of messages an inline
    field may hold."""

    name: str
    abbrev: str
    members: tuple[str, ...]
    member_lines: tuple[int, ...]
    description: str
    line: int


@dataclass(frozen=True)
class Field:
    name: str
    abbrev: str
    type_name: str
    line: int
    unit: str | None = None
    min: str | None = None
    max: str | None = None
    value: str | None = None
    fixed: bool = False
    prefix: str | None = None
    enum_def: str | None = None
    bitfield_def: str | None = None
    message_type: str | None = None
    note: str | None = None
    description: str = ""
    #: inline enumeration/bitfield/special values, or the global one it names
    values: Enumeration | None = None
    #: for message/message-list: abbrevs the field may hold; None means any message
    allowed: tuple[str, ...] | None = None

    @property
    def type(self) -> WireType:
        return WIRE_TYPES.get(self.type_name, _UNKNOWN_TYPE)

    @property
    def is_variable(self) -> bool:
        return self.type.is_variable

    @property
    def is_enum(self) -> bool:
        return self.values is not None and self.values.kind == "enum"

    @property
    def is_bitfield(self) -> bool:
        return self.values is not None and self.values.kind == "bitfield"

    @property
    def default(self) -> int | float | None:
        """The default value as a number (the spec's `value`), or None for 0/empty."""
        if self.value is None or self.type.kind not in ("int", "float"):
            return None
        return parse_number(self.value, integer=self.type.is_integer)

    @property
    def min_number(self) -> int | float | None:
        return None if self.min is None else parse_number(self.min, self.type.is_integer)

    @property
    def max_number(self) -> int | float | None:
        return None if self.max is None else parse_number(self.max, self.type.is_integer)

    @property
    def allows_any(self) -> bool:
        return self.type.is_inline and self.allowed is None


_UNKNOWN_TYPE = WireType("?", "int", 0)


@dataclass(frozen=True)
class Message:
    id: int
    name: str
    abbrev: str
    line: int
    fields: tuple[Field, ...]
    category: str | None = None
    source: str | None = None
    used_by: str | None = None
    flags: tuple[str, ...] = ()
    stable: bool = True
    description: str = ""
    #: computed by the Spec: minimum payload size counting inline messages at their minimum
    min_payload_size: int = 0
    #: groups this message belongs to
    groups: tuple[str, ...] = ()

    @property
    def deprecated(self) -> bool:
        return "deprecated" in self.flags

    @property
    def periodic(self) -> bool:
        return "periodic" in self.flags

    @property
    def is_variable(self) -> bool:
        return any(f.is_variable for f in self.fields)

    @property
    def nests_messages(self) -> bool:
        """Whether a field holds an inline message or a message-list."""
        return any(f.type.is_inline for f in self.fields)

    @property
    def field_runs(self) -> list[list[int]]:
        """The fields' indexes in wire order, each run of consecutive fixed-size
        fields together and every other field alone: a decoder can check the bounds
        of a run once."""
        runs: list[list[int]] = []
        for i, f in enumerate(self.fields):
            if runs and not f.is_variable and not self.fields[runs[-1][-1]].is_variable:
                runs[-1].append(i)
            else:
                runs.append([i])
        return runs

    @property
    def fixed_payload_size(self) -> int | None:
        """Payload bytes when every field has a fixed size; None otherwise."""
        if self.is_variable:
            return None
        return sum(f.type.size or 0 for f in self.fields)

    @property
    def payload_size_text(self) -> str:
        """As the IMC docs print it: "6+" for variable messages, "48" for fixed."""
        return f"{self.min_payload_size}+" if self.is_variable else str(self.min_payload_size)

    @property
    def min_message_size(self) -> int:
        return HEADER_SIZE + self.min_payload_size + FOOTER_SIZE

    @property
    def message_size_text(self) -> str:
        return f"{self.min_message_size}+" if self.is_variable else str(self.min_message_size)

    def field(self, abbrev: str) -> Field:
        for f in self.fields:
            if f.abbrev == abbrev:
                return f
        raise KeyError(f"{self.abbrev} has no field {abbrev!r}")


@dataclass(frozen=True)
class Spec:
    path: str
    md5: str
    name: str
    long_name: str
    version: str
    description: str
    line: int
    types: tuple[TypeDecl, ...]
    serialization: tuple[TypeDecl, ...]
    units: tuple[Unit, ...]
    flags: tuple[Flag, ...]
    categories: tuple[Category, ...]
    enumerations: tuple[Enumeration, ...]
    bitfields: tuple[Enumeration, ...]
    groups: tuple[Group, ...]
    header: tuple[Field, ...]
    footer: tuple[Field, ...]
    messages: tuple[Message, ...]
    header_description: str = ""
    footer_description: str = ""
    #: where <header> and <footer> are (the root's line when there is none)
    header_line: int = 0
    footer_line: int = 0

    @cached_property
    def sync(self) -> int:
        """The synchronisation number the spec's header declares: the `value` of its
        first field when that is `sync` (0xFE54 for IMC 5.4.x, 0xFE55 for 5.5.x).
        Every packet of the spec starts with it; read byte-swapped, it says the
        writer used the other byte order. IMC54_SYNC when the header does not say."""
        if self.header and self.header[0].abbrev == "sync" and self.header[0].value is not None:
            try:
                value = int(self.header[0].value.strip(), 0)
            except ValueError:
                return IMC54_SYNC
            if 0 <= value <= 0xFFFF:
                return value
        return IMC54_SYNC

    @property
    def sync_swapped(self) -> int:
        """`sync` as read when the writer used the other byte order."""
        return byteswap16(self.sync)

    @cached_property
    def by_id(self) -> dict[int, Message]:
        return {m.id: m for m in self.messages}

    @cached_property
    def by_abbrev(self) -> dict[str, Message]:
        return {m.abbrev: m for m in self.messages}

    @cached_property
    def group_by_abbrev(self) -> dict[str, Group]:
        return {g.abbrev: g for g in self.groups}

    @cached_property
    def global_enums(self) -> dict[str, Enumeration]:
        return {e.abbrev: e for e in self.enumerations}

    @cached_property
    def global_bitfields(self) -> dict[str, Enumeration]:
        return {e.abbrev: e for e in self.bitfields}

    @property
    def deprecated(self) -> tuple[Message, ...]:
        return tuple(m for m in self.messages if m.deprecated)

    def message(self, key: int | str) -> Message:
        return self.by_id[key] if isinstance(key, int) else self.by_abbrev[key]

    def nests_only_leaves(self, m: Message) -> bool:
        """Whether m holds inline messages, each field of one message type
        (`message_type` a message of the spec) that holds none itself."""
        targets = [self.by_abbrev.get(f.message_type or "") for f in m.fields if f.type.is_inline]
        return bool(targets) and all(t is not None and not t.nests_messages for t in targets)

    @cached_property
    def messages_in_id_order(self) -> tuple[Message, ...]:
        return tuple(sorted(self.messages, key=lambda m: m.id))

    def allowed_messages(self, f: Field) -> tuple[Message, ...]:
        """The messages an inline field may hold, in id order."""
        if f.allowed is None:
            return self.messages_in_id_order
        found = [self.by_abbrev[a] for a in f.allowed if a in self.by_abbrev]
        return tuple(sorted(found, key=lambda m: m.id))

    @cached_property
    def categories_used(self) -> tuple[str, ...]:
        """Categories in the order the spec lists them, then any used but not listed."""
        used = [m.category or "Uncategorized" for m in self.messages]
        order = [c.name for c in self.categories if c.name in used]
        for c in used:
            if c not in order:
                order.append(c)
        return tuple(order)


def byteswap16(value: int) -> int:
    """A 16-bit value with its two bytes swapped."""
    return ((value & 0xFF) << 8) | (value >> 8)


def parse_number(text: str, integer: bool) -> int | float:
    """Parse a number as IMC.xml writes it: decimal, 0x-hex, or a float."""
    t = text.strip()
    if integer:
        try:
            return int(t, 0)
        except ValueError:
            f = float(t)
            if f.is_integer():
                return int(f)
            raise
    if t.lower().startswith(("0x", "-0x")):
        return float(int(t, 16))
    return float(t)


def inline_min_sizes(
    messages: tuple[Message, ...], min_fields: dict[str, tuple[Field, ...]]
) -> dict[str, int]:
    """Minimum payload size of each message, counting an inline field that holds
    exactly one message type at that message's minimum (as the IMC docs do) and
    any other inline field at its 2-byte id (null). A cycle counts as null.

    The walk is iterative (an explicit stack), so a hostile spec with a chain of
    thousands of single-type inline fields cannot exhaust Python's recursion."""
    fields_of = {m.abbrev: min_fields[m.abbrev] for m in messages}
    sizes: dict[str, int] = {}

    def single_target(f: Field) -> str | None:
        if f.type.kind == "message" and f.allowed is not None and len(f.allowed) == 1:
            target = f.allowed[0]
            return target if target in fields_of else None
        return None

    for start in fields_of:
        if start in sizes:
            continue
        stack = [start]
        visiting = {start}
        while stack:
            abbrev = stack[-1]
            pending = next(
                (
                    t
                    for f in fields_of[abbrev]
                    if (t := single_target(f)) is not None and t not in sizes and t not in visiting
                ),
                None,
            )
            if pending is not None:
                stack.append(pending)
                visiting.add(pending)
                continue
            total = 0
            for f in fields_of[abbrev]:
                target = single_target(f)
                if f.type.size is not None:
                    total += f.type.size
                elif target is not None and target in sizes:
                    total += VARIABLE_PREFIX_SIZE + sizes[target]
                else:  # variable length, group/any, or a cycle: its 2-byte prefix
                    total += VARIABLE_PREFIX_SIZE
            sizes[abbrev] = total
            stack.pop()
            visiting.discard(abbrev)
    return sizes


__all__ = [
    "DEFAULT_MAX_DEPTH",
    "FOOTER_SIZE",
    "HEADER_SIZE",
    "IMC54_SYNC",
    "MAX_PACKET_SIZE",
    "MAX_PAYLOAD_SIZE",
    "NULL_MESSAGE_ID",
    "UNREAD_ID",
    "WIRE_TYPES",
    "Category",
    "Enumeration",
    "Field",
    "Flag",
    "Group",
    "Message",
    "Spec",
    "TypeDecl",
    "Unit",
    "Value",
    "WireType",
    "byteswap16",
]
