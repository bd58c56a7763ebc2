"""Rust backend: a `no_std` + `alloc` crate (`imc`) with a struct per message.

This module holds only what a template can't express: the map from IMC wire
types to Rust types, the literals, and the list of files; the identifiers are
`imcgen.codegen.naming`'s. The text is in
`templates/rust/`; the hand-written runtime (header, CRC, reader/writer,
errors, JSON) is in `runtime/rust/` and copied in.
"""

from __future__ import annotations

import re
import struct
from collections.abc import Callable
from dataclasses import dataclass, field

from imcgen.codegen.backends._shared import package_version as crate_version
from imcgen.codegen.layout import (
    FieldLayout,
    Layout,
    MessageLayout,
    Run,
    Shape,
)
from imcgen.codegen.linebreak import fill
from imcgen.codegen.linebreak.rust import GLOBALS as LINEBREAK
from imcgen.codegen.linebreak.rust import Expr, rs_ids
from imcgen.codegen.naming import (
    RUST_RESERVED_TYPES,
    free_name,
    rust_const,
    rust_field,
    rust_nested_enum,
    rust_type,
    unique_names,
)
from imcgen.codegen.render import RuntimeCopy, environment, render_backend, split_evenly
from imcgen.spec.model import Enumeration

NAME = "rust"
DESCRIPTION = "a Rust crate (no_std + alloc; serde feature for canonical JSON)"
#: how long it renders a large spec, relative to the others (see `Backend`)
COST = 2.5

#: runtime files copied into src/ as they are (after the banner)
RUNTIME_FILES = (
    "codec.rs",
    "crc.rs",
    "error.rs",
    "json.rs",
    "packet.rs",
    "text.rs",
    "view.rs",
    "wire.rs",
)
FRAMER_FILES = ("framer.rs",)  # packets out of a byte stream, copied the same way
LSF_FILES = ("lsf.rs",)  # LSF logs (feature `lsf`), copied the same way
RUNTIME = RuntimeCopy(
    "rust",
    RUNTIME_FILES + FRAMER_FILES + LSF_FILES,
    note="(hand-written runtime, copied from {path})",
    dest="src/",
    gap=True,
)

#: The messages are split into modules of about this many fields (a message
#: counting as 4 more), since rustc makes a codegen unit of each module and
#: LLVM compiles codegen units in parallel: IMC 5.4.31 makes 9.
FIELDS_PER_PART = 330

PRIMS = {
    "int8_t": "i8",
    "uint8_t": "u8",
    "int16_t": "i16",
    "uint16_t": "u16",
    "int32_t": "i32",
    "uint32_t": "u32",
    "int64_t": "i64",
    "fp32_t": "f32",
    "fp64_t": "f64",
}


#: Bytes (size = alignment) of the Rust type of each variable-size shape on a 64-bit
#: target (a fixed-size field's is its width): `Text` 32, a `Vec` 24, an
#: `Option<Box<_>>` 8.
VAR_SIZES: dict[Shape, int] = {
    "plaintext": 32,
    "rawdata": 24,
    "list": 24,
    "list_set": 24,
    "list_any": 24,
    "inline": 8,
    "inline_set": 8,
    "inline_any": 8,
}
#: A message struct larger than this is boxed in the `Message` enum, so the
#: enum (and every `Packet`, `Result<Packet>`) stays the size of a common
#: telemetry message instead of the largest plan; the few large messages pay
#: one allocation each.
BOX_OVER = 96


