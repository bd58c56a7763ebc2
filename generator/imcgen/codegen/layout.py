"""The layout layer: every decision about a spec that is the same in every language,
made once, between the model and the backends.

The model says what the spec holds; the layout says how a codec lays it out: each
field's shape (scalar, enumeration, bitfield, text, bytes, an inline message of one
type, of a set or of any type, a list of each), the ids an inline field may hold, the
fixed, minimum and base sizes of each message, the runs of fixed-size fields a decoder
bounds-checks together, the wire width of each global enumeration. Backends read it
and only spell: identifiers (all of them from ``imcgen.codegen.naming``, which holds
the one policy by which a name that collides with a language's reserved words, or
with another name, is resolved), type names, literals. (prost-build's ``Context``
plays this part there.)
"""

from __future__ import annotations

from collections.abc import Callable, Iterable
from dataclasses import dataclass, replace
from functools import cached_property
from typing import Literal, TypeVar, cast

# the one policy for names, which naming holds (kept here for the names' old callers)
from imcgen.codegen.naming import free_name, unique_names
from imcgen.spec import fingerprint
from imcgen.spec.model import (
    VARIABLE_PREFIX_SIZE,
    WIRE_TYPES,
    Enumeration,
    Field,
    Group,
    Message,
    Spec,
    WireType,
)

T = TypeVar("T")

#: What a field is, for every language.
Shape = Literal[
    "int",  # an integer (with or without special values)
    "float",
    "enum",  # an integer typed by an enumeration
    "bitfield",  # an integer typed by a bitfield
    "plaintext",
    "rawdata",
    "inline",  # an inline message of one type
    "inline_set",  # an inline message of a set of types (a group, or several allowed)
    "inline_any",  # an inline message of any type
    "list",  # a message-list of one type
    "list_set",
    "list_any",
]

#: Where an integer field's values come from, when it has any.
ValuesRole = Literal["enum", "bitfield", "special"]


@dataclass(frozen=True)
class FieldLayout:
    """One field as every codec lays it out."""

    field: Field
    index: int
    shape: Shape
    #: bytes on the wire; None for a variable-size field
    size: int | None
    #: the least bytes it takes (a one-type inline field counts its type at its minimum,
    #: as the IMC docs do; any other variable-size field its 2-byte prefix)
    min_size: int
    #: the enumeration or bitfield that types it (shape enum/bitfield), global or its own
    values: Enumeration | None
    #: its special values (StateReport.depth 0xFFFF), when it has them
    specials: Enumeration | None
    #: the message it holds (shape inline/list)
    target: Message | None
    #: the group that names the set it holds (shape inline_set/list_set), when one does
    group: Group | None
    #: the ids it may hold, in id order (inline and list shapes); None: any message
    allowed_ids: tuple[int, ...] | None

    @property
    def abbrev(self) -> str:
        return self.field.abbrev

    @property
    def wire(self) -> WireType:
        return self.field.type

    @property
    def is_variable(self) -> bool:
        return self.size is None

    @property
    def is_inline(self) -> bool:
        return self.shape.startswith("inline")

    @property
    def is_list(self) -> bool:
        return self.shape.startswith("list")

    @property
    def holds_messages(self) -> bool:
        return self.is_inline or self.is_list

    @property
    def one_type(self) -> bool:
        """Whether it holds messages of exactly one type (shape inline or list)."""
        return self.shape in ("inline", "list")

    @property
    def global_values(self) -> bool:
        """Whether its enumeration or bitfield is a global one (a type of its own)."""
        return self.values is not None and self.values.is_global


@dataclass(frozen=True)
class Run:
    """Fields a decoder reads together: two or more consecutive fixed-size fields
    (one bounds check for all, `size` bytes), or one field alone (`size` None)."""

    indexes: tuple[int, ...]
    size: int | None


