"""The pure-Python backend: a package ``imc`` (``python/imc/``) for any spec.

This module holds the naming rules (Python identifiers from the spec's names),
the type map (wire types to Python types and ``struct`` format characters) and
the list of files. The text is in ``templates/python/``; the hand-written runtime
in ``runtime/python/`` is copied into the package.
"""

from __future__ import annotations

import json
import keyword
import re
import subprocess
import sys
import textwrap
from dataclasses import dataclass, field
from pathlib import Path

from .. import resources
from ..model import Enumeration, Field, Message, Spec
from ..render import environment

NAME = "python"
DESCRIPTION = "pure-Python package imc: message classes, codec, canonical JSON (python-pure)"

#: struct format character per fixed-size wire type
STRUCT_CHARS = {
    "int8_t": "b",
    "uint8_t": "B",
    "int16_t": "h",
    "uint16_t": "H",
    "int32_t": "i",
    "uint32_t": "I",
    "int64_t": "q",
    "fp32_t": "f",
    "fp64_t": "d",
}

#: Python type per wire type (inline types are computed per field)
PY_TYPES = {
    **{t: "int" for t in ("int8_t", "uint8_t", "int16_t", "uint16_t", "int32_t", "uint32_t")},
    "int64_t": "int",
    "fp32_t": "float",
    "fp64_t": "float",
    "plaintext": "str",
    "rawdata": "bytes",
}

#: the runtime helpers the messages module may import, with the wire types needing them
RUNTIME_HELPERS = {
    "check_inline": ("message",),
    "read_inline": ("message",),
    "read_list": ("message-list",),
    "write_inline": ("message",),
    "write_list": ("message-list",),
    "U16_PACK": ("plaintext", "rawdata"),
    "U16_UNPACK": ("plaintext", "rawdata"),
}

#: attributes every message class has; a field whose name would clash gets a "_"
RESERVED_ATTRS = frozenset(
    {"timestamp", "src", "src_ent", "dst", "dst_ent", "extra", "to_json", "from_json", "self"}
    # builtins the annotations in a message class's body use
    | {"bytes", "float", "int", "list", "str"}
)
#: class attributes of every message class; a nested enumeration that would clash gets "Enum"
RESERVED_CLASS_ATTRS = frozenset(
    {"ID", "ABBREV", "NAME", "FIXED_SIZE", "MIN_SIZE", "FLAGS", "DEPRECATED"}
)
#: module-level names of the package; a message, group or enumeration may not take them
RESERVED_MODULE_NAMES = frozenset(
    {
        "Any",
        "DEFAULT_MAX_DEPTH",
        "ERROR_KINDS",
        "FieldInfo",
        "IMCError",
        "IMPLEMENTATION",
        "MESSAGES",
        "Message",
        "Registry",
        "SPEC_MD5",
        "SPEC_NAME",
        "SPEC_VERSION",
        "crc16",
        "decode",
        "encode",
        "enum",
        "from_json",
        "pair",
        *RUNTIME_HELPERS,
    }
)

RUFF_ARGS = ["--isolated", "--line-length", "100", "--target-version", "py311"]


def runtime_root() -> Path:
    return resources.runtime_root("python")


# -- identifiers ----------------------------------------------------------------------


def camel(text: str) -> str:
    """'Attribute type' -> 'AttributeType'."""
    words = [w for w in re.split(r"[^0-9A-Za-z]+", text) if w]
    name = "".join(w[:1].upper() + w[1:] for w in words)
    if not name or name[0].isdigit():
        name = "E" + name
    return name


def attr_name(abbrev: str) -> str:
    """The Python attribute of a field: the abbrev in lower case (as imcpy does)."""
    name = abbrev.lower()
    if not name.isidentifier():
        name = "_".join(re.split(r"[^0-9a-z_]+", name)).strip("_") or "field"
        if name[0].isdigit():
            name = "f_" + name
    if keyword.iskeyword(name) or name in RESERVED_ATTRS:
        name += "_"
    return name


def member_name(abbrev: str) -> str:
    """An enumeration member: the value's abbrev; one starting with a digit gets "_"."""
    name = re.sub(r"[^0-9A-Za-z_]", "_", abbrev)
    if not name or name[0].isdigit():
        name = "_" + name
    if keyword.iskeyword(name) or name in ("name", "value"):
        name += "_"
    return name


def class_name(abbrev: str) -> str:
    name = re.sub(r"[^0-9A-Za-z_]", "_", abbrev)
    if not name or name[0].isdigit():
        name = "M" + name
    if keyword.iskeyword(name):
        name += "_"
    return name


def py_str(text: str) -> str:
    """A Python string literal in double quotes (a JSON string is one)."""
    return json.dumps(text, ensure_ascii=False)


