"""The ROS 2 backend: an interface package (ament_cmake) of the spec, for robotics
engineers who run ROS 2: ``package.xml``, ``CMakeLists.txt`` (rosidl_generate_interfaces),
a ``msg/<Name>.msg`` per message, ``msg/ImcHeader.msg`` and ``msg/ImcAny.msg``, and a
README that says how IMC maps to it, names included.

The mapping, decided here once (`interface`) and read by the templates and by the
converter (`imcgen.tools.ros`):

- names by `imcgen.codegen.naming.RosNames` (ROS 2's rules, a bijection);
- every message starts with ``ImcHeader header`` (the packet's timestamp, source,
  destination and the payload's leftover bytes; unused in an inline message);
- integers and floats as the ROS 2 type of the same width; plaintext and rawdata as
  ``uint8[]`` (IMC text is any bytes, NUL included: a ROS 2 ``string`` is UTF-8 and
  NUL-terminated in C, so it would lose some);
- an enumeration's or bitfield's values, and a field's special values, as constants
  of the field's type, named by the enumeration's prefix (or the field) and the value;
- an inline message of one type as ``T[<=1]`` (empty: null), a list of one type as
  ``T[]`` with ``uint16[] <name>_nulls`` beside it (the positions of its null elements,
  which IMC allows), an inline of a set or of any type as ``ImcAny`` (the inner id and
  its fields' bytes, little-endian; id 65535: null), a list of those as ``ImcAny[]``.
"""

from __future__ import annotations

import re
import textwrap
import unicodedata
from dataclasses import dataclass
from typing import Literal

from imcgen.codegen.layout import FieldLayout, Layout, MessageLayout
from imcgen.codegen.naming import ROS_CONSTANT_RESERVED, RosNames, ros_constant_spelling, ros_free
from imcgen.codegen.render import environment, render_backend
from imcgen.spec.model import NULL_MESSAGE_ID, Enumeration, WireType

NAME = "ros2"
DESCRIPTION = "ROS 2 interface package (ament_cmake): a .msg per message, the name mapping"

#: how long it renders a large spec, relative to the others (see `Backend`)
COST = 0.4

#: each IMC wire type's ROS 2 type
ROS_TYPES = {
    "int8_t": "int8",
    "uint8_t": "uint8",
    "int16_t": "int16",
    "uint16_t": "uint16",
    "int32_t": "int32",
    "uint32_t": "uint32",
    "int64_t": "int64",
    "fp32_t": "float32",
    "fp64_t": "float64",
    "plaintext": "uint8[]",
    "rawdata": "uint8[]",
}

#: the helper types' names, as `naming.ROS_HELPER_TYPES` reserves them
HEADER_TYPE, ANY_TYPE = "ImcHeader", "ImcAny"

#: the header's fields: name, ROS 2 type, default (DUNE's, as an unset header encodes)
HEADER_FIELDS = (
    ("timestamp", "float64", "-1.0", "Time the packet was made (s since the Unix epoch)."),
    ("src", "uint16", "65535", "Source system's IMC address."),
    ("src_ent", "uint8", "255", "Source entity."),
    ("dst", "uint16", "65535", "Destination system's IMC address."),
    ("dst_ent", "uint8", "255", "Destination entity."),
)

#: what a field is in ROS 2: a value of a ROS 2 primitive type or array of it; `T[<=1]`;
#: `T[]` (its nulls beside it); ImcAny; ImcAny[]
Kind = Literal["value", "bytes", "text", "optional", "array", "any", "any_array"]

#: characters of the spec's descriptions that a .msg comment spells in ASCII (rosidl
#: writes the IDL it makes from a .msg as Latin-1)
_ASCII = {"π": "pi", "α": "alpha", "µ": "u", "°": "deg", "’": "'", "‘": "'", "“": '"', "”": '"'}


def ascii_text(text: str) -> str:
    """`text` in ASCII: the characters above spelled out, accents dropped, any other
    character as ``?``."""
    out = []
    for c in text:
        if ord(c) < 128:
            out.append(c)
        elif c in _ASCII:
            out.append(_ASCII[c])
        else:
            base = unicodedata.normalize("NFKD", c).encode("ascii", "ignore").decode()
            out.append(base or "?")
    return "".join(out)


