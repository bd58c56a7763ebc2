"""`imcgen diff`: the hand-made pairs of spec/tests/diff/ (one per kind), the three
real LSTS history pairs in ../shared/imc/history/, 5.4.30 against 5.4.31, doc-only
edits, output formats and exit statuses."""

from __future__ import annotations

import hashlib
import json
import re
import subprocess
from pathlib import Path

import pytest
from conftest import IMC_5_4_30, IMC_5_4_31, ROOT, SHARED
from imcgen.cli import main
from imcgen.diff.engine import KINDS, Change, DiffResult, diff_specs
from imcgen.spec import load
from lxml import etree

PAIRS = ROOT / "spec" / "tests" / "diff"
HISTORY = SHARED / "imc" / "history"

NB = ("version_not_bumped", None, None, "breaking", "none")

# (old, new, exit status, [(kind, message, field, wire, api)] in the order diff lists them)
CASES: dict[str, tuple[str, str, int, list[tuple[str, str | None, str | None, str, str]]]] = {
    "message_added": ("base", "message_added", 0, [
        ("message_added", "Extra", None, "compatible", "compatible")]),
    "message_removed": ("message_added", "base", 2, [
        NB, ("message_removed", "Extra", None, "breaking", "breaking")]),
    "message_renamed": ("base", "message_renamed", 0, [
        ("message_renamed", "Record", None, "none", "breaking")]),
    "message_id_changed": ("base", "message_id_changed", 2, [
        NB, ("message_id_changed", "Data", None, "breaking", "compatible")]),
    "message_id_reused": ("base", "message_id_reused", 2, [
        NB,
        ("message_added", "Blob", None, "breaking", "compatible"),
        ("message_id_changed", "Data", None, "breaking", "compatible")]),
    "field_appended": ("base", "field_appended", 2, [
        NB, ("field_added", "Data", "extra", "breaking", "compatible")]),
    "field_inserted": ("base", "field_inserted", 2, [
        NB, ("field_added", "Data", "tag", "breaking", "compatible")]),
    "field_removed": ("base", "field_removed", 2, [
        NB, ("field_removed", "Data", "count", "breaking", "breaking")]),
    "field_renamed": ("base", "field_renamed", 0, [
        ("field_renamed", "Data", "total", "none", "breaking")]),
    "field_type_changed": ("base", "field_type_changed", 2, [
        NB, ("field_type_changed", "Data", "count", "breaking", "breaking")]),
    "fields_reordered": ("base", "fields_reordered", 2, [
        NB, ("fields_reordered", "Data", None, "breaking", "none")]),
    "constraint_narrowed": ("base", "constraint_narrowed", 2, [
        NB, ("inline_constraint_changed", "Plan", "step", "breaking", "breaking")]),
    "constraint_widened": ("base", "constraint_widened", 0, [
        ("inline_constraint_changed", "Plan", "next", "compatible", "compatible")]),
    "constraint_any_narrowed": ("base", "constraint_any_narrowed", 2, [
        NB, ("inline_constraint_changed", "Plan", "items", "breaking", "breaking")]),
    "constraint_widened_to_any": ("constraint_any_narrowed", "base", 0, [
        ("inline_constraint_changed", "Plan", "items", "compatible", "compatible")]),
    "constraint_renamed": ("base", "constraint_renamed", 0, [
        ("group_added", None, None, "none", "compatible"),
        ("inline_constraint_changed", "Plan", "step", "none", "breaking")]),
    "group_member_added": ("base", "group_member_added", 0, [
        ("group_changed", None, None, "none", "compatible"),
        ("inline_constraint_changed", "Plan", "step", "compatible", "compatible")]),
    "group_member_removed": ("group_member_added", "base", 2, [
        NB,
        ("group_changed", None, None, "none", "breaking"),
        ("inline_constraint_changed", "Plan", "step", "breaking", "breaking")]),
    "group_added": ("base", "group_added", 0, [("group_added", None, None, "none", "compatible")]),
    "group_removed": ("group_added", "base", 0, [
        ("group_removed", None, None, "none", "breaking")]),
    "enum_value_added": ("base", "enum_value_added", 0, [
        ("enum_value_added", "Go", "kind", "compatible", "compatible")]),
    "enum_value_removed": ("enum_value_added", "base", 2, [
        NB, ("enum_value_removed", "Go", "kind", "breaking", "breaking")]),
    "enum_value_renumbered": ("base", "enum_value_renumbered", 2, [
        NB, ("enum_value_changed", "Go", "kind", "breaking", "compatible")]),
    "enum_value_renamed": ("base", "enum_value_renamed", 0, [
        ("enum_value_changed", "Go", "kind", "none", "breaking")]),
    "enum_prefix_changed": ("base", "enum_prefix_changed", 0, [
        ("enum_changed", "Go", "kind", "none", "breaking")]),
    "enum_ref_changed": ("base", "enum_ref_changed", 0, [
        ("enum_changed", "Go", "kind", "none", "breaking"),
        ("enum_value_changed", "Go", "kind", "none", "breaking"),
        ("doc_changed", "Go", "kind", "none", "none"),
        ("enum_value_changed", "Go", "kind", "none", "breaking"),
        ("doc_changed", "Go", "kind", "none", "none")]),
    "enum_to_bitfield": ("base", "enum_to_bitfield", 2, [
        NB,
        ("bitfield_changed", "Go", "kind", "breaking", "breaking"),
        ("unit_changed", "Go", "kind", "none", "none")]),
    "global_enum_value_added": ("base", "global_enum_value_added", 0, [
        ("enum_value_added", None, None, "compatible", "compatible"),
        ("enum_value_added", "Go", "mode", "compatible", "compatible")]),
    "global_enum_value_removed": ("global_enum_value_added", "base", 2, [
        NB,
        ("enum_value_removed", None, None, "breaking", "breaking"),
        ("enum_value_removed", "Go", "mode", "breaking", "breaking")]),
    "global_enum_prefix_changed": ("base", "global_enum_prefix_changed", 0, [
        ("enum_changed", None, None, "none", "breaking")]),
    "enum_added": ("base", "enum_added", 0, [("enum_added", None, None, "none", "compatible")]),
    "enum_removed": ("enum_added", "base", 0, [("enum_removed", None, None, "none", "breaking")]),
    "bitfield_value_added": ("base", "bitfield_value_added", 0, [
        ("bitfield_value_added", "Go", "flags", "compatible", "compatible")]),
    "bitfield_value_removed": ("bitfield_value_added", "base", 2, [
        NB, ("bitfield_value_removed", "Go", "flags", "breaking", "breaking")]),
    "bitfield_value_moved": ("base", "bitfield_value_moved", 2, [
        NB, ("bitfield_value_changed", "Go", "flags", "breaking", "compatible")]),
    "bitfield_value_renamed": ("base", "bitfield_value_renamed", 0, [
        ("bitfield_value_changed", "Go", "flags", "none", "breaking")]),
    "global_bitfield_value_added": ("base", "global_bitfield_value_added", 0, [
        ("bitfield_value_added", None, None, "compatible", "compatible"),
        ("bitfield_value_added", "Go", "opts", "compatible", "compatible")]),
    "global_bitfield_value_removed": ("global_bitfield_value_added", "base", 2, [
        NB,
        ("bitfield_value_removed", None, None, "breaking", "breaking"),
        ("bitfield_value_removed", "Go", "opts", "breaking", "breaking")]),
    "global_bitfield_value_moved": ("base", "global_bitfield_value_moved", 2, [
        NB,
        ("bitfield_value_changed", None, None, "breaking", "compatible"),
        ("bitfield_value_changed", "Go", "opts", "breaking", "compatible")]),
    "global_bitfield_prefix_changed": ("base", "global_bitfield_prefix_changed", 0, [
        ("bitfield_changed", None, None, "none", "breaking")]),
    "bitfield_added": ("base", "bitfield_added", 0, [
        ("bitfield_added", None, None, "none", "compatible")]),
    "bitfield_removed": ("bitfield_added", "base", 0, [
        ("bitfield_removed", None, None, "none", "breaking")]),
    "unit_changed": ("base", "unit_changed", 0, [("unit_changed", "Go", "speed", "none", "none")]),
    "range_changed": ("base", "range_changed", 0, [("range_changed", "Go", "speed", "none", "none")]),
    "default_changed": ("base", "default_changed", 0, [
        ("default_changed", "Go", "speed", "none", "compatible")]),
    "doc_changed": ("base", "doc_changed", 0, [
        ("doc_changed", "Go", None, "none", "none"),
        ("doc_changed", "Go", "speed", "none", "none"),
        ("doc_changed", "Go", "kind", "none", "none"),
        ("doc_changed", "Data", "blob", "none", "none")]),
    "doc_reflowed": ("base", "doc_reflowed", 0, []),
    "flags_changed": ("base", "flags_changed", 0, [
        ("flags_changed", "Stop", None, "none", "compatible")]),
    "category_changed": ("base", "category_changed", 0, [
        ("category_changed", "Data", None, "none", "none")]),
    "spec_doc_changed": ("base", "spec_doc_changed", 0, [
        ("spec_doc_changed", None, None, "none", "none")]),
    "version_bumped": ("base", "version_bumped", 2, [
        ("field_removed", "Data", "count", "breaking", "breaking")]),
    "sync_changed": ("base", "sync_changed", 2, [
        NB, ("sync_changed", None, "sync", "breaking", "compatible")]),
    "identical": ("base", "base", 0, []),
}  # fmt: skip


