"""The conformance suite's reference codec: canonical JSON <-> IMC packets, driven
by the model (`imcgen.model.Spec`), written straight from the wire rules of
ARCHITECTURE.md. It builds the corpus and is the yardstick the random phase of the
runner compares every backend (and imcpy) against.

It is deliberately plain and slow: no generated code, no caching beyond the model.
"""

from __future__ import annotations

import math
import struct
from typing import Any

from imcgen.spec.model import (
    DEFAULT_MAX_DEPTH,
    FOOTER_SIZE,
    HEADER_SIZE,
    MAX_PACKET_SIZE,
    NULL_MESSAGE_ID,
    Field,
    Message,
    Spec,
)

#: struct codes of the fixed-size wire types
FORMATS = {
    "int8_t": "b",
    "uint8_t": "B",
    "int16_t": "h",
    "uint16_t": "H",
    "int32_t": "i",
    "uint32_t": "I",
    "int64_t": "q",
    "fp32_t": "f",
    "fp64_t": "d",
}

#: header fields after sync/mgid/size, with DUNE's defaults (a header never set)
HEADER_FIELDS = (
    ("timestamp", "fp64_t", -1.0),
    ("src", "uint16_t", 0xFFFF),
    ("src_ent", "uint8_t", 0xFF),
    ("dst", "uint16_t", 0xFFFF),
    ("dst_ent", "uint8_t", 0xFF),
)
HEADER_KEYS = tuple(k for k, _, _ in HEADER_FIELDS)
TOP_KEYS = frozenset(("abbrev", "fields", "extra", *HEADER_KEYS))
INLINE_KEYS = frozenset(("abbrev", "fields"))

DECODE_KINDS = (
    "bad_sync",
    "truncated",
    "bad_crc",
    "unknown_message",
    "bad_payload",
    "bad_inline",
    "too_deep",
)
ENCODE_KINDS = ("out_of_range", "too_long", "bad_inline", "unknown_message", "bad_value")
ERROR_KINDS = tuple(dict.fromkeys(DECODE_KINDS + ENCODE_KINDS))


class CodecError(Exception):
    """A decode or encode failure of one of the closed set of error kinds."""

    def __init__(self, kind: str, detail: str) -> None:
        assert kind in ERROR_KINDS or kind == "too_deep", kind
        super().__init__(f"{kind}: {detail}")
        self.kind = kind
        self.detail = detail


# -- CRC-16/ARC ------------------------------------------------------------------


def _crc_table() -> tuple[int, ...]:
    table = []
    for i in range(256):
        c = i
        for _ in range(8):
            c = (c >> 1) ^ 0xA001 if c & 1 else c >> 1
        table.append(c)
    return tuple(table)


_CRC_TABLE = _crc_table()


def crc16(data: bytes, crc: int = 0) -> int:
    """CRC-16/ARC: poly 0x8005 reflected, init 0, no final xor. crc16(b"123456789") == 0xBB3D."""
    for b in data:
        crc = (crc >> 8) ^ _CRC_TABLE[(crc ^ b) & 0xFF]
    return crc


# -- canonical float values --------------------------------------------------------


def float_to_json(x: float) -> float | str:
    if math.isnan(x):
        return "NaN"
    if math.isinf(x):
        return "Infinity" if x > 0 else "-Infinity"
    return x


def json_to_float(v: Any) -> float | None:
    """A canonical float value (number or "NaN"/"Infinity"/"-Infinity") as a Python
    float; None when it is not one."""
    if isinstance(v, bool):
        return None
    if isinstance(v, (int, float)):
        return float(v)
    if v == "NaN":
        return math.nan
    if v == "Infinity":
        return math.inf
    if v == "-Infinity":
        return -math.inf
    return None


def round_to(x: float, type_name: str) -> float:
    """x as the nearest value of that float width (fp32 rounds; fp64 is as is)."""
    if type_name == "fp32_t" and math.isfinite(x):
        return float(struct.unpack("<f", struct.pack("<f", x))[0])
    return x


# -- decoding ----------------------------------------------------------------------


