"""`imcgen diff`'s engine: every change between two IMC.xml versions, classified.

`diff_specs(old, new)` returns a `DiffResult` (the change model is
`imcgen.diff.model`, re-exported here; the formats are `imcgen.diff.format`, the
command line `imcgen.commands.diff`).

Each change has a `kind` from the closed set in KINDS and two classifications:

- `wire`: `breaking` when bytes change meaning between builds of OLD and NEW (a
  field's type, order, removal or addition, a message removed or moved, an inline
  constraint narrowed, an enumeration or bitfield value removed or renumbered, the
  header's sync number or another header or footer field changed),
  `compatible` when NEW understands everything OLD sends and adds to it (a message
  added, a value added, a constraint widened), `none` when no byte changes meaning
  (names, units, min/max, defaults, descriptions, categories, flags).
- `api`: `breaking` when code written against what imcgen generates from OLD may no
  longer compile against NEW (something it names was renamed or removed, a type
  changed), `compatible` when the generated API changes but old code still compiles
  (something added, a constant's value changed), `none` when the generated API does
  not change.

Identity. A message is the same message in both specs when its abbrev and id both
match. An abbrev found in both specs at different ids is `message_id_changed` (the
name wins over the number: what moved is that message). Of the rest, a message at
the same id with a new abbrev is `message_renamed`, never a removal plus an
addition. Within a message, fields match by abbrev; an unmatched new field at the
same position and of the same wire type as an unmatched old field is
`field_renamed`; the rest are removed or added. Values of an enumeration or bitfield
match by abbrev (a new id is a renumbering), then by id (a new abbrev is a rename).
Header and footer fields match by abbrev, then by position and type (a rename,
reported as documentation).

A global enumeration's or bitfield's changes are listed once under the definition
and again on every field that uses it in both specs (the documentation changes only
under the definition), so that each message shows everything that affects it. A
change to a message is listed on that message only, not again on the messages that
may carry it inline (their `fingerprint.message_closure_fingerprint` changes).
"""

from __future__ import annotations

from collections.abc import Callable, Iterable, Mapping, Sequence
from dataclasses import dataclass, field
from typing import Literal, TypeVar

from imcgen.diff.model import (
    FINGERPRINT_NOTE,
    KINDS,
    Change,
    DiffResult,
    Impact,
    MessageStatus,
    Scope,
    Side,
    SpecSummary,
    section_title,
    status_of,
)
from imcgen.spec.fingerprint import allowed_ids
from imcgen.spec.model import (
    Category,
    Enumeration,
    Field,
    Flag,
    Group,
    Message,
    Spec,
    Unit,
    Value,
    parse_number,
)

T = TypeVar("T")


def _norm(text: str | None) -> str:
    """Text as it reads: whitespace runs (reflowed lines, indentation) do not count."""
    return " ".join((text or "").split())


def _q(text: str | None) -> str:
    return "(none)" if text is None else repr(text)


@dataclass
class _Values:
    """A list of value changes of one enumeration or bitfield, before placement."""

    family: Literal["enum", "bitfield"]
    items: list[_ValueChange] = field(default_factory=list)


@dataclass(frozen=True)
class _ValueChange:
    kind: str
    wire: Impact
    api: Impact
    detail: str
    doc: bool  # documentation only (listed under the definition, not on its fields)
    old: Side | None
    new: Side | None


