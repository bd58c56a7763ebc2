"""Identifiers, for every backend, in one place (as prost-build's ``ident.rs``): how a
spec's name is cut into words and put in a case, each language's reserved words as data,
and the one escape rule. Every identifier a backend writes is made here.

- **Words.** `words` cuts a name at every character that is not an ASCII letter or digit,
  at a change of case (``camId``: cam, Id; ``TCPRequest``: TCP, Request) and between a
  run of digits and the lowercase letters after it (``x2y``: x2, y).
- **Cases.** `camel` (``z_units``: ZUnits), `snake` (``camId``: cam_id) and
  `upper_snake` (CAM_ID) join the words; each is "" for a name without words, for which
  each language has its fallback below.
- **Identifiers.** What is not one in a language (a leading digit, another character)
  is spelled by the language's rule: C++ puts a leading digit behind ``_`` and other
  characters as ``_``; Rust puts ``f_`` before a field, ``V_`` before a constant,
  ``M`` before a type; Python ``f_`` before an attribute, ``M`` before a class, ``_``
  before an enumeration member, ``E`` before a nested enumeration.
- **The one escape rule** (`free_name`, `unique_names`): a spelling that is reserved in
  its scope (a keyword, a name the language's runtime or the generated code already
  uses: the tables below) or that an earlier name of the same scope took gets ``_``
  appended until it is free; names are taken in spec order, so the first keeps its
  spelling. Rust alone writes a keyword as a raw identifier (``r#type``), but for those
  that cannot be one (``self``, ``crate``, ...), which take the ``_``.
- **ROS 2** (`RosNames`) allows no trailing ``_`` and no ``__``, so its escape rule
  numbers a name instead (``num_samples_2``, ``ImcHeader2``); a name that already
  follows ROS 2's rules keeps its spelling, any other is put in its case (``numSamples``:
  ``num_samples``), and the mapping is one-to-one, inverted by the same object.
- **A field's own enumeration or bitfield** (`enum_in_message`) is a type named after
  the field, in CamelCase, in its message's scope: nested in the message's type where
  the language nests types (C++, Python), else (Rust) prefixed with the message's type
  name. C++ and Rust name it from the field's abbrev (``TrexOperation::Op``,
  ``TrexOperationOp``), Python from the field's name (``TrexOperation.Operation``).
"""

from __future__ import annotations

import functools
import keyword
import re
from collections.abc import Callable, Iterable
from typing import Literal

from imcgen.spec.model import Enumeration, Field, Message, Spec

# -- words and cases --------------------------------------------------------------------

_WORD = re.compile(r"[A-Z]+[0-9]*(?=[A-Z][a-z])|[A-Z]?[a-z]+[0-9]*|[A-Z]+[0-9]*|[0-9]+")


def words(text: str) -> list[str]:
    """The words of a name: `camId` -> cam, Id; `TCPRequest` -> TCP, Request."""
    return _WORD.findall(text)


def camel(text: str) -> str:
    """The words, each with its first letter in upper case: z_units -> ZUnits."""
    return "".join(w[:1].upper() + w[1:] for w in words(text))


def snake(text: str) -> str:
    """The words in lower case, joined by underscores: camId -> cam_id."""
    return "_".join(w.lower() for w in words(text))


def upper_snake(text: str) -> str:
    """The words in upper case, joined by underscores: camId -> CAM_ID."""
    return "_".join(w.upper() for w in words(text))


# -- the one escape rule ----------------------------------------------------------------


def unique_names(
    names: Iterable[str],
    spell: Callable[[str], str],
    reserved: Iterable[str] = (),
    mark: str = "_",
) -> list[str]:
    """The identifiers of the names of one scope, in order: each spelled by the
    language's rule, a spelling that is reserved or that an earlier name took with
    `mark` appended until it is free."""
    taken = set(reserved)
    out: list[str] = []
    for name in names:
        ident = spell(name)
        while ident in taken:
            ident += mark
        taken.add(ident)
        out.append(ident)
    return out


