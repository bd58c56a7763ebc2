"""`imcgen diff OLD NEW`: every change between two IMC.xml versions, classified.

Each change has a `kind` from the closed set in KINDS and two classifications:

- `wire`: `breaking` when bytes change meaning between builds of OLD and NEW (a
  field's type, order, removal or addition, a message removed or moved, an inline
  constraint narrowed, an enumeration or bitfield value removed or renumbered),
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

A global enumeration's or bitfield's changes are listed once under the definition
and again on every field that uses it in both specs (the documentation changes only
under the definition), so that each message shows everything that affects it. A
change to a message is listed on that message only, not again on the messages that
may carry it inline (their `fingerprint.message_closure_fingerprint` changes).

Broken specs. A file the loader cannot read exits 1 with its diagnostics. So does
a spec the checker rejects for a problem the other spec does not have. A problem
both specs share is an old bug the change did not touch (LSTS's files have such:
AcousticStatus UNSUPPORTED = 666 in a uint8_t, from 2019 to 2023), so it is printed
as a warning and the specs are compared; `--strict` exits 1 on it too, and
`--no-check` compares whatever the checker says.

Exit status: 0 when nothing is wire-breaking, 2 when something is, 1 when a spec is
broken as above (its diagnostics are printed as file:line) or on a usage error.
"""

from __future__ import annotations

import argparse
import json
import re
import sys
from collections.abc import Callable, Iterable, Sequence
from dataclasses import dataclass, field, replace
from typing import Literal, NoReturn, TypeVar

from .check import check_spec
from .diagnostics import Diagnostic, SpecError
from .fingerprint import allowed_ids, spec_fingerprint
from .model import Category, Enumeration, Field, Flag, Group, Message, Spec, Unit, Value
from .spec import parse

T = TypeVar("T")
Impact = Literal["breaking", "compatible", "none"]
Scope = Literal["spec", "header", "footer", "enum", "bitfield", "group", "message"]

#: The closed set of change kinds: kind -> what it means and how it is classified
#: (`imcgen diff --list-kinds` prints this table).
KINDS: dict[str, str] = {
    "version_not_bumped": "wire-breaking changes exist but the version attribute is the same "
    "(wire breaking, api none)",
    "spec_doc_changed": "the spec's name, long name or description, or its lists of units, "
    "flags or categories changed (wire none, api none)",
    "header_changed": "the packet header or footer layout changed (wire breaking, api breaking)",
    "message_added": "a message id new in NEW (wire compatible, api compatible; "
    "wire breaking when the id belonged to another message in OLD)",
    "message_removed": "a message of OLD is gone (wire breaking, api breaking)",
    "message_renamed": "same id, new abbrev (wire none, api breaking)",
    "message_id_changed": "same abbrev, new id (wire breaking, api compatible)",
    "field_added": "a field inserted or appended (wire breaking: new decoders reject "
    "old packets; api compatible)",
    "field_removed": "a field removed (wire breaking, api breaking)",
    "field_renamed": "same position and wire type, new abbrev (wire none, api breaking)",
    "field_type_changed": "a field's wire type changed (wire breaking, api breaking)",
    "fields_reordered": "fields present in both specs are in another order "
    "(wire breaking, api none)",
    "inline_constraint_changed": "the messages an inline field may hold changed: narrowed "
    "(wire breaking, api breaking), widened (wire compatible, api compatible), or "
    "named differently with the same messages (wire none, api breaking)",
    "enum_added": "a global enumeration added (wire none, api compatible)",
    "enum_removed": "a global enumeration removed (wire none, api breaking)",
    "enum_changed": "an enumeration's prefix, the global definition a field uses, or "
    "whether a field has values changed (wire none, api breaking; wire breaking when a "
    "field's values turn from an enumeration into a bitfield or back)",
    "enum_value_added": "a value added to an enumeration (wire compatible, api compatible)",
    "enum_value_removed": "a value removed from an enumeration (wire breaking, api breaking)",
    "enum_value_changed": "a value renumbered, same abbrev (wire breaking, api compatible), "
    "or renamed, same id (wire none, api breaking)",
    "bitfield_added": "a global bitfield added (wire none, api compatible)",
    "bitfield_removed": "a global bitfield removed (wire none, api breaking)",
    "bitfield_changed": "as enum_changed, for a bitfield",
    "bitfield_value_added": "a bit added to a bitfield (wire compatible, api compatible)",
    "bitfield_value_removed": "a bit removed from a bitfield (wire breaking, api breaking)",
    "bitfield_value_changed": "a bit moved, same abbrev (wire breaking, api compatible), "
    "or renamed, same bit (wire none, api breaking)",
    "group_added": "a message group added (wire none, api compatible)",
    "group_removed": "a message group removed (wire none, api breaking)",
    "group_changed": "a message group's members changed (wire none here: each field that "
    "uses the group reports inline_constraint_changed; api compatible when members were "
    "only added, breaking otherwise)",
    "unit_changed": "a field's unit changed (wire none, api none)",
    "range_changed": "a field's min or max changed (wire none, api none)",
    "default_changed": "a field's default value changed (wire none, api compatible)",
    "flags_changed": "a message's flags (deprecated, periodic), its stable attribute or a "
    "field's fixed attribute changed (wire none, api compatible)",
    "category_changed": "a message's category changed (wire none, api none)",
    "doc_changed": "a name, description, note, source or used-by text changed "
    "(wire none, api none)",
}


