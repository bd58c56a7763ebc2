"""C++17 backend: a CMake project with the library target ``imc::imc``.

This module holds only what a template can't express: the wire-type to C++ type
map, the literals, and the list of files to render; the identifiers are
``imcgen.codegen.naming``'s. The text is in ``templates/cpp/``; the
hand-written runtime (CRC-16, reader/writer, packet codec, JSON) is in
``runtime/cpp/`` and is copied into the output. Nothing runs but Python and
Jinja2: the templates write the style of the runtime's ``.clang-format``
(copied into the output) themselves, with ``imcgen.codegen.linebreak.cpp`` deciding the lines
whose wrapping depends on their length, and the runtime is kept formatted in
the repository.
"""

from __future__ import annotations

import re
from dataclasses import dataclass

from imcgen.codegen.layout import (
    FieldLayout,
    Layout,
    MessageLayout,
    Run,
)
from imcgen.codegen.linebreak import cpp as linebreak
from imcgen.codegen.naming import (
    CPP_MESSAGE_MEMBERS,
    cpp_escape,
    cpp_members,
    cpp_nested_enum,
    cpp_special,
    cpp_type,
)
from imcgen.codegen.render import RuntimeCopy, environment, render_backend, split_evenly
from imcgen.spec.model import Enumeration, Field, Message, Spec, Value

NAME = "cpp"
DESCRIPTION = "C++17 codec: a CMake project with target imc::imc (runtime, messages, JSON)"
#: how long it renders a large spec, relative to the others (see `Backend`)
COST = 2.0

#: The messages are split into translation units of about this compile cost
#: each (see compile_cost), so that a large spec compiles in parallel, in
#: sources of even size: IMC 5.4.31 makes 10.
COST_PER_SOURCE = 120.0

INT_TYPES = {
    "int8_t": "std::int8_t",
    "uint8_t": "std::uint8_t",
    "int16_t": "std::int16_t",
    "uint16_t": "std::uint16_t",
    "int32_t": "std::int32_t",
    "uint32_t": "std::uint32_t",
    "int64_t": "std::int64_t",
}
FLOAT_TYPES = {"fp32_t": "float", "fp64_t": "double"}

#: The runtime files copied into the output, relative to runtime/cpp/.
RUNTIME_FILES = (
    ".clang-format",
    "cmake/ImcGenerate.cmake",
    "include/imc/codec.hpp",
    "include/imc/compact.hpp",
    "include/imc/crc16.hpp",
    "include/imc/error.hpp",
    "include/imc/framer.hpp",
    "include/imc/json.hpp",
    "include/imc/message.hpp",
    "include/imc/view.hpp",
    "include/imc/wire.hpp",
    "src/codec.cpp",
    "src/compact.cpp",
    "src/crc16.cpp",
    "src/framer.cpp",
    "src/json.cpp",
    "src/message_alloc.cpp",
    "src/packet.cpp",
)

CPP_SUFFIXES = (".hpp", ".cpp", ".h", ".cc")

#: the runtime as the generated project carries it
RUNTIME = RuntimeCopy(
    "cpp",
    RUNTIME_FILES,
    note="(Runtime: copied from {path}.)",
    comments={".clang-format": "#", "cmake/ImcGenerate.cmake": "#"},
    finish=linebreak.fit_opening_comment,
)


# --- values ---------------------------------------------------------------------


def int_literal(value: int, wire: str) -> str:
    if wire == "int64_t" and value == -(1 << 63):
        return "-9223372036854775807 - 1"
    if wire == "uint32_t" and value > 0x7FFFFFFF:
        return f"{value}u"
    return str(value)


def float_literal(value: float, wire: str) -> str:
    text = repr(float(value))
    if text in ("inf", "-inf", "nan"):
        limits = f"std::numeric_limits<{FLOAT_TYPES[wire]}>"
        return {"inf": f"{limits}::infinity()", "-inf": f"-{limits}::infinity()"}.get(
            text, f"{limits}::quiet_NaN()"
        )
    return text + ("f" if wire == "fp32_t" else "")


def one_line(text: str) -> str:
    """A description as one comment line: whitespace collapsed, no trailing backslash."""
    return " ".join(text.split()).rstrip("\\").strip()


