"""The layout layer (imcgen.codegen.layout) itself: each field's shape, the ids it may
hold, the sizes and runs of each message, the wire width of each global enumeration,
the one name policy, and the layout passed (not cached) from one run to its backends.
On spec/tests/edge.xml and on small specs made from it inline."""

from __future__ import annotations

from pathlib import Path

import pytest
from conftest import EDGE_SPEC
from imcgen.codegen.layout import Layout, free_name, layout, unique_names
from imcgen.spec import load
from imcgen.spec.check import check_spec
from imcgen.spec.loader import parse_bytes
from imcgen.spec.model import Spec

EDGE = Path(EDGE_SPEC).read_text(encoding="utf-8")


def edge_with(messages: str = "", enumerations: str = "", bitfields: str = "") -> Spec:
    """edge.xml with more messages, global enumerations and bitfields (inline XML)."""
    text = EDGE.replace("</messages>", messages + "\n</messages>")
    text = text.replace("</enumerations>", enumerations + "\n  </enumerations>")
    text = text.replace("</bitfields>", bitfields + "\n  </bitfields>")
    spec, diags = parse_bytes(text.encode(), "edge+.xml")
    assert spec is not None, diags
    return spec


@pytest.fixture(scope="module")
def edge() -> Layout:
    return Layout(load(EDGE_SPEC))


def shapes(lay: Layout, abbrev: str) -> dict[str, str]:
    return {f.abbrev: f.shape for f in lay.by_abbrev[abbrev].fields}


# -- shapes and the ids a field may hold ------------------------------------------------


def test_shapes(edge: Layout) -> None:
    assert set(shapes(edge, "AllInts").values()) == {"int"}
    assert shapes(edge, "Floats") == {
        "f32": "float",
        "f64": "float",
        "bounded": "float",
        "step": "float",
        "percent": "int",
    }
    assert shapes(edge, "Blobs") == {"data": "rawdata", "text": "plaintext"}
    assert shapes(edge, "Nest") == {"child": "inline_any"}
    assert shapes(edge, "Flagged") == {
        "mode": "enum",
        "health": "bitfield",
        "level": "enum",
        "b8": "bitfield",
        "b16": "bitfield",
        "b32": "bitfield",
        "other_mode": "enum",
    }
    assert shapes(edge, "Drawing") == {
        "main": "inline_set",
        "shapes": "list_set",
        "ints": "inline",
        "anything": "list_any",
    }
    assert shapes(edge, "Shelf") == {"box": "inline", "boxes": "list", "squares": "list"}


def test_what_a_field_holds(edge: Layout) -> None:
    """A one-type field holds its target; a set field the group that names it and its
    members' ids in id order; a field of any type no ids (None)."""
    main, shapes_, ints, anything = edge.by_abbrev["Drawing"].fields
    spec = edge.spec
    members = sorted(spec.by_abbrev[a].id for a in ("Circle", "Square"))
    for f in (main, shapes_):
        assert f.group is not None and f.group.abbrev == "Shape"
        assert f.target is None and f.allowed_ids == tuple(members)
        assert f.holds_messages and not f.one_type
    assert ints.target is spec.by_abbrev["AllInts"] and ints.allowed_ids == (1000,)
    assert ints.one_type and ints.is_inline and not ints.is_list
    assert anything.allowed_ids is None and anything.group is None and anything.is_list
    child = edge.by_abbrev["Nest"].fields[0]
    assert child.allowed_ids is None and child.target is None
    assert edge.uses_any and edge.uses_set_or_any
    assert edge.targets == {"AllInts", "Empty", "Square"}
    groups = {g.group.abbrev: g.ids for g in edge.groups}
    assert groups == {"Shape": tuple(members)}


