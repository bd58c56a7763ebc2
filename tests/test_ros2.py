"""The ros2 backend: a ROS 2 interface package whose every .msg ROS 2's own parser
(rosidl_adapter, Debian's python3-rosidl) reads, names by ROS 2's rules, one-to-one."""

from __future__ import annotations

import json
import re
import shutil
import subprocess
import sys
from functools import cache
from pathlib import Path

import pytest
from conftest import EDGE_SPEC, IMC_5_4_30, IMC_5_4_31, PROJECT_SPEC
from imcgen.codegen.backends import ros2
from imcgen.codegen.layout import Layout
from imcgen.codegen.naming import (
    ROS_CONSTANT_NAME,
    ROS_FIELD_NAME,
    ROS_MESSAGE_NAME,
    RosNames,
    ros_field_spelling,
    ros_free,
    ros_message_spelling,
)
from imcgen.codegen.render import GENERATED_MARK
from imcgen.spec.loader import load

#: parses every .msg of a folder with rosidl_adapter, checks every field's type is a
#: primitive or a message of the package, prints each message's fields and constants
PARSE = """
import json, sys
from pathlib import Path
from rosidl_adapter.parser import BaseType, parse_message_file, validate_field_types
pkg, folder = sys.argv[1], Path(sys.argv[2])
specs = [parse_message_file(pkg, str(p)) for p in sorted(folder.glob("*.msg"))]
known = [BaseType(f"{pkg}/{s.msg_name}") for s in specs]
for s in specs:
    validate_field_types(s, known)
print(json.dumps({
    s.msg_name: {
        "fields": [[str(f.type), f.name] for f in s.fields],
        "constants": [[c.type, c.name, c.value] for c in s.constants],
    }
    for s in specs
}))
"""


@cache
def rosidl_python() -> str | None:
    """A Python that imports rosidl_adapter: this one, or Debian's (python3-rosidl
    installs it for /usr/bin/python3)."""
    for exe in (sys.executable, "/usr/bin/python3", shutil.which("python3") or ""):
        if exe and Path(exe).exists():
            r = subprocess.run(
                [exe, "-c", "import rosidl_adapter.parser"], check=False, capture_output=True
            )
            if r.returncode == 0:
                return exe
    return None


def generate(spec: Path) -> tuple[Layout, dict[str, str | bytes]]:
    lay = Layout(load(spec))
    return lay, ros2.render(lay)