def py_tuple(items: list[str]) -> str:
    """A tuple literal of already-quoted items (no trailing comma but for one item)."""
    if len(items) == 1:
        return f"({items[0]},)"
    return "(" + ", ".join(items) + ")"


def py_doc(text: str, indent: str) -> str:
    """A docstring literal: one line, or lines with the closing quotes on their own."""
    if "\n" not in text:
        return f'"""{text}"""'
    body = "\n".join((indent + line) if line else "" for line in text.split("\n"))
    return f'"""{body.lstrip()}\n{indent}"""'


def docstring(*paragraphs: str, width: int = 88) -> str:
    """The text of a docstring (without quotes): paragraphs wrapped, quotes escaped."""
    out = []
    for para in paragraphs:
        text = " ".join(para.split())
        if text:
            out.append("\n".join(textwrap.wrap(text, width, break_on_hyphens=False)))
    body = "\n\n".join(out).replace("\\", "\\\\").replace('"""', '\\"\\"\\"')
    if body.endswith('"'):
        body += " "
    return body


# -- template context -----------------------------------------------------------------


@dataclass
class EnumCtx:
    cls: str
    base: str  # "enum.IntEnum" or "enum.IntFlag"
    doc: str
    members: list[tuple[str, str]]


@dataclass
class FieldCtx:
    attr: str
    key: str
    wire: str
    hint: str
    default: str
    doc: str
    target: str | None = None  # FieldInfo.target: abbrev of the allowed message/group
    target_cls: str = "Message"  # the class for isinstance
    ids: str = ""  # the module dict of allowed ids
    enum_cls: str | None = None
    description: str = ""

    @property
    def comment_lines(self) -> list[str]:
        """The ``#:`` comment above the attribute: name, unit, description, values."""
        values = f" Values: {self.enum_cls}." if self.enum_cls else ""
        text = " ".join(f"{self.doc} {self.description}{values}".split())
        return textwrap.wrap(text, 84, break_on_hyphens=False)

    @property
    def docstring(self) -> str:
        """The property's docstring text (inline message fields)."""
        return docstring(self.doc, self.description, width=80)

    @property
    def slot(self) -> str:
        return "_" + self.attr if self.wire == "message" else self.attr

    @property
    def target_expr(self) -> str:
        """The expression a payload step reads into or writes from."""
        return f"self.{self.slot}"

    @property
    def is_property(self) -> bool:
        return self.wire == "message"

    @property
    def param_hint(self) -> str:
        return f"{self.hint} | None" if self.wire == "message-list" else self.hint

    @property
    def param_default(self) -> str:
        return "None" if self.wire == "message-list" else self.default


@dataclass
class OpCtx:
    """One step of reading/writing a payload: a run of fixed fields or one field."""

    kind: str  # "fixed", "plaintext", "rawdata", "message", "message-list"
    fields: list[FieldCtx]
    struct: str = ""
    size: int = 0

    @property
    def is_byte(self) -> bool:
        """A lone uint8_t, read as ``p[pos]`` (faster than a struct)."""
        return self.kind == "fixed" and [f.wire for f in self.fields] == ["uint8_t"]


@dataclass
class MessageCtx:
    cls: str
    abbrev: str
    id: int
    name: str
    doc: str
    bases: str
    fixed: str
    min_size: int
    flags: str
    deprecated: bool
    fields: list[FieldCtx]
    ops: list[OpCtx]
    enums: list[EnumCtx] = field(default_factory=list)


@dataclass
class GroupCtx:
    cls: str
    abbrev: str
    doc: str
    ids: str
    members: list[tuple[int, str]]


class _Names:
    """Module-level class names: messages, groups, global enumerations."""

    def __init__(self, spec: Spec) -> None:
        self.messages = {m.abbrev: class_name(m.abbrev) for m in spec.messages}
        taken = set(self.messages.values())
        self.groups: dict[str, str] = {}
        for g in spec.groups:
            name = class_name(g.abbrev)
            while name in taken:
                name += "Group"
            taken.add(name)
            self.groups[g.abbrev] = name
        for n in taken & RESERVED_MODULE_NAMES:
            raise ValueError(f"python backend: {n!r} is a name the package uses itself")
        self.enums: dict[tuple[str, str], str] = {}
        for kind, defs in (("enum", spec.enumerations), ("bitfield", spec.bitfields)):
            for e in defs:
                name = class_name(e.abbrev)
                while name in taken or name in RESERVED_MODULE_NAMES:
                    name += "Enum" if kind == "enum" else "Flags"
                taken.add(name)
                self.enums[(kind, e.abbrev)] = name