def test_values_and_specials(edge: Layout) -> None:
    flagged = {f.abbrev: f for f in edge.by_abbrev["Flagged"].fields}
    assert flagged["mode"].global_values and flagged["mode"].values is not None
    assert flagged["mode"].values.abbrev == "Mode"
    assert not flagged["level"].global_values and flagged["level"].values is not None
    assert flagged["level"].specials is None


def test_uses_without_sets_or_any() -> None:
    """A spec whose every message field has one type uses neither any nor sets."""
    lay = Layout(load(Path(EDGE_SPEC).parent.parent / "IMC.xml"))
    assert all(f.one_type for m in lay.messages for f in m.fields if f.holds_messages)
    assert not lay.uses_any and not lay.uses_set_or_any


# -- sizes and runs ---------------------------------------------------------------------


def test_sizes(edge: Layout) -> None:
    ints = edge.by_abbrev["AllInts"]
    assert ints.fixed_size == ints.min_size == ints.base_size == 1 + 1 + 2 + 2 + 4 + 4 + 8
    assert ints.is_fixed
    blobs = edge.by_abbrev["Blobs"]
    assert blobs.fixed_size is None and blobs.min_size == blobs.base_size == 4
    empty = edge.by_abbrev["Empty"]
    assert empty.fixed_size == empty.min_size == empty.base_size == 0
    shelf = edge.by_abbrev["Shelf"]
    # an inline field of one type counts its type at its minimum (2 + 0 for Empty); a
    # list its 2-byte count; base_size counts each variable-size field's prefix
    assert shelf.min_size == 2 + 2 + 2 and shelf.base_size == 6
    drawing = edge.by_abbrev["Drawing"]
    assert [f.min_size for f in drawing.fields] == [2, 2, 2 + ints.min_size, 2]
    assert drawing.min_size == sum(f.min_size for f in drawing.fields) == 8 + ints.min_size
    assert drawing.base_size == 8
    assert [f.size for f in drawing.fields] == [None] * 4


def test_runs(edge: Layout) -> None:
    """Two or more consecutive fixed-size fields are one run of their bytes; a field
    alone is a run of None, fixed-size or not."""
    ints = edge.by_abbrev["AllInts"]
    assert [(r.indexes, r.size) for r in ints.runs] == [(tuple(range(7)), ints.fixed_size)]
    square = edge.by_abbrev["Square"]
    assert [(r.indexes, r.size) for r in square.runs] == [((0,), None), ((1,), None)]
    spec = edge_with(
        """
  <message id="1100" name="Mixed" abbrev="Mixed" category="Edge">
    <field name="A" abbrev="a" type="uint8_t"/>
    <field name="B" abbrev="b" type="fp64_t"/>
    <field name="T" abbrev="t" type="plaintext"/>
    <field name="C" abbrev="c" type="int16_t"/>
    <field name="R" abbrev="r" type="rawdata"/>
    <field name="D" abbrev="d" type="uint32_t"/>
    <field name="E" abbrev="e" type="uint32_t"/>
  </message>"""
    )
    mixed = Layout(spec).by_abbrev["Mixed"]
    runs = [(r.indexes, r.size) for r in mixed.runs]
    assert runs == [((0, 1), 9), ((2,), None), ((3,), None), ((4,), None), ((5, 6), 8)]
    assert [f.abbrev for f in mixed.run_fields(mixed.runs[-1])] == ["d", "e"]
    assert mixed.fixed_size is None and mixed.base_size == 1 + 8 + 2 + 2 + 2 + 4 + 4


# -- global enumeration widths ----------------------------------------------------------


def test_global_widths(edge: Layout) -> None:
    spec = edge.spec
    mode = next(e for e in spec.enumerations if e.abbrev == "Mode")
    health = next(e for e in spec.bitfields if e.abbrev == "HealthFlags")
    assert edge.enum_width(mode).name == "uint8_t"
    assert edge.enum_width(health).name == "uint16_t"


