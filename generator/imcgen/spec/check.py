"""Checker: consistency rules run on the model before any output.

`check_spec(spec)` returns every problem it finds, as `Diagnostic`s pointing at the
line of the element at fault; it never stops at the first. The loader's own
diagnostics (unreadable files, malformed XML, missing or non-integer attributes)
are separate and do not overlap with these: a message whose id the loader could
not read (`model.UNREAD_ID`) is not reported again here.

Errors (the spec cannot be laid out on the wire or generated; a spec with any of
them produces no code):

- header: not IMC's 20-byte header, i.e. exactly the fields sync uint16_t
  (fixed="true" with a value: the spec's synchronisation number, 0xFE54 for IMC
  5.4.x, 0xFE55 for 5.5.x, any 16-bit value whose two bytes differ, so that a
  reader can tell the writer's byte order from it), mgid uint16_t, size uint16_t,
  timestamp fp64_t, src uint16_t, src_ent uint8_t, dst uint16_t, dst_ent uint8_t,
  in that order; footer: not exactly one uint16_t field (the CRC-16).
- messages: id 65535 (the null inline id), above 65535 or negative; a duplicate id
  or abbrev; an abbrev that is not an identifier; a flag not declared in `<flags>`
  (an error, not a warning: a misspelt "deprecated" would silently change what the
  backends emit); a minimum size over the 65535-byte packet limit.
- groups: a duplicate abbrev, an abbrev that is also a message's (a `message-type`
  naming it would be ambiguous), a member that names no message, a member twice.
- fields: a duplicate abbrev within a message (or the header); an abbrev that is
  not an identifier; an unknown type; a `message-type` on a field that is not
  `message`/`message-list`, or one that names no message or group; both
  `enum-def` and `bitfield-def`; an `enum-def`/`bitfield-def` naming nothing;
  values (enumerated, bitfield or special) on a non-integer field; `min`, `max` or
  `value` that is not a number of the field's kind, not finite, outside the type,
  `min` > `max`, a `value` outside `min`..`max`; `min`/`max`/`value` on a
  non-numeric field; a `fixed` field without a `value`.
- enumerations and bitfields (global and inline): a duplicate value id or abbrev;
  a value abbrev not made of letters, digits and underscores; a duplicate global
  definition abbrev.

Warnings (suspicious but generable, as DUNE builds it: reported with what was done,
and generation goes on; `--strict` makes them errors). Each names its rule, so that
many of one kind are summarised (imcgen.spec.diagnostics.summarise):

- value-range: a value id (enumerated, bitfield or special) that does not fit the
  field's type: left out of the generated constants (the loader keeps it in
  `Enumeration.unfit`). A global definition is checked against every field that
  uses it and reported at that field; a value that fits the widest of them stays,
  and a narrower field is a plain integer (as the layout makes it anyway). A global
  definition no field uses is as wide as its values need (the layout's
  `enum_width`): only a value that no IMC integer type holds is left out, and
  reported at the value.
- bitfield-value: bitfield values should each be one of: 0 (no bit set, e.g.
  CLoopsMask NONE); a single bit; the all-ones mask of the field's width (CLoopsMask ALL 0xFFFFFFFF on
  a uint32_t; a global definition may use the all-ones mask of any field that uses
  it, or of any integer width when no field does); the union of two or more of the
  bitfield's single-bit values (a named combination, e.g. PlanStatistics ALL 0x07);
  or a multi-bit mask that overlaps no other value (a sub-field, e.g.
  BmsData.battery_status EC 0x0007). Anything else, e.g. 0x03 next to 0x01 with no
  0x02 (UamJanusPacket FORWARD_CAPABILITY 0x16, likely a typo for 0x10), is neither
  a set of flags nor a field of its own: it is generated as written.
- category: a message category not listed in `<categories>`; unit: a field unit not
  declared in `<units>`; prefix: an inline enumeration or bitfield without a
  `prefix`; values-unit: a field whose `unit` says the opposite of its
  `enum-def`/`bitfield-def` (Enumerated/Bitfield); types: a `<types>` entry that is
  not an IMC type or whose size differs from IMC's; redeclared: a unit, flag or
  category declared twice.
- The loader's warnings (imcgen.spec.loader): attribute/element (what IMC.xml does
  not have) and format-characters (stripped from a numeric attribute).

docs/spec-editors.md has the table of every rule's level.
"""