def _compare_values(
    old: tuple[Value, ...], new: tuple[Value, ...], family: Literal["enum", "bitfield"]
) -> _Values:
    """The changes from OLD's values to NEW's, in value order."""
    word = "bit" if family == "bitfield" else "value"
    events: list[tuple[int, int, int, _ValueChange]] = []

    def event(
        at: Value,
        change: str,
        wire: Impact,
        api: Impact,
        detail: str,
        old: Side | None,
        new: Side | None,
    ) -> None:
        doc = change == "doc"
        kind = "doc_changed" if doc else f"{family}_value_{change}"
        item = _ValueChange(kind, wire, api, f"{word} {detail}", doc, old, new)
        events.append((at.id, 1 if doc else 0, len(events), item))

    match = _match(old, new, lambda v: (v.abbrev, v.id), lambda v: v.abbrev, lambda v: v.id)
    for i, j in match.items():
        o, n = old[i], new[j]
        if o.id != n.id:
            detail = f"{n.abbrev} renumbered: {o.id_text} -> {n.id_text}"
            event(n, "changed", "breaking", "compatible", detail, _value(o), _value(n))
        if o.abbrev != n.abbrev:
            detail = f"{n.id_text} renamed: {o.abbrev} -> {n.abbrev}"
            event(n, "changed", "none", "breaking", detail, _value(o), _value(n))
        if _norm(o.name) != _norm(n.name):
            detail = f"{n.abbrev}: name {_q(o.name)} -> {_q(n.name)}"
            event(n, "doc", "none", "none", detail, {"name": o.name}, {"name": n.name})
        if _norm(o.description) != _norm(n.description):
            detail = f"{n.abbrev}: description changed"
            event(
                n,
                "doc",
                "none",
                "none",
                detail,
                {"description": o.description},
                {"description": n.description},
            )
    for i, v in enumerate(old):
        if i not in match:
            detail = f"{v.id_text} {v.abbrev} removed"
            event(v, "removed", "breaking", "breaking", detail, _value(v), None)
    taken = set(match.values())
    for j, v in enumerate(new):
        if j not in taken:
            detail = f"{v.id_text} {v.abbrev} added"
            event(v, "added", "compatible", "compatible", detail, None, _value(v))
    out = _Values(family)
    out.items.extend(item for *_, item in sorted(events, key=lambda e: e[:3]))
    return out


def _value(v: Value) -> Side:
    return {"abbrev": v.abbrev, "id": v.id, "name": v.name}


def _family(e: Enumeration | None) -> Literal["enum", "bitfield"]:
    return "bitfield" if e is not None and e.kind == "bitfield" else "enum"


