"""conformance/testee plug-in for python-native: the compiled ``imc._native``.

prepare() generates, for the spec, the Rust crate, the package folder and the PyO3
crate into build_dir (rust/, python/, pyo3/), builds the extension with cargo
and puts it into the package as ``imc/_native``, checks that ``import imc`` picks
it, and returns the argv of the Python testee (the same program as python-pure's)
over that package.

Two builds: the optimised one (cargo's release profile, as maturin builds it for a
user), which the benches ask for, and the unoptimised one (the profile
``imcgen-check``: release with opt-level 0, so with release's lack of debug
assertions and of overflow checks), which the testee and the tests ask for: they
check behaviour, which it shows the same, and it builds in about 0.4x the CPU time.
An optimised build already made serves those too.

Cargo's target folder is shared by every spec (``$IMCGEN_CACHE/pyo3-target``),
so PyO3 and the other dependencies are compiled once; a lock file serialises
builds, which all produce the same library path. A cdylib's file has no
per-package name in the target folder, so when another spec's build wrote it
last and cargo finds this spec's crate fresh, it would leave the other spec's
library there: the build then touches the crate's sources first, so cargo
links this one again.
"""

from __future__ import annotations

import fcntl
import hashlib
import os
import shutil
import subprocess
import sys
from collections.abc import Callable
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
TESTEE = ROOT / "conformance" / "testees" / "python_testee.py"


def runtime_hash() -> str:
    """A hash of the hand-written runtimes the build copies in (the testee's
    cache key covers the templates and the generator, not these)."""
    h = hashlib.sha256()
    for p in sorted((ROOT / "runtime").rglob("*")):
        if p.is_file():
            h.update(str(p.relative_to(ROOT)).encode() + b"\0" + p.read_bytes() + b"\0")
    return h.hexdigest()[:16]


def cache_dir(spec_path: Path) -> Path:
    """The build folder conformance/testee gives python-native for this spec."""
    sys.path.insert(0, str(ROOT / "conformance" / "lib"))
    from testee import build_dir  # conformance/lib/testee.py

    # the testee's own folder: a key of its own here once differed from the testee's,
    # and every spec was built twice (for the tests and benches, and for conformance/run)
    folder: Path = build_dir("python-native", spec_path)
    return folder


#: the unoptimised build's cargo profile, defined on cargo's command line
CHECK_PROFILE = [
    *("--profile", "imcgen-check"),
    *("--config", 'profile.imcgen-check.inherits="release"'),
    *("--config", "profile.imcgen-check.opt-level=0"),
]


def build(
    spec_path: Path, build_dir: Path, log: Callable[[str], None], optimized: bool = True
) -> Path:
    """Generate and build the package for a spec; returns the folder holding ``imc``.
    optimized=False: the unoptimised build, unless the optimised one is there (for
    behaviour, not speed). $IMCGEN_NATIVE_OPTIMIZED, when set, chooses instead: 0 for
    the unoptimised one (tests/test_benches.py's smoke runs of the benches, whose figures
    are not checked), 1 for the optimised one (a long differential run of the testee).
    One build at a time per folder: the testee calls this under its own prepare lock,
    the tests and benches that share the folder (cache_dir()) without it."""
    optimized = os.environ.get("IMCGEN_NATIVE_OPTIMIZED", "1" if optimized else "0") != "0"
    build_dir.mkdir(parents=True, exist_ok=True)
    with open(build_dir / "python-native.lock", "w") as lock:
        fcntl.flock(lock, fcntl.LOCK_EX)
        return _build(spec_path, build_dir, log, optimized)


def _build(spec_path: Path, build_dir: Path, log: Callable[[str], None], optimized: bool) -> Path:
    package = build_dir / "python"
    done = build_dir / "python-native.done"
    stamp = runtime_hash()
    profile = "release" if optimized else "imcgen-check"
    made = done.read_text().split() if done.is_file() else []
    if made and made[0] == stamp and (made[1:] == ["release"] or made[1:] == [profile]):
        log(f"using the cached build {package}")
        return package
    sys.path.insert(0, str(ROOT / "generator"))
    from imcgen.codegen.generate import generate

    # python/ is the whole package folder (both implementations' Python side, the
    # stub of the compiled one); pyo3/ and rust/ are the crates it is built from
    log(f"generating rust, python and pyo3 for {spec_path} into {build_dir}")
    generate(spec_path, build_dir, ["rust", "python", "pyo3"])

    target = Path(os.environ.get("IMCGEN_CACHE", ROOT / ".cache" / "testee")) / "pyo3-target"
    target.mkdir(parents=True, exist_ok=True)
    env = dict(os.environ, CARGO_TARGET_DIR=str(target), PYO3_BUILD_EXTENSION_MODULE="1")
    env.setdefault("PYO3_PYTHON", sys.executable)
    manifest = build_dir / "pyo3" / "Cargo.toml"
    owner = target / profile / "lib_native.owner"
    with open(target / "imcgen.lock", "w") as lock:
        fcntl.flock(lock, fcntl.LOCK_EX)
        if not owner.is_file() or owner.read_text() != str(manifest):
            # the library there is another spec's (or nobody knows whose)
            for src in (build_dir / "pyo3").rglob("*.rs"):
                src.touch()
        owner.unlink(missing_ok=True)
        log(f"cargo build --profile {profile} (the first build compiles PyO3 too)")
        proc = subprocess.run(
            [
                "cargo",
                "build",
                *(["--release"] if optimized else CHECK_PROFILE),
                "--quiet",
                "--manifest-path",
                str(manifest),
            ],
            stdout=sys.stderr,
            stderr=sys.stderr,
            env=env,
            check=False,
        )
        if proc.returncode != 0:
            raise RuntimeError(f"cargo build failed ({proc.returncode})")
        owner.write_text(str(manifest))
        # a new file, not the old one rewritten: a process that loaded the old
        # library keeps its mapping (rewriting a mapped library crashes it)
        tmp = package / "imc" / f"_native.so.{os.getpid()}.tmp"
        shutil.copy(target / profile / "lib_native.so", tmp)
        os.replace(tmp, package / "imc" / "_native.so")
    check = subprocess.run(
        [sys.executable, "-c", "import imc, sys; sys.exit(imc.IMPLEMENTATION != 'native')"],
        cwd=package,
        env=dict(os.environ, IMC_PURE="0"),
        stdout=sys.stderr,
        stderr=sys.stderr,
        check=False,
    )
    if check.returncode != 0:
        raise RuntimeError(f"import imc from {package} does not give the compiled module")
    done.write_text(f"{stamp} {profile}\n")
    return package


def prepare(spec_path: Path, build_dir: Path, log: Callable[[str], None]) -> list[str]:
    package = build(spec_path, build_dir, log, optimized=False)
    return [sys.executable, str(TESTEE), "--path", str(package), "--backend", "python-native"]
