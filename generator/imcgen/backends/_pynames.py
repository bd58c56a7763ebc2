"""Python identifiers from the spec's names: what the pure-Python package
(``imcgen.backends.python``) and the compiled module over the Rust crate
(``imcgen.backends.pyo3``) both spell, so that their classes and attributes can
never differ. One rule a kind of name; every escape is listed here.
"""

from __future__ import annotations

import keyword
import re

from ..model import Field, Message, Spec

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


def field_attrs(m: Message) -> list[str]:
    """The Python attributes of a message's fields, in order; two fields that would
    take one attribute are an error."""
    seen: dict[str, str] = {}
    for f in m.fields:
        attr = attr_name(f.abbrev)
        if attr in seen:
            raise ValueError(
                f"python backend: {m.abbrev} fields {seen[attr]!r} and {f.abbrev!r} "
                f"both map to the attribute {attr!r}"
            )
        seen[attr] = f.abbrev
    return list(seen)


def field_doc(f: Field) -> str:
    """A field's one-line summary: its name and unit ("Speed (m/s).")."""
    unit = f" ({f.unit})" if f.unit else ""
    return " ".join(f"{f.name}{unit}.".split())


class Names:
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
