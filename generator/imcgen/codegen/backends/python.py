"""The Python backend: the package folder ``python/`` for any spec. It holds the
package ``imc`` with its pure-Python implementation (``imc/_pure``, python-pure),
the type stub of the compiled one (``imc/_native.pyi``; ``imc._native`` is the
pyo3 backend's crate, python-native) and the pyproject that has maturin build
that crate into the package.

This module holds the type map (wire types to Python types and ``struct`` format
characters) and the list of files. The Python identifiers are
``imcgen.codegen.naming``'s (the pyo3 backend spells the same), and how a long
line is wrapped ``imcgen.codegen.linebreak.python``'s. The text is in
``templates/python/``; the hand-written runtime in ``runtime/python/`` is copied
into the package as it is. Generating runs no process: the templates write
ruff's format.
"""

from __future__ import annotations

import json
import re
from collections.abc import Iterable
from dataclasses import dataclass, field

from imcgen.codegen.backends._shared import field_doc, package_version
from imcgen.codegen.layout import FieldLayout, Layout, MessageLayout, Shape
from imcgen.codegen.linebreak import STYLES, wrap_words
from imcgen.codegen.linebreak.python import GLOBALS as LINEBREAK
from imcgen.codegen.naming import (
    PY_RUNTIME_HELPERS,
    PyNames,
    py_field_attrs,
    py_ids,
    py_member,
    py_slot,
    py_struct,
)
from imcgen.codegen.render import RuntimeCopy, environment, render_backend
from imcgen.resources import runtime_root
from imcgen.spec.model import Enumeration

NAME = "python"
DESCRIPTION = (
    "package imc: message classes, codec, canonical JSON in pure Python (python-pure), "
    "with the stub and pyproject of the compiled module"
)
#: how long it renders a large spec, relative to the others (see `Backend`)
COST = 2.0

_INLINE: tuple[Shape, ...] = ("inline", "inline_set", "inline_any")
_LIST: tuple[Shape, ...] = ("list", "list_set", "list_any")

#: the runtime helpers the messages module may import, with the shapes needing them
RUNTIME_HELPERS: dict[str, tuple[Shape, ...]] = {
    "check_inline": _INLINE,
    "read_flags": ("bitfield",),
    "value_members": ("enum", "bitfield"),
    "read_inline": _INLINE,
    "read_list": _LIST,
    "write_inline": _INLINE,
    "write_list": _LIST,
    "U16_PACK": ("plaintext", "rawdata"),
    "U16_UNPACK": ("plaintext", "rawdata"),
}
# the names the package reserves for them are naming's
assert tuple(RUNTIME_HELPERS) == PY_RUNTIME_HELPERS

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

#: the ruff settings the generated Python is already formatted for (``ruff check`` and
#: ``ruff format --check`` with these accept it; generating runs neither)
RUFF_ARGS = [
    "--isolated",
    "--line-length",
    str(STYLES["python"].width),
    "--target-version",
    "py311",
]


# -- literals ---------------------------------------------------------------------------


_JSON = json.JSONEncoder(ensure_ascii=False)


def py_str(text: str) -> str:
    """A Python string literal in double quotes (a JSON string is one)."""
    return _JSON.encode(text)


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
            out.append("\n".join(wrap_words(text, width)))
    body = "\n\n".join(out).replace("\\", "\\\\").replace('"""', '\\"\\"\\"')
    if body.endswith('"'):
        body += " "
    return body


# -- orders: the names of an ``__all__`` (ruff's RUF022, "isort-style"), of a
# ``__slots__`` (RUF023, natural order) and of the members of a ``from``-import
# (isort's order, rule I001), as ``ruff check --fix`` leaves them

_DIGITS = frozenset("0123456789")
_RUN = re.compile(r"[0-9]+")


def _run_key(mo: re.Match[str]) -> str:
    run = mo.group(0)
    if run[0] == "0":
        return "0\x00" + run + "\x00"
    return "0\x01" + chr(len(run)) + run + "\x00"


def _natural(name: str) -> bytes:
    """A sort key for natural_compare's order (the same order, checked on random
    names, without a comparison function per pair): the name's UTF-8 bytes (whose
    order is the code points'), each run of digits written as "0" (where the digits'
    code points are; no other character is there), then a run starting with 0 as its
    digits, before any other, which go by length, then digits (by value), and an end
    below every digit."""
    return _RUN.sub(_run_key, name).encode("utf-8", "surrogatepass")


def _kind(name: str) -> int:
    """0 for a CONSTANT, 1 for a Class, 2 for anything else (ruff's and isort's
    reading of a name's case)."""
    if len(name) > 1 and name.isupper():
        return 0
    return 1 if name[:1].isupper() else 2


def _has_digits(names: list[str]) -> bool:
    return any(not _DIGITS.isdisjoint(n) for n in names)