def _load(name: str, check: bool = True):  # type: ignore[no-untyped-def]
    return load(PAIRS / f"{name}.xml", check=check)


def _rows(changes: tuple[Change, ...]) -> list[tuple[str, str | None, str | None, str, str]]:
    return [(c.kind, c.message, c.field, c.wire, c.api) for c in changes]


@pytest.mark.parametrize("case", sorted(CASES))
def test_hand_made_pair(case: str, capsys: pytest.CaptureFixture[str]) -> None:
    old, new, status, expected = CASES[case]
    result = diff_specs(_load(old), _load(new))
    assert _rows(result.changes) == expected
    assert result.exit_status == status
    assert result.wire_breaking == (status == 2)
    assert result.version_bumped == (case == "version_bumped")
    # the command agrees, in every format
    for fmt in ("text", "md", "json"):
        argv = ["diff", str(PAIRS / f"{old}.xml"), str(PAIRS / f"{new}.xml"), "--format", fmt]
        assert main(argv) == status
        out = capsys.readouterr().out
        if fmt == "json":
            rows = [
                (c["kind"], c["message"], c["field"], c["wire"], c["api"])
                for c in json.loads(out)["changes"]
            ]
            assert rows == expected
        elif fmt == "text":
            assert out.startswith(
                ("WIRE-BREAKING: " if status else "wire-compatible: ", "no changes: ")
            )


def test_every_kind_has_a_pair() -> None:
    seen = {row[0] for _, _, _, rows in CASES.values() for row in rows}
    # header_changed needs a spec the checker rejects: test_header_changed_unchecked and
    # test_header_field_changes
    assert seen | {"header_changed"} == set(KINDS)


def test_header_changed_unchecked(capsys: pytest.CaptureFixture[str]) -> None:
    result = diff_specs(_load("base"), _load("header_changed", check=False))
    assert _rows(result.changes) == [
        NB,
        ("header_changed", None, "src_ent", "breaking", "breaking"),
    ]
    assert result.changes[1].scope == "header"
    assert result.changes[1].detail == "header field src_ent: type uint8_t -> uint16_t"
    assert (result.changes[1].old, result.changes[1].new) == (
        {"abbrev": "src_ent", "type": "uint8_t"},
        {"abbrev": "src_ent", "type": "uint16_t"},
    )
    new = str(PAIRS / "header_changed.xml")
    # a problem only NEW has stops the diff, saying so and how to compare anyway
    assert main(["diff", str(PAIRS / "base.xml"), new]) == 1
    captured = capsys.readouterr()
    err = captured.err.splitlines()
    assert err[0].startswith(f"{new}:47: error: header field 6 is src_ent uint16_t")
    assert all(re.match(rf"{re.escape(new)}:\d+: error: ", line) for line in err[:-1])
    assert "--no-check compares anyway" in err[-1] and "NEW" in err[-1]
    assert captured.out == ""
    # a problem only OLD has is what the change may fix: a warning, and the diff goes on
    assert main(["diff", new, str(PAIRS / "base.xml")]) == 2
    captured = capsys.readouterr()
    assert f"{new}:47: warning: header field 6" in captured.err
    assert "(only OLD has them)" in captured.err
    assert "header_changed  src_ent" in captured.out
    # --strict refuses it, with the same hint
    assert main(["diff", "--strict", new, str(PAIRS / "base.xml")]) == 1
    err = capsys.readouterr().err
    assert f"{new}:47: error: header field 6" in err and "--no-check compares anyway" in err
    assert main(["diff", "--no-check", str(PAIRS / "base.xml"), new]) == 2
    captured = capsys.readouterr()
    assert f"{new}:47: warning: header field 6" in captured.err
    assert "header_changed" in captured.out
    # both have it: compared, with a warning
    assert main(["diff", new, new]) == 0
    assert "(both specs have them)" in capsys.readouterr().err


