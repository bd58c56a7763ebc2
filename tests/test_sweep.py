"""The history of IMC.xml as a test: a fixed sample of LSTS's committed versions
(../shared/imc/versions/) and OceanScan's fork (spec/tests/oceanscan/) check with
no error, each raising exactly the warnings its oddities call for, and generate in
every backend; slow: conformance/sweep builds and runs IMC 5.1.0 (whose C++ did not
compile: FollowRefState -> Reference -> DesiredSpeed) in C++ and Rust. The whole
sweep is `conformance/sweep` (see conformance/README.md)."""

from __future__ import annotations

import gzip
import json
import os
import subprocess
import sys
from collections import Counter
from pathlib import Path

import pytest
from conftest import ROOT, SHARED
from imcgen.codegen import backends
from imcgen.codegen.generate import generate
from imcgen.spec import parse
from imcgen.spec.check import check_spec

VERSIONS = SHARED / "imc" / "versions"
OCEANSCAN = ROOT / "spec" / "tests" / "oceanscan" / "imc-5.5.10-excerpt.xml"

#: file -> the warnings (rule: count) the checker must raise, and nothing else
SAMPLE = {
    "lsts-5.1.0-4b78c7db9c.xml.gz": {},  # the oldest; <groups> is known
    "lsts-5.4.8-8383e43e16.xml.gz": {"format-characters": 1},  # RowsCoverage.angAperture
    "lsts-5.4.11-cd15743ebf.xml.gz": {"value-range": 1},  # AcousticStatus UNSUPPORTED 666
    "lsts-5.5.0-ee575084ed.xml.gz": {"bitfield-value": 1},  # FORWARD_CAPABILITY 0x16
    "oceanscan": {"category": 12},  # no <categories>
}


def spec_file(name: str, tmp: Path) -> Path:
    if name == "oceanscan":
        return OCEANSCAN
    path = tmp / name.removesuffix(".gz")
    path.write_bytes(gzip.decompress((VERSIONS / name).read_bytes()))
    return path


def test_the_versions_are_all_there() -> None:
    index = json.loads((VERSIONS / "index.json").read_text())
    assert len(index) == 25 == len(list(VERSIONS.glob("*.xml.gz")))
    assert set(SAMPLE) - {"oceanscan"} <= {e["file"] for e in index}


@pytest.mark.parametrize("name", SAMPLE)
def test_sample_checks_with_its_warnings_only(name: str, tmp_path: Path) -> None:
    spec, diags = parse(spec_file(name, tmp_path))
    assert spec is not None
    diags = diags + check_spec(spec)
    assert [str(d) for d in diags if d.severity == "error"] == []
    assert dict(Counter(d.rule for d in diags)) == SAMPLE[name], [str(d) for d in diags]


def test_oldest_generates_in_every_backend(tmp_path: Path) -> None:
    path = spec_file("lsts-5.1.0-4b78c7db9c.xml.gz", tmp_path)
    written = generate(path, tmp_path / "out", jobs=1)
    assert {w.split("/")[0] for w in written} == set(backends.names())
    assert (
        tmp_path / "out" / "cpp" / "include" / "imc" / "messages" / "FollowRefState.hpp"
    ).is_file()


@pytest.mark.slow
def test_oldest_builds_and_runs_in_cpp_and_rust(tmp_path: Path) -> None:
    """conformance/sweep on IMC 5.1.0: the C++ library and the Rust crate compile (in
    their testees) and round-trip random messages of all 211 messages."""
    r = subprocess.run(
        [
            sys.executable,
            str(ROOT / "conformance" / "sweep"),
            "--spec",
            str(VERSIONS / "lsts-5.1.0-4b78c7db9c.xml.gz"),
            "--sample",
            "lsts-5.1.0",
            "--backend",
            "cpp",
            "--backend",
            "rust",
            "--random",
            "2",
            "--work",
            str(tmp_path),
            "--json",
            str(tmp_path / "sweep.json"),
        ],
        capture_output=True,
        text=True,
        timeout=3600,
        check=False,
        env=dict(os.environ, CARGO_BUILD_JOBS="1"),
    )
    assert r.returncode == 0, r.stdout[-3000:] + r.stderr[-3000:]
    (result,) = json.loads((tmp_path / "sweep.json").read_text()).values()
    assert result["generated"] is True and result["conformance"]["ok"] is True