@dataclass(frozen=True)
class MessageLayout:
    message: Message
    fields: tuple[FieldLayout, ...]
    runs: tuple[Run, ...]
    #: payload bytes when every field has a fixed size, else None
    fixed_size: int | None
    #: the IMC docs' minimum payload size ("11+"): Message.min_payload_size
    min_size: int
    #: the fixed-size fields' bytes plus the 2-byte prefix (length, count or id) of
    #: each variable-size one: what a payload-size computation starts from
    base_size: int
    nests_messages: bool
    #: it nests messages, each field of one type that nests none itself
    nests_only_leaves: bool
    #: some field (of any message) holds it as its one type
    held_by_type: bool = False
    #: it holds itself through fields of one type, at some depth, so that a codec
    #: cannot put its code in line in its own (set by Layout, from `held`)
    holds_itself: bool = False

    @property
    def id(self) -> int:
        return self.message.id

    @property
    def abbrev(self) -> str:
        return self.message.abbrev

    @property
    def is_fixed(self) -> bool:
        return self.fixed_size is not None

    @property
    def flags(self) -> tuple[str, ...]:
        return self.message.flags

    @property
    def deprecated(self) -> bool:
        return self.message.deprecated

    def run_fields(self, run: Run) -> list[FieldLayout]:
        return [self.fields[i] for i in run.indexes]

    @cached_property
    def places(self) -> tuple[tuple[int, int], ...]:
        """Where each field starts, for code that reads a payload in place (the
        views): the number of variable-size fields before it, and its offset in
        bytes from the end of the last of those (from the start when none)."""
        out: list[tuple[int, int]] = []
        segment = offset = 0
        for f in self.fields:
            out.append((segment, offset))
            if f.size is None:
                segment, offset = segment + 1, 0
            else:
                offset += f.size
        return tuple(out)

    @property
    def variable_count(self) -> int:
        """How many of its fields have a variable size."""
        return sum(f.size is None for f in self.fields)

    @property
    def tail_size(self) -> int:
        """The bytes of the fixed-size fields after its last variable-size one (all
        of them when it has none)."""
        tail = 0
        for f in self.fields:
            tail = 0 if f.size is None else tail + f.size
        return tail


@dataclass(frozen=True)
class GroupLayout:
    group: Group
    #: its members' ids, in id order
    ids: tuple[int, ...]