def sentence(text: str) -> str:
    """A description as a comment sentence, ending in a full stop."""
    t = one_line(text)
    return t if not t or t.endswith((".", "!", "?", ":")) else t + "."


# --- context --------------------------------------------------------------------
#
# The context is the layout with C++ spellings: each message and field holds its
# MessageLayout / FieldLayout (what it is, its sizes and runs) and adds only names,
# type names and literals; the templates switch on the layout's shape.


@dataclass(frozen=True)
class CppEnumerator:
    name: str
    value: Value
    doc: str

    @property
    def id(self) -> str:
        """The value as the spec writes it (a bitfield's in hex)."""
        return self.value.id_text


@dataclass(frozen=True)
class CppEnum:
    """An enum class: a global enumeration or bitfield, or a field's own (nested in
    its message)."""

    name: str
    underlying: str
    bitfield: bool
    doc: str
    enumerators: tuple[CppEnumerator, ...]

    def named(self, value: int) -> str | None:
        """The enumerator of a value the spec names."""
        return next((e.name for e in self.enumerators if e.value.id == value), None)


@dataclass(frozen=True)
class CppSpecial:
    """A special value of an integer field, as a constant of its message."""

    type: str
    name: str
    id: str
    doc: str


@dataclass(frozen=True)
class CppField:
    layout: FieldLayout
    member: str
    #: the member's type (an integer, float, enum class, string, bytes, inline
    #: handle or list)
    type: str
    #: the default as a literal of that type (shapes int, enum, bitfield: None for
    #: 0; float: always)
    default: str | None
    #: the enumerator the default names (shapes enum and bitfield)
    default_name: str | None
    doc: str

    @property
    def abbrev(self) -> str:
        return self.layout.abbrev


@dataclass(frozen=True)
class CppMessage:
    layout: MessageLayout
    name: str
    doc: str
    doc_short: str
    enums: tuple[CppEnum, ...]
    specials: tuple[CppSpecial, ...]
    fields: tuple[CppField, ...]
    #: the structs its fields hold by one type behind a pointer (declared before it),
    #: see `chunk_headers`
    refs: tuple[str, ...]
    #: the headers of the structs its lists hold by value (`Layout.holds_by_value`),
    #: which it includes: a list's element type is complete where the list is
    includes: tuple[str, ...]

    @property
    def abbrev(self) -> str:
        return self.layout.abbrev

    @property
    def file(self) -> str:
        """Its header, include/imc/messages/<file>.hpp."""
        return self.name

    @property
    def uses_enums(self) -> bool:
        return any(f.layout.global_values for f in self.fields)

    @property
    def uses_groups(self) -> bool:
        return any(f.layout.group is not None for f in self.fields)

    def run_fields(self, run: Run) -> list[CppField]:
        return [self.fields[i] for i in run.indexes]


def chunk_headers(chunk: list[CppMessage], lay: Layout) -> list[str]:
    """The message headers a translation unit of `chunk` includes: its messages' own
    and those of every message they hold by one type, transitively (`Layout.held`:
    TrexPlan holds TrexToken, which holds TrexAttribute; a header only declares them)."""
    held = lay.held_closure(m.abbrev for m in chunk)
    return sorted({m.file for m in chunk} | {cpp_type(a) for a in held})


def enum_context(e: Enumeration, name: str, underlying: str) -> CppEnum:
    values = []
    taken: set[str] = set()
    for v in e.values:
        ident = cpp_escape(v.abbrev, frozenset(taken))
        taken.add(ident)
        values.append(CppEnumerator(ident, v, one_line(v.name)))
    return CppEnum(
        name=name,
        underlying=underlying,
        bitfield=e.is_bitfield,
        doc=one_line(e.name) + (". " + one_line(e.description) if e.description else ""),
        enumerators=tuple(values),
    )


def global_enums(lay: Layout) -> list[CppEnum]:
    """Global enumerations and bitfields, each of the integer type the layout gives it."""
    spec = lay.spec
    return [
        enum_context(e, cpp_type(e.abbrev), INT_TYPES[lay.enum_width(e).name])
        for e in list(spec.enumerations) + list(spec.bitfields)
    ]


