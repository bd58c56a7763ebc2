"""The checker's two levels: a spec DUNE builds from, with what is suspicious but
generable (spec/tests/warnings.xml: enumeration, bitfield and special values that do
not fit their field, a bitfield value that is neither a bit nor a combination, a
numeric value wrapped in invisible format characters, IMC's old <groups>), checks
with warnings only, generates, and every backend leaves the values that do not fit
out of its constants; `--strict` makes the warnings errors; many warnings of one
rule are summarised."""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import pytest
from conftest import ROOT
from imcgen.codegen import backends
from imcgen.spec import load, parse
from imcgen.spec.check import check_spec
from imcgen.spec.diagnostics import Diagnostic, summarise
from imcgen.spec.loader import load_checked

WARNINGS = ROOT / "spec" / "tests" / "warnings.xml"
OCEANSCAN = ROOT / "spec" / "tests" / "oceanscan" / "IMC-5.5.10.xml"
#: the values of warnings.xml that do not fit their field: in no generated file
UNFIT = ("UNSUPPORTED", "NINTH", "UNKNOWN", "MAYBE")
UNFIT_NAMES = ("Unsupported", "Ninth bit", "Maybe")


def imcgen(*args: str | Path, cache: Path | None = None) -> subprocess.CompletedProcess[str]:
    env = dict(os.environ)
    if cache is not None:
        env["IMCGEN_CACHE_DIR"] = str(cache)
    return subprocess.run(
        [sys.executable, "-m", "imcgen", *map(str, args)],
        cwd=ROOT,
        capture_output=True,
        text=True,
        timeout=300,
        check=False,
        env=env,
    )


def test_warnings_only_and_what_was_done() -> None:
    r = imcgen("check", "--all-warnings", WARNINGS)
    assert r.returncode == 0, r.stderr
    lines = r.stderr.splitlines()
    assert all(": warning: " in line for line in lines), lines
    text = r.stderr
    assert (
        "UNSUPPORTED (666) does not fit uint8_t (0..255); left out of the generated constants"
        in text
    )
    assert "Boolean has value MAYBE (300) that does not fit uint8_t (0..255); left out" in text
    assert (
        "HIGH (0x00010000) that does not fit uint8_t (0..255); the field is generated as a plain integer"
        in text
    )
    assert (
        "FORWARD_CAPABILITY (0x16) is not a single bit" in text and "generated as written" in text
    )
    assert "(U+202A, U+202C); stripped, read as '2.094395'" in text
    assert "<groups>" not in text
    assert r.stdout.startswith(f"{WARNINGS}: ok: ") and r.stdout.rstrip().endswith(", 7 warning(s)")
    spec = load(WARNINGS)
    status = spec.message("AcousticStatus").field("status").values
    assert status is not None
    assert [v.abbrev for v in status.values] == ["QUEUED", "DELIVERED"]
    assert [v.abbrev for v in status.unfit] == ["UNSUPPORTED"]
    assert spec.message("UamJanusPacket").field("angAperture").default == 2.094395


def test_strict_makes_warnings_errors(tmp_path: Path) -> None:
    r = imcgen("check", "--strict", WARNINGS)
    assert r.returncode == 1
    assert r.stderr.splitlines()[-1] == f"{WARNINGS}: 7 error(s)"
    assert ": error: field AcousticStatus.status: value UNSUPPORTED (666)" in r.stderr
    assert "(a warning; --strict)" in r.stderr and ": warning: " not in r.stderr
    out = tmp_path / "out"
    g = imcgen(
        "generate",
        "--strict",
        "--spec",
        WARNINGS,
        "--out",
        out,
        "--backend",
        "python",
        cache=tmp_path / "c",
    )
    assert g.returncode == 1 and ": error: " in g.stderr
    assert not out.exists()
    with pytest.raises(Exception, match="a warning; --strict"):
        load_checked(WARNINGS, strict=True)


def test_generate_prints_the_warnings_and_goes_on(tmp_path: Path) -> None:
    """Twice: the second load comes from the cache of loaded specs, which keeps them."""
    runs: list[list[str]] = []
    for _ in range(2):
        out = tmp_path / f"out{len(runs)}"
        r = imcgen(
            "generate",
            "--spec",
            WARNINGS,
            "--out",
            out,
            "--backend",
            "python",
            cache=tmp_path / "c",
        )
        assert r.returncode == 0, r.stderr
        assert (out / "python" / "imc" / "_pure" / "messages.py").is_file()
        runs.append([line for line in r.stderr.splitlines() if ": warning: " in line])
    assert len(list((tmp_path / "c").rglob("*.pickle"))) == 1
    # three value-range of five, the bitfield value, the format characters, the summary
    assert runs[0] == runs[1] and len(runs[0]) == 6
    assert (
        runs[0][5]
        == f"{WARNINGS}: warning: ... and 2 more of this kind (value-range, like line 64)"
    )


