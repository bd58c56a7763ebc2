"""Loader: IMC.xml to the model, keeping the source line of every element.

`load(path)` returns the model or raises SpecError with every diagnostic found.
`parse(path)` returns (model or None, diagnostics) for the checker, which adds its
own rules on top.

The loader never trusts its input: a path that is not a readable regular file, a
file over MAX_SPEC_BYTES, malformed XML, a DTD (so no entity can expand, internal
or external), a wrong root element, missing or non-integer attributes all become
diagnostics, never exceptions; so do an empty required attribute, a `fixed` or
`stable` that is neither true nor false, and a chain of inline messages too deep to
size. Attributes and child elements IMC.xml does not have are warned about (a
misspelt `enum_def` would otherwise be dropped silently); `<groups>` (IMC's old
id ranges, `<group abbrev min max>`) is known and ignored.

Two things the loader mends, with a warning each (DUNE builds such specs):

- a numeric attribute (`min`, `max`, `value`, a value's `id`) wrapped in invisible
  Unicode format characters (category Cf, e.g. U+202A/U+202C, which an editor's
  bidi handling left in IMC 5.4.8..5.4.10): they are stripped;
- an enumeration, bitfield or special value whose id does not fit the field's
  integer type (for a global definition: the widest field it types) is kept apart,
  in `Enumeration.unfit`, out of `values`, so that no backend generates a constant
  its type cannot hold (the checker warns about each).

What the loader reports and what the checker (`imcgen.spec.check`) reports do not
overlap. The loader reports what it cannot read: a message whose `id` is missing,
not an integer or negative gets `UNREAD_ID` (-1), and the checker does not report
that message's id again. Values whose `id` cannot be read are left out.
"""

from __future__ import annotations

import hashlib
import textwrap
import unicodedata
from pathlib import Path
from typing import TYPE_CHECKING

from imcgen.spec.diagnostics import Diagnostic, SpecError
from imcgen.spec.model import (
    UNREAD_ID,
    WIRE_TYPES,
    Category,
    Enumeration,
    Field,
    Flag,
    Group,
    Message,
    Spec,
    TypeDecl,
    Unit,
    Value,
    ValuesKind,
    WireType,
    inline_min_sizes,
)
from imcgen.spec.source import MAX_SPEC_BYTES, Unreadable, gunzip, read_spec_file

if TYPE_CHECKING:
    from lxml.etree import _Element

#: The attributes IMC.xml gives each element; anything else gets a warning.
_KNOWN_ATTRIBUTES: dict[str, frozenset[str]] = {
    "messages": frozenset({"name", "long-name", "version"}),
    "type": frozenset({"name", "size"}),
    "unit": frozenset({"abbrev", "name"}),
    "flag": frozenset({"abbrev", "name"}),
    "category": frozenset({"name"}),
    "def": frozenset({"abbrev", "name", "prefix"}),
    "value": frozenset({"id", "abbrev", "name"}),
    "message-group": frozenset({"abbrev", "name"}),
    "group": frozenset({"abbrev", "name", "min", "max"}),
    "message-type": frozenset({"abbrev"}),
    "message": frozenset(
        {"id", "name", "abbrev", "category", "source", "flags", "used-by", "stable"}
    ),
    "field": frozenset(
        {
            "name",
            "abbrev",
            "type",
            "unit",
            "min",
            "max",
            "value",
            "fixed",
            "prefix",
            "enum-def",
            "bitfield-def",
            "message-type",
            "note",
        }
    ),
}

#: The child elements IMC.xml gives each element.
_KNOWN_CHILDREN: dict[str, frozenset[str]] = {
    "messages": frozenset(
        {
            "description",
            "types",
            "serialization",
            "units",
            "flags",
            "categories",
            "enumerations",
            "bitfields",
            "message-groups",
            "groups",
            "header",
            "footer",
            "message",
        }
    ),
    "types": frozenset({"description", "type"}),
    "serialization": frozenset({"description", "type"}),
    "type": frozenset({"description"}),
    "units": frozenset({"description", "unit"}),
    "unit": frozenset({"description"}),
    "flags": frozenset({"description", "flag"}),
    "flag": frozenset({"description"}),
    "categories": frozenset({"description", "category"}),
    "category": frozenset({"description"}),
    "enumerations": frozenset({"description", "def"}),
    "bitfields": frozenset({"description", "def"}),
    "def": frozenset({"description", "value"}),
    "value": frozenset({"description"}),
    "message-groups": frozenset({"description", "message-group"}),
    "message-group": frozenset({"description", "message-type"}),
    "message-type": frozenset(),
    "groups": frozenset({"description", "group"}),
    "group": frozenset({"description"}),
    "header": frozenset({"description", "field"}),
    "footer": frozenset({"description", "field"}),
    "message": frozenset({"description", "field"}),
    "field": frozenset({"description", "value"}),
    "description": frozenset(),
}