def free_name(
    ident: str,
    taken: Iterable[str] | set[str] | frozenset[str],
    mark: str = "_",
    also: Iterable[set[str] | frozenset[str]] = (),
) -> str:
    """`ident`, with `mark` appended until it is not in `taken` (the same rule as
    unique_names, for one name) nor in any set of `also` (names reserved besides, so
    that a caller need not make the union of a growing `taken` and them each time)."""
    pool = taken if isinstance(taken, set | frozenset) else set(taken)
    others = tuple(also)
    while ident in pool or any(ident in p for p in others):
        ident += mark
    return ident


#: How each language names a field's own enumeration (see the module's doc): from the
#: field's abbrev or name, nested in its message's type or not, and the name of one
#: whose source has no words.
ENUM_IN_MESSAGE: dict[str, tuple[Literal["abbrev", "name"], bool, str]] = {
    "cpp": ("abbrev", True, "Value"),
    "rust": ("abbrev", False, "X"),
    "python": ("name", True, "E"),
}


def enum_in_message(lang: str, message_type: str, f: Field) -> str:
    """The name of the type of field `f`'s own enumeration or bitfield in `lang`, in
    CamelCase, before the language's spelling and escape: the field's (abbrev or
    name), after its message's type name where the language does not nest it."""
    source, nested, empty = ENUM_IN_MESSAGE[lang]
    base = camel(f.abbrev if source == "abbrev" else f.name) or empty
    return base if nested else message_type + base


def _table(text: str) -> frozenset[str]:
    """A table of reserved names, written as words."""
    return frozenset(text.split())


# -- C++ --------------------------------------------------------------------------------

#: C++'s keywords (C++20) and its identifiers with a special meaning.
CPP_KEYWORDS = _table(
    "alignas alignof and and_eq asm auto bitand bitor bool break case catch char "
    "char8_t char16_t char32_t class compl concept const consteval constexpr "
    "constinit const_cast continue co_await co_return co_yield decltype default "
    "delete do double dynamic_cast else enum explicit export extern false float for "
    "friend goto if inline int long mutable namespace new noexcept not not_eq nullptr "
    "operator or or_eq private protected public register reinterpret_cast requires "
    "return short signed sizeof static static_assert static_cast struct switch "
    "template this thread_local throw true try typedef typeid typename union unsigned "
    "using virtual void volatile wchar_t while xor xor_eq final override import "
    "module"
)

#: Macros that standard or POSIX headers (or GNU mode) may define.
CPP_MACROS = _table(
    "NULL EOF BUFSIZ FILENAME_MAX FOPEN_MAX TMP_MAX L_tmpnam SEEK_SET SEEK_CUR "
    "SEEK_END EXIT_SUCCESS EXIT_FAILURE RAND_MAX MB_CUR_MAX CHAR_BIT INFINITY NAN "
    "HUGE_VAL HUGE_VALF FP_NAN FP_INFINITE FP_ZERO FP_NORMAL FP_SUBNORMAL DOMAIN SING "
    "OVERFLOW UNDERFLOW TLOSS PLOSS EDOM ERANGE EILSEQ EPERM ENOENT ESRCH EINTR EIO "
    "ENXIO E2BIG ENOEXEC EBADF ECHILD EAGAIN ENOMEM EACCES EFAULT EBUSY EEXIST EXDEV "
    "ENODEV ENOTDIR EISDIR EINVAL ENFILE EMFILE ENOTTY EFBIG ENOSPC ESPIPE EROFS "
    "EMLINK EPIPE ETIMEDOUT ECONNREFUSED ENOTSUP ENOSYS EOVERFLOW ECANCELED assert "
    "errno stdin stdout stderr linux unix i386 major minor offsetof setjmp va_arg "
    "va_start va_end"
)

