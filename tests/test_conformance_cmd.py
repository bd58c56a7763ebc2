"""Any program as a testee: `imcgen conformance --testee-command` from an
installed layout (the suite under imcgen/_data/conformance, the spec a copy kept
elsewhere and found by MD5, run outside the repository), failure lists with
reasons, patterns and stale entries, checks counted as not applicable, and the
Markdown and HTML report."""

from __future__ import annotations

import json
import os
import shutil
import subprocess
import sys
from pathlib import Path

from conftest import IMC_5_4_30, ROOT
from imcgen.spec import load

sys.path.insert(0, str(ROOT / "conformance" / "lib"))

import report
import runner

#: a testee over the reference codec (a correct implementation), with faults
#: switched on by the environment: drop `extra`, no strict mode, wrong kind for
#: bad_inline
REF_TESTEE = """
import json, os, sys
sys.path.insert(0, {lib!r})
from imcgen.spec import load
from refcodec import Codec, CodecError
spec = load(sys.argv[1])
codec = Codec(spec)
faults = set(os.environ.get("FAULTS", "").split(","))
for line in sys.stdin:
    req = json.loads(line)
    if req["op"] == "info":
        reply = {{"ok": True, "backend": "ref", "spec_md5": spec.md5, "messages": len(spec.messages)}}
    elif req["op"] == "decode":
        if req.get("strict") and "nostrict" in faults:
            reply = {{"ok": False, "error": "unsupported", "detail": "no strict mode"}}
        else:
            try:
                m = codec.decode(bytes.fromhex(req["hex"]), strict=req.get("strict", False))
                if "noextra" in faults:
                    m.pop("extra", None)
                reply = {{"ok": True, "message": m}}
            except CodecError as e:
                kind = "bad_payload" if e.kind == "bad_inline" and "inlinekind" in faults else e.kind
                reply = {{"ok": False, "error": kind, "detail": e.detail}}
    elif req["op"] == "frame":
        from refframer import frame
        data = bytes.fromhex(req["hex"])
        events = frame(data, spec.sync)
        for e in events:
            if e["kind"] == "packet":
                e["hex"] = data[e["offset"]:e["offset"] + e["length"]].hex()
        reply = {{"ok": True, "events": events}}
    else:
        try:
            reply = {{"ok": True, "hex": codec.encode(req["message"], req.get("byte_order", "little")).hex()}}
        except CodecError as e:
            reply = {{"ok": False, "error": e.kind, "detail": e.detail}}
    print(json.dumps(reply), flush=True)
"""


def _installed(tmp: Path) -> Path:
    """A site folder holding imcgen as a wheel lays it out: the package, with its
    data folders as imcgen/_data/<name> (the conformance suite among them; no
    spec/, no ../shared)."""
    site = tmp / "site"
    ignore = shutil.ignore_patterns("__pycache__", ".cache", "*.pyc", "target", "build*")
    shutil.copytree(ROOT / "generator" / "imcgen", site / "imcgen", ignore=ignore)
    for name in ("conformance", "templates", "runtime"):
        shutil.copytree(ROOT / name, site / "imcgen" / "_data" / name, ignore=ignore)
    return site


