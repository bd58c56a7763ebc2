"""conformance/differential: 10,000 hostile packets (mutated corpus vectors and
random messages, half with size and CRC made right) through every backend,
normal and strict, and every backend agrees on every one; a backend planted with
a fault is caught, and the disagreement comes out as a corpus case."""

from __future__ import annotations

import json
import subprocess
import sys
import time
from pathlib import Path
from typing import Any

import pytest
from conftest import EDGE_SPEC, ROOT
from imcgen.spec import load

sys.path.insert(0, str(ROOT / "conformance" / "lib"))

import differential
import runner
from refcodec import Codec, CodecError

CASES = 10000


def outcomes(spec: Any, packets: list[bytes]) -> dict[str, int]:
    """How many packets the reference codec decodes ("ok"), and refuses by error kind."""
    codec = Codec(spec)
    kinds: dict[str, int] = {}
    for b in packets:
        try:
            codec.decode(b)
            k = "ok"
        except CodecError as e:
            k = e.kind
        kinds[k] = kinds.get(k, 0) + 1
    return kinds


def test_cases_reach_the_payload_checks() -> None:
    """The mutations make every kind of packet: some decode, and (with the CRC
    made right) every payload error kind comes up, not only bad_crc."""
    spec = load(EDGE_SPEC)
    kinds = outcomes(spec, [b for _, b in differential.make_cases(spec, 3000, 1)])
    for k in ("ok", "bad_crc", "truncated", "bad_payload", "bad_inline"):
        assert kinds.get(k, 0) > 10, kinds
    assert kinds.get("unknown_message", 0) > 0 and kinds.get("too_deep", 0) > 0, kinds
    assert differential.make_cases(spec, 50, 4) == differential.make_cases(spec, 50, 4)


def test_cases_of_another_sync_number(tmp_path: Path) -> None:
    """A spec whose sync number is not 0xFE54 (IMC 5.5's 0xFE55): the cases start with
    its sync, in both byte orders, and the ones with their framing made right pass it
    (size and CRC), as they do for 0xFE54."""
    text = Path(EDGE_SPEC).read_text(encoding="utf-8")
    assert text.count('value="0xFE54"') == 1
    path = tmp_path / "edge-fe55.xml"
    path.write_text(text.replace('value="0xFE54"', 'value="0xFE55"'), encoding="utf-8")
    spec = load(path)
    assert spec.sync == 0xFE55
    cases = differential.make_cases(spec, 2000, 1)
    heads = {b[:2] for _, b in cases}
    assert {b"\x55\xfe", b"\xfe\x55"} <= heads
    fixed = [
        b for what, b in cases if what.endswith("+fixed") and b[:2] in (b"\x55\xfe", b"\xfe\x55")
    ]
    kinds = outcomes(spec, fixed)
    assert kinds.get("ok", 0) > 100, kinds
    assert kinds.get("bad_crc", 0) < len(fixed) // 10, kinds


def test_every_backend_agrees_on_hostile_packets(capsys: pytest.CaptureFixture[str]) -> None:
    t0 = time.monotonic()
    proc = subprocess.run(
        [
            sys.executable,
            str(ROOT / "conformance" / "differential"),
            "--spec",
            str(EDGE_SPEC),
            "--cases",
            str(CASES),
            "--seed",
            "1",
        ],
        cwd=ROOT,
        capture_output=True,
        text=True,
        timeout=3000,
        check=False,
    )
    last = proc.stdout.strip().splitlines()[-1] if proc.stdout.strip() else ""
    with capsys.disabled():
        print(f"\nconformance/differential: {last} ({time.monotonic() - t0:.0f} s with builds)")
    assert proc.returncode == 0, (proc.stdout[-4000:], proc.stderr[-2000:])
    assert f"{CASES} cases" in last and "0 disagreements" in last
    assert f"by {len(runner.discover_backends())} backends" in last


FAULTY = """
import json, sys
sys.path.insert(0, {lib!r})
from imcgen.spec import load
from refcodec import Codec, CodecError
spec = load(sys.argv[1])
codec = Codec(spec)
for line in sys.stdin:
    req = json.loads(line)
    if req["op"] == "info":
        reply = {{"ok": True, "backend": "faulty", "spec_md5": spec.md5, "messages": 1}}
    elif req["op"] == "decode":
        try:
            m = codec.decode(bytes.fromhex(req["hex"]), strict=req.get("strict", False))
            reply = {{"ok": True, "message": m}}
        except CodecError as e:
            # a reader that calls a bad inline id a payload error
            reply = {{"ok": False, "error": "bad_payload" if e.kind == "bad_inline" else e.kind}}
    else:
        reply = {{"ok": True, "hex": codec.encode(req["message"], req.get("byte_order", "little")).hex()}}
    print(json.dumps(reply), flush=True)
"""


def run_beside_faulty(tmp_path: Path, **kw: Any) -> differential.Result:
    """600 cases of seed 2 on the edge spec through python-pure and the FAULTY testee."""
    script = tmp_path / "faulty.py"
    script.write_text(FAULTY.format(lib=str(ROOT / "conformance" / "lib")))
    return differential.run(
        load(EDGE_SPEC),
        EDGE_SPEC,
        ["python-pure", "faulty"],
        600,
        2,
        log=lambda s: None,
        argv_for={"faulty": [sys.executable, str(script), str(EDGE_SPEC)]},
        **kw,
    )


def test_a_disagreement_becomes_a_corpus_case(tmp_path: Path) -> None:
    spec = load(EDGE_SPEC)
    result = run_beside_faulty(tmp_path)
    assert not result.errors, result.errors
    assert result.disagreements, "the planted fault was not found"
    for d in result.disagreements:
        assert d.outcomes["faulty"] == "error bad_payload", d.outcomes
        assert d.outcomes["python-pure"] == "error bad_inline", d.outcomes
        case = d.case(spec, "differential-x")
        assert case["error"] == "bad_inline" and bytes.fromhex(case["hex"]) == d.packet
        json.dumps(case)  # ready to paste into cases/edge.json


def test_chunks_change_nothing_but_memory(tmp_path: Path) -> None:
    """A run made in small chunks (cases made, run and compared 100 at a time) finds
    the same disagreements on the same packets as one made in a single chunk."""
    spec = load(EDGE_SPEC)

    def packets(chunk: int) -> tuple[int, list[bytes]]:
        result = run_beside_faulty(tmp_path, chunk=chunk)
        assert result.cases == 600 and not result.errors
        return result.disagreement_count, [d.packet for d in result.disagreements]

    whole = packets(600)
    assert whole[0] > 0
    assert packets(100) == whole
    assert differential.make_cases(spec, 301, 2) == list(differential.iter_cases(spec, 301, 2))
