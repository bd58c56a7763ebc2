"""Every benchmark command runs from this checkout, on small settings, and prints its
figures: the commands the README's figures come from keep working on a fresh clone.
The figures themselves are not checked here (a benchmark is a measurement, not a
test: a machine's speed is no test result)."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import pytest
from conftest import ROOT

BENCHES = ROOT / "benches"

#: (the command, the words its output must hold)
RUNS = {
    "generate": (
        [str(BENCHES / "generate"), "--runs", "1"],
        ["render rust", "all, empty folder", "x target", "reference work"],
    ),
    "usd": (
        [str(BENCHES / "usd" / "run"), "--samples", "4000", "--vehicles", "2"],
        ["usdz      parallel", "usdc      serial", "samples/s", "reference work"],
    ),
    "log": (
        [str(BENCHES / "log" / "run"), "--rows", "2000", "--repeat", "1"],
        ["(generated, pure)", "(compiled, native)", "rows/s", "imcpy", "zlib"],
    ),
    "mcap": (
        [str(BENCHES / "mcap" / "run"), "--messages", "5000"],
        ["mcap export", "messages/s", "reference work"],
    ),
    "python": (
        [sys.executable, str(BENCHES / "python" / "bench.py"), "--time", "0.05"],
        ["python-native", "python-pure", "imcpy"],
    ),
    # the pure package only: the native one's cold build is minutes (the bench's point)
    "python build": (
        [str(BENCHES / "python" / "build"), "--spec", str(ROOT / "spec" / "IMC.xml"), "--pure"],
        ["IMC.xml, pure: cold build", "s wall", "reference work"],
    ),
    "rust": (
        [str(BENCHES / "rust" / "run"), "--seconds", "0.05", "--no-build-time"],
        # every row of issue 32 beside its goal (against both floors), the views, the CRC at
        # four sizes, the machine
        ["EstimatedState", "TrexPlan", "floor", "big-endian decode_into", "goal 1.50x floor"]
        + ["1048576 B", "table method", "reference work", "view: parse + walk", "goals' floor"]
        + ["lengths alone", "the lengths' chain", "view: walk in one pass"],
    ),
    "cpp": (
        # built at -O1: the rows are checked, not the figures (0.74x the CPU of -O2 here; at
        # -O0 the build saves more but the bench's own rounds take 5x longer)
        [str(BENCHES / "cpp" / "run"), "--seconds", "0.05", "--no-build-time", "--opt=-O1"],
        ["EstimatedState", "TrexPlan", "floor", "other byte order: encode", "goal 1.50x floor"]
        + ["1048576 B", "table method", "reference work", "view: parse + walk", "goals' floor"]
        + ["lengths alone", "the lengths' chain", "view: walk in one pass"]
        + ["lengths, each load bounds-checked"],
    ),
}


#: the environment of a run besides PYTHONPATH: the Rust bench, and the compiled Python
#: module the log and Python benches load, built without the optimiser (the bench's release
#: profile at opt-level 0; the python-native plug-in's unoptimised build, the one the
#: conformance testee and the tests use, so that each spec's module is built once): these
#: runs check that the command builds, runs and prints its rows, which an unoptimised build
#: shows the same; its figures are not checked
UNOPTIMIZED_NATIVE = {"IMCGEN_NATIVE_OPTIMIZED": "0"}
ENV = {
    "rust": {"CARGO_PROFILE_RELEASE_OPT_LEVEL": "0"},
    "log": UNOPTIMIZED_NATIVE,
    "python": UNOPTIMIZED_NATIVE,
}


@pytest.mark.parametrize("name", list(RUNS))
def test_bench_runs(name: str) -> None:
    argv, words = RUNS[name]
    env = dict(os.environ, PYTHONPATH=str(ROOT / "generator"), **ENV.get(name, {}))
    done = subprocess.run(
        argv,
        cwd=ROOT,
        env=env,
        capture_output=True,
        text=True,
        timeout=1800,
        check=False,
    )
    out = done.stdout + done.stderr
    assert done.returncode == 0, out[-4000:]
    missing = [w for w in words if w not in out]
    assert not missing, f"{name}: {missing} not in its output:\n{out[-4000:]}"


def test_benches_are_listed() -> None:
    """Every benchmark command under benches/ is run above."""
    commands = {
        p.relative_to(BENCHES).as_posix()
        for p in BENCHES.rglob("*")
        if p.is_file() and os.access(p, os.X_OK) and "lib" not in p.parts
    }
    commands |= {p.relative_to(BENCHES).as_posix() for p in BENCHES.glob("*/bench.py")}
    ran = {Path(a) for argv, _ in RUNS.values() for a in argv if a.startswith(str(BENCHES))}
    assert commands == {p.relative_to(BENCHES).as_posix() for p in ran}