@dataclass(frozen=True)
class Change:
    """One change between OLD and NEW.

    `message`/`id` are NEW's abbrev and id (OLD's for a removed message); `field` is
    NEW's field abbrev (OLD's for a removed field); `definition` names the global
    enumeration, bitfield or group a change concerns, if any."""

    kind: str
    wire: Impact
    api: Impact
    detail: str
    scope: Scope = "message"
    message: str | None = None
    id: int | None = None
    field: str | None = None
    definition: str | None = None

    def to_json(self) -> dict[str, object]:
        return {
            "kind": self.kind,
            "scope": self.scope,
            "message": self.message,
            "id": self.id,
            "field": self.field,
            "definition": self.definition,
            "wire": self.wire,
            "api": self.api,
            "detail": self.detail,
        }


@dataclass(frozen=True)
class SpecSummary:
    path: str
    name: str
    version: str
    md5: str
    fingerprint: str
    messages: int

    @classmethod
    def of(cls, spec: Spec) -> SpecSummary:
        return cls(
            spec.path, spec.name, spec.version, spec.md5, spec_fingerprint(spec), len(spec.messages)
        )

    def to_json(self) -> dict[str, object]:
        return {
            "path": self.path,
            "name": self.name,
            "version": self.version,
            "md5": self.md5,
            "fingerprint": self.fingerprint,
            "messages": self.messages,
        }


#: What `DiffResult.message_status` says about one message.
MessageStatus = Literal["added", "removed", "wire-breaking", "compatible", "api-only", "docs-only"]


@dataclass(frozen=True)
class DiffResult:
    old: SpecSummary
    new: SpecSummary
    changes: tuple[Change, ...]
    #: (OLD id, NEW id) of every message present in both, by NEW id: what the docs
    #: put side by side (a renamed or moved message included)
    pairs: tuple[tuple[int, int], ...] = ()

    def old_id(self, new_id: int) -> int | None:
        """The id in OLD of NEW's message `new_id`; None for an added message."""
        for o, n in self.pairs:
            if n == new_id:
                return o
        return None

    @property
    def wire_breaking(self) -> bool:
        return any(c.wire == "breaking" for c in self.changes)

    @property
    def api_breaking(self) -> bool:
        return any(c.api == "breaking" for c in self.changes)

    @property
    def version_bumped(self) -> bool:
        return self.old.version != self.new.version

    @property
    def exit_status(self) -> int:
        return 2 if self.wire_breaking else 0

    def count(self, axis: Literal["wire", "api"], impact: Impact) -> int:
        return sum(1 for c in self.changes if getattr(c, axis) == impact)

    def sections(self) -> list[tuple[str, tuple[Change, ...]]]:
        """Changes grouped for display, in order: the spec, the header, global
        definitions, then messages by id. Titles like "Message 461 StationKeeping"."""
        out: dict[str, list[Change]] = {}
        for c in self.changes:
            out.setdefault(_section_title(c), []).append(c)
        return [(k, tuple(v)) for k, v in out.items()]

    def messages(self) -> dict[tuple[int, str], tuple[Change, ...]]:
        """Changes of each message that has any, by (id, abbrev), in id order."""
        out: dict[tuple[int, str], list[Change]] = {}
        for c in self.changes:
            if c.scope == "message" and c.id is not None and c.message is not None:
                out.setdefault((c.id, c.message), []).append(c)
        return {k: tuple(v) for k, v in out.items()}

    def message_status(self, ident: int) -> MessageStatus | None:
        """How a message (NEW's id; OLD's for a removed one) changed, for the docs:
        None when it did not change at all."""
        changes = [c for c in self.changes if c.scope == "message" and c.id == ident]
        return status_of(changes)

    def to_json(self) -> dict[str, object]:
        return {
            "old": self.old.to_json(),
            "new": self.new.to_json(),
            "changes": [c.to_json() for c in self.changes],
            "wire_breaking": self.wire_breaking,
            "api_breaking": self.api_breaking,
            "version_bumped": self.version_bumped,
            "counts": {
                axis: {
                    impact: self.count(axis, impact)
                    for impact in ("breaking", "compatible", "none")
                }
                for axis in ("wire", "api")
            },
        }


