"""The loader and the model on LSTS's specs (read from ../shared) and the project's:
counts, spot values, computed sizes, frozen-ness, and a walk over the XML that
finds every attribute again in the model ("without loss")."""

from __future__ import annotations

import dataclasses
import hashlib
import textwrap
from collections.abc import Iterator
from functools import cache
from pathlib import Path

import pytest
from conftest import IMC_5_4_30, IMC_5_4_31, PROJECT_SPEC, SHARED
from imcgen.spec import load
from imcgen.spec.model import WIRE_TYPES, Enumeration, Field, Message, Spec, Value
from lxml import etree

LSTS = [IMC_5_4_30, IMC_5_4_31]


@cache
def spec_of(path: Path) -> Spec:
    return load(path)


@pytest.fixture(scope="module")
def s30() -> Spec:
    return spec_of(IMC_5_4_30)


@pytest.fixture(scope="module")
def s31() -> Spec:
    return spec_of(IMC_5_4_31)


@pytest.fixture(scope="module")
def project() -> Spec:
    return spec_of(PROJECT_SPEC)


# -- counts -----------------------------------------------------------------------------

GROUPS_30 = {"Maneuver": 33, "ControlCommand": 7, "RemoteData": 2}
GROUPS_31 = {**GROUPS_30, "TypedEntityParametersOptions": 2}

GLOBAL_ENUMS = {
    "Boolean": ("BOOL", [(0, "FALSE"), (1, "TRUE")]),
    "ControlledMode": (
        "CTLMD",
        [(0, "RELINQUISH_HANDOFF_CTL"), (1, "REQUEST_CTL"), (2, "OVERRIDE_CTL")],
    ),
    "SpeedUnits": ("SUNITS", [(0, "METERS_PS"), (1, "RPM"), (2, "PERCENTAGE")]),
    "SystemType": (
        "SYSTEMTYPE",
        [
            (0, "CCU"),
            (1, "HUMANSENSOR"),
            (2, "UUV"),
            (3, "USV"),
            (4, "UAV"),
            (5, "UGV"),
            (6, "STATICSENSOR"),
            (7, "MOBILESENSOR"),
            (8, "WSN"),
        ],
    ),
    "ZUnits": ("Z", [(0, "NONE"), (1, "DEPTH"), (2, "ALTITUDE"), (3, "HEIGHT")]),
    "RSSIUnits": ("RSSIUNITS", [(0, "dB"), (1, "PERCENTAGE")]),
    "UAVType": ("UAVTYPE", [(0, "FIXEDWING"), (1, "COPTER"), (2, "VTOL")]),
}

GLOBAL_BITFIELDS = {
    "CLoopsMask": (
        "CL",
        [
            (0x00000000, "NONE"),
            (0x00000001, "PATH"),
            (0x00000002, "TELEOPERATION"),
            (0x00000004, "ALTITUDE"),
            (0x00000008, "DEPTH"),
            (0x00000010, "ROLL"),
            (0x00000020, "PITCH"),
            (0x00000040, "YAW"),
            (0x00000080, "SPEED"),
            (0x00000100, "YAW_RATE"),
            (0x00000200, "VERTICAL_RATE"),
            (0x00000400, "TORQUE"),
            (0x00000800, "FORCE"),
            (0x00001000, "VELOCITY"),
            (0x00002000, "THROTTLE"),
            (0x40000000, "EXTERNAL"),
            (0x80000000, "NO_OVERRIDE"),
            (0xFFFFFFFF, "ALL"),
        ],
    ),
    "OpLimitsMask": (
        "OPL",
        [
            (0x01, "MAX_DEPTH"),
            (0x02, "MIN_ALT"),
            (0x04, "MAX_ALT"),
            (0x08, "MIN_SPEED"),
            (0x10, "MAX_SPEED"),
            (0x20, "MAX_VRATE"),
            (0x40, "AREA"),
        ],
    ),
}