def comment_lines(text: str, width: int = 86) -> list[str]:
    """A description as comment lines (ASCII, wrapped, paragraphs kept)."""
    lines: list[str] = []
    for para in re.split(r"\n\s*\n", ascii_text(text).strip()):
        words = " ".join(para.split())
        if words:
            if lines:
                lines.append("")
            lines.extend(textwrap.wrap(words, width, break_on_hyphens=False) or [""])
    return lines


@dataclass(frozen=True)
class RosConstant:
    type: str
    name: str
    value: int
    doc: str


@dataclass(frozen=True)
class RosField:
    """One field of a .msg."""

    #: the ROS 2 field name
    name: str
    #: its ROS 2 type as the .msg writes it ("float64", "EstimatedState[<=1]")
    type: str
    kind: Kind
    #: the IMC field (None for the header)
    layout: FieldLayout | None
    #: the ROS 2 message type it holds (kind optional/array)
    target: str | None
    #: the name of its `_nulls` field (kind array)
    nulls: str | None
    constants: tuple[RosConstant, ...]
    doc: tuple[str, ...]


@dataclass(frozen=True)
class RosMessage:
    layout: MessageLayout
    #: the ROS 2 type name
    name: str
    fields: tuple[RosField, ...]
    doc: tuple[str, ...]

    @property
    def abbrev(self) -> str:
        return self.layout.abbrev


class RosInterface:
    """A spec's ROS 2 interface package: what the templates write and the converter
    reads."""

    def __init__(
        self, package: str, version: str, names: RosNames, messages: tuple[RosMessage, ...]
    ) -> None:
        self.package = package
        self.version = version
        self.names = names
        self.messages = messages
        self._by_abbrev = {m.abbrev: m for m in messages}
        self._by_name = {m.name: m for m in messages}

    def by_abbrev(self, abbrev: str) -> RosMessage:
        return self._by_abbrev[abbrev]

    def by_name(self, name: str) -> RosMessage:
        return self._by_name[name]

    def type_name(self, name: str) -> str:
        """The full type name rosbag2 and rosbags use (``imc_msgs/msg/EstimatedState``)."""
        return f"{self.package}/msg/{name}"


def _fits(value: int, wire: WireType) -> bool:
    lo, hi = wire.min_value, wire.max_value
    return lo is not None and hi is not None and lo <= value <= hi


def _constants(
    f: FieldLayout, values: Enumeration, ros_type: str, taken: dict[str, tuple[str, int]]
) -> tuple[list[RosConstant], list[str]]:
    """A field's values as constants (one already made by another field with the same
    name, type and value is not made again), and a note for each left out."""
    prefix = values.prefix or f.abbrev
    out: list[RosConstant] = []
    notes: list[str] = []
    for v in values.values:
        if not _fits(v.id, f.wire):
            notes.append(f"{v.abbrev} ({v.id_text}) does not fit {ros_type}: left out.")
            continue
        name = ros_constant_spelling(prefix, v.abbrev)
        if taken.get(name) == (ros_type, v.id):
            continue
        name = ros_free(name, taken.keys() | ROS_CONSTANT_RESERVED)
        taken[name] = (ros_type, v.id)
        out.append(RosConstant(ros_type, name, v.id, ascii_text(" ".join(v.name.split()))))
    return out, notes


def _reaches(lay: Layout, start: str, goal: str) -> bool:
    """Whether message `start` holds `goal` through fields of one type (a .msg cannot
    hold itself)."""
    seen: set[str] = set()
    todo = [start]
    while todo:
        m = todo.pop()
        if m == goal:
            return True
        if m in seen:
            continue
        seen.add(m)
        todo.extend(f.target.abbrev for f in lay.by_abbrev[m].fields if f.target is not None)
    return False


def _typed(lay: Layout, m: MessageLayout, f: FieldLayout) -> bool:
    """Whether a field is written as its one type (not as ImcAny): shape inline or
    list, of a type that does not hold `m` back."""
    return f.target is not None and not _reaches(lay, f.target.abbrev, m.abbrev)