from __future__ import annotations

import difflib
import math
import re
from collections.abc import Iterable

from imcgen.spec.diagnostics import Diagnostic
from imcgen.spec.model import (
    MAX_PACKET_SIZE,
    NULL_MESSAGE_ID,
    UNREAD_ID,
    WIRE_TYPES,
    Enumeration,
    Field,
    Message,
    Spec,
    WireType,
    byteswap16,
    parse_number,
)

#: IMC's 20-byte header: (abbrev, type) in wire order.
IMC_HEADER: tuple[tuple[str, str], ...] = (
    ("sync", "uint16_t"),
    ("mgid", "uint16_t"),
    ("size", "uint16_t"),
    ("timestamp", "fp64_t"),
    ("src", "uint16_t"),
    ("src_ent", "uint8_t"),
    ("dst", "uint16_t"),
    ("dst_ent", "uint8_t"),
)

_IDENT = re.compile(r"[A-Za-z_][A-Za-z0-9_]*\Z")
#: value abbrevs may start with a digit (IMC has "3DTRACK"): backends prefix them
_VALUE_IDENT = re.compile(r"[A-Za-z0-9_]+\Z")
_FP32_MAX = 3.4028234663852886e38
_INTEGER_WIDTHS = (8, 16, 32, 64)


def _range(t: WireType) -> str:
    return f"{t.name} ({t.min_value}..{t.max_value})"