@pytest.mark.parametrize(
    ("path", "messages", "deprecated", "groups"),
    [
        (IMC_5_4_30, 338, ["Sms", "TrexObservation", "TrexCommand"], GROUPS_30),
        (IMC_5_4_31, 349, ["Sms", "TrexObservation", "TrexCommand", "BDI"], GROUPS_31),
    ],
    ids=["5.4.30", "5.4.31"],
)
def test_counts(path: Path, messages: int, deprecated: list[str], groups: dict[str, int]) -> None:
    spec = spec_of(path)
    assert len(spec.messages) == messages
    assert len(spec.by_id) == messages and len(spec.by_abbrev) == messages
    assert [m.abbrev for m in spec.deprecated] == deprecated
    assert {g.abbrev: len(g.members) for g in spec.groups} == groups
    assert [m.id for m in spec.deprecated if m.abbrev.startswith("Trex")] == [651, 652]
    assert len(spec.enumerations) == 7 and len(spec.bitfields) == 2
    assert {
        e.abbrev: (e.prefix, [(v.id, v.abbrev) for v in e.values]) for e in spec.enumerations
    } == GLOBAL_ENUMS
    assert {
        e.abbrev: (e.prefix, [(v.id, v.abbrev) for v in e.values]) for e in spec.bitfields
    } == GLOBAL_BITFIELDS
    assert all(e.is_global and e.kind == "enum" for e in spec.enumerations)
    assert all(e.is_global and e.kind == "bitfield" for e in spec.bitfields)
    assert len(spec.flags) == 2 and len(spec.categories) == 19
    assert [t.name for t in spec.types] == list(WIRE_TYPES)
    assert [f.abbrev for f in spec.header] == [
        "sync",
        "mgid",
        "size",
        "timestamp",
        "src",
        "src_ent",
        "dst",
        "dst_ent",
    ]
    assert sum(f.type.size or 0 for f in spec.header) == 20
    assert [(f.abbrev, f.type_name) for f in spec.footer] == [("crc16", "uint16_t")]


def test_md5(s30: Spec, s31: Spec) -> None:
    assert s30.md5 == "6e8033743562af8755e5e0350f6d63ca"
    assert s31.md5 == hashlib.md5(IMC_5_4_31.read_bytes()).hexdigest()
    assert (s30.name, s30.version, s31.version) == ("IMC", "5.4.30", "5.4.31")
    assert s30.long_name == "Inter Module Communication"


# -- spot values -----------------------------------------------------------------------------


@pytest.mark.parametrize("path", LSTS, ids=["5.4.30", "5.4.31"])
def test_estimated_state(path: Path) -> None:
    m = spec_of(path).message("EstimatedState")
    assert spec_of(path).message(350) is m
    assert (m.id, m.name, m.category) == (350, "Estimated State", "Navigation")
    assert m.fixed_payload_size == 88 and m.min_payload_size == 88
    assert m.min_message_size == 110
    assert (m.payload_size_text, m.message_size_text) == ("88", "110")
    assert not m.is_variable and m.periodic
    assert [f.abbrev for f in m.fields][:3] == ["lat", "lon", "height"]
    lat = m.field("lat")
    assert (lat.type_name, lat.unit, lat.min, lat.max) == (
        "fp64_t",
        "rad",
        "-1.5707963267948966",
        "1.5707963267948966",
    )
    assert lat.min_number == pytest.approx(-1.5707963267948966)


def test_enum_def_resolves_to_the_global(s31: Spec) -> None:
    f = s31.message("Announce").field("sys_type")
    assert f.enum_def == "SystemType" and f.unit == "Enumerated"
    assert f.values is s31.global_enums["SystemType"]
    assert f.is_enum and not f.is_bitfield
    b = s31.message("VehicleState").field("control_loops")
    assert b.bitfield_def == "CLoopsMask" and b.type_name == "uint32_t"
    assert b.values is s31.global_bitfields["CLoopsMask"]
    assert b.is_bitfield