def status_of(changes: Sequence[Change]) -> MessageStatus | None:
    kinds = {c.kind for c in changes}
    if not changes:
        return None
    if "message_added" in kinds:
        return "added"
    if "message_removed" in kinds:
        return "removed"
    if any(c.wire == "breaking" for c in changes):
        return "wire-breaking"
    if any(c.wire == "compatible" for c in changes):
        return "compatible"
    if any(c.api != "none" for c in changes):
        return "api-only"
    return "docs-only"


def _section_title(c: Change) -> str:
    if c.scope == "spec":
        return "Spec"
    if c.scope in ("header", "footer"):
        return c.scope.capitalize()
    if c.scope == "enum":
        return f"Enumeration {c.definition}"
    if c.scope == "bitfield":
        return f"Bitfield {c.definition}"
    if c.scope == "group":
        return f"Message group {c.definition}"
    return f"Message {c.id} {c.message}"


# -- comparing ---------------------------------------------------------------------


def _norm(text: str | None) -> str:
    """Text as it reads: whitespace runs (reflowed lines, indentation) do not count."""
    return " ".join((text or "").split())


def _q(text: str | None) -> str:
    return "(none)" if text is None else repr(text)


@dataclass
class _Values:
    """A list of value changes of one enumeration or bitfield, before placement."""

    family: Literal["enum", "bitfield"]
    #: (kind, wire, api, detail, whether it is documentation only)
    items: list[tuple[str, Impact, Impact, str, bool]] = field(default_factory=list)


