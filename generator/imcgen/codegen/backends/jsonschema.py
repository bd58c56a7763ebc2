"""The jsonschema backend: JSON Schema (draft 2020-12) of the canonical JSON of a spec's
messages (ARCHITECTURE.md, "Canonical JSON"): what every backend's decoder writes.

Files: `imc.schema.json`, the bundle: any message of the spec (`oneOf` by abbrev),
every message in its `$defs`
(and `.any`: any message as a field holds it); and `messages/<Abbrev>.schema.json`, one schema per
message, which refers to the bundle (by its `$id`) for the messages its fields hold.

Library use (an MCAP or Foxglove channel needs one schema per message):
`message_schema(layout, abbrev)` is the schema of one message as a dict, `bundle(layout)`
that of the bundle.

The schema describes the canonical JSON as decoders write it: every header key and
every field is required, `extra` (leftover payload bytes) may be there. Integers are
bounded by their wire type; an enumerated field takes any integer of its type (a
decoder writes a value the spec does not name as it is), its names are in `oneOf`
branches with `const` and `title`; with `strict_values`, only the named values are
allowed. Bitfields name their bits in the description.

This module reads only the layout (imcgen.codegen.layout).
"""

from __future__ import annotations

import json
import re
from typing import Any

from imcgen.codegen.layout import FieldLayout, Layout, MessageLayout
from imcgen.codegen.render import banner_lines
from imcgen.spec.model import WIRE_TYPES, Enumeration, Spec, WireType

NAME = "jsonschema"
DESCRIPTION = "JSON Schema (draft 2020-12) of the canonical JSON: one per message and a bundle"

#: how long it renders a large spec, relative to the others (see `Backend`)
COST = 0.5

DIALECT = "https://json-schema.org/draft/2020-12/schema"

#: the largest finite fp32 value
FP32_MAX = 3.4028234663852886e38

#: the strings canonical JSON writes for the special float values
FLOAT_SPECIALS = ("NaN", "Infinity", "-Infinity")

#: what the header keys hold
HEADER: tuple[tuple[str, str, str], ...] = (
    ("timestamp", "fp64_t", "Time the message was sent, in seconds since the epoch."),
    ("src", "uint16_t", "Source address."),
    ("src_ent", "uint8_t", "Source entity."),
    ("dst", "uint16_t", "Destination address."),
    ("dst_ent", "uint8_t", "Destination entity."),
)

#: units that say what kind of value a field holds rather than measure it
KIND_UNITS = frozenset({"Enumerated", "Bitfield", "TupleList", "List"})

#: the `$defs` key of "any message" (as a field holds it): one of the spec's, by abbrev
ANY = ".any"

#: Latin-1 text: one code point U+0000..U+00FF per byte
LATIN1_PATTERN = "^[\\u0000-\\u00ff]*$"
#: lowercase hex, whole bytes
HEX_PATTERN = "^([0-9a-f]{2})*$"


def base_id(spec: Spec) -> str:
    """The prefix of every `$id` of a spec's schemas: a URN naming the spec by name,
    version and MD5 (two specs never share an id)."""
    return f"urn:imcgen:{spec.name}-{spec.version}:{spec.md5}"


def schema_id(spec: Spec, abbrev: str | None = None) -> str:
    """The `$id` of a message's schema (`abbrev`), or of the bundle (None)."""
    return base_id(spec) + (f":{abbrev}" if abbrev else "")


def one_line(text: str) -> str:
    return re.sub(r"\s+", " ", text).strip()


def _join(*parts: str) -> str:
    return " ".join(p for p in parts if p)


def integer_schema(wire: WireType) -> dict[str, Any]:
    """Any integer of a wire type."""
    return {"type": "integer", "minimum": wire.min_value, "maximum": wire.max_value}


def float_schema(wire: WireType) -> dict[str, Any]:
    """A number of fp32 or fp64 (fp32 bounded by its largest finite value), or one
    of the strings of the special values."""
    number: dict[str, Any] = {"type": "number"}
    if wire.size == 4:
        number.update(minimum=-FP32_MAX, maximum=FP32_MAX)
    return {"anyOf": [number, {"enum": list(FLOAT_SPECIALS)}]}


def _values_text(e: Enumeration, bits: bool) -> str:
    if bits:
        named = ", ".join(f"0x{v.id:X} = {v.name} ({v.abbrev})" for v in e.values)
        return f"Bits: {named}." if named else ""
    named = ", ".join(f"{v.id} = {v.name} ({v.abbrev})" for v in e.values)
    return f"Values: {named}." if named else ""


