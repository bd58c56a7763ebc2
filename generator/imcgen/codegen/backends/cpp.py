"""C++17 backend: a CMake project with the library target ``imc::imc``.

This module holds only what a template can't express: C++ identifier rules
(keyword and macro escaping, nested type names), the wire-type to C++ type map,
and the list of files to render. The text is in ``templates/cpp/``; the
hand-written runtime (CRC-16, reader/writer, packet codec, JSON) is in
``runtime/cpp/`` and is copied into the output. Nothing runs but Python and
Jinja2: the templates write the style of the runtime's ``.clang-format``
(copied into the output) themselves, with ``_cpp_layout`` deciding the lines
whose wrapping depends on their length, and the runtime is kept formatted in
the repository.
"""

from __future__ import annotations

import functools
import re

from imcgen.codegen.backends import _cpp_layout
from imcgen.codegen.layout import (
    FieldLayout,
    Layout,
    MessageLayout,
    free_name,
    layout,
    unique_names,
)
from imcgen.codegen.render import RuntimeCopy, environment, render_backend, split_evenly
from imcgen.spec.model import Enumeration, Message, Spec

NAME = "cpp"
DESCRIPTION = "C++17 codec: a CMake project with target imc::imc (runtime, messages, JSON)"

#: The messages are split into translation units of about this compile cost
#: each (see compile_cost), so that a large spec compiles in parallel, in
#: sources of even size: IMC 5.4.31 makes 10.
COST_PER_SOURCE = 120.0

CPP_KEYWORDS = frozenset(
    [
        "alignas",
        "alignof",
        "and",
        "and_eq",
        "asm",
        "auto",
        "bitand",
        "bitor",
        "bool",
        "break",
        "case",
        "catch",
        "char",
        "char8_t",
        "char16_t",
        "char32_t",
        "class",
        "compl",
        "concept",
        "const",
        "consteval",
        "constexpr",
        "constinit",
        "const_cast",
        "continue",
        "co_await",
        "co_return",
        "co_yield",
        "decltype",
        "default",
        "delete",
        "do",
        "double",
        "dynamic_cast",
        "else",
        "enum",
        "explicit",
        "export",
        "extern",
        "false",
        "float",
        "for",
        "friend",
        "goto",
        "if",
        "inline",
        "int",
        "long",
        "mutable",
        "namespace",
        "new",
        "noexcept",
        "not",
        "not_eq",
        "nullptr",
        "operator",
        "or",
        "or_eq",
        "private",
        "protected",
        "public",
        "register",
        "reinterpret_cast",
        "requires",
        "return",
        "short",
        "signed",
        "sizeof",
        "static",
        "static_assert",
        "static_cast",
        "struct",
        "switch",
        "template",
        "this",
        "thread_local",
        "throw",
        "true",
        "try",
        "typedef",
        "typeid",
        "typename",
        "union",
        "unsigned",
        "using",
        "virtual",
        "void",
        "volatile",
        "wchar_t",
        "while",
        "xor",
        "xor_eq",
        "final",
        "override",
        "import",
        "module",
    ]
)

#: Macros that standard or POSIX headers (or GNU mode) may define.
MACROS = frozenset(
    [
        "NULL",
        "EOF",
        "BUFSIZ",
        "FILENAME_MAX",
        "FOPEN_MAX",
        "TMP_MAX",
        "L_tmpnam",
        "SEEK_SET",
        "SEEK_CUR",
        "SEEK_END",
        "EXIT_SUCCESS",
        "EXIT_FAILURE",
        "RAND_MAX",
        "MB_CUR_MAX",
        "CHAR_BIT",
        "INFINITY",
        "NAN",
        "HUGE_VAL",
        "HUGE_VALF",
        "FP_NAN",
        "FP_INFINITE",
        "FP_ZERO",
        "FP_NORMAL",
        "FP_SUBNORMAL",
        "DOMAIN",
        "SING",
        "OVERFLOW",
        "UNDERFLOW",
        "TLOSS",
        "PLOSS",
        "EDOM",
        "ERANGE",
        "EILSEQ",
        "EPERM",
        "ENOENT",
        "ESRCH",
        "EINTR",
        "EIO",
        "ENXIO",
        "E2BIG",
        "ENOEXEC",
        "EBADF",
        "ECHILD",
        "EAGAIN",
        "ENOMEM",
        "EACCES",
        "EFAULT",
        "EBUSY",
        "EEXIST",
        "EXDEV",
        "ENODEV",
        "ENOTDIR",
        "EISDIR",
        "EINVAL",
        "ENFILE",
        "EMFILE",
        "ENOTTY",
        "EFBIG",
        "ENOSPC",
        "ESPIPE",
        "EROFS",
        "EMLINK",
        "EPIPE",
        "ETIMEDOUT",
        "ECONNREFUSED",
        "ENOTSUP",
        "ENOSYS",
        "EOVERFLOW",
        "ECANCELED",
        "assert",
        "errno",
        "stdin",
        "stdout",
        "stderr",
        "linux",
        "unix",
        "i386",
        "major",
        "minor",
        "offsetof",
        "setjmp",
        "va_arg",
        "va_start",
        "va_end",
    ]
)

