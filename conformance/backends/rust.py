"""conformance/testee plug-in for rust: the generated `imc` crate.

prepare() generates the crate for the spec into build_dir/imc, copies the
testee crate (conformance/testees/rust) beside it with its `imc` dependency
pointed there, and builds it with cargo. Every spec shares one
CARGO_TARGET_DIR (cache/rust/cargo-target), so the dependencies build once;
each spec's testee package gets its own name, so specs never overwrite each
other's binary. Cargo's output goes to stderr only.
"""

from __future__ import annotations

import filecmp
import os
import re
import shutil
import subprocess
import sys
from collections.abc import Callable
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
TESTEE = ROOT / "conformance" / "testees" / "rust"
#: the dependency line of the testee's Cargo.toml that prepare() repoints
IMC_DEP = 'imc = { path = "../../../generated/rust", features = ["serde", "view"] }'
#: cargo profile of the testee: debug builds the 349-message crate in a fraction
#: of the release time, and the testee's speed does not matter
PROFILE = os.environ.get("IMCGEN_RUST_PROFILE", "dev")


def target_dir(build_dir: Path) -> Path:
    return Path(os.environ.get("IMCGEN_CARGO_TARGET", build_dir.parent / "cargo-target"))


def cargo_env(build_dir: Path) -> dict[str, str]:
    """The environment of the testee's cargo build, and of a program built beside it in
    its target that shares its dependencies' builds (tests/test_views_walk_rust.py's
    checker): the shared target folder; in the dev profile, no debug information and no
    incremental cache (a build is made once, for checks of behaviour, which a build
    without them shows the same: a panic still names its file and line). IMC 5.4.30's
    crate and testee then build in about 0.7x the CPU time."""
    return dict(
        os.environ,
        CARGO_TARGET_DIR=str(target_dir(build_dir)),
        CARGO_PROFILE_DEV_DEBUG="0",
        CARGO_PROFILE_DEV_INCREMENTAL="false",
    )


def prepare(spec_path: Path, build_dir: Path, log: Callable[[str], None]) -> list[str]:
    if shutil.which("cargo") is None:
        raise RuntimeError("cargo is not installed")
    sys.path.insert(0, str(ROOT / "generator"))
    from imcgen.codegen.generate import generate

    # Always regenerate (write_tree rewrites only files whose bytes change, so
    # cargo rebuilds only when the crate or the runtime really changed).
    generate(spec_path, build_dir / "imc", ["rust"])
    crate = build_dir / "imc" / "rust"

    testee = build_dir / "testee"
    name = f"imc-testee-{build_dir.name[:12]}"
    stage(crate, testee, name)

    target = target_dir(build_dir)
    log(f"cargo build ({PROFILE}) of the testee for {spec_path.name} in {testee}")
    env = cargo_env(build_dir)
    cmd = [
        "cargo",
        "build",
        "--quiet",
        "--bin",
        name,
        "--profile",
        PROFILE,
        "--manifest-path",
        str(testee / "Cargo.toml"),
    ]
    done = subprocess.run(
        cmd, env=env, stdout=sys.stderr, stderr=sys.stderr, stdin=subprocess.DEVNULL, check=False
    )
    if done.returncode != 0:
        raise RuntimeError(f"cargo build failed (exit {done.returncode})")
    folder = "debug" if PROFILE == "dev" else PROFILE
    built = target / folder / name
    exe = build_dir / "imc-testee"
    if not (exe.is_file() and filecmp.cmp(built, exe, shallow=False)):
        # a fresh inode each time: a testee still running the old one is not disturbed
        tmp = build_dir / f"imc-testee.{os.getpid()}.tmp"
        shutil.copy2(built, tmp)
        os.replace(tmp, exe)
    return [str(exe)]


def stage(crate: Path, dest: Path, name: str) -> None:
    """Copy the testee crate to dest with its `imc` dependency pointed at
    crate and its package and testee binary named `name`."""
    (dest / "src").mkdir(parents=True, exist_ok=True)
    manifest = (TESTEE / "Cargo.toml").read_text()
    if IMC_DEP not in manifest:
        raise RuntimeError(f"{TESTEE / 'Cargo.toml'} lacks the line {IMC_DEP!r}")
    manifest = manifest.replace(
        IMC_DEP, f'imc = {{ path = "{crate}", features = ["serde", "view"] }}'
    )
    manifest = manifest.replace('name = "imc-testee"\nversion', f'name = "{name}"\nversion')
    manifest = manifest.replace('[[bin]]\nname = "imc-testee"', f'[[bin]]\nname = "{name}"')
    _write(dest / "Cargo.toml", manifest)
    _write(dest / "Cargo.lock", (TESTEE / "Cargo.lock").read_text())
    for src in sorted((TESTEE / "src").glob("*.rs")):
        _write(dest / "src" / src.name, src.read_text())
    _write(dest / "src" / "describe_table.rs", describe_table(crate))


def describe_table(crate: Path) -> str:
    """src/describe_table.rs of the testee: the public constants of every type the
    generated crate implements MessageType for, read from the type itself."""
    names = []
    for src in sorted((crate / "src" / "messages").glob("*.rs")):
        names += re.findall(r"^impl MessageType for (\w+) \{", src.read_text(), re.MULTILINE)
    rows = "".join(f"        row!({n}),\n" for n in names)
    return (
        "// Written by conformance/backends/rust.py from the generated crate: every\n"
        "// message type's constants, for the testee's describe request.\n"
        "use imc::MessageType;\n\n"
        "/// One message type's public constants.\n"
        "pub struct Row {\n"
        "    pub id: u16,\n"
        "    pub abbrev: &'static str,\n"
        "    pub fixed_size: Option<usize>,\n"
        "    pub min_size: usize,\n"
        "    pub flags: &'static [&'static str],\n"
        "    pub deprecated: bool,\n"
        "}\n\n"
        "macro_rules! row {\n"
        "    ($t:ident) => {\n"
        "        Row {\n"
        "            id: imc::$t::ID,\n"
        "            abbrev: imc::$t::ABBREV,\n"
        "            fixed_size: imc::$t::FIXED_SIZE,\n"
        "            min_size: imc::$t::MIN_SIZE,\n"
        "            flags: imc::$t::FLAGS,\n"
        "            deprecated: imc::$t::DEPRECATED,\n"
        "        }\n"
        "    };\n"
        "}\n\n"
        "/// The constants of every message type.\n"
        "pub fn describe_rows() -> Vec<Row> {\n"
        f"    vec![\n{rows}    ]\n}}\n"
    )


def _write(path: Path, text: str) -> None:
    if path.is_file() and path.read_text() == text:
        return
    tmp = path.with_name(path.name + ".tmp")
    tmp.write_text(text)
    os.replace(tmp, path)
