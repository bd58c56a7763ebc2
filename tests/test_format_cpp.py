"""The C++ backend writes code already in the style of its .clang-format, and
runs no process to do so: for every spec, clang-format (a test dependency
only) would change no byte of any C++ file it generates, headers, sources and
the runtime's copies alike; and generation works with no program to run."""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest
from conftest import EDGE_SPEC, IMC_5_4_30, IMC_5_4_31, PROJECT_SPEC, ROOT
from imcgen.backends import cpp
from imcgen.generate import generate

SPECS = [PROJECT_SPEC, EDGE_SPEC, IMC_5_4_30, IMC_5_4_31]

needs_clang_format = pytest.mark.skipif(
    shutil.which("clang-format") is None, reason="clang-format (Debian package clang-format)"
)


def unformatted(files: list[Path], style: Path) -> str:
    """clang-format's complaints about the files (empty when it would change none)."""
    done = subprocess.run(
        ["clang-format", f"--style=file:{style}", "--dry-run", "-Werror", *map(str, files)],
        capture_output=True,
        text=True,
        timeout=600,
        check=False,
    )
    return "" if done.returncode == 0 else (done.stderr or done.stdout or "failed")[-6000:]


@needs_clang_format
@pytest.mark.parametrize("spec", SPECS, ids=[p.stem for p in SPECS])
def test_generated_cpp_is_clang_format_clean(spec: Path, tmp_path: Path) -> None:
    generate(spec, tmp_path, ["cpp"])
    out = tmp_path / "cpp"
    files = sorted(p for p in out.rglob("*") if p.suffix in cpp.CPP_SUFFIXES)
    # every message has its header, and the runtime's copies are there too
    assert len(list((out / "include" / "imc" / "messages").glob("*.hpp"))) >= 7
    assert out / "src" / "codec.cpp" in files and out / "include" / "imc" / "wire.hpp" in files
    style = (ROOT / "runtime" / "cpp" / ".clang-format").read_text()
    assert (out / ".clang-format").read_text().endswith(style)
    assert unformatted(files, out / ".clang-format") == ""


@needs_clang_format
def test_hand_written_cpp_is_clang_format_clean() -> None:
    """The runtime (copied verbatim into every output), the testee and the benches."""
    files = [
        *(ROOT / "runtime" / "cpp").rglob("*.[ch]pp"),
        *(ROOT / "conformance" / "testees" / "cpp").glob("*.cpp"),
        *(ROOT / "benches" / "cpp").glob("*.cpp"),
    ]
    assert len(files) >= 11
    assert unformatted(sorted(files), ROOT / "runtime" / "cpp" / ".clang-format") == ""


def test_generation_runs_no_process(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    """Any way of starting a program raises while the cpp backend generates."""

    def refuse(*args: object, **kwargs: object) -> None:
        raise AssertionError(f"the cpp backend started a process: {args!r}")

    monkeypatch.setattr(subprocess.Popen, "__init__", refuse)
    for name in ("system", "popen", "fork", "forkpty", "posix_spawn", "posix_spawnp"):
        if hasattr(os, name):
            monkeypatch.setattr(os, name, refuse)
    for name in ("execv", "execve", "execvp", "execvpe", "spawnv", "spawnve"):
        if hasattr(os, name):
            monkeypatch.setattr(os, name, refuse)
    changed = generate(IMC_5_4_31, tmp_path, ["cpp"])
    assert "cpp/include/imc/messages/EstimatedState.hpp" in changed
    assert (tmp_path / "cpp" / "src" / "factory.cpp").is_file()


def test_generation_needs_no_program_on_path(tmp_path: Path) -> None:
    """With an empty PATH (no clang-format, nothing at all) the cpp backend
    generates the same files as with the full one."""
    env = dict(os.environ, PATH="")
    done = subprocess.run(
        [sys.executable, "-m", "imcgen", "generate", "--spec", str(EDGE_SPEC)]
        + ["--out", str(tmp_path / "bare"), "--backend", "cpp"],
        cwd=ROOT,
        env=env,
        capture_output=True,
        text=True,
        timeout=600,
        check=False,
    )
    assert done.returncode == 0, done.stderr
    generate(EDGE_SPEC, tmp_path / "full", ["cpp"])
    bare = sorted(p.relative_to(tmp_path / "bare") for p in (tmp_path / "bare").rglob("*"))
    full = sorted(p.relative_to(tmp_path / "full") for p in (tmp_path / "full").rglob("*"))
    assert bare == full and len(bare) > 20
    for rel in bare:
        if (tmp_path / "full" / rel).is_file():
            assert (tmp_path / "bare" / rel).read_bytes() == (tmp_path / "full" / rel).read_bytes()