def rosidl_parse(files: dict[str, str | bytes], package: str, tmp: Path) -> dict[str, dict]:
    exe = rosidl_python()
    if exe is None:
        pytest.skip("rosidl_adapter is not installed (scripts/setup installs python3-rosidl)")
    for rel, text in files.items():
        path = tmp / rel
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text(text if isinstance(text, str) else text.decode(), encoding="utf-8")
    r = subprocess.run(
        [exe, "-c", PARSE, package, str(tmp / "msg")],
        check=False,
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert r.returncode == 0, r.stderr[-3000:]
    parsed: dict[str, dict] = json.loads(r.stdout)
    return parsed


@pytest.mark.parametrize(
    "spec", [PROJECT_SPEC, EDGE_SPEC, IMC_5_4_30, IMC_5_4_31], ids=lambda p: p.stem
)
def test_every_msg_parses_with_rosidl(spec: Path, tmp_path: Path) -> None:
    if not spec.is_file():
        pytest.skip(f"{spec} is not there")
    lay, files = generate(spec)
    ros = ros2.interface(lay)
    parsed = rosidl_parse(files, ros.package, tmp_path)
    # a .msg per message and the two helper types, each named by ROS 2's rules
    assert set(parsed) == {m.name for m in ros.messages} | {"ImcHeader", "ImcAny"}
    assert len(ros.messages) == len(lay.spec.messages)
    for name, msg in parsed.items():
        assert ROS_MESSAGE_NAME.match(name), name
        for _, field in msg["fields"]:
            assert ROS_FIELD_NAME.match(field), (name, field)
        for _, const, _ in msg["constants"]:
            assert ROS_CONSTANT_NAME.match(const), (name, const)
    # what rosidl read is what the interface says, field by field
    for m in ros.messages:
        assert parsed[m.name]["fields"][0] == [f"{ros.package}/ImcHeader", "header"]
        got = [f for _, f in parsed[m.name]["fields"]]
        assert got == [f.name for f in m.fields]
        # every IMC field has its ROS 2 field, in spec order
        imc = [f.layout.abbrev for f in m.fields if f.layout is not None]
        assert imc == [f.abbrev for f in m.layout.fields]
    # CMakeLists.txt names every .msg
    cmake = files["CMakeLists.txt"]
    assert isinstance(cmake, str)
    listed = set(re.findall(r'"msg/(\w+)\.msg"', cmake))
    assert listed == set(parsed)
    assert f"<name>{ros.package}</name>" in str(files["package.xml"])


def test_types_and_constants_of_5_4_31(tmp_path: Path) -> None:
    lay, files = generate(IMC_5_4_31)
    ros = ros2.interface(lay)
    parsed = rosidl_parse(files, ros.package, tmp_path)

    def types(name: str) -> dict[str, str]:
        return {f: t for t, f in parsed[name]["fields"]}

    es = types("EstimatedState")
    assert es["lat"] == "float64" and es["phi"] == "float32" and es["depth"] == "float32"
    # plaintext and rawdata as bytes; an enumeration's values as constants of its type
    pc = types("PlanControl")
    assert pc["plan_id"] == "uint8[]" and pc["op"] == "uint8"
    consts = {c[1]: (c[0], c[2]) for c in parsed["PlanControl"]["constants"]}
    assert consts["PC_START"] == ("uint8", 0) and consts["FLG_IGNORE_ERRORS"] == ("uint16", 2)
    # inline of any type as ImcAny, of one type as a bounded array, lists with their nulls
    assert pc["arg"] == f"{ros.package}/ImcAny"
    ps = types("PlanSpecification")
    assert ps["maneuvers"] == f"{ros.package}/PlanManeuver[]"
    assert ps["maneuvers_nulls"] == "uint16[]"
    pm = types("PlanManeuver")
    assert pm["data"] == f"{ros.package}/ImcAny"  # a Maneuver (a group)
    pdb = types("PlanDB")
    assert pdb["arg"] == f"{ros.package}/ImcAny"
    vp = types("VerticalProfile")
    assert vp["num_samples"] == "uint8"
    header = {f: t for t, f in parsed["ImcHeader"]["fields"]}
    assert header == {
        "timestamp": "float64",
        "src": "uint16",
        "src_ent": "uint8",
        "dst": "uint16",
        "dst_ent": "uint8",
        "extra": "uint8[]",
    }


def test_one_type_inline_is_a_bounded_array(tmp_path: Path) -> None:
    lay, files = generate(IMC_5_4_31)
    ros = ros2.interface(lay)
    inline = [
        (m, f)
        for m in ros.messages
        for f in m.fields
        if f.layout is not None and f.layout.shape == "inline"
    ]
    assert inline
    for m, f in inline:
        assert f.kind == "optional" and f.type == f"{f.target}[<=1]", (m.name, f.name)
        assert f"{f.type} {f.name}\n" in str(files[f"msg/{m.name}.msg"])


def test_the_28_names_of_5_4_31_that_break_ros2_rules() -> None:
    spec = load(IMC_5_4_31)
    names = RosNames(spec)
    renamed = names.renamed()
    assert len(renamed) == 28
    assert ("VerticalProfile", "numSamples", "numSamples", "num_samples") in renamed
    assert ("SetImageCoords", "camId", "camId", "cam_id") in renamed
    # one-to-one, and inverted by the same object
    for m in spec.messages:
        ros = [names.fields[m.abbrev][f.abbrev] for f in m.fields]
        assert len(set(ros)) == len(ros)
        for f in m.fields:
            assert names.field_abbrev(m.abbrev, names.fields[m.abbrev][f.abbrev]) == f.abbrev
        assert names.message_abbrev(names.messages[m.abbrev]) == m.abbrev
    # the README lists every one of them
    lay = Layout(spec)
    readme = str(ros2.render(lay)["README.md"])
    for msg, _, old, new in renamed:
        assert f"| {msg} | `{old}` | `{new}` |" in readme


def test_spellings() -> None:
    assert ros_field_spelling("numSamples") == "num_samples"
    assert ros_field_spelling("lat") == "lat"
    assert ros_field_spelling("GroupName") == "group_name"
    assert ros_field_spelling("2d") == "f_2_d"
    assert ros_field_spelling("a__b_") == "a_b"
    assert ros_message_spelling("EstimatedState") == "EstimatedState"
    assert ros_message_spelling("my_msg") == "MyMsg"
    assert ros_message_spelling("3d") == "M3D"
    assert ros_free("class", {"class"}) == "class_2"
    assert ros_free("x", {"x", "x_2"}) == "x_3"
    assert ros_free("ImcAny", {"ImcAny"}, sep="") == "ImcAny2"
    for name in ("num_samples", "f_2_d", "a_b", "class_2"):
        assert ROS_FIELD_NAME.match(name)
    for bad in ("Num", "a__b", "a_", "_a", "2a"):
        assert not ROS_FIELD_NAME.match(bad)


def test_generation_is_deterministic() -> None:
    _, a = generate(PROJECT_SPEC)
    _, b = generate(PROJECT_SPEC)
    assert a == b
    for rel, text in a.items():
        assert (
            GENERATED_MARK in str(text).splitlines()[1 if rel.endswith((".md", ".xml")) else 0]
        ), rel
