"""The C++ library's IMC_OPTIMIZE_FOR_SIZE build (table-driven codecs, src/compact.cpp):
it builds warning-free with the strict flags of test_cpp.py (g++ and clang++), its
message sources then hold no compiled codec, the depth limits hold in both byte orders,
imc_generate(... OPTIMIZE_FOR_SIZE) turns it on, and the edge spec's conformance corpus
runs clean through the testee built so, under ASan and UBSan.

Slow (conftest.py): each test builds the edge spec's library.
"""

from __future__ import annotations

import shutil
import subprocess
import sys
from pathlib import Path

import pytest
from conftest import EDGE_SPEC, ROOT
from imcgen.codegen.generate import generate
from test_cpp import COMPILERS, DEPTH_MAIN, build_consumer, run, sanitized_env

CACHE = ROOT / ".cache" / "cpp-size-tests"

pytestmark = pytest.mark.skipif(
    shutil.which("cmake") is None or shutil.which("ninja") is None or not COMPILERS,
    reason="cmake, ninja and a C++ compiler are needed",
)


def symbols(library: Path) -> str:
    """The demangled names the library's objects define."""
    done = subprocess.run(
        ["nm", "-C", "--defined-only", str(library)],
        capture_output=True,
        text=True,
        timeout=120,
        check=True,
    )
    return done.stdout


def check_table_driven(library: Path) -> None:
    names = symbols(library)
    # the walkers are in the library, and no message source compiled a codec of its own
    assert "imc::detail::compact::decode_fields(" in names
    assert "imc::detail::compact::encode_fields(" in names
    assert "FieldDecoder" not in names and "EncodeVisitor" not in names
    assert "imc::detail::encode_text" not in names  # src/codec.cpp is left out


@pytest.mark.parametrize("cxx", COMPILERS)
def test_size_build_is_warning_free_table_driven_and_keeps_the_depth_limits(
    cxx: str, tmp_path: Path
) -> None:
    """The edge spec without the precompiled header (each source with its own
    includes), -Werror and the strict flags; DEPTH_MAIN encodes a chain one
    deeper than the limit in both byte orders (too_deep, at the same field) and
    one as deep, which decodes back."""
    project = CACHE / "edge"
    generate(EDGE_SPEC, project, ["cpp"])
    how = (
        "set(IMC_OPTIMIZE_FOR_SIZE ON)\nset(IMC_PRECOMPILE_HEADERS OFF)\n"
        f"add_subdirectory({project / 'cpp'} imc)"
    )
    program = build_consumer(tmp_path, how, DEPTH_MAIN)
    check_table_driven(tmp_path / "build" / "imc" / "libimc.a")
    run([str(program)])


def test_imc_generate_forwards_optimize_for_size(tmp_path: Path) -> None:
    """imc_generate(SPEC ... OPTIMIZE_FOR_SIZE) configures the library with the option on
    (its compile definition in the build), and without the keyword leaves it off."""
    imcgen = Path(sys.executable).with_name("imcgen")
    for keyword, want in (("OPTIMIZE_FOR_SIZE", True), ("", False)):
        src = tmp_path / f"src{want}"
        src.mkdir()
        (src / "CMakeLists.txt").write_text(
            "cmake_minimum_required(VERSION 3.16)\nproject(user LANGUAGES CXX)\n"
            f"include({ROOT / 'cmake' / 'imcgenConfig.cmake'})\n"
            f"imc_generate(SPEC {EDGE_SPEC} IMCGEN {imcgen if imcgen.exists() else 'imcgen'}"
            f" {keyword})\n"
        )
        build = tmp_path / f"build{want}"
        run(["cmake", "-G", "Ninja", "-S", str(src), "-B", str(build)])
        ninja = (build / "build.ninja").read_text()
        assert ("-DIMC_OPTIMIZE_FOR_SIZE=1" in ninja) is want
        assert ("compact.cpp.o" in ninja) is want


def test_corpus_clean_in_size_mode_under_asan_and_ubsan() -> None:
    """conformance/run --backend cpp on the edge spec with IMCGEN_CPP_SIZE=1: every
    vector byte-exact, every reject of the same error kind, no sanitizer report. The
    size mode's testee builds are removed first, so that the library checked after the
    run is the one it built."""
    testees = ROOT / ".cache" / "testee" / "cpp"
    for old in testees.glob("*/build-asan-size-*"):
        shutil.rmtree(old)
    out = run(
        [str(ROOT / "conformance" / "run"), "--backend", "cpp", "--spec", str(EDGE_SPEC)],
        cwd=ROOT,
        env=dict(sanitized_env(), IMCGEN_CPP_SIZE="1"),
        timeout=1500,
    )
    assert "OK" in out
    libraries = list(testees.glob("*/build-asan-size-*/imc/libimc.a"))
    assert libraries, "the testee was not built in its size mode"
    for library in libraries:
        check_table_driven(library)
