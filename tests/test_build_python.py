"""Python installs that fit the machine: `imcgen generate --backend python` alone gives
a pure package that pip installs with nothing fetched and no compiler; with pyo3 (and
rust) beside it the install builds the compiled module, stops with one line when cargo
is missing (before anything is fetched: maturin would download a toolchain) and
IMC_PURE=1 gives the pure package from the same folder; a build in place leaves the
generated tree as it was (cargo's target folder goes elsewhere)."""

from __future__ import annotations

import filecmp
import shutil
import subprocess
import sys
from pathlib import Path

import pytest
from conftest import PROJECT_SPEC
from imcgen.codegen.generate import generate


def pip_install(venv: Path, folder: Path, env: dict[str, str]) -> subprocess.CompletedProcess[str]:
    cmd = [str(venv / "bin" / "python"), "-m", "pip", "install", "--quiet", "--no-index"]
    cmd += ["--disable-pip-version-check", str(folder)]
    return subprocess.run(cmd, env=env, capture_output=True, text=True, check=False, timeout=1800)


def implementation(venv: Path, env: dict[str, str], cwd: Path) -> str:
    code = "import imc; print(imc.IMPLEMENTATION, imc.TrexObservation.ABBREV)"
    done = subprocess.run(
        [str(venv / "bin" / "python"), "-c", code],
        env=env,
        cwd=cwd,
        capture_output=True,
        text=True,
        check=False,
    )
    assert done.returncode == 0, done.stderr
    return done.stdout.strip()


@pytest.fixture
def venv(tmp_path: Path) -> Path:
    folder = tmp_path / "venv"
    subprocess.run([sys.executable, "-m", "venv", str(folder)], check=True)
    return folder


def no_cargo(venv: Path, tmp_path: Path, **more: str) -> dict[str, str]:
    """A PATH with the venv and the system's programs, no cargo; no PYTHONPATH."""
    assert not (Path("/usr/bin/cargo").exists() or Path("/bin/cargo").exists())
    return {"PATH": f"{venv / 'bin'}:/usr/bin:/bin", "HOME": str(tmp_path), **more}


def test_python_alone_installs_pure_with_nothing_fetched(venv: Path, tmp_path: Path) -> None:
    generate(PROJECT_SPEC, tmp_path / "gen", ["python"])
    env = no_cargo(venv, tmp_path)
    done = pip_install(venv, tmp_path / "gen" / "python", env)
    assert done.returncode == 0, done.stderr
    assert implementation(venv, env, tmp_path) == "pure TrexObservation"


def test_without_cargo_one_line_says_how_to_get_the_pure_package(
    venv: Path, tmp_path: Path
) -> None:
    generate(PROJECT_SPEC, tmp_path / "gen", ["python", "pyo3", "rust"])
    folder = tmp_path / "gen" / "python"
    done = pip_install(venv, folder, no_cargo(venv, tmp_path))
    assert done.returncode != 0
    said = [line.strip() for line in done.stderr.splitlines() if "imc:" in line]
    want = (
        "imc: cargo is not on PATH, so the compiled module cannot be built: install Rust "
        f"(https://rustup.rs), or install the pure-Python package with IMC_PURE=1 pip install {folder}"
    )
    assert said == [want], done.stderr
    # and that way works, from the same folder, still with nothing fetched
    env = no_cargo(venv, tmp_path, IMC_PURE="1")
    done = pip_install(venv, folder, env)
    assert done.returncode == 0, done.stderr
    assert implementation(venv, env, tmp_path) == "pure TrexObservation"


def tree_differences(a: Path, b: Path) -> list[str]:
    found: list[str] = []

    def walk(cmp: filecmp.dircmp[str], rel: str) -> None:
        found.extend(f"{rel}{n}" for n in cmp.left_only + cmp.right_only)
        _, mismatch, errors = filecmp.cmpfiles(cmp.left, cmp.right, cmp.common_files, shallow=False)
        found.extend(f"{rel}{n}" for n in mismatch + errors)
        for name, sub in cmp.subdirs.items():
            walk(sub, f"{rel}{name}/")

    # as the project's freshness checks see trees: __pycache__ (the build backend's
    # bytecode, which git ignores too) aside; cargo's target/ would count
    walk(filecmp.dircmp(a, b), "")
    return found


@pytest.mark.slow
@pytest.mark.skipif(shutil.which("cargo") is None, reason="cargo is needed")
def test_native_build_in_place_leaves_the_tree_as_it_was(venv: Path, tmp_path: Path) -> None:
    gen, fresh = tmp_path / "generated", tmp_path / "fresh"
    generate(PROJECT_SPEC, gen, ["python", "pyo3", "rust"])
    generate(PROJECT_SPEC, fresh, ["python", "pyo3", "rust"])
    cargo, maturin = shutil.which("cargo"), shutil.which("maturin")
    assert cargo is not None and maturin is not None
    # maturin from this environment (the build's one requirement: its module and its
    # program), cargo from PATH
    env = {
        "PATH": f"{venv / 'bin'}:{Path(maturin).parent}:{Path(cargo).parent}:/usr/bin:/bin",
        "HOME": str(Path.home()),
        "PYTHONPATH": str(Path(__import__("maturin").__file__).parents[1]),
    }
    cmd = [str(venv / "bin" / "python"), "-m", "pip", "install", "--quiet", "--no-index"]
    cmd += ["--no-build-isolation", str(gen / "python")]
    done = subprocess.run(cmd, env=env, capture_output=True, text=True, timeout=3600, check=False)
    assert done.returncode == 0, done.stderr[-4000:]
    assert tree_differences(fresh, gen) == []
    run_env = {"PATH": env["PATH"], "HOME": str(tmp_path)}
    assert implementation(venv, run_env, tmp_path) == "native TrexObservation"