def _enum_schema(f: FieldLayout, e: Enumeration, strict: bool) -> dict[str, Any]:
    schema = integer_schema(f.wire)
    branches: list[dict[str, Any]] = []
    for v in e.values:
        branch: dict[str, Any] = {"const": v.id, "title": v.name}
        if v.description.strip():
            branch["description"] = one_line(v.description)
        branches.append(branch)
    if not strict:
        branches.append(
            {"title": "a value the spec does not name", "not": {"enum": [v.id for v in e.values]}}
        )
    schema["oneOf"] = branches
    return schema


def field_schema(
    lay: Layout, f: FieldLayout, strict_values: bool = False, refs: str = ""
) -> dict[str, Any]:
    """The schema of one field's value (inline messages as `{refs}#/$defs/<Abbrev>`:
    in the same schema, or in the bundle when `refs` is its `$id`)."""
    unit = f.field.unit or ""
    schema: dict[str, Any] = {"title": f.field.name or f.abbrev}
    description = one_line(f.field.description)
    if unit and unit not in KIND_UNITS:
        description = _join(description, f"Unit: {unit}.")
    shape = f.shape
    if shape in ("int", "enum", "bitfield"):
        values = f.values if f.values is not None else f.specials
        if values is not None:
            description = _join(description, _values_text(values, shape == "bitfield"))
        if shape == "enum" and f.values is not None:
            body = _enum_schema(f, f.values, strict_values)
        else:
            body = integer_schema(f.wire)
    elif shape == "float":
        body = float_schema(f.wire)
    elif shape == "plaintext":
        body = {"type": "string", "maxLength": 65535, "pattern": LATIN1_PATTERN}
        description = _join(description, "Text: each byte as one code point U+0000..U+00FF.")
    elif shape == "rawdata":
        body = {"type": "string", "maxLength": 2 * 65535, "pattern": HEX_PATTERN}
        description = _join(description, "Bytes as lowercase hex.")
    else:
        ids = f.allowed_ids if f.allowed_ids is not None else tuple(m.id for m in lay.by_id)
        by_id = {m.id: m for m in lay.messages}
        if f.allowed_ids is None:
            kinds: list[dict[str, Any]] = [{"$ref": f"{refs}#/$defs/{ANY}"}]
        else:
            kinds = [{"$ref": f"{refs}#/$defs/{by_id[i].abbrev}"} for i in ids]
        held: dict[str, Any] = {"oneOf": [*kinds, {"type": "null"}]}
        if f.is_list:
            body = {"type": "array", "maxItems": 65535, "items": held}
        else:
            body = held
        names = "any message" if f.allowed_ids is None else ", ".join(by_id[i].abbrev for i in ids)
        what = "A list of" if f.is_list else "An inline message of"
        description = _join(description, f"{what} {names} (or null).")
    if description:
        schema["description"] = description
    schema.update(body)
    return schema


def fields_schema(
    lay: Layout, m: MessageLayout, strict_values: bool = False, refs: str = ""
) -> dict[str, Any]:
    """The schema of a message's `fields` object."""
    return {
        "type": "object",
        "properties": {f.abbrev: field_schema(lay, f, strict_values, refs) for f in m.fields},
        "required": [f.abbrev for f in m.fields],
        "additionalProperties": False,
    }


def inline_schema(m: MessageLayout) -> dict[str, Any]:
    """The schema of a message held by a field: abbrev and fields, no header."""
    schema: dict[str, Any] = {"title": m.abbrev}
    description = _message_description(m)
    if description:
        schema["description"] = description
    schema.update(
        type="object",
        properties={
            "abbrev": {"const": m.abbrev},
            "fields": {"$ref": f"#/$defs/{m.abbrev}.fields"},
        },
        required=["abbrev", "fields"],
        additionalProperties=False,
    )
    return schema


def _message_description(m: MessageLayout) -> str:
    name = m.message.name or m.abbrev
    text = _join(f"{name} (id {m.id}).", one_line(m.message.description))
    if m.deprecated:
        text = _join(text, "Deprecated.")
    return text


def packet_schema(lay: Layout, m: MessageLayout) -> dict[str, Any]:
    """The schema of a top-level message: header keys, fields, extra."""
    properties: dict[str, Any] = {"abbrev": {"const": m.abbrev}}
    for key, wire_name, text in HEADER:
        wire = WIRE_TYPES[wire_name]
        body = float_schema(wire) if wire.is_float else integer_schema(wire)
        properties[key] = {"description": text, **body}
    properties["fields"] = {"$ref": f"#/$defs/{m.abbrev}.fields"}
    properties["extra"] = {
        "description": "Payload bytes after the last field, as lowercase hex.",
        "type": "string",
        "minLength": 2,
        "pattern": HEX_PATTERN,
    }
    schema: dict[str, Any] = {"title": m.abbrev}
    description = _message_description(m)
    if description:
        schema["description"] = description
    schema.update(
        type="object",
        properties=properties,
        required=["abbrev", *(k for k, _, _ in HEADER), "fields"],
        additionalProperties=False,
    )
    return schema


