"""The corpus builder's logic: readable case files -> vectors (.bin + .json).

A case file (conformance/cases/<corpus>.json) names its spec and lists cases; see
conformance/README.md for the format. Building is deterministic: the same case
files and spec give the same bytes, file for file.
"""

from __future__ import annotations

import hashlib
import json
import re
import struct
from collections.abc import Iterator
from pathlib import Path
from typing import Any

from imcgen.spec import load
from imcgen.spec.model import FOOTER_SIZE, HEADER_SIZE, WIRE_TYPES, Field, Message, Spec
from refcodec import HEADER_FIELDS, Codec, CodecError, complete, crc16, float_to_json, json_to_float

ROOT = Path(__file__).resolve().parents[2]
CASES = ROOT / "conformance" / "cases"
CORPUS = ROOT / "conformance" / "corpus"

_NAME = re.compile(r"^[A-Za-z0-9][A-Za-z0-9._-]*$")


class CaseError(Exception):
    pass


def dumps(obj: Any) -> bytes:
    """The committed form of a vector's JSON: one key per line at the top level,
    ASCII only, no NaN tokens (they are strings in canonical JSON)."""
    lines = ["{"]
    items = list(obj.items())
    for i, (k, v) in enumerate(items):
        sep = "," if i < len(items) - 1 else ""
        lines.append(f" {json.dumps(k)}: {json.dumps(v, allow_nan=False, ensure_ascii=True)}{sep}")
    lines.append("}")
    return ("\n".join(lines) + "\n").encode("ascii")


def spec_path(rel: str) -> Path:
    return (ROOT / rel).resolve()


# -- readable value notations in case files ----------------------------------------


def _values(spec: Spec, msg: Message, fields: dict[str, Any]) -> dict[str, Any]:
    """Turn the case files' conveniences into canonical values: a plaintext written
    {"utf8": "ação"} (its UTF-8 bytes) or {"hex": "ff fe"} (raw bytes); rawdata
    {"ascii": "..."}; float "0.1" strings stay as numbers; inline messages recurse."""
    out: dict[str, Any] = {}
    for k, v in fields.items():
        try:
            f = msg.field(k)
        except KeyError:
            out[k] = v  # left for the encoder to reject (negative cases)
            continue
        out[k] = _value(spec, f, v)
    return out


def _value(spec: Spec, f: Field, v: Any) -> Any:
    kind = f.type.kind
    if kind == "plaintext" and isinstance(v, dict):
        if "utf8" in v:
            return v["utf8"].encode("utf-8").decode("latin-1")
        if "hex" in v:
            return bytes.fromhex(v["hex"]).decode("latin-1")
        if "repeat" in v:
            return v["repeat"] * v["times"]
    if kind == "rawdata" and isinstance(v, dict):
        if "ascii" in v:
            return v["ascii"].encode("ascii").hex()
        if "repeat" in v:
            return v["repeat"] * v["times"]
    if kind == "message" and isinstance(v, dict):
        return _inline(spec, v)
    if kind == "message-list" and isinstance(v, list):
        return [_inline(spec, e) if isinstance(e, dict) else e for e in v]
    return v


def _inline(spec: Spec, v: dict[str, Any]) -> dict[str, Any]:
    inner = spec.by_abbrev.get(v.get("abbrev", ""))
    if inner is None or not isinstance(v.get("fields", {}), dict):
        return v
    out = dict(v)
    out["fields"] = _values(spec, inner, v.get("fields", {}))
    return out


def _message(spec: Spec, case: dict[str, Any]) -> dict[str, Any]:
    m = dict(case["message"])
    msg = spec.by_abbrev.get(m.get("abbrev", ""))
    if msg is not None and isinstance(m.get("fields", {}), dict):
        m["fields"] = _values(spec, msg, m.get("fields", {}))
    if "nest" in case:  # a chain: the message inside itself, depth messages in all
        field, depth = case["nest"]["field"], case["nest"]["depth"]
        inner: Any = None
        for _ in range(depth - 1):
            inner = {"abbrev": m["abbrev"], "fields": {field: inner}}
        m.setdefault("fields", {})[field] = inner
    if "pad" in case:  # grow a plaintext/rawdata field until the packet has this size
        pad = case["pad"]
        field, size = pad["field"], pad["packet_size"]
        fields = m.setdefault("fields", {})
        fields[field] = ""
        base = len(Codec(spec).encode(m))
        n = size - base
        if n < 0:
            raise CaseError(f"{case['name']}: the packet is already {base} bytes")
        kind = msg.field(field).type.kind if msg else "plaintext"
        fields[field] = pad.get("fill", "x") * n if kind == "plaintext" else "78" * n
    return m