class Layout:
    """The layout of one spec: `Layout(spec)`, built once per run and passed to each
    backend (nothing keeps it but who holds it)."""

    def __init__(self, spec: Spec) -> None:
        self.spec = spec
        self._derived: dict[str, object] = {}
        self.enum_wire = _global_widths(spec)
        self.messages: tuple[MessageLayout, ...] = tuple(self._message(m) for m in spec.messages)
        # who holds whom by type, known once every message is laid out
        targets, held = self.targets, self.held
        self.messages = tuple(
            replace(
                ml,
                held_by_type=ml.abbrev in targets,
                holds_itself=any(
                    f.target.abbrev == ml.abbrev or ml.abbrev in held[f.target.abbrev]
                    for f in ml.fields
                    if f.target is not None
                ),
            )
            for ml in self.messages
        )
        self.groups: tuple[GroupLayout, ...] = tuple(
            GroupLayout(
                g, tuple(sorted(spec.by_abbrev[a].id for a in g.members if a in spec.by_abbrev))
            )
            for g in spec.groups
        )

    @cached_property
    def by_id(self) -> tuple[MessageLayout, ...]:
        """The messages in id order."""
        return tuple(sorted(self.messages, key=lambda m: m.id))

    @cached_property
    def by_abbrev(self) -> dict[str, MessageLayout]:
        return {m.abbrev: m for m in self.messages}

    @cached_property
    def targets(self) -> frozenset[str]:
        """Abbrevs of the messages some field holds as its one type."""
        return frozenset(
            f.target.abbrev for m in self.messages for f in m.fields if f.target is not None
        )

    @cached_property
    def held(self) -> dict[str, tuple[str, ...]]:
        """For each message (by abbrev): the messages it holds as the one type of an
        inline or list field, and those they hold, and so on (TrexPlan: TrexToken and
        TrexAttribute), in id order, itself left out (a cycle ends where it started).
        A codec that reads a message's fields in line needs every one of them
        complete (C++: each one's header in the unit that compiles the message)."""
        direct = {
            m.abbrev: {f.target.abbrev for f in m.fields if f.target is not None}
            for m in self.messages
        }
        ids = {m.abbrev: m.id for m in self.messages}
        out: dict[str, tuple[str, ...]] = {}
        for start, first in direct.items():
            seen: set[str] = set()
            stack = list(first)
            while stack:
                abbrev = stack.pop()
                if abbrev in seen or abbrev == start:
                    continue
                seen.add(abbrev)
                stack.extend(direct.get(abbrev, ()))
            out[start] = tuple(sorted(seen, key=lambda a: ids[a]))
        return out

    def holds_by_value(self, f: FieldLayout) -> bool:
        """Whether a codec may hold a message-list's elements by value, in the list's
        own storage rather than each behind a pointer: the list holds one known type
        (shape list, not a group or any) that cannot hold itself
        (`MessageLayout.holds_itself`), so that the type is of finite size and
        complete where the list is. An inline field, and a list of a type that can
        hold itself, stay behind a pointer."""
        if f.shape != "list" or f.target is None:
            return False
        return not self.by_abbrev[f.target.abbrev].holds_itself

    def held_closure(self, abbrevs: Iterable[str]) -> tuple[str, ...]:
        """The messages named and every message they hold (`held`), in id order:
        what a unit compiling those messages needs complete."""
        names = set(abbrevs)
        for a in list(names):
            names.update(self.held.get(a, ()))
        ids = {m.abbrev: m.id for m in self.messages}
        return tuple(sorted(names, key=lambda a: ids.get(a, -1)))

    @cached_property
    def wire_fingerprint(self) -> str:
        """The fingerprint of every byte layout of the spec (see imcgen.spec.fingerprint)."""
        return fingerprint.spec_fingerprint(self.spec)

    @cached_property
    def wire_fingerprints(self) -> dict[int, str]:
        """Each message's layout fingerprint, by id (see imcgen.spec.fingerprint)."""
        return fingerprint.message_fingerprints(self.spec)

    @cached_property
    def uses_any(self) -> bool:
        """Whether a field may hold a message of any type."""
        return any(
            f.allowed_ids is None for m in self.messages for f in m.fields if f.holds_messages
        )

    @cached_property
    def uses_set_or_any(self) -> bool:
        """Whether a field may hold messages of more than one type (of a set, or of
        any type: see uses_any)."""
        return any(f.holds_messages and not f.one_type for m in self.messages for f in m.fields)

    def derived(self, key: str, build: Callable[[Layout], T]) -> T:
        """What a backend builds from this layout once, for itself and another backend
        of the same run (the Rust crate's context, which the PyO3 crate reads too):
        `build(self)` the first time `key` is asked for, the same object after. It is
        shared, so a reader must not change it."""
        if key not in self._derived:
            self._derived[key] = build(self)
        return cast(T, self._derived[key])

    def enum_width(self, e: Enumeration) -> WireType:
        """The integer type of a global enumeration or bitfield: the widest of the
        fields it types; for an unused one, the smallest that holds its values
        (uint8_t or wider for an enumeration, uint32_t or wider for a bitfield)."""
        return self.enum_wire[(e.kind, e.abbrev)]

    def _message(self, m: Message) -> MessageLayout:
        spec = self.spec
        fields = tuple(self._field(i, f) for i, f in enumerate(m.fields))
        runs = tuple(
            Run(
                tuple(run),
                sum(fields[i].size or 0 for i in run) if len(run) > 1 else None,
            )
            for run in m.field_runs
        )
        fixed = None if m.is_variable else sum(f.size or 0 for f in fields)
        base = sum(VARIABLE_PREFIX_SIZE if f.size is None else f.size for f in fields)
        return MessageLayout(
            message=m,
            fields=fields,
            runs=runs,
            fixed_size=fixed,
            min_size=m.min_payload_size,
            base_size=base,
            nests_messages=m.nests_messages,
            nests_only_leaves=spec.nests_only_leaves(m),
        )

    def _field(self, index: int, f: Field) -> FieldLayout:
        spec = self.spec
        t = f.type
        values = specials = None
        target = None
        group = None
        allowed_ids: tuple[int, ...] | None = None
        shape: Shape
        if t.kind == "int":
            shape = "int"
            if f.values is not None and f.values.kind == "special":
                specials = f.values
            elif f.values is not None and (
                not f.values.is_global or self.enum_wire[(f.values.kind, f.values.abbrev)] == t
            ):
                # a global enumeration types only the fields of its own width; a field of
                # another width stays a plain integer
                values = f.values
                shape = "bitfield" if f.values.is_bitfield else "enum"
        elif t.kind == "float":
            shape = "float"
        elif t.kind in ("plaintext", "rawdata"):
            shape = "plaintext" if t.kind == "plaintext" else "rawdata"
        else:
            prefix = "list" if t.kind == "message-list" else "inline"
            allowed = spec.allowed_messages(f)
            if f.allowed is None:
                shape = "list_any" if prefix == "list" else "inline_any"
            else:
                allowed_ids = tuple(a.id for a in allowed)
                if len(f.allowed) == 1 and len(allowed) == 1:
                    target = allowed[0]
                    shape = "list" if prefix == "list" else "inline"
                else:
                    shape = "list_set" if prefix == "list" else "inline_set"
                    if f.message_type is not None and f.message_type not in spec.by_abbrev:
                        group = spec.group_by_abbrev.get(f.message_type)
        if t.size is not None:
            min_size = t.size
        elif shape == "inline" and target is not None:
            min_size = VARIABLE_PREFIX_SIZE + target.min_payload_size
        else:
            min_size = VARIABLE_PREFIX_SIZE
        return FieldLayout(
            field=f,
            index=index,
            shape=shape,
            size=t.size,
            min_size=min_size,
            values=values,
            specials=specials,
            target=target,
            group=group,
            allowed_ids=allowed_ids,
        )