def test_inline_enum_and_bitfield(s30: Spec) -> None:
    f = s30.message("PlanStatistics").field("properties")
    assert f.values is not None and f.values.kind == "bitfield"
    assert f.values.owner == "PlanStatistics" and not f.values.is_global
    assert (f.prefix, f.values.prefix) == ("PRP", "PRP")
    assert [(v.id, v.id_text, v.abbrev) for v in f.values.values] == [
        (0, "0x00", "BASIC"),
        (1, "0x01", "NONLINEAR"),
        (2, "0x02", "INFINITE"),
        (4, "0x04", "CYCLICAL"),
        (7, "0x07", "ALL"),
    ]
    all_ = f.values.value_by_id(7)
    assert all_ is not None and all_.name == "All" and all_.description


def test_message_list_allowed(s31: Spec) -> None:
    ps = s31.message("PlanSpecification")
    f = ps.field("maneuvers")
    assert (f.type_name, f.message_type, f.allowed) == (
        "message-list",
        "PlanManeuver",
        ("PlanManeuver",),
    )
    assert s31.allowed_messages(f) == (s31.message("PlanManeuver"),)
    actions = ps.field("start_actions")
    assert actions.message_type is None and actions.allowed is None and actions.allows_any


def test_group_typed_field_resolves_to_members(s31: Spec) -> None:
    f = s31.message("PlanManeuver").field("data")
    group = s31.group_by_abbrev["Maneuver"]
    assert f.message_type == "Maneuver" and f.allowed == group.members
    assert len(f.allowed) == 33 and "Goto" in f.allowed and "Loiter" in f.allowed
    held = s31.allowed_messages(f)
    assert [m.id for m in held] == sorted(m.id for m in held)
    assert {m.abbrev for m in held} == set(group.members)
    assert "Maneuver" in s31.message("Goto").groups
    ctl = s31.message("LowLevelControl").field("control")
    assert set(ctl.allowed or ()) == set(s31.group_by_abbrev["ControlCommand"].members)
    assert "DesiredZ" in (ctl.allowed or ())


def test_untyped_message_field_allows_any(s30: Spec) -> None:
    f = s30.message("CacheControl").field("message")
    assert f.type_name == "message" and f.message_type is None
    assert f.allowed is None and f.allows_any
    assert len(s30.allowed_messages(f)) == 338
    # an inline field of one message type counts that message at its minimum
    assert s30.message("TrexOperation").payload_size_text == "11+"


def test_state_report_special_values(s31: Spec) -> None:
    m = s31.message("StateReport")
    got = {}
    for f in m.fields:
        if f.values is not None:
            assert f.values.kind == "special" and f.values.prefix is None
            assert not f.is_enum and not f.is_bitfield
            got[f.abbrev] = (f.type_name, [(v.id, v.id_text, v.abbrev) for v in f.values.values])
    assert got == {
        "altitude": ("uint16_t", [(0xFFFF, "0xFFFF", "ALT_UNKNOWN")]),
        "depth": ("uint16_t", [(0xFFFF, "0xFFFF", "DEP_UNKNOWN")]),
        "fuel": ("int8_t", [(-1, "-1", "FUEL_UNKNOWN")]),
        "exec_state": (
            "int8_t",
            [
                (-1, "-1", "STATE_SERVICE"),
                (-2, "-2", "STATE_BOOT"),
                (-3, "-3", "STATE_CALIBRATION"),
                (-4, "-4", "STATE_ERROR"),
            ],
        ),
    }


def test_hex_value_ids(s30: Spec) -> None:
    cl = s30.global_bitfields["CLoopsMask"]
    v = cl.values[-1]
    assert (v.id, v.id_text, v.abbrev, v.name) == (0xFFFFFFFF, "0xFFFFFFFF", "ALL", "All")
    assert cl.value_by_id(0x40000000) is not None
    sync = s30.header[0]
    assert (sync.value, sync.default, sync.fixed) == ("0xFE54", 0xFE54, True)