class _Reader:
    def __init__(self, buf: bytes, start: int, end: int, order: str) -> None:
        self.buf = buf
        self.pos = start
        self.end = end
        self.order = order

    def take(self, n: int, what: str) -> bytes:
        if self.pos + n > self.end:
            raise CodecError(
                "bad_payload",
                f"{what} needs {n} bytes at payload offset {self.pos - HEADER_SIZE}, "
                f"{self.end - self.pos} left",
            )
        b = self.buf[self.pos : self.pos + n]
        self.pos += n
        return b

    def scalar(self, type_name: str, what: str) -> Any:
        fmt = FORMATS[type_name]
        return struct.unpack(self.order + fmt, self.take(struct.calcsize(fmt), what))[0]


class Codec:
    """Encode and decode canonical JSON messages for one spec."""

    def __init__(self, spec: Spec, max_depth: int = DEFAULT_MAX_DEPTH) -> None:
        self.spec = spec
        self.max_depth = max_depth

    # decode ------------------------------------------------------------------

    def decode(self, buf: bytes, strict: bool = False) -> dict[str, Any]:
        if len(buf) < 2:
            raise CodecError("truncated", f"{len(buf)} bytes, shorter than the sync number")
        sync = struct.unpack("<H", buf[:2])[0]
        if sync == self.spec.sync:  # the spec's sync number, written little-endian
            order = "<"
        elif sync == self.spec.sync_swapped:
            order = ">"
        else:
            raise CodecError(
                "bad_sync",
                f"sync is {buf[:2].hex()}, the spec's is 0x{self.spec.sync:04X} in either order",
            )
        if len(buf) < HEADER_SIZE:
            raise CodecError(
                "truncated", f"{len(buf)} bytes, shorter than the {HEADER_SIZE}-byte header"
            )
        mgid, size, timestamp, src, src_ent, dst, dst_ent = struct.unpack(
            order + "HHdHBHB", buf[2:HEADER_SIZE]
        )
        total = HEADER_SIZE + size + FOOTER_SIZE
        if len(buf) < total:
            raise CodecError("truncated", f"{len(buf)} bytes, the header says {total}")
        want = crc16(buf[: HEADER_SIZE + size])
        got = struct.unpack(order + "H", buf[HEADER_SIZE + size : total])[0]
        if want != got:
            raise CodecError("bad_crc", f"CRC is {got:#06x}, the bytes give {want:#06x}")
        msg = self.spec.by_id.get(mgid)
        if msg is None:
            raise CodecError("unknown_message", f"message id {mgid} is not in the spec")
        r = _Reader(buf, HEADER_SIZE, HEADER_SIZE + size, order)
        fields = self._fields(r, msg, 1)
        out: dict[str, Any] = {
            "abbrev": msg.abbrev,
            "timestamp": float_to_json(timestamp),
            "src": src,
            "src_ent": src_ent,
            "dst": dst,
            "dst_ent": dst_ent,
            "fields": fields,
        }
        if r.pos < r.end:
            if strict:
                raise CodecError(
                    "bad_payload", f"{r.end - r.pos} bytes left after the last field (strict)"
                )
            out["extra"] = buf[r.pos : r.end].hex()
        return out

    def _fields(self, r: _Reader, msg: Message, depth: int) -> dict[str, Any]:
        out: dict[str, Any] = {}
        for f in msg.fields:
            out[f.abbrev] = self._field(r, msg, f, depth)
        return out

    def _field(self, r: _Reader, msg: Message, f: Field, depth: int) -> Any:
        what = f"{msg.abbrev}.{f.abbrev}"
        kind = f.type.kind
        if kind == "int":
            return r.scalar(f.type_name, what)
        if kind == "float":
            return float_to_json(r.scalar(f.type_name, what))
        if kind in ("plaintext", "rawdata"):
            n = r.scalar("uint16_t", what + " length")
            data = r.take(n, what)
            return data.decode("latin-1") if kind == "plaintext" else data.hex()
        if kind == "message":
            return self._inline(r, f, what, depth)
        if kind == "message-list":
            count = r.scalar("uint16_t", what + " count")
            if 2 * count > r.end - r.pos:  # each element takes at least its 2-byte id
                raise CodecError(
                    "bad_payload",
                    f"{what}: {count} elements cannot fit in the {r.end - r.pos} bytes left",
                )
            return [self._inline(r, f, f"{what}[{i}]", depth) for i in range(count)]
        raise AssertionError(f"unknown wire type {f.type_name}")

    def _inline(self, r: _Reader, f: Field, what: str, depth: int) -> Any:
        ident = r.scalar("uint16_t", what + " id")
        if ident == NULL_MESSAGE_ID:
            return None
        inner = self.spec.by_id.get(ident)
        if inner is None:
            raise CodecError("bad_inline", f"{what}: inline id {ident} is not in the spec")
        if f.allowed is not None and inner.abbrev not in f.allowed:
            raise CodecError("bad_inline", f"{what}: {inner.abbrev} is not allowed here")
        if depth + 1 > self.max_depth:
            raise CodecError("too_deep", f"{what}: nesting deeper than {self.max_depth}")
        return {"abbrev": inner.abbrev, "fields": self._fields(r, inner, depth + 1)}

    # encode ------------------------------------------------------------------

    def encode(self, m: Any, byte_order: str = "little") -> bytes:
        if byte_order not in ("little", "big"):
            raise CodecError("bad_value", f"byte_order {byte_order!r}")
        order = "<" if byte_order == "little" else ">"
        if not isinstance(m, dict):
            raise CodecError("bad_value", "a message must be a JSON object")
        abbrev = m.get("abbrev")
        if not isinstance(abbrev, str):
            raise CodecError("bad_value", "a message needs a string 'abbrev'")
        msg = self.spec.by_abbrev.get(abbrev)
        if msg is None:
            raise CodecError("unknown_message", f"{abbrev!r} is not in the spec")
        for k in m:
            if k not in TOP_KEYS:
                raise CodecError("bad_value", f"unknown key {k!r}")
        head = []
        for key, type_name, default in HEADER_FIELDS:
            head.append(self._scalar_value(m.get(key, default), type_name, key))
        parts: list[bytes] = []
        self._encode_fields(parts, order, msg, m.get("fields", {}), 1)
        extra = m.get("extra", "")
        parts.append(_hex(extra, "extra"))
        payload = b"".join(parts)
        if HEADER_SIZE + len(payload) + FOOTER_SIZE > MAX_PACKET_SIZE:
            raise CodecError(
                "too_long", f"the packet would be {HEADER_SIZE + len(payload) + FOOTER_SIZE} bytes"
            )
        header = struct.pack(order + "HHHdHBHB", self.spec.sync, msg.id, len(payload), *head)
        body = header + payload
        return body + struct.pack(order + "H", crc16(body))

    def _encode_fields(
        self, parts: list[bytes], order: str, msg: Message, fields: Any, depth: int
    ) -> None:
        if not isinstance(fields, dict):
            raise CodecError("bad_value", f"{msg.abbrev}: 'fields' must be a JSON object")
        known = {f.abbrev for f in msg.fields}
        for k in fields:
            if k not in known:
                raise CodecError("bad_value", f"{msg.abbrev} has no field {k!r}")
        for f in msg.fields:
            self._encode_field(parts, order, msg, f, fields.get(f.abbrev), depth)

    def _scalar_value(self, v: Any, type_name: str, what: str) -> Any:
        t = FORMATS[type_name]
        if type_name in ("fp32_t", "fp64_t"):
            x = json_to_float(v)
            if x is None:
                raise CodecError("bad_value", f"{what}: {v!r} is not a number")
            if type_name == "fp32_t" and math.isfinite(x):
                try:
                    struct.pack("<f", x)
                except OverflowError:
                    raise CodecError("out_of_range", f"{what}: {v!r} is beyond fp32") from None
            return x
        if isinstance(v, bool) or not isinstance(v, int):
            raise CodecError("bad_value", f"{what}: {v!r} is not an integer")
        bits = struct.calcsize(t) * 8
        lo, hi = (
            (-(1 << (bits - 1)), (1 << (bits - 1)) - 1) if t.islower() else (0, (1 << bits) - 1)
        )
        if not lo <= v <= hi:
            raise CodecError("out_of_range", f"{what}: {v} is outside {type_name}")
        return v

    def _encode_field(
        self, parts: list[bytes], order: str, msg: Message, f: Field, v: Any, depth: int
    ) -> None:
        what = f"{msg.abbrev}.{f.abbrev}"
        kind = f.type.kind
        if kind in ("int", "float"):
            if v is None:
                v = 0
            parts.append(
                struct.pack(order + FORMATS[f.type_name], self._scalar_value(v, f.type_name, what))
            )
        elif kind == "plaintext":
            if v is None:
                v = ""
            if not isinstance(v, str):
                raise CodecError("bad_value", f"{what}: plaintext must be a string")
            try:
                data = v.encode("latin-1")
            except UnicodeEncodeError:
                raise CodecError("bad_value", f"{what}: a character above U+00FF") from None
            parts.append(self._length(order, data, what))
        elif kind == "rawdata":
            data = _hex("" if v is None else v, what)
            parts.append(self._length(order, data, what))
        elif kind == "message":
            self._encode_inline(parts, order, f, v, what, depth)
        elif kind == "message-list":
            if v is None:
                v = []
            if not isinstance(v, list):
                raise CodecError("bad_value", f"{what}: a message-list must be a JSON array")
            if len(v) > 0xFFFF:
                raise CodecError("too_long", f"{what}: {len(v)} elements")
            parts.append(struct.pack(order + "H", len(v)))
            for i, e in enumerate(v):
                self._encode_inline(parts, order, f, e, f"{what}[{i}]", depth)
        else:
            raise AssertionError(f"unknown wire type {f.type_name}")

    @staticmethod
    def _length(order: str, data: bytes, what: str) -> bytes:
        if len(data) > 0xFFFF:
            raise CodecError("too_long", f"{what}: {len(data)} bytes")
        return struct.pack(order + "H", len(data)) + data

    def _encode_inline(
        self, parts: list[bytes], order: str, f: Field, v: Any, what: str, depth: int
    ) -> None:
        if v is None:
            parts.append(struct.pack(order + "H", NULL_MESSAGE_ID))
            return
        if not isinstance(v, dict):
            raise CodecError(
                "bad_value", f"{what}: an inline message must be a JSON object or null"
            )
        for k in v:
            if k not in INLINE_KEYS:
                raise CodecError("bad_value", f"{what}: unknown key {k!r} in an inline message")
        abbrev = v.get("abbrev")
        if not isinstance(abbrev, str):
            raise CodecError("bad_value", f"{what}: an inline message needs a string 'abbrev'")
        inner = self.spec.by_abbrev.get(abbrev)
        if inner is None:
            raise CodecError("bad_inline", f"{what}: {abbrev!r} is not in the spec")
        if f.allowed is not None and abbrev not in f.allowed:
            raise CodecError("bad_inline", f"{what}: {abbrev} is not allowed here")
        if depth + 1 > self.max_depth:
            raise CodecError("too_deep", f"{what}: nesting deeper than {self.max_depth}")
        parts.append(struct.pack(order + "H", inner.id))
        self._encode_fields(parts, order, inner, v.get("fields", {}), depth + 1)