_XSI = "{http://www.w3.org/2001/XMLSchema-instance}"


def _text(el: _Element | None) -> str:
    if el is None:
        return ""
    return textwrap.dedent("".join(el.itertext())).strip()


def _line(el: _Element) -> int:
    return int(el.sourceline or 0)


class _Loader:
    def __init__(self, path: str) -> None:
        self.path = path
        self.diags: list[Diagnostic] = []

    def error(self, el: _Element | int, message: str) -> None:
        line = el if isinstance(el, int) else _line(el)
        self.diags.append(Diagnostic(self.path, line, message))

    def warning(self, el: _Element, message: str, rule: str) -> None:
        self.diags.append(Diagnostic(self.path, _line(el), message, "warning", rule))

    def number(self, el: _Element, attr: str, what: str) -> str | None:
        """A numeric attribute's text, stripped of invisible format characters
        (with a warning): the checker reads what is left."""
        raw: str | None = el.get(attr)
        if raw is None:
            return None
        found = sorted({c for c in raw if unicodedata.category(c) == "Cf"})
        if not found:
            return raw
        kept = "".join(c for c in raw if unicodedata.category(c) != "Cf")
        names = ", ".join(f"U+{ord(c):04X}" for c in found)
        self.warning(
            el,
            f"{what}: {attr} {raw!r} holds invisible format characters ({names});"
            f" stripped, read as {kept.strip()!r}",
            "format-characters",
        )
        return kept

    def vocabulary(self, root: _Element) -> None:
        """Warn about attributes and child elements that IMC.xml does not have."""
        for el in root.iter():
            if not isinstance(el.tag, str):
                continue  # processing instructions
            # a <message-type> in a group has an abbrev; `description` holds free text
            known_attrs = _KNOWN_ATTRIBUTES.get(el.tag)
            if known_attrs is not None:
                for name in el.attrib:
                    if name not in known_attrs and not name.startswith(_XSI):
                        self.warning(
                            el, f"<{el.tag}> has an unknown attribute '{name}'", "attribute"
                        )
            known_children = _KNOWN_CHILDREN.get(el.tag)
            if known_children is None:
                continue
            for child in el:
                if isinstance(child.tag, str) and child.tag not in known_children:
                    self.warning(child, f"unknown element <{child.tag}> in <{el.tag}>", "element")

    def req(self, el: _Element, attr: str, what: str) -> str:
        v: str | None = el.get(attr)
        if v is None:
            self.error(el, f"{what} has no '{attr}' attribute")
            return ""
        if not v.strip():
            self.error(el, f"{what} has an empty '{attr}' attribute")
            return ""
        return v

    def boolean(self, el: _Element, attr: str, default: bool, what: str) -> bool:
        raw: str | None = el.get(attr)
        if raw is None:
            return default
        word = raw.strip().lower()
        if word not in ("true", "false"):
            self.error(el, f"{what}: '{attr}' is {raw!r}, not true or false")
            return default
        return word == "true"

    def integer(self, el: _Element, attr: str, what: str) -> int | None:
        raw = self.number(el, attr, what)
        if raw is None:
            self.error(el, f"{what} has no '{attr}' attribute")
            return None
        try:
            return int(raw.strip(), 0)
        except ValueError:
            self.error(el, f"{what}: '{attr}' is not an integer: {raw!r}")
            return None

    # -- sections ---------------------------------------------------------------

    def types(self, section: _Element | None) -> tuple[TypeDecl, ...]:
        if section is None:
            return ()
        out = []
        for t in section.findall("type"):
            size = t.get("size")
            out.append(
                TypeDecl(
                    name=self.req(t, "name", "type"),
                    size=int(size) if size and size.isdigit() else None,
                    description=_text(t.find("description")),
                    line=_line(t),
                )
            )
        return tuple(out)

    def values(self, parent: _Element, what: str) -> tuple[Value, ...]:
        out = []
        for v in parent.findall("value"):
            ident = self.integer(v, "id", f"value of {what}")
            if ident is None:
                continue
            raw = v.get("id") or ""
            out.append(
                Value(
                    id=ident,
                    id_text="".join(c for c in raw if unicodedata.category(c) != "Cf").strip(),
                    name=v.get("name", ""),
                    abbrev=self.req(v, "abbrev", f"value of {what}"),
                    description=_text(v.find("description")),
                    line=_line(v),
                )
            )
        return tuple(out)

    def defs(
        self, section: _Element | None, kind: ValuesKind, widths: dict[str, WireType]
    ) -> tuple[Enumeration, ...]:
        """The global definitions of a kind; `widths`: the widest integer field that
        each one types (a value that does not fit it goes to `unfit`; for one no field
        types, a value that no IMC integer type holds, past int64_t)."""
        if section is None:
            return ()
        out = []
        for d in section.findall("def"):
            abbrev = self.req(d, "abbrev", f"{kind} definition")
            values, unfit = _fit(
                self.values(d, f"{kind} {abbrev}"), widths.get(abbrev, WIRE_TYPES["int64_t"])
            )
            out.append(
                Enumeration(
                    kind=kind,
                    name=d.get("name", abbrev),
                    abbrev=abbrev,
                    prefix=d.get("prefix"),
                    values=values,
                    description=_text(d.find("description")),
                    line=_line(d),
                    unfit=unfit,
                )
            )
        return tuple(out)

    def field(
        self,
        f: _Element,
        owner: str | None,
        enums: dict[str, Enumeration],
        bitfields: dict[str, Enumeration],
    ) -> Field:
        abbrev = self.req(f, "abbrev", f"field of {owner}" if owner else "field")
        what = "field " + ".".join(x for x in (owner, abbrev) if x) if abbrev else "field"
        type_name = self.req(f, "type", what)
        unit = f.get("unit")
        values: Enumeration | None = None
        enum_def, bitfield_def = f.get("enum-def"), f.get("bitfield-def")
        if (enum_def is not None or bitfield_def is not None) and f.find("value") is not None:
            ref = "enum-def" if enum_def is not None else "bitfield-def"
            self.error(f, f"{what}: has both {ref} and its own <value>s")
        if enum_def is not None:
            values = enums.get(enum_def)
        elif bitfield_def is not None:
            values = bitfields.get(bitfield_def)
        elif f.find("value") is not None:
            kind: ValuesKind = (
                "bitfield" if unit == "Bitfield" else "enum" if unit == "Enumerated" else "special"
            )
            own, unfit = _fit(self.values(f, what), WIRE_TYPES.get(type_name))
            values = Enumeration(
                kind=kind,
                name=f.get("name", abbrev),
                abbrev=abbrev,
                prefix=f.get("prefix"),
                values=own,
                description="",
                line=_line(f),
                owner=owner,
                unfit=unfit,
            )
        fixed = self.boolean(f, "fixed", False, what)
        return Field(
            name=f.get("name", abbrev),
            abbrev=abbrev,
            type_name=type_name,
            line=_line(f),
            unit=unit,
            min=self.number(f, "min", what),
            max=self.number(f, "max", what),
            value=self.number(f, "value", what),
            fixed=fixed,
            prefix=f.get("prefix"),
            enum_def=enum_def,
            bitfield_def=bitfield_def,
            message_type=f.get("message-type"),
            note=f.get("note"),
            description=_text(f.find("description")),
            values=values,
        )

    # -- whole file ---------------------------------------------------------------

    def load(self, data: bytes) -> Spec | None:
        # No DTD: IMC.xml has none, and refusing it up front means no entity
        # (internal or external) is ever expanded.
        for marker in (b"<!DOCTYPE", b"<!ENTITY"):
            at = data.find(marker)
            if at >= 0:
                self.error(
                    data.count(b"\n", 0, at) + 1,
                    "a DTD or entity declaration is not allowed in an IMC spec",
                )
                return None
        from lxml import etree  # here: a model from the cache of loaded specs needs no lxml

        parser = etree.XMLParser(
            resolve_entities=False,
            no_network=True,
            load_dtd=False,
            remove_comments=True,
            remove_pis=True,
            huge_tree=False,
        )
        try:
            root = etree.fromstring(data, parser)
        except etree.XMLSyntaxError as e:
            line = e.lineno or (e.position[0] if e.position else 0)
            msg = e.msg or str(e)
            # lxml appends ", line N, column M"; the line is already in the prefix
            msg = msg.split(", line ")[0]
            self.error(max(int(line or 0), 1), f"malformed XML: {msg}")
            return None
        except ValueError as e:  # e.g. a str with an encoding declaration, never bytes
            self.error(1, f"malformed XML: {e}")
            return None
        if root.getroottree().docinfo.doctype:
            # a DTD in an encoding the byte scan above cannot see (UTF-16, UTF-32)
            self.error(1, "a DTD or entity declaration is not allowed in an IMC spec")
            return None
        if root.tag != "messages":
            self.error(root, f"root element is <{root.tag}>, expected <messages>")
            return None
        self.vocabulary(root)

        types = self.types(root.find("types"))
        serialization = self.types(root.find("serialization"))
        units = tuple(
            Unit(
                self.req(u, "abbrev", "unit"),
                u.get("name", ""),
                _text(u.find("description")),
                _line(u),
            )
            for u in root.findall("units/unit")
        )
        flags = tuple(
            Flag(
                self.req(u, "abbrev", "flag"),
                u.get("name", ""),
                _text(u.find("description")),
                _line(u),
            )
            for u in root.findall("flags/flag")
        )
        categories = tuple(
            Category(self.req(c, "name", "category"), _line(c))
            for c in root.findall("categories/category")
        )
        enumerations = self.defs(root.find("enumerations"), "enum", _widest(root, "enum-def"))
        bitfields = self.defs(root.find("bitfields"), "bitfield", _widest(root, "bitfield-def"))
        enums = {e.abbrev: e for e in enumerations}
        bits = {e.abbrev: e for e in bitfields}

        groups = []
        for g in root.findall("message-groups/message-group"):
            members = g.findall("message-type")
            groups.append(
                Group(
                    name=g.get("name", ""),
                    abbrev=self.req(g, "abbrev", "message-group"),
                    members=tuple(self.req(m, "abbrev", "message-type") for m in members),
                    member_lines=tuple(_line(m) for m in members),
                    description=_text(g.find("description")),
                    line=_line(g),
                )
            )
        group_members = {g.abbrev: g.members for g in groups}

        header_el, footer_el = root.find("header"), root.find("footer")
        header = tuple(self.field(f, None, enums, bits) for f in root.findall("header/field"))
        footer = tuple(self.field(f, None, enums, bits) for f in root.findall("footer/field"))

        raw_msgs: list[tuple[_Element, int, str, tuple[Field, ...]]] = []
        message_abbrevs = {m.get("abbrev") for m in root.findall("message")}
        for m in root.findall("message"):
            abbrev = self.req(m, "abbrev", "message")
            what = f"message {abbrev}" if abbrev else "message"
            ident = self.integer(m, "id", what)
            if ident is not None and ident < 0:
                self.error(m, f"{what}: id {ident} is negative")
                ident = None
            fields = []
            for f in m.findall("field"):
                fld = self.field(f, abbrev, enums, bits)
                if fld.type_name in ("message", "message-list"):
                    mt = fld.message_type
                    allowed: tuple[str, ...] | None
                    if mt is None:
                        allowed = None
                    elif mt in group_members and mt not in message_abbrevs:
                        allowed = group_members[mt]
                    elif mt in message_abbrevs:
                        allowed = (mt,)
                    else:
                        allowed = ()  # names nothing: the checker reports it
                    fld = _replace(fld, allowed=allowed)
                fields.append(fld)
            raw_msgs.append((m, ident if ident is not None else UNREAD_ID, abbrev, tuple(fields)))

        fields_by_abbrev = {abbrev: fields for _, _, abbrev, fields in raw_msgs}
        in_groups: dict[str, list[str]] = {}
        for g in groups:
            for member in g.members:
                in_groups.setdefault(member, []).append(g.abbrev)

        # minimum sizes need every message's fields first
        provisional = tuple(
            Message(id=i, name="", abbrev=a, line=0, fields=fs) for _, i, a, fs in raw_msgs
        )
        mins = inline_min_sizes(provisional, fields_by_abbrev)

        messages = []
        for el, ident, abbrev, msg_fields in raw_msgs:
            flag_text = el.get("flags") or ""
            messages.append(
                Message(
                    id=ident,
                    name=el.get("name", abbrev),
                    abbrev=abbrev,
                    line=_line(el),
                    fields=msg_fields,
                    category=el.get("category"),
                    source=el.get("source"),
                    used_by=el.get("used-by"),
                    flags=tuple(x.strip() for x in flag_text.split(",") if x.strip()),
                    stable=self.boolean(el, "stable", True, f"message {abbrev}"),
                    description=_text(el.find("description")),
                    min_payload_size=mins.get(abbrev, 0),
                    groups=tuple(in_groups.get(abbrev, ())),
                )
            )

        return Spec(
            path=self.path,
            md5="",
            name=root.get("name", ""),
            long_name=root.get("long-name", ""),
            version=root.get("version", ""),
            description=_text(root.find("description")),
            line=_line(root),
            types=types,
            serialization=serialization,
            units=units,
            flags=flags,
            categories=categories,
            enumerations=enumerations,
            bitfields=bitfields,
            groups=tuple(groups),
            header=header,
            footer=footer,
            messages=tuple(messages),
            header_description=_text(header_el.find("description"))
            if header_el is not None
            else "",
            footer_description=_text(footer_el.find("description"))
            if footer_el is not None
            else "",
            header_line=_line(header_el if header_el is not None else root),
            footer_line=_line(footer_el if footer_el is not None else root),
        )


