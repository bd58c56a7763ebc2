"""The compiled Python backend (python-native): a PyO3 extension crate,
``imc._native``, over the Rust backend's crate, with python-pure's API.

The crate lands in ``OUT/pyo3/`` beside the Rust crate in ``OUT/rust/`` (it
depends on it by the path ``../rust``) and the package folder ``OUT/python/``
(the python backend's), whose pyproject has maturin build it into the package
as ``imc._native``; the package's type stub of it is the python backend's too.
Names come from what both Python implementations and the Rust crate spell, so
they can never drift: Python attribute and class names from ``imcgen.codegen.naming``
(as the python backend's), the Rust crate's structs and fields (found by their
layout) from ``imcgen.codegen.backends.rust``. This module holds only the map from
those to what the templates need; the text is in ``templates/pyo3/``, and the
hand-written runtime (base class, conversions, packet encode/decode) in
``runtime/pyo3/``.
"""

from __future__ import annotations

from dataclasses import dataclass, field

from imcgen.codegen.backends import rust as rust_backend
from imcgen.codegen.backends._shared import package_version
from imcgen.codegen.backends.rust import RustField, RustMessage
from imcgen.codegen.layout import FieldLayout, Layout, MessageLayout
from imcgen.codegen.linebreak.rust import GLOBALS as LINEBREAK
from imcgen.codegen.linebreak.rust import Expr, rs_ids
from imcgen.codegen.naming import PyNames, py_field_attrs, pyo3_fns, rust_info
from imcgen.codegen.render import RuntimeCopy, environment, render_backend

NAME = "pyo3"
DESCRIPTION = "PyO3 extension crate imc._native over the Rust crate: python-pure's API, compiled (python-native)"
#: how long it renders a large spec, relative to the others (see `Backend`)
COST = 1.5

#: the modules of runtime.rs, in runtime/ (errors, field info, overrides, setters and
#: getters, writers, the base class and registry, packet decode and encode)
RUNTIME_MODULES = ("enums", "errors", "info", "message", "overrides", "packet", "values", "writers")
#: the hand-written runtime (the module's base class, codec glue, the framer, the
#: rows of an LSF log's table), in src/
RUNTIME = RuntimeCopy(
    "pyo3",
    (
        "runtime.rs",
        *(f"runtime/{m}.rs" for m in RUNTIME_MODULES),
        "framer.rs",
        "lsf.rs",
    ),
    note="(hand-written runtime, copied from {path})",
    dest="src/",
    gap=True,
)
#: The pinned PyO3.
PYO3_VERSION = "=0.30.1"

#: the runtime's `Wire` variant and the Writer method per scalar wire type
WIRES = {
    "int8_t": ("I8", "i8"),
    "uint8_t": ("U8", "u8"),
    "int16_t": ("I16", "i16"),
    "uint16_t": ("U16", "u16"),
    "int32_t": ("I32", "i32"),
    "uint32_t": ("U32", "u32"),
    "int64_t": ("I64", "i64"),
    "fp32_t": ("F32", "f32"),
    "fp64_t": ("F64", "f64"),
    "plaintext": ("Text", "bytes"),
    "rawdata": ("Raw", "bytes"),
}


# The context is the layout with the PyO3 crate's spellings: each message and field
# holds its layout and the Rust crate's struct or field of that layout (found by the
# layout, never by position), and adds the Python names; the templates switch on the
# layout's shape.


@dataclass
class PyField:
    layout: FieldLayout
    #: the field of the Rust crate's struct
    rust: RustField
    attr: str  # the Python attribute (python-pure's)
    wire: str = ""  # runtime Wire variant (scalar shapes)
    write: str = ""  # Writer method (scalar shapes)
    #: enumerated and bitfield fields: the index of python-pure's class in VALUE_CLASSES
    values_index: int | None = None

    @property
    def index(self) -> int:
        return self.layout.index

    @property
    def key(self) -> str:
        """The spec's abbrev."""
        return self.layout.abbrev

    @property
    def lazy(self) -> bool:
        """Whether the Python object holds it as a Python value once read (a field
        that holds messages)."""
        return self.layout.holds_messages