def _hex(v: Any, what: str) -> bytes:
    if not isinstance(v, str):
        raise CodecError("bad_value", f"{what}: must be a hex string")
    try:
        return bytes.fromhex(v)
    except ValueError:
        raise CodecError("bad_value", f"{what}: {v[:20]!r} is not hex") from None


def complete(spec: Spec, m: dict[str, Any], top: bool = True) -> dict[str, Any]:
    """The message with every header value and field spelled out (defaults filled
    in), in the canonical key order. Assumes m encodes."""
    msg = spec.by_abbrev[m["abbrev"]]
    out: dict[str, Any] = {"abbrev": msg.abbrev}
    if top:
        for key, _, default in HEADER_FIELDS:
            out[key] = m.get(key, default)
        ts = json_to_float(out["timestamp"])
        assert ts is not None
        out["timestamp"] = float_to_json(ts)
    given = m.get("fields", {})
    fields: dict[str, Any] = {}
    for f in msg.fields:
        v = given.get(f.abbrev)
        kind = f.type.kind
        if kind in ("int", "float"):
            v = 0 if v is None else v
            if kind == "float":
                x = json_to_float(v)
                assert x is not None
                v = float_to_json(round_to(x, f.type_name))
        elif kind in ("plaintext", "rawdata"):
            v = "" if v is None else v
        elif kind == "message":
            v = None if v is None else complete(spec, v, top=False)
        else:
            v = [None if e is None else complete(spec, e, top=False) for e in (v or [])]
        fields[f.abbrev] = v
    out["fields"] = fields
    if top and m.get("extra"):
        out["extra"] = m["extra"]
    return out