def _compare_values(
    old: tuple[Value, ...], new: tuple[Value, ...], family: Literal["enum", "bitfield"]
) -> _Values:
    """The changes from OLD's values to NEW's, in value order."""
    word = "bit" if family == "bitfield" else "value"
    events: list[tuple[int, int, str, Impact, Impact, str, bool]] = []

    def event(at: Value, change: str, wire: Impact, api: Impact, detail: str) -> None:
        doc = change == "doc"
        kind = "doc_changed" if doc else f"{family}_value_{change}"
        events.append((at.id, 1 if doc else 0, kind, wire, api, f"{word} {detail}", doc))

    match = _match(old, new, lambda v: (v.abbrev, v.id), lambda v: v.abbrev, lambda v: v.id)
    for i, j in match.items():
        o, n = old[i], new[j]
        if o.id != n.id:
            detail = f"{n.abbrev} renumbered: {o.id_text} -> {n.id_text}"
            event(n, "changed", "breaking", "compatible", detail)
        if o.abbrev != n.abbrev:
            detail = f"{n.id_text} renamed: {o.abbrev} -> {n.abbrev}"
            event(n, "changed", "none", "breaking", detail)
        if _norm(o.name) != _norm(n.name):
            event(n, "doc", "none", "none", f"{n.abbrev}: name {_q(o.name)} -> {_q(n.name)}")
        if _norm(o.description) != _norm(n.description):
            event(n, "doc", "none", "none", f"{n.abbrev}: description changed")
    for i, v in enumerate(old):
        if i not in match:
            event(v, "removed", "breaking", "breaking", f"{v.id_text} {v.abbrev} removed")
    taken = set(match.values())
    for j, v in enumerate(new):
        if j not in taken:
            event(v, "added", "compatible", "compatible", f"{v.id_text} {v.abbrev} added")
    out = _Values(family)
    for _, _, kind, wire, api, detail, doc in sorted(events, key=lambda e: (e[0], e[1])):
        out.items.append((kind, wire, api, detail, doc))
    return out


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

    def emit(self, kind: str, wire: Impact, api: Impact, detail: str, **where: object) -> None:
        assert kind in KINDS, kind
        self.changes.append(Change(kind, wire, api, detail, **where))  # type: ignore[arg-type]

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
                self.emit("spec_doc_changed", "none", "none", text, scope="spec")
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
                    "spec_doc_changed", "none", "none", f"{label} {'; '.join(parts)}", scope="spec"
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
                ),
                *changes,
            ]
        return DiffResult(SpecSummary.of(old), SpecSummary.of(new), tuple(changes), matched)

    def header(self, scope: Scope, old: tuple[Field, ...], new: tuple[Field, ...]) -> None:
        ot, nt = [f.type_name for f in old], [f.type_name for f in new]
        if ot != nt:
            self.emit(
                "header_changed",
                "breaking",
                "breaking",
                f"{scope} types {' '.join(ot)} -> {' '.join(nt)}",
                scope=scope,
            )
        elif [f.abbrev for f in old] != [f.abbrev for f in new]:
            self.emit(
                "doc_changed",
                "none",
                "none",
                f"{scope} field names {', '.join(f.abbrev for f in old)} -> "
                f"{', '.join(f.abbrev for f in new)}",
                scope=scope,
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
                    **where,
                )
                continue
            if n is None and o is not None:
                self.emit(
                    f"{family}_removed", "none", "breaking", f"{word} {abbrev} removed", **where
                )
                continue
            assert o is not None and n is not None
            if (o.prefix or "") != (n.prefix or ""):
                self.emit(
                    f"{family}_changed",
                    "none",
                    "breaking",
                    f"prefix {_q(o.prefix)} -> {_q(n.prefix)}",
                    **where,
                )
            if _norm(o.name) != _norm(n.name):
                self.emit(
                    "doc_changed", "none", "none", f"name {_q(o.name)} -> {_q(n.name)}", **where
                )
            if _norm(o.description) != _norm(n.description):
                self.emit("doc_changed", "none", "none", "description changed", **where)
            values = _compare_values(o.values, n.values, family)
            self.global_values[(family, abbrev)] = values
            for kind, wire, api, detail, _doc in values.items:
                self.emit(kind, wire, api, detail, **where)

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
                    **where,
                )
                continue
            if n is None and o is not None:
                self.emit("group_removed", "none", "breaking", f"group {abbrev} removed", **where)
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
                    **where,
                )
            if _norm(o.name) != _norm(n.name):
                self.emit(
                    "doc_changed", "none", "none", f"name {_q(o.name)} -> {_q(n.name)}", **where
                )
            if _norm(o.description) != _norm(n.description):
                self.emit("doc_changed", "none", "none", "description changed", **where)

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
                self.emit("message_added", wire, "compatible", detail, message=m.abbrev, id=m.id)

    def message(self, o: Message, n: Message) -> None:
        where: dict[str, object] = {"message": n.abbrev, "id": n.id}
        if o.abbrev != n.abbrev:
            self.emit("message_renamed", "none", "breaking", f"{o.abbrev} -> {n.abbrev}", **where)
        if o.id != n.id:
            self.emit(
                "message_id_changed", "breaking", "compatible", f"id {o.id} -> {n.id}", **where
            )
        if _norm(o.name) != _norm(n.name):
            self.emit("doc_changed", "none", "none", f"name {_q(o.name)} -> {_q(n.name)}", **where)
        if _norm(o.description) != _norm(n.description):
            self.emit("doc_changed", "none", "none", "description changed", **where)
        for attr, label in (("source", "source"), ("used_by", "used-by")):
            a, b = getattr(o, attr), getattr(n, attr)
            if (a or "") != (b or ""):
                self.emit("doc_changed", "none", "none", f"{label} {_q(a)} -> {_q(b)}", **where)
        if (o.category or "") != (n.category or ""):
            self.emit(
                "category_changed", "none", "none", f"{_q(o.category)} -> {_q(n.category)}", **where
            )
        gone, came = sorted(set(o.flags) - set(n.flags)), sorted(set(n.flags) - set(o.flags))
        if gone or came:
            parts = [f"+{x}" for x in came] + [f"-{x}" for x in gone]
            self.emit("flags_changed", "none", "compatible", f"flags {' '.join(parts)}", **where)
        if o.stable != n.stable:
            self.emit(
                "flags_changed",
                "none",
                "compatible",
                f"stable {str(o.stable).lower()} -> {str(n.stable).lower()}",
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
            self.emit("fields_reordered", "breaking", "none", f"order {before} -> {after}", **where)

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
                **where,
            )
        if o.type_name != n.type_name:
            self.emit(
                "field_type_changed",
                "breaking",
                "breaking",
                f"{o.type_name} -> {n.type_name}",
                **where,
            )
        elif n.type.is_inline:
            self.constraint(o, n, where)
        self.values(o, n, where)
        if (o.unit or "") != (n.unit or ""):
            self.emit("unit_changed", "none", "none", f"unit {_q(o.unit)} -> {_q(n.unit)}", **where)
        ranges = [
            f"{label} {_q(a)} -> {_q(b)}"
            for label, a, b in (("min", o.min, n.min), ("max", o.max, n.max))
            if not _same_number(a, b, n.type.is_integer)
        ]
        if ranges:
            self.emit("range_changed", "none", "none", "; ".join(ranges), **where)
        if not _same_number(o.value, n.value, n.type.is_integer):
            self.emit(
                "default_changed",
                "none",
                "compatible",
                f"default {_q(o.value)} -> {_q(n.value)}",
                **where,
            )
        if o.fixed != n.fixed:
            self.emit(
                "flags_changed",
                "none",
                "compatible",
                f"fixed {str(o.fixed).lower()} -> {str(n.fixed).lower()}",
                **where,
            )
        for label, a, b in (("name", o.name, n.name), ("note", o.note, n.note)):
            if _norm(a) != _norm(b):
                self.emit("doc_changed", "none", "none", f"{label} {_q(a)} -> {_q(b)}", **where)
        if _norm(o.description) != _norm(n.description):
            self.emit("doc_changed", "none", "none", "description changed", **where)

    def constraint(self, o: Field, n: Field, where: dict[str, object]) -> None:
        oi, ni = allowed_ids(self.old, o), allowed_ids(self.new, n)
        ot, nt = o.message_type or "any message", n.message_type or "any message"

        def names(spec: Spec, ids: Iterable[int]) -> str:
            return ", ".join(f"{spec.by_id[i].abbrev} ({i})" for i in ids)

        if oi == ni:
            if ot != nt and self.renamed.get(ot) != nt:
                self.emit(
                    "inline_constraint_changed",
                    "none",
                    "breaking",
                    f"message-type {ot} -> {nt}, the same messages",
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
                **where,
            )
            return
        if ni is None:
            self.emit(
                "inline_constraint_changed",
                "compatible",
                "compatible",
                f"{head}: widened to any message",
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
        self.emit("inline_constraint_changed", wire, api, f"{head}: {'; '.join(parts)}", **where)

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
                f"{family}_changed", meaning, "breaking", f"values {ov.kind} -> {nv.kind}", **where
            )
        oref, nref = o.enum_def or o.bitfield_def, n.enum_def or n.bitfield_def
        if oref != nref or (ov is None) != (nv is None):
            self.emit(
                f"{family}_changed",
                "none",
                "breaking",
                f"values {_values_label(o)} -> {_values_label(n)}",
                **where,
            )
        elif oref is None and (o.prefix or "") != (n.prefix or ""):
            self.emit(
                f"{family}_changed",
                "none",
                "breaking",
                f"prefix {_q(o.prefix)} -> {_q(n.prefix)}",
                **where,
            )
        if oref is not None and oref == nref and ov is not None and nv is not None and ov.is_global:
            shared = self.global_values.get((_family(ov), oref))
            if shared is not None:
                for kind, wire, api, detail, doc in shared.items:
                    if not doc:
                        self.emit(
                            kind, wire, api, f"{detail} (global {oref})", definition=oref, **where
                        )
                return
        values = _compare_values(ov.values if ov else (), nv.values if nv else (), family)
        for kind, wire, api, detail, _doc in values.items:
            self.emit(kind, wire, api, detail, **where)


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
    from .model import parse_number

    try:
        return parse_number(a, integer) == parse_number(b, integer)
    except ValueError:
        return False


