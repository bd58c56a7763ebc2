"""C++ in a user's build: a spec edit recompiles only what it changed. A CMake/Ninja
project over the generated library (spec/IMC.xml), built once; then a doc-only edit
of the spec recompiles one object file at most, and a new message its own source and
the factory; no file but imc/spec.hpp carries the spec's MD5 or version."""

from __future__ import annotations

import re
import shutil
import subprocess
from pathlib import Path

import pytest
from conftest import PROJECT_SPEC
from imcgen.codegen.generate import generate

pytestmark = [
    pytest.mark.slow,
    pytest.mark.skipif(
        shutil.which("cmake") is None or shutil.which("ninja") is None,
        reason="cmake and ninja are needed",
    ),
]

PROJECT = """cmake_minimum_required(VERSION 3.16)
project(user LANGUAGES CXX)
add_subdirectory(gen/cpp imc)
add_executable(app main.cpp)
target_link_libraries(app PRIVATE imc::imc)
"""


def readme_program(tree: Path) -> str:
    """The minimal program of the generated tree's README (its ```cpp block)."""
    blocks = re.findall(r"```cpp\n(.*?)```", (tree / "README.md").read_text(), re.DOTALL)
    assert len(blocks) == 1, "the README has one C++ program"
    return str(blocks[0])


# the project's warning flags (tests/test_cpp.py), the README's program included
STRICT = "-Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wsign-conversion -Wold-style-cast -Werror"

NEW_MESSAGE = """  <message id="661" name="Build Probe" abbrev="BuildProbe" category="Autonomy">
    <description>A message added by the test.</description>
    <field name="Value" abbrev="value" type="uint16_t"/>
  </message>
</messages>"""


def run(cmd: list[str], cwd: Path) -> str:
    done = subprocess.run(cmd, cwd=cwd, capture_output=True, text=True, check=False)
    assert done.returncode == 0, f"{' '.join(cmd)}:\n{done.stdout[-3000:]}\n{done.stderr[-3000:]}"
    return done.stdout


def compiled(out: str) -> list[str]:
    """The library's object files a ninja run compiled (its "Building CXX object X"
    lines; the user's main.cpp includes imc/imc.hpp, every message, and is left out)."""
    return [o for o in re.findall(r"Building CXX object (\S+)", out) if "app.dir" not in o]


def test_a_spec_edit_recompiles_only_what_it_changed(tmp_path: Path) -> None:
    spec = tmp_path / "IMC.xml"
    text = PROJECT_SPEC.read_text()
    spec.write_text(text)
    generate(spec, tmp_path / "gen", ["cpp"])
    (tmp_path / "CMakeLists.txt").write_text(PROJECT)
    (tmp_path / "main.cpp").write_text(readme_program(tmp_path / "gen" / "cpp"))
    build = tmp_path / "build"
    run(
        [
            "cmake",
            "-G",
            "Ninja",
            "-S",
            str(tmp_path),
            "-B",
            str(build),
            f"-DCMAKE_CXX_FLAGS={STRICT}",
        ],
        tmp_path,
    )
    first = compiled(run(["ninja", "-C", str(build)], tmp_path))
    assert len(first) > 5, first
    # the README's program runs: the message back as canonical JSON
    printed = run([str(build / "app")], tmp_path)
    assert printed.startswith('{"abbrev":"TrexObservation","timestamp":-1.0,"src":4660,'), printed
    assert compiled(run(["ninja", "-C", str(build)], tmp_path)) == []

    # the same spec with one message's description reworded: its header alone changes
    doc = "This message is used for signaling asynchronous events"
    assert doc in text
    spec.write_text(text.replace(doc, doc + " (reworded)"))
    changed = generate(spec, tmp_path / "gen", ["cpp"])
    assert "cpp/include/imc/messages/Event.hpp" in changed, changed
    assert [c for c in changed if not c.endswith(("Event.hpp", "spec.hpp"))] == []
    again = compiled(run(["ninja", "-C", str(build)], tmp_path))
    assert len(again) <= 1, f"a doc-only edit recompiled {again}"
    assert all("messages_" in o for o in again), again

    # a new message: its own source and the factory (nothing else of the library
    # includes its header)
    spec.write_text(text.replace("</messages>", NEW_MESSAGE))
    generate(spec, tmp_path / "gen", ["cpp"])
    added = compiled(run(["ninja", "-C", str(build)], tmp_path))
    assert sorted(Path(o).name for o in added) <= ["factory.cpp.o", "messages_00.cpp.o"], added
    assert any("factory" in o for o in added), added


def test_only_the_spec_files_carry_its_md5_and_version(tmp_path: Path) -> None:
    """Every backend: the spec's MD5 in only the files that must say it."""
    import hashlib

    # the codecs and the docs (jsonschema, ros2 and wireshark have owners of their own)
    generate(PROJECT_SPEC, tmp_path, ["cpp", "docs", "pyo3", "python", "rust"])
    md5 = hashlib.md5(PROJECT_SPEC.read_bytes()).hexdigest()
    carriers = sorted(
        str(p.relative_to(tmp_path))
        for p in tmp_path.rglob("*")
        if p.is_file() and md5[:16].encode() in p.read_bytes()
    )
    assert carriers == [
        "cpp/include/imc/spec.hpp",
        "docs/html/index.html",
        "docs/markdown/index.md",
        "pyo3/Cargo.lock",
        "pyo3/Cargo.toml",
        # (python/: one module holds every message, so every spec edit rewrites it)
        "python/imc/_pure/messages.py",
        "python/pyproject.toml",
        "rust/Cargo.toml",
        "rust/src/lib.rs",
    ], carriers
    cpp_version = sorted(
        str(p.relative_to(tmp_path / "cpp"))
        for p in (tmp_path / "cpp").rglob("*")
        if p.is_file() and b"5.4.31" in p.read_bytes()
    )
    assert set(cpp_version) <= {
        "include/imc/spec.hpp",
        "CMakeLists.txt",
        "cmake/imcConfig.cmake.in",
    }