def test_note_used_by_stable(s30: Spec, s31: Spec) -> None:
    for s in (s30, s31):
        f = s.message("ReportedState").field("rcp_time")
        assert f.note is not None and f.note.startswith("Correct interpretation of this field")
        assert s.message("ClockControl").used_by == "vehicle,ccu"
        assert s.message("HistoricCTD").used_by == "vehicle"
        assert s.message("EstimatedState").used_by is None
        unstable = [m.abbrev for m in s.messages if not m.stable]
        assert unstable == [
            "CreateSession",
            "CloseSession",
            "SessionSubscription",
            "SessionKeepAlive",
            "SessionStatus",
            "ParametersXml",
            "GetParametersXml",
        ]
        assert s.message("EstimatedState").stable


def test_defaults_and_bounds(s31: Spec) -> None:
    fields = [f for m in s31.messages for f in m.fields]
    with_values = [f for f in fields if f.value is not None]
    assert with_values and all(f.default is not None for f in with_values)
    bounded = [f for f in fields if f.min is not None]
    assert all(isinstance(f.min_number, float) for f in bounded if f.type.is_float)
    assert all(isinstance(f.min_number, int) for f in bounded if f.type.is_integer)


# -- the project's spec: the seed's sizes -------------------------------------------------

SEED_SIZES = {
    "TrexObservation": (651, "6+", "28+", True),
    "TrexCommand": (652, "5+", "27+", True),
    "TrexOperation": (655, "11+", "33+", False),
    "TrexAttribute": (656, "7+", "29+", False),
    "TrexToken": (657, "6+", "28+", False),
    "TrexPlan": (658, "4+", "26+", False),
    "Event": (660, "4+", "26+", False),
}


def test_seed_sizes(project: Spec) -> None:
    got = {
        m.abbrev: (m.id, m.payload_size_text, m.message_size_text, m.deprecated)
        for m in project.messages
    }
    assert got == SEED_SIZES
    assert project.message("TrexOperation").min_payload_size == 11
    assert project.message("TrexOperation").min_message_size == 33
    assert all(m.fixed_payload_size is None for m in project.messages)


def test_project_inline_constraints(project: Spec) -> None:
    assert project.message("TrexOperation").field("token").allowed == ("TrexToken",)
    assert project.message("TrexToken").field("attributes").allowed == ("TrexAttribute",)
    assert project.message("TrexPlan").field("tokens").allowed == ("TrexToken",)


def test_project_spec_validates_against_the_xsd() -> None:
    schema = etree.XMLSchema(etree.parse(str(SHARED / "imc" / "IMC.xsd")))
    doc = etree.parse(str(PROJECT_SPEC))
    assert schema.validate(doc), schema.error_log
    # and the schema does reject something: a message without an id
    message = doc.getroot().find("message")
    assert message is not None
    del message.attrib["id"]
    assert not schema.validate(doc)


# -- frozen ---------------------------------------------------------------------------------


def test_model_is_frozen(project: Spec) -> None:
    m = project.messages[0]
    f = m.fields[0]
    with pytest.raises(dataclasses.FrozenInstanceError):
        project.name = "x"  # type: ignore[misc]
    with pytest.raises(dataclasses.FrozenInstanceError):
        m.id = 1  # type: ignore[misc]
    with pytest.raises(dataclasses.FrozenInstanceError):
        f.abbrev = "x"  # type: ignore[misc]
    e = spec_of(IMC_5_4_30).enumerations[0]
    with pytest.raises(dataclasses.FrozenInstanceError):
        e.values[0].id = 5  # type: ignore[misc]
    assert isinstance(project.messages, tuple) and isinstance(m.fields, tuple)
    assert isinstance(e.values, tuple) and isinstance(m.flags, tuple)


# -- without loss: every attribute of the XML is in the model ---------------------------------


def text_of(el: etree._Element | None) -> str:
    if el is None:
        return ""
    return textwrap.dedent("".join(el.itertext())).strip()