def field_type(f: FieldLayout, globals_: dict[str, CppEnum], by_value: bool = False) -> str:
    """The member type of a field not typed by an enumeration of its own; `by_value`:
    a message-list that holds its elements by value (`Layout.holds_by_value`)."""
    shape = f.shape
    if shape in ("enum", "bitfield") and f.global_values:
        assert f.values is not None
        return f"imc::{globals_[f.values.abbrev].name}"
    if shape in ("int", "enum", "bitfield"):
        return INT_TYPES[f.wire.name]
    if shape == "float":
        return FLOAT_TYPES[f.wire.name]
    if shape == "plaintext":
        return "std::string"
    if shape == "rawdata":
        return "std::vector<std::uint8_t>"
    if f.target is not None:
        handle = f"{'InlineValue' if by_value else 'Inline'}<{cpp_type(f.target.abbrev)}>"
    elif f.group is not None:
        handle = f"InlineOf<groups::{cpp_type(f.group.abbrev)}>"
    else:
        handle = "InlineAny"
    return f"std::vector<{handle}>" if f.is_list else handle


def _field_doc(f: Field) -> str:
    doc = one_line(f.name)
    if f.unit and f.unit not in ("Enumerated", "Bitfield"):
        doc += f" ({f.unit})"
    if f.description:
        doc += ". " + sentence(f.description)
    return doc


def message_context(lay: Layout, ml: MessageLayout, globals_: dict[str, CppEnum]) -> CppMessage:
    m = ml.message
    struct = cpp_type(m.abbrev)
    idents = cpp_members((f.abbrev for f in m.fields), struct)
    taken = set(idents) | CPP_MESSAGE_MEMBERS | {struct}
    enums: list[CppEnum] = []
    specials: list[CppSpecial] = []
    fields: list[CppField] = []
    for fl, member in zip(ml.fields, idents, strict=True):
        f = fl.field
        ctype = field_type(fl, globals_, lay.holds_by_value(fl))
        values: CppEnum | None = None
        if fl.values is not None:
            if fl.values.is_global:
                values = globals_[fl.values.abbrev]
            else:
                name = cpp_nested_enum(f, taken)
                values = enum_context(fl.values, name, INT_TYPES[f.type_name])
                enums.append(values)
                ctype = name
        if fl.specials is not None:
            for v in fl.specials.values:
                ident = cpp_special(f, v.abbrev, taken)
                specials.append(
                    CppSpecial(
                        INT_TYPES.get(f.type_name, "std::uint32_t"),
                        ident,
                        v.id_text,
                        one_line(v.name),
                    )
                )
        default = default_name = None
        if fl.shape in ("int", "enum", "bitfield") and f.default:
            default = int_literal(int(f.default), f.type_name)
            default_name = values.named(int(f.default)) if values is not None else None
        elif fl.shape == "float":
            default = float_literal(float(f.default or 0.0), f.type_name)
        fields.append(CppField(fl, member, ctype, default, default_name, _field_doc(f)))
    targets = {f.target.abbrev for f in ml.fields if f.target is not None} - {m.abbrev}
    by_value = {
        f.target.abbrev for f in ml.fields if f.target is not None and lay.holds_by_value(f)
    }
    refs = sorted(cpp_type(a) for a in targets - by_value)
    includes = sorted(cpp_type(a) for a in by_value)
    doc = f"{one_line(m.name)} ({m.id})."
    if m.description:
        doc += " " + sentence(m.description)
    return CppMessage(
        layout=ml,
        name=struct,
        doc=doc,
        doc_short=f"The message {one_line(m.name)} ({m.abbrev}, {m.id}).",
        enums=tuple(enums),
        specials=tuple(specials),
        fields=tuple(fields),
        refs=tuple(refs),
        includes=tuple(includes),
    )


