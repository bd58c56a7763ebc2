"""`imcgen check` and `check_spec`: every broken spec in spec/tests/broken/ gives
exactly the diagnostics in its NAME.expected, through the command line and through
the functions; LSTS's specs and the project's check clean; hostile input is a
diagnostic, never a crash."""

from __future__ import annotations

import dataclasses
import os
import random
import re
import subprocess
import sys
from pathlib import Path

import pytest
from conftest import EDGE_SPEC, IMC_5_4_30, IMC_5_4_31, PROJECT_SPEC, ROOT
from imcgen.codegen.layout import layout
from imcgen.spec import load, parse
from imcgen.spec import loader as spec_module
from imcgen.spec.check import check_spec
from imcgen.spec.diagnostics import Diagnostic, SpecError

BROKEN = ROOT / "spec" / "tests" / "broken"
CASES = sorted(p.stem for p in BROKEN.glob("*.xml"))
IMC_55 = ROOT / "spec" / "tests" / "imc55.xml"
CLEAN = [IMC_5_4_30, IMC_5_4_31, PROJECT_SPEC, EDGE_SPEC, IMC_55]


def imcgen_check(*paths: Path | str) -> subprocess.CompletedProcess[str]:
    return subprocess.run(
        [sys.executable, "-m", "imcgen", "check", *map(str, paths)],
        cwd=ROOT,
        capture_output=True,
        text=True,
        timeout=120,
        check=False,
    )


def expected(name: str, path: Path) -> list[str]:
    text = (BROKEN / f"{name}.expected").read_text(encoding="utf-8")
    return [line.replace("{spec}", str(path), 1) for line in text.splitlines()]


def diagnostics(path: Path | str) -> list[Diagnostic]:
    """What `imcgen check` reports, through the functions."""
    spec, diags = parse(path)
    if spec is not None:
        diags = diags + check_spec(spec)
    return sorted(diags)


def test_every_case_has_an_expectation() -> None:
    assert len(CASES) >= 30
    assert sorted(p.stem for p in BROKEN.glob("*.expected")) == CASES


@pytest.mark.parametrize("name", CASES)
def test_broken_spec_cli(name: str) -> None:
    path = BROKEN / f"{name}.xml"
    want = expected(name, path)
    r = imcgen_check(path)
    assert r.stderr.splitlines() == want
    has_error = any(": error: " in line for line in want)
    if has_error:
        assert r.returncode == 1
        assert r.stdout == ""
        errors = sum(": error: " in line for line in want)
        assert want[-1] == f"{path}: {errors} error(s)"
    else:  # warnings only: the spec is usable
        assert r.returncode == 0
        warnings = len(want)
        assert r.stdout.startswith(f"{path}: ok: ")
        assert r.stdout.rstrip().endswith(f", {warnings} warning(s)")


@pytest.mark.parametrize("name", CASES)
def test_broken_spec_functions(name: str) -> None:
    path = BROKEN / f"{name}.xml"
    # the diagnostics, without the command's "PATH: N error(s)" summary
    want = [
        line for line in expected(name, path) if re.match(rf"{re.escape(str(path))}:\d+: ", line)
    ]
    assert [str(d) for d in diagnostics(path)] == want
    if any(": error: " in line for line in want):
        with pytest.raises(SpecError) as e:
            load(path)
        assert [str(d) for d in e.value.diagnostics] == [w for w in want if ": error: " in w]
    else:
        assert load(path).messages


@pytest.mark.parametrize("path", CLEAN, ids=lambda p: p.name)
def test_clean_specs(path: Path) -> None:
    r = imcgen_check(path)
    assert r.returncode == 0, r.stderr
    assert r.stderr == ""  # not even a warning
    assert r.stdout.startswith(f"{path}: ok: IMC ")
    assert diagnostics(path) == []