# Without digits natural order is code-point order (natural_compare then compares
# character by character, a prefix first), so plain strings sort the same, faster.


def sort_all(names: Iterable[str]) -> list[str]:
    """The order ruff's fix (RUF022) gives an ``__all__``: constants, then classes,
    then the rest, each in natural order."""
    items = list(names)
    if not _has_digits(items):
        return sorted(items, key=lambda n: (_kind(n), n))
    return sorted(items, key=lambda n: (_kind(n), _natural(n)))


def sort_slots(names: Iterable[str]) -> list[str]:
    """The order ruff's fix (RUF023) gives a ``__slots__``: natural order."""
    items = list(names)
    if not _has_digits(items):
        return sorted(items)
    return sorted(items, key=_natural)


def sort_members(names: Iterable[str]) -> list[str]:
    """The order of the names of a ``from``-import (ruff's isort, I001): constants,
    then classes, then the rest, each in natural order ignoring case."""
    items = list(names)
    if not _has_digits(items):
        return sorted(items, key=lambda n: (_kind(n), n.lower(), n))
    return sorted(items, key=lambda n: (_kind(n), _natural(n.lower()), _natural(n)))


# -- template context -----------------------------------------------------------------


@dataclass
class EnumCtx:
    cls: str
    base: str  # "enum.IntEnum" or "enum.IntFlag"
    doc: str
    members: list[tuple[str, str]]


# The context is the layout with Python spellings: each message and field holds its
# MessageLayout / FieldLayout and adds names, type hints and literals; the templates
# switch on the layout's shape.


@dataclass
class FieldCtx:
    layout: FieldLayout
    attr: str
    hint: str
    default: str
    doc: str
    #: FieldInfo.target: the abbrev of the message or group it holds (not FieldLayout.target)
    info_target: str | None = None
    target_cls: str = "Message"  # the class for isinstance
    ids: str = ""  # the module dict of allowed ids
    enum_cls: str | None = None
    description: str = ""

    @property
    def key(self) -> str:
        """The spec's abbrev."""
        return self.layout.abbrev

    @property
    def comment_lines(self) -> list[str]:
        """The ``#:`` comment above the attribute: name, unit, description, values."""
        values = f" Values: {self.enum_cls}." if self.enum_cls else ""
        text = " ".join(f"{self.doc} {self.description}{values}".split())
        return wrap_words(text, 84)

    @property
    def docstring(self) -> str:
        """The property's docstring text (inline message, enumerated and bitfield
        fields)."""
        if self.enum_cls is None:
            return docstring(self.doc, self.description, width=80)
        what = "IntFlag" if self.layout.shape == "bitfield" else "IntEnum"
        defined = (
            "when every set bit is one of its flags"
            if self.layout.shape == "bitfield"
            else "when it defines the value"
        )
        reads = (
            f"Reads back as a {self.enum_cls} ({what}) {defined}, as a plain int otherwise; "
            "takes an int or a member."
        )
        return docstring(self.doc, self.description, reads, width=80)

    @property
    def members_var(self) -> str:
        """The module global holding the value -> member dict of the field's class."""
        assert self.enum_cls is not None
        return "_MEMBERS_" + self.enum_cls.replace(".", "__")

    @property
    def getter_hint(self) -> str:
        """The type the property reads back: the member's class or a plain int."""
        return f"{self.enum_cls} | int" if self.enum_cls else self.hint

    @property
    def slot(self) -> str:
        """Where the object keeps it: an inline message behind its property."""
        return py_slot(self.attr, self.is_property)

    @property
    def info_args(self) -> list[str]:
        """The arguments of the field's ``FieldInfo``, as literals (the wire type by
        the spec's name)."""
        args = [self.attr, self.key, self.layout.wire.name]
        return [py_str(a) for a in args + ([self.info_target] if self.info_target else [])]

    @property
    def target_expr(self) -> str:
        """The expression a payload step reads into or writes from."""
        return f"self.{self.slot}"

    @property
    def is_property(self) -> bool:
        """An inline message is a property (its setter checks the type), and so is a
        field of enumerated or bitfield values (its getter gives the member)."""
        return self.layout.is_inline or self.enum_cls is not None

    @property
    def param_hint(self) -> str:
        return f"{self.hint} | None" if self.layout.is_list else self.hint

    @property
    def param_default(self) -> str:
        return "None" if self.layout.is_list else self.default


@dataclass
class OpCtx:
    """One step of reading/writing a payload: a run of fixed-size fields (one
    ``struct``, `size` bytes, a lone fixed-size field included) or one variable-size
    field (no struct), which the template writes by its shape."""

    fields: list[FieldCtx]
    struct: str = ""
    size: int = 0

    @property
    def fixed(self) -> bool:
        return bool(self.struct)

    @property
    def is_byte(self) -> bool:
        """A lone uint8_t, read as ``p[pos]`` (faster than a struct)."""
        return self.fixed and [f.layout.wire.name for f in self.fields] == ["uint8_t"]


