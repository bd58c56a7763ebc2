"""The project's own Python passes its linters: ruff (lint and format) and mypy --strict."""

from __future__ import annotations

import subprocess
import sys

from conftest import ROOT

PYTHON_SOURCES = [
    "generator",
    "conformance/lib",
    "conformance/backends",
    "conformance/peers",
    "conformance/testees",
    "tests",
    "benches/python",
    "benches/lib",
    # the commands, Python scripts without a suffix
    "benches/cpp/run",
    "benches/generate",
    "benches/log/run",
    "benches/mcap/run",
    "benches/rust/run",
    "benches/usd/run",
    "conformance/build_corpus",
    "conformance/build_streams",
    "conformance/differential",
    "conformance/fuzz",
    "conformance/run",
    "conformance/testee",
]


def run(*args: str) -> subprocess.CompletedProcess[str]:
    return subprocess.run(
        [sys.executable, "-m", *args],
        cwd=ROOT,
        capture_output=True,
        text=True,
        timeout=600,
        check=False,
    )


def test_ruff_check() -> None:
    r = run("ruff", "check", *PYTHON_SOURCES)
    assert r.returncode == 0, r.stdout + r.stderr


def test_ruff_format() -> None:
    r = run("ruff", "format", "--check", *PYTHON_SOURCES)
    assert r.returncode == 0, r.stdout + r.stderr


def test_mypy_strict_generator() -> None:
    r = run("mypy", "--strict", "generator/imcgen")
    assert r.returncode == 0, r.stdout + r.stderr
