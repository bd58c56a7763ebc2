"""`imcgen generate`: deterministic, banner on every file, only changed files written,
and the committed generated/ is what the generator makes of spec/IMC.xml now."""

from __future__ import annotations

import filecmp
import importlib.util
import os
import subprocess
import sys
from pathlib import Path

import pytest
from conftest import IMC_5_4_31, PROJECT_SPEC, ROOT
from imcgen import backends
from imcgen.cli import COMMANDS
from imcgen.generate import generate
from imcgen.render import GENERATED_MARK


def tree(root: Path) -> dict[str, bytes]:
    return {
        str(p.relative_to(root)): p.read_bytes() for p in sorted(root.rglob("*")) if p.is_file()
    }


def imcgen(*args: str, cwd: Path = ROOT) -> subprocess.CompletedProcess[str]:
    return subprocess.run(
        [sys.executable, "-m", "imcgen", *args],
        cwd=cwd,
        capture_output=True,
        text=True,
        timeout=600,
        check=False,
    )


def test_backends_are_discovered() -> None:
    assert backends.available(), "no backend found"
    for name, mod in backends.available().items():
        assert mod.NAME == name
        assert isinstance(mod.DESCRIPTION, str) and mod.DESCRIPTION


def test_generate_is_deterministic_and_bannered(tmp_path: Path) -> None:
    a, b = tmp_path / "a", tmp_path / "b"
    generate(PROJECT_SPEC, a)
    generate(PROJECT_SPEC, b)
    ta, tb = tree(a), tree(b)
    assert ta, "generate produced no files"
    assert ta == tb
    spec_md5 = __import__("hashlib").md5(PROJECT_SPEC.read_bytes()).hexdigest()
    for rel, data in ta.items():
        if rel.endswith((".png", ".lock")):
            continue
        head = data[:2048]
        assert GENERATED_MARK.encode() in head, f"{rel} has no banner"
        assert spec_md5.encode() in head, f"{rel} banner does not name the spec MD5"


def test_generate_writes_only_changed_files(tmp_path: Path) -> None:
    out = tmp_path / "out"
    first = generate(PROJECT_SPEC, out)
    assert first
    stamps = {p: p.stat().st_mtime_ns for p in out.rglob("*") if p.is_file()}
    assert generate(PROJECT_SPEC, out) == []
    assert stamps == {p: p.stat().st_mtime_ns for p in out.rglob("*") if p.is_file()}
    # a stale generated file is removed, a user's own file is left alone
    stale = out / next(iter(backends.available())) / "stale.txt"
    stale.write_text(f"# {GENERATED_MARK} earlier\n")
    mine = out / "mine.txt"
    mine.write_text("not generated\n")
    changed = generate(PROJECT_SPEC, out)
    assert not stale.exists() and mine.exists()
    assert any(c.endswith("stale.txt") for c in changed)


def test_committed_generated_is_fresh(tmp_path: Path) -> None:
    fresh = tmp_path / "fresh"
    generate(PROJECT_SPEC, fresh)
    cmp = filecmp.dircmp(ROOT / "generated", fresh)

    def differences(d: filecmp.dircmp[str], prefix: str = "") -> list[str]:
        out = [prefix + n for n in d.left_only + d.right_only + d.diff_files + d.funny_files]
        for name, sub in d.subdirs.items():
            out += differences(sub, prefix + name + "/")
        return out

    assert differences(cmp) == [], "generated/ is stale: run `imcgen generate` and commit"


def test_generate_large_spec(tmp_path: Path) -> None:
    out = tmp_path / "lsts"
    generate(IMC_5_4_31, out)
    assert any(out.rglob("*"))


def test_cli_help_for_every_command() -> None:
    r = imcgen("--help")
    assert r.returncode == 0
    for name, (modname, _) in COMMANDS.items():
        built = importlib.util.find_spec(modname) is not None
        # a command is offered exactly when it is built, and its --help works
        assert (f"    {name}" in r.stdout) == built, name
        if built:
            sub = imcgen(name, "--help")
            assert sub.returncode == 0, sub.stderr
            assert f"usage: imcgen {name}" in sub.stdout


def test_unknown_backend_is_a_usage_error(tmp_path: Path) -> None:
    r = imcgen("generate", "--out", str(tmp_path), "--backend", "cobol")
    assert r.returncode == 1
    assert "unknown backend 'cobol'" in r.stderr


def test_broken_spec_generates_nothing(tmp_path: Path) -> None:
    bad = tmp_path / "bad.xml"
    bad.write_text("<messages><message id='1' abbrev='A'>\n")
    r = imcgen("generate", "--spec", str(bad), "--out", str(tmp_path / "out"))
    assert r.returncode == 1
    assert f"{bad}:" in r.stderr and "error:" in r.stderr
    assert not (tmp_path / "out").exists() or not any((tmp_path / "out").rglob("*"))


def test_default_generate_runs_from_repo_root(tmp_path: Path) -> None:
    # `imcgen generate` with no arguments reads spec/IMC.xml and writes generated/;
    # run it on a copy so the checkout is untouched.
    work = tmp_path / "repo"
    (work / "spec").mkdir(parents=True)
    (work / "spec" / "IMC.xml").write_bytes(PROJECT_SPEC.read_bytes())
    env = dict(os.environ)
    r = subprocess.run(
        [sys.executable, "-m", "imcgen", "generate"],
        cwd=work,
        capture_output=True,
        text=True,
        env=env,
        timeout=600,
        check=False,
    )
    assert r.returncode == 0, r.stderr
    assert (work / "generated").is_dir() and any((work / "generated").rglob("*"))


@pytest.mark.parametrize("flag", ["--version"])
def test_version(flag: str) -> None:
    r = imcgen(flag)
    assert r.returncode == 0 and r.stdout.startswith("imcgen ")
