"""The message half of the diff engine: messages paired by id and abbrev, then each
message's fields, inline constraints and values (see ``imcgen.diff.engine`` for the rules)."""

from __future__ import annotations

from collections.abc import Iterable

from imcgen.diff.common import (
    _Base,
    _compare_values,
    _family,
    _field,
    _fields,
    _match,
    _message,
    _norm,
    _q,
    _same_number,
    _values_label,
)
from imcgen.diff.model import (
    Impact,
    Side,
)
from imcgen.spec.fingerprint import allowed_ids
from imcgen.spec.model import (
    Field,
    Message,
    Spec,
)


class MessageDiffer(_Base):
    """Messages, fields, inline constraints and values."""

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
