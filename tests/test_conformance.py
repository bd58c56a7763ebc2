"""The conformance suite end to end: conformance/run over the four specs for every
backend in conformance/backends/ (exit 0, full counts), the corpus rebuilt from
scratch byte-identical, and hostile input through each testee (random bytes,
truncations of every vector, bit flips, huge counts, 10k-deep nesting, protocol
garbage): an error reply of a known kind, in time, and the testee stays alive."""

from __future__ import annotations

import json
import os
import random
import struct
import subprocess
import sys
import time
from pathlib import Path
from typing import Any

import pytest
from conftest import EDGE_SPEC, IMC_5_4_30, IMC_5_4_31, PROJECT_SPEC, ROOT
from imcgen.spec import load, parse
from imcgen.spec.check import check_spec

sys.path.insert(0, str(ROOT / "conformance" / "lib"))

import corpus
import runner
from refcodec import ERROR_KINDS, Codec, CodecError, crc16
from testee import NoReply, Testee

BACKENDS = runner.discover_backends()
#: IMC 5.5's sync number (0xFE55) on a few messages: every backend takes the spec's sync
IMC_55 = ROOT / "spec" / "tests" / "imc55.xml"
#: OceanScan's fork (its IMC.xml 5.5.10, 388 messages): 0xFE55, two levels of nesting
OCEANSCAN_55 = ROOT / "spec" / "tests" / "oceanscan" / "IMC-5.5.10.xml"
SPECS = [PROJECT_SPEC, EDGE_SPEC, IMC_5_4_30, IMC_5_4_31, IMC_55, OCEANSCAN_55]
N_RANDOM = 20
REPLY_TIMEOUT = 10.0


def test_there_is_a_backend() -> None:
    assert BACKENDS, "no backend plug-in in conformance/backends/"