def compile_cost(spec: Spec, m: Message) -> float:
    """An estimate of the compiler's work for a message's code, in MB of g++
    12's memory at -O2 (fitted to the 349 messages of IMC 5.4.31 compiled one
    per source; it explains 95% of their spread): a message-list's field
    instantiates a vector, its list visitor and its loops, and a list or inline
    field of a type read in line (one that nests nothing, or only messages
    that nest nothing) has that type's fields, and theirs, read in line."""
    cost = 2.0
    for f in m.fields:
        kind = f.type.kind
        if kind in ("int", "float"):
            cost += 0.13
        elif f.type_name == "message-list":
            cost += 5.1
        elif f.type_name == "message":
            one = f.allowed is not None and len(f.allowed) == 1
            cost += 1.35 if one else 0.77
        else:
            cost += 0.5
        target = spec.by_abbrev.get(f.message_type or "")
        # a type read in line (the runtime's IsReadInLine) adds its fields and
        # those of the messages it nests (none when it nests nothing)
        if (
            f.type.is_inline
            and target is not None
            and (not target.nests_messages or spec.nests_only_leaves(target))
        ):
            inner = [
                spec.by_abbrev[g.message_type or ""] for g in target.fields if g.type.is_inline
            ]
            cost += 0.14 * (len(target.fields) + sum(len(t.fields) for t in inner))
    return cost


def context(lay: Layout) -> dict[str, object]:
    spec = lay.spec
    enums = global_enums(lay)
    by_abbrev = {e.name: e for e in enums}
    globals_ = {
        e.abbrev: by_abbrev[cpp_type(e.abbrev)]
        for e in list(spec.enumerations) + list(spec.bitfields)
    }
    messages = [message_context(lay, ml, globals_) for ml in lay.by_id]
    groups = [
        {
            "name": cpp_type(g.group.abbrev),
            "abbrev": g.group.abbrev,
            "doc": one_line(g.group.name),
            "ids": list(g.ids),
        }
        for g in lay.groups
    ]
    ordered = [ml.message for ml in lay.by_id]
    chunks = split_evenly(messages, [compile_cost(spec, m) for m in ordered], COST_PER_SOURCE)
    sources = [f"src/messages_{i:02d}.cpp" for i in range(len(chunks))]
    version = re.match(r"\d+(\.\d+){0,3}", spec.version or "")
    return {
        "messages": messages,
        "by_abbrev": sorted(messages, key=lambda m: m.abbrev),
        "enums": enums,
        "groups": groups,
        "chunks": list(zip(sources, chunks)),
        "sources": sources,
        "runtime_sources": [p for p in RUNTIME_FILES if p.startswith("src/")],
        "headers": [p for p in RUNTIME_FILES if p.startswith("include/")],
        "project_version": version.group(0) if version else "0",
    }


# --- output ---------------------------------------------------------------------


def render(lay: Layout) -> dict[str, str | bytes]:
    ctx = context(lay)
    env = environment(NAME, lay, **linebreak.GLOBALS)
    env.filters.update(linebreak.FILTERS)
    jobs: dict[str, tuple[str, dict[str, object]]] = {
        "CMakeLists.txt": ("CMakeLists.txt.j2", ctx),
        "README.md": ("README.md.j2", ctx),
        "cmake/imcConfig.cmake.in": ("imcConfig.cmake.in.j2", ctx),
        "include/imc/imc.hpp": ("imc.hpp.j2", ctx),
        "include/imc/spec.hpp": ("spec.hpp.j2", ctx),
        "include/imc/sync.hpp": ("sync.hpp.j2", ctx),
        "include/imc/enums.hpp": ("enums.hpp.j2", ctx),
        "include/imc/messages.hpp": ("messages.hpp.j2", ctx),
        "include/imc/groups.hpp": ("groups.hpp.j2", ctx),
        "include/imc/views.hpp": ("views.hpp.j2", ctx),
        "src/factory.cpp": ("factory.cpp.j2", ctx),
    }
    for m in ctx["messages"]:  # type: ignore[attr-defined]
        jobs[f"include/imc/messages/{m.file}.hpp"] = ("message.hpp.j2", {**ctx, "m": m})
    for source, chunk in ctx["chunks"]:  # type: ignore[attr-defined]
        headers = chunk_headers(chunk, lay)
        jobs[source] = ("messages.cpp.j2", {**ctx, "chunk": chunk, "chunk_headers": headers})
    return render_backend(env, jobs, RUNTIME)