#: Names every C++ message type already has: its base class's and its own declarations,
#: and the parameters of its member functions, which a field of the same name would
#: shadow (-Wshadow).
CPP_MESSAGE_MEMBERS = _table(
    "header extra ID ABBREV IS_FIXED NESTS_MESSAGES NESTS_ONLY_LEAVES MIN_SIZE "
    "DEPRECATED FLAGS for_each_field message_id message_abbrev create clone "
    "payload_size encode_fields decode_fields decode_with visit_fields fields_equal "
    "Message Header Writer Reader FieldVisitor ConstFieldVisitor imc std self visit "
    "decoder writer reader visitor"
)

#: Names in C++ namespace imc that message, enum and group names must not take.
CPP_NAMESPACE_NAMES = _table(
    "Message Header Inline InlineOf InlineAny InlineValue InlineBase AnyMessage ListRef InlineRef "
    "FieldVisitor ConstFieldVisitor Reader Writer ByteOrder ByteView Errc Error "
    "Result DecodeOptions is_bitfield any decode encode packet_size crc16 "
    "make_message message_id message_abbrev error_name detail framing groups json "
    "spec std"
)
#: names no identifier of the generated C++ may take
CPP_RESERVED = CPP_KEYWORDS | CPP_MACROS

_NOT_IDENT = re.compile(r"[^A-Za-z0-9_]")


def cpp_spell(name: str) -> str:
    """A spec name as a C++ identifier: other characters as underscores, a leading
    digit behind an underscore."""
    ident = _NOT_IDENT.sub("_", name)
    return "_" + ident if ident[:1].isdigit() else ident


def cpp_escape(name: str, taken: frozenset[str] = frozenset()) -> str:
    """A C++ identifier for a spec name: keywords, macros and taken names get a
    trailing underscore."""
    return free_name(cpp_spell(name), CPP_RESERVED | taken if taken else CPP_RESERVED)


@functools.cache
def cpp_type(name: str) -> str:
    """A message, group or global enumeration name in namespace imc."""
    return free_name(cpp_spell(name), CPP_RESERVED | CPP_NAMESPACE_NAMES)


def cpp_members(abbrevs: Iterable[str], struct: str) -> list[str]:
    """The members of a message's fields, in order."""
    return unique_names(abbrevs, cpp_spell, CPP_RESERVED | CPP_MESSAGE_MEMBERS | {struct})


def cpp_nested_enum(f: Field, taken: set[str]) -> str:
    """The enum class of field `f`'s own enumeration, nested in its message (a
    leading digit behind ``_``), unique among `taken` (then added)."""
    name = free_name(cpp_spell(enum_in_message("cpp", "", f)), taken | CPP_RESERVED)
    taken.add(name)
    return name


def cpp_special(f: Field, value: str, taken: set[str]) -> str:
    """The constant of a special value of field `f` (``DEPTH_UNKNOWN``), unique among
    `taken` (then added)."""
    name = cpp_escape(f"{f.abbrev.upper()}_{value}", frozenset(taken))
    taken.add(name)
    return name


# -- Rust -------------------------------------------------------------------------------

#: Rust's keywords (strict and reserved, 2021 edition).
RUST_KEYWORDS = _table(
    "as break const continue crate else enum extern false fn for if impl in let loop "
    "match mod move mut pub ref return self Self static struct super trait true type "
    "unsafe use where while async await dyn abstract become box do final macro "
    "override priv typeof unsized virtual yield try gen union"
)
#: Rust keywords that cannot be raw identifiers.
RUST_NOT_RAW = frozenset({"crate", "self", "Self", "super", "_"})

#: Type names the Rust crate defines itself or uses unqualified.
RUST_RESERVED_TYPES = _table(
    "Message Packet Header Error ErrorKind Text ByteOrder Reader Writer DecodeOptions "
    "MessageType Box Vec Option Result String Some None Ok Err Default Value Map Self"
)

_RUST_TYPE_RESERVED = RUST_RESERVED_TYPES | RUST_KEYWORDS


def rust_field(abbrev: str) -> str:
    """A struct field: snake case, a leading digit behind ``f_``, a keyword raw."""
    name = snake(abbrev) or "x"
    if name[0].isdigit():
        name = "f_" + name
    if name in RUST_NOT_RAW:
        return name + "_"
    if name in RUST_KEYWORDS:
        return "r#" + name
    return name