@pytest.mark.parametrize(
    ("value", "sync"),
    [("0xFE55", 0xFE55), ("0xFE53", 0xFE53), ("0xF531", 0xF531), ("65109", 0xFE55), ("0x0001", 1)],
)
def test_any_sync_whose_bytes_differ_is_the_spec_s(tmp_path: Path, value: str, sync: int) -> None:
    """The sync number is the spec's: 5.4.31 with only its sync changed checks clean
    and the model carries it."""
    text = IMC_5_4_31.read_text(encoding="utf-8")
    edited = text.replace('value="0xFE54" fixed="true"', f'value="{value}" fixed="true"', 1)
    assert edited != text
    path = tmp_path / "IMC.xml"
    path.write_text(edited, encoding="utf-8")
    r = imcgen_check(path)
    assert r.returncode == 0 and r.stderr == "", r.stderr
    spec = load(path)
    assert spec.sync == sync
    assert spec.sync_swapped == ((sync & 0xFF) << 8) | (sync >> 8) != sync
    assert load(IMC_5_4_31).sync == 0xFE54 and load(IMC_55).sync == 0xFE55


@pytest.mark.parametrize(
    ("attrs", "message"),
    [
        (
            'value="0x5454" fixed="true"',
            "header field sync 0x5454 reads the same in both byte orders",
        ),
        (
            'value="0xFFFF" fixed="true"',
            "header field sync 0xFFFF reads the same in both byte orders",
        ),
        ('value="0xFE54"', 'header field sync must be fixed="true" with a value'),
        ('fixed="true"', 'field header.sync: fixed="true" without a value'),
        ('value="sync" fixed="true"', "field header.sync: value 'sync' is not an integer"),
        ('value="0x10000" fixed="true"', "field header.sync: value 0x10000 is outside uint16_t"),
    ],
)
def test_a_sync_that_cannot_be_is_an_error(tmp_path: Path, attrs: str, message: str) -> None:
    text = IMC_5_4_31.read_text(encoding="utf-8")
    edited = text.replace('value="0xFE54" fixed="true"', attrs, 1)
    path = tmp_path / "IMC.xml"
    path.write_text(edited, encoding="utf-8")
    r = imcgen_check(path)
    assert r.returncode == 1
    line = text[: text.index('value="0xFE54" fixed="true"')].count("\n") + 1
    assert f"{path}:{line}: error: {message}" in r.stderr, r.stderr


def test_lsts_summaries() -> None:
    r = imcgen_check(IMC_5_4_30, IMC_5_4_31)
    assert r.returncode == 0, r.stderr
    assert r.stdout.splitlines() == [
        (
            f"{IMC_5_4_30}: ok: IMC 5.4.30, 338 messages (3 deprecated), 3 groups,"
            " md5 6e8033743562af8755e5e0350f6d63ca,"
            f" wire fingerprint {layout(load(IMC_5_4_30)).wire_fingerprint}"
        ),
        (
            f"{IMC_5_4_31}: ok: IMC 5.4.31, 349 messages (4 deprecated), 4 groups,"
            f" md5 {load(IMC_5_4_31).md5},"
            f" wire fingerprint {layout(load(IMC_5_4_31)).wire_fingerprint}"
        ),
    ]


def test_many_problems_in_one_run() -> None:
    diags = diagnostics(BROKEN / "many_problems.xml")
    errors = [d for d in diags if d.severity == "error"]
    assert len(errors) == 9
    # from different rules, at different places
    assert len({d.line for d in errors}) == 8
    for part in ("footer", "id 657", "unknown type", "already defined", "greater than max",
                 "names no message", "id 65535", "enum-def"):  # fmt: skip
        assert any(part in d.message for d in errors), part


def test_several_specs_in_one_run() -> None:
    bad = BROKEN / "duplicate_id.xml"
    r = imcgen_check(PROJECT_SPEC, bad, IMC_5_4_30)
    assert r.returncode == 1
    assert [line.split(": ok:")[0] for line in r.stdout.splitlines()] == [
        str(PROJECT_SPEC),
        str(IMC_5_4_30),
    ]
    assert r.stderr.splitlines() == expected("duplicate_id", bad)