#: Names every message type already has (its base class and its own declarations).
MESSAGE_MEMBERS = frozenset(
    [
        "header",
        "extra",
        "ID",
        "ABBREV",
        "IS_FIXED",
        "NESTS_MESSAGES",
        "NESTS_ONLY_LEAVES",
        "MIN_SIZE",
        "DEPRECATED",
        "FLAGS",
        "for_each_field",
        "message_id",
        "message_abbrev",
        "create",
        "clone",
        "payload_size",
        "encode_fields",
        "decode_fields",
        "decode_with",
        "visit_fields",
        "fields_equal",
        "Message",
        "Header",
        "Writer",
        "Reader",
        "FieldVisitor",
        "ConstFieldVisitor",
        "imc",
        "std",
        # the parameters of the generated member functions, which a field of
        # the same name would shadow (-Wshadow)
        "self",
        "visit",
        "decoder",
        "writer",
        "reader",
        "visitor",
    ]
)

#: Names in namespace imc that message, enum and group names must not take.
NAMESPACE_NAMES = frozenset(
    [
        "Message",
        "Header",
        "Inline",
        "InlineOf",
        "InlineAny",
        "InlineBase",
        "AnyMessage",
        "ListRef",
        "InlineRef",
        "FieldVisitor",
        "ConstFieldVisitor",
        "Reader",
        "Writer",
        "ByteOrder",
        "ByteView",
        "Errc",
        "Error",
        "Result",
        "DecodeOptions",
        "is_bitfield",
        "any",
        "decode",
        "encode",
        "packet_size",
        "crc16",
        "make_message",
        "message_id",
        "message_abbrev",
        "error_name",
        "detail",
        "framing",
        "groups",
        "json",
        "spec",
        "std",
    ]
)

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
    "include/imc/codec.hpp",
    "include/imc/crc16.hpp",
    "include/imc/error.hpp",
    "include/imc/framer.hpp",
    "include/imc/json.hpp",
    "include/imc/message.hpp",
    "include/imc/wire.hpp",
    "src/codec.cpp",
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
    comments={".clang-format": "#"},
    finish=_cpp_layout.fit_opening_comment,
)


#: names no identifier of the generated code may take
_RESERVED = CPP_KEYWORDS | MACROS
_TYPE_RESERVED = _RESERVED | NAMESPACE_NAMES
_MEMBER_RESERVED = _RESERVED | MESSAGE_MEMBERS


# --- identifiers ----------------------------------------------------------------

_NOT_IDENT = re.compile(r"[^A-Za-z0-9_]")
_NOT_ALNUM = re.compile(r"[^A-Za-z0-9]+")


def spell(name: str) -> str:
    """A spec name as a C++ identifier: other characters as underscores, a leading
    digit behind an underscore."""
    ident = _NOT_IDENT.sub("_", name)
    return "_" + ident if ident[:1].isdigit() else ident


def escape(name: str, taken: frozenset[str] = frozenset()) -> str:
    """A C++ identifier for a spec name, by the layout's one policy: keywords,
    macros and taken names get a trailing underscore."""
    return free_name(spell(name), _RESERVED | taken if taken else _RESERVED)


def camel(name: str) -> str:
    """z_units -> ZUnits, camId -> CamId."""
    parts = [p for p in _NOT_ALNUM.split(name) if p]
    return "".join(p[:1].upper() + p[1:] for p in parts) or "Value"