def rust_size(fields: list[RustField]) -> int:
    """The size of a message struct: rustc orders fields by alignment, so
    padding is only at the end."""
    sizes = [f.layout.size or VAR_SIZES[f.layout.shape] for f in fields]
    align = min(max(sizes, default=1), 8)
    return -(-sum(sizes) // align) * align


def rust_float(value: float, width: str) -> str:
    """A float literal that reads back to the same value at that width, no
    longer than it needs to be (clippy's excessive_precision)."""
    if width == "f32":
        exact = struct.unpack("<f", struct.pack("<f", value))[0]
        for digits in range(1, 18):
            text = f"{exact:.{digits}g}"
            if struct.unpack("<f", struct.pack("<f", float(text)))[0] == exact:
                break
    else:
        text = repr(value)
    if "e" in text or "E" in text:
        mant, exp = text.lower().split("e")
        if "." not in mant:
            mant += ".0"
        return f"{mant}e{int(exp)}"
    return text if "." in text else text + ".0"


_MARKER = re.compile(r"^([-*+]|\d+[.)])$")
_STARTS_BLOCK = re.compile(r"^([-*+#>|]|\d+[.)])")


def doc_lines(text: str, width: int = 88) -> list[str]:
    """A spec description as wrapped doc-comment lines: paragraphs kept, list
    items (a source line starting "- " or "1. ") kept as items with their
    continuation lines indented, as markdown (and clippy) want."""
    out: list[str] = []
    for para in re.split(r"\n\s*\n", text.strip()):
        blocks: list[list[str]] = []
        for src in para.splitlines():
            ws = src.split()
            if not ws:
                continue
            if _MARKER.match(ws[0]) or not blocks:
                blocks.append(ws)
            else:
                blocks[-1].extend(ws)
        for ws in blocks:
            indent = " " * (len(ws[0]) + 1) if _MARKER.match(ws[0]) else ""
            if not indent and _STARTS_BLOCK.match(ws[0]):
                ws = ["\\" + ws[0], *ws[1:]]
            # a word markdown would read as a list marker or heading never starts a line
            out.extend(fill(ws, width, indent=indent, keep=lambda w: bool(_STARTS_BLOCK.match(w))))
        out.append("")
    while out and not out[-1]:
        out.pop()
    return [ln.replace("[", "\\[").replace("]", "\\]") for ln in out]


# The context is the layout with Rust spellings: each message and field holds its
# MessageLayout / FieldLayout and adds only identifiers, type names and literals; the
# templates switch on the layout's shape.


@dataclass
class ValuesType:
    """A Rust type for an enumeration (newtype with consts) or a bitfield."""

    ident: str
    bitfield: bool
    prim: str
    title: str
    doc: list[str]
    values: list[dict[str, object]] = field(default_factory=list)


@dataclass
class RustField:
    layout: FieldLayout
    ident: str
    rust_type: str
    #: the Rust primitive of its wire type (scalar shapes; "" for the others)
    prim: str
    #: the spec's default as a literal of `prim` (None: the type's Default)
    default: str | None
    doc: list[str]
    #: the message struct it holds (shapes inline and list)
    target: str | None = None
    #: the const of the group whose ids it may hold (shapes inline_set and list_set)
    group: str | None = None

    @property
    def abbrev(self) -> str:
        return self.layout.abbrev


@dataclass
class RustMessage:
    layout: MessageLayout
    ident: str
    doc: list[str]
    fields: list[RustField]
    #: what `size_at` starts from: the fixed-size fields' bytes and the 2-byte length
    #: of each plaintext and rawdata field (an inline or list field's size term counts
    #: its own prefix, unlike MessageLayout.base_size)
    size_start: int
    derive_default: bool
    #: the group traits it implements
    groups: list[str]
    boxed: bool  # boxed in the Message enum

    @property
    def abbrev(self) -> str:
        return self.layout.abbrev

    @property
    def id(self) -> int:
        return self.layout.id

    @property
    def title(self) -> str:
        return self.layout.message.name

    def run_fields(self, run: Run) -> list[RustField]:
        return [self.fields[i] for i in run.indexes]

    def field(self, fl: FieldLayout) -> RustField:
        """Its field of that layout."""
        found = self.fields[fl.index]
        assert found.layout is fl, (self.abbrev, fl.abbrev)
        return found


def int_literal(v: float) -> str:
    return str(int(v))


def _values_doc(e: Enumeration) -> list[str]:
    return doc_lines(e.description) if e.description else []


def context(lay: Layout) -> dict[str, object]:
    """The crate's context, built once per layout (the PyO3 crate reads it too)."""
    return lay.derived(NAME, _build_context)


def _build_context(lay: Layout) -> dict[str, object]:
    spec = lay.spec
    taken: set[str] = set()
    msg_ident: dict[str, str] = {}
    for m in spec.messages:
        msg_ident[m.abbrev] = rust_type(m.abbrev, taken)
    # the group traits are names of their own module
    group_ident = {g.abbrev: rust_type(g.abbrev, set(RUST_RESERVED_TYPES)) for g in spec.groups}
    group_const = {g.abbrev: rust_const(g.abbrev) for g in spec.groups}

    values_types: list[ValuesType] = []
    global_ident: dict[tuple[str, str], str] = {}

    def make_values(e: Enumeration, ident: str, prim: str) -> ValuesType:
        seen_ids: set[int] = set()
        seen_names: set[str] = set()
        vals = []
        for v in e.values:
            name = free_name(rust_const(v.abbrev), seen_names)
            seen_names.add(name)
            vals.append(
                {
                    "ident": name,
                    "abbrev": v.abbrev,
                    "lit": v.id_text
                    if e.is_bitfield and v.id_text.lower().startswith("0x")
                    else str(v.id),
                    "id": v.id,
                    "doc": doc_lines(v.name + (". " + v.description if v.description else "")),
                    "first": v.id not in seen_ids,
                }
            )
            seen_ids.add(v.id)
        return ValuesType(ident, e.is_bitfield, prim, e.name, _values_doc(e), vals)

    # global enumerations and bitfields that type a field, in the order of first use,
    # of the width the layout gives them
    for ml in lay.messages:
        for fl in ml.fields:
            e = fl.values
            if e is None or not e.is_global:
                continue
            key = (e.kind, e.abbrev)
            if key not in global_ident:
                ident = rust_type(e.abbrev, taken)
                global_ident[key] = ident
                values_types.append(make_values(e, ident, PRIMS[lay.enum_width(e).name]))

    messages: list[RustMessage] = []
    for ml in lay.messages:
        m = ml.message
        ident = msg_ident[m.abbrev]
        fields: list[RustField] = []
        for fl, fid in zip(ml.fields, unique_names((f.abbrev for f in m.fields), rust_field)):
            fields.append(
                _field(
                    fl,
                    fid,
                    ident,
                    msg_ident,
                    group_const,
                    global_ident,
                    taken,
                    values_types,
                    make_values,
                )
            )
        start = sum(f.size or (2 if f.shape in ("plaintext", "rawdata") else 0) for f in ml.fields)
        messages.append(
            RustMessage(
                layout=ml,
                ident=ident,
                doc=doc_lines(m.description) if m.description else [],
                fields=fields,
                size_start=start,
                derive_default=all(f.default is None for f in fields),
                groups=[group_ident[g] for g in m.groups if g in group_ident],
                boxed=rust_size(fields) > BOX_OVER,
            )
        )
    by_id = sorted(messages, key=lambda x: x.id)
    groups = [
        {
            "abbrev": g.abbrev,
            "ident": group_ident[g.abbrev],
            "const": group_const[g.abbrev],
            "title": g.name,
            "doc": doc_lines(g.description) if g.description else [],
            "members": [msg for msg in by_id if msg.abbrev in g.members],
        }
        for g in spec.groups
    ]
    parts = []
    weights = [4 + len(msg.fields) for msg in messages]
    for i, chunk in enumerate(split_evenly(messages, weights, FIELDS_PER_PART)):
        here = {msg.ident for msg in chunk}
        parts.append(
            {
                "name": f"part_{i:02d}",
                "messages": chunk,
                "uses": uses_of(chunk),
                # message types its fields hold from the other parts
                "imports": sorted(
                    {f.target for msg in chunk for f in msg.fields if f.target} - here
                ),
            }
        )
    return {
        "uses": uses_of(messages),
        "parts": parts,
        "box_over": BOX_OVER,
        "messages": messages,
        "by_id": by_id,
        "values_types": values_types,
        "groups": groups,
        "crate_version": crate_version(spec.version, spec.md5),
        "spec_doc": doc_lines(spec.description) if spec.description else [],
    }


def uses_of(messages: list[RustMessage]) -> dict[str, bool]:
    """What the source of these messages imports."""
    fields = [f.layout for msg in messages for f in msg.fields]
    shapes = {f.shape for f in fields}
    return {
        "box": any(f.is_inline for f in fields),
        "vec": "rawdata" in shapes or any(f.is_list for f in fields),
        "codec": any(f.holds_messages for f in fields),
        "enums": bool(shapes & {"enum", "bitfield"}),
        "groups": any(msg.groups for msg in messages) or any(f.group for f in fields),
        "text": "plaintext" in shapes,
        "boxed": any(msg.boxed for msg in messages),
    }


def _field(
    fl: FieldLayout,
    fid: str,
    msg_ident_: str,
    msg_ident: dict[str, str],
    group_const: dict[str, str],
    global_ident: dict[tuple[str, str], str],
    taken: set[str],
    values_types: list[ValuesType],
    make_values: Callable[[Enumeration, str, str], ValuesType],
) -> RustField:
    f = fl.field
    doc = doc_lines(f.name + (". " + f.description if f.description else ""))
    if f.unit and f.unit not in ("Enumerated", "Bitfield"):
        doc += ["", f"Unit: {f.unit}."]
    if fl.specials is not None:
        specials = ", ".join(f"{v.id_text} ({v.name})" for v in fl.specials.values)
        doc += ["", f"Special values: {specials}."]
    prim = PRIMS.get(f.type_name, "")
    default = f.default
    shape = fl.shape
    e = fl.values
    if e is not None:
        if e.is_global:
            vt_ident = global_ident[(e.kind, e.abbrev)]
        else:
            vt_ident = rust_nested_enum(msg_ident_, f, taken)
            values_types.append(make_values(e, vt_ident, prim))
        return RustField(fl, fid, vt_ident, prim, int_literal(default) if default else None, doc)
    if shape == "int":
        return RustField(fl, fid, prim, prim, int_literal(default) if default else None, doc)
    if shape == "float":
        return RustField(
            fl, fid, prim, prim, rust_float(float(default), prim) if default else None, doc
        )
    if shape == "plaintext":
        return RustField(fl, fid, "Text", "", None, doc)
    if shape == "rawdata":
        return RustField(fl, fid, "Vec<u8>", "", None, doc)
    held = msg_ident[fl.target.abbrev] if fl.target is not None else "Message"
    rtype = f"Vec<Option<{held}>>" if fl.is_list else f"Option<Box<{held}>>"
    group = group_const[fl.group.abbrev] if fl.group is not None else None
    return RustField(fl, fid, rtype, "", None, doc, target=held if fl.target else None, group=group)


def allowed_ids(f: RustField, groups: str) -> Expr:
    """The literal of the ids a field of a set or of any type may hold, an
    `Option<&[u16]>`: its group's list (`groups` is the path to the groups module),
    the ids themselves, or None (any message)."""
    if f.layout.allowed_ids is None:
        return "None"
    if f.group is not None:
        return f"Some({groups}{f.group})"
    return rs_ids("Some(&[", f.layout.allowed_ids, "])")


def render(lay: Layout) -> dict[str, str | bytes]:
    env = environment("rust", lay, **LINEBREAK, allowed_ids=allowed_ids)
    ctx = context(lay)
    jobs = {
        "Cargo.toml": ("Cargo.toml.j2", ctx),
        "README.md": ("README.md.j2", ctx),
        "src/lib.rs": ("lib.rs.j2", ctx),
        "src/enums.rs": ("enums.rs.j2", ctx),
        "src/messages.rs": ("messages.rs.j2", ctx),
        **{
            f"src/messages/{part['name']}.rs": ("messages_part.rs.j2", {**ctx, "part": part})
            for part in ctx["parts"]  # type: ignore[attr-defined]
        },
        "src/message.rs": ("message.rs.j2", ctx),
        "src/groups.rs": ("groups.rs.j2", ctx),
        "src/views.rs": ("views.rs.j2", ctx),
        "tests/roundtrip.rs": ("roundtrip.rs.j2", ctx),
        "tests/lsf.rs": ("lsf_test.rs.j2", ctx),
    }
    return render_backend(env, jobs, RUNTIME)
