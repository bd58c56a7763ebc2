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

from typing import Literal

from imcgen.diff.common import (
    _compare_values,
    _definition,
    _group,
    _match,
    _names,
    _norm,
    _q,
    _same_number,
)
from imcgen.diff.messages import MessageDiffer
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
from imcgen.spec.model import (
    Enumeration,
    Field,
    Group,
    Spec,
)


class _Differ(MessageDiffer):
    """The whole spec: its documentation, header and footer, definitions and groups; the
    messages are MessageDiffer's."""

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