def test_details_say_what_changed() -> None:
    def details(new: str, old: str = "base") -> list[str]:
        return [c.detail for c in diff_specs(_load(old), _load(new)).changes]

    assert details("field_appended")[1] == "uint8_t field extra appended at position 3"
    assert (
        details("field_inserted")[1] == "uint8_t field tag inserted at position 1 of 3, before blob"
    )
    assert details("field_removed")[1] == "uint16_t field count removed from position 2 of 2"
    assert details("field_renamed") == ["count -> total (uint16_t at position 2)"]
    assert details("fields_reordered")[1] == "order blob, count -> count, blob"
    assert (
        details("constraint_narrowed")[1] == "message-type Motion -> Go: no longer accepts Stop (2)"
    )
    assert details("message_id_reused")[1:] == [
        "message 4 Blob added, reusing the id of Data",
        "id 4 -> 40",
    ]
    assert details("enum_value_renumbered")[1] == "value B renumbered: 1 -> 5"
    assert (
        details("global_bitfield_value_moved")[2]
        == "bit SAFE renumbered: 0x02 -> 0x04 (global Opts)"
    )
    assert details("field_removed")[0] == "wire-breaking changes, but the version stays 1.0"


def test_change_locations() -> None:
    result = diff_specs(_load("base"), _load("message_id_changed"))
    moved = result.changes[1]
    assert (moved.scope, moved.message, moved.id) == ("message", "Data", 40)
    result = diff_specs(_load("message_added"), _load("base"))
    assert (result.changes[1].message, result.changes[1].id) == ("Extra", 5)  # OLD's, as it is gone
    result = diff_specs(_load("base"), _load("global_enum_value_added"))
    definition, use = result.changes
    assert (definition.scope, definition.definition, definition.message) == ("enum", "Mode", None)
    assert (use.scope, use.definition, use.message, use.id, use.field) == (
        "message",
        "Mode",
        "Go",
        1,
        "mode",
    )


# -- the three LSTS history pairs -----------------------------------------------------


def _layout(path: Path) -> dict[int, tuple[str, list[tuple[str, str, str]]]]:
    """Straight from the XML, without imcgen's loader: id -> (abbrev, [(field abbrev,
    type, the ids its message-type allows, a group resolved to its members)])."""
    root = etree.parse(str(path)).getroot()
    ids = {m.get("abbrev"): int(m.get("id"), 0) for m in root.findall("message")}
    allowed = {a: str(i) for a, i in ids.items()}
    for g in root.iter("message-group"):
        members = sorted(ids[m.get("abbrev")] for m in g.findall("message-type"))
        allowed[g.get("abbrev")] = ",".join(map(str, members))
    out = {}
    for m in root.findall("message"):
        fields = [
            (f.get("abbrev"), f.get("type"), allowed.get(f.get("message-type"), "*"))
            for f in m.findall("field")
        ]
        out[int(m.get("id"), 0)] = (m.get("abbrev"), fields)
    return out


def _cross_check(before: Path, after: Path, changes: tuple[Change, ...]) -> None:
    """Every message whose fields (abbrev, type, constraint) differ field by field
    has a field- or constraint-level change in the diff, and no other message has;
    every id whose abbrev changed is a message_renamed."""
    old, new = _layout(before), _layout(after)
    common = sorted(set(old) & set(new))
    differs = {i for i in common if old[i][1] != new[i][1]}
    field_kinds = {
        "field_added", "field_removed", "field_renamed", "field_type_changed",
        "fields_reordered", "inline_constraint_changed",
    }  # fmt: skip
    reported = {c.id for c in changes if c.kind in field_kinds}
    assert reported == differs
    renamed = {i for i in common if old[i][0] != new[i][0]}
    assert {c.id for c in changes if c.kind == "message_renamed"} == renamed
    assert {c.id for c in changes if c.kind == "message_added"} == set(new) - set(old)
    assert {c.id for c in changes if c.kind == "message_removed"} == set(old) - set(new)


def _history(commit: str, check: bool = True) -> tuple[Path, Path, DiffResult]:
    before, after = HISTORY / f"{commit}-before.xml", HISTORY / f"{commit}-after.xml"
    return before, after, diff_specs(load(before, check=check), load(after, check=check))


def _full_rows(changes: tuple[Change, ...]) -> list[tuple[object, ...]]:
    return [(c.kind, c.message, c.id, c.field, c.wire, c.api) for c in changes]


def test_history_9dee697_keepsafe_folded_into_station_keeping_extended(
    capsys: pytest.CaptureFixture[str],
) -> None:
    # StationKeeping (461) lost popup_period, popup_duration and flags; KeepSafe (495)
    # became StationKeepingExtended and gained flags before custom; version 5.4.11 stayed.
    before, after, result = _history("9dee697")
    assert _full_rows(result.changes) == [
        ("version_not_bumped", None, None, None, "breaking", "none"),
        ("field_removed", "StationKeeping", 461, "popup_period", "breaking", "breaking"),
        ("field_removed", "StationKeeping", 461, "popup_duration", "breaking", "breaking"),
        ("field_removed", "StationKeeping", 461, "flags", "breaking", "breaking"),
        ("message_renamed", "StationKeepingExtended", 495, None, "none", "breaking"),
        ("doc_changed", "StationKeepingExtended", 495, None, "none", "none"),
        ("doc_changed", "StationKeepingExtended", 495, None, "none", "none"),
        ("field_added", "StationKeepingExtended", 495, "flags", "breaking", "compatible"),
    ]
    assert [c.detail for c in result.changes][4:] == [
        "KeepSafe -> StationKeepingExtended",
        "name 'Keep Safe' -> 'Station Keeping Extended'",
        "description changed",
        "uint8_t field flags inserted at position 11 of 12, before custom",
    ]
    _cross_check(before, after, result.changes)
    assert main(["diff", str(before), str(after)]) == 2
    out = capsys.readouterr().out
    assert out.startswith("WIRE-BREAKING: IMC 5.4.11 -> IMC 5.4.11: 8 changes: 5 wire-breaking,")
    assert "\nMessage 495 StationKeepingExtended  [wire-breaking]\n" in out