def test_global_width_is_the_widest_and_types_only_its_width() -> None:
    """A global enumeration is as wide as the widest field it types; a field of
    another width stays a plain integer. An unused enumeration of small values is a uint8_t,
    an unused bitfield of 32 bits or fewer a uint32_t."""
    spec = edge_with(
        messages="""
  <message id="1101" name="Wide" abbrev="Wide" category="Edge">
    <field name="Mode" abbrev="mode" type="uint16_t" unit="Enumerated" enum-def="Mode"/>
  </message>""",
        enumerations="""
    <def name="Unused" abbrev="Unused" prefix="UN">
      <value id="0" name="Zero" abbrev="ZERO"/>
    </def>""",
        bitfields="""
    <def name="Unused Bits" abbrev="UnusedBits" prefix="UB">
      <value id="0x01" name="One" abbrev="ONE"/>
    </def>""",
    )
    lay = Layout(spec)
    widths = {e.abbrev: lay.enum_width(e).name for e in (*spec.enumerations, *spec.bitfields)}
    assert widths == {
        "Mode": "uint16_t",
        "Unused": "uint8_t",
        "HealthFlags": "uint16_t",
        "UnusedBits": "uint32_t",
    }
    assert shapes(lay, "Wide") == {"mode": "enum"}
    flagged = {f.abbrev: f for f in lay.by_abbrev["Flagged"].fields}
    for abbrev in ("mode", "other_mode"):  # uint8_t fields of a uint16_t enumeration
        assert flagged[abbrev].shape == "int" and flagged[abbrev].values is None


def test_who_is_held_by_type_and_who_holds_itself() -> None:
    """held_by_type: some field holds the message as its one type; holds_itself: it
    holds itself through such fields, directly or at some depth (what a codec must not
    put in line in its own code). edge.xml has neither cycle; these specs make both."""
    spec = edge_with(
        messages="""
  <message id="1102" name="Ring A" abbrev="RingA" category="Edge">
    <field name="Next" abbrev="next" type="message-list" message-type="RingB"/>
  </message>
  <message id="1103" name="Ring B" abbrev="RingB" category="Edge">
    <field name="Back" abbrev="back" type="message" message-type="RingA"/>
  </message>
  <message id="1104" name="Tree" abbrev="Tree" category="Edge">
    <field name="Kids" abbrev="kids" type="message-list" message-type="Tree"/>
  </message>
  <message id="1105" name="Holder" abbrev="Holder" category="Edge">
    <field name="Ring" abbrev="ring" type="message" message-type="RingA"/>
  </message>"""
    )
    lay = Layout(spec)
    selfish = {m.abbrev for m in lay.messages if m.holds_itself}
    assert selfish == {"RingA", "RingB", "Tree"}
    held = {m.abbrev for m in lay.messages if m.held_by_type}
    assert {"RingA", "RingB", "Tree", "AllInts"} <= held
    assert "Holder" not in held and not lay.by_abbrev["Holder"].holds_itself
    assert not any(m.holds_itself for m in Layout(load(EDGE_SPEC)).messages)


@pytest.mark.parametrize(
    ("kind", "ids", "width"),
    [
        ("enum", [0, 255], "uint8_t"),
        ("enum", [0, 300], "uint16_t"),
        ("enum", [70000], "uint32_t"),
        ("enum", [-1, 200], "int16_t"),
        ("enum", [0x1_0000_0000], "int64_t"),
        ("bitfield", [0x01, 0x80], "uint32_t"),
        ("bitfield", [0x1_0000_0000], "int64_t"),
    ],
)
def test_an_unused_global_is_as_wide_as_its_values(kind: str, ids: list[int], width: str) -> None:
    """A global enumeration or bitfield no field types: the smallest type that holds
    every value (unsigned from uint8_t, from uint32_t for a bitfield; signed when one
    is negative); every value is kept."""
    values = "".join(f'<value id="{i}" name="V{n}" abbrev="V{n}"/>' for n, i in enumerate(ids))
    d = f'<def name="Unused" abbrev="Unused" prefix="UN">{values}</def>'
    spec = edge_with(**({"enumerations": d} if kind == "enum" else {"bitfields": d}))
    (e,) = [e for e in (*spec.enumerations, *spec.bitfields) if e.abbrev == "Unused"]
    assert Layout(spec).enum_width(e).name == width
    assert [v.id for v in e.values] == ids and e.unfit == ()