class _Checker:
    def __init__(self, spec: Spec) -> None:
        self.spec = spec
        self.diags: list[Diagnostic] = []

    def error(self, line: int, message: str) -> None:
        self.diags.append(Diagnostic(self.spec.path, line, message))

    def warning(self, line: int, message: str, rule: str) -> None:
        self.diags.append(Diagnostic(self.spec.path, line, message, "warning", rule))

    # -- header and footer ---------------------------------------------------------

    def header(self) -> None:
        header = self.spec.header
        expected = ", ".join(f"{a} {t}" for a, t in IMC_HEADER)
        if not header:
            self.error(
                self.spec.header_line,
                f"the spec has no <header> fields; IMC's 20-byte header is {expected}",
            )
            return
        for i, f in enumerate(header):
            if i >= len(IMC_HEADER):
                self.error(
                    f.line, f"header field {f.abbrev} is not in IMC's 20-byte header ({expected})"
                )
                continue
            abbrev, type_name = IMC_HEADER[i]
            if (f.abbrev, f.type_name) != (abbrev, type_name):
                self.error(
                    f.line,
                    f"header field {i + 1} is {f.abbrev} {f.type_name}; IMC's 20-byte header has"
                    f" {abbrev} {type_name} there",
                )
        if len(header) < len(IMC_HEADER):
            missing = ", ".join(f"{a} {t}" for a, t in IMC_HEADER[len(header) :])
            self.error(
                header[-1].line,
                f"the header ends before IMC's 20-byte header does: missing {missing}",
            )
        self.sync(header[0])

    def sync(self, sync: Field) -> None:
        """The synchronisation number: fixed, and readable in one byte order only.
        A value that is not a uint16_t number is reported by numbers()."""
        if sync.abbrev != "sync" or sync.type_name != "uint16_t":
            return
        if sync.fixed and sync.value is None:
            return  # numbers() reports a fixed field without a value
        if not sync.fixed or sync.value is None:
            self.error(
                sync.line,
                'header field sync must be fixed="true" with a value (the spec\'s'
                ' synchronisation number, e.g. value="0xFE54" for IMC 5.4, "0xFE55" for 5.5)',
            )
            return
        value = _int_or_none(sync.value)
        if value is None or not 0 <= value <= 0xFFFF:
            return
        if byteswap16(value) == value:
            self.error(
                sync.line,
                f"header field sync {sync.value.strip()} reads the same in both byte orders;"
                " its two bytes must differ, so that a reader can tell the writer's byte order",
            )

    def footer(self) -> None:
        footer = self.spec.footer
        if not footer:
            self.error(
                self.spec.footer_line,
                "the spec has no <footer> field; IMC's footer is one uint16_t (the CRC-16)",
            )
            return
        if footer[0].type_name != "uint16_t":
            self.error(
                footer[0].line,
                f"footer field {footer[0].abbrev} is {footer[0].type_name}; IMC's CRC-16 is uint16_t",
            )
        for f in footer[1:]:
            self.error(
                f.line, f"footer field {f.abbrev}: IMC's footer is one uint16_t (the CRC-16)"
            )

    # -- declarations ------------------------------------------------------------------

    def types(self) -> None:
        for t in self.spec.types:
            wire = WIRE_TYPES.get(t.name)
            if wire is None:
                self.warning(t.line, f"type {t.name!r} in <types> is not an IMC type", "types")
            elif t.size != wire.size:
                size = "no size" if t.size is None else f"size {t.size}"
                ims = "has no fixed size" if wire.size is None else f"is {wire.size} bytes"
                self.warning(
                    t.line,
                    f"type {t.name} has {size} in <types>, but IMC's {t.name} {ims}",
                    "types",
                )

    def vocabularies(self) -> None:
        for kind, items in (
            ("unit", [(u.abbrev, u.line) for u in self.spec.units]),
            ("flag", [(f.abbrev, f.line) for f in self.spec.flags]),
            ("category", [(c.name, c.line) for c in self.spec.categories]),
        ):
            seen: dict[str, int] = {}
            for name, line in items:
                if name in seen:
                    self.warning(
                        line,
                        f"{kind} {name!r} is already declared at line {seen[name]}",
                        "redeclared",
                    )
                elif name:
                    seen[name] = line

    def global_defs(self) -> None:
        for kind, defs in (
            ("enumeration", self.spec.enumerations),
            ("bitfield", self.spec.bitfields),
        ):
            seen: dict[str, int] = {}
            for d in defs:
                if d.abbrev in seen:
                    self.error(
                        d.line, f"{kind} {d.abbrev} is already defined at line {seen[d.abbrev]}"
                    )
                elif d.abbrev:
                    seen[d.abbrev] = d.line
                self.values(d, f"{kind} {d.abbrev}")
                for val in d.unfit if not self.users(d) else ():
                    self.warning(
                        val.line,
                        f"{kind} {d.abbrev}: value {val.abbrev} ({val.id_text}) fits no IMC"
                        " integer type; left out of the generated constants",
                        "value-range",
                    )
        for d in self.spec.bitfields:
            users = [f for m in self.spec.messages for f in m.fields if f.bitfield_def == d.abbrev]
            widths = sorted({f.type.bits for f in users if f.type.is_integer}) or list(
                _INTEGER_WIDTHS
            )
            self.bits(d, f"bitfield {d.abbrev}", widths)

    def users(self, d: Enumeration) -> list[Field]:
        """The integer fields a global enumeration or bitfield types."""
        attr = "bitfield_def" if d.is_bitfield else "enum_def"
        return [
            f
            for m in self.spec.messages
            for f in m.fields
            if getattr(f, attr) == d.abbrev and f.type.is_integer
        ]

    def groups(self) -> None:
        seen: dict[str, int] = {}
        for g in self.spec.groups:
            if g.abbrev in seen:
                self.error(
                    g.line, f"message-group {g.abbrev} is already defined at line {seen[g.abbrev]}"
                )
            elif g.abbrev:
                seen[g.abbrev] = g.line
            if g.abbrev in self.spec.by_abbrev:
                self.error(
                    g.line,
                    f"message-group {g.abbrev} has the abbrev of message {g.abbrev}"
                    f" (line {self.spec.by_abbrev[g.abbrev].line}); a message-type naming it is ambiguous",
                )
            members: dict[str, int] = {}
            for member, line in zip(g.members, g.member_lines, strict=False):
                if not member:
                    continue
                if member in members:
                    self.error(
                        line,
                        f"message-group {g.abbrev}: {member} is already a member (line {members[member]})",
                    )
                    continue
                members[member] = line
                if member not in self.spec.by_abbrev:
                    self.error(
                        line,
                        f"message-group {g.abbrev}: {member} names no message{self.hint(member)}",
                    )

    # -- messages -------------------------------------------------------------------

    def messages(self) -> None:
        by_id: dict[int, Message] = {}
        by_abbrev: dict[str, Message] = {}
        flags = {f.abbrev for f in self.spec.flags}
        categories = {c.name for c in self.spec.categories}
        for m in self.spec.messages:
            name = m.abbrev or f"at line {m.line}"
            if m.id == NULL_MESSAGE_ID:
                self.error(
                    m.line, f"message {name}: id 65535 is reserved (an inline message field's null)"
                )
            elif m.id > NULL_MESSAGE_ID:
                self.error(
                    m.line, f"message {name}: id {m.id} is outside uint16_t (ids are 0..65534)"
                )
            elif m.id < 0 and m.id != UNREAD_ID:
                self.error(m.line, f"message {name}: id {m.id} is negative")
            if m.id != UNREAD_ID:
                if m.id in by_id:
                    first = by_id[m.id]
                    self.error(
                        m.line,
                        f"message {name}: id {m.id} is already used by {first.abbrev} (line {first.line})",
                    )
                else:
                    by_id[m.id] = m
            if m.abbrev:
                if m.abbrev in by_abbrev:
                    self.error(
                        m.line,
                        f"message {m.abbrev} is already defined at line {by_abbrev[m.abbrev].line}",
                    )
                else:
                    by_abbrev[m.abbrev] = m
                if not _IDENT.match(m.abbrev):
                    self.error(m.line, f"message abbrev {m.abbrev!r} is not an identifier")
            for flag in m.flags:
                if flag not in flags:
                    declared = ", ".join(f.abbrev for f in self.spec.flags) or "none"
                    self.error(
                        m.line,
                        f"message {name}: flag {flag!r} is not declared in <flags> ({declared})",
                    )
            if m.category is not None and m.category not in categories:
                self.warning(
                    m.line,
                    f"message {name}: category {m.category!r} is not listed in <categories>",
                    "category",
                )
            if m.min_message_size > MAX_PACKET_SIZE:
                self.error(
                    m.line,
                    f"message {name}: at least {m.min_message_size} bytes, over the {MAX_PACKET_SIZE}-byte packet limit",
                )
            self.fields(m.fields, name)

    def fields(self, fields: Iterable[Field], owner: str) -> None:
        seen: dict[str, int] = {}
        for f in fields:
            if not f.abbrev:
                continue
            if f.abbrev in seen:
                self.error(
                    f.line, f"{owner}: field {f.abbrev} is already defined at line {seen[f.abbrev]}"
                )
            else:
                seen[f.abbrev] = f.line
            if not _IDENT.match(f.abbrev):
                self.error(f.line, f"{owner}: field abbrev {f.abbrev!r} is not an identifier")
            self.field(f, f"field {owner}.{f.abbrev}")

    def field(self, f: Field, what: str) -> None:
        if not f.type_name:
            return  # the loader reported the missing attribute
        t = WIRE_TYPES.get(f.type_name)
        if t is None:
            near = difflib.get_close_matches(f.type_name, list(WIRE_TYPES), n=1)
            hint = f"; did you mean {near[0]!r}?" if near else ""
            self.error(f.line, f"{what}: unknown type {f.type_name!r}{hint}")
            return
        self.inline(f, t, what)
        self.enum_refs(f, t, what)
        self.numbers(f, t, what)
        units = {u.abbrev for u in self.spec.units}
        if f.unit is not None and f.unit not in units:
            self.warning(f.line, f"{what}: unit {f.unit!r} is not declared in <units>", "unit")

    def inline(self, f: Field, t: WireType, what: str) -> None:
        if f.message_type is None:
            return
        if not t.is_inline:
            self.error(
                f.line,
                f"{what}: message-type on a {t.name} field (only message and message-list fields hold messages)",
            )
        elif f.allowed == ():
            self.error(
                f.line,
                f"{what}: message-type {f.message_type!r} names no message or group{self.hint(f.message_type)}",
            )

    def enum_refs(self, f: Field, t: WireType, what: str) -> None:
        if f.enum_def is not None and f.bitfield_def is not None:
            self.error(f.line, f"{what}: has both enum-def and bitfield-def")
        for attr, ref, defs, unit in (
            ("enum-def", f.enum_def, self.spec.global_enums, "Enumerated"),
            ("bitfield-def", f.bitfield_def, self.spec.global_bitfields, "Bitfield"),
        ):
            if ref is None:
                continue
            if ref not in defs:
                kinds = "<enumerations>" if attr == "enum-def" else "<bitfields>"
                near = difflib.get_close_matches(ref, list(defs), n=1)
                hint = f"; did you mean {near[0]!r}?" if near else ""
                self.error(f.line, f"{what}: {attr} {ref!r} names nothing in {kinds}{hint}")
            elif f.unit != unit:
                self.warning(
                    f.line,
                    f"{what}: {attr} on a field with unit {f.unit!r}, not {unit!r}",
                    "values-unit",
                )
        v = f.values
        if v is None:
            return
        kind = {"enum": "enumeration", "bitfield": "bitfield", "special": "special values"}[v.kind]
        if not t.is_integer:
            self.error(f.line, f"{what}: {kind} on a {t.name} field (values need an integer type)")
            return
        is_global = f.enum_def is not None or f.bitfield_def is not None
        if is_global:
            for val in sorted((*v.values, *v.unfit), key=lambda x: x.line):
                if not t.min_value <= val.id <= t.max_value:  # type: ignore[operator]
                    done = (
                        "left out of the generated constants"
                        if val in v.unfit
                        else "the field is generated as a plain integer"
                    )
                    self.warning(
                        f.line,
                        f"{what}: {kind} {v.abbrev} has value {val.abbrev} ({val.id_text})"
                        f" that does not fit {_range(t)}; {done}",
                        "value-range",
                    )
            return
        for val in v.unfit:
            self.warning(
                val.line,
                f"{what}: value {val.abbrev} ({val.id_text}) does not fit {_range(t)};"
                " left out of the generated constants",
                "value-range",
            )
        self.values(v, what)
        if v.kind != "special" and not v.prefix:
            self.warning(f.line, f"{what}: {kind} has no prefix", "prefix")
        if v.kind == "bitfield":
            self.bits(v, what, [t.bits])

    def values(self, e: Enumeration, what: str) -> None:
        ids: dict[int, int] = {}
        abbrevs: dict[str, int] = {}
        for v in e.values:
            if v.id in ids:
                self.error(
                    v.line,
                    f"{what}: value {v.abbrev} has id {v.id_text}, already used at line {ids[v.id]}",
                )
            else:
                ids[v.id] = v.line
            if not v.abbrev:
                continue
            if v.abbrev in abbrevs:
                self.error(
                    v.line,
                    f"{what}: value abbrev {v.abbrev} is already used at line {abbrevs[v.abbrev]}",
                )
            else:
                abbrevs[v.abbrev] = v.line
            if not _VALUE_IDENT.match(v.abbrev):
                self.error(
                    v.line,
                    f"{what}: value abbrev {v.abbrev!r} is not letters, digits and underscores",
                )

    def bits(self, e: Enumeration, what: str, widths: list[int]) -> None:
        """The bitfield rule of the module docstring."""
        width = max(widths)
        mask = (1 << width) - 1
        ids = [v.id & mask for v in e.values]
        singles = 0
        for n in ids:
            if n and not n & (n - 1):
                singles |= n
        all_ones = {(1 << w) - 1 for w in widths}
        for v, n in zip(e.values, ids, strict=True):
            if n == 0 or not n & (n - 1):
                continue  # none, or one bit
            if n in all_ones:
                continue  # all bits of the field
            if n & ~singles == 0:
                continue  # a named combination of the bitfield's bits
            if all(m & n == 0 for m in ids if m != n and m not in all_ones):
                continue  # a sub-field of its own (an all-ones ALL overlaps everything)
            self.warning(
                v.line,
                f"{what}: value {v.abbrev} ({v.id_text}) is not a single bit, and neither combines"
                " the bitfield's single-bit values nor stays clear of its other values;"
                " generated as written",
                "bitfield-value",
            )

    def numbers(self, f: Field, t: WireType, what: str) -> None:
        present = [
            (a, x) for a, x in (("min", f.min), ("max", f.max), ("value", f.value)) if x is not None
        ]
        if t.kind not in ("int", "float"):
            for attr, _ in present:
                self.error(
                    f.line, f"{what}: '{attr}' on a {t.name} field (only numeric fields have one)"
                )
            return
        nums: dict[str, int | float] = {}
        for attr, text in present:
            try:
                n = parse_number(text, integer=t.is_integer)
            except (ValueError, OverflowError):
                kind = "an integer" if t.is_integer else "a number"
                self.error(f.line, f"{what}: {attr} {text!r} is not {kind}")
                continue
            if isinstance(n, float) and not math.isfinite(n):
                self.error(f.line, f"{what}: {attr} {text!r} is not a finite number")
                continue
            if t.is_integer and not t.min_value <= n <= t.max_value:  # type: ignore[operator]
                self.error(f.line, f"{what}: {attr} {text} is outside {_range(t)}")
                continue
            if t.name == "fp32_t" and abs(n) > _FP32_MAX:
                self.error(f.line, f"{what}: {attr} {text} is outside fp32_t")
                continue
            nums[attr] = n
        lo, hi, value = nums.get("min"), nums.get("max"), nums.get("value")
        if lo is not None and hi is not None and lo > hi:
            self.error(f.line, f"{what}: min {f.min} is greater than max {f.max}")
        if value is not None and (
            (lo is not None and value < lo) or (hi is not None and value > hi)
        ):
            self.error(
                f.line,
                f"{what}: value {f.value} is outside min..max ({f.min or ''}..{f.max or ''})",
            )
        if f.fixed and f.value is None:
            self.error(f.line, f'{what}: fixed="true" without a value')

    def hint(self, name: str) -> str:
        names = list(self.spec.by_abbrev) + [g.abbrev for g in self.spec.groups]
        near = difflib.get_close_matches(name, names, n=1)
        return f"; did you mean {near[0]!r}?" if near else ""

    def run(self) -> list[Diagnostic]:
        self.header()
        self.fields(self.spec.header, "header")
        for f in self.spec.footer:
            self.field(f, f"footer field {f.abbrev}")
        self.footer()
        self.types()
        self.vocabularies()
        self.global_defs()
        self.groups()
        self.messages()
        return sorted(set(self.diags))


def _int_or_none(text: str) -> int | None:
    try:
        return int(text.strip(), 0)
    except ValueError:
        return None


def check_spec(spec: Spec) -> list[Diagnostic]:
    """Every rule's diagnostics for a loaded spec (the loader's own are separate),
    sorted by line."""
    return _Checker(spec).run()


__all__ = ["IMC_HEADER", "check_spec"]
