"""The history of IMC.xml as a test: a fixed sample of LSTS's committed versions
(../shared/imc/versions/) and OceanScan's fork (spec/tests/oceanscan/: their 5.5.10
and 5.4.25, whole) check with no error, each raising exactly the warnings its
oddities call for, and generate in every backend (conformance/sweep --no-build on
OceanScan's two). Slow: conformance/sweep builds and runs IMC 5.1.0 (whose C++ did not
compile: FollowRefState -> Reference -> DesiredSpeed) in C++ and Rust, and OceanScan's
two in its sample mode: the C++ library, the Rust crate and the PyO3 module built,
random messages of every message and (5.5.10) the fork's corpus run in every backend.
The whole sweep is `conformance/sweep` (see conformance/README.md)."""

from __future__ import annotations

import gzip
import json
import os
import subprocess
import sys
from collections import Counter
from pathlib import Path
from typing import Any

import pytest
from conftest import ROOT, SHARED
from imcgen.codegen import backends
from imcgen.codegen.generate import generate
from imcgen.spec import parse
from imcgen.spec.check import check_spec

VERSIONS = SHARED / "imc" / "versions"
OCEANSCAN = ROOT / "spec" / "tests" / "oceanscan"
SWEEP = ROOT / "conformance" / "sweep"
#: the sweep builds with one cargo job unless told (it is meant to run beside other work);
#: these tests give its builds the machine's cores, as cargo would (no build flag changes)
SWEEP_ENV = dict(os.environ, CARGO_BUILD_JOBS=str(os.cpu_count() or 1))
sys.path.insert(0, str(ROOT / "conformance" / "lib"))

import corpus
import runner

#: file -> the warnings (rule: count) the checker must raise, and nothing else
SAMPLE = {
    "lsts-5.1.0-4b78c7db9c.xml.gz": {},  # the oldest; <groups> is known
    "lsts-5.4.8-8383e43e16.xml.gz": {"format-characters": 1},  # RowsCoverage.angAperture
    "lsts-5.4.11-cd15743ebf.xml.gz": {"value-range": 1},  # AcousticStatus UNSUPPORTED 666
    "lsts-5.5.0-ee575084ed.xml.gz": {"bitfield-value": 1},  # FORWARD_CAPABILITY 0x16
    # no <categories>: every message warns; FORWARD_CAPABILITY 0x16 as in LSTS's 5.5.0
    "oceanscan/IMC-5.5.10.xml": {"category": 388, "bitfield-value": 1},
    "oceanscan/IMC-5.4.25.xml": {"category": 221},
}


def spec_file(name: str, tmp: Path) -> Path:
    if name.startswith("oceanscan/"):
        return OCEANSCAN / name.removeprefix("oceanscan/")
    path = tmp / name.removesuffix(".gz")
    path.write_bytes(gzip.decompress((VERSIONS / name).read_bytes()))
    return path


def test_the_versions_are_all_there() -> None:
    index = json.loads((VERSIONS / "index.json").read_text())
    assert len(index) == 25 == len(list(VERSIONS.glob("*.xml.gz")))
    assert {n for n in SAMPLE if not n.startswith("oceanscan/")} <= {e["file"] for e in index}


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
        env=SWEEP_ENV,
    )
    assert r.returncode == 0, r.stdout[-3000:] + r.stderr[-3000:]
    (result,) = json.loads((tmp_path / "sweep.json").read_text()).values()
    assert result["generated"] is True and result["conformance"]["ok"] is True


def sweep(tmp: Path, *args: str) -> tuple[subprocess.CompletedProcess[str], dict[str, Any]]:
    """conformance/sweep over OceanScan's two specs; its JSON results by name."""
    r = subprocess.run(
        [
            sys.executable,
            str(SWEEP),
            "--spec",
            str(OCEANSCAN / "IMC-5.5.10.xml"),
            "--spec",
            str(OCEANSCAN / "IMC-5.4.25.xml"),
            "--work",
            str(tmp),
            "--json",
            str(tmp / "sweep.json"),
            *args,
        ],
        capture_output=True,
        text=True,
        timeout=7200,
        check=False,
        env=SWEEP_ENV,
    )
    results = json.loads((tmp / "sweep.json").read_text()) if (tmp / "sweep.json").exists() else {}
    return r, results


