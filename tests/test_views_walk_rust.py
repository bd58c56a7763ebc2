"""Rust `imc::view::walk`, the one-pass checked walk, against the owning decoder: for every
corpus vector of the project's spec, edge.xml and IMC 5.4.31 (and each valid one cut short),
and for mutations of every valid vector that nests messages (each truncation of its payload,
each payload byte flipped with the CRC made to fit, each nesting limit up to one past its
depth), `walk_with` fails exactly when `decode_with` does, with the same error kind; when it
succeeds, its events are the ones built here from the decoded message (canonical JSON) and the
spec, field by field in wire order (numbers by value, floats by their bits, texts by their
bytes; a NaN as a NaN, since canonical JSON keeps no NaN's bits), and `Walked`'s header (the
timestamp by its bits), id, extra bytes and byte order are the decoder's. When it fails, the
events it gave are a prefix of the ones of a walk that fails later (the bytes decoded with a
larger nesting limit, where that makes it succeed), and never hold the packet's last `Leave`.

The checker is a small Rust program (CHECKER below) built beside the Rust testee, against the
crate the testee builds for each spec (features `serde` and `view`, the testee's dev profile), in
the testee's build folder and cargo target: the crate compiles once for both."""

from __future__ import annotations

import fcntl
import json
import math
import shutil
import struct
import subprocess
import sys
from pathlib import Path
from typing import Any

import pytest
from conftest import ROOT
from imcgen.codegen.generate import generate
from imcgen.spec import load
from test_views import SPECS, _cut, _requests

sys.path.insert(0, str(ROOT / "conformance" / "backends"))
sys.path.insert(0, str(ROOT / "conformance" / "lib"))

import rust as rust_plugin  # conformance/backends/rust.py
from refcodec import Codec, crc16
from testee import build_dir

pytestmark = pytest.mark.skipif(shutil.which("cargo") is None, reason="cargo is not installed")

#: reads {"hex", "strict"?, "max_depth"?} lines; writes, for each, decode's reply and walk's
CHECKER = r"""
use std::io::{self, BufRead, Write};

use imc::json::{from_hex, to_hex};
use imc::view::{walk_with, Value};
use imc::{decode_with, DecodeOptions, Header};
use serde_json::{json, Value as Json};

fn event(name: &str, v: Value<'_>) -> Json {
    let (tag, value) = match v {
        Value::U8(x) => ("U8", json!(x)),
        Value::I8(x) => ("I8", json!(x)),
        Value::U16(x) => ("U16", json!(x)),
        Value::I16(x) => ("I16", json!(x)),
        Value::U32(x) => ("U32", json!(x)),
        Value::I32(x) => ("I32", json!(x)),
        Value::I64(x) => ("I64", json!(x)),
        Value::F32(x) => ("F32", json!(x.to_bits())),
        Value::F64(x) => ("F64", json!(x.to_bits())),
        Value::Text(s) => ("Text", json!(to_hex(s))),
        Value::Bytes(s) => ("Bytes", json!(to_hex(s))),
        Value::Enter(id) => ("Enter", json!(id)),
        Value::Leave(id) => ("Leave", json!(id)),
        Value::Null => ("Null", Json::Null),
        Value::ListBegin(n) => ("ListBegin", json!(n)),
        Value::ListEnd => ("ListEnd", Json::Null),
    };
    json!([name, tag, value])
}

fn header(h: &Header) -> Json {
    json!([h.timestamp.to_bits(), h.src, h.src_ent, h.dst, h.dst_ent])
}

fn main() {
    let stdin = io::stdin();
    let mut out = io::BufWriter::new(io::stdout());
    for line in stdin.lock().lines() {
        let req: Json = serde_json::from_str(&line.expect("a line")).expect("JSON");
        let bytes = from_hex(req["hex"].as_str().expect("hex")).expect("hex digits");
        let mut opts = DecodeOptions::default();
        opts.strict = req["strict"].as_bool().unwrap_or(false);
        if let Some(d) = req["max_depth"].as_u64() {
            opts.max_depth = d as usize;
        }
        let decoded = match decode_with(&bytes, &opts) {
            Ok(p) => json!({
                "ok": true,
                "message": p.to_json(),
                "header": header(&p.header),
                "id": p.message.id(),
            }),
            Err(e) => json!({"ok": false, "error": e.kind().as_str()}),
        };
        let mut events = Vec::new();
        let mut visit = |name: &'static str, v: Value<'_>| events.push(event(name, v));
        let walked = match walk_with(&bytes, &mut visit, &opts) {
            Ok(w) => json!({
                "ok": true,
                "header": header(&w.header),
                "id": w.id,
                "extra": to_hex(w.extra),
                "big": w.big,
            }),
            Err(e) => json!({"ok": false, "error": e.kind().as_str()}),
        };
        let reply = json!({"decode": decoded, "walk": walked, "events": events});
        writeln!(out, "{reply}").expect("stdout");
    }
}
"""

