"""Wire fingerprints: unchanged by names, descriptions, units and values; changed by
anything that moves a byte; shared by every message 5.4.30 and 5.4.31 have in common."""

from __future__ import annotations

import hashlib
import re
from dataclasses import replace

import pytest
from conftest import IMC_5_4_30, IMC_5_4_31, ROOT, SHARED
from imcgen.diff.engine import diff_specs
from imcgen.spec import load
from imcgen.spec.fingerprint import (
    message_closure_fingerprint,
    message_fingerprint,
    message_fingerprints,
    message_layout_text,
    spec_fingerprint,
)
from imcgen.spec.model import Spec

PAIRS = ROOT / "spec" / "tests" / "diff"
HISTORY = SHARED / "imc" / "history"


def _load(name: str) -> Spec:
    return load(PAIRS / f"{name}.xml")


def test_format_is_documented_text_hashed() -> None:
    spec = _load("base")
    plan = spec.message("Plan")
    text = message_layout_text(spec, plan)
    assert text == (
        "imc-layout/1\n"
        "message 3\n"
        "field message {1,2}\n"  # the group Motion, as its members' ids
        "field message {1}\n"
        "field message-list *\n"
    )
    assert message_fingerprint(spec, plan) == hashlib.sha256(text.encode()).hexdigest()[:16]
    for fp in [*message_fingerprints(spec).values(), spec_fingerprint(spec)]:
        assert re.fullmatch(r"[0-9a-f]{16}", fp)
    assert message_layout_text(spec, spec.message("Go")) == (
        "imc-layout/1\nmessage 1\nfield fp32_t\nfield uint8_t\nfield uint8_t\nfield uint8_t\n"
        "field uint8_t\n"
    )


def test_stable_across_loads_and_distinct_per_message() -> None:
    a, b = _load("base"), _load("base")
    assert message_fingerprints(a) == message_fingerprints(b)
    assert spec_fingerprint(a) == spec_fingerprint(b)
    assert len(set(message_fingerprints(a).values())) == len(a.messages)  # the id counts


# pairs whose edit moves no byte: every fingerprint stays
SAME = [
    "message_renamed", "field_renamed", "doc_changed", "doc_reflowed", "unit_changed",
    "range_changed", "default_changed", "flags_changed", "category_changed", "spec_doc_changed",
    "enum_value_added", "enum_value_renamed", "enum_value_renumbered", "enum_prefix_changed",
    "enum_ref_changed", "enum_to_bitfield", "global_enum_value_added", "bitfield_value_moved",
    "enum_added", "bitfield_added", "group_added", "constraint_renamed",
]  # fmt: skip


@pytest.mark.parametrize("name", SAME)
def test_unchanged_by_names_docs_units_and_values(name: str) -> None:
    old, new = _load("base"), _load(name)
    assert message_fingerprints(old) == message_fingerprints(new)
    assert spec_fingerprint(old) == spec_fingerprint(new)


# pairs whose edit changes a layout: (file, messages whose fingerprint changes)
CHANGED = {
    "field_appended": {"Data"},
    "field_inserted": {"Data"},
    "field_removed": {"Data"},
    "field_type_changed": {"Data"},
    "fields_reordered": {"Data"},
    "constraint_narrowed": {"Plan"},
    "constraint_widened": {"Plan"},
    "constraint_any_narrowed": {"Plan"},
    "group_member_added": {"Plan"},  # Plan.step now accepts Data too
    "message_id_changed": {"Data"},
}


@pytest.mark.parametrize("name", sorted(CHANGED))
def test_changed_by_type_order_and_constraints(name: str) -> None:
    old, new = _load("base"), _load(name)
    changed = {
        m.abbrev
        for m in new.messages
        if m.abbrev in old.by_abbrev
        and message_fingerprint(old, old.message(m.abbrev)) != message_fingerprint(new, m)
    }
    assert changed == CHANGED[name]
    assert spec_fingerprint(old) != spec_fingerprint(new)


def test_added_message_changes_only_the_spec_fingerprint() -> None:
    old, new = _load("base"), _load("message_added")
    fo, fn = message_fingerprints(old), message_fingerprints(new)
    assert {i: fn[i] for i in fo} == fo  # Plan.items (any message) counts as "*"
    assert spec_fingerprint(old) != spec_fingerprint(new)


def test_closure_follows_inline_layouts() -> None:
    spec = _load("base")
    go = spec.message("Go")
    wider = replace(go, fields=(replace(go.fields[0], type_name="fp64_t"), *go.fields[1:]))
    changed = replace(spec, messages=tuple(wider if m.id == go.id else m for m in spec.messages))
    plan, data = spec.message("Plan"), spec.message("Data")
    # Plan's own level is the same; what it carries inline is not
    assert message_fingerprint(spec, plan) == message_fingerprint(changed, changed.message("Plan"))
    assert message_closure_fingerprint(spec, plan) != message_closure_fingerprint(
        changed, changed.message("Plan")
    )
    # Data carries nothing inline: its closure is its own layout
    assert message_closure_fingerprint(spec, data) == message_closure_fingerprint(
        changed, changed.message("Data")
    )


def test_5_4_30_and_5_4_31_share_every_common_message() -> None:
    a, b = load(IMC_5_4_30), load(IMC_5_4_31)
    fa, fb = message_fingerprints(a), message_fingerprints(b)
    common = set(fa) & set(fb)
    assert len(common) == 338 and len(fb) - len(common) == 11
    assert {i: fa[i] for i in common} == {i: fb[i] for i in common}
    assert spec_fingerprint(a) != spec_fingerprint(b)  # 11 messages were added
    # the closure of the messages that carry only old messages inline is shared too
    trex = a.message("TrexOperation")
    assert message_closure_fingerprint(a, trex) == message_closure_fingerprint(
        b, b.message("TrexOperation")
    )


@pytest.mark.parametrize("commit", ["9dee697", "881dc16", "fcec5cb"])
def test_fingerprints_agree_with_the_diff(commit: str) -> None:
    """A message's fingerprint changes exactly when the diff finds a change in its
    layout (a field added, removed, retyped or moved, a constraint's set, its id)."""
    old = load(HISTORY / f"{commit}-before.xml", check=False)
    new = load(HISTORY / f"{commit}-after.xml", check=False)
    layout_kinds = {
        "field_added", "field_removed", "field_type_changed", "fields_reordered",
        "message_id_changed",
    }  # fmt: skip
    result = diff_specs(old, new)
    expected = {
        c.id
        for c in result.changes
        if c.kind in layout_kinds or (c.kind == "inline_constraint_changed" and c.wire != "none")
    }
    fo, fn = message_fingerprints(old), message_fingerprints(new)
    assert {i for i in fo.keys() & fn.keys() if fo[i] != fn[i]} == expected
    assert expected  # each of the three pairs changed some layout