def _fit(
    values: tuple[Value, ...], wire: WireType | None
) -> tuple[tuple[Value, ...], tuple[Value, ...]]:
    """The values whose id fits the integer type `wire`, and those that do not (all
    fit when `wire` is not an integer type: the checker reports that)."""
    if wire is None or wire.min_value is None or wire.max_value is None:
        return values, ()
    lo, hi = wire.min_value, wire.max_value
    return (
        tuple(v for v in values if lo <= v.id <= hi),
        tuple(v for v in values if not lo <= v.id <= hi),
    )


def _widest(root: _Element, attr: str) -> dict[str, WireType]:
    """For each global definition named by `attr` (enum-def, bitfield-def): the widest
    integer type of the message fields that name it (as the layout sizes it)."""
    out: dict[str, WireType] = {}
    for f in root.iterfind("message/field"):
        ref, t = f.get(attr), WIRE_TYPES.get(f.get("type") or "")
        if ref is None or t is None or not t.is_integer:
            continue
        if ref not in out or t.bits > out[ref].bits:
            out[ref] = t
    return out


def _replace(obj: Field, **changes: object) -> Field:
    from dataclasses import replace

    return replace(obj, **changes)  # type: ignore[arg-type]


def parse(path: str | Path) -> tuple[Spec | None, list[Diagnostic]]:
    """Load a spec, returning the model (None if it could not be built) and the
    loader's diagnostics. The checker's rules are not run here."""
    p = str(path)
    try:
        data = read_spec_file(Path(p))
    except OSError as e:
        return None, [Diagnostic(p, 0, f"cannot read spec: {e.strerror or e}")]
    except Unreadable as e:
        return None, [Diagnostic(p, 0, f"cannot read spec: {e}")]
    return parse_bytes(data, p)


