"""The compiled Python backend (python-native): a PyO3 extension crate,
``imc._native``, over the Rust backend's crate, with python-pure's API.

The crate lands in ``OUT/pyo3/`` beside the Rust crate in ``OUT/rust/`` (it
depends on it by the path ``../rust``) and the package folder ``OUT/python/``
(the python backend's), whose pyproject has maturin build it into the package
as ``imc._native``; the package's type stub of it is the python backend's too.
Names come from what both Python implementations and the Rust crate spell, so
they can never drift: Python attribute and class names from
``imcgen.codegen.backends._pynames``, Rust identifiers and field kinds from
``imcgen.codegen.backends.rust``. This module holds only the map from those to what the
templates need; the text is in ``templates/pyo3/``, and the hand-written runtime
(base class, conversions, packet encode/decode) in ``runtime/pyo3/``.
"""

from __future__ import annotations

from dataclasses import dataclass, field

from imcgen.codegen.backends import rust as rust_backend
from imcgen.codegen.backends._pynames import Names, field_attrs, field_doc
from imcgen.codegen.backends._rust_layout import GLOBALS as LAYOUT
from imcgen.codegen.backends._shared import package_version
from imcgen.codegen.layout import FieldLayout, Layout
from imcgen.codegen.render import RuntimeCopy, environment, render_backend

NAME = "pyo3"
DESCRIPTION = "PyO3 extension crate imc._native over the Rust crate: python-pure's API, compiled (python-native)"
#: how long it renders a large spec, relative to the others (see `Backend`)
COST = 1.5

#: the hand-written runtime (the module's base class, codec glue, the framer, the
#: rows of an LSF log's table), in src/
RUNTIME = RuntimeCopy(
    "pyo3",
    ("runtime.rs", "framer.rs", "lsf.rs"),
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


@dataclass
class PyField:
    index: int
    attr: str  # the Python attribute (python-pure's)
    key: str  # the spec's abbrev
    rs: str  # the Rust field of the crate's struct
    kind: str  # the Rust backend's kind
    wire: str = ""  # runtime Wire variant (scalars)
    write: str = ""  # Writer method (scalars)
    read: str = ""  # expression: the wire value from `self.inner`/`this.inner`
    rs_type: str = ""  # for enum/bits: the crate's type
    inner: str = ""  # for inline/list of one type: the message struct
    allowed: str = ""  # runtime `Allowed` expression
    doc: str = ""

    @property
    def lazy(self) -> bool:
        return self.kind in ("inline", "inline_any", "list", "list_any")

    @property
    def slot(self) -> str:
        return f"py_{self.attr}"


@dataclass
class PyMessage:
    ident: str
    cls: str
    abbrev: str
    id: int
    doc: list[str]
    base: str  # the Rust type of the Python base class
    chain: list[str]  # group structs between Message and this class
    info: str  # the static Info
    boxed: bool  # boxed in the Rust Message enum
    fields: list[PyField] = field(default_factory=list)

    @property
    def lazy(self) -> list[PyField]:
        return [f for f in self.fields if f.lazy]


def _allowed(fl: FieldLayout) -> str:
    """The runtime's `Allowed` for a field that holds messages."""
    if fl.allowed_ids is None:
        return "Allowed::Any"
    return f"Allowed::Ids(&[{', '.join(str(i) for i in fl.allowed_ids)}])"


def context(lay: Layout) -> dict[str, object]:
    spec = lay.spec
    rctx = rust_backend.context(lay)
    names = Names(spec)
    rmsgs = {m.abbrev: m for m in rctx["messages"]}  # type: ignore[attr-defined]
    groups = [
        {
            "ident": g["ident"],
            "cls": names.groups[pg.abbrev],
            "abbrev": pg.abbrev,
            "doc": rust_backend.doc_lines(
                f"Message group {g['title']}: the messages a field of this group may hold."
            ),
        }
        for g, pg in zip(rctx["groups"], spec.groups, strict=True)  # type: ignore[call-overload]
    ]
    group_ident = {g.abbrev: grp["ident"] for g, grp in zip(spec.groups, groups, strict=True)}
    messages: list[PyMessage] = []
    for ml in lay.messages:
        m = ml.message
        rm = rmsgs[m.abbrev]
        chain = [group_ident[g] for g in m.groups if g in group_ident]
        pmsg = PyMessage(
            ident=rm.ident,
            cls=names.messages[m.abbrev],
            abbrev=m.abbrev,
            id=m.id,
            doc=rust_backend.doc_lines(f"{m.name} ({m.abbrev}, {m.id}).")
            + ([""] + rust_backend.doc_lines(m.description) if m.description else []),
            base=chain[-1] if chain else "Message",
            chain=chain,
            info=rust_backend.const_ident(rm.ident) + "_INFO",
            boxed=rm.boxed,
        )
        attrs = field_attrs(m)
        for i, (fl, rf, attr) in enumerate(zip(ml.fields, rm.fields, attrs, strict=True)):
            fm = fl.field
            f = PyField(
                index=i, attr=attr, key=fm.abbrev, rs=rf.ident, kind=rf.kind, doc=field_doc(fm)
            )
            if rf.kind in ("int", "float", "enum", "bits", "plaintext", "rawdata"):
                f.wire, f.write = WIRES[fm.type_name]
                f.read = {
                    "enum": "{}.0",
                    "bits": "{}.bits()",
                    "plaintext": "{}.as_bytes()",
                    "rawdata": "&{}",
                }.get(rf.kind, "{}")
                f.rs_type = rf.rust_type if rf.kind in ("enum", "bits") else ""
            else:
                f.inner = rf.inner
                f.allowed = _allowed(fl)
            pmsg.fields.append(f)
        messages.append(pmsg)
    by_id = sorted(messages, key=lambda x: x.id)
    return {
        "messages": messages,
        "by_id": by_id,
        "groups": groups,
        "crate_version": package_version(spec.version, spec.md5),
        "pyo3_version": PYO3_VERSION,
        # a field of a group or of any type: wrapped as any message
        "uses_any": any(
            f.holds_messages and not f.one_type for ml in lay.messages for f in ml.fields
        ),
    }


def render(lay: Layout) -> dict[str, str | bytes]:
    env = environment("pyo3", lay, **LAYOUT)
    ctx = context(lay)
    jobs = {
        "Cargo.toml": ("Cargo.toml.j2", ctx),
        "Cargo.lock": ("Cargo.lock.j2", ctx),
        "src/lib.rs": ("lib.rs.j2", ctx),
        "src/messages.rs": ("messages.rs.j2", ctx),
    }
    return render_backend(env, jobs, RUNTIME)