def _enum_ctx(e: Enumeration, cls: str) -> EnumCtx:
    bitfield = e.kind == "bitfield"
    members = []
    for v in e.values:
        literal = v.id_text if bitfield and v.id_text.lower().startswith("0x") else str(v.id)
        members.append((member_name(v.abbrev), literal))
    what = "Bitfield" if bitfield else "Enumeration"
    prefix = f" (prefix {e.prefix})" if e.prefix else ""
    return EnumCtx(
        cls=cls,
        base="enum.IntFlag" if bitfield else "enum.IntEnum",
        doc=docstring(f"{what} {e.name}{prefix}.", e.description, width=80),
        members=members,
    )


def _field_ctx(spec: Spec, m: Message, f: Field, names: _Names) -> FieldCtx:
    t = f.type
    unit = f" ({f.unit})" if f.unit else ""
    ctx = FieldCtx(
        attr=attr_name(f.abbrev),
        key=f.abbrev,
        wire=f.type_name,
        hint="",
        default="",
        doc=" ".join(f"{f.name}{unit}.".split()),
        description=f.description,
    )
    if t.kind in ("int", "float"):
        ctx.hint = PY_TYPES[f.type_name]
        number = f.default
        if t.kind == "int":
            ctx.default = str(int(number or 0))
        else:
            ctx.default = repr(float(number or 0.0))
    elif t.kind == "plaintext":
        ctx.hint, ctx.default = "str", '""'
    elif t.kind == "rawdata":
        ctx.hint, ctx.default = "bytes", 'b""'
    else:
        mt = f.message_type
        if mt is None:
            ctx.target, ctx.target_cls, ctx.ids = None, "Message", "_IDS_ANY"
        elif mt in names.messages:
            ctx.target, ctx.target_cls = mt, names.messages[mt]
            ctx.ids = f"_IDS_{ctx.target_cls}"
        else:
            ctx.target, ctx.target_cls = mt, names.groups[mt]
            ctx.ids = f"_IDS_{ctx.target_cls}"
        if t.kind == "message":
            ctx.hint, ctx.default = f"{ctx.target_cls} | None", "None"
        else:
            ctx.hint, ctx.default = f"list[{ctx.target_cls} | None]", "[]"
    return ctx


def struct_format(chars: str) -> str:
    """A struct format with repeats counted: "ddffff" -> "2d4f"."""
    return "".join(
        (str(len(run)) if len(run) > 1 else "") + run[0]
        for run in (m.group(0) for m in re.finditer(r"(.)\1*", chars))
    )


def _ops(fields: list[FieldCtx], structs: dict[str, str]) -> list[OpCtx]:
    ops: list[OpCtx] = []
    for fc in fields:
        char = STRUCT_CHARS.get(fc.wire)
        if char is None:
            ops.append(OpCtx(kind=fc.wire, fields=[fc]))
            continue
        if ops and ops[-1].kind == "fixed":
            ops[-1].fields.append(fc)
        else:
            ops.append(OpCtx(kind="fixed", fields=[fc]))
    for op in ops:
        if op.kind == "fixed":
            fmt = struct_format("".join(STRUCT_CHARS[fc.wire] for fc in op.fields))
            op.struct = structs.setdefault(fmt, f"_S_{fmt}")
            op.size = sum(_SIZES[fc.wire] for fc in op.fields)
    return ops


_SIZES = {
    "int8_t": 1,
    "uint8_t": 1,
    "int16_t": 2,
    "uint16_t": 2,
    "int32_t": 4,
    "uint32_t": 4,
    "int64_t": 8,
    "fp32_t": 4,
    "fp64_t": 8,
}


def _message_ctx(spec: Spec, m: Message, names: _Names, structs: dict[str, str]) -> MessageCtx:
    fields = [_field_ctx(spec, m, f, names) for f in m.fields]
    seen: dict[str, str] = {}
    for fc in fields:
        if fc.attr in seen:
            raise ValueError(
                f"python backend: {m.abbrev} fields {seen[fc.attr]!r} and {fc.key!r} "
                f"both map to the attribute {fc.attr!r}"
            )
        seen[fc.attr] = fc.key
    enums: list[EnumCtx] = []
    taken = set(RESERVED_CLASS_ATTRS)
    for f, fc in zip(m.fields, fields, strict=True):
        e = f.values
        if e is None or e.kind == "special":
            continue
        if e.is_global:
            fc.enum_cls = names.enums[(e.kind, e.abbrev)]
            continue
        cls = camel(f.name)
        while cls in taken:
            cls += "Enum" if e.kind == "enum" else "Flags"
        taken.add(cls)
        fc.enum_cls = f"{class_name(m.abbrev)}.{cls}"
        enums.append(_enum_ctx(e, cls))
    bases = [names.groups[g] for g in m.groups if g in names.groups] or ["Message"]
    size = m.fixed_payload_size
    return MessageCtx(
        cls=names.messages[m.abbrev],
        abbrev=m.abbrev,
        id=m.id,
        name=m.name,
        doc=docstring(f"{m.name} ({m.abbrev}, {m.id}).", m.description),
        bases=", ".join(bases),
        fixed=str(size),
        min_size=m.min_payload_size,
        flags=py_tuple([py_str(x) for x in m.flags]) if m.flags else "",
        deprecated=m.deprecated,
        fields=fields,
        ops=_ops(fields, structs),
        enums=enums,
    )