def test_oceanscan_specs_check_and_generate_in_every_backend(tmp_path: Path) -> None:
    """The sweep over OceanScan's 5.5.10 (0xFE55, 388 messages) and 5.4.25 (0xFE54,
    221): no error, the warnings each calls for, every backend generated."""
    r, results = sweep(tmp_path, "--no-build")
    assert r.returncode == 0, r.stdout[-3000:] + r.stderr[-3000:]
    assert set(results) == {"oceanscan-5.5.10", "oceanscan-5.4.25"}
    for name, version, count, warnings in (
        ("oceanscan-5.5.10", "5.5.10", 388, SAMPLE["oceanscan/IMC-5.5.10.xml"]),
        ("oceanscan-5.4.25", "5.4.25", 221, SAMPLE["oceanscan/IMC-5.4.25.xml"]),
    ):
        res = results[name]
        assert (res["version"], res["messages"], res["errors"]) == (version, count, [])
        assert res["warnings"] == warnings and res["generated"] is True
        assert "conformance" not in res
        out = tmp_path / "out" / name
        assert {p.name for p in out.iterdir()} == set(backends.names())
    # the two-level nesting of 5.5.10 and OceanScan's WifiNetwork (2012) of 5.4.25
    messages = tmp_path / "out" / "oceanscan-5.5.10" / "cpp" / "include" / "imc" / "messages"
    assert (messages / "DirSonarData.hpp").is_file() and (messages / "BeamConfig.hpp").is_file()
    rust = (tmp_path / "out" / "oceanscan-5.4.25" / "rust").rglob("*.rs")
    assert any("WifiNetwork" in p.read_text(encoding="utf-8") for p in rust)


def test_oceanscan_specs_build_and_run(tmp_path: Path) -> None:
    """The sweep's sample mode on OceanScan's newest 5.5 (5.5.10) in every backend: the
    conformance run builds the C++ library, the Rust crate and the PyO3 module (the
    builds test_conformance made of it, from the cache), round-trips 2 random messages
    of every message and runs the fork's whole corpus and its stream; on the newest 5.4
    we have (5.4.25), the C++ library and the Rust crate (its PyO3 module and pure
    package in the full `conformance/sweep`, whose results conformance/README.md gives:
    the suite stays inside its time)."""
    n_pos = sum("error" not in v for v in corpus.load_vectors(corpus.CORPUS / "oceanscan-5.5"))
    for name, label, count, chosen in (
        ("oceanscan-5.5.10", "oceanscan-5.5", 388, []),
        ("oceanscan-5.4.25", "IMC-5.4.25", 221, ["cpp", "rust"]),
    ):
        work = tmp_path / name
        only = [a for b in chosen for a in ("--backend", b)]
        r, results = sweep(work, "--sample", name, "--random", "2", *only)
        assert r.returncode == 0, r.stdout[-3000:] + r.stderr[-3000:]
        assert results[name]["generated"] is True and results[name]["conformance"]["ok"] is True
        doc = json.loads((work / f"{name}.json").read_text())
        assert doc["ok"] and doc["misses"] == 0 and not doc["errors"], doc["errors"]
        rows = doc["matrix"][label]
        ran = chosen or runner.discover_backends()
        assert set(ran) <= set(rows)  # and imcpy's serializer, a peer, where it applies
        for b in ran:
            assert rows[b]["random"]["passed"] == rows[b]["random"]["total"] == 2 * count
            if name == "oceanscan-5.5.10":
                assert rows[b]["re-encode"]["passed"] == rows[b]["re-encode"]["total"] == n_pos
            else:
                assert "re-encode" not in rows[b]  # no corpus for 5.4.25