@dataclass
class MessageCtx:
    layout: MessageLayout
    cls: str
    doc: str
    bases: list[str]
    flags: str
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


def _enum_ctx(e: Enumeration, cls: str) -> EnumCtx:
    bitfield = e.kind == "bitfield"
    members = []
    for v in e.values:
        literal = v.id_text if bitfield and v.id_text.lower().startswith("0x") else str(v.id)
        members.append((py_member(v.abbrev), literal))
    what = "Bitfield" if bitfield else "Enumeration"
    prefix = f" (prefix {e.prefix})" if e.prefix else ""
    return EnumCtx(
        cls=cls,
        base="enum.IntFlag" if bitfield else "enum.IntEnum",
        doc=docstring(f"{what} {e.name}{prefix}.", e.description, width=80),
        members=members,
    )


def _field_ctx(fl: FieldLayout, attr: str, names: PyNames) -> FieldCtx:
    f = fl.field
    ctx = FieldCtx(
        layout=fl,
        attr=attr,
        hint="",
        default="",
        doc=field_doc(f),
        description=f.description,
    )
    if fl.shape in ("int", "enum", "bitfield", "float"):
        ctx.hint = PY_TYPES[f.type_name]
        number = f.default
        if fl.shape == "float":
            ctx.default = repr(float(number or 0.0))
        else:
            ctx.default = str(int(number or 0))
    elif fl.shape == "plaintext":
        ctx.hint, ctx.default = "str", '""'
    elif fl.shape == "rawdata":
        ctx.hint, ctx.default = "bytes", 'b""'
    else:
        if fl.target is not None:
            ctx.info_target, ctx.target_cls = fl.target.abbrev, names.messages[fl.target.abbrev]
            ctx.ids = py_ids(ctx.target_cls)
        elif fl.group is not None:
            ctx.info_target, ctx.target_cls = fl.group.abbrev, names.groups[fl.group.abbrev]
            ctx.ids = py_ids(ctx.target_cls)
        else:
            ctx.info_target, ctx.target_cls, ctx.ids = None, "Message", py_ids("ANY")
        if fl.is_inline:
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


def _ops(ml: MessageLayout, fields: list[FieldCtx], structs: dict[str, str]) -> list[OpCtx]:
    """The layout's runs as the codec's operations: a run of fixed-size fields (a lone
    one included) is one struct, a variable-size field an operation of its kind."""
    ops: list[OpCtx] = []
    for run in ml.runs:
        group = [fields[i] for i in run.indexes]
        lone = ml.fields[run.indexes[0]]
        if run.size is None and lone.is_variable:
            ops.append(OpCtx(fields=group))
            continue
        fmt = struct_format("".join(STRUCT_CHARS[fc.layout.wire.name] for fc in group))
        op = OpCtx(fields=group)
        op.struct = structs.setdefault(fmt, py_struct(fmt))
        op.size = run.size if run.size is not None else (lone.size or 0)
        ops.append(op)
    return ops


def _message_ctx(ml: MessageLayout, names: PyNames, structs: dict[str, str]) -> MessageCtx:
    m = ml.message
    fields = [
        _field_ctx(fl, attr, names) for fl, attr in zip(ml.fields, py_field_attrs(m), strict=True)
    ]
    enums: list[EnumCtx] = []
    classes = names.value_classes(m, [fl.values for fl in ml.fields])
    for fl, fc, value_class in zip(ml.fields, fields, classes, strict=True):
        if value_class is None:
            continue
        fc.enum_cls, nested = value_class
        if nested is not None and fl.values is not None:
            enums.append(_enum_ctx(fl.values, nested))
    bases = [names.groups[g] for g in m.groups if g in names.groups] or ["Message"]
    return MessageCtx(
        layout=ml,
        cls=names.messages[m.abbrev],
        doc=docstring(f"{m.name} ({m.abbrev}, {m.id}).", m.description),
        bases=bases,
        flags=py_tuple([py_str(x) for x in m.flags]) if m.flags else "",
        fields=fields,
        ops=_ops(ml, fields, structs),
        enums=enums,
    )