@dataclass
class PyMessage:
    layout: MessageLayout
    #: the Rust crate's struct
    rust: RustMessage
    cls: str
    info: str  # the static Info
    fields: list[PyField] = field(default_factory=list)

    @property
    def ident(self) -> str:
        return self.rust.ident

    @property
    def abbrev(self) -> str:
        return self.layout.abbrev

    @property
    def id(self) -> int:
        return self.layout.id

    @property
    def fns(self) -> str:
        """The prefix of its functions (`trex_operation`_get, _set, _write)."""
        return pyo3_fns(self.rust.ident)

    @property
    def lazy(self) -> list[PyField]:
        return [f for f in self.fields if f.lazy]


def allowed(f: PyField) -> Expr:
    """The literal of the runtime's `Allowed` for a field that holds messages."""
    ids = f.layout.allowed_ids
    return "Allowed::Any" if ids is None else rs_ids("Allowed::Ids(&[", ids, "])")


def context(lay: Layout) -> dict[str, object]:
    spec = lay.spec
    rctx = rust_backend.context(lay)
    names = PyNames(spec)
    rmsgs: dict[str, RustMessage] = {m.abbrev: m for m in rctx["messages"]}  # type: ignore[attr-defined]
    messages: list[PyMessage] = []
    #: python-pure's enumeration and bitfield classes the fields read back as, by path
    value_classes: dict[str, int] = {}
    value_bitfield: list[bool] = []
    for ml in lay.messages:
        m = ml.message
        rm = rmsgs[m.abbrev]
        pmsg = PyMessage(layout=ml, rust=rm, cls=names.messages[m.abbrev], info=rust_info(rm.ident))
        classes = names.value_classes(m, [fl.values for fl in ml.fields])
        for fl, attr, value_class in zip(ml.fields, py_field_attrs(m), classes, strict=True):
            f = PyField(layout=fl, rust=rm.field(fl), attr=attr)
            if not fl.holds_messages:
                f.wire, f.write = WIRES[fl.wire.name]
            if value_class is not None:
                cls = value_class[0]
                if cls not in value_classes:
                    value_classes[cls] = len(value_classes)
                    value_bitfield.append(fl.shape == "bitfield")
                f.values_index = value_classes[cls]
            pmsg.fields.append(f)
        messages.append(pmsg)
    by_id = sorted(messages, key=lambda x: x.id)
    fields = [f for m in messages for f in m.fields]
    holds_messages = any(f.lazy for f in fields)
    # what messages.rs uses of the runtime (a spec may have no scalar field, or no
    # field that holds messages)
    uses = ["self"]
    if any(not f.lazy for f in fields):
        uses.append("ok")
    if holds_messages:
        uses.append("Allowed")
    if fields:
        uses += ["Body", "Info", "Message"]
    else:
        uses.append("Info")
    if any(not f.lazy for f in fields):
        uses.append("Wire")
    return {
        "messages": messages,
        "by_id": by_id,
        "holds_messages": holds_messages,
        "any_fields": bool(fields),
        "runtime_uses": uses,
        "value_classes": list(zip(value_classes, value_bitfield, strict=True)),
        "crate_version": package_version(spec.version, spec.md5),
        "pyo3_version": PYO3_VERSION,
    }


def render(lay: Layout) -> dict[str, str | bytes]:
    env = environment("pyo3", lay, **LINEBREAK, allowed=allowed)
    ctx = context(lay)
    jobs = {
        "Cargo.toml": ("Cargo.toml.j2", ctx),
        "Cargo.lock": ("Cargo.lock.j2", ctx),
        "src/lib.rs": ("lib.rs.j2", ctx),
        "src/messages.rs": ("messages.rs.j2", ctx),
    }
    return render_backend(env, jobs, RUNTIME)
