"""imcgen.codegen.naming: the words of a name and its cases, each language's
identifiers and reserved words, the one escape rule, and the one rule for a field's
own enumeration, checked against what the backends generate."""

from __future__ import annotations

from pathlib import Path

import pytest
from conftest import EDGE_SPEC, PROJECT_SPEC
from imcgen.codegen import naming
from imcgen.codegen.backends import cpp, python, rust
from imcgen.codegen.layout import Layout
from imcgen.spec import load

# -- words and cases ------------------------------------------------------------------


@pytest.mark.parametrize(
    ("name", "words"),
    [
        ("camId", ["cam", "Id"]),
        ("TCPRequest", ["TCP", "Request"]),
        ("z_units", ["z", "units"]),
        ("x2y", ["x2", "y"]),
        ("RPM", ["RPM"]),
        ("Attribute type", ["Attribute", "type"]),
        ("3DTRACK", ["3", "DTRACK"]),
        ("__", []),
    ],
)
def test_words(name: str, words: list[str]) -> None:
    assert naming.words(name) == words


def test_cases() -> None:
    assert naming.camel("z_units") == "ZUnits"
    assert naming.camel("camId") == "CamId"
    assert naming.camel("Attribute type") == "AttributeType"
    assert naming.snake("camId") == "cam_id"
    assert naming.snake("TCPRequest") == "tcp_request"
    assert naming.upper_snake("camId") == "CAM_ID"
    assert naming.camel("-") == naming.snake("-") == naming.upper_snake("-") == ""


# -- the one escape rule --------------------------------------------------------------


def test_escape_rule() -> None:
    """A reserved spelling or one taken before in the scope gets "_" until free; the
    first of two equal spellings keeps it."""
    assert naming.unique_names(["a", "A", "b"], str.lower, reserved={"b"}) == ["a", "a_", "b_"]
    assert naming.free_name("x", {"x", "x_"}) == "x__"
    assert naming.free_name("x", set(), also=[frozenset({"x"})]) == "x_"
    # layout keeps the names for its old callers: the same functions
    from imcgen.codegen import layout

    assert layout.free_name is naming.free_name and layout.unique_names is naming.unique_names


# -- each language --------------------------------------------------------------------


def test_cpp_identifiers() -> None:
    assert naming.cpp_escape("class") == "class_"
    assert naming.cpp_escape("3DTRACK") == "_3DTRACK"
    assert naming.cpp_escape("NULL") == "NULL_"
    assert naming.cpp_escape("linux") == "linux_"
    assert naming.cpp_escape("header", naming.CPP_MESSAGE_MEMBERS) == "header_"
    assert naming.cpp_escape("camId") == "camId"
    assert naming.cpp_type("Message") == "Message_"
    assert naming.cpp_members(["header", "x", "X", "x"], "X") == ["header_", "x", "X_", "x_"]


def test_rust_identifiers() -> None:
    assert naming.rust_field("camId") == "cam_id"
    assert naming.rust_field("type") == "r#type"
    assert naming.rust_field("self") == "self_"
    assert naming.rust_field("2d") == "f_2_d"
    assert naming.rust_const("camId") == "CAM_ID"
    assert naming.rust_const("3d") == "V_3_D"
    assert naming.rust_type("RPM", set()) == "Rpm"
    taken: set[str] = set()
    assert naming.rust_type("Message", taken) == "Message_"
    assert naming.rust_type("TrexCommand", taken) == "TrexCommand"
    assert naming.rust_type("TrexCommand", taken) == "TrexCommand_"
    assert naming.rust_type("2d", set()) == "M2d"