def rust_const(abbrev: str) -> str:
    """A constant: upper snake case, a leading digit behind ``V_``."""
    name = upper_snake(abbrev) or "X"
    if name[0].isdigit():
        name = "V_" + name
    return name


def rust_type_spelling(text: str) -> str:
    """`text` as a CamelCase type name (a leading digit behind ``M``; an all-capital
    name as a word: RPM -> Rpm, for clippy::upper_case_acronyms)."""
    base = camel(text) or "X"
    if base[0].isdigit():
        base = "M" + base
    if len(base) > 1 and base.isupper():
        base = base[0] + base[1:].lower()
    return base


def rust_type(text: str, taken: set[str]) -> str:
    """A CamelCase type name for `text`, unique among `taken` (then added)."""
    name = free_name(rust_type_spelling(text), taken, also=(_RUST_TYPE_RESERVED,))
    taken.add(name)
    return name


def rust_nested_enum(message_type: str, f: Field, taken: set[str]) -> str:
    """The type of field `f`'s own enumeration: its message's type name and the
    field's, unique among `taken` (then added)."""
    return rust_type(enum_in_message("rust", message_type, f), taken)


# -- Python -----------------------------------------------------------------------------

PY_KEYWORDS = frozenset(keyword.kwlist)
#: attributes every message class has; a field whose name would clash gets a "_"
PY_RESERVED_ATTRS = frozenset(
    {"timestamp", "src", "src_ent", "dst", "dst_ent", "extra", "self"}
    | {"to_json", "from_json", "to_dict", "from_dict"}
    # builtins the annotations in a message class's body use
    | {"bytes", "float", "int", "list", "str"}
)
#: what no attribute may be: the keywords and the attributes every message has
PY_RESERVED_ATTR_NAMES = PY_KEYWORDS | PY_RESERVED_ATTRS
#: class attributes of every message class; a nested enumeration that would clash gets "_"
PY_RESERVED_CLASS_ATTRS = frozenset(
    {"ID", "ABBREV", "NAME", "FIXED_SIZE", "MIN_SIZE", "FLAGS", "DEPRECATED"}
)
#: the runtime helpers the messages module may import (python.RUNTIME_HELPERS)
PY_RUNTIME_HELPERS = (
    "check_inline",
    "read_flags",
    "value_members",
    "read_inline",
    "read_list",
    "write_inline",
    "write_list",
    "U16_PACK",
    "U16_UNPACK",
)
#: module-level names of the package; a message, group or enumeration may not take them
PY_RESERVED_MODULE_NAMES = frozenset(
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
        "from_dict",
        "from_json",
        "pair",
        *PY_RUNTIME_HELPERS,
    }
)


def py_attr_spelling(abbrev: str) -> str:
    """A field's abbrev as a Python attribute: in lower case (as imcpy has it), other
    characters as underscores, a leading digit behind "f_"."""
    name = abbrev.lower()
    if not name.isidentifier():
        name = "_".join(re.split(r"[^0-9a-z_]+", name)).strip("_") or "field"
        if name[0].isdigit():
            name = "f_" + name
    return name


def py_attr(abbrev: str) -> str:
    """The Python attribute of a field alone (keywords and reserved names get "_")."""
    return free_name(py_attr_spelling(abbrev), PY_RESERVED_ATTR_NAMES)


def py_field_attrs(m: Message) -> list[str]:
    """The Python attributes of a message's fields, in order."""
    return unique_names((f.abbrev for f in m.fields), py_attr_spelling, PY_RESERVED_ATTR_NAMES)


def py_member(abbrev: str) -> str:
    """An enumeration member: the value's abbrev; one starting with a digit gets "_"."""
    name = re.sub(r"[^0-9A-Za-z_]", "_", abbrev)
    if not name or name[0].isdigit():
        name = "_" + name
    if keyword.iskeyword(name) or name in ("name", "value"):
        name += "_"
    return name