@functools.cache
def type_name(name: str) -> str:
    """A message, group or global enumeration name in namespace imc."""
    return free_name(spell(name), _TYPE_RESERVED)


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


def enum_context(e: Enumeration, name: str, underlying: str) -> dict[str, object]:
    values = []
    taken: set[str] = set()
    for v in e.values:
        ident = escape(v.abbrev, frozenset(taken))
        taken.add(ident)
        values.append({"name": ident, "id": v.id_text, "doc": one_line(v.name)})
    return {
        "name": name,
        "underlying": underlying,
        "bitfield": e.is_bitfield,
        "doc": one_line(e.name) + (". " + one_line(e.description) if e.description else ""),
        "enumerators": values,
    }


def global_enums(lay: Layout) -> list[dict[str, object]]:
    """Global enumerations and bitfields, each of the integer type the layout gives it."""
    spec = lay.spec
    return [
        enum_context(e, type_name(e.abbrev), INT_TYPES[lay.enum_width(e).name])
        for e in list(spec.enumerations) + list(spec.bitfields)
    ]


def field_type(f: FieldLayout, globals_: dict[str, dict[str, object]]) -> str:
    """The member type: integer, float, enum class, string, bytes, inline handle or list."""
    shape = f.shape
    if shape in ("int", "enum", "bitfield"):
        if f.values is not None and f.values.is_global:
            return f"imc::{globals_[f.values.abbrev]['name']}"
        return INT_TYPES[f.wire.name]
    if shape == "float":
        return FLOAT_TYPES[f.wire.name]
    if shape == "plaintext":
        return "std::string"
    if shape == "rawdata":
        return "std::vector<std::uint8_t>"
    if f.target is not None:
        handle = f"Inline<{type_name(f.target.abbrev)}>"
    elif f.group is not None:
        handle = f"InlineOf<groups::{type_name(f.group.abbrev)}>"
    else:
        handle = "InlineAny"
    return f"std::vector<{handle}>" if f.is_list else handle


def enum_value_name(
    f: FieldLayout,
    value: int,
    local: list[dict[str, object]],
    globals_: dict[str, dict[str, object]],
) -> str | None:
    """The C++ name of a field's enumeration value, when the field is typed by an
    enumeration or bitfield and the value has a name."""
    if f.values is None:
        return None
    v = f.values.value_by_id(value)
    if v is None:
        return None
    ctx = globals_.get(f.values.abbrev) if f.values.is_global else (local[-1] if local else None)
    if ctx is None:
        return None
    enumerators = ctx["enumerators"]
    assert isinstance(enumerators, list)
    return next((str(e["name"]) for e in enumerators if e["id"] == v.id_text), None)


def message_context(ml: MessageLayout, globals_: dict[str, dict[str, object]]) -> dict[str, object]:
    m = ml.message
    struct = type_name(m.abbrev)
    idents = unique_names((f.abbrev for f in m.fields), spell, _MEMBER_RESERVED | {struct})
    members = dict(zip((f.abbrev for f in m.fields), idents))
    taken = set(members.values()) | MESSAGE_MEMBERS | {struct}
    enums = []
    specials = []
    fields = []
    for fl in ml.fields:
        f = fl.field
        ctype = field_type(fl, globals_)
        default = f.default
        init = ""
        if fl.values is not None and not fl.values.is_global:
            name = free_name(camel(f.abbrev), taken | _RESERVED)
            taken.add(name)
            enums.append(enum_context(fl.values, name, INT_TYPES[f.type_name]))
            ctype = name
        if fl.specials is not None:
            for v in fl.specials.values:
                ident = escape(f"{f.abbrev.upper()}_{v.abbrev}", frozenset(taken))
                taken.add(ident)
                specials.append(
                    {
                        "type": INT_TYPES.get(f.type_name, "std::uint32_t"),
                        "name": ident,
                        "id": v.id_text,
                        "doc": one_line(v.name),
                    }
                )
        if f.type.kind == "int":
            if default is not None and default != 0:
                lit = int_literal(int(default), f.type_name)
                init = (
                    f" = {lit}" if ctype.startswith("std::") else f" = static_cast<{ctype}>({lit})"
                )
                named = enum_value_name(fl, int(default), enums, globals_)
                if named is not None:
                    init = f" = {ctype}::{named}"
            else:
                init = "{}" if not ctype.startswith("std::") else " = 0"
        elif f.type.kind == "float":
            init = " = " + float_literal(float(default or 0.0), f.type_name)
        doc = one_line(f.name)
        if f.unit and f.unit not in ("Enumerated", "Bitfield"):
            doc += f" ({f.unit})"
        if f.description:
            doc += ". " + sentence(f.description)
        fields.append(
            {
                "abbrev": f.abbrev,
                "member": members[f.abbrev],
                "variable": f.is_variable,
                "type": ctype,
                "init": init,
                "doc": doc,
            }
        )
    refs = sorted(
        {
            type_name(f.target.abbrev)
            for f in ml.fields
            if f.target is not None and type_name(f.target.abbrev) != struct
        }
    )
    doc = f"{one_line(m.name)} ({m.id})."
    doc_short = f"The message {one_line(m.name)} ({m.abbrev}, {m.id})."
    if m.description:
        doc += " " + sentence(m.description)
    return {
        "name": struct,
        "file": struct,
        "abbrev": m.abbrev,
        "doc_short": doc_short,
        "refs": refs,
        "uses_enums": any(str(f["type"]).startswith("imc::") for f in fields),
        "uses_groups": any("groups::" in str(f["type"]) for f in fields),
        "id": m.id,
        "doc": doc,
        "deprecated": m.deprecated,
        "flags": list(m.flags),
        "fixed": ml.is_fixed,
        "nests_messages": ml.nests_messages,
        "nests_only_leaves": ml.nests_only_leaves,
        "min_size": ml.min_size,
        "base_size": ml.base_size,
        "enums": enums,
        "specials": specials,
        "fields": fields,
        "decode_runs": [[fields[i] for i in run.indexes] for run in ml.runs],
    }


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


