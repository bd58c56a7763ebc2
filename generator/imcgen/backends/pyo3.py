"""The compiled Python backend (python-native): a PyO3 extension crate,
``imc._native``, over the Rust backend's crate, with python-pure's API.

The crate lands in ``OUT/pyo3/`` beside the Rust crate in ``OUT/rust/`` (it
depends on it by the path ``../rust``) and the pure package in ``OUT/python/``,
whose ``imc`` package it is built into (``imc/_native``). Names come from the
two backends it stands on, so they can never drift: Python attribute and class
names from ``imcgen.backends.python``, Rust identifiers and field kinds from
``imcgen.backends.rust``. This module holds only the map from those to what the
templates need; the text is in ``templates/pyo3/``, and the hand-written runtime
(base class, conversions, packet encode/decode) in ``runtime/pyo3/``.
"""

from __future__ import annotations

import subprocess
import sys
from dataclasses import dataclass, field

from ..model import Spec
from ..render import environment, render_all
from ..resources import runtime_root
from . import python as py_backend
from . import rust as rust_backend

NAME = "pyo3"
DESCRIPTION = "PyO3 extension crate imc._native over the Rust crate: python-pure's API, compiled (python-native)"

RUNTIME_DIR = runtime_root("pyo3")
#: runtime files copied into src/ beside runtime.rs
FRAMER_FILES = ("framer.rs",)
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


def _allowed(spec: Spec, f_model: object) -> str:
    from ..model import Field

    assert isinstance(f_model, Field)
    if f_model.allowed is None:
        return "Allowed::Any"
    ids = ", ".join(str(m.id) for m in spec.allowed_messages(f_model))
    return f"Allowed::Ids(&[{ids}])"


def context(spec: Spec) -> dict[str, object]:
    rctx = rust_backend.build_context(spec)
    pctx = py_backend.context(spec)
    rmsgs = {m.abbrev: m for m in rctx["messages"]}  # type: ignore[attr-defined]
    pmsgs = {m.abbrev: m for m in pctx["messages"]}  # type: ignore[attr-defined]
    groups = [
        {
            "ident": g["ident"],
            "cls": pg.cls,
            "abbrev": pg.abbrev,
            "doc": rust_backend.doc_lines(
                f"Message group {g['title']}: the messages a field of this group may hold."
            ),
        }
        for g, pg in zip(rctx["groups"], pctx["groups"], strict=True)  # type: ignore[call-overload]
    ]
    group_ident = {g.abbrev: grp["ident"] for g, grp in zip(spec.groups, groups, strict=True)}
    messages: list[PyMessage] = []
    for m in spec.messages:
        rm, pm = rmsgs[m.abbrev], pmsgs[m.abbrev]
        chain = [group_ident[g] for g in m.groups if g in group_ident]
        pmsg = PyMessage(
            ident=rm.ident,
            cls=pm.cls,
            abbrev=m.abbrev,
            id=m.id,
            doc=rust_backend.doc_lines(f"{m.name} ({m.abbrev}, {m.id}).")
            + ([""] + rust_backend.doc_lines(m.description) if m.description else []),
            base=chain[-1] if chain else "Message",
            chain=chain,
            info=rust_backend.const_ident(rm.ident) + "_INFO",
            boxed=rm.boxed,
        )
        for i, (fm, rf, pf) in enumerate(zip(m.fields, rm.fields, pm.fields, strict=True)):
            f = PyField(index=i, attr=pf.attr, key=fm.abbrev, rs=rf.ident, kind=rf.kind, doc=pf.doc)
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
                f.allowed = _allowed(spec, fm)
            pmsg.fields.append(f)
        messages.append(pmsg)
    by_id = sorted(messages, key=lambda x: x.id)
    return {
        "messages": messages,
        "by_id": by_id,
        "groups": groups,
        "crate_version": rust_backend.crate_version(spec.version, spec.md5),
        "pyo3_version": PYO3_VERSION,
        "uses_any": any(f.kind in ("inline_any", "list_any") for m in messages for f in m.fields),
    }


def ruff_tidy(text: str, filename: str) -> str:
    """Python text with imports and ``__all__`` sorted (``ruff check --fix``), then
    formatted (``ruff format``), with the python backend's settings."""
    proc = subprocess.run(
        [sys.executable, "-m", "ruff", "check", "--fix-only", "--exit-zero", *py_backend.RUFF_ARGS]
        + ["--stdin-filename", filename, "-"],
        input=text.encode("utf-8"),
        capture_output=True,
        check=False,
    )
    if proc.returncode != 0:
        raise RuntimeError(
            f"ruff check failed on {filename}: {proc.stderr.decode(errors='replace')}"
        )
    return py_backend.ruff_format(proc.stdout.decode("utf-8"), filename)


def render(spec: Spec) -> dict[str, str | bytes]:
    env = environment("pyo3", spec)
    ctx = context(spec)
    jobs = {
        "Cargo.toml": ("Cargo.toml.j2", ctx),
        "Cargo.lock": ("Cargo.lock.j2", ctx),
        "src/lib.rs": ("lib.rs.j2", ctx),
        "src/messages.rs": ("messages.rs.j2", ctx),
    }
    banner = env.globals["banner"]
    out: dict[str, str | bytes] = {}
    for rel, text in render_all(env, jobs).items():
        if rel.endswith(".rs"):
            text = rust_backend.rustfmt(text, rel)
        elif rel.endswith(".pyi"):
            text = ruff_tidy(text, rel)
        out[rel] = text
    body = (RUNTIME_DIR / "runtime.rs").read_text()
    text = (
        f"{banner('//')}\n// (hand-written runtime, copied from runtime/pyo3/runtime.rs)\n\n{body}"  # type: ignore[operator]
    )
    out["src/runtime.rs"] = rust_backend.rustfmt(text, "runtime.rs")
    for name in FRAMER_FILES:  # the framer: runtime/pyo3/framer.rs over the crate's
        body = (RUNTIME_DIR / name).read_text()
        text = (
            f"{banner('//')}\n// (hand-written runtime, copied from runtime/pyo3/{name})\n\n{body}"  # type: ignore[operator]
        )
        out[f"src/{name}"] = rust_backend.rustfmt(text, name)
    out["imc/_native.pyi"] = stub(spec)
    return out


def stub(spec: Spec) -> str:
    """The type stub of the compiled module, ``imc/_native.pyi``."""
    env = environment("pyo3", spec)
    text = env.get_template("_native.pyi.j2").render(**context(spec))
    return ruff_tidy(text, "imc/_native.pyi")


def package_files(spec: Spec, pure_init: str) -> dict[str, str]:
    """What the Python package folder (``OUT/python/``) needs on top of
    python-pure's files to hold both implementations: the pyproject that has
    maturin build this crate into it, and python-pure's ``imc/__init__.py``
    with the switch to the compiled module appended (once)."""
    env = environment("pyo3", spec)
    ctx = context(spec)
    init = pure_init
    if "_native" not in pure_init:
        init = (
            pure_init.rstrip("\n") + "\n" + env.get_template("package/switch.py.j2").render(**ctx)
        )
    return {
        "pyproject.toml": env.get_template("package/pyproject.toml.j2").render(**ctx),
        "imc/__init__.py": init,
        "imc/_native.pyi": stub(spec),
    }
