"""The generated C++ translation units include what they use, for any grouping of
messages into units: each `src/messages_NN.cpp` includes the header of every message
its messages hold, and of those they hold, transitively (TrexOperation holds
TrexToken, which holds TrexAttribute; a header only forward-declares what it holds).

The includes are checked against a walk of the spec written here, for the project's
spec and LSTS's, grouped as the backend groups them, every message in a unit of its
own and all in one; then the units of each grouping are compiled (g++
-fsyntax-only: the instantiations that need a complete type happen there), and so
is the unit of IMC 5.1.0 whose grouping put FollowRefState -> Reference ->
DesiredSpeed across units (it did not compile before)."""

from __future__ import annotations

import gzip
import re
import shutil
import subprocess
from pathlib import Path

import pytest
from conftest import EDGE_SPEC, IMC_5_4_31, PROJECT_SPEC, SHARED
from imcgen.codegen.backends import cpp
from imcgen.codegen.layout import Layout
from imcgen.codegen.naming import cpp_type
from imcgen.spec import load
from imcgen.spec.loader import parse_bytes
from imcgen.spec.model import Spec

VERSIONS = SHARED / "imc" / "versions"
IMC_5_1_0 = VERSIONS / "lsts-5.1.0-4b78c7db9c.xml.gz"

#: COST_PER_SOURCE for each grouping: the backend's own; one message per unit (below the
#: least cost of a message, 2.0: see cpp.compile_cost); one unit
GROUPINGS = {"default": cpp.COST_PER_SOURCE, "each-alone": 1.0, "all-in-one": 1e12}

INCLUDE = re.compile(r'^#include "imc/messages/(\w+)\.hpp"$', re.MULTILINE)


def held(spec: Spec, abbrev: str) -> set[str]:
    """What a message holds as the one type of a field, walked to the end."""
    out: set[str] = set()
    todo = [abbrev]
    while todo:
        m = spec.by_abbrev[todo.pop()]
        for f in m.fields:
            if f.type.is_inline and f.allowed is not None and len(f.allowed) == 1:
                t = f.allowed[0]
                if t in spec.by_abbrev and t not in out:
                    out.add(t)
                    todo.append(t)
    return out


def units(spec: Spec, monkeypatch: pytest.MonkeyPatch, grouping: str) -> dict[str, str]:
    monkeypatch.setattr(cpp, "COST_PER_SOURCE", GROUPINGS[grouping])
    files = cpp.render(Layout(spec))
    return {
        rel: text
        for rel, text in files.items()
        if rel.startswith("src/messages_") and isinstance(text, str)
    }


def check_includes(spec: Spec, sources: dict[str, str]) -> int:
    """Asserts every unit includes what its messages hold; returns how many units
    needed a header of a message they do not compile."""
    crossing = 0
    for rel, text in sources.items():
        compiled = set(
            re.findall(r"^std::unique_ptr<Message> (\w+)::create\(\)", text, re.MULTILINE)
        )
        abbrevs = {cpp_type(m.abbrev): m.abbrev for m in spec.messages}
        need = {cpp_type(h) for c in compiled for h in held(spec, abbrevs[c])}
        have = set(INCLUDE.findall(text))
        assert need <= have, f"{rel} lacks {sorted(need - have)}"
        assert compiled <= have, rel
        crossing += bool(need - compiled)
    return crossing


@pytest.mark.parametrize("grouping", GROUPINGS)
@pytest.mark.parametrize("path", [PROJECT_SPEC, IMC_5_4_31], ids=["IMC", "5.4.31"])
def test_units_include_every_type_they_hold(
    path: Path, grouping: str, monkeypatch: pytest.MonkeyPatch
) -> None:
    spec = load(path)
    sources = units(spec, monkeypatch, grouping)
    if grouping != "default":
        assert len(sources) == (1 if grouping == "all-in-one" else len(spec.messages))
    crossing = check_includes(spec, sources)
    if grouping == "each-alone":
        # TrexOperation/TrexPlan hold TrexToken, which holds TrexAttribute: two levels
        assert crossing >= 1
        name = "TrexOperation" if path == PROJECT_SPEC else "TrexPlan"
        (unit,) = [t for t in sources.values() if f"{name}::create()" in t]
        assert {"TrexToken", "TrexAttribute"} <= set(INCLUDE.findall(unit))