def py_class_spelling(abbrev: str) -> str:
    """A spec name as a Python class name (other characters as underscores, a leading
    digit behind "M")."""
    name = re.sub(r"[^0-9A-Za-z_]", "_", abbrev)
    if not name or name[0].isdigit():
        name = "M" + name
    return name


def py_class(abbrev: str) -> str:
    return free_name(py_class_spelling(abbrev), PY_KEYWORDS)


def py_nested_enum(f: Field, taken: set[str]) -> str:
    """The class of field `f`'s own enumeration, nested in its message's (a leading
    digit behind "E"), unique among `taken` (then added)."""
    name = enum_in_message("python", "", f)
    if name[0].isdigit():
        name = "E" + name
    name = free_name(name, taken)
    taken.add(name)
    return name


def py_ids(cls: str) -> str:
    """The module dict of the ids a field of `cls` may hold (``_IDS_ANY``: any)."""
    return f"_IDS_{cls}"


def py_struct(fmt: str) -> str:
    """The module's pair of ``struct`` objects of a format (``_S_2d4f``)."""
    return f"_S_{fmt}"


def py_slot(attr: str, behind_property: bool) -> str:
    """Where a message object keeps a field: its attribute, or behind the attribute's
    property (an inline message) the attribute after "_"."""
    return "_" + attr if behind_property else attr


def pyo3_fns(struct: str) -> str:
    """The prefix of the PyO3 crate's functions of a message class
    (``trex_operation``: ``trex_operation_get``, ``_set``, ``_write``)."""
    return rust_const(struct).lower()


def rust_info(struct: str) -> str:
    """The PyO3 crate's static Info of a message struct (``TREX_OPERATION_INFO``)."""
    return rust_const(struct) + "_INFO"


# -- Wireshark display filters ---------------------------------------------------------

#: The protocol every field of the Wireshark dissector is under (``imc.``).
WIRESHARK_PROTO = "imc"

#: The names directly under ``imc.`` that the dissector's own fields take (header,
#: CRC, payload of an unknown message, list element, skipped bytes, expert infos).
WIRESHARK_RESERVED = _table(
    "sync byte_order mgid size timestamp time src src_ent dst dst_ent abbrev payload "
    "extra crc element skipped expert"
)

_NOT_FILTER = re.compile(r"[^A-Za-z0-9_]")


def wireshark_spelling(name: str) -> str:
    """A name as part of a display filter field: what is not a letter, digit or
    underscore as ``_``."""
    return _NOT_FILTER.sub("_", name) or "_"


def wireshark_messages(abbrevs: Iterable[str]) -> list[str]:
    """Each message's filter name (``imc.estimatedstate``): its abbrev lowercased,
    under the one escape rule (a name the dissector's own fields take, or another
    message's, gets ``_``)."""
    names = unique_names(abbrevs, lambda a: wireshark_spelling(a).lower(), WIRESHARK_RESERVED)
    return [f"{WIRESHARK_PROTO}.{n}" for n in names]


def wireshark_field(message_filter: str, abbrev: str) -> str:
    """A field's filter name: ``imc.estimatedstate.depth`` (its abbrev as the spec
    writes it, case kept: ``imc.setimagecoords.camId``)."""
    return f"{message_filter}.{wireshark_spelling(abbrev)}"


def wireshark_bits(field_filter: str, abbrevs: Iterable[str]) -> list[str]:
    """A bitfield's bits' filter names, under its field's: each bit's abbrev
    lowercased (``imc.entitystate.flags.human_intervention``)."""
    names = unique_names(abbrevs, lambda a: wireshark_spelling(a).lower())
    return [f"{field_filter}.{n}" for n in names]