def parse_bytes(data: bytes, path: str) -> tuple[Spec | None, list[Diagnostic]]:
    """`parse` for a spec already read (e.g. from git): `path` names it in the model
    and in every diagnostic."""
    if len(data) > MAX_SPEC_BYTES:
        return None, [Diagnostic(path, 0, f"cannot read spec: larger than {MAX_SPEC_BYTES} bytes")]
    try:
        data = gunzip(data)
    except Unreadable as e:
        return None, [Diagnostic(path, 0, f"cannot read spec: {e}")]
    loader = _Loader(path)
    spec = loader.load(data)
    if spec is not None:
        from dataclasses import replace

        spec = replace(spec, md5=hashlib.md5(data).hexdigest())
    return spec, loader.diags


def load(path: str | Path, check: bool = True) -> Spec:
    """Load and check a spec; raise SpecError with every error if it is broken.
    A spec loaded before, unchanged, comes from the cache of loaded specs (see
    imcgen.spec.cache). Warnings are dropped: `load_checked` returns them."""
    return load_checked(path, check)[0]


def load_checked(
    path: str | Path, check: bool = True, strict: bool = False
) -> tuple[Spec, list[Diagnostic]]:
    """`load`, and the warnings of the loader and the checker (sorted by line), which
    a cached model keeps too; `strict` makes them errors (SpecError)."""
    from imcgen.spec import cache as speccache
    from imcgen.spec.diagnostics import strict as as_errors

    p = str(path)
    try:
        data = read_spec_file(Path(p))
    except (OSError, Unreadable):
        spec, diags = parse(p)  # says why it cannot be read
        entry = None
    else:
        entry = speccache.key(p, data, check)
        hit = speccache.get(entry, p, hashlib.md5(data).hexdigest())
        if hit is not None:
            spec, warnings = hit
            if strict and warnings:
                raise SpecError(as_errors(warnings))
            return spec, warnings
        spec, diags = parse_bytes(data, p)
    if check:
        from imcgen.spec.check import check_spec

        diags = diags + (check_spec(spec) if spec is not None else [])
    errors = [d for d in diags if d.severity == "error"]
    warnings = sorted(d for d in diags if d.severity == "warning")
    if errors or spec is None:
        raise SpecError(sorted(errors + as_errors(warnings)) if strict else sorted(errors))
    if entry is not None:
        speccache.put(entry, spec, warnings)
    if strict and warnings:
        raise SpecError(as_errors(warnings))
    return spec, warnings
