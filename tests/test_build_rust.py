"""Rust in a user's build: the README's Cargo recipe on a fresh cargo project (the crate
`imc` of `imcgen --cargo-dir`, whose build.rs generates the codec of $IMC_SPEC into
OUT_DIR): green on the first build, green on the build right after a spec edit that
adds a message the program uses, and nothing of the user's recompiled after an edit
that does not touch the spec. And every feature combination of the generated crate
compiles (no_std, no_std + serde, std, std + serde, the lsf features)."""

from __future__ import annotations

import os
import re
import shutil
import subprocess
import tomllib
from pathlib import Path

import pytest
from conftest import PROJECT_SPEC, ROOT
from imcgen.codegen.generate import generate
from imcgen.resources import cargo_dir

TARGET = ROOT / ".cache" / "build-tests" / "target"
README = ROOT / "README.md"

needs_cargo = pytest.mark.skipif(shutil.which("cargo") is None, reason="cargo is needed")

MAIN = """fn main() {
    let packet = imc::Packet::new(imc::Event::default());
    let bytes = imc::encode(&packet, imc::ByteOrder::Little).expect("encodes");
    println!("{}", bytes.len());
}
"""

NEW_MESSAGE = """  <message id="661" name="Build Probe" abbrev="BuildProbe" category="Autonomy">
    <description>A message added by the test.</description>
    <field name="Value" abbrev="value" type="uint16_t"/>
  </message>
</messages>"""


def run(cmd: list[str], cwd: Path, env: dict[str, str] | None = None) -> str:
    done = subprocess.run(
        cmd, cwd=cwd, env=env, capture_output=True, text=True, check=False, timeout=1200
    )
    assert done.returncode == 0, f"{' '.join(cmd)}:\n{done.stdout[-3000:]}\n{done.stderr[-5000:]}"
    return done.stdout + done.stderr


def readme_block(lang: str, marker: str) -> str:
    """The README's ```lang block that contains marker."""
    blocks = re.findall(rf"```{lang}\n(.*?)```", README.read_text(), re.DOTALL)
    found = [b for b in blocks if marker in b]
    assert len(found) == 1, f"the README has {len(found)} {lang} blocks with {marker!r}"
    return found[0]


def test_the_crate_has_the_generated_crates_features_and_dependencies(tmp_path: Path) -> None:
    generate(PROJECT_SPEC, tmp_path, ["rust"])
    generated = tomllib.loads((tmp_path / "rust" / "Cargo.toml").read_text())
    shipped = tomllib.loads((cargo_dir() / "Cargo.toml").read_text())
    for key in ("features", "dependencies", "lints"):
        assert shipped[key] == generated[key], key
    assert shipped["package"]["name"] == generated["package"]["name"] == "imc"
    assert shipped["package"]["rust-version"] == generated["package"]["rust-version"]
    # the crate-level lint attributes too (the generated lib.rs's, e.g. deny(unsafe_code))
    attrs = re.findall(
        r"^#!\[[a-z]+\([a-z_]+\)\]$", (tmp_path / "rust/src/lib.rs").read_text(), re.MULTILINE
    )
    assert attrs and set(attrs) <= set((cargo_dir() / "src/lib.rs").read_text().splitlines()), attrs


@pytest.mark.slow
@needs_cargo
def test_the_readme_recipe_builds_first_time_and_after_every_spec_edit(tmp_path: Path) -> None:
    env = dict(os.environ, CARGO_TARGET_DIR=str(TARGET / "recipe"), CARGO_TERM_COLOR="never")
    run(["cargo", "new", "--quiet", "app"], tmp_path, env)
    app = tmp_path / "app"
    spec = app / "IMC.xml"
    text = PROJECT_SPEC.read_text()
    spec.write_text(text)
    run(["bash", "-e", "-c", readme_block("sh", "cargo add imc")], app, env)
    (app / ".cargo").mkdir()
    (app / ".cargo" / "config.toml").write_text(readme_block("toml", "IMC_SPEC"))
    (app / "src" / "main.rs").write_text(MAIN)
    out = run(["cargo", "run", "--quiet"], app, env)
    assert out.strip().endswith("26"), out  # 20 + 2 + 2 (two empty plaintexts) + 2

    # a new message, used by the program: green on the very next build
    spec.write_text(text.replace("</messages>", NEW_MESSAGE))
    (app / "src" / "main.rs").write_text(
        MAIN.replace("imc::Event::default()", "imc::BuildProbe { value: 7 }")
    )
    out = run(["cargo", "run", "--quiet"], app, env)
    assert out.strip().endswith("24"), out  # 20 + 2 + 2

    # an edit that is not the spec's: nothing recompiles, the build script does not run
    (app / "notes.txt").write_text("not part of the build\n")
    (app / "README.md").write_text("# app\n")
    out = run(["cargo", "build", "-v"], app, env)
    assert "Compiling" not in out and "Running" not in out, out
    assert re.search(r"Fresh app v", out) and re.search(r"Fresh imc v", out), out


#: the generated crate's feature sets: no_std alone and with serde, std alone, with
#: serde, with each lsf feature that builds alone (lsf-gzip needs a backend: below),
#: the lsf features without default features (they bring std themselves; the native
#: module's set among them), and all of them
FEATURE_SETS = [
    ("--no-default-features",),
    ("--no-default-features", "--features", "serde"),
    (),
    ("--features", "serde"),
    ("--features", "lsf"),
    ("--features", "lsf-bz2"),
    ("--features", "lsf-zlib-rs"),
    ("--features", "lsf-core"),
    ("--features", "lsf-miniz"),
    ("--features", "lsf-bzip2"),
    ("--no-default-features", "--features", "lsf-core"),
    ("--no-default-features", "--features", "lsf-zlib-rs,lsf-bzip2"),
    ("--all-features",),
]