class PyNames:
    """Module-level class names: messages, groups, global enumerations (a keyword, a
    name the package uses itself or one taken before gets "_")."""

    def __init__(self, spec: Spec) -> None:
        reserved = PY_KEYWORDS | PY_RESERVED_MODULE_NAMES
        abbrevs = [m.abbrev for m in spec.messages]
        abbrevs += [g.abbrev for g in spec.groups]
        kinds = [("enum", e.abbrev) for e in spec.enumerations]
        kinds += [("bitfield", e.abbrev) for e in spec.bitfields]
        names = unique_names([*abbrevs, *(a for _, a in kinds)], py_class_spelling, reserved)
        n = len(spec.messages)
        self.messages = dict(zip((m.abbrev for m in spec.messages), names[:n]))
        self.groups = dict(zip((g.abbrev for g in spec.groups), names[n : len(abbrevs)]))
        self.enums: dict[tuple[str, str], str] = dict(zip(kinds, names[len(abbrevs) :]))

    def value_classes(
        self, m: Message, values: Iterable[Enumeration | None]
    ) -> list[tuple[str, str | None] | None]:
        """For each field of `m`, given the enumeration or bitfield typing it (None for
        a field of plain values): the class its values read back as, as python-pure's
        messages module names it (``VehicleState.OperationMode``, or a global one's
        name), and for a field's own the name of the class nested in the message's."""
        out: list[tuple[str, str | None] | None] = []
        taken = set(PY_RESERVED_CLASS_ATTRS)
        for f, e in zip(m.fields, values, strict=True):
            if e is None:
                out.append(None)
            elif e.is_global:
                out.append((self.enums[(e.kind, e.abbrev)], None))
            else:
                nested = py_nested_enum(f, taken)
                out.append((f"{py_class(m.abbrev)}.{nested}", nested))
        return out


# -- ROS 2 ------------------------------------------------------------------------------

#: ROS 2's rules for names in a .msg (rosidl_adapter.parser): a message CamelCase, a
#: field lower snake case starting with a letter, no double nor trailing underscore,
#: a constant upper snake case
ROS_MESSAGE_NAME = re.compile(r"[A-Z][A-Za-z0-9]*\Z")
ROS_FIELD_NAME = re.compile(r"(?!.*__)(?!.*_\Z)[a-z][a-z0-9_]*\Z")
ROS_CONSTANT_NAME = re.compile(r"[A-Z](?:[A-Z0-9_]?[A-Z0-9]+)*\Z")

#: the IDL keywords of rosidl's own grammar (rosidl_parser's grammar.lark): rosidl turns
#: every .msg into IDL, whose parser takes these as keywords
IDL_KEYWORDS = _table(
    "any bitfield bitmask bitset boolean case char const default double enum false "
    "fixed float long map module native octet sequence short string struct switch true "
    "typedef union unsigned wchar wstring"
)
#: the types every ROS 2 interface package of a spec has besides its messages
ROS_HELPER_TYPES = ("ImcHeader", "ImcAny")
#: the field every message has first (its IMC header)
ROS_HEADER_FIELD = "header"
#: what no field may be called: IDL's, C++'s and Python's keywords (rosidl generates
#: C, C++ and Python from the .msg), and the header field
ROS_FIELD_RESERVED = (
    IDL_KEYWORDS | CPP_KEYWORDS | frozenset(k.lower() for k in keyword.kwlist) | {ROS_HEADER_FIELD}
)
#: what no constant may be called: IDL's keywords and the C macros of CPP_MACROS
ROS_CONSTANT_RESERVED = frozenset(k.upper() for k in IDL_KEYWORDS) | CPP_MACROS


def ros_package(spec_name: str) -> str:
    """The interface package of a spec: its name in snake case, then ``_msgs``
    (IMC: imc_msgs)."""
    base = snake(spec_name)
    if not base or not base[0].isalpha():
        base = "imc"
    return f"{base}_msgs"


def ros_message_spelling(abbrev: str) -> str:
    """A message's abbrev as a ROS 2 message name: as it is when it is one
    (``EstimatedState``), else in CamelCase (a leading digit behind ``M``)."""
    if ROS_MESSAGE_NAME.match(abbrev):
        return abbrev
    name = camel(abbrev) or "M"
    return name if name[0].isalpha() else "M" + name