# -- raw packets and mutations -------------------------------------------------------


def _payload(parts: Any) -> bytes:
    """A payload written as hex, or a list of hex strings and [hex, count] repeats."""
    if isinstance(parts, str):
        return bytes.fromhex(parts)
    out = b""
    for p in parts:
        out += bytes.fromhex(p[0]) * p[1] if isinstance(p, list) else bytes.fromhex(p)
    return out


def raw_packet(spec: Spec, p: dict[str, Any]) -> bytes:
    """A well-framed packet (the spec's sync, right size and CRC) around any payload
    bytes."""
    order = "<" if p.get("byte_order", "little") == "little" else ">"
    payload = _payload(p.get("payload", ""))
    head = [p.get(k, d) for k, _, d in HEADER_FIELDS]
    head[0] = json_to_float(head[0])
    body = struct.pack(order + "HHHdHBHB", spec.sync, p["mgid"], len(payload), *head) + payload
    return body + struct.pack(order + "H", crc16(body))


def mutate(spec: Spec, buf: bytes, ops: list[dict[str, Any]]) -> bytes:
    b = bytearray(buf)
    for op in ops:
        if "truncate" in op:
            n = op["truncate"]
            b = b[:n] if n >= 0 else b[: len(b) + n]
        elif "set" in op:
            at = op["set"] if op["set"] >= 0 else len(b) + op["set"]
            new = bytes.fromhex(op["hex"])
            b[at : at + len(new)] = new
        elif "flip" in op:  # [byte offset, bit]
            at, bit = op["flip"]
            b[at if at >= 0 else len(b) + at] ^= 1 << bit
        elif "append" in op:
            b += bytes.fromhex(op["append"])
        elif "fix_crc" in op:
            order = "<" if b[:2] == spec.sync.to_bytes(2, "little") else ">"
            size = struct.unpack(order + "H", b[4:6])[0]
            end = HEADER_SIZE + size
            b[end : end + FOOTER_SIZE] = struct.pack(order + "H", crc16(bytes(b[:end])))
        else:
            raise CaseError(f"unknown mutation {op}")
    return bytes(b)


# -- sweeps: systematic cases over every message ---------------------------------------


def _int_fields(msg: Message) -> list[Field]:
    return [f for f in msg.fields if f.type.is_integer]


def _undefined(f: Field) -> int | None:
    """The smallest value of the field's type (from 0 up, then down) that the
    enumeration does not define; for a bitfield, the lowest bit it does not define;
    None when it defines them all (OceanScan 5.5.10's uint8_t bitfields of 8 bits)."""
    assert f.values is not None
    t = WIRE_TYPES[f.type_name]
    used = {v.id for v in f.values.values}
    if f.is_bitfield:
        mask = 0
        for u in used:
            mask |= u
        for bit in range(t.bits):
            if not mask & (1 << bit):
                return 1 << bit
        return None
    lo, hi = t.min_value or 0, t.max_value or 0
    for v in list(range(hi + 1)) + list(range(-1, lo - 1, -1)):
        if v not in used:
            return v
    return None


