"""Stream vectors: byte streams made of corpus packets, garbage, cut packets and bad
CRCs, with the events every backend's framer must report for them.

The readable cases are in conformance/streams/cases.json; build() turns them into
conformance/streams/<corpus>/<name>.bin (the stream) + <name>.json (its events, from
the reference framer, refframer.py). check_streams() is the runner's "stream"
column: each stream is sent to the testee in one ``frame`` request per chunk size,
and the events it reports must be the expected ones. The format is in
conformance/README.md ("Streams").
"""

from __future__ import annotations

import json
import random
import re
from pathlib import Path
from typing import Any

import corpus
import refframer
from corpus import CORPUS, CaseError, _message, dumps, mutate, spec_path
from imcgen.spec import load
from imcgen.spec.model import Spec
from refcodec import Codec, complete
from results import Result, unsupported

ROOT = Path(__file__).resolve().parents[2]
STREAMS = ROOT / "conformance" / "streams"
CASES = STREAMS / "cases.json"
#: the chunk sizes the runner feeds every stream in (0: the whole stream at once)
CHUNKS = (0, 1, 3, 64, 4096)
#: seeded random streams per corpus the runner sends besides the vectors
RANDOM = 40

_NAME = re.compile(r"^[A-Za-z0-9][A-Za-z0-9._-]*$")


def _codec(corpus: str, codecs: dict[str, Codec]) -> Codec:
    """The reference codec of a corpus's spec (the one its case file names)."""
    if corpus not in codecs:
        doc = json.loads((ROOT / "conformance" / "cases" / f"{corpus}.json").read_text())
        codecs[corpus] = Codec(load(spec_path(doc["spec"])))
    return codecs[corpus]


def _part_bytes(part: dict[str, Any], corpus: str, codecs: dict[str, Codec]) -> bytes:
    if "vector" in part:
        path = CORPUS / corpus / f"{part['vector']}.bin"
        if not path.is_file():
            raise CaseError(f"{corpus}: no vector {part['vector']!r} with bytes in the corpus")
        data = path.read_bytes()
    elif "message" in part:
        codec = _codec(corpus, codecs)
        m = complete(codec.spec, _message(codec.spec, part))
        data = codec.encode(m, part.get("byte_order", "little"))
    elif "hex" in part:
        data = bytes.fromhex(part["hex"])
    elif "random" in part:
        data = random.Random(part["seed"]).randbytes(part["random"])
    elif "zeros" in part:
        data = bytes(part["zeros"])
    elif "repeat" in part:
        data = bytes.fromhex(part["repeat"]) * part["times"]
    else:
        raise CaseError(f"unknown stream part {part}")
    return mutate(_codec(corpus, codecs).spec, data, part.get("mutate", []))


def build_case(case: dict[str, Any], codecs: dict[str, Codec]) -> tuple[bytes, dict[str, Any]]:
    """The stream of one case and its vector JSON; checks the case does what it says."""
    corpus, name = case["corpus"], case["name"]
    ident = f"stream/{corpus}/{name}"
    if not _NAME.match(name):
        raise CaseError(f"{ident}: a case name is letters, digits, '.', '_', '-'")
    stream = b""
    wanted: list[tuple[int, int]] = []  # packets that must be found: (offset, length)
    for part in case["parts"]:
        data = _part_bytes(part, corpus, codecs)
        intact = "message" in part or (
            "vector" in part
            and "error" not in json.loads((CORPUS / corpus / f"{part['vector']}.json").read_text())
        )
        intact = intact and "mutate" not in part
        if part.get("expect", "packet" if intact else None) == "packet":
            wanted.append((len(stream), len(data)))
        stream += data
    sync = _codec(corpus, codecs).spec.sync
    events = refframer.frame(stream, sync)
    packets = {(e["offset"], e["length"]) for e in events if e["kind"] == "packet"}
    for at, length in wanted:
        if (at, length) not in packets:
            raise CaseError(f"{ident}: the reference framer loses the packet at {at}")
    reasons = {e["reason"] for e in events if e["kind"] == "skipped"}
    missing = set(case.get("reasons", [])) - reasons
    if missing:
        raise CaseError(
            f"{ident}: no {sorted(missing)} range; the reference gives {sorted(reasons)}"
        )
    if "reasons" in case and reasons - set(case["reasons"]):
        raise CaseError(f"{ident}: unexpected {sorted(reasons - set(case['reasons']))} ranges")
    covered = sum(e["length"] for e in events)
    if covered != len(stream):
        raise CaseError(f"{ident}: the events cover {covered} of {len(stream)} bytes")
    vec: dict[str, Any] = {"case": ident, "notes": case.get("notes", ""), "sync": f"{sync:#06x}"}
    vec["length"] = len(stream)
    vec["events"] = events
    return stream, vec


def build(cases_file: Path = CASES) -> dict[str, bytes]:
    """relative path (under conformance/streams/) -> file bytes."""
    doc = json.loads(cases_file.read_text(encoding="utf-8"))
    out: dict[str, bytes] = {}
    codecs: dict[str, Codec] = {}
    for case in doc["cases"]:
        rel = f"{case['corpus']}/{case['name']}"
        if f"{rel}.bin" in out:
            raise CaseError(f"stream/{rel}: two cases with one name")
        stream, vec = build_case(case, codecs)
        out[f"{rel}.bin"] = stream
        out[f"{rel}.json"] = dumps(vec)
    return out