def context(lay: Layout) -> dict[str, object]:
    spec = lay.spec
    names = PyNames(spec)
    structs: dict[str, str] = {}
    messages = [_message_ctx(ml, names, structs) for ml in lay.messages]
    groups = []
    for gl in lay.groups:
        g = gl.group
        members = [(i, names.messages[spec.by_id[i].abbrev]) for i in gl.ids]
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
                ids=py_ids(names.groups[g.abbrev]),
                members=members,
            )
        )
    global_enums = [
        _enum_ctx(e, names.enums[(e.kind, e.abbrev)]) for e in (*spec.enumerations, *spec.bitfields)
    ]
    # the value -> member dict of each class a field reads its values back as
    value_members = {
        f.members_var: f.enum_cls for mc in messages for f in mc.fields if f.enum_cls is not None
    }
    shapes = {fl.shape for ml in lay.messages for fl in ml.fields}
    helpers = [h for h, needs in RUNTIME_HELPERS.items() if shapes.intersection(needs)]
    # one dict of allowed ids per message used as a single inline target
    single_targets = sorted(lay.targets, key=lambda a: spec.by_abbrev[a].id)
    targets = [
        (py_ids(names.messages[a]), [(spec.by_abbrev[a].id, names.messages[a])])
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
        "value_members": list(value_members.items()),
        "all_ids": sorted((mc.layout.id, mc.cls) for mc in messages),
        "registry_groups": [(py_str(g.abbrev), g.cls) for g in groups],
        "package_version": package_version(spec.version, spec.md5),
        "package_from_messages": PACKAGE_FROM_MESSAGES,
        "package_from_runtime": PACKAGE_FROM_RUNTIME,
        "package_from_framer": PACKAGE_FROM_FRAMER,
        "py_str": py_str,
        "py_tuple": py_tuple,
        "py_doc": py_doc,
        "docstring": docstring,
    }


#: what ``imc`` takes from ``imc._pure.messages`` besides the classes, and from the runtime
PACKAGE_FROM_MESSAGES = [
    "MESSAGES",
    "SPEC_MD5",
    "SPEC_NAME",
    "SPEC_VERSION",
    "WIRE_FINGERPRINT",
    "WIRE_FINGERPRINTS",
    "decode",
    "from_dict",
    "from_json",
]
#: what ``imc`` takes from the framer (imc._pure.framer; the compiled module has its own)
PACKAGE_FROM_FRAMER = ["Frame", "Framer", "Skipped", "frames"]
PACKAGE_FROM_RUNTIME = [
    "DEFAULT_MAX_DEPTH",
    "ERROR_KINDS",
    "BadCrc",
    "BadInline",
    "BadPayload",
    "BadSync",
    "BadValue",
    "IMCError",
    "Message",
    "OutOfRange",
    "TooDeep",
    "TooLong",
    "Truncated",
    "UnknownMessage",
    "crc16",
    "encode",
]


# -- output ------------------------------------------------------------------------------

#: the package's files rendered from templates/python/, by output path
TEMPLATES = {
    "imc/__init__.py": "__init__.py.j2",
    "imc/_pure/__init__.py": "_pure__init__.py.j2",
    "imc/_pure/messages.py": "messages.py.j2",
    "imc/_pure/_spec.py": "_spec.py.j2",
    "imc/_native.pyi": "_native.pyi.j2",
    "pyproject.toml": "pyproject.toml.j2",
    "README.md": "README.md.j2",
}


#: the hand-written runtime modules copied into imc/_pure/
RUNTIME_FILES = ("runtime.py", "framer.py")
#: the modules over the package's public API, for both implementations, copied into imc/
#: (the packages imc.lsf and imc.net, each module of their folder in runtime/python/)
PACKAGE_MODULES = tuple(
    f"{package}/{path.name}"
    for package in ("lsf", "net")
    for path in sorted((runtime_root("python") / package).glob("*.py"))
)
_NOTE = "Copied from {path} by imcgen: do not edit here, edit that file."


#: the runtime, and the modules over the package's public API, verbatim under the banner
#: (ruff-clean as they are in the repository, and so with the banner's comments on top)
RUNTIME = (
    RuntimeCopy("python", RUNTIME_FILES, note=_NOTE, dest="imc/_pure/", comment="#"),
    RuntimeCopy("python", PACKAGE_MODULES, note=_NOTE, dest="imc/", comment="#"),
    RuntimeCopy("python", ("build_backend.py",), note=_NOTE, dest="_build/", comment="#"),
)


def render(lay: Layout) -> dict[str, str | bytes]:
    """The package folder ``python/``: the package ``imc`` with the pure-Python
    implementation (``imc/_pure``), the type stub of the compiled one (``imc._native``,
    which maturin builds from the pyo3 backend's crate into this folder) and the
    pyproject that has maturin do so. The templates write every file already in
    ruff's format (``RUFF_ARGS``); generating runs no other process."""
    env = environment("python", lay, **LINEBREAK)
    env.filters.update(sort_all=sort_all, sort_slots=sort_slots, sort_members=sort_members)
    env.filters.update(py_str=py_str)
    ctx = context(lay)
    files = render_backend(env, {out: (tpl, ctx) for out, tpl in TEMPLATES.items()}, *RUNTIME)
    banner = env.globals["banner"]
    assert callable(banner)
    files["imc/py.typed"] = f"{banner('#')}\n"
    return files