def sweep(spec: Spec, kind: str, case: dict[str, Any]) -> Iterator[dict[str, Any]]:
    only = case.get("messages")
    msgs = [m for m in spec.messages if only is None or m.abbrev in only]
    if kind == "defaults":
        for m in msgs:
            yield {
                "name": f"defaults-{m.abbrev}",
                "notes": f"{m.abbrev} ({m.id}) with every field and the "
                "header at its default (0, empty, null; DUNE's header defaults)",
                "message": {"abbrev": m.abbrev},
            }
    elif kind == "int-limits":
        for m in msgs:
            for end in ("min", "max"):
                fields: dict[str, Any] = {}
                for f in _int_fields(m):
                    t = WIRE_TYPES[f.type_name]
                    fields[f.abbrev] = t.min_value if end == "min" else t.max_value
                if not fields and m.fields:
                    continue
                header = {
                    k: (0 if end == "min" else WIRE_TYPES[t].max_value)
                    for k, t, _ in HEADER_FIELDS[1:]
                }
                yield {
                    "name": f"int-{end}-{m.abbrev}",
                    "notes": f"every integer field of {m.abbrev} and of the "
                    f"header at its type's {end}imum",
                    "message": {"abbrev": m.abbrev, **header, "fields": fields},
                }
    elif kind == "enum-values":
        for m in msgs:
            for f in m.fields:
                if f.values is None or f.values.kind == "special" or not f.type.is_integer:
                    continue
                for v in f.values.values:
                    yield {
                        "name": f"enum-{m.abbrev}-{f.abbrev}-{v.abbrev}",
                        "notes": f"{m.abbrev}.{f.abbrev} = {v.abbrev} ({v.id_text})",
                        "message": {"abbrev": m.abbrev, "fields": {f.abbrev: v.id}},
                    }
                u = _undefined(f)
                if u is None:
                    continue
                yield {
                    "name": f"enum-{m.abbrev}-{f.abbrev}-undefined",
                    "notes": f"{m.abbrev}.{f.abbrev} = {u}, "
                    f"a value its {f.values.kind} does not define (kept as is)",
                    "message": {"abbrev": m.abbrev, "fields": {f.abbrev: u}},
                }
    elif kind == "imcpy-random":
        yield from _imcpy_random(spec, case, msgs)
    else:
        raise CaseError(f"unknown sweep {kind!r}")


def _imcpy_random(
    spec: Spec, case: dict[str, Any], msgs: list[Message]
) -> Iterator[dict[str, Any]]:
    """Random messages serialized by imcpy (DUNE's C++ serializer): the bytes come
    from outside the project; the JSON is what those bytes decode to."""
    import imcpy_adapter
    from randmsg import RandomMessages

    if imcpy_adapter.imcpy_md5() != spec.md5:
        raise CaseError(f"imcpy is built from spec {imcpy_adapter.imcpy_md5()}, not {spec.md5}")
    rm = RandomMessages(spec, case.get("seed", 0), imcpy_safe=True)
    for m in msgs:
        for i in range(case.get("count", 1)):
            msg = rm.message(m, i)
            yield {
                "name": f"imcpy-{m.abbrev}-{i}",
                "notes": f"random {m.abbrev} made and serialized by imcpy "
                f"(seed {case.get('seed', 0)}, #{i})",
                "bin": imcpy_adapter.serialize(spec, msg),
            }


# -- building -----------------------------------------------------------------------------