def load_streams(label: str) -> list[dict[str, Any]]:
    """The committed stream vectors of a corpus: their JSON plus "bin"."""
    out = []
    for j in sorted((STREAMS / label).glob("*.json")):
        v = json.loads(j.read_text(encoding="ascii"))
        v["bin"] = j.with_suffix(".bin").read_bytes()
        out.append(v)
    return out


def frame_request(data: bytes, chunk: int) -> dict[str, Any]:
    req: dict[str, Any] = {"op": "frame", "hex": data.hex()}
    if chunk:
        req["chunk"] = chunk
    return req


def events_diff(reply: Any, data: bytes, want: list[dict[str, Any]]) -> str:
    """'' when the reply's events are ``want`` (and each packet's hex is its bytes)."""
    if not isinstance(reply, dict):
        return str(getattr(reply, "why", reply))
    if not reply.get("ok"):
        return f"error {reply.get('error')}: {str(reply.get('detail', ''))[:100]}"
    got = reply.get("events")
    if not isinstance(got, list):
        return "reply has no 'events' list"
    for k, w in enumerate(want):
        if k >= len(got):
            return f"event {k}: missing (want {_show(w)}); {len(got)} events, want {len(want)}"
        g = got[k]
        if not isinstance(g, dict):
            return f"event {k}: not an object: {str(g)[:60]}"
        fields = ("offset", "length", "kind", "reason") if w["kind"] == "skipped" else None
        fields = fields or ("offset", "length", "kind")
        if any(g.get(f) != w.get(f) for f in fields) or (w["kind"] == "packet" and "reason" in g):
            return f"event {k}: got {_show(g)}, want {_show(w)}"
        if w["kind"] == "packet":
            packet = data[w["offset"] : w["offset"] + w["length"]]
            if g.get("hex") != packet.hex():
                return f"event {k}: the packet's bytes are not the stream's at {w['offset']}"
    if len(got) > len(want):
        return f"event {len(want)}: unexpected {_show(got[len(want)])}"
    return ""


def _show(e: Any) -> str:
    if not isinstance(e, dict):
        return str(e)[:60]
    s = f"{e.get('kind')} {e.get('offset')}+{e.get('length')}"
    return s + (f" {e['reason']}" if "reason" in e else "")


def random_streams(spec: Spec, label: str, n: int) -> list[tuple[str, bytes, int, list[Any]]]:
    """n seeded random streams of the corpus's good packets (up to 4 KiB) with
    garbage, lone sync bytes, cut packets, flipped bits and runs of sync numbers
    between them: (case id, stream, chunk size, the reference framer's events)."""
    sync = spec.sync
    good = [
        v["bin"]
        for v in corpus.load_vectors(CORPUS / label)
        if "error" not in v and v["bin"] is not None and len(v["bin"]) <= 4096
    ]
    if not good or not (CORPUS / label).is_dir():
        return []
    syncs = [sync.to_bytes(2, "little"), sync.to_bytes(2, "big")]
    out = []
    for i in range(n):
        rng = random.Random(f"stream/random/{label}/{i}")
        data = b""
        for _ in range(rng.randrange(1, 9)):
            pick = rng.randrange(7)
            p = rng.choice(good)
            if pick == 0:
                data += rng.randbytes(rng.randrange(1, 60))
            elif pick == 1:
                data += rng.choice(syncs)[: rng.randrange(1, 3)]
            elif pick == 2:
                data += p[: rng.randrange(1, len(p))]
            elif pick == 3:
                k = rng.randrange(len(p))
                data += p[:k] + bytes([p[k] ^ 1 << rng.randrange(8)]) + p[k + 1 :]
            elif pick == 4:
                data += rng.choice(syncs) * rng.randrange(1, 6)
            else:
                data += p
        chunk = rng.choice((1, 2, 3, 5, 17, 64, 1000))
        out.append((f"stream/random/{label}/{i}", data, chunk, refframer.frame(data, sync)))
    return out


def check_streams(run: Any, t: Any, spec: Spec, label: str, listed: Any) -> None:
    """The runner's "stream" column for one testee: every stream of the corpus, in
    every chunk size of CHUNKS (case ids stream/<corpus>/<name>/chunk-<N>), and
    RANDOM seeded random streams, each in one chunk size (stream/random/<corpus>/<i>).
    A testee without a framer answers `unsupported`: not applicable, never a pass."""

    cases = [
        (f"{v['case']}/chunk-{chunk or 'all'}", v["bin"], chunk, v["events"])
        for v in load_streams(label)
        for chunk in CHUNKS
    ]
    cases += random_streams(spec, label, RANDOM)
    for case, data, chunk, events in cases:
        # one request at a time: a 65535-byte stream's request is 131 KB
        reply = t.request_batch([frame_request(data, chunk)])[0]
        na = unsupported(reply)
        if na:
            run.add(Result(t.backend, label, "stream", case, False, na, na=True), listed)
            continue
        err = events_diff(reply, data, events)
        run.add(Result(t.backend, label, "stream", case, not err, err), listed)


__all__ = [
    "CHUNKS",
    "RANDOM",
    "build",
    "check_streams",
    "events_diff",
    "frame_request",
    "load_streams",
    "random_streams",
]
