"""What the two halves of the diff engine share: the differ's state and its two ways of
recording a change (``_Base.emit``, ``_Base.docs``), the comparison of enumeration and
bitfield values, and the small functions that describe a side of a change."""

from __future__ import annotations

from collections.abc import Callable, Iterable, Mapping, Sequence
from dataclasses import dataclass, field
from typing import Literal, TypeVar

from imcgen.diff.model import (
    KINDS,
    Change,
    Impact,
    Side,
)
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


class _Base:
    """The differ's state (the two specs, the changes so far) and how a change is recorded."""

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