def context(spec: Spec) -> dict[str, object]:
    lay = layout(spec)
    enums = global_enums(lay)
    by_abbrev = {str(e["name"]): e for e in enums}
    globals_ = {
        e.abbrev: by_abbrev[type_name(e.abbrev)]
        for e in list(spec.enumerations) + list(spec.bitfields)
    }
    messages = [message_context(ml, globals_) for ml in lay.by_id]
    groups = [
        {
            "name": type_name(g.group.abbrev),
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
        "by_abbrev": sorted(messages, key=lambda m: str(m["abbrev"])),
        "enums": enums,
        "groups": groups,
        "chunks": list(zip(sources, chunks)),
        "sources": sources,
        "runtime_sources": [p for p in RUNTIME_FILES if p.startswith("src/")],
        "headers": [p for p in RUNTIME_FILES if p.startswith("include/")],
        "project_version": version.group(0) if version else "0",
    }


# --- output ---------------------------------------------------------------------


def render(spec: Spec) -> dict[str, str | bytes]:
    ctx = context(spec)
    env = environment(NAME, spec, **_cpp_layout.globals_())
    env.filters.update(_cpp_layout.filters())
    jobs: dict[str, tuple[str, dict[str, object]]] = {
        "CMakeLists.txt": ("CMakeLists.txt.j2", ctx),
        "README.md": ("README.md.j2", ctx),
        "cmake/imcConfig.cmake.in": ("imcConfig.cmake.in.j2", ctx),
        "cmake/ImcGenerate.cmake": ("ImcGenerate.cmake.j2", ctx),
        "include/imc/imc.hpp": ("imc.hpp.j2", ctx),
        "include/imc/spec.hpp": ("spec.hpp.j2", ctx),
        "include/imc/sync.hpp": ("sync.hpp.j2", ctx),
        "include/imc/enums.hpp": ("enums.hpp.j2", ctx),
        "include/imc/messages.hpp": ("messages.hpp.j2", ctx),
        "include/imc/groups.hpp": ("groups.hpp.j2", ctx),
        "src/factory.cpp": ("factory.cpp.j2", ctx),
    }
    for m in ctx["messages"]:  # type: ignore[attr-defined]
        jobs[f"include/imc/messages/{m['file']}.hpp"] = ("message.hpp.j2", {**ctx, "m": m})
    for source, chunk in ctx["chunks"]:  # type: ignore[attr-defined]
        headers = sorted({m["file"] for m in chunk} | {r for m in chunk for r in m["refs"]})
        jobs[source] = ("messages.cpp.j2", {**ctx, "chunk": chunk, "chunk_headers": headers})
    return render_backend(env, jobs, RUNTIME)