def build_file(case_file: Path) -> dict[str, bytes]:
    """relative path (under conformance/corpus/) -> file bytes for one case file."""
    doc = json.loads(case_file.read_text(encoding="utf-8"))
    spec_rel, corpus = doc["spec"], doc["corpus"]
    spec = load(spec_path(spec_rel))
    if doc.get("spec_md5", spec.md5) != spec.md5:
        raise CaseError(
            f"{case_file.name}: spec_md5 {doc['spec_md5']} is not {spec_rel}'s {spec.md5}"
        )
    codec = Codec(spec)
    out: dict[str, bytes] = {}
    built: dict[str, bytes] = {}
    names: set[str] = set()

    def expand() -> Iterator[dict[str, Any]]:
        for c in doc["cases"]:
            if "sweep" not in c:
                yield c
            elif c.get("byte_order", "little") == "little":
                yield from sweep(spec, c["sweep"], c)
            elif c["byte_order"] == "big" and c["sweep"] != "imcpy-random":
                # the sweep's messages big-endian, named big-endian-<name>
                for case in sweep(spec, c["sweep"], c):
                    yield {**case, "name": f"big-endian-{case['name']}", "byte_order": "big"}
            else:
                raise CaseError(
                    f"{case_file.name}: sweep {c['sweep']}: byte_order {c['byte_order']!r}"
                    " (a sweep of messages may be big-endian; imcpy writes little-endian)"
                )

    for case in expand():
        name = case["name"]
        if not _NAME.match(name):
            raise CaseError(f"{name!r}: a case name is letters, digits, '.', '_', '-'")
        if name in names:
            raise CaseError(f"{name}: two cases with one name")
        names.add(name)
        ident = f"{corpus}/{name}"
        head: dict[str, Any] = {"spec": spec_rel, "case": ident}
        if case.get("notes"):
            head["notes"] = case["notes"]
        order = case.get("byte_order", "little")
        try:
            if case.get("op") == "encode":  # a message the encoder must refuse
                m = _message(spec, case)
                try:
                    codec.encode(m, order)
                except CodecError as e:
                    if e.kind != case["error"]:
                        raise CaseError(
                            f"{ident}: expected {case['error']}, the reference says {e.kind}"
                        ) from e
                else:
                    raise CaseError(f"{ident}: the reference encodes it")
                vec = {
                    **head,
                    "op": "encode",
                    "byte_order": order,
                    "message": m,
                    "error": case["error"],
                }
                out[f"{corpus}/{name}.json"] = dumps(vec)
                continue
            if "error" in case:  # bytes the decoder must refuse
                if "packet" in case:
                    data = raw_packet(spec, case["packet"])
                elif "hex" in case:
                    data = bytes.fromhex(case["hex"])
                else:
                    data = built[case["from"]]
                data = mutate(spec, data, case.get("mutate", []))
                strict = bool(case.get("strict", False))
                try:
                    codec.decode(data, strict=strict)
                except CodecError as e:
                    if e.kind != case["error"]:
                        raise CaseError(
                            f"{ident}: expected {case['error']}, the reference says {e.kind}"
                        ) from e
                else:
                    raise CaseError(f"{ident}: the reference decodes it")
                vec = {**head, "op": "decode", "strict": strict, "error": case["error"]}
            else:  # a good packet
                if "bin" in case:
                    data = case["bin"]
                    m = codec.decode(data)
                else:
                    m = complete(spec, _message(spec, case))
                    data = codec.encode(m, order)
                    if codec.decode(data) != m:
                        raise CaseError(
                            f"{ident}: does not decode to itself (is every float exact?)"
                        )
                if codec.encode(m, order) != data:
                    raise CaseError(f"{ident}: the reference re-encodes it differently")
                vec = {**head, "op": "decode", "byte_order": order, "message": m}
        except (KeyError, ValueError, TypeError) as e:
            raise CaseError(f"{ident}: malformed case: {e!r}") from e
        built[name] = data
        out[f"{corpus}/{name}.bin"] = data
        out[f"{corpus}/{name}.json"] = dumps(vec)
    return out


def build_all(case_files: list[Path] | None = None) -> dict[str, bytes]:
    files: dict[str, bytes] = {}
    for cf in case_files or sorted(CASES.glob("*.json")):
        files.update(build_file(cf))
    return files


# -- reading the committed corpus ---------------------------------------------------------


def load_vectors(corpus_dir: Path) -> list[dict[str, Any]]:
    """Every vector under a corpus directory: its JSON plus "bin" (bytes or None)."""
    out = []
    for j in sorted(corpus_dir.glob("*.json")):
        v = json.loads(j.read_text(encoding="ascii"))
        b = j.with_suffix(".bin")
        v["bin"] = b.read_bytes() if b.exists() else None
        out.append(v)
    return out


def corpus_version(corpus_dir: Path) -> str:
    """16 hex digits of SHA-256 over every file of a corpus directory (names and
    bytes): two runs with the same one ran the same vectors."""
    h = hashlib.sha256()
    for p in sorted(corpus_dir.glob("*")):
        if p.is_file():
            h.update(p.name.encode() + b"\0" + p.read_bytes() + b"\0")
    return h.hexdigest()[:16]


def corpus_dir_for(spec_rel_or_abs: str | Path) -> Path | None:
    """The corpus directory whose vectors name this spec: by resolved path, else
    by the spec's MD5 (the case files record it), so a copy of the spec kept
    anywhere (an implementer's checkout, an installed imcgen) finds its corpus."""
    target = Path(spec_rel_or_abs).resolve()
    docs = [json.loads(cf.read_text(encoding="utf-8")) for cf in sorted(CASES.glob("*.json"))]
    for doc in docs:
        if spec_path(doc["spec"]) == target:
            return CORPUS / str(doc["corpus"])
    try:
        md5 = hashlib.md5(target.read_bytes()).hexdigest()
    except OSError:
        return None
    for doc in docs:
        if doc.get("spec_md5") == md5:
            return CORPUS / str(doc["corpus"])
    return None


__all__ = [
    "build_all",
    "build_file",
    "corpus_dir_for",
    "corpus_version",
    "dumps",
    "float_to_json",
    "load_vectors",
]