class _Differ:
    def __init__(self, old: Spec, new: Spec) -> None:
        self.old, self.new = old, new
        self.changes: list[Change] = []
        #: value changes of global definitions present in both, by (family, abbrev)
        self.global_values: dict[tuple[str, str], _Values] = {}
        #: OLD abbrev -> NEW abbrev of every message present in both
        self.renamed: dict[str, str] = {}

    # -- helpers -------------------------------------------------------------------

    def emit(
        self,
        kind: str,
        wire: Impact,
        api: Impact,
        detail: str,
        old: Side | None = None,
        new: Side | None = None,
        /,
        **where: object,
    ) -> None:
        assert kind in KINDS, kind
        change = Change(kind, wire, api, detail, old=old, new=new, **where)  # type: ignore[arg-type]
        self.changes.append(change)

    def docs(
        self,
        o: Enumeration | Group | Message | Field,
        n: Enumeration | Group | Message | Field,
        where: Mapping[str, object],
    ) -> None:
        """doc_changed for a new name or description (whitespace does not count)."""
        if _norm(o.name) != _norm(n.name):
            detail = f"name {_q(o.name)} -> {_q(n.name)}"
            self.emit(
                "doc_changed", "none", "none", detail, {"name": o.name}, {"name": n.name}, **where
            )
        if _norm(o.description) != _norm(n.description):
            self.emit(
                "doc_changed",
                "none",
                "none",
                "description changed",
                {"description": o.description},
                {"description": n.description},
                **where,
            )

    # -- the whole spec -----------------------------------------------------------

    def run(self) -> DiffResult:
        old, new = self.old, self.new
        for attr, label in (
            ("name", "name"),
            ("long_name", "long name"),
            ("description", "description"),
        ):
            a, b = getattr(old, attr), getattr(new, attr)
            if _norm(a) != _norm(b):
                text = (
                    f"{label} changed" if attr == "description" else f"{label} {_q(a)} -> {_q(b)}"
                )
                self.emit(
                    "spec_doc_changed", "none", "none", text, {attr: a}, {attr: b}, scope="spec"
                )
        for label, ot, nt in (
            ("units", old.units, new.units),
            ("flags", old.flags, new.flags),
            ("categories", old.categories, new.categories),
        ):
            oa, na = _names(ot), _names(nt)
            came, gone = [x for x in na if x not in oa], [x for x in oa if x not in na]
            if came or gone:
                parts = ([f"added {', '.join(came)}"] if came else []) + (
                    [f"removed {', '.join(gone)}"] if gone else []
                )
                self.emit(
                    "spec_doc_changed",
                    "none",
                    "none",
                    f"{label} {'; '.join(parts)}",
                    {label: oa},
                    {label: na},
                    scope="spec",
                )
        self.header("header", old.header, new.header)
        self.header("footer", old.footer, new.footer)
        self.definitions("enum", old.enumerations, new.enumerations)
        self.definitions("bitfield", old.bitfields, new.bitfields)
        pairs, removed, added = self.pair_messages()
        matched = tuple(sorted(((o.id, n.id) for o, n in pairs), key=lambda p: p[1]))
        self.groups(old.groups, new.groups)
        self.messages(pairs, removed, added)
        changes = self.changes
        if any(c.wire == "breaking" for c in changes) and old.version == new.version:
            changes = [
                Change(
                    "version_not_bumped",
                    "breaking",
                    "none",
                    f"wire-breaking changes, but the version stays {new.version or '(none)'}",
                    scope="spec",
                    old={"version": old.version},
                    new={"version": new.version},
                ),
                *changes,
            ]
        return DiffResult(SpecSummary.of(old), SpecSummary.of(new), tuple(changes), matched)

    def header(self, scope: Scope, old: tuple[Field, ...], new: tuple[Field, ...]) -> None:
        """The header's (or footer's) fields: the sync number, then each field's
        type, fixed value and place; names only as documentation."""
        if scope == "header" and self.old.sync != self.new.sync:
            was, now = f"0x{self.old.sync:04X}", f"0x{self.new.sync:04X}"
            self.emit(
                "sync_changed",
                "breaking",
                "compatible",
                f"sync {was} -> {now}: neither spec reads the other's packets",
                {"abbrev": "sync", "value": was},
                {"abbrev": "sync", "value": now},
                scope=scope,
                field="sync",
            )
        match = _match(
            list(enumerate(old)),
            list(enumerate(new)),
            lambda p: p[1].abbrev,
            lambda p: (p[0], p[1].type_name),  # same place and type: a rename
        )
        kept = sorted(match, key=lambda i: match[i])
        if kept != sorted(kept):
            self.emit(
                "header_changed",
                "breaking",
                "breaking",
                f"{scope} order {', '.join(old[i].abbrev for i in sorted(kept))} -> "
                f"{', '.join(new[match[i]].abbrev for i in kept)}",
                {"fields": [old[i].abbrev for i in sorted(kept)]},
                {"fields": [new[match[i]].abbrev for i in kept]},
                scope=scope,
            )
        for i, j in match.items():
            o, n = old[i], new[j]
            where: dict[str, object] = {"scope": scope, "field": n.abbrev}
            if o.abbrev != n.abbrev:
                self.emit(
                    "doc_changed",
                    "none",
                    "none",
                    f"{scope} field {j + 1} renamed: {o.abbrev} -> {n.abbrev}",
                    {"abbrev": o.abbrev},
                    {"abbrev": n.abbrev},
                    **where,
                )
            if o.type_name != n.type_name:
                self.emit(
                    "header_changed",
                    "breaking",
                    "breaking",
                    f"{scope} field {n.abbrev}: type {o.type_name} -> {n.type_name}",
                    {"abbrev": o.abbrev, "type": o.type_name},
                    {"abbrev": n.abbrev, "type": n.type_name},
                    **where,
                )
            is_sync = scope == "header" and j == 0 and n.abbrev == "sync"
            ov, nv = (o.value if o.fixed else None), (n.value if n.fixed else None)
            if not is_sync and not _same_number(ov, nv, n.type.is_integer):
                self.emit(
                    "header_changed",
                    "breaking",
                    "breaking",
                    f"{scope} field {n.abbrev}: fixed value {_q(ov)} -> {_q(nv)}",
                    {"abbrev": o.abbrev, "value": ov},
                    {"abbrev": n.abbrev, "value": nv},
                    **where,
                )
        for i, f in enumerate(old):
            if i not in match:
                self.emit(
                    "header_changed",
                    "breaking",
                    "breaking",
                    f"{scope} field {f.abbrev} ({f.type_name}) removed from position {i + 1}",
                    {"abbrev": f.abbrev, "type": f.type_name, "position": i + 1},
                    scope=scope,
                    field=f.abbrev,
                )
        taken = set(match.values())
        for j, f in enumerate(new):
            if j not in taken:
                self.emit(
                    "header_changed",
                    "breaking",
                    "breaking",
                    f"{scope} field {f.abbrev} ({f.type_name}) added at position {j + 1}",
                    None,
                    {"abbrev": f.abbrev, "type": f.type_name, "position": j + 1},
                    scope=scope,
                    field=f.abbrev,
                )

    # -- global enumerations and bitfields ------------------------------------------

    def definitions(
        self,
        family: Literal["enum", "bitfield"],
        old: tuple[Enumeration, ...],
        new: tuple[Enumeration, ...],
    ) -> None:
        word = "enumeration" if family == "enum" else "bitfield"
        ob, nb = {e.abbrev: e for e in old}, {e.abbrev: e for e in new}
        for abbrev in sorted(set(ob) | set(nb)):
            o, n = ob.get(abbrev), nb.get(abbrev)
            where = {"scope": family, "definition": abbrev}
            if o is None and n is not None:
                self.emit(
                    f"{family}_added",
                    "none",
                    "compatible",
                    f"{word} {abbrev} added ({len(n.values)} value{'' if len(n.values) == 1 else 's'})",
                    None,
                    _definition(n),
                    **where,
                )
                continue
            if n is None and o is not None:
                self.emit(
                    f"{family}_removed",
                    "none",
                    "breaking",
                    f"{word} {abbrev} removed",
                    _definition(o),
                    None,
                    **where,
                )
                continue
            assert o is not None and n is not None
            if (o.prefix or "") != (n.prefix or ""):
                self.emit(
                    f"{family}_changed",
                    "none",
                    "breaking",
                    f"prefix {_q(o.prefix)} -> {_q(n.prefix)}",
                    {"prefix": o.prefix},
                    {"prefix": n.prefix},
                    **where,
                )
            self.docs(o, n, where)
            values = _compare_values(o.values, n.values, family)
            self.global_values[(family, abbrev)] = values
            for v in values.items:
                self.emit(v.kind, v.wire, v.api, v.detail, v.old, v.new, **where)

    # -- groups ----------------------------------------------------------------------

    def group_ids(self, spec: Spec, g: Group) -> dict[int, str]:
        return {spec.by_abbrev[a].id: a for a in g.members if a in spec.by_abbrev}

    def groups(self, old: tuple[Group, ...], new: tuple[Group, ...]) -> None:
        ob, nb = {g.abbrev: g for g in old}, {g.abbrev: g for g in new}
        for abbrev in sorted(set(ob) | set(nb)):
            o, n = ob.get(abbrev), nb.get(abbrev)
            where = {"scope": "group", "definition": abbrev}
            if o is None and n is not None:
                self.emit(
                    "group_added",
                    "none",
                    "compatible",
                    f"group {abbrev} added: {', '.join(n.members)}",
                    None,
                    _group(n),
                    **where,
                )
                continue
            if n is None and o is not None:
                self.emit(
                    "group_removed",
                    "none",
                    "breaking",
                    f"group {abbrev} removed",
                    _group(o),
                    None,
                    **where,
                )
                continue
            assert o is not None and n is not None
            oi, ni = self.group_ids(self.old, o), self.group_ids(self.new, n)
            gone = [f"{oi[i]} ({i})" for i in sorted(set(oi) - set(ni))]
            came = [f"{ni[i]} ({i})" for i in sorted(set(ni) - set(oi))]
            if gone or came:
                parts = ([f"members removed: {', '.join(gone)}"] if gone else []) + (
                    [f"members added: {', '.join(came)}"] if came else []
                )
                self.emit(
                    "group_changed",
                    "none",
                    "breaking" if gone else "compatible",
                    "; ".join(parts),
                    _group(o),
                    _group(n),
                    **where,
                )
            self.docs(o, n, where)

    # -- messages ----------------------------------------------------------------------

    def pair_messages(self) -> tuple[list[tuple[Message, Message]], list[Message], list[Message]]:
        old, new = self.old.messages, self.new.messages
        # same id and abbrev; then same abbrev at another id: the message moved; then
        # same id with another abbrev: the message was renamed
        match = _match(old, new, lambda m: (m.id, m.abbrev), lambda m: m.abbrev, lambda m: m.id)
        pairs = [(old[i], new[j]) for i, j in match.items()]
        removed = [m for i, m in enumerate(old) if i not in match]
        taken = set(match.values())
        added = [m for j, m in enumerate(new) if j not in taken]
        self.renamed = {o.abbrev: n.abbrev for o, n in pairs}
        return pairs, removed, added

    def messages(
        self, pairs: list[tuple[Message, Message]], removed: list[Message], added: list[Message]
    ) -> None:
        """Every message's changes, by id (NEW's; OLD's for a removed message)."""
        order: list[tuple[int, int, Message, Message | None]] = []
        order += [(n.id, 0, o, n) for o, n in pairs]
        order += [(m.id, 1, m, None) for m in removed]
        order += [(m.id, 2, m, None) for m in added]
        for _, tag, m, n in sorted(order, key=lambda t: (t[0], t[1])):
            if n is not None:
                self.message(m, n)
            elif tag == 1:
                self.emit(
                    "message_removed",
                    "breaking",
                    "breaking",
                    f"message {m.id} {m.abbrev} removed ({_fields(m)})",
                    _message(m),
                    None,
                    message=m.abbrev,
                    id=m.id,
                )
            else:
                previous = self.old.by_id.get(m.id)
                if previous is not None:
                    wire: Impact = "breaking"
                    detail = f"message {m.id} {m.abbrev} added, reusing the id of {previous.abbrev}"
                else:
                    wire = "compatible"
                    detail = f"message {m.id} {m.abbrev} added ({_fields(m)})"
                old = _message(previous) if previous is not None else None
                self.emit(
                    "message_added",
                    wire,
                    "compatible",
                    detail,
                    old,
                    _message(m),
                    message=m.abbrev,
                    id=m.id,
                )

    def message(self, o: Message, n: Message) -> None:
        where: dict[str, object] = {"message": n.abbrev, "id": n.id}
        ids = {"abbrev": o.abbrev, "id": o.id}, {"abbrev": n.abbrev, "id": n.id}
        if o.abbrev != n.abbrev:
            detail = f"{o.abbrev} -> {n.abbrev}"
            self.emit("message_renamed", "none", "breaking", detail, *ids, **where)
        if o.id != n.id:
            detail = f"id {o.id} -> {n.id}"
            self.emit("message_id_changed", "breaking", "compatible", detail, *ids, **where)
        self.docs(o, n, where)
        for attr, label in (("source", "source"), ("used_by", "used-by")):
            a, b = getattr(o, attr), getattr(n, attr)
            if (a or "") != (b or ""):
                detail = f"{label} {_q(a)} -> {_q(b)}"
                self.emit("doc_changed", "none", "none", detail, {attr: a}, {attr: b}, **where)
        if (o.category or "") != (n.category or ""):
            self.emit(
                "category_changed",
                "none",
                "none",
                f"{_q(o.category)} -> {_q(n.category)}",
                {"category": o.category},
                {"category": n.category},
                **where,
            )
        gone, came = sorted(set(o.flags) - set(n.flags)), sorted(set(n.flags) - set(o.flags))
        if gone or came:
            parts = [f"+{x}" for x in came] + [f"-{x}" for x in gone]
            self.emit(
                "flags_changed",
                "none",
                "compatible",
                f"flags {' '.join(parts)}",
                {"flags": list(o.flags)},
                {"flags": list(n.flags)},
                **where,
            )
        if o.stable != n.stable:
            self.emit(
                "flags_changed",
                "none",
                "compatible",
                f"stable {str(o.stable).lower()} -> {str(n.stable).lower()}",
                {"stable": o.stable},
                {"stable": n.stable},
                **where,
            )
        self.fields(o, n, where)

    def fields(self, om: Message, nm: Message, where: dict[str, object]) -> None:
        old, new = list(om.fields), list(nm.fields)
        match = _match(old, new, lambda f: f.abbrev)  # old index -> new index
        matched_new = set(match.values())
        for j, f in enumerate(new):  # renames: same position, same wire type
            if (
                j not in matched_new
                and j < len(old)
                and j not in match
                and old[j].type_name == f.type_name
            ):
                match[j] = j
                matched_new.add(j)

        order = sorted(match, key=lambda i: i)
        new_positions = [match[i] for i in order]
        if new_positions != sorted(new_positions):
            before = ", ".join(new[match[i]].abbrev for i in order)
            after = ", ".join(new[j].abbrev for j in sorted(new_positions))
            self.emit(
                "fields_reordered",
                "breaking",
                "none",
                f"order {before} -> {after}",
                {"fields": [old[i].abbrev for i in order]},
                {"fields": [new[j].abbrev for j in sorted(new_positions)]},
                **where,
            )

        # in NEW's field order; a removed field where it was, before what holds its place now
        events: list[tuple[int, int, int]] = []  # position, 0 removed / 1 kept / 2 added, index
        events += [(i, 0, i) for i in range(len(old)) if i not in match]
        events += [(j, 1, i) for i, j in match.items()]
        events += [(j, 2, j) for j in range(len(new)) if j not in matched_new]
        for _, tag, k in sorted(events):
            if tag == 1:
                self.field(old[k], new[match[k]], match[k], where)
            elif tag == 0:
                f = old[k]
                self.emit(
                    "field_removed",
                    "breaking",
                    "breaking",
                    f"{f.type_name} field {f.abbrev} removed from position {k + 1} of {len(old)}",
                    _field(f, k),
                    None,
                    field=f.abbrev,
                    **where,
                )
            else:
                f = new[k]
                if k == len(new) - 1:
                    place = f"appended at position {k + 1}"
                else:
                    place = (
                        f"inserted at position {k + 1} of {len(new)}, before {new[k + 1].abbrev}"
                    )
                self.emit(
                    "field_added",
                    "breaking",
                    "compatible",
                    f"{f.type_name} field {f.abbrev} {place}",
                    None,
                    _field(f, k),
                    field=f.abbrev,
                    **where,
                )

    def field(self, o: Field, n: Field, j: int, message: dict[str, object]) -> None:
        where = dict(message, field=n.abbrev)
        if o.abbrev != n.abbrev:
            self.emit(
                "field_renamed",
                "none",
                "breaking",
                f"{o.abbrev} -> {n.abbrev} ({n.type_name} at position {j + 1})",
                {"abbrev": o.abbrev, "type": o.type_name},
                {"abbrev": n.abbrev, "type": n.type_name},
                **where,
            )
        if o.type_name != n.type_name:
            self.emit(
                "field_type_changed",
                "breaking",
                "breaking",
                f"{o.type_name} -> {n.type_name}",
                {"type": o.type_name},
                {"type": n.type_name},
                **where,
            )
        elif n.type.is_inline:
            self.constraint(o, n, where)
        self.values(o, n, where)
        if (o.unit or "") != (n.unit or ""):
            detail = f"unit {_q(o.unit)} -> {_q(n.unit)}"
            self.emit(
                "unit_changed", "none", "none", detail, {"unit": o.unit}, {"unit": n.unit}, **where
            )
        ranges = [
            (label, a, b)
            for label, a, b in (("min", o.min, n.min), ("max", o.max, n.max))
            if not _same_number(a, b, n.type.is_integer)
        ]
        if ranges:
            self.emit(
                "range_changed",
                "none",
                "none",
                "; ".join(f"{label} {_q(a)} -> {_q(b)}" for label, a, b in ranges),
                {label: a for label, a, _ in ranges},
                {label: b for label, _, b in ranges},
                **where,
            )
        if not _same_number(o.value, n.value, n.type.is_integer):
            self.emit(
                "default_changed",
                "none",
                "compatible",
                f"default {_q(o.value)} -> {_q(n.value)}",
                {"value": o.value},
                {"value": n.value},
                **where,
            )
        if o.fixed != n.fixed:
            self.emit(
                "flags_changed",
                "none",
                "compatible",
                f"fixed {str(o.fixed).lower()} -> {str(n.fixed).lower()}",
                {"fixed": o.fixed},
                {"fixed": n.fixed},
                **where,
            )
        for label, a, b in (("name", o.name, n.name), ("note", o.note, n.note)):
            if _norm(a) != _norm(b):
                detail = f"{label} {_q(a)} -> {_q(b)}"
                self.emit("doc_changed", "none", "none", detail, {label: a}, {label: b}, **where)
        if _norm(o.description) != _norm(n.description):
            self.emit(
                "doc_changed",
                "none",
                "none",
                "description changed",
                {"description": o.description},
                {"description": n.description},
                **where,
            )

    def constraint(self, o: Field, n: Field, where: dict[str, object]) -> None:
        oi, ni = allowed_ids(self.old, o), allowed_ids(self.new, n)
        ot, nt = o.message_type or "any message", n.message_type or "any message"

        def names(spec: Spec, ids: Iterable[int]) -> str:
            return ", ".join(f"{spec.by_id[i].abbrev} ({i})" for i in ids)

        def side(f: Field, ids: tuple[int, ...] | None) -> Side:
            return {"message_type": f.message_type, "ids": None if ids is None else list(ids)}

        sides = side(o, oi), side(n, ni)

        if oi == ni:
            if ot != nt and self.renamed.get(ot) != nt:
                self.emit(
                    "inline_constraint_changed",
                    "none",
                    "breaking",
                    f"message-type {ot} -> {nt}, the same messages",
                    *sides,
                    **where,
                )
            return
        head = f"message-type {ot} -> {nt}" if ot != nt else f"message-type {nt}"
        if oi is None:
            assert ni is not None
            self.emit(
                "inline_constraint_changed",
                "breaking",
                "breaking",
                f"{head}: narrowed from any message to {names(self.new, ni)}",
                *sides,
                **where,
            )
            return
        if ni is None:
            self.emit(
                "inline_constraint_changed",
                "compatible",
                "compatible",
                f"{head}: widened to any message",
                *sides,
                **where,
            )
            return
        gone, came = sorted(set(oi) - set(ni)), sorted(set(ni) - set(oi))
        parts = ([f"no longer accepts {names(self.old, gone)}"] if gone else []) + (
            [f"now also accepts {names(self.new, came)}"] if came else []
        )
        if gone:
            wire: Impact = "breaking"
            api: Impact = "breaking"
        else:
            wire, api = "compatible", "compatible"
        detail = f"{head}: {'; '.join(parts)}"
        self.emit("inline_constraint_changed", wire, api, detail, *sides, **where)

    def values(self, o: Field, n: Field, where: dict[str, object]) -> None:
        ov, nv = o.values, n.values
        if ov is None and nv is None:
            return
        family = _family(nv if nv is not None else ov)
        if ov is not None and nv is not None and ov.kind != nv.kind:
            # enumeration <-> bitfield changes what a number means; special values
            # (a plain field's named numbers) becoming either, or back, does not
            meaning: Impact = "breaking" if {ov.kind, nv.kind} == {"enum", "bitfield"} else "none"
            self.emit(
                f"{family}_changed",
                meaning,
                "breaking",
                f"values {ov.kind} -> {nv.kind}",
                {"values": ov.kind},
                {"values": nv.kind},
                **where,
            )
        oref, nref = o.enum_def or o.bitfield_def, n.enum_def or n.bitfield_def
        if oref != nref or (ov is None) != (nv is None):
            self.emit(
                f"{family}_changed",
                "none",
                "breaking",
                f"values {_values_label(o)} -> {_values_label(n)}",
                {"values": _values_label(o)},
                {"values": _values_label(n)},
                **where,
            )
        elif oref is None and (o.prefix or "") != (n.prefix or ""):
            self.emit(
                f"{family}_changed",
                "none",
                "breaking",
                f"prefix {_q(o.prefix)} -> {_q(n.prefix)}",
                {"prefix": o.prefix},
                {"prefix": n.prefix},
                **where,
            )
        if oref is not None and oref == nref and ov is not None and nv is not None and ov.is_global:
            shared = self.global_values.get((_family(ov), oref))
            if shared is not None:
                for v in shared.items:
                    if not v.doc:
                        detail = f"{v.detail} (global {oref})"
                        self.emit(
                            v.kind, v.wire, v.api, detail, v.old, v.new, definition=oref, **where
                        )
                return
        values = _compare_values(ov.values if ov else (), nv.values if nv else (), family)
        for v in values.items:
            self.emit(v.kind, v.wire, v.api, v.detail, v.old, v.new, **where)


