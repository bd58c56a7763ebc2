"""The change model of `imcgen diff`: the closed set of change kinds, one change, and
the result of comparing two specs (what every format and the docs read).

The engine that finds the changes is `imcgen.diff.engine`; the formats are
`imcgen.diff.format`; the command line is `imcgen.commands.diff`.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Literal

from imcgen.spec.fingerprint import spec_fingerprint
from imcgen.spec.model import Spec

Impact = Literal["breaking", "compatible", "none"]
Scope = Literal["spec", "header", "footer", "enum", "bitfield", "group", "message"]
#: What one side of a change was: the name, id, abbrev, type, value... that apply.
Side = Mapping[str, object]

#: The closed set of change kinds: kind -> what it means and how it is classified
#: (`imcgen diff --list-kinds` prints this table).
KINDS: dict[str, str] = {
    "version_not_bumped": "wire-breaking changes exist but the version attribute is the same "
    "(wire breaking, api none)",
    "spec_doc_changed": "the spec's name, long name or description, or its lists of units, "
    "flags or categories changed (wire none, api none)",
    "sync_changed": "the synchronisation number of the header changed, e.g. 0xFE54 -> 0xFE55 "
    "for IMC 5.5: no packet of one spec is read by the other (wire breaking, api compatible: "
    "the generated SYNC constant changes value)",
    "header_changed": "a field of the packet header or footer was added, removed, moved, "
    "given another type or another fixed value (wire breaking, api breaking)",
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

#: What a wire fingerprint covers, said once in every format.
FINGERPRINT_NOTE = (
    "wire fingerprints cover the layout only: the sync number, the header, and each"
    " message's id, field order, wire types and inline constraints; enumeration and"
    " bitfield values are not in them and are compared and reported apart"
)


@dataclass(frozen=True)
class Change:
    """One change between OLD and NEW.

    `message`/`id` are NEW's abbrev and id (OLD's for a removed message); `field` is
    NEW's field abbrev (OLD's for a removed field); `definition` names the global
    enumeration, bitfield or group a change concerns, if any. `old` and `new` are
    what changed, on each side, as separate values (name, id, abbrev, type, value,
    as they apply; None for the side that has nothing, e.g. `old` of an addition);
    `detail` says the same in words."""

    kind: str
    wire: Impact
    api: Impact
    detail: str
    scope: Scope = "message"
    message: str | None = None
    id: int | None = None
    field: str | None = None
    definition: str | None = None
    old: Side | None = None
    new: Side | None = None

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
            "old": None if self.old is None else dict(self.old),
            "new": None if self.new is None else dict(self.new),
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
    sync: int = 0

    @classmethod
    def of(cls, spec: Spec) -> SpecSummary:
        return cls(
            spec.path,
            spec.name,
            spec.version,
            spec.md5,
            spec_fingerprint(spec),
            len(spec.messages),
            spec.sync,
        )

    def to_json(self) -> dict[str, object]:
        return {
            "path": self.path,
            "name": self.name,
            "version": self.version,
            "md5": self.md5,
            "sync": f"0x{self.sync:04X}",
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
            out.setdefault(section_title(c), []).append(c)
        return [(k, tuple(v)) for k, v in out.items()]

    def header_changes(self) -> tuple[Change, ...]:
        """The changes of the packet header and footer (the sync number included)."""
        return tuple(c for c in self.changes if c.scope in ("header", "footer"))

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
            "fingerprint_note": FINGERPRINT_NOTE,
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


def section_title(c: Change) -> str:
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
    "section_title",
    "status_of",
]