def test_runner_passes_every_backend_on_every_spec(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    out = tmp_path / "conformance.json"
    t0 = time.monotonic()
    proc = subprocess.run(
        [
            sys.executable,
            str(ROOT / "conformance" / "run"),
            "--random",
            str(N_RANDOM),
            "--seed",
            "7",
            "--json",
            str(out),
            *[a for s in SPECS for a in ("--spec", str(s))],
        ],
        check=False,
        cwd=ROOT,
        capture_output=True,
        text=True,
        timeout=3600,
    )
    took = time.monotonic() - t0
    doc = json.loads(out.read_text()) if out.exists() else {}
    keep = os.environ.get("IMCGEN_CONFORMANCE_JSON")  # CI: keep the results as an artifact
    if keep and out.exists():
        Path(keep).write_text(out.read_text())
    assert proc.returncode == 0, (
        doc.get("errors"),
        doc.get("first_misses", [])[:10],
        proc.stdout[-3000:],
        proc.stderr[-3000:],
    )
    assert doc["ok"] and doc["misses"] == 0 and not doc["errors"], doc["errors"]
    for path in SPECS:
        spec = load(path)
        label = runner.spec_label(spec, path)
        vectors = corpus.load_vectors(corpus.corpus_dir_for(path))
        n_pos = sum("error" not in v for v in vectors)
        n_neg = len(vectors) - n_pos
        n_min = sum("error" not in v and "/defaults-" in v["case"] for v in vectors)
        n_exact = sum("error" not in v and "extra" not in v["message"] for v in vectors)
        rows = doc["matrix"][label]
        for b in BACKENDS:
            cells = rows[b]
            expect = {
                "decode": n_pos + n_exact,
                # every backend's own canonical text, byte for byte the reference's
                "json": n_pos,
                "re-encode": n_pos,
                "encode": n_pos + n_min,
                "random": N_RANDOM * len(spec.messages),
            }
            if n_neg:
                expect["rejects"] = n_neg
            for check, total in expect.items():
                cell = cells[check]
                assert cell["total"] == total, (label, b, check, cell)
                assert cell["passed"] + cell["expected_fail"] == total, (label, b, check, cell)
        # imcpy's serializer took part wherever it knows messages, and agreed on all of them
        if runner.IMCPY_SERIALIZER in rows:
            for cell in rows[runner.IMCPY_SERIALIZER].values():
                assert cell["passed"] == cell["total"] > 0, (label, cell)
    assert runner.IMCPY_SERIALIZER in doc["matrix"]["IMC-5.4.30"], "imcpy did not check IMC 5.4.30"
    # the peers ran on 5.4.30 as testees: every check passed, or failed as their
    # failure list says (the run's exit 0 says none changed), some not applicable
    rows = doc["matrix"]["IMC-5.4.30"]
    for peer in runner.discover_peers():
        assert peer in rows, f"{peer} did not run on IMC 5.4.30"
        for check, cell in rows[peer].items():
            assert cell["misses"] == 0 and cell["passed"] + cell["expected_fail"] == cell["total"]
        assert rows[peer]["decode"]["na"] > 0  # strict decoding: an API neither has
        assert sum(c["expected_fail"] for c in rows[peer].values()) > 0
    with capsys.disabled():
        print(f"\nconformance/run over {len(SPECS)} specs x {BACKENDS}: {took:.1f} s")


@pytest.mark.parametrize("path", [IMC_55, OCEANSCAN_55], ids=["imc55", "oceanscan-5.5"])
def test_the_5_5_corpus_is_framed_with_its_sync(path: Path) -> None:
    """The 5.5 corpora's vectors (LSTS's messages under 0xFE55, and OceanScan's fork)
    start with 0xFE55 in the order they were written, both orders among them; the
    5.4 sync is among what a 5.5 decoder rejects."""
    vectors = corpus.load_vectors(corpus.corpus_dir_for(path))
    good = [v for v in vectors if "error" not in v]
    assert len(good) > 50
    for v in good:
        head = v["bin"][:2]
        assert head == (b"\x55\xfe" if v["byte_order"] == "little" else b"\xfe\x55"), v["case"]
    assert {"big"} <= {v["byte_order"] for v in good}
    rejected = {v["case"]: v["error"] for v in vectors if "error" in v}
    name = corpus.corpus_dir_for(path).name
    assert (
        rejected[f"{name}/bad-sync-5-4"]
        == rejected[f"{name}/bad-sync-5-4-big-endian"]
        == "bad_sync"
    )


#: the backends that run the whole of IMC 5.4.31 under the 5.5 sync (all four run the
#: small imc55 spec in test_runner_passes_every_backend_on_every_spec)
BIG_SYNC_BACKENDS = ["cpp", "python-native", "python-pure", "rust"]


def test_5_4_31_with_only_its_sync_changed(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    """IMC 5.4.31 with its sync number 0xFE55: it checks clean, and every backend
    generated from it passes its corpus (5.4.31's cases, rebuilt for this spec) and
    random messages of every message; imcpy (DUNE, 0xFE54) takes no part."""
    text = IMC_5_4_31.read_text(encoding="utf-8")
    spec_path = tmp_path / "IMC-5.4.31-fe55.xml"
    spec_path.write_text(
        text.replace('value="0xFE54" fixed="true"', 'value="0xFE55" fixed="true"', 1)
    )
    spec, diags = parse(spec_path)
    assert spec is not None and spec.sync == 0xFE55
    assert [d for d in diags + check_spec(spec) if d.severity == "error"] == []
    # its corpus: 5.4.31's cases, built for this spec, where the runner finds them
    cases = json.loads((corpus.CASES / "IMC-5.4.31.json").read_text(encoding="utf-8"))
    cases.update(spec=str(spec_path), corpus="IMC-5.4.31-fe55", spec_md5=spec.md5)
    case_dir, corpus_root = tmp_path / "cases", tmp_path / "corpus"
    case_dir.mkdir()
    (case_dir / "IMC-5.4.31-fe55.json").write_text(json.dumps(cases), encoding="utf-8")
    for rel, data in corpus.build_file(case_dir / "IMC-5.4.31-fe55.json").items():
        (corpus_root / rel).parent.mkdir(parents=True, exist_ok=True)
        (corpus_root / rel).write_bytes(data)
    monkeypatch.setattr(corpus, "CASES", case_dir)
    monkeypatch.setattr(corpus, "CORPUS", corpus_root)
    vectors = corpus.load_vectors(corpus_root / "IMC-5.4.31-fe55")
    assert all(v["bin"][:2] == b"\x55\xfe" for v in vectors if "error" not in v)
    n_pos = sum("error" not in v for v in vectors)
    with capsys.disabled():
        run = runner.run_all([spec_path], BIG_SYNC_BACKENDS, n_random=3, seed=7, log=print)
    assert not run.errors, run.errors
    assert not run.misses, [(r.row, r.case, r.detail) for r in run.misses[:10]]
    rows = run.matrix()["IMC-5.4.31-fe55"]
    assert "imcpy" not in rows  # DUNE's serializer writes 0xFE54: not this spec's packets
    for b in BIG_SYNC_BACKENDS:
        assert rows[b]["re-encode"]["total"] == n_pos
        assert rows[b]["random"]["passed"] == 3 * len(spec.messages)


def test_corpus_rebuilt_from_scratch_is_identical(tmp_path: Path) -> None:
    proc = subprocess.run(
        [sys.executable, str(ROOT / "conformance" / "build_corpus"), "--out", str(tmp_path)],
        check=False,
        cwd=ROOT,
        capture_output=True,
        text=True,
        timeout=600,
    )
    assert proc.returncode == 0, proc.stderr
    fresh = {
        str(p.relative_to(tmp_path)): p.read_bytes()
        for p in sorted(tmp_path.rglob("*"))
        if p.is_file()
    }
    committed = {
        str(p.relative_to(corpus.CORPUS)): p.read_bytes()
        for p in sorted(corpus.CORPUS.rglob("*"))
        if p.is_file()
    }
    assert sorted(fresh) == sorted(committed)
    assert [k for k in fresh if fresh[k] != committed[k]] == []


# -- hostile input -----------------------------------------------------------------------


def _packet(mgid: int, payload: bytes) -> bytes:
    body = (
        struct.pack("<HHHdHBHB", 0xFE54, mgid, len(payload), -1.0, 0xFFFF, 0xFF, 0xFFFF, 0xFF)
        + payload
    )
    return body + struct.pack("<H", crc16(body))


def _hostile_buffers(spec_path: Path) -> list[bytes]:
    """Bytes a decoder must survive: truncations and bit flips of every vector,
    random bytes, random payloads in good framing, huge lengths and counts, deep chains."""
    rng = random.Random(f"hostile:{spec_path.name}")
    spec = load(spec_path)
    vectors = [
        v for v in corpus.load_vectors(corpus.corpus_dir_for(spec_path)) if v["bin"] is not None
    ]
    out: list[bytes] = []
    for v in vectors:
        b = v["bin"]
        cuts = set(range(min(len(b), 32))) | {
            len(b) - 1,
            len(b) - 2,
            len(b) // 2,
            max(0, len(b) - 23),
        }
        out.extend(b[:n] for n in sorted(cuts) if 0 <= n < len(b))
        if 0 < len(b) <= 4096:
            for _ in range(6):
                flipped = bytearray(b)
                at = rng.randrange(len(b))
                flipped[at] ^= 1 << rng.randrange(8)
                out.append(bytes(flipped))
    for _ in range(150):
        out.append(bytes(rng.randrange(256) for _ in range(rng.randrange(64))))
        out.append(b"\x54\xfe" + bytes(rng.randrange(256) for _ in range(rng.randrange(64))))
        m = rng.choice(spec.messages)
        out.append(_packet(m.id, bytes(rng.randrange(256) for _ in range(rng.randrange(48)))))
    for m in spec.messages:  # each variable-length field claiming 65535 with nothing after it
        prefix = b""
        for f in m.fields:
            if f.type.is_variable:
                out.append(_packet(m.id, prefix + b"\xff\xff"))
                out.append(_packet(m.id, prefix + b"\xfe\xff" + b"\x00" * 7))
            prefix += b"\x00" * (f.type.size or 2) if f.type.kind != "message" else b"\xff\xff"
    if "Nest" in spec.by_abbrev:
        nest = struct.pack("<H", spec.by_abbrev["Nest"].id)
        drawing = struct.pack("<H", spec.by_abbrev["Drawing"].id)
        out.append(_packet(spec.by_abbrev["Nest"].id, nest * 10000 + b"\xff\xff"))
        out.append(_packet(spec.by_abbrev["Nest"].id, nest * 10000))
        out.append(
            _packet(
                spec.by_abbrev["Drawing"].id, (b"\xff\xff\x00\x00\xff\xff\x01\x00" + drawing) * 5000
            )
        )
    return out


def _deep_json(n: int) -> bytes:
    return (
        '{"op":"encode","message":'
        + '{"abbrev":"Nest","fields":{"child":' * n
        + "null"
        + "}}" * n
        + "}"
    ).encode()


GARBAGE = [
    b"not json",
    b"\xff\xfe\x00",
    b"[]",
    b'"decode"',
    b"{}",
    b'{"op":"frobnicate"}',
    b'{"op":"decode"}',
    b'{"op":"decode","hex":"zz"}',
    b'{"op":"decode","hex":"abc"}',
    b'{"op":"decode","hex":5}',
    b'{"op":"decode","hex":"54fe","strict":"yes"}',
    b'{"op":"encode"}',
    b'{"op":"encode","message":[]}',
    b'{"op":"encode","message":{"abbrev":5}}',
    b'{"op":"encode","message":{"abbrev":"Event"},"byte_order":"middle"}',
    b"[" * 100000,
    b'{"a":' * 50000,
]


@pytest.mark.parametrize("backend", BACKENDS)
@pytest.mark.parametrize("spec_path", [PROJECT_SPEC, EDGE_SPEC], ids=["imc", "edge"])
def test_testee_survives_hostile_input(backend: str, spec_path: Path) -> None:
    spec = load(spec_path)
    codec = Codec(spec)
    t = Testee(backend, spec_path, reply_timeout=REPLY_TIMEOUT, max_restarts=0)
    info = t.start()
    assert isinstance(info, dict) and info["ok"], (info, t.stderr_tail())
    try:
        bufs = _hostile_buffers(spec_path)
        reqs = [{"op": "decode", "hex": b.hex()} for b in bufs]
        t0 = time.monotonic()
        replies: list[dict[str, Any] | NoReply] = []
        for i in range(0, len(reqs), 500):
            replies.extend(t.request_batch(reqs[i : i + 500], restart=False))
        took = time.monotonic() - t0
        wrong = []
        for b, r in zip(bufs, replies):
            try:
                codec.decode(b)
                want = None
            except CodecError as e:
                want = e.kind
            if isinstance(r, NoReply):
                wrong.append(f"{b[:24].hex()}...: {r.why}")
            elif want is None:
                if not r["ok"]:
                    wrong.append(f"{b[:24].hex()}...: rejected ({r.get('error')}) but it decodes")
            elif r["ok"] or r.get("error") != want:
                wrong.append(
                    f"{b[:24].hex()}...: {r.get('error') if not r['ok'] else 'accepted'}, expected {want}"
                )
        assert not wrong, f"{len(wrong)} of {len(bufs)} wrong: {wrong[:8]}"
        assert took < 120, f"{len(bufs)} hostile buffers took {took:.1f} s"

        lines = list(GARBAGE)
        if "Nest" in spec.by_abbrev:
            lines.append(_deep_json(10000))
        garbage = t.request_batch(lines, raw=True, restart=False)
        for line, r in zip(lines, garbage):
            assert isinstance(r, dict), (line[:60], r, t.stderr_tail())
            assert not r["ok"] and r.get("error") in ERROR_KINDS, (line[:60], r)

        assert t.alive() and t.restarts == 0, t.stderr_tail()
        again = t.request_batch([{"op": "info"}], restart=False)[0]
        assert isinstance(again, dict) and again["ok"], again
    finally:
        t.stop()


@pytest.mark.parametrize("backend", BACKENDS)
def test_fresh_imcpy_packets_decode_and_reencode(backend: str) -> None:
    """Packets made now by imcpy (not committed, a seed of their own) for every
    IMC 5.4.30 message: each testee decodes them to what they mean and re-encodes
    them byte-for-byte."""
    import imcpy_adapter
    from compare import message_diff
    from randmsg import RandomMessages

    spec = load(IMC_5_4_30)
    codec = Codec(spec)
    rm = RandomMessages(spec, "fresh-not-in-the-corpus", imcpy_safe=True)
    packets = [imcpy_adapter.serialize(spec, rm.message(m, 0)) for m in spec.messages]
    t = Testee(backend, IMC_5_4_30, reply_timeout=REPLY_TIMEOUT, max_restarts=0)
    assert isinstance(t.start(), dict), t.stderr_tail()
    try:
        dec = t.request_batch([{"op": "decode", "hex": p.hex()} for p in packets], restart=False)
        bad = []
        for p, d in zip(packets, dec):
            if not isinstance(d, dict) or not d["ok"]:
                bad.append(f"{p[:8].hex()}: {d}")
                continue
            diff = message_diff(spec, codec.decode(p), d["message"])
            if diff:
                bad.append(f"{d['message']['abbrev']}: {diff}")
        assert not bad, bad[:5]
        msgs = [d["message"] for d in dec if isinstance(d, dict)]
        enc = t.request_batch([{"op": "encode", "message": m} for m in msgs], restart=False)
        for p, e in zip(packets, enc):
            assert isinstance(e, dict) and e["ok"] and e["hex"] == p.hex(), (p[:8].hex(), e)
    finally:
        t.stop()


FAULTY_TESTEE = """
import json, os, sys, time
sys.path.insert(0, {lib!r})
from imcgen.spec import load
from refcodec import Codec, CodecError
spec = load(sys.argv[1])
codec = Codec(spec)
for line in sys.stdin:
    req = json.loads(line)
    if req["op"] == "info":
        reply = {{"ok": True, "backend": "faulty", "spec_md5": spec.md5, "messages": len(spec.messages)}}
    elif req["op"] == "decode":
        b = bytes.fromhex(req["hex"])
        if b == bytes.fromhex({hang!r}):
            time.sleep(30)  # hangs on this vector
        if b == bytes.fromhex({die!r}):
            os._exit(3)  # dies on this one
        try:
            m = codec.decode(b, strict=req.get("strict", False))
            if m["abbrev"] == "Capitals":
                m["fields"]["camId"] ^= 1  # decodes Capitals.camId wrong
            reply = {{"ok": True, "message": m}}
        except CodecError as e:
            kind = "bad_payload" if e.kind == "too_deep" else e.kind  # wrong kind for too_deep
            reply = {{"ok": False, "error": kind, "detail": e.detail}}
    else:
        try:
            data = bytearray(codec.encode(req["message"], req.get("byte_order", "little")))
            if req["message"]["abbrev"] == "Circle":
                data[22] ^= 0x10  # encodes Circle wrong at offset 22
            reply = {{"ok": True, "hex": data.hex()}}
        except CodecError as e:
            reply = {{"ok": False, "error": e.kind, "detail": e.detail}}
    print(json.dumps(reply), flush=True)
"""


def test_runner_reports_every_kind_of_miss(tmp_path: Path) -> None:
    """The runner against a testee with planted faults: wrong decodes, wrong
    bytes, wrong error kinds, a hang and a death are each reported where they
    happen, the rest still passes, and the failure list works both ways."""
    vec = corpus.CORPUS / "edge"
    hang = (vec / "fp-nan.bin").read_bytes().hex()
    die = (vec / "nest-empty-message.bin").read_bytes().hex()
    script = tmp_path / "faulty_testee.py"
    script.write_text(
        FAULTY_TESTEE.format(lib=str(ROOT / "conformance" / "lib"), hang=hang, die=die)
    )
    listed = {"edge/capitals-typical", "edge/typical-AllInts:decode"}
    run = runner.run_all(
        [EDGE_SPEC],
        ["faulty"],
        4,
        3,
        reply_timeout=2.0,
        use_imcpy=False,
        log=lambda s: None,
        argv_for={"faulty": [sys.executable, str(script)]},
        failure_lists={"faulty": listed},
    )
    misses = {(r.check, r.case): r for r in run.misses}
    by_check = {c: {case for (ch, case) in misses if ch == c} for c in runner.CHECKS}
    # wrong decode of Capitals.camId, named by field, in decode and re-encode
    assert "edge/defaults-Capitals" in by_check["decode"]
    assert "fields.camId" in misses[("decode", "edge/defaults-Capitals")].detail
    assert "edge/int-max-Capitals" in by_check["re-encode"]
    # the listed failing case is an expected failure, not a miss; the listed passing one is a miss
    assert ("decode", "edge/capitals-typical") not in misses
    assert misses[("decode", "edge/typical-AllInts")].ok
    # wrong bytes for Circle, with the offset
    assert "offset 22" in misses[("encode", "edge/defaults-Circle")].detail
    assert {f"random/edge/Circle/{i}" for i in range(4)} <= by_check["random"]
    # wrong error kind
    assert "error bad_payload, expected too_deep" in misses[("rejects", "edge/too-deep-33")].detail
    # the hang and the death: a miss each, the testee restarted, the next vectors fine
    assert "no reply within 2 s" in misses[("decode", "edge/fp-nan")].detail
    assert "exited" in misses[("decode", "edge/nest-empty-message")].detail
    assert ("decode", "edge/fp-zero") not in misses and ("decode", "edge/nest-other") not in misses
    # (decode and strict decode each meet the hang and the death)
    assert any("restarted 4 times" in e for e in run.errors), run.errors
    # nothing else missed
    planted = [
        "defaults-Capitals",
        "int-min-Capitals",
        "int-max-Capitals",
        "typical-AllInts",
        "fp-nan",
        "nest-empty-message",
    ]
    allowed = {f"edge/{c}{suffix}" for c in planted for suffix in ("", "/strict")}
    assert by_check["decode"] <= allowed, by_check["decode"]
    assert not runner.run_ok(run)
    text = runner.format_matrix(run)
    assert "faulty" in text and "FAILED" in text and "(1xf)" in text