def test_every_backend_leaves_unfit_values_out(tmp_path: Path) -> None:
    r = imcgen("generate", "--spec", WARNINGS, "--out", tmp_path, "-j", "1", cache=tmp_path / "c")
    assert r.returncode == 0, r.stderr
    texts = {
        p: p.read_text(encoding="utf-8", errors="replace")
        for p in tmp_path.rglob("*")
        if p.is_file()
        and p.suffix in (".py", ".pyi", ".hpp", ".cpp", ".rs", ".md", ".html", ".lua", ".json")
    }
    for backend in backends.names():
        mine = {p: t for p, t in texts.items() if p.relative_to(tmp_path).parts[0] == backend}
        assert mine, backend
        # the Wireshark dissector names values by their name, the others by their abbrev
        words = UNFIT_NAMES if backend == "wireshark" else UNFIT
        for word in words:
            assert not [p for p, t in mine.items() if word in t], (backend, word)
        if backend in ("cpp", "rust", "python", "docs", "jsonschema"):
            assert any("FORWARD_CAPABILITY" in t for t in mine.values()), backend
        if backend in ("cpp", "rust", "python"):  # the default, stripped of U+202A/U+202C
            assert any("2.094395" in t for t in mine.values()), backend
    # the pure Python package: a value the constants leave out still decodes as its integer
    code = (
        "import imc\n"
        "S = imc.AcousticStatus\n"
        "assert [m.name for m in S.Status] == ['QUEUED', 'DELIVERED']\n"
        "assert imc.UamJanusPacket.BaselineFlags.FORWARD_CAPABILITY == 0x16\n"
        "m = S(status=154, flag=2, narrow=0xFF)\n"
        "back = imc.decode(imc.encode(m, byte_order='big'))\n"
        "assert back == m and back.status == 154, back\n"
        "assert imc.UamJanusPacket().angaperture == imc.UamJanusPacket(angaperture=2.094395).angaperture\n"
        "print('ok')\n"
    )
    env = dict(os.environ, PYTHONPATH=str(tmp_path / "python"), IMC_BACKEND="pure")
    p = subprocess.run(
        [sys.executable, "-c", code],
        capture_output=True,
        text=True,
        env=env,
        timeout=120,
        check=False,
    )
    assert p.returncode == 0 and p.stdout == "ok\n", p.stderr


def test_many_warnings_of_one_rule_are_summarised() -> None:
    """OceanScan's 5.5.10 has no <categories>: each of its 388 messages warns; the
    first three are printed, then one line for the rest. Its one other warning
    (UamJanusPacket's FORWARD_CAPABILITY 0x16) is printed in full."""
    spec, diags = parse(OCEANSCAN)
    assert spec is not None
    diags = diags + check_spec(spec)
    category = [d for d in diags if d.rule == "category"]
    (bitfield,) = [d for d in diags if d.rule != "category"]
    assert len(category) == len(spec.messages) == 388 and bitfield.rule == "bitfield-value"
    lines = summarise(diags)
    rest = f"{OCEANSCAN}: warning: ... and 385 more of this kind (category, like line"
    assert lines == [
        *(str(d) for d in category[:3]),
        str(bitfield),
        f"{rest} {category[0].line})",
    ]
    r = imcgen("check", OCEANSCAN)
    assert r.returncode == 0 and r.stderr.splitlines() == lines
    assert len(imcgen("check", "--all-warnings", OCEANSCAN).stderr.splitlines()) == 389
    # one more than shown is shown, not summarised; errors never are
    four = [Diagnostic("x", i, f"w{i}", "warning", "r") for i in range(4)]
    assert summarise(four) == [str(d) for d in four]
    errors = [Diagnostic("x", i, f"e{i}") for i in range(9)]
    assert summarise(errors) == [str(d) for d in errors]


@pytest.mark.slow
def test_warnings_spec_runs_clean_in_every_backend(tmp_path: Path) -> None:
    """The conformance run builds the C++ library, the Rust crate and the PyO3 module
    of warnings.xml and checks every backend's random messages byte for byte."""
    out = tmp_path / "run.json"
    r = subprocess.run(
        [
            sys.executable,
            str(ROOT / "conformance" / "run"),
            "--spec",
            str(WARNINGS),
            "--no-peers",
            "--random",
            "10",
            "--json",
            str(out),
        ],
        capture_output=True,
        text=True,
        timeout=3600,
        check=False,
    )
    assert r.returncode == 0, r.stdout[-3000:] + r.stderr[-3000:]
    rows = json.loads(out.read_text())
    assert "cpp" in json.dumps(rows) and "rust" in json.dumps(rows)
