"""imcgen installs as a distribution and works from anywhere.

A wheel and an sdist are built from the checkout and installed into fresh virtual
environments; the installed `imcgen`, run from outside the checkout with a PATH that
holds nothing but the venv (no formatter, no compiler), generates every backend for
IMC 5.4.31, and for spec/IMC.xml exactly the committed generated/.
"""

from __future__ import annotations

import filecmp
import shutil
import subprocess
import sys
import zipfile
from pathlib import Path

import pytest
from conftest import IMC_5_4_31, PROJECT_SPEC, ROOT
from imcgen.codegen import backends


def run(*args: str | Path, cwd: Path, env: dict[str, str] | None = None) -> str:
    done = subprocess.run(
        [str(a) for a in args],
        cwd=cwd,
        env=env,
        capture_output=True,
        text=True,
        timeout=900,
        check=False,
    )
    assert done.returncode == 0, f"{args}: {done.stdout}\n{done.stderr}"
    return done.stdout


def tree_differences(a: Path, b: Path) -> list[str]:
    """Paths that differ between two trees (missing on either side, or other bytes)."""
    found: list[str] = []

    def walk(cmp: filecmp.dircmp[str], rel: str) -> None:
        found.extend(f"{rel}{n}" for n in cmp.left_only + cmp.right_only)
        _, mismatch, errors = filecmp.cmpfiles(cmp.left, cmp.right, cmp.common_files, shallow=False)
        found.extend(f"{rel}{n}" for n in mismatch + errors)
        for name, sub in cmp.subdirs.items():
            walk(sub, f"{rel}{name}/")

    walk(filecmp.dircmp(a, b), "")
    return found


@pytest.fixture(scope="module")
def dists(tmp_path_factory: pytest.TempPathFactory) -> dict[str, Path]:
    out = tmp_path_factory.mktemp("dist")
    # the sdist, then the wheel built from it (build's default): what the checkout's own
    # build/ folder holds, left from an older build, cannot slip into the wheel
    run(sys.executable, "-m", "build", "--outdir", out, ROOT, cwd=out)
    wheel = next(out.glob("imcgen-*.whl"))
    sdist = next(out.glob("imcgen-*.tar.gz"))
    return {"wheel": wheel, "sdist": sdist}


def test_wheel_carries_templates_runtimes_and_corpus(dists: dict[str, Path]) -> None:
    names = set(zipfile.ZipFile(dists["wheel"]).namelist())
    for rel in (
        "imcgen/_data/templates/cpp/CMakeLists.txt.j2",
        "imcgen/_data/runtime/cpp/.clang-format",
        "imcgen/_data/runtime/python/runtime.py",
        "imcgen/_data/runtime/rust/crc.rs",
        "imcgen/_data/conformance/run",
        "imcgen/_data/cmake/imcgenConfig.cmake",
        "imcgen/_data/crates/imc/Cargo.toml",
        "imcgen/_data/crates/imc/build.rs",
        "imcgen/_data/crates/imc/src/lib.rs",
    ):
        assert rel in names, rel
    assert any(n.startswith("imcgen/_data/conformance/corpus/") for n in names)
    assert not any("__pycache__" in n or "/target/" in n for n in names)


@pytest.mark.parametrize("kind", ["wheel", "sdist"])
def test_installed_imcgen_generates_every_backend(
    kind: str, dists: dict[str, Path], tmp_path: Path
) -> None:
    venv = tmp_path / "venv"
    run(sys.executable, "-m", "venv", venv, cwd=tmp_path)
    run(venv / "bin" / "python", "-m", "pip", "install", "--quiet", dists[kind], cwd=tmp_path)
    # nothing on PATH but the venv: no clang-format, rustfmt, ruff, compiler or git
    env = {"PATH": str(venv / "bin"), "HOME": str(tmp_path)}
    work = tmp_path / "elsewhere"
    work.mkdir()
    out = work / "out"
    run(venv / "bin" / "imcgen", "generate", "--spec", IMC_5_4_31, "--out", out, cwd=work, env=env)
    assert {p.name for p in out.iterdir()} == set(backends.names())
    assert (out / "cpp" / "include" / "imc" / "messages" / "EstimatedState.hpp").is_file()
    assert (out / "rust" / "src" / "lib.rs").is_file()
    assert (out / "python" / "imc" / "_pure" / "messages.py").is_file()
    mine = work / "mine"
    run(
        venv / "bin" / "imcgen",
        "generate",
        "--spec",
        PROJECT_SPEC,
        "--out",
        mine,
        cwd=work,
        env=env,
    )
    assert tree_differences(ROOT / "generated", mine) == []


FIND_PACKAGE_PROJECT = """cmake_minimum_required(VERSION 3.16)
project(user LANGUAGES CXX)
find_package(imcgen CONFIG REQUIRED)
imc_generate(SPEC ${CMAKE_SOURCE_DIR}/IMC.xml)
add_executable(app main.cpp)
target_link_libraries(app PRIVATE imc::imc)
"""

FIND_PACKAGE_MAIN = """#include <imc/imc.hpp>
int main() { return imc::make_message("Event") ? 0 : 1; }
"""


@pytest.mark.slow
@pytest.mark.skipif(
    shutil.which("cmake") is None or shutil.which("ninja") is None, reason="cmake and ninja"
)
def test_find_package_imcgen_from_the_wheel(dists: dict[str, Path], tmp_path: Path) -> None:
    """`imcgen --cmake-dir` of the wheel in a clean venv: find_package(imcgen) and
    imc_generate() build a program with nothing generated first, with the venv's imcgen."""
    venv = tmp_path / "venv"
    run(sys.executable, "-m", "venv", venv, cwd=tmp_path)
    run(venv / "bin" / "python", "-m", "pip", "install", "--quiet", dists["wheel"], cwd=tmp_path)
    clean = {"PATH": str(venv / "bin"), "HOME": str(tmp_path)}
    cmake_dir = Path(run(venv / "bin" / "imcgen", "--cmake-dir", cwd=tmp_path, env=clean).strip())
    assert cmake_dir.is_relative_to(venv) and (cmake_dir / "imcgenConfig.cmake").is_file()
    src = tmp_path / "user"
    src.mkdir()
    (src / "CMakeLists.txt").write_text(FIND_PACKAGE_PROJECT)
    (src / "main.cpp").write_text(FIND_PACKAGE_MAIN)
    (src / "IMC.xml").write_bytes(PROJECT_SPEC.read_bytes())
    # the compilers and cmake from the system; no imcgen on PATH: the venv's is found
    # beside the package
    env = {"PATH": "/usr/bin:/bin", "HOME": str(tmp_path)}
    build = tmp_path / "build"
    run(
        "cmake",
        "-G",
        "Ninja",
        "-S",
        src,
        "-B",
        build,
        f"-Dimcgen_DIR={cmake_dir}",
        cwd=tmp_path,
        env=env,
    )
    cache = (build / "CMakeCache.txt").read_text()
    assert f"IMC_IMCGEN_PROGRAM:FILEPATH={venv}/bin/imcgen" in cache
    run("ninja", "-C", build, cwd=tmp_path, env=env)
    run(build / "app", cwd=tmp_path, env=env)