def _global_widths(spec: Spec) -> dict[tuple[str, str], WireType]:
    """Each global enumeration's and bitfield's integer type: the widest field it types."""
    width: dict[tuple[str, str], WireType] = {}
    for m in spec.messages:
        for f in m.fields:
            e = f.values
            if e is None or not e.is_global or e.kind == "special" or not f.type.is_integer:
                continue
            key = (e.kind, e.abbrev)
            prev = width.get(key)
            if prev is None or f.type.bits > prev.bits:
                width[key] = f.type
    for e in (*spec.enumerations, *spec.bitfields):
        if (e.kind, e.abbrev) not in width:
            width[(e.kind, e.abbrev)] = _unused_width(e)
    return width


def _unused_width(e: Enumeration) -> WireType:
    """The integer type of a global enumeration or bitfield no field types: the
    smallest unsigned type that holds every value (from uint8_t; from uint32_t for a
    bitfield), a signed one when a value is negative, int64_t when no unsigned one
    holds them (the loader leaves out what int64_t cannot hold)."""
    ids = [v.id for v in e.values]
    if any(i < 0 for i in ids):
        names: tuple[str, ...] = ("int8_t", "int16_t", "int32_t")
    elif e.is_bitfield:
        names = ("uint32_t",)
    else:
        names = ("uint8_t", "uint16_t", "uint32_t")
    for name in names:
        t = WIRE_TYPES[name]
        if all((t.min_value or 0) <= i <= (t.max_value or 0) for i in ids):
            return t
    return WIRE_TYPES["int64_t"]


def layout(spec: Spec) -> Layout:
    """The layout of a spec, built now (``Layout(spec)``): a caller that needs it more
    than once keeps it."""
    return Layout(spec)


__all__ = [
    "FieldLayout",
    "GroupLayout",
    "Layout",
    "MessageLayout",
    "Run",
    "Shape",
    "free_name",
    "layout",
    "unique_names",
]