def ros_field_spelling(abbrev: str) -> str:
    """A field's abbrev as a ROS 2 field name: as it is when it is one (``lat``),
    else in snake case (``numSamples``: num_samples; a leading digit behind ``f_``)."""
    if ROS_FIELD_NAME.match(abbrev):
        return abbrev
    name = snake(abbrev) or "field"
    return name if name[0].isalpha() else "f_" + name


def ros_constant_spelling(*parts: str) -> str:
    """Words as a ROS 2 constant name, upper snake case (a leading digit behind
    ``V_``)."""
    name = "_".join(p for p in (upper_snake(part) for part in parts) if p) or "VALUE"
    return name if name[0].isalpha() else "V_" + name


def ros_free(ident: str, taken: set[str] | frozenset[str], sep: str = "_") -> str:
    """ROS 2's escape rule (a name may end neither in ``_`` nor hold ``__``, so no
    ``_`` is appended): a name reserved or taken gets `sep` and a number, from 2 up,
    the first that is free (``num_samples_2``; ``ImcHeader2`` with sep "")."""
    if ident not in taken:
        return ident
    n = 2
    while f"{ident}{sep}{n}" in taken:
        n += 1
    return f"{ident}{sep}{n}"


class RosNames:
    """Every ROS 2 name of a spec, decided in one place, both ways: the package, each
    message's type name and each field's name (in spec order, the first keeping its
    spelling; a reserved or taken one numbered by `ros_free`). A name is unique within
    its scope without regard to case for the messages (rosidl makes file names of
    them), so the mapping is a bijection and `message_abbrev`/`field_abbrev` invert it.
    """

    def __init__(
        self, spec: Spec, typed_lists: Callable[[Message, Field], bool] = lambda m, f: False
    ) -> None:
        """`typed_lists` says which fields are lists of one type, each of which has a
        second field beside it, its name and ``_nulls`` (the positions of its null
        elements), named after all the spec's fields of its message."""
        self.package = ros_package(spec.name)
        lower = {n.lower() for n in ROS_HELPER_TYPES}
        self.messages: dict[str, str] = {}
        for m in spec.messages:
            name = ros_message_spelling(m.abbrev)
            if name.lower() in lower:
                n = 2
                while f"{name}{n}".lower() in lower:
                    n += 1
                name = f"{name}{n}"
            lower.add(name.lower())
            self.messages[m.abbrev] = name
        self.fields: dict[str, dict[str, str]] = {}
        #: by message and field abbrev: the name of a typed list's `_nulls` field
        self.nulls: dict[str, dict[str, str]] = {}
        for m in spec.messages:
            taken = set(ROS_FIELD_RESERVED)
            names: dict[str, str] = {}
            for f in m.fields:
                name = ros_free(ros_field_spelling(f.abbrev), taken)
                taken.add(name)
                names[f.abbrev] = name
            self.fields[m.abbrev] = names
            nulls: dict[str, str] = {}
            for f in m.fields:
                if typed_lists(m, f):
                    nulls[f.abbrev] = ros_free(names[f.abbrev] + "_nulls", taken)
                    taken.add(nulls[f.abbrev])
            self.nulls[m.abbrev] = nulls
        self._abbrevs = {v: k for k, v in self.messages.items()}
        self._field_abbrevs = {
            m: {v: k for k, v in names.items()} for m, names in self.fields.items()
        }

    def message_abbrev(self, ros_name: str) -> str:
        """The message of a ROS 2 type name (KeyError for none)."""
        return self._abbrevs[ros_name]

    def field_abbrev(self, message: str, ros_name: str) -> str:
        """The field of a ROS 2 field name in a message (by abbrev)."""
        return self._field_abbrevs[message][ros_name]

    def renamed(self) -> list[tuple[str, str, str, str]]:
        """The names ROS 2 spells differently from the spec: (message abbrev, field
        abbrev or "", the spec's name, the ROS 2 name), in spec order."""
        out: list[tuple[str, str, str, str]] = []
        for m, name in self.messages.items():
            if name != m:
                out.append((m, "", m, name))
            for f, fname in self.fields[m].items():
                if fname != f:
                    out.append((m, f, f, fname))
        return out