def check_values(els: list[etree._Element], values: tuple[Value, ...], where: str) -> Iterator[str]:
    if [int(v.get("id"), 0) for v in els] != [v.id for v in values]:
        yield f"{where}: value ids differ"
        return
    for el, v in zip(els, values, strict=True):
        want = {"id": el.get("id"), "name": el.get("name"), "abbrev": el.get("abbrev")}
        got = {"id": v.id_text, "name": v.name, "abbrev": v.abbrev}
        if want != got or v.line != el.sourceline:
            yield f"{where} value {v.abbrev}: {want} != {got}"
        if text_of(el.find("description")) != v.description:
            yield f"{where} value {v.abbrev}: description differs"


def check_field(el: etree._Element, f: Field, spec: Spec, where: str) -> Iterator[str]:
    attrs = {
        "name": f.name,
        "abbrev": f.abbrev,
        "type": f.type_name,
        "unit": f.unit,
        "min": f.min,
        "max": f.max,
        "value": f.value,
        "prefix": f.prefix,
        "enum-def": f.enum_def,
        "bitfield-def": f.bitfield_def,
        "message-type": f.message_type,
        "note": f.note,
    }
    for name, raw in el.attrib.items():
        if name == "fixed":
            if (raw == "true") != f.fixed:
                yield f"{where}: fixed {raw!r} != {f.fixed}"
        elif name not in attrs:
            yield f"{where}: attribute {name} has no place in the model"
        elif attrs[name] != raw:
            yield f"{where}: {name} {raw!r} != {attrs[name]!r}"
    for name, got in attrs.items():
        if el.get(name) is None and got is not None and name != "name":
            yield f"{where}: {name} is {got!r} in the model but absent in the XML"
    if f.line != el.sourceline:
        yield f"{where}: line {f.line} != {el.sourceline}"
    if text_of(el.find("description")) != f.description:
        yield f"{where}: description differs"
    value_els = el.findall("value")
    if f.enum_def or f.bitfield_def:
        ref = f.enum_def or f.bitfield_def
        table = spec.global_enums if f.enum_def else spec.global_bitfields
        if f.values is not table.get(ref or ""):
            yield f"{where}: {ref} not resolved to the global definition"
    elif value_els:
        if f.values is None:
            yield f"{where}: values lost"
        else:
            yield from check_values(value_els, f.values.values, where)
            if f.values.prefix != el.get("prefix"):
                yield f"{where}: prefix lost"
    elif f.values is not None:
        yield f"{where}: values from nowhere"


def check_message(el: etree._Element, m: Message, spec: Spec) -> Iterator[str]:
    where = f"message {m.abbrev}"
    attrs: dict[str, object] = {
        "id": str(m.id),
        "name": m.name,
        "abbrev": m.abbrev,
        "category": m.category,
        "source": m.source,
        "used-by": m.used_by,
        "flags": ",".join(m.flags),
        "stable": str(m.stable).lower(),
    }
    for name, raw in el.attrib.items():
        if name not in attrs:
            yield f"{where}: attribute {name} has no place in the model"
        elif name == "id":
            if int(raw, 0) != m.id:
                yield f"{where}: id {raw} != {m.id}"
        elif name == "flags":
            if [x.strip() for x in raw.split(",")] != list(m.flags):
                yield f"{where}: flags {raw!r} != {m.flags}"
        elif attrs[name] != raw:
            yield f"{where}: {name} {raw!r} != {attrs[name]!r}"
    if el.get("stable") is None and not m.stable:
        yield f"{where}: unstable without stable=false"
    if m.line != el.sourceline:
        yield f"{where}: line {m.line} != {el.sourceline}"
    if text_of(el.find("description")) != m.description:
        yield f"{where}: description differs"
    field_els = el.findall("field")
    if [f.get("abbrev") for f in field_els] != [f.abbrev for f in m.fields]:
        yield f"{where}: fields differ"
        return
    for fel, f in zip(field_els, m.fields, strict=True):
        yield from check_field(fel, f, spec, f"{where} field {f.abbrev}")