def test_help_tells_the_truth() -> None:
    r = subprocess.run(
        [sys.executable, "-m", "imcgen", "check", "--help"],
        capture_output=True,
        text=True,
        timeout=60,
        check=False,
    )
    assert r.returncode == 0
    text = " ".join(r.stdout.split())
    for part in ("SPEC [SPEC ...]", "FILE:LINE: error: MESSAGE", "stderr", "stdout",
                 "Exit status 0 when no SPEC has an error", "1 otherwise"):  # fmt: skip
        assert part in text, part


# -- hostile input: a diagnostic, never a crash -----------------------------------------


def one_error(path: Path | str) -> str:
    spec, diags = parse(path)
    assert spec is None
    assert len(diags) == 1 and diags[0].severity == "error"
    return str(diags[0])


def test_missing_file(tmp_path: Path) -> None:
    path = tmp_path / "nope.xml"
    assert one_error(path) == f"{path}:0: error: cannot read spec: No such file or directory"
    r = imcgen_check(path)
    assert r.returncode == 1
    assert (
        r.stderr.splitlines()[0] == f"{path}:0: error: cannot read spec: No such file or directory"
    )


def test_directory(tmp_path: Path) -> None:
    assert one_error(tmp_path) == f"{tmp_path}:0: error: cannot read spec: is a directory"


@pytest.mark.skipif(not hasattr(os, "mkfifo"), reason="no FIFOs on this platform")
def test_fifo_does_not_hang(tmp_path: Path) -> None:
    fifo = tmp_path / "spec.xml"
    os.mkfifo(fifo)
    assert one_error(fifo) == f"{fifo}:0: error: cannot read spec: not a regular file"


def test_device_does_not_fill_memory() -> None:
    if not Path("/dev/zero").exists():
        pytest.skip("no /dev/zero")
    assert one_error("/dev/zero") == "/dev/zero:0: error: cannot read spec: not a regular file"