def _field(
    lay: Layout,
    names: RosNames,
    m: MessageLayout,
    f: FieldLayout,
    taken: dict[str, tuple[str, int]],
) -> RosField:
    name = names.fields[m.abbrev][f.abbrev]
    doc = [
        ascii_text(
            " ".join(f"{f.field.name}{f' ({f.field.unit})' if f.field.unit else ''}.".split())
        )
    ]
    if name != f.abbrev:
        doc[0] += f" IMC field {f.abbrev}."
    doc += comment_lines(f.field.description) if f.field.description.strip() else []
    constants: list[RosConstant] = []
    target = nulls = None
    kind: Kind
    if f.wire.kind in ("int", "float"):
        kind = "value"
        ros_type = ROS_TYPES[f.wire.name]
        for values in (f.values, f.specials):
            if values is not None:
                made, notes = _constants(f, values, ros_type, taken)
                constants += made
                doc += notes
    elif f.shape in ("plaintext", "rawdata"):
        kind = "text" if f.shape == "plaintext" else "bytes"
        ros_type = ROS_TYPES[f.wire.name]
        if kind == "text":
            doc.append("IMC plaintext: its bytes as they are (Latin-1 in IMC's JSON).")
    elif f.target is not None and _typed(lay, m, f):
        target = names.messages[f.target.abbrev]
        if f.shape == "inline":
            kind, ros_type = "optional", f"{target}[<=1]"
            doc.append("Empty: null.")
        else:
            kind, ros_type = "array", f"{target}[]"
            nulls = names.nulls[m.abbrev][f.abbrev]
    elif f.is_inline:
        kind, ros_type = "any", ANY_TYPE
        doc.append(_holds(f) + f" Id {NULL_MESSAGE_ID}: null.")
    else:
        kind, ros_type = "any_array", f"{ANY_TYPE}[]"
        doc.append(_holds(f) + f" Id {NULL_MESSAGE_ID}: a null element.")
    return RosField(name, ros_type, kind, f, target, nulls, tuple(constants), tuple(doc))


def _holds(f: FieldLayout) -> str:
    if f.allowed_ids is None:
        return "Holds a message of any type."
    if f.group is not None:
        return f"Holds a message of group {f.group.abbrev}."
    return "Holds one of ids " + ", ".join(str(i) for i in f.allowed_ids) + "."


def _message(lay: Layout, names: RosNames, m: MessageLayout) -> RosMessage:
    header = RosField(
        "header",
        HEADER_TYPE,
        "value",
        None,
        None,
        None,
        (),
        ("The packet's header (unused in an inline message).",),
    )
    fields = [header]
    taken: dict[str, tuple[str, int]] = {}
    for f in m.fields:
        rf = _field(lay, names, m, f, taken)
        fields.append(rf)
        if rf.nulls is not None:
            fields.append(
                RosField(
                    rf.nulls,
                    "uint16[]",
                    "value",
                    None,
                    None,
                    None,
                    (),
                    (
                        f"Positions in the IMC list of {rf.name}'s null elements (not in {rf.name}).",
                    ),
                )
            )
    title = ascii_text(" ".join(m.message.name.split()))
    doc = [f"{title} (IMC message {m.abbrev}, id {m.id})."]
    if m.deprecated:
        doc.append("Deprecated.")
    if m.message.description.strip():
        doc += ["", *comment_lines(m.message.description)]
    return RosMessage(m, names.messages[m.abbrev], tuple(fields), tuple(doc))


def _build(lay: Layout) -> RosInterface:
    spec = lay.spec
    typed_lists = {
        (m.abbrev, f.abbrev)
        for m in lay.messages
        for f in m.fields
        if f.shape == "list" and _typed(lay, m, f)
    }
    names = RosNames(spec, lambda msg, fld: (msg.abbrev, fld.abbrev) in typed_lists)
    nums = re.findall(r"\d+", spec.version)[:3]
    version = ".".join(str(int(n)) for n in (nums + ["0", "0", "0"])[:3])
    messages = tuple(_message(lay, names, m) for m in lay.messages)
    return RosInterface(names.package, version, names, messages)


def interface(lay: Layout) -> RosInterface:
    """The spec's ROS 2 interface package, built once per layout."""
    return lay.derived("ros2", _build)


def render(lay: Layout) -> dict[str, str | bytes]:
    ros = interface(lay)
    env = environment(NAME, lay, ros=ros, header_fields=HEADER_FIELDS)
    jobs: dict[str, tuple[str, dict[str, object]]] = {
        "package.xml": ("package.xml.j2", {}),
        "CMakeLists.txt": ("CMakeLists.txt.j2", {}),
        "README.md": ("README.md.j2", {"renamed": ros.names.renamed()}),
        f"msg/{HEADER_TYPE}.msg": ("ImcHeader.msg.j2", {}),
        f"msg/{ANY_TYPE}.msg": ("ImcAny.msg.j2", {}),
    }
    for m in ros.messages:
        jobs[f"msg/{m.name}.msg"] = ("message.msg.j2", {"m": m})
    return render_backend(env, jobs)