def losses(path: Path) -> Iterator[str]:
    spec = spec_of(path)
    root = etree.parse(str(path)).getroot()
    assert (root.get("name"), root.get("long-name"), root.get("version")) == (
        spec.name,
        spec.long_name,
        spec.version,
    )
    if text_of(root.find("description")) != spec.description:
        yield "spec description differs"
    for section, decls in (("types", spec.types), ("serialization", spec.serialization)):
        els = root.findall(f"{section}/type")
        got = [(t.name, t.size, t.description, t.line) for t in decls]
        want = [
            (
                e.get("name"),
                int(e.get("size")) if e.get("size") else None,
                text_of(e.find("description")),
                e.sourceline,
            )
            for e in els
        ]
        if got != want:
            yield f"<{section}> differs"
    for tag, items in (("units/unit", spec.units), ("flags/flag", spec.flags)):
        want2 = [
            (e.get("abbrev"), e.get("name"), text_of(e.find("description")), e.sourceline)
            for e in root.findall(tag)
        ]
        if [(u.abbrev, u.name, u.description, u.line) for u in items] != want2:
            yield f"{tag} differs"
    if [(c.name, c.line) for c in spec.categories] != [
        (e.get("name"), e.sourceline) for e in root.findall("categories/category")
    ]:
        yield "categories differ"
    for tag, defs in (("enumerations", spec.enumerations), ("bitfields", spec.bitfields)):
        els = root.findall(f"{tag}/def")
        if [e.get("abbrev") for e in els] != [d.abbrev for d in defs]:
            yield f"{tag} differ"
            continue
        for e, d in zip(els, defs, strict=True):
            d_: Enumeration = d
            if (e.get("name"), e.get("prefix"), e.sourceline) != (d_.name, d_.prefix, d_.line):
                yield f"{tag} {d_.abbrev}: attributes differ"
            if text_of(e.find("description")) != d_.description:
                yield f"{tag} {d_.abbrev}: description differs"
            yield from check_values(e.findall("value"), d_.values, f"{tag} {d_.abbrev}")
    gels = root.findall("message-groups/message-group")
    got_groups = [(g.name, g.abbrev, g.members, g.member_lines, g.line) for g in spec.groups]
    want_groups = [
        (
            e.get("name"),
            e.get("abbrev"),
            tuple(t.get("abbrev") for t in e.findall("message-type")),
            tuple(t.sourceline for t in e.findall("message-type")),
            e.sourceline,
        )
        for e in gels
    ]
    if got_groups != want_groups:
        yield "message groups differ"
    for tag, fields in (("header", spec.header), ("footer", spec.footer)):
        els = root.findall(f"{tag}/field")
        if len(els) != len(fields):
            yield f"{tag} differs"
            continue
        if text_of(root.find(f"{tag}/description")) != getattr(spec, f"{tag}_description"):
            yield f"{tag} description differs"
        for e, f in zip(els, fields, strict=True):
            yield from check_field(e, f, spec, f"{tag} field {f.abbrev}")
    mels = root.findall("message")
    if [e.get("abbrev") for e in mels] != [m.abbrev for m in spec.messages]:
        yield "messages differ"
        return
    for e, m in zip(mels, spec.messages, strict=True):
        yield from check_message(e, m, spec)


@pytest.mark.parametrize("path", [*LSTS, PROJECT_SPEC], ids=["5.4.30", "5.4.31", "project"])
def test_loaded_without_loss(path: Path) -> None:
    found = list(losses(path))
    assert found == []


def test_loss_walk_notices_a_loss(s30: Spec) -> None:
    """The walk above is not vacuous: a model missing one note is caught."""
    m = s30.message("ReportedState")
    i = [f.abbrev for f in m.fields].index("rcp_time")
    fields = list(m.fields)
    fields[i] = dataclasses.replace(fields[i], note=None)
    root = etree.parse(str(IMC_5_4_30)).getroot()
    el = root.find("message[@abbrev='ReportedState']")
    assert el is not None
    lossy = dataclasses.replace(m, fields=tuple(fields))
    assert list(check_message(el, lossy, s30)) == [
        f"message ReportedState field rcp_time: note {m.field('rcp_time').note!r} != None"
    ]
    assert list(check_message(el, m, s30)) == []