def context(spec: Spec) -> dict[str, object]:
    names = _Names(spec)
    structs: dict[str, str] = {}
    messages = [_message_ctx(spec, m, names, structs) for m in spec.messages]
    groups = []
    for g in spec.groups:
        members = sorted(
            (spec.by_abbrev[a].id, names.messages[a]) for a in g.members if a in spec.by_abbrev
        )
        groups.append(
            GroupCtx(
                cls=names.groups[g.abbrev],
                abbrev=g.abbrev,
                doc=docstring(
                    f"Message group {g.name}: the base class of "
                    f"{', '.join(cls for _, cls in members)}. A field of this group holds any "
                    "of them; the group itself is not instantiable.",
                    g.description,
                ),
                ids=f"_IDS_{names.groups[g.abbrev]}",
                members=members,
            )
        )
    global_enums = [
        _enum_ctx(e, names.enums[(e.kind, e.abbrev)]) for e in (*spec.enumerations, *spec.bitfields)
    ]
    used_kinds = {fc.wire for mc in messages for fc in mc.fields}
    helpers = [h for h, wires in RUNTIME_HELPERS.items() if used_kinds.intersection(wires)]
    # one dict of allowed ids per message used as a single inline target
    single_targets = sorted(
        {fc.target for mc in messages for fc in mc.fields if fc.target in names.messages},
        key=lambda a: spec.by_abbrev[a].id,
    )
    targets = [
        (f"_IDS_{names.messages[a]}", [(spec.by_abbrev[a].id, names.messages[a])])
        for a in single_targets
    ]
    return {
        "messages": messages,
        "groups": groups,
        "global_enums": global_enums,
        "structs": sorted(structs.items(), key=lambda kv: kv[1]),
        "helpers": helpers,
        "has_enums": bool(global_enums) or any(mc.enums for mc in messages),
        "single_targets": targets,
        "all_ids": sorted((mc.id, mc.cls) for mc in messages),
        "uses_any": any(fc.ids == "_IDS_ANY" for mc in messages for fc in mc.fields),
        "py_str": py_str,
        "py_tuple": py_tuple,
        "py_doc": py_doc,
        "docstring": docstring,
    }


# -- output ------------------------------------------------------------------------------


def _ruff(args: list[str], text: str, filename: str) -> str:
    proc = subprocess.run(
        [sys.executable, "-m", "ruff", *args, *RUFF_ARGS, "--stdin-filename", filename, "-"],
        input=text.encode("utf-8"),
        capture_output=True,
        check=False,
    )
    if proc.returncode != 0:
        detail = (proc.stderr or proc.stdout).decode(errors="replace")
        raise RuntimeError(f"ruff {args[0]} failed on {filename}: {detail}")
    return proc.stdout.decode("utf-8")


def ruff_format(text: str, filename: str) -> str:
    """The text as the project's ruff settings want it: lint fixes applied (import
    and ``__slots__``/``__all__`` order), then formatted."""
    fixed = _ruff(["check", "--fix", "--quiet"], text, filename)
    return _ruff(["format"], fixed, filename)


def runtime_file(spec: Spec, banner: str) -> str:
    source = (runtime_root() / "runtime.py").read_text(encoding="utf-8")
    note = "# Copied from runtime/python/runtime.py by imcgen: do not edit here, edit that file."
    return f"{banner}\n{note}\n{source}"


def render(spec: Spec) -> dict[str, str | bytes]:
    env = environment("python", spec)
    ctx = context(spec)
    banner = env.globals["banner"]("#")  # type: ignore[operator]
    files: dict[str, str | bytes] = {}
    for out, tpl in (
        ("imc/__init__.py", "__init__.py.j2"),
        ("imc/_pure/__init__.py", "_pure__init__.py.j2"),
        ("imc/_pure/messages.py", "messages.py.j2"),
        ("imc/_pure/_spec.py", "_spec.py.j2"),
    ):
        text = env.get_template(tpl).render(**ctx)
        files[out] = ruff_format(text, out)
    files["imc/_pure/runtime.py"] = ruff_format(
        runtime_file(spec, str(banner)), "imc/_pure/runtime.py"
    )
    files["imc/py.typed"] = f"{banner}\n"
    # one package, two implementations: maturin builds the compiled imc._native from
    # ../pyo3 into this folder, and `import imc` switches to it when it is there
    from . import pyo3

    init = files["imc/__init__.py"]
    assert isinstance(init, str)
    files.update(pyo3.package_files(spec, init))
    return files