def diff_specs(old: Spec, new: Spec) -> DiffResult:
    """Every change from OLD to NEW, classified, in a deterministic order."""
    return _Differ(old, new).run()


# -- output ------------------------------------------------------------------------


def summary_line(r: DiffResult) -> str:
    n = len(r.changes)
    verdict = "WIRE-BREAKING" if r.wire_breaking else "wire-compatible" if n else "no changes"
    old = f"{r.old.name} {r.old.version}".strip()
    new = f"{r.new.name} {r.new.version}".strip()
    counts = (
        f"{n} change{'s' if n != 1 else ''}: {r.count('wire', 'breaking')} wire-breaking, "
        f"{r.count('wire', 'compatible')} wire-compatible, {r.count('api', 'breaking')} API-breaking"
    )
    version = "version bumped" if r.version_bumped else "version not bumped"
    return (
        f"{verdict}: {old} -> {new}: {counts}; {version}; "
        f"fingerprint {r.old.fingerprint} -> {r.new.fingerprint}"
    )


def format_text(r: DiffResult) -> str:
    lines = [summary_line(r)]
    for title, changes in r.sections():
        lines.append("")
        status = status_of(changes) if changes[0].scope == "message" else None
        lines.append(f"{title}" + (f"  [{status}]" if status else ""))
        rows = [
            (c.kind, c.field or "", f"wire {c.wire}", f"api {c.api}", c.detail) for c in changes
        ]
        widths = [max(len(row[k]) for row in rows) for k in range(4)]
        for row in rows:
            cells = [row[k].ljust(widths[k]) for k in range(4)] + [row[4]]
            lines.append("  " + "  ".join(cells).rstrip())
    return "\n".join(lines) + "\n"