def test_imcgen_conformance_installed_outside_the_repo(tmp_path: Path) -> None:
    site = _installed(tmp_path)
    lib = site / "imcgen" / "_data" / "conformance" / "lib"
    testee = tmp_path / "work" / "ref_testee.py"
    testee.parent.mkdir()
    testee.write_text(REF_TESTEE.format(lib=str(lib)))
    spec = tmp_path / "work" / "my-IMC.xml"  # a copy: the corpus is found by MD5
    shutil.copy(IMC_5_4_30, spec)
    env = {k: v for k, v in os.environ.items() if k != "PYTHONPATH"}
    env["PYTHONPATH"] = str(site)
    failures = tmp_path / "work" / "failures.txt"
    failures.write_text(
        "# known misses\nIMC-5.4.30/extra-Abort:decode  # drops leftover bytes\n"
        "IMC-5.4.30/extra-Abort:re-encode  # so re-encoding loses them\n"
        "IMC-5.4.30/extra-*:decode ~ extra:  # the same in every extra-* vector\n"
        "IMC-5.4.30/extra-*:re-encode ~ bytes differ  # and their re-encoding\n"
    )

    def run(*extra: str, faults: str = "") -> subprocess.CompletedProcess[str]:
        return subprocess.run(
            [
                sys.executable,
                "-m",
                "imcgen",
                "conformance",
                "--testee-command",
                f"{sys.executable} ref_testee.py {{spec}}",
                "--name",
                "ref",
                "--spec",
                str(spec),
                "--random",
                "2",
                *extra,
            ],
            cwd=tmp_path / "work",  # the command is relative to the user's folder
            env={**env, "FAULTS": faults},
            capture_output=True,
            text=True,
            timeout=600,
            check=False,
        )

    out = tmp_path / "out.json"
    good = run("--json", str(out), "--report", str(tmp_path / "report"))
    assert good.returncode == 0, (good.stdout[-2000:], good.stderr[-2000:])
    doc = json.loads(out.read_text())
    assert list(doc["matrix"]) == ["IMC-5.4.30"] and list(doc["matrix"]["IMC-5.4.30"]) == ["ref"]
    cells = doc["matrix"]["IMC-5.4.30"]["ref"]
    assert cells["decode"]["passed"] == cells["decode"]["total"] > 1400
    assert cells["rejects"]["passed"] == cells["rejects"]["total"] >= 15
    assert (
        cells["random"]["passed"] == cells["random"]["total"] == 2 * len(load(IMC_5_4_30).messages)
    )
    md = (tmp_path / "report" / "report.md").read_text()
    page = (tmp_path / "report" / "report.html").read_text()
    assert "| ref |" in md and "6e8033743562af8755e5e0350f6d63ca" in md and "IMC-5.4.30" in page
    assert "<script" not in page and "href=" not in page  # self-contained

    # the implementation drops `extra` and has no strict mode: misses without a list...
    bad = run(faults="noextra,nostrict")
    assert bad.returncode == 1 and "IMC-5.4.30/extra-Abort" in bad.stdout
    # ... none with it, strict decoding counted as not applicable
    listed = run("--failures", str(failures), "--json", str(out), faults="noextra,nostrict")
    assert listed.returncode == 0, listed.stdout[-2000:]
    cells = json.loads(out.read_text())["matrix"]["IMC-5.4.30"]["ref"]
    assert cells["decode"]["expected_fail"] == 2 and cells["decode"]["na"] > 1400
    assert cells["re-encode"]["expected_fail"] == 2 and cells["encode"]["expected_fail"] == 0
    # once fixed, the listed cases pass: that is a miss too
    fixed = run("--failures", str(failures))
    assert fixed.returncode == 1 and "listed as failing but passes" in fixed.stdout


def _ref_row(tmp_path: Path, name: str, failures: str, faults: str) -> runner.RowSpec:
    script = tmp_path / "ref_testee.py"
    script.write_text(REF_TESTEE.format(lib=str(ROOT / "conformance" / "lib")))
    fl = tmp_path / f"{name}.txt"
    fl.write_text(failures)
    os.environ["FAULTS"] = faults
    return runner.command_row(name, f"{sys.executable} {script} {{spec}}", fl)


def test_failure_list_patterns_and_stale_lines(tmp_path: Path) -> None:
    try:
        row = _ref_row(
            tmp_path,
            "ref",
            "IMC-5.4.30/inline-*:rejects ~ error bad_payload  # wrong kind for inline ids\n"
            "IMC-5.4.30/*-Nothing*  # matches nothing: stale\n",
            "inlinekind",
        )
        run = runner.run_rows([IMC_5_4_30], [row], 1, 3, use_imcpy=False, log=lambda s: None)
    finally:
        os.environ.pop("FAULTS", None)
    cell = run.matrix()["IMC-5.4.30"]["ref"]["rejects"]
    assert cell["expected_fail"] == 3 and cell["misses"] == 0, cell  # 3 inline-* vectors
    assert [e for e in run.errors if "matched no failure" in e] == [
        "ref: failure list pattern 'IMC-5.4.30/*-Nothing*' matched no failure"
    ]
    assert not runner.run_ok(run)
    md = report.markdown(run, {"random": 1, "seed": 3})
    assert "wrong kind for inline ids" in md and "ref.txt" in md