INTS = {
    "uint8_t": "U8",
    "int8_t": "I8",
    "uint16_t": "U16",
    "int16_t": "I16",
    "uint32_t": "U32",
    "int32_t": "I32",
    "int64_t": "I64",
}
FLOATS = {"fp32_t": ("F32", "<f", "<I"), "fp64_t": ("F64", "<d", "<Q")}


def _checker(folder: str) -> Path:
    """The checker built against the crate the Rust testee builds for the spec of
    `folder`, as one more binary of the testee's crate (its lock file, dependencies and
    profile): in the testee's own build folder and cargo target, under its prepare lock,
    so that the `imc` crate (features serde and view) and serde_json are compiled once
    for the conformance run, the views' tests and this checker."""
    spec = SPECS[folder]
    work = build_dir("rust", Path(spec).resolve())
    work.mkdir(parents=True, exist_ok=True)
    name = f"imc-walk-check-{work.name[:12]}"  # one per spec in the shared target
    with open(work / "prepare.lock", "w") as lock:
        fcntl.flock(lock, fcntl.LOCK_EX)
        # what rust_plugin.prepare() generates (write_tree rewrites only what changed)
        generate(spec, work / "imc", ["rust"])
        staged = work / "walk-check"
        rust_plugin.stage(work / "imc" / "rust", staged, "imc-walk-testee")
        source = staged / "src" / "walk_check.rs"
        if not source.is_file() or source.read_text() != CHECKER:  # else cargo builds it again
            source.write_text(CHECKER)
        manifest = (staged / "Cargo.toml").read_text()
        if "walk_check.rs" not in manifest:
            manifest = manifest.replace(
                "[dependencies]",
                f'[[bin]]\nname = "{name}"\npath = "src/walk_check.rs"\n\n[dependencies]',
                1,
            )
            (staged / "Cargo.toml").write_text(manifest)
        target = rust_plugin.target_dir(work)
        done = subprocess.run(
            ["cargo", "build", "--quiet", "-j2", "--bin", name, "--profile", rust_plugin.PROFILE],
            cwd=staged,
            env=rust_plugin.cargo_env(work),
            capture_output=True,
            text=True,
            timeout=1800,
            check=False,
        )
    assert done.returncode == 0, done.stderr[-4000:]
    return target / ("debug" if rust_plugin.PROFILE == "dev" else rust_plugin.PROFILE) / name


def _run(exe: Path, requests: list[dict[str, Any]]) -> list[dict[str, Any]]:
    text = "".join(json.dumps(r) + "\n" for r in requests)
    done = subprocess.run(
        [str(exe)], input=text, capture_output=True, text=True, timeout=600, check=False
    )
    assert done.returncode == 0, done.stderr[-4000:]
    # by "\n" alone: a text may hold U+0085 or U+2028, which splitlines() breaks at
    replies = [json.loads(line) for line in done.stdout.split("\n") if line]
    assert len(replies) == len(requests)
    return replies