def _md_cell(text: str) -> str:
    return text.replace("\\", "\\\\").replace("|", "\\|").replace("\n", " ")


def format_md(r: DiffResult) -> str:
    old, new = r.old, r.new
    lines = [
        f"# {old.name} {old.version} -> {new.name} {new.version}",
        "",
        f"**{_md_cell(summary_line(r))}**",
        "",
        "| | old | new |",
        "| --- | --- | --- |",
        f"| file | `{_md_cell(old.path)}` | `{_md_cell(new.path)}` |",
        f"| version | {_md_cell(old.version)} | {_md_cell(new.version)} |",
        f"| md5 | `{old.md5}` | `{new.md5}` |",
        f"| wire fingerprint | `{old.fingerprint}` | `{new.fingerprint}` |",
        f"| messages | {old.messages} | {new.messages} |",
    ]
    for title, changes in r.sections():
        status = status_of(changes) if changes[0].scope == "message" else None
        lines += ["", f"## {title}" + (f" ({status})" if status else ""), ""]
        lines += ["| kind | field | wire | api | detail |", "| --- | --- | --- | --- | --- |"]
        for c in changes:
            field_cell = f"`{_md_cell(c.field)}`" if c.field else ""
            lines.append(f"| {c.kind} | {field_cell} | {c.wire} | {c.api} | {_md_cell(c.detail)} |")
    return "\n".join(lines) + "\n"


def format_json(r: DiffResult) -> str:
    return json.dumps(r.to_json(), indent=2, ensure_ascii=False) + "\n"


FORMATS: dict[str, Callable[[DiffResult], str]] = {
    "text": format_text,
    "md": format_md,
    "json": format_json,
}


# -- command line ------------------------------------------------------------------