def test_too_large(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    path = tmp_path / "big.xml"
    path.write_bytes(PROJECT_SPEC.read_bytes())
    monkeypatch.setattr(spec_module, "MAX_SPEC_BYTES", 1000)
    assert one_error(path) == f"{path}:0: error: cannot read spec: larger than 1000 bytes"


def test_dtd_in_utf16_is_refused(tmp_path: Path) -> None:
    """The byte scan for <!DOCTYPE cannot see UTF-16; the parsed document is checked too."""
    path = tmp_path / "utf16.xml"
    text = (BROKEN / "external_entity.xml").read_text(encoding="utf-8")
    path.write_bytes(
        text.replace('<?xml version="1.0"?>', '<?xml version="1.0" encoding="UTF-16"?>').encode(
            "utf-16"
        )
    )
    assert (
        one_error(path)
        == f"{path}:1: error: a DTD or entity declaration is not allowed in an IMC spec"
    )


def test_deep_nesting(tmp_path: Path) -> None:
    path = tmp_path / "deep.xml"
    path.write_text(
        "<messages>" + "<description>" * 100_000 + "</description>" * 100_000 + "</messages>"
    )
    assert "malformed XML" in one_error(path)


def test_deep_inline_chain(tmp_path: Path) -> None:
    """Thousands of messages each inlining the next: sizes computed, no RecursionError."""
    head = (BROKEN / "duplicate_id.xml").read_text(encoding="utf-8").split("  <message ")[0]
    n = 3000
    body = (
        "".join(
            f'  <message id="{i + 1}" name="M{i}" abbrev="M{i}" category="Autonomy">'
            f'<field name="n" abbrev="n" type="message" message-type="M{i + 1}"/></message>\n'
            for i in range(n - 1)
        )
        + f'  <message id="{n}" name="M{n - 1}" abbrev="M{n - 1}" category="Autonomy"/>\n'
    )
    path = tmp_path / "chain.xml"
    path.write_text(head + body + "</messages>\n", encoding="utf-8")
    spec, diags = parse(path)
    assert spec is not None
    assert diags == []
    # each level adds its 2-byte id; the innermost message is empty
    assert spec.by_abbrev["M0"].min_payload_size == 2 * (n - 1)
    assert spec.by_abbrev[f"M{n - 1}"].min_payload_size == 0
    assert check_spec(spec) == []


def test_no_crash_on_mangled_specs(tmp_path: Path) -> None:
    """Truncations and byte flips of the project's spec: diagnostics, never exceptions."""
    data = PROJECT_SPEC.read_bytes()
    rng = random.Random(2)
    path = tmp_path / "mangled.xml"
    cuts = list(range(0, len(data) - 20, max(1, len(data) // 60)))
    for cut in cuts:  # cut before the closing </messages>: never a spec
        path.write_bytes(data[:cut])
        spec, diags = parse(path)
        assert spec is None
        assert len(diags) == 1 and diags[0].message.startswith("malformed XML: ")
        assert diags[0].line >= 1
    for _ in range(200):
        b = bytearray(data)
        for _ in range(rng.randint(1, 8)):
            b[rng.randrange(len(b))] = rng.randrange(256)
        path.write_bytes(bytes(b))
        spec, diags = parse(path)
        if spec is not None:
            diags = diags + check_spec(spec)
        for d in diags:
            assert d.line >= 0 and d.message


def test_attribute_mangling_never_crashes(tmp_path: Path) -> None:
    """Each attribute of the project's spec replaced by a hostile value in turn."""
    from lxml import etree

    tree = etree.parse(str(PROJECT_SPEC))
    hostile = ["", " ", "-1", "0x", "1e999", "nan", "65535", "é", "999999999999999999999999"]
    rng = random.Random(3)
    elements = [el for el in tree.iter() if isinstance(el.tag, str) and el.attrib]
    path = tmp_path / "attr.xml"
    for i in range(150):
        el = rng.choice(elements)
        name = rng.choice(list(el.attrib))
        old = el.get(name)
        if i % 3 == 0:
            del el.attrib[name]
        else:
            el.set(name, rng.choice(hostile))
        path.write_bytes(etree.tostring(tree))
        spec, _ = parse(path)
        assert spec is not None
        for d in check_spec(spec):
            assert d.line >= 0 and d.message
        assert old is not None
        el.set(name, old)


def test_code_built_model_is_checked() -> None:
    """check_spec works on a model that did not come from a file (no loader sentinel)."""
    spec = load(PROJECT_SPEC)
    first = dataclasses.replace(spec.messages[0], id=-5)
    broken = dataclasses.replace(spec, messages=(first, *spec.messages[1:]))
    assert [d.message for d in check_spec(broken)] == [f"message {first.abbrev}: id -5 is negative"]


def test_fingerprints_listed(tmp_path: Path) -> None:
    spec = load(PROJECT_SPEC)
    r = imcgen_check(PROJECT_SPEC, "--fingerprints")
    assert r.returncode == 0, r.stderr
    lines = r.stdout.splitlines()
    assert lines[0].endswith(f"wire fingerprint {layout(spec).wire_fingerprint}")
    assert lines[1:] == [
        f"  {m.id} {m.abbrev} {layout(spec).wire_fingerprints[m.id]}" for m in spec.messages
    ]
    # a layout change shows in the spec's and that message's fingerprint only
    changed = tmp_path / "changed.xml"
    changed.write_text(
        PROJECT_SPEC.read_text().replace(
            'abbrev="goal_xml" type="plaintext"', 'abbrev="goal_xml" type="rawdata"'
        )
    )
    other = load(changed)
    assert layout(other).wire_fingerprint != layout(spec).wire_fingerprint
    assert {
        i
        for i in layout(spec).wire_fingerprints
        if layout(spec).wire_fingerprints[i] != layout(other).wire_fingerprints[i]
    } == {652}