class Expect:
    """The events a walk of a decoded message gives, from its canonical JSON and the spec."""

    def __init__(self, spec: Path) -> None:
        self.model = load(spec, check=False)

    def message(self, name: str, abbrev: str, fields: dict[str, Any]) -> list[list[Any]]:
        m = self.model.by_abbrev[abbrev]
        out: list[list[Any]] = [[name, "Enter", m.id]]
        for f in m.fields:
            v = fields[f.abbrev]
            t = f.type_name
            if t in INTS:
                out.append([f.abbrev, INTS[t], v])
            elif t in FLOATS:
                out.append([f.abbrev, FLOATS[t][0], v])  # compared by `same_float`
            elif t == "plaintext":
                out.append([f.abbrev, "Text", v.encode("latin-1").hex()])
            elif t == "rawdata":
                out.append([f.abbrev, "Bytes", v])
            elif t == "message":
                out += self.inline(f.abbrev, v)
            else:
                out.append([f.abbrev, "ListBegin", len(v)])
                for element in v:
                    out += self.inline(f.abbrev, element)
                out.append([f.abbrev, "ListEnd", None])
        out.append([name, "Leave", m.id])
        return out

    def inline(self, name: str, v: dict[str, Any] | None) -> list[list[Any]]:
        if v is None:
            return [[name, "Null", None]]
        return self.message(name, v["abbrev"], v["fields"])


def _float_bits(v: Any, width: str) -> int | None:
    """The bits of a canonical JSON float of `width` (fp32_t/fp64_t); None for a NaN."""
    x = {"NaN": math.nan, "Infinity": math.inf, "-Infinity": -math.inf}.get(v, v)
    if isinstance(x, float) and math.isnan(x):
        return None
    _, value, bits = FLOATS[width]
    return int(struct.unpack(bits, struct.pack(value, float(x)))[0])


def _is_nan(bits: int, tag: str) -> bool:
    if tag == "F32":
        return math.isnan(struct.unpack("<f", struct.pack("<I", bits))[0])
    return math.isnan(struct.unpack("<d", struct.pack("<Q", bits))[0])


def _same_events(got: list[list[Any]], want: list[list[Any]]) -> bool:
    if len(got) != len(want):
        return False
    for g, w in zip(got, want, strict=True):
        if g[:2] != w[:2]:
            return False
        if g[1] in ("F32", "F64"):
            bits = _float_bits(w[2], "fp32_t" if g[1] == "F32" else "fp64_t")
            if (bits is None and not _is_nan(g[2], g[1])) or (bits is not None and g[2] != bits):
                return False
        elif g[2] != w[2]:
            return False
    return True


def _header_bits(message: dict[str, Any]) -> int | None:
    return _float_bits(message["timestamp"], "fp64_t")


def _wrong(
    expect: Expect, requests: list[dict[str, Any]], replies: list[dict[str, Any]]
) -> tuple[list[str], set[str]]:
    """What the walk got wrong against the decoder; the outcomes reached."""
    wrong: list[str] = []
    kinds: set[str] = set()
    for req, r in zip(requests, replies, strict=True):
        d, w, events = r["decode"], r["walk"], r["events"]
        options = {k: v for k, v in req.items() if k != "hex"}
        where = f"{req['hex'][:40]}... {options}"
        if d["ok"] != w["ok"] or (not d["ok"] and d["error"] != w["error"]):
            wrong.append(f"{where}: decode {d}, walk {w}")
            continue
        if not d["ok"]:
            kinds.add(d["error"])
            if events and events[-1][:2] == ["", "Leave"]:
                wrong.append(f"{where}: a failed walk gave the packet's last Leave")
            continue
        kinds.add("message")
        m = d["message"]
        want = expect.message("", m["abbrev"], m["fields"])
        if not _same_events(events, want):
            wrong.append(f"{where}: events {events[:8]}..., want {want[:8]}...")
        extra = m.get("extra", "")
        big = req["hex"][:4] == "fe54"
        if (w["header"], w["id"], w["extra"], w["big"]) != (d["header"], d["id"], extra, big):
            wrong.append(f"{where}: walked {w}, decoded {d['header']} {d['id']} {extra!r}")
    return wrong, kinds