@pytest.fixture(scope="module")
def crate(tmp_path_factory: pytest.TempPathFactory) -> Path:
    out = tmp_path_factory.mktemp("features")
    generate(PROJECT_SPEC, out, ["rust"])
    return out / "rust"


@pytest.mark.slow
@needs_cargo
@pytest.mark.parametrize("flags", FEATURE_SETS, ids=lambda f: " ".join(f) or "default")
def test_every_feature_combination_compiles(crate: Path, flags: tuple[str, ...]) -> None:
    features = tomllib.loads((crate / "Cargo.toml").read_text())["features"]
    named = {
        f for i, flag in enumerate(flags) if flag == "--features" for f in flags[i + 1].split(",")
    }
    assert named <= set(features), f"the crate has no feature {named - set(features)}"
    env = dict(os.environ, CARGO_TARGET_DIR=str(TARGET / "features"), CARGO_TERM_COLOR="never")
    run(["cargo", "check", "--lib", "--quiet", *flags], crate, env)


@pytest.mark.slow
@needs_cargo
def test_lsf_gzip_alone_chooses_no_backend(crate: Path) -> None:
    """`lsf-gzip` asks flate2 for no backend: alone it stops at flate2's own
    message, so a build gets exactly the backend someone chose."""
    env = dict(os.environ, CARGO_TARGET_DIR=str(TARGET / "features"), CARGO_TERM_COLOR="never")
    done = subprocess.run(
        ["cargo", "check", "--lib", "--quiet", "--features", "lsf-gzip"],
        cwd=crate,
        env=env,
        capture_output=True,
        text=True,
        check=False,
        timeout=1200,
    )
    assert done.returncode != 0, done.stderr[-3000:]
    assert "You need to choose a zlib backend" in done.stderr, done.stderr[-3000:]


def _crates(crate: Path, features: str) -> set[str]:
    """The crates a build of `crate` with `features` (and its defaults) compiles,
    dev-dependencies left out, by cargo tree."""
    out = run(
        ["cargo", "tree", "-e", "normal", "--prefix", "none", "--features", features],
        crate,
        dict(os.environ, CARGO_TERM_COLOR="never"),
    )
    return set(re.findall(r"^(\S+) v\d", out, re.MULTILINE))


#: per lsf feature: the compression crates it builds, and those it must not
LSF_CRATES = {
    "lsf": ({"flate2", "miniz_oxide"}, {"zlib-rs", "bzip2"}),
    "lsf-bz2": ({"flate2", "miniz_oxide", "bzip2"}, {"zlib-rs"}),
    "lsf-zlib-rs": ({"flate2", "zlib-rs"}, {"miniz_oxide", "bzip2"}),
    "lsf-miniz": ({"flate2", "miniz_oxide"}, {"zlib-rs", "bzip2"}),
    "lsf-core": (set(), {"flate2", "miniz_oxide", "zlib-rs", "bzip2"}),
    "lsf-bzip2": ({"bzip2"}, {"flate2", "miniz_oxide", "zlib-rs"}),
    "lsf-zlib-rs,lsf-bzip2": ({"flate2", "zlib-rs", "bzip2"}, {"miniz_oxide"}),
}


@needs_cargo
@pytest.mark.parametrize("features", sorted(LSF_CRATES))
def test_each_lsf_feature_builds_only_its_compressions(crate: Path, features: str) -> None:
    """`lsf` (and `lsf-bz2`) keep gzip through miniz_oxide; the backend features
    build their backend alone; `lsf-core` and `lsf-bzip2` no gzip crate at all."""
    wanted, unwanted = LSF_CRATES[features]
    crates = _crates(crate, features)
    assert "imc" in crates, crates
    assert wanted <= crates, sorted(wanted - crates)
    assert not unwanted & crates, sorted(unwanted & crates)


APP_WITH_OWN_BACKEND = """[package]
name = "app"
version = "0.1.0"
edition = "2021"

[dependencies]
imc = {{ path = "{crate}", features = ["lsf-gzip"] }}
# the user's own choice of gzip backend, on the same flate2
flate2 = {{ version = "=1.1.11", default-features = false, features = ["zlib-rs"] }}
"""

APP_MAIN = """fn main() {
    let mut w = imc::lsf::LogWriter::new(Vec::new(), true);
    let packet = imc::Packet::new(imc::Event::default());
    w.write(&packet, imc::ByteOrder::Little).expect("writes");
    let gz = w.finish().expect("finishes");
    let log = imc::lsf::LogReader::from_bytes(gz);
    let n = log.packets(imc::lsf::Filter::new()).expect("reads").count();
    println!("{n}");
}
"""


@pytest.mark.slow
@needs_cargo
def test_lsf_gzip_takes_the_backend_of_the_users_flate2(crate: Path, tmp_path: Path) -> None:
    """`lsf-gzip` and the user's own flate2 dependency with its backend: the program
    writes and reads back a gzipped log, and the build has that backend alone."""
    app = tmp_path / "app"
    (app / "src").mkdir(parents=True)
    (app / "Cargo.toml").write_text(APP_WITH_OWN_BACKEND.format(crate=crate))
    (app / "src" / "main.rs").write_text(APP_MAIN)
    env = dict(os.environ, CARGO_TARGET_DIR=str(TARGET / "features"), CARGO_TERM_COLOR="never")
    out = run(["cargo", "run", "--quiet"], app, env)
    assert out.strip() == "1", out
    tree = run(["cargo", "tree", "-e", "normal", "--prefix", "none"], app, env)
    crates = set(re.findall(r"^(\S+) v\d", tree, re.MULTILINE))
    assert {"imc", "flate2", "zlib-rs"} <= crates and "miniz_oxide" not in crates, sorted(crates)