def _match(old: Sequence[T], new: Sequence[T], *keys: Callable[[T], object]) -> dict[int, int]:
    """Pair items of OLD with items of NEW: for each key in turn, each unpaired old item
    takes the first unpaired new item with the same key. Returns old index -> new index."""
    match: dict[int, int] = {}
    taken: set[int] = set()
    for key in keys:
        free: dict[object, list[int]] = {}
        for j, n in enumerate(new):
            if j not in taken:
                free.setdefault(key(n), []).append(j)
        for i, o in enumerate(old):
            js = free.get(key(o)) if i not in match else None
            if js:
                j = js.pop(0)
                match[i] = j
                taken.add(j)
    return dict(sorted(match.items()))


def _message(m: Message) -> Side:
    return {"abbrev": m.abbrev, "id": m.id, "name": m.name}


def _field(f: Field, position: int) -> Side:
    return {"abbrev": f.abbrev, "type": f.type_name, "position": position + 1}


def _definition(e: Enumeration) -> Side:
    return {"abbrev": e.abbrev, "name": e.name, "values": len(e.values)}


def _group(g: Group) -> Side:
    return {"abbrev": g.abbrev, "name": g.name, "members": list(g.members)}


def _names(items: Iterable[Unit | Flag | Category]) -> list[str]:
    return [x.name if isinstance(x, Category) else x.abbrev for x in items]


def _fields(m: Message) -> str:
    return f"{len(m.fields)} field{'' if len(m.fields) == 1 else 's'}"


def _values_label(f: Field) -> str:
    if f.enum_def:
        return f"enumeration {f.enum_def}"
    if f.bitfield_def:
        return f"bitfield {f.bitfield_def}"
    if f.values is None:
        return "none"
    return f"inline {f.values.kind}"


def _same_number(a: str | None, b: str | None, integer: bool) -> bool:
    if a is None or b is None:
        return a is None and b is None
    if a.strip() == b.strip():
        return True
    try:
        return parse_number(a, integer) == parse_number(b, integer)
    except ValueError:
        return False


def diff_specs(old: Spec, new: Spec) -> DiffResult:
    """Every change from OLD to NEW, classified, in a deterministic order."""
    return _Differ(old, new).run()


__all__ = [
    "FINGERPRINT_NOTE",
    "KINDS",
    "Change",
    "DiffResult",
    "Impact",
    "MessageStatus",
    "Scope",
    "Side",
    "SpecSummary",
    "diff_specs",
    "section_title",
    "status_of",
]