@pytest.mark.parametrize("folder", list(SPECS))
def test_walk_fails_as_decode_and_visits_every_field(folder: str) -> None:
    requests = _requests(folder)
    assert len(requests) > 50, folder
    exe = _checker(folder)
    replies = _run(exe, requests)
    wrong, kinds = _wrong(Expect(SPECS[folder]), requests, replies)
    assert not wrong, f"{len(wrong)} of {len(requests)}: {wrong[:5]}"
    assert {"message", "bad_payload"} <= kinds, kinds


def _fix_crc(packet: bytearray) -> bytes:
    big = packet[:2] == b"\xfe\x54"
    size = struct.unpack((">" if big else "<") + "H", packet[4:6])[0]
    end = 20 + size
    struct.pack_into((">" if big else "<") + "H", packet, end, crc16(bytes(packet[:end])))
    return bytes(packet)


def _depth(events: list[list[Any]]) -> int:
    depth = top = 0
    for _, tag, _ in events:
        if tag == "Enter":
            depth += 1
            top = max(top, depth)
        elif tag == "Leave":
            depth -= 1
    return top


def _bench_cases(spec: Path) -> list[dict[str, Any]]:
    """The benches' cases (benches/cases: the 1015-byte TrexPlan of 10 tokens of 5
    attributes...) that the spec has, encoded in both byte orders by the reference codec:
    nested packets where a spec's corpus has few or none."""
    model = load(spec, check=False)
    codec = Codec(model)
    out = []
    for case in sorted((ROOT / "benches" / "cases").glob("*.json")):
        message = json.loads(case.read_text())
        if message.get("abbrev") in model.by_abbrev:
            for order in ("little", "big"):
                out.append({"hex": codec.encode(message, order).hex()})
    return out


@pytest.mark.parametrize("folder", list(SPECS))
def test_walk_of_mutated_nested_packets_fails_as_decode(folder: str) -> None:
    exe = _checker(folder)
    valid = [r for r in _requests(folder) if "strict" not in r] + _bench_cases(SPECS[folder])
    first = _run(exe, valid)
    nested = [
        (bytes.fromhex(r["hex"]), reply)
        for r, reply in zip(valid, first, strict=True)
        if reply["walk"]["ok"] and _depth(reply["events"]) > 1
    ]
    assert nested, f"{folder}: no valid vector nests a message"
    # the smallest first, so that the mutations stay a few thousand
    nested.sort(key=lambda n: len(n[0]))
    requests: list[dict[str, Any]] = []
    for packet, reply in nested[:30]:
        big = packet[:2] == b"\xfe\x54"
        size = struct.unpack((">" if big else "<") + "H", packet[4:6])[0]
        requests += [{"hex": _cut(packet, keep).hex()} for keep in range(size)]
        for at in range(20, 20 + size):
            for flip in (0xFF, 0x01):
                mutated = bytearray(packet)
                mutated[at] ^= flip
                requests.append({"hex": _fix_crc(mutated).hex()})
        for limit in range(1, _depth(reply["events"]) + 1):
            requests.append({"hex": packet.hex(), "max_depth": limit})
        requests.append({"hex": packet.hex(), "strict": True})
    replies = _run(exe, requests)
    wrong, kinds = _wrong(Expect(SPECS[folder]), requests, replies)
    assert not wrong, f"{len(wrong)} of {len(requests)}: {wrong[:5]}"
    assert {"message", "bad_payload", "too_deep"} <= kinds, kinds
    # a walk stopped by the nesting limit gave a prefix of the full walk's events
    full = {r["hex"]: reply["events"] for r, reply in zip(valid, first, strict=True)}
    for req, reply in zip(requests, replies, strict=True):
        if "max_depth" in req and reply["walk"].get("error") == "too_deep":
            events = reply["events"]
            assert events == full[req["hex"]][: len(events)], req
