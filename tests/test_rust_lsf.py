"""LSF logs in the Rust crate (feature `lsf`, runtime/rust/lsf.rs): the crate's
generated test tests/lsf.rs runs with cargo, on logs it makes itself (both byte
orders, garbage, unknown ids, gzip of many members counted, a gzip cut short,
bytes after the last member, a corrupt one, bzip2) and on the genuine DUNE logs in
../shared/logs, whose per-message counts, timestamps and gzip members it checks
against their independent counts.json. It runs with `lsf,lsf-bz2` (gzip through
miniz_oxide), with the native module's `lsf-zlib-rs,lsf-bzip2` (zlib-rs alone) and
with `lsf-core` alone (plain LSF, gzip refused with an error naming the features).
The crate is clippy-clean with each of those sets on, and builds without them.
"""

from __future__ import annotations

import json
import re
import shutil
from pathlib import Path

import pytest
from conftest import EDGE_SPEC, PROJECT_SPEC, ROOT
from imcgen.codegen.generate import generate
from test_rust import CACHE, cargo

LOGS = ROOT.parent / "shared" / "logs"
FOLDERS = sorted(p.parent for p in LOGS.rglob("Data.lsf.gz"))

pytestmark = pytest.mark.skipif(shutil.which("cargo") is None, reason="cargo is not installed")


@pytest.fixture(scope="module", params=[PROJECT_SPEC, EDGE_SPEC], ids=["imc", "edge"])
def crate(request: pytest.FixtureRequest) -> Path:
    spec: Path = request.param
    out = CACHE / spec.stem
    generate(spec, out, ["rust"])
    return out / "rust"


def _expectations(path: Path) -> None:
    """counts.json of each genuine log as lines the Rust test reads."""
    lines = []
    for folder in FOLDERS:
        c = json.loads((folder / "counts.json").read_text())
        by_id = {c["ids"][name]: n for name, n in c["counts"].items()}
        assert sum(by_id.values()) == c["packets"]
        words = [str(folder), str(c["packets"])]
        words += [repr(float(c[k])) for k in ("ts_first", "ts_last", "ts_min", "ts_max")]
        words.append(str(c["gzip_members"]))
        words += [f"{i}:{n}" for i, n in sorted(by_id.items())]
        lines.append(" ".join(words))
    path.write_text("\n".join(lines) + "\n")


#: the tests of the generated tests/lsf.rs that the docstring describes, by name;
#: a test added there runs too, and is counted
EXPECTED_TESTS = {
    "mixed_log_reads_as_the_framer_reads_it",
    "messages_decode_and_unknown_ids_come_out_raw",
    "filters_look_at_the_header_only",
    "gzip_of_many_members_and_a_cut_one",
    "gzip_members_are_counted",
    "garbage_zeros_and_one_big_packet",
    "writer_files_plain_and_gzipped",
    "bzip2_logs",
    "genuine_logs",
    "gzip_without_a_gzip_feature_is_refused",
}

#: the tests that need gzip, bzip2, or no gzip feature at all
NEEDS_GZIP = {"gzip_of_many_members_and_a_cut_one", "gzip_members_are_counted", "genuine_logs"}
NEEDS_BZIP2 = {"bzip2_logs"}
NEEDS_NO_GZIP = {"gzip_without_a_gzip_feature_is_refused"}

#: the feature sets the test runs with: whether each has gzip and bzip2
LSF_FEATURE_SETS = {
    "lsf,lsf-bz2": (True, True),
    "lsf-zlib-rs,lsf-bzip2": (True, True),
    "lsf-core": (False, False),
}


def _test_run(out: str) -> tuple[set[str], int, int]:
    """What cargo test's output says: the names of the tests that ran, and the
    summary's passed count and total (passed, failed, ignored and filtered out).
    Fails unless there is exactly one summary and it is ``ok`` with no failure."""
    ran = set(re.findall(r"^test (\w+) \.\.\. ", out, re.MULTILINE))
    summaries = re.findall(
        r"^test result: (\w+)\. (\d+) passed; (\d+) failed; (\d+) ignored; "
        r"\d+ measured; (\d+) filtered out",
        out,
        re.MULTILINE,
    )
    assert len(summaries) == 1, out[-3000:]
    status, passed, failed, ignored, filtered = summaries[0]
    assert status == "ok" and failed == "0", out[-3000:]
    total = int(passed) + int(failed) + int(ignored) + int(filtered)
    return ran, int(passed), total


@pytest.mark.parametrize("features", sorted(LSF_FEATURE_SETS))
def test_lsf_tests_pass_with_genuine_logs(
    crate: Path, features: str, tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    assert len(FOLDERS) == 2, FOLDERS
    expect = tmp_path / "expect.txt"
    _expectations(expect)
    monkeypatch.setenv("IMC_LSF_EXPECT", str(expect))
    done = cargo(crate, "test", "--features", features, "--test", "lsf", "--", "--nocapture")
    out = done.stdout
    ran, passed, total = _test_run(out)
    # every test of tests/lsf.rs that the features compile ran and passed, none
    # ignored or filtered out
    written = set(re.findall(r"#\[test\]\s*fn (\w+)", (crate / "tests" / "lsf.rs").read_text()))
    assert EXPECTED_TESTS <= written, sorted(EXPECTED_TESTS - written)
    gzip, bzip2 = LSF_FEATURE_SETS[features]
    wanted = written - (NEEDS_NO_GZIP if gzip else NEEDS_GZIP)
    wanted -= set() if bzip2 else NEEDS_BZIP2
    assert ran == wanted, (sorted(ran ^ wanted), out[-3000:])
    assert passed == total == len(wanted), out[-3000:]
    if not gzip:
        return
    for folder in FOLDERS:
        c = json.loads((folder / "counts.json").read_text())
        checked = f"{folder} {c['packets']} packets, {c['gzip_members']} gzip members"
        assert f"genuine log checked: {checked}" in out, out[-3000:]


@pytest.mark.parametrize("features", sorted(f"{s},serde" for s in LSF_FEATURE_SETS))
def test_lsf_is_clippy_clean(crate: Path, features: str) -> None:
    cargo(
        crate, "clippy", "--quiet", "--all-targets", "--features", features, "--", "-D", "warnings"
    )