def test_an_unused_value_no_integer_holds_is_left_out() -> None:
    """A value past int64_t in an unused enumeration: no IMC type holds it, so it is
    left out of the constants (the checker warns) and the rest sizes the type."""
    spec = edge_with(
        enumerations="""
    <def name="Unused" abbrev="Unused" prefix="UN">
      <value id="1" name="One" abbrev="ONE"/>
      <value id="0x10000000000000000" name="Huge" abbrev="HUGE"/>
    </def>"""
    )
    (e,) = [e for e in spec.enumerations if e.abbrev == "Unused"]
    assert [v.abbrev for v in e.values] == ["ONE"] and [v.abbrev for v in e.unfit] == ["HUGE"]
    assert Layout(spec).enum_width(e).name == "uint8_t"
    (warning,) = [d for d in check_spec(spec) if d.rule == "value-range"]
    assert "HUGE (0x10000000000000000) fits no IMC integer type" in warning.message


# -- names ------------------------------------------------------------------------------


def test_name_policy() -> None:
    """One policy for every language: names in spec order, a reserved spelling or one
    taken earlier in the scope with "_" appended until free; the first keeps its own."""
    assert unique_names(["Type", "type", "class"], str.lower, {"class"}) == [
        "type",
        "type_",
        "class_",
    ]
    assert free_name("Message", {"Message", "Message_"}) == "Message__"


def test_name_policy_in_every_backend() -> None:
    """Two fields whose names spell alike in a language: the first keeps the spelling,
    the second gets "_", in each backend."""
    from imcgen.codegen import naming

    spec = edge_with(
        """
  <message id="1102" name="Alike" abbrev="Alike" category="Edge">
    <field name="Upper" abbrev="Value" type="uint8_t"/>
    <field name="Lower" abbrev="value" type="uint8_t"/>
  </message>"""
    )
    m = spec.by_abbrev["Alike"]
    assert naming.py_field_attrs(m) == ["value", "value_"]
    assert naming.unique_names([f.abbrev for f in m.fields], naming.rust_field) == [
        "value",
        "value_",
    ]
    assert naming.cpp_members([f.abbrev for f in m.fields], "Alike") == ["Value", "value"]


# -- one layout per run, passed -----------------------------------------------------------


def test_layout_is_built_not_cached() -> None:
    """`layout(spec)` builds a layout (no module cache keeps one); what a backend
    derives from a layout is kept by that layout alone."""
    spec = load(EDGE_SPEC)
    one, two = layout(spec), layout(spec)
    assert one is not two and one.spec is two.spec is spec
    made: list[Layout] = []

    def build(lay: Layout) -> list[Layout]:
        made.append(lay)
        return made

    assert one.derived("x", build) is one.derived("x", build) and made == [one]
    two.derived("x", build)
    assert made == [one, two]


def test_generate_passes_one_layout_to_every_backend(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    from imcgen.codegen import backends
    from imcgen.codegen.generate import generate

    seen: list[Layout] = []
    for name in ("cpp", "python"):
        mod = backends.get(name)
        render = mod.render

        def spy(lay: Layout, render: object = render) -> object:
            seen.append(lay)
            assert callable(render)
            return render(lay)

        monkeypatch.setattr(mod, "render", spy)
    generate(EDGE_SPEC, tmp_path, ["cpp", "python"], jobs=1)
    assert len(seen) == 2 and seen[0] is seen[1] and isinstance(seen[0], Layout)