def add_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument("old", metavar="OLD", nargs="?", help="the IMC.xml before the change")
    p.add_argument("new", metavar="NEW", nargs="?", help="the IMC.xml after the change")
    p.add_argument(
        "--format",
        choices=sorted(FORMATS),
        default="text",
        help="text (default; grouped by message), md (Markdown tables) or json",
    )
    checks = p.add_mutually_exclusive_group()
    checks.add_argument(
        "--strict",
        action="store_true",
        help="exit 1 on any error `imcgen check` finds in either spec, even one both share",
    )
    checks.add_argument(
        "--no-check",
        action="store_true",
        help="compare specs whatever `imcgen check` says of them (its errors are printed "
        "as warnings); a file the loader cannot read still exits 1",
    )
    p.add_argument(
        "--list-kinds",
        action="store_true",
        help="print every kind of change with its wire and API classes, and exit",
    )
    p.epilog = (
        "Exit status: 0 when nothing is wire-breaking, 2 when something is, 1 on a "
        "broken spec (one the loader cannot read, or a checker error only one of the two "
        "specs has) or a usage error. `imcgen diff --list-kinds` lists every kind of change."
    )

    def usage_error(message: str) -> NoReturn:  # exit 1, not argparse's 2 (2 means breaking)
        p.print_usage(sys.stderr)
        print(f"{p.prog}: error: {message}", file=sys.stderr)
        raise SystemExit(1)

    p.error = usage_error  # type: ignore[method-assign]

    # argparse hands arguments a subcommand does not know to the top-level parser,
    # which exits 2; claim them here so that they too exit 1
    parse_known = p.parse_known_args

    def parse_known_args(
        args: Sequence[str] | None = None, namespace: argparse.Namespace | None = None
    ) -> tuple[argparse.Namespace, list[str]]:
        ns, extras = parse_known(args, namespace)
        if extras:
            usage_error(f"unrecognized arguments: {' '.join(extras)}")
        return ns, extras

    p.parse_known_args = parse_known_args  # type: ignore[method-assign,assignment]


CheckMode = Literal["strict", "shared", "off"]


def _problem(d: Diagnostic) -> str:
    """A checker error as it reads in either spec: without its line numbers."""
    return re.sub(r"\bline \d+", "line N", d.message)


def load_pair(old_path: str, new_path: str, check: CheckMode = "shared") -> tuple[Spec, Spec]:
    """Load and check both specs; raise SpecError with the diagnostics that stop the diff.

    The loader's errors (a file that is not a readable spec) always stop it. The
    checker's errors stop it with check="strict"; with "shared" (the default) only
    those that one spec has and the other has not: a problem both specs share (an
    old bug the change did not touch) is printed as a warning and the specs are
    compared; with "off" every checker error is printed as a warning."""
    specs: list[Spec] = []
    fatal: list[Diagnostic] = []
    checked: list[list[Diagnostic]] = []
    for path in (old_path, new_path):
        spec, diagnostics = parse(path)
        errors = [d for d in diagnostics if d.severity == "error"]
        if spec is None or errors:
            fatal.extend(errors)
            continue
        specs.append(spec)
        checked.append([d for d in check_spec(spec) if d.severity == "error"])
    if fatal:
        raise SpecError(sorted(fatal))
    old_problems, new_problems = ({_problem(d) for d in ds} for ds in checked)
    shared = old_problems & new_problems
    stop = [
        d
        for ds in checked
        for d in ds
        if check == "strict" or (check == "shared" and _problem(d) not in shared)
    ]
    if stop:
        raise SpecError(sorted(d for ds in checked for d in ds))
    warned = [d for ds in checked for d in ds]
    for d in sorted(warned):
        print(replace(d, severity="warning"), file=sys.stderr)
    if warned:
        why = "both specs have them" if check == "shared" else "--no-check"
        print(
            f"imcgen diff: {len(warned)} checker error(s) shown as warnings ({why});"
            " compared anyway (--strict refuses)",
            file=sys.stderr,
        )
    return specs[0], specs[1]


def _write(text: str) -> None:
    """UTF-8 on stdout whatever the locale says (names and details may be non-ASCII)."""
    buffer = getattr(sys.stdout, "buffer", None)
    if buffer is None:
        sys.stdout.write(text)
        return
    sys.stdout.flush()
    buffer.write(text.encode("utf-8"))
    buffer.flush()


def format_kinds() -> str:
    width = max(len(k) for k in KINDS)
    return "".join(f"{kind.ljust(width)}  {text}\n" for kind, text in KINDS.items())


def run(args: argparse.Namespace) -> int:
    if args.list_kinds:
        _write(format_kinds())
        return 0
    if args.old is None or args.new is None:
        print("imcgen diff: error: OLD and NEW are required (or --list-kinds)", file=sys.stderr)
        return 1
    mode: CheckMode = "strict" if args.strict else "off" if args.no_check else "shared"
    old, new = load_pair(args.old, args.new, mode)
    result = diff_specs(old, new)
    _write(FORMATS[args.format](result))
    return result.exit_status


__all__ = [
    "KINDS",
    "Change",
    "CheckMode",
    "DiffResult",
    "SpecSummary",
    "add_arguments",
    "diff_specs",
    "format_json",
    "format_md",
    "format_text",
    "load_pair",
    "run",
    "status_of",
    "summary_line",
]