def dispatch(ms: list[MessageLayout], suffix: str = "") -> dict[str, Any]:
    """An object that is one of the messages `ms`, told apart by its abbrev (each
    message's schema `#/$defs/<Abbrev><suffix>` applied to the one its abbrev names:
    a validator need not try each)."""
    return {
        "type": "object",
        "required": ["abbrev"],
        "properties": {"abbrev": {"enum": [m.abbrev for m in ms]}},
        "allOf": [
            {
                "if": {"properties": {"abbrev": {"const": m.abbrev}}},
                "then": {"$ref": f"#/$defs/{m.abbrev}{suffix}"},
            }
            for m in ms
        ],
    }


def _uses_any(ms: list[MessageLayout]) -> bool:
    return any(f.holds_messages and f.allowed_ids is None for m in ms for f in m.fields)


def reachable(lay: Layout, m: MessageLayout) -> list[MessageLayout]:
    """The messages a message's fields may hold, and theirs, in id order."""
    by_id = {x.id: x for x in lay.messages}
    seen: set[int] = set()
    todo = [m]
    while todo:
        current = todo.pop()
        for f in current.fields:
            if not f.holds_messages:
                continue
            ids = f.allowed_ids if f.allowed_ids is not None else tuple(by_id)
            for i in ids:
                if i not in seen:
                    seen.add(i)
                    todo.append(by_id[i])
    return [by_id[i] for i in sorted(seen)]


def _head(spec: Spec, ident: str) -> dict[str, Any]:
    return {"$schema": DIALECT, "$id": ident, "$comment": " ".join(banner_lines(spec))}


def message_schema(
    lay: Layout, abbrev: str, strict_values: bool = False, self_contained: bool = True
) -> dict[str, Any]:
    """The schema of one message's canonical JSON (a top-level message, with its
    header). Self-contained (for a tool that resolves no references, such as an MCAP
    channel's schema): the messages its fields may hold, and theirs, are in its
    `$defs`; otherwise they are referred to in the bundle (`bundle`), by its `$id`,
    which a validator must then hold too."""
    m = lay.by_abbrev.get(abbrev)
    if m is None:
        raise KeyError(f"{lay.spec.name} {lay.spec.version} has no message {abbrev!r}")
    refs = "" if self_contained else schema_id(lay.spec)
    defs: dict[str, Any] = {f"{m.abbrev}.fields": fields_schema(lay, m, strict_values, refs)}
    if self_contained:
        inners = reachable(lay, m)
        for inner in inners:
            defs[inner.abbrev] = inline_schema(inner)
            defs[f"{inner.abbrev}.fields"] = fields_schema(lay, inner, strict_values)
        if _uses_any([m, *inners]):
            defs[ANY] = dispatch(list(lay.by_id))
    schema = _head(lay.spec, schema_id(lay.spec, abbrev))
    schema.update(packet_schema(lay, m))
    schema["$defs"] = dict(sorted(defs.items()))
    return schema


def bundle(lay: Layout, strict_values: bool = False) -> dict[str, Any]:
    """The schema of any message of the spec (one of its messages, by abbrev), every message
    (as a top-level message, `<Abbrev>.packet`, and as held by a field) in `$defs`."""
    spec = lay.spec
    defs: dict[str, Any] = {}
    for m in lay.by_id:
        defs[f"{m.abbrev}.packet"] = packet_schema(lay, m)
        defs[m.abbrev] = inline_schema(m)
        defs[f"{m.abbrev}.fields"] = fields_schema(lay, m, strict_values)
    schema = _head(spec, schema_id(spec))
    schema.update(
        title=f"{spec.name} {spec.version}",
        description=_join(
            f"Any message of {spec.name} {spec.version} (spec MD5 {spec.md5}) as canonical JSON.",
            one_line(spec.description),
        ),
        **dispatch(list(lay.by_id), ".packet"),
    )
    defs[ANY] = dispatch(list(lay.by_id))
    schema["$defs"] = defs
    return schema


def dump(schema: dict[str, Any]) -> str:
    """A schema as the files hold it: indented, UTF-8, a final newline."""
    return json.dumps(schema, indent=2, ensure_ascii=False) + "\n"


def render(lay: Layout) -> dict[str, str | bytes]:
    files: dict[str, str | bytes] = {"imc.schema.json": dump(bundle(lay))}
    for m in lay.by_id:
        # the messages a field holds are the bundle's: a file each would otherwise
        # hold most of the spec when one of its fields holds any message
        schema = message_schema(lay, m.abbrev, self_contained=False)
        files[f"messages/{m.abbrev}.schema.json"] = dump(schema)
    return dict(sorted(files.items()))
