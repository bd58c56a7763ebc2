"""The Rust and PyO3 backends write their Rust already in rustfmt's style: no
formatter runs at generation time (nothing but Python and Jinja2), yet every
`.rs` file they make passes `rustfmt --check --edition 2021` unchanged, for the
four specs and for the edge spec with its names grown longer than any LSTS
spec's (which moves many lines across rustfmt's width limits).
"""

from __future__ import annotations

import os
import re
import shutil
import subprocess
import sys
import zlib
from collections.abc import Iterator
from pathlib import Path

import pytest
from conftest import EDGE_SPEC, IMC_5_4_30, IMC_5_4_31, PROJECT_SPEC, ROOT
from imcgen.codegen.backends import pyo3, rust
from imcgen.codegen.layout import Layout
from imcgen.spec import load

SPECS = [PROJECT_SPEC, EDGE_SPEC, IMC_5_4_30, IMC_5_4_31]
IDS = ["imc", "edge", "IMC-5.4.30", "IMC-5.4.31"]

needs_rustfmt = pytest.mark.skipif(
    shutil.which("rustfmt") is None, reason="rustfmt is not installed"
)


def write_rust(spec: Path, out: Path) -> list[Path]:
    """Render both backends in this process; write their .rs files under out."""
    model = Layout(load(spec))
    paths = []
    for name, files in (("rust", rust.render(model)), ("pyo3", pyo3.render(model))):
        for rel, text in files.items():
            if rel.endswith(".rs"):
                assert isinstance(text, str)
                path = out / name / rel
                path.parent.mkdir(parents=True, exist_ok=True)
                path.write_text(text)
                paths.append(path)
    return paths


def rustfmt_check(paths: list[Path]) -> None:
    done = subprocess.run(
        ["rustfmt", "--check", "--edition", "2021", *map(str, paths)],
        capture_output=True,
        text=True,
        check=False,
        timeout=600,
    )
    assert done.returncode == 0, (
        f"rustfmt would change:\n{done.stdout[-6000:]}{done.stderr[-2000:]}"
    )


@needs_rustfmt
@pytest.mark.parametrize("spec", SPECS, ids=IDS)
def test_rust_output_is_rustfmt_clean(spec: Path, tmp_path: Path) -> None:
    paths = write_rust(spec, tmp_path)
    # every crate file is there: lib, messages, runtime (and the pyo3 runtime's
    # modules), roundtrip test, pyo3 sources
    names = {p.name for p in paths}
    assert {
        "lib.rs",
        "message.rs",
        "messages.rs",
        "enums.rs",
        "roundtrip.rs",
        "runtime.rs",
        "packet.rs",
        "writers.rs",
    } <= names
    rustfmt_check(paths)


def longer_names(text: str, k: int) -> str:
    """The spec with every message, field, value and group abbrev (and each
    reference to one) grown by a suffix of 0 to 9 + 9k characters, its length
    drawn from the name, so lines fall on both sides of rustfmt's limits. The
    header and footer keep their names (the checker wants IMC's)."""
    pattern = r'(abbrev|message-type|enum-def|bitfield-def)="([A-Za-z_][A-Za-z_0-9]*)"'

    def grow(m: re.Match[str]) -> str:
        name = m.group(2)
        n = (zlib.crc32(name.encode()) + 7 * k) % (10 + 9 * k)
        return f'{m.group(1)}="{name}{"Long" * (n // 4)}{"x" * (n % 4)}"'

    head, rest = text.split("<header>", 1)
    frame, tail = rest.split("</footer>", 1)
    return f"{re.sub(pattern, grow, head)}<header>{frame}</footer>{re.sub(pattern, grow, tail)}"


@needs_rustfmt
@pytest.mark.parametrize("k", [1, 2])
def test_longer_names_stay_rustfmt_clean(k: int, tmp_path: Path) -> None:
    spec = tmp_path / f"edge-long{k}.xml"
    spec.write_text(longer_names(EDGE_SPEC.read_text(), k))
    model, plain = load(spec), load(EDGE_SPEC)
    # the names did grow, by up to 9 + 9k characters
    longest = max(len(f.abbrev) for m in model.messages for f in m.fields)
    assert longest > max(len(f.abbrev) for m in plain.messages for f in m.fields) + 5 * k
    rustfmt_check(write_rust(spec, tmp_path / "out"))


@needs_rustfmt
def test_runtime_sources_are_rustfmt_clean() -> None:
    """The hand-written runtime is copied verbatim, so it is kept formatted."""
    sources = sorted((ROOT / "runtime" / "rust").glob("*.rs"))
    sources += sorted((ROOT / "runtime" / "pyo3").rglob("*.rs"))
    assert ROOT / "runtime" / "pyo3" / "runtime" / "packet.rs" in sources
    rustfmt_check(sources)


@pytest.fixture
def spawned(monkeypatch: pytest.MonkeyPatch) -> Iterator[list[list[str]]]:
    """Every process started in the test (by subprocess, os.system or os.posix_spawn)."""
    calls: list[list[str]] = []
    real = subprocess.Popen

    class Recording(real):  # type: ignore[misc, valid-type]
        def __init__(self, args: object, *rest: object, **kw: object) -> None:
            calls.append([str(a) for a in args] if isinstance(args, list | tuple) else [str(args)])
            super().__init__(args, *rest, **kw)

    def refuse(*args: object, **kw: object) -> None:
        calls.append([str(a) for a in args])
        raise AssertionError(f"a process was started: {args}")

    monkeypatch.setattr(subprocess, "Popen", Recording)
    monkeypatch.setattr(os, "system", refuse)
    monkeypatch.setattr(os, "posix_spawn", refuse)
    monkeypatch.setattr(os, "posix_spawnp", refuse)
    yield calls


def test_rust_backend_starts_no_process(spawned: list[list[str]]) -> None:
    files = rust.render(Layout(load(IMC_5_4_31)))
    assert any(rel.endswith(".rs") for rel in files)
    assert spawned == []


def test_pyo3_backend_starts_no_process(spawned: list[list[str]]) -> None:
    files = pyo3.render(Layout(load(IMC_5_4_31)))
    assert "src/messages.rs" in files and "src/runtime.rs" in files
    assert spawned == []


def test_generate_needs_no_rustfmt_on_path(tmp_path: Path) -> None:
    """With cargo's tools off PATH the Rust and PyO3 crates are still generated."""
    env = dict(os.environ, PATH="/usr/bin:/bin")
    assert shutil.which("rustfmt", path=env["PATH"]) is None
    done = subprocess.run(
        [sys.executable, "-m", "imcgen", "generate", "--spec", str(EDGE_SPEC)]
        + ["--out", str(tmp_path), "--backend", "rust", "--backend", "pyo3"],
        cwd=ROOT,
        capture_output=True,
        text=True,
        env=env,
        timeout=600,
        check=False,
    )
    assert done.returncode == 0, done.stderr
    assert (tmp_path / "rust" / "src" / "lib.rs").is_file()
    assert (tmp_path / "pyo3" / "src" / "messages.rs").is_file()