def test_python_identifiers() -> None:
    assert naming.py_attr("Type") == "type"
    assert naming.py_attr("class") == "class_"
    assert naming.py_attr("timestamp") == "timestamp_"
    assert naming.py_attr_spelling("3d-x") == "f_3d_x"
    assert naming.py_member("3D") == "_3D"
    assert naming.py_member("name") == "name_"
    assert naming.py_class("class") == "class_"
    assert naming.py_class_spelling("2D") == "M2D"
    assert naming.py_slot("token", True) == "_token" and naming.py_slot("x", False) == "x"
    assert naming.py_ids("Shape") == "_IDS_Shape" and naming.py_struct("2d") == "_S_2d"
    assert naming.pyo3_fns("TrexOperation") == "trex_operation"
    assert naming.rust_info("TrexOperation") == "TREX_OPERATION_INFO"


def test_each_table_is_escaped() -> None:
    """Every reserved word of a table is escaped where the table applies."""
    for word in naming.CPP_KEYWORDS | naming.CPP_MACROS:
        assert naming.cpp_escape(word) == word + "_"
    for word in naming.CPP_NAMESPACE_NAMES:
        assert naming.cpp_type(word) == word + "_"
    for word in naming.RUST_KEYWORDS - naming.RUST_NOT_RAW:
        assert naming.rust_field(word) in (f"r#{word}", f"{word.lower()}_", f"r#{word.lower()}")
    for word in naming.RUST_RESERVED_TYPES:
        assert naming.rust_type(word, set()) != word
    for word in (w for w in naming.PY_RESERVED_ATTR_NAMES if w == w.lower()):
        assert naming.py_attr(word) == word + "_"
    # the module names the package reserves include every runtime helper it imports
    assert set(python.RUNTIME_HELPERS) <= naming.PY_RESERVED_MODULE_NAMES


# -- a field's own enumeration --------------------------------------------------------


def test_enum_in_message_one_rule(tmp_path: Path) -> None:
    """The one rule, spelled per language, is what each backend generates: edge.xml's
    Flagged.level (name "Level") is Flagged::Level in C++, FlaggedLevel in Rust,
    Flagged.Level in Python; spec/IMC.xml's TrexOperation.op (name "Operation") is
    TrexOperation::Op, TrexOperationOp and TrexOperation.Operation."""
    for spec_path, message, field in (
        (EDGE_SPEC, "Flagged", "level"),
        (PROJECT_SPEC, "TrexOperation", "op"),
    ):
        lay = Layout(load(spec_path))
        f = next(f for f in lay.spec.by_abbrev[message].fields if f.abbrev == field)
        cpp_name = naming.enum_in_message("cpp", "", f)
        rust_name = naming.enum_in_message("rust", message, f)
        py_name = naming.enum_in_message("python", "", f)
        assert rust_name == message + cpp_name
        hpp = cpp.render(lay)[f"include/imc/messages/{message}.hpp"]
        assert f"  enum class {cpp_name} : " in str(hpp)
        rust_ctx = rust.context(lay)
        assert rust_name in [t.ident for t in rust_ctx["values_types"]]  # type: ignore[attr-defined]
        py = str(python.render(lay)["imc/_pure/messages.py"])
        assert f"    class {py_name}(enum." in py
    assert naming.ENUM_IN_MESSAGE["python"][0] == "name"


def test_nested_enum_fallbacks() -> None:
    """A field whose source has no words, or starts with a digit, still names a type."""
    from dataclasses import replace

    spec = load(EDGE_SPEC)
    base = next(f for m in spec.messages for f in m.fields if f.abbrev == "level")
    odd = replace(base, abbrev="3d", name="2 modes")
    assert naming.cpp_nested_enum(odd, set()) == "_3D"
    assert naming.py_nested_enum(odd, set()) == "E2Modes"
    assert naming.rust_nested_enum("Msg", odd, set()) == "Msg3D"
    none = replace(base, abbrev="_", name="-")
    assert naming.cpp_nested_enum(none, set()) == "Value"
    assert naming.py_nested_enum(none, set()) == "E"
    assert naming.rust_nested_enum("Msg", none, set()) == "MsgX"
