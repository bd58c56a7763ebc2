"""Python identifiers from the spec's names: what the pure-Python package
(``imcgen.codegen.backends.python``) and the compiled module over the Rust crate
(``imcgen.codegen.backends.pyo3``) both spell, so that their classes and attributes can
never differ. One rule a kind of name; every escape is listed here.
"""

from __future__ import annotations

import keyword
import re

from imcgen.codegen.layout import Shape, free_name, unique_names
from imcgen.spec.model import Field, Message, Spec

_INLINE: tuple[Shape, ...] = ("inline", "inline_set", "inline_any")
_LIST: tuple[Shape, ...] = ("list", "list_set", "list_any")

#: the runtime helpers the messages module may import, with the shapes needing them
RUNTIME_HELPERS: dict[str, tuple[Shape, ...]] = {
    "check_inline": _INLINE,
    "read_inline": _INLINE,
    "read_list": _LIST,
    "write_inline": _INLINE,
    "write_list": _LIST,
    "U16_PACK": ("plaintext", "rawdata"),
    "U16_UNPACK": ("plaintext", "rawdata"),
}

#: attributes every message class has; a field whose name would clash gets a "_"
RESERVED_ATTRS = frozenset(
    {"timestamp", "src", "src_ent", "dst", "dst_ent", "extra", "to_json", "from_json", "self"}
    # builtins the annotations in a message class's body use
    | {"bytes", "float", "int", "list", "str"}
)
#: class attributes of every message class; a nested enumeration that would clash gets "_"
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
        "Frame",
        "Framer",
        "IMCError",
        "IMPLEMENTATION",
        "MESSAGES",
        "Message",
        "Registry",
        "SPEC_MD5",
        "SPEC_NAME",
        "SPEC_VERSION",
        "Skipped",
        "crc16",
        "decode",
        "encode",
        "enum",
        "frames",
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


def attr_spelling(abbrev: str) -> str:
    """A field's abbrev as a Python attribute: in lower case (as imcpy has it), other
    characters as underscores, a leading digit behind "f_"."""
    name = abbrev.lower()
    if not name.isidentifier():
        name = "_".join(re.split(r"[^0-9a-z_]+", name)).strip("_") or "field"
        if name[0].isdigit():
            name = "f_" + name
    return name


#: what no attribute may be: the keywords and the attributes every message has
RESERVED_ATTR_NAMES = frozenset(keyword.kwlist) | RESERVED_ATTRS
_KEYWORDS = frozenset(keyword.kwlist)


def attr_name(abbrev: str) -> str:
    """The Python attribute of a field alone (keywords and reserved names get "_")."""
    return free_name(attr_spelling(abbrev), RESERVED_ATTR_NAMES)


def member_name(abbrev: str) -> str:
    """An enumeration member: the value's abbrev; one starting with a digit gets "_"."""
    name = re.sub(r"[^0-9A-Za-z_]", "_", abbrev)
    if not name or name[0].isdigit():
        name = "_" + name
    if keyword.iskeyword(name) or name in ("name", "value"):
        name += "_"
    return name


def class_spelling(abbrev: str) -> str:
    """A spec name as a Python class name (other characters as underscores, a leading
    digit behind "M")."""
    name = re.sub(r"[^0-9A-Za-z_]", "_", abbrev)
    if not name or name[0].isdigit():
        name = "M" + name
    return name


def class_name(abbrev: str) -> str:
    return free_name(class_spelling(abbrev), _KEYWORDS)


def field_attrs(m: Message) -> list[str]:
    """The Python attributes of a message's fields, in order, by the layout's one name
    policy: a keyword, a reserved attribute or one an earlier field took gets "_"."""
    return unique_names((f.abbrev for f in m.fields), attr_spelling, RESERVED_ATTR_NAMES)


def field_doc(f: Field) -> str:
    """A field's one-line summary: its name and unit ("Speed (m/s).")."""
    unit = f" ({f.unit})" if f.unit else ""
    return " ".join(f"{f.name}{unit}.".split())


class Names:
    """Module-level class names: messages, groups, global enumerations, by the layout's
    one name policy (a keyword, a name the package uses itself or one taken before gets
    "_")."""

    def __init__(self, spec: Spec) -> None:
        reserved = frozenset(keyword.kwlist) | RESERVED_MODULE_NAMES
        abbrevs = [m.abbrev for m in spec.messages]
        abbrevs += [g.abbrev for g in spec.groups]
        kinds = [("enum", e.abbrev) for e in spec.enumerations]
        kinds += [("bitfield", e.abbrev) for e in spec.bitfields]
        names = unique_names([*abbrevs, *(a for _, a in kinds)], class_spelling, reserved)
        n = len(spec.messages)
        self.messages = dict(zip((m.abbrev for m in spec.messages), names[:n]))
        self.groups = dict(zip((g.abbrev for g in spec.groups), names[n : len(abbrevs)]))
        self.enums: dict[tuple[str, str], str] = dict(zip(kinds, names[len(abbrevs) :]))