def syntax_check(root: Path, rels: list[str]) -> None:
    for rel in rels:
        done = subprocess.run(
            [
                "g++",
                "-std=c++17",
                "-fsyntax-only",
                "-Wall",
                "-Wextra",
                "-Werror",
                "-I",
                str(root / "include"),
                str(root / rel),
            ],
            capture_output=True,
            text=True,
            timeout=600,
            check=False,
        )
        assert done.returncode == 0, f"{rel}:\n{done.stderr[-4000:]}"


def write(files: dict[str, str | bytes], root: Path) -> None:
    for rel, text in files.items():
        p = root / rel
        p.parent.mkdir(parents=True, exist_ok=True)
        if isinstance(text, str):
            p.write_text(text, encoding="utf-8")
        else:
            p.write_bytes(text)


@pytest.mark.skipif(shutil.which("g++") is None, reason="g++ is needed")
@pytest.mark.parametrize("grouping", ["each-alone", "all-in-one"])
def test_units_of_every_grouping_compile(
    grouping: str, tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    spec = load(PROJECT_SPEC)
    monkeypatch.setattr(cpp, "COST_PER_SOURCE", GROUPINGS[grouping])
    files = cpp.render(Layout(spec))
    write(files, tmp_path)
    rels = sorted(r for r in files if r.startswith("src/messages_"))
    assert len(rels) == (len(spec.messages) if grouping == "each-alone" else 1)
    syntax_check(tmp_path, rels)


@pytest.mark.slow
@pytest.mark.skipif(shutil.which("g++") is None, reason="g++ is needed")
def test_a_two_level_nesting_across_units_compiles(tmp_path: Path) -> None:
    """IMC 5.1.0 as the backend groups it: FollowRefState's unit holds Reference,
    which holds DesiredSpeed and DesiredZ, compiled in other units."""
    path = tmp_path / "IMC-5.1.0.xml"
    path.write_bytes(gzip.decompress(IMC_5_1_0.read_bytes()))
    spec = load(path)
    files = cpp.render(Layout(spec))
    (unit,) = [
        r
        for r, t in files.items()
        if r.startswith("src/messages_") and isinstance(t, str) and "FollowRefState::create()" in t
    ]
    text = files[unit]
    assert isinstance(text, str)
    assert "Reference::create()" not in text or "DesiredSpeed::create()" not in text
    write(files, tmp_path / "cpp")
    syntax_check(tmp_path / "cpp", [unit])


@pytest.mark.skipif(shutil.which("g++") is None, reason="g++ is needed")
def test_an_unused_enumeration_over_255_compiles(tmp_path: Path) -> None:
    """A global enumeration no field types, with a value over 255 (and one with a
    negative value): its C++ enum class is wide enough to hold them, so enums.hpp
    compiles (as a uint8_t enum it was a narrowing error)."""
    text = EDGE_SPEC.read_text(encoding="utf-8").replace(
        "</enumerations>",
        """<def name="Wide Unused" abbrev="WideUnused" prefix="WU">
      <value id="0" name="Zero" abbrev="ZERO"/>
      <value id="300" name="Wide" abbrev="WIDE"/>
    </def>
    <def name="Signed Unused" abbrev="SignedUnused" prefix="SU">
      <value id="-1" name="Minus one" abbrev="MINUS_ONE"/>
    </def>
  </enumerations>""",
    )
    spec, diags = parse_bytes(text.encode(), "edge-unused.xml")
    assert spec is not None, diags
    files = cpp.render(Layout(spec))
    enums = files["include/imc/enums.hpp"]
    assert isinstance(enums, str)
    assert "enum class WideUnused : std::uint16_t {" in enums
    assert "enum class SignedUnused : std::int8_t {" in enums
    write(files, tmp_path)
    (tmp_path / "enums.cpp").write_text('#include "imc/enums.hpp"\n', encoding="utf-8")
    syntax_check(tmp_path, ["enums.cpp"])