def test_history_fcec5cb_rpm_op_moved_to_acoustic_release(
    capsys: pytest.CaptureFixture[str],
) -> None:
    # Rpm (250) lost op, which went to a new message AcousticRelease (217).
    # Both files have AcousticStatus UNSUPPORTED = 666 in a uint8_t: a checker warning
    # (the value is left out of the generated constants), which the diff, comparing
    # checker errors only, does not show; --strict (any checker error) passes too.
    before, after, result = _history("fcec5cb", check=False)
    assert _full_rows(result.changes) == [
        ("version_not_bumped", None, None, None, "breaking", "none"),
        ("message_added", "AcousticRelease", 217, None, "compatible", "compatible"),
        ("field_removed", "Rpm", 250, "op", "breaking", "breaking"),
    ]
    _cross_check(before, after, result.changes)
    assert main(["diff", str(before), str(after)]) == 2
    captured = capsys.readouterr()
    assert "field_removed  op" in captured.out
    assert "UNSUPPORTED (666)" not in captured.err
    assert "checker error(s)" not in captured.err
    assert main(["diff", "--strict", str(before), str(after)]) == 2
    assert "field_removed  op" in capsys.readouterr().out
    assert main(["diff", "--no-check", str(before), str(after)]) == 2


def test_history_881dc16_typed_entity_parameter_editor(capsys: pytest.CaptureFixture[str]) -> None:
    # A new message TypedEntityParameterEditor (2019) and a group holding it and
    # TypedEntityParameter; QueryTypedEntityParameters.parameters now takes the group
    # (widened); two visibility values added; ValuesIf moved to category CCU.
    before, after, result = _history("881dc16")
    assert _full_rows(result.changes) == [
        ("group_added", None, None, None, "none", "compatible"),
        ("inline_constraint_changed", "QueryTypedEntityParameters", 2016, "parameters", "compatible", "compatible"),
        ("doc_changed", "QueryTypedEntityParameters", 2016, "parameters", "none", "none"),
        ("doc_changed", "TypedEntityParameter", 2017, "visibility", "none", "none"),
        ("doc_changed", "TypedEntityParameter", 2017, "visibility", "none", "none"),
        ("enum_value_added", "TypedEntityParameter", 2017, "visibility", "compatible", "compatible"),
        ("enum_value_added", "TypedEntityParameter", 2017, "visibility", "compatible", "compatible"),
        ("category_changed", "ValuesIf", 2018, None, "none", "none"),
        ("message_added", "TypedEntityParameterEditor", 2019, None, "compatible", "compatible"),
    ]  # fmt: skip
    assert result.changes[1].detail == (
        "message-type TypedEntityParameter -> TypedEntityParametersOptions: "
        "now also accepts TypedEntityParameterEditor (2019)"
    )
    _cross_check(before, after, result.changes)
    assert not result.wire_breaking
    assert main(["diff", str(before), str(after)]) == 0
    assert capsys.readouterr().out.startswith(
        "wire-compatible: IMC 5.4.30 -> IMC 5.4.30: 9 changes"
    )


# -- 5.4.30 -> 5.4.31 -----------------------------------------------------------------


def test_5_4_30_to_5_4_31(capsys: pytest.CaptureFixture[str]) -> None:
    old, new = load(IMC_5_4_30), load(IMC_5_4_31)
    result = diff_specs(old, new)
    kinds = [c.kind for c in result.changes]
    added = [c.message for c in result.changes if c.kind == "message_added"]
    assert added == [
        "Power", "MessagePartControl", "QueryTypedEntityParameters", "TypedEntityParameter",
        "ValuesIf", "BDI", "TypedEntityParameterEditor", "QueryBmsData", "BmsData",
        "BmsCellVoltage", "BmsRegister",
    ]  # fmt: skip
    # no existing message's layout changed: nothing at field level, nothing moved or gone
    layout = {
        "field_added", "field_removed", "field_renamed", "field_type_changed", "fields_reordered",
        "inline_constraint_changed", "message_removed", "message_renamed", "message_id_changed",
    }  # fmt: skip
    assert not layout & set(kinds)
    _cross_check(IMC_5_4_30, IMC_5_4_31, result.changes)
    # the one wire-breaking change: CurrentProfile.coord_sys ENU moved from 0x03 to 0x08
    breaking = [
        (c.kind, c.message, c.field, c.detail) for c in result.changes if c.wire == "breaking"
    ]
    assert breaking == [
        (
            "bitfield_value_changed",
            "CurrentProfile",
            "coord_sys",
            "bit ENU renumbered: 0x03 -> 0x08",
        )
    ]
    api_breaking = [(c.message, c.field, c.detail) for c in result.changes if c.api == "breaking"]
    assert api_breaking == [
        ("VerticalProfile", "parameter", "value 7 renamed: CURRENT_VELOCITY -> CURRENT_VELOCITY_N")
    ]
    assert result.version_bumped and "version_not_bumped" not in kinds
    assert (len(result.changes), kinds.count("enum_value_added")) == (36, 8)
    assert main(["diff", str(IMC_5_4_30), str(IMC_5_4_31), "--format", "json"]) == 2
    data = json.loads(capsys.readouterr().out)
    assert data["old"]["version"] == "5.4.30" and data["new"]["version"] == "5.4.31"
    assert data["old"]["md5"] == "6e8033743562af8755e5e0350f6d63ca"
    assert data["wire_breaking"] is True and data["version_bumped"] is True
    assert len(data["changes"]) == 36
    assert data["counts"]["wire"] == {"breaking": 1, "compatible": 19, "none": 16}
    assert data["counts"]["api"]["breaking"] == 1
    assert set(data["changes"][0]) >= {"kind", "message", "id", "field", "wire", "api", "detail"}


def test_doc_only_edits_of_5_4_30_are_never_breaking(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """Rewrite every description and display name and re-indent: no false breaking."""
    tree = etree.parse(str(IMC_5_4_30))
    for el in tree.getroot().iter("description"):
        el.text = "\n    Rewritten: " + " ".join("".join(el.itertext()).split()[::-1]) + "\n  "
        for child in list(el):
            el.remove(child)
    for el in tree.getroot().iter("message", "field", "value"):
        if el.get("name") is not None:
            el.set("name", el.get("name", "") + " (renamed)")
    for el in tree.getroot().iter("message"):
        if el.get("category") is not None:
            el.set("category", "Elsewhere")
    edited = tmp_path / "IMC-docs.xml"
    tree.write(str(edited), xml_declaration=True, encoding="UTF-8")
    result = diff_specs(load(IMC_5_4_30), load(edited))
    assert result.changes  # the edits were seen...
    assert {c.kind for c in result.changes} == {
        "doc_changed",
        "category_changed",
        "spec_doc_changed",
    }
    assert all(c.wire == "none" and c.api == "none" for c in result.changes)  # ...and harmless
    assert main(["diff", str(IMC_5_4_30), str(edited)]) == 0
    assert capsys.readouterr().out.startswith("wire-compatible:")


# -- formats, determinism, errors -------------------------------------------------------


def test_text_md_json_agree_and_are_deterministic(capsys: pytest.CaptureFixture[str]) -> None:
    before, after = HISTORY / "9dee697-before.xml", HISTORY / "9dee697-after.xml"
    outputs = {}
    for fmt in ("text", "md", "json"):
        main(["diff", str(before), str(after), "--format", fmt])
        first = capsys.readouterr().out
        main(["diff", str(before), str(after), "--format", fmt])
        assert capsys.readouterr().out == first
        outputs[fmt] = first
    text, md, data = outputs["text"], outputs["md"], json.loads(outputs["json"])
    assert text.splitlines()[0] == md.splitlines()[2].strip("*")
    assert "## Message 461 StationKeeping (wire-breaking)" in md
    assert "| field_removed | `popup_period` | breaking | breaking |" in md
    assert "| kind | field | wire | api | detail |" in md
    assert data["wire_breaking"] is True and data["version_bumped"] is False
    assert data["old"]["fingerprint"] != data["new"]["fingerprint"]
    assert len(data["old"]["fingerprint"]) == 16
    for c in data["changes"]:
        assert c["kind"] in KINDS
        assert c["wire"] in ("breaking", "compatible", "none")
        assert c["api"] in ("breaking", "compatible", "none")


def test_message_status_for_docs() -> None:
    _, _, result = _history("9dee697")
    assert result.message_status(461) == "wire-breaking"
    assert result.message_status(495) == "wire-breaking"
    assert result.message_status(450) is None
    r = diff_specs(_load("base"), _load("message_renamed"))
    assert r.message_status(4) == "api-only"
    r = diff_specs(_load("base"), _load("doc_changed"))
    assert (r.message_status(1), r.message_status(4)) == ("docs-only", "docs-only")
    r = diff_specs(_load("base"), _load("message_added"))
    assert r.message_status(5) == "added"
    assert list(r.messages()) == [(5, "Extra")]


def test_broken_spec_and_usage_errors_exit_1(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    base = PAIRS / "base.xml"
    broken = tmp_path / "broken.xml"
    broken.write_text(base.read_text().replace('id="2" name="Stop"', 'id="1" name="Stop"'))
    assert main(["diff", str(base), str(broken)]) == 1
    err = capsys.readouterr().err
    assert f"{broken}:" in err and "id 1 is already used by Go" in err
    malformed = tmp_path / "malformed.xml"
    malformed.write_text("<messages>\n<message id='1'>\n</messages>\n")
    assert main(["diff", str(malformed), str(base), "--no-check"]) == 1
    assert f"{malformed}:3: error: malformed XML" in capsys.readouterr().err
    assert main(["diff", str(base), str(tmp_path / "missing.xml")]) == 1
    assert "cannot read spec" in capsys.readouterr().err
    assert main(["diff", str(base)]) == 1
    assert "OLD and NEW are required" in capsys.readouterr().err
    for argv in (["diff", str(base), str(base), "--format", "html"], ["diff", "--bogus", "a", "b"]):
        with pytest.raises(SystemExit) as e:
            main(argv)
        assert e.value.code == 1
        assert "error:" in capsys.readouterr().err


def test_list_kinds_is_the_closed_set(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["diff", "--list-kinds"]) == 0
    lines = capsys.readouterr().out.splitlines()
    assert [line.split()[0] for line in lines] == list(KINDS)
    for kind, text in KINDS.items():
        assert "wire" in text or kind.startswith("bitfield_"), kind


def test_renaming_everything_in_5_4_30_is_renames_only(tmp_path: Path) -> None:
    """Every message and field abbrev renamed (references followed): one rename each,
    nothing wire-level, identical fingerprints."""
    tree = etree.parse(str(IMC_5_4_30))
    root = tree.getroot()
    for m in root.findall("message"):
        m.set("abbrev", m.get("abbrev", "") + "V2")
        for f in m.findall("field"):
            f.set("abbrev", f.get("abbrev", "") + "_v2")
    groups = {g.get("abbrev") for g in root.iter("message-group")}
    for el in root.iter("message-type"):
        el.set("abbrev", el.get("abbrev", "") + "V2")
    for f in root.iter("field"):
        mt = f.get("message-type")
        if mt is not None and mt not in groups:
            f.set("message-type", mt + "V2")
    renamed = tmp_path / "IMC-renamed.xml"
    tree.write(str(renamed), xml_declaration=True, encoding="UTF-8")
    old, new = load(IMC_5_4_30), load(renamed)
    result = diff_specs(old, new)
    kinds = [c.kind for c in result.changes]
    assert kinds.count("message_renamed") == len(old.messages)
    assert kinds.count("field_renamed") == sum(len(m.fields) for m in old.messages)
    assert set(kinds) == {"message_renamed", "field_renamed"}
    assert not result.wire_breaking and result.exit_status == 0
    assert result.old.fingerprint == result.new.fingerprint


def test_a_spec_against_itself_has_no_changes(tmp_path: Path) -> None:
    for path in (IMC_5_4_30, IMC_5_4_31, ROOT / "spec" / "IMC.xml", PAIRS / "base.xml"):
        spec = load(path)
        assert diff_specs(spec, spec).changes == ()
    # duplicates (which the checker rejects) still pair one to one
    text = (PAIRS / "base.xml").read_text()
    text = text.replace(
        '<value id="1" name="Beta" abbrev="B"/>',
        '<value id="1" name="Beta" abbrev="B"/>\n      <value id="2" name="Bis" abbrev="B"/>',
    ).replace(
        '<field name="Count" abbrev="count" type="uint16_t"/>',
        '<field name="Count" abbrev="count" type="uint16_t"/>\n'
        '    <field name="Count" abbrev="count" type="uint16_t"/>',
    )
    dup = tmp_path / "dup.xml"
    dup.write_text(text)
    spec = load(dup, check=False)
    assert diff_specs(spec, spec).changes == ()


def test_pairs_tell_the_docs_what_to_put_side_by_side() -> None:
    _, _, result = _history("9dee697")
    assert result.old_id(495) == 495 and result.old_id(461) == 461
    assert len(result.pairs) == 302
    r = diff_specs(_load("base"), _load("message_id_changed"))
    assert r.old_id(40) == 4 and r.old_id(4) is None
    r = diff_specs(_load("base"), _load("message_added"))
    assert r.old_id(5) is None


# -- the header: sync numbers and header/footer fields ----------------------------------


def _with_sync(tmp_path: Path, source: Path, sync: str, name: str) -> Path:
    """`source` with only its header's sync value changed."""
    text = source.read_text(encoding="utf-8")
    out = re.sub(
        r'(<field name="Synchronization Number" abbrev="sync" type="uint16_t" value=")0x[0-9A-Fa-f]+"',
        rf'\g<1>{sync}"',
        text,
        count=1,
    )
    assert out != text or sync == "0xFE54"
    path = tmp_path / name
    path.write_text(out, encoding="utf-8")
    return path


@pytest.mark.parametrize(
    ("old_sync", "new_sync"), [("0xFE54", "0xFE55"), ("0xFE53", "0xFE54"), ("0xF511", "0xF531")]
)
def test_a_sync_change_alone_is_wire_breaking_in_every_format(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], old_sync: str, new_sync: str
) -> None:
    old = _with_sync(tmp_path, PAIRS / "base.xml", old_sync, "old.xml")
    new = _with_sync(tmp_path, PAIRS / "base.xml", new_sync, "new.xml")
    result = diff_specs(load(old), load(new))
    assert _rows(result.changes) == [NB, ("sync_changed", None, "sync", "breaking", "compatible")]
    change = result.changes[1]
    assert change.scope == "header"
    assert (change.old, change.new) == (
        {"abbrev": "sync", "value": old_sync},
        {"abbrev": "sync", "value": new_sync},
    )
    assert change.detail.startswith(f"sync {old_sync} -> {new_sync}")
    assert result.old.fingerprint != result.new.fingerprint  # the sync is in the layout
    outs = {}
    for fmt in ("text", "md", "json"):
        assert main(["diff", str(old), str(new), "--format", fmt]) == 2
        outs[fmt] = capsys.readouterr().out
    assert outs["text"].startswith("WIRE-BREAKING: ")
    assert "\nHeader\n  sync_changed " in outs["text"]
    assert (
        "## Header" in outs["md"]
        and "| sync_changed | `sync` | breaking | compatible |" in outs["md"]
    )
    assert f"| sync | `{old_sync}` | `{new_sync}` |" in outs["md"]
    data = json.loads(outs["json"])
    assert [c["kind"] for c in data["changes"]] == ["version_not_bumped", "sync_changed"]
    assert data["changes"][1]["old"] == {"abbrev": "sync", "value": old_sync}
    assert data["changes"][1]["new"] == {"abbrev": "sync", "value": new_sync}
    assert (data["old"]["sync"], data["new"]["sync"]) == (old_sync, new_sync)


def test_5_4_31_with_the_5_5_sync(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    bumped = _with_sync(tmp_path, IMC_5_4_31, "0xFE55", "IMC-5.4.31-fe55.xml")
    result = diff_specs(load(IMC_5_4_31), load(bumped))
    assert [c.kind for c in result.changes] == ["version_not_bumped", "sync_changed"]
    assert main(["diff", str(IMC_5_4_31), str(bumped)]) == 2
    assert "sync 0xFE54 -> 0xFE55" in capsys.readouterr().out


def test_header_field_changes(tmp_path: Path) -> None:
    """Type, order, fixed value, removal and addition of header and footer fields: each
    a header_changed of its own (the checker rejects all of them: diffed unchecked)."""
    base = (PAIRS / "base.xml").read_text(encoding="utf-8")

    def edited(name: str, text: str) -> list[tuple[str, str | None, str, str]]:
        assert text != base, name
        path = tmp_path / f"{name}.xml"
        path.write_text(text, encoding="utf-8")
        r = diff_specs(_load("base"), load(path, check=False))
        return [(c.kind, c.field, c.scope, c.detail) for c in r.changes if c.kind != NB[0]]

    src = '<field name="Source Address" abbrev="src" type="uint16_t"/>'
    src_ent = '<field name="Source Entity" abbrev="src_ent" type="uint8_t"/>'
    crc = '<field name="Check Sum (CRC-16-IBM)" abbrev="crc16" type="uint16_t"/>'
    swapped = base.replace(src, "@").replace(src_ent, src).replace("@", src_ent)
    assert edited("order", swapped) == [
        (
            "header_changed",
            None,
            "header",
            (
                "header order sync, mgid, size, timestamp, src, src_ent, dst, dst_ent"
                " -> sync, mgid, size, timestamp, src_ent, src, dst, dst_ent"
            ),
        )
    ]
    fixed = base.replace(src, src.replace("/>", ' value="7" fixed="true"/>'))
    assert edited("fixed", fixed) == [
        ("header_changed", "src", "header", "header field src: fixed value (none) -> '7'")
    ]
    assert edited("removed", base.replace(src_ent, "")) == [
        (
            "header_changed",
            "src_ent",
            "header",
            "header field src_ent (uint8_t) removed from position 6",
        )
    ]
    footer = base.replace(crc, crc + '\n    <field name="Pad" abbrev="pad" type="uint8_t"/>')
    assert edited("footer", footer) == [
        ("header_changed", "pad", "footer", "footer field pad (uint8_t) added at position 2")
    ]
    renamed = base.replace('abbrev="src_ent"', 'abbrev="source_entity"')
    assert edited("renamed", renamed) == [
        (
            "doc_changed",
            "source_entity",
            "header",
            "header field 6 renamed: src_ent -> source_entity",
        )
    ]


# -- refusals, output details -------------------------------------------------------------


def test_json_changes_carry_old_and_new(capsys: pytest.CaptureFixture[str]) -> None:
    before, after = HISTORY / "9dee697-before.xml", HISTORY / "9dee697-after.xml"
    assert main(["diff", str(before), str(after), "--format", "json"]) == 2
    data = json.loads(capsys.readouterr().out)
    by_kind = {}
    for c in data["changes"]:
        assert set(c) >= {"old", "new"}
        by_kind.setdefault(c["kind"], []).append(c)
    renamed = by_kind["message_renamed"][0]
    assert renamed["old"] == {"abbrev": "KeepSafe", "id": 495}
    assert renamed["new"] == {"abbrev": "StationKeepingExtended", "id": 495}
    removed = by_kind["field_removed"][0]
    assert removed["old"] == {"abbrev": "popup_period", "type": "uint16_t", "position": 9}
    assert removed["new"] is None
    added = by_kind["field_added"][0]
    assert added["old"] is None and added["new"]["abbrev"] == "flags"
    assert by_kind["version_not_bumped"][0]["old"] == {"version": "5.4.11"}
    # enumeration values, renumbered and renamed, name both sides
    r = diff_specs(_load("base"), _load("enum_value_renumbered"))
    value = r.changes[1]
    assert (value.old, value.new) == (
        {"abbrev": "B", "id": 1, "name": "Beta"},
        {"abbrev": "B", "id": 5, "name": "Beta"},
    )
    r = diff_specs(_load("base"), _load("field_type_changed"))
    assert (r.changes[1].old, r.changes[1].new) == ({"type": "uint16_t"}, {"type": "uint32_t"})


def test_every_format_says_what_a_fingerprint_covers_once(
    capsys: pytest.CaptureFixture[str],
) -> None:
    for fmt in ("text", "md", "json"):
        main(["diff", str(PAIRS / "base.xml"), str(PAIRS / "field_removed.xml"), "--format", fmt])
        out = capsys.readouterr().out
        assert out.count("cover the layout only") == 1, fmt
        assert out.count("enumeration and bitfield values are not in them") == 1, fmt


def test_the_text_header_mentions_the_version_only_when_something_changed(
    capsys: pytest.CaptureFixture[str],
) -> None:
    assert main(["diff", str(PAIRS / "base.xml"), str(PAIRS / "base.xml")]) == 0
    first = capsys.readouterr().out.splitlines()[0]
    assert first.startswith("no changes: IMC 1.0 -> IMC 1.0; fingerprint ")
    assert "version" not in first
    assert main(["diff", str(PAIRS / "base.xml"), str(PAIRS / "version_bumped.xml")]) == 2
    assert "; version bumped; " in capsys.readouterr().out.splitlines()[0]
    assert main(["diff", str(PAIRS / "base.xml"), str(PAIRS / "field_removed.xml")]) == 2
    assert "; version not bumped; " in capsys.readouterr().out.splitlines()[0]


# -- from git ------------------------------------------------------------------------------


def _git(cwd: Path, *args: str) -> str:
    done = subprocess.run(
        ["git", "-c", "user.name=t", "-c", "user.email=t@example.org", *args],
        cwd=cwd,
        capture_output=True,
        text=True,
        check=True,
        timeout=60,
    )
    return done.stdout


@pytest.fixture
def repo(tmp_path: Path) -> Path:
    """A git repository with two commits of spec/IMC.xml: base.xml, then a field removed."""
    root = tmp_path / "repo"
    (root / "spec").mkdir(parents=True)
    _git(root, "init", "-q", "-b", "main")
    (root / "spec" / "IMC.xml").write_text((PAIRS / "base.xml").read_text())
    _git(root, "add", "spec/IMC.xml")
    _git(root, "commit", "-q", "-m", "base")
    (root / "spec" / "IMC.xml").write_text((PAIRS / "field_removed.xml").read_text())
    _git(root, "commit", "-q", "-am", "remove Data.count")
    return root


def test_diff_from_git(
    repo: Path, monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    monkeypatch.chdir(repo)
    assert main(["diff", "HEAD~1:spec/IMC.xml", "spec/IMC.xml"]) == 2
    out = capsys.readouterr().out
    assert "field_removed  count" in out
    assert main(["diff", "--git", "HEAD~1", "spec/IMC.xml", "--format", "json"]) == 2
    data = json.loads(capsys.readouterr().out)
    assert data["old"]["path"] == "HEAD~1:spec/IMC.xml"
    assert data["old"]["md5"] == hashlib.md5((PAIRS / "base.xml").read_bytes()).hexdigest()
    assert [c["kind"] for c in data["changes"]] == ["version_not_bumped", "field_removed"]
    assert main(["diff", "--git", "HEAD", "spec/IMC.xml"]) == 0  # nothing since the last commit
    capsys.readouterr()
    # from a subfolder, --git names the file as the command line does
    monkeypatch.chdir(repo / "spec")
    assert main(["diff", "--git", "HEAD~1", "IMC.xml"]) == 2
    assert main(["diff", "HEAD~1:./IMC.xml", "IMC.xml"]) == 2
    capsys.readouterr()


def test_diff_from_git_errors(
    repo: Path, tmp_path: Path, monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    monkeypatch.chdir(repo)
    assert main(["diff", "HEAD:spec/missing.xml", "spec/IMC.xml"]) == 1
    err = capsys.readouterr().err
    assert err.startswith("HEAD:spec/missing.xml:0: error: cannot read spec from git: no file")
    assert main(["diff", "--git", "v9.9", "spec/IMC.xml"]) == 1
    assert "v9.9:spec/IMC.xml:0: error: cannot read spec from git: no revision 'v9.9'" in (
        capsys.readouterr().err
    )
    assert main(["diff", "HEAD:spec", "spec/IMC.xml"]) == 1
    assert "is a tree, not a file" in capsys.readouterr().err
    assert main(["diff", "--git", "HEAD", "a.xml", "b.xml"]) == 1
    assert "--git REV takes one spec" in capsys.readouterr().err
    # a broken spec in git: its diagnostics name it REV:PATH:line
    (repo / "spec" / "IMC.xml").write_text(
        (PAIRS / "base.xml").read_text().replace('id="2" name="Stop"', 'id="1" name="Stop"')
    )
    _git(repo, "commit", "-q", "-am", "break it")
    (repo / "spec" / "IMC.xml").write_text((PAIRS / "base.xml").read_text())
    assert main(["diff", "HEAD~1:spec/IMC.xml", "HEAD:spec/IMC.xml"]) == 1
    err = capsys.readouterr().err
    assert re.search(
        r"^HEAD:spec/IMC\.xml:\d+: error: message Stop: id 1 is already used", err, re.MULTILINE
    )
    assert "--no-check compares anyway" in err
    # outside any repository
    outside = tmp_path / "outside"
    outside.mkdir()
    monkeypatch.chdir(outside)
    monkeypatch.setenv("GIT_CEILING_DIRECTORIES", str(tmp_path))
    assert main(["diff", "HEAD:IMC.xml", str(PAIRS / "base.xml")]) == 1
    assert "cannot read spec from git: not in a git repository" in capsys.readouterr().err


# -- the pre-commit hook and the CI job of docs/spec-editors.md ---------------------------


def _imcgen_shim(tmp_path: Path) -> dict[str, str]:
    """An environment whose `imcgen` is this checkout's generator."""
    import os
    import sys

    bin_dir = tmp_path / "bin"
    bin_dir.mkdir()
    shim = bin_dir / "imcgen"
    shim.write_text(f'#!/bin/sh\nexec "{sys.executable}" -m imcgen "$@"\n')
    shim.chmod(0o755)
    env = dict(os.environ)
    env["PATH"] = f"{bin_dir}{os.pathsep}{env.get('PATH', '')}"
    env["PYTHONPATH"] = str(ROOT / "generator")
    return env


def test_pre_commit_hook_refuses_an_unbumped_wire_break(repo: Path, tmp_path: Path) -> None:
    env = _imcgen_shim(tmp_path)
    env["IMC_SPEC"] = "spec/IMC.xml"
    hook = repo / ".git" / "hooks" / "pre-commit"
    hook.write_bytes((ROOT / "scripts" / "imc-pre-commit").read_bytes())
    hook.chmod(0o755)
    spec = repo / "spec" / "IMC.xml"

    def commit(message: str, stage: str = "-a") -> subprocess.CompletedProcess[str]:
        return subprocess.run(
            [
                "git",
                "-c",
                "user.name=t",
                "-c",
                "user.email=t@example.org",
                "commit",
                "-q",
                stage,
                "-m",
                message,
            ],
            cwd=repo,
            env=env,
            capture_output=True,
            text=True,
            check=False,
            timeout=120,
        )

    head = _git(repo, "rev-parse", "HEAD")
    # HEAD has Data without count; putting a field back in is wire-breaking, version 1.0 kept
    spec.write_text((PAIRS / "base.xml").read_text())
    refused = commit("add count back")
    assert refused.returncode != 0
    # git shows a hook's output on stderr
    assert "version_not_bumped" in refused.stderr and "field_added" in refused.stderr
    assert "breaks the wire but keeps the version" in refused.stderr
    assert _git(repo, "rev-parse", "HEAD") == head
    # the same change with the version bumped goes in
    spec.write_text((PAIRS / "base.xml").read_text().replace('version="1.0"', 'version="1.1"'))
    done = commit("add count back, version 1.1")
    assert done.returncode == 0, done.stderr
    assert "field_added" in done.stderr
    # a documentation-only edit goes in; so does a commit that does not touch the spec
    spec.write_text(spec.read_text().replace("A small spec for diff tests.", "A small spec."))
    assert commit("reword").returncode == 0
    (repo / "notes.txt").write_text("x\n")
    _git(repo, "add", "notes.txt")
    assert commit("notes").returncode == 0
    # what is checked is the staged file, not the working tree
    spec.write_text(
        (PAIRS / "field_removed.xml").read_text().replace('version="1.0"', 'version="1.1"')
    )
    _git(repo, "add", "spec/IMC.xml")
    spec.write_text((PAIRS / "base.xml").read_text().replace('version="1.0"', 'version="1.1"'))
    staged = commit("remove count again, version kept", stage="--quiet")
    assert staged.returncode != 0 and "field_removed" in staged.stderr
    assert commit("keep count").returncode == 0  # -a stages the working tree's good file
    # a broken staged spec is refused with its diagnostics
    spec.write_text(spec.read_text().replace('id="2" name="Stop"', 'id="1" name="Stop"'))
    broken = commit("broken")
    assert broken.returncode != 0
    assert ":spec/IMC.xml:" in broken.stderr and "--no-check compares anyway" in broken.stderr


def test_ci_job_of_the_spec_editors_doc(repo: Path, tmp_path: Path) -> None:
    """The `run:` script of the GitHub Actions job, as docs/spec-editors.md gives it:
    it fails on an unbumped wire break and writes the Markdown report to the summary."""
    doc = (ROOT / "docs" / "spec-editors.md").read_text(encoding="utf-8")
    job = re.search(r"```yaml\n(.*?)```", doc, re.DOTALL)
    assert job is not None
    script = job.group(1).split("        run: |\n", 1)[1]
    script = "\n".join(line[10:] for line in script.splitlines())
    env = _imcgen_shim(tmp_path)
    summary = tmp_path / "summary.md"

    def job_run(base: str) -> int:
        summary.write_text("")
        env.update(BASE=base, IMC_SPEC="spec/IMC.xml", GITHUB_STEP_SUMMARY=str(summary))
        done = subprocess.run(
            ["bash", "-e", "-c", script], cwd=repo, env=env, capture_output=True, check=False
        )
        return done.returncode

    assert job_run("HEAD~1") == 2  # field removed, version 1.0 kept
    text = summary.read_text()
    assert text.startswith("# IMC 1.0 -> IMC 1.0") and "| field_removed | `count` |" in text
    assert job_run("HEAD") == 0
    assert summary.read_text().startswith("# IMC 1.0 -> IMC 1.0")
