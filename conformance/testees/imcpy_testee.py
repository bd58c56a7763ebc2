#!/usr/bin/env python3
"""The testee adapter of DUNE's codec, through the `imcpy` wheel (IMC 5.4.30).

    imcpy_testee.py --spec PATH

Speaks the JSON-lines testee protocol (conformance/README.md) by calling imcpy:
decode is imcpy.Packet.deserialize, then the fields read back into canonical
JSON; encode builds the imcpy object (lib/imcpy_adapter.py) and calls
imcpy.Packet.serialize. The spec (imcpy's own IMC 5.4.30) says only which
attribute holds which field and how to spell its value in JSON.

What imcpy has no API for is answered `unsupported` (the runner counts it as
not applicable): strict decoding, big-endian encoding, leftover payload bytes
to write (`extra`), plaintext that is not UTF-8 and null list elements to write.
DUNE's error messages map to the protocol's error kinds by their text (below);
anything else is `internal`.
"""

from __future__ import annotations

import argparse
import json
import struct
import sys
from pathlib import Path
from typing import Any

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE.parent / "lib"))

import imcpy  # type: ignore[import-untyped]
import imcpy_adapter
from imcgen.spec import load
from imcgen.spec.model import Message, Spec
from refcodec import float_to_json

#: DUNE's exception texts -> error kinds ("buffer is too short" is framing or
#: payload: see _decode_error)
KINDS = (
    ("invalid synchronization number", "bad_sync"),
    ("invalid CRC", "bad_crc"),
    ("invalid message identification number", "unknown_message"),
)


def _unsupported(why: str) -> dict[str, Any]:
    return {"ok": False, "error": "unsupported", "detail": why}


def _error(kind: str, detail: str) -> dict[str, Any]:
    return {"ok": False, "error": kind, "detail": detail}


def _size_and_id(buf: bytes) -> tuple[int, int] | None:
    if len(buf) < 6:
        return None
    order = "<H" if buf[:2] == b"\x54\xfe" else ">H"
    return struct.unpack(order, buf[4:6])[0], struct.unpack(order, buf[2:4])[0]


def _decode_error(buf: bytes, text: str) -> dict[str, Any]:
    head = _size_and_id(buf)
    for needle, kind in KINDS:
        if needle in text:
            if kind == "unknown_message" and head is not None:
                # DUNE says the same for an inline id; the id in its text tells which
                named = text.rsplit(":", 1)[-1].strip()
                if named.isdigit() and int(named) != head[1]:
                    return _error("bad_inline", text)
            return _error(kind, text)
    if "too short" in text:
        # the same text for a cut packet and a payload field that runs past the
        # payload: which one it is, the packet's own size field says
        if head is not None and len(buf) >= 22 + head[0]:
            return _error("bad_payload", text)
        return _error("truncated", text)
    if "inline" in text or "message" in text:
        return _error("bad_inline", text)
    return _error("internal", text)


def _value(spec: Spec, f: Any, v: Any) -> Any:
    kind = f.type.kind
    if kind == "int":
        return int(v)
    if kind == "float":
        return float_to_json(float(v))
    if kind == "plaintext":
        return str(v).encode("utf-8").decode("latin-1")
    if kind == "rawdata":
        return bytes(v).hex()
    if kind == "message":
        return None if v is None else _inline(spec, v)
    return [None if e is None else _inline(spec, e) for e in v]


class Unreadable(Exception):
    """imcpy raised reading a field of its own object back."""


def _get(msg: Message, obj: Any, name: str) -> Any:
    try:
        return getattr(obj, name)
    except TypeError as e:
        # pybind11: "Unable to convert function return value to a Python type!
        # The signature was (arg0: _imcpy.Sample) -> DUNE::IMC::Boolean"
        returns = str(e).rsplit("->", 1)[-1].strip() if "->" in str(e) else str(e)[:60]
        raise Unreadable(f"imcpy cannot read {msg.abbrev}.{name} back (returns {returns})") from e


def _fields(spec: Spec, msg: Message, obj: Any) -> dict[str, Any]:
    return {f.abbrev: _value(spec, f, _get(msg, obj, f.abbrev.lower())) for f in msg.fields}


def _inline(spec: Spec, obj: Any) -> dict[str, Any]:
    msg = spec.by_id[int(obj.msg_id)]
    return {"abbrev": msg.abbrev, "fields": _fields(spec, msg, obj)}


def to_json(spec: Spec, obj: Any) -> dict[str, Any]:
    msg = spec.by_id[int(obj.msg_id)]
    return {
        "abbrev": msg.abbrev,
        "timestamp": float_to_json(float(obj.timestamp)),
        "src": int(obj.src),
        "src_ent": int(obj.src_ent),
        "dst": int(obj.dst),
        "dst_ent": int(obj.dst_ent),
        "fields": _fields(spec, msg, obj),
    }


def _has_null_element(spec: Spec, m: Any) -> bool:
    if not isinstance(m, dict) or m.get("abbrev") not in spec.by_abbrev:
        return False
    for f in spec.by_abbrev[m["abbrev"]].fields:
        v = m.get("fields", {}).get(f.abbrev) if isinstance(m.get("fields"), dict) else None
        if f.type.kind == "message" and _has_null_element(spec, v):
            return True
        if (
            f.type.kind == "message-list"
            and isinstance(v, list)
            and any(e is None or _has_null_element(spec, e) for e in v)
        ):
            return True
    return False


def _unknown_key(spec: Spec, m: Any, top: bool) -> str:
    """A key canonical JSON does not have ('' if none): the adapter's part, since
    imcpy would take `camid` for `camId` (its attributes are lower-cased)."""
    if not isinstance(m, dict):
        return ""
    allowed = {"abbrev", "fields"} | (
        {"extra", "timestamp", "src", "src_ent", "dst", "dst_ent"} if top else set()
    )
    for k in m:
        if k not in allowed:
            return f"unknown key {k!r}"
    msg = spec.by_abbrev.get(m.get("abbrev", ""))
    fields = m.get("fields", {})
    if msg is None or not isinstance(fields, dict):
        return ""
    names = {f.abbrev: f for f in msg.fields}
    for k, v in fields.items():
        if k not in names:
            return f"{msg.abbrev} has no field {k!r}"
        inner = (
            [v]
            if names[k].type.kind == "message"
            else v
            if names[k].type.kind == "message-list"
            else []
        )
        for e in inner if isinstance(inner, list) else []:
            why = _unknown_key(spec, e, False)
            if why:
                return why
    return ""


def handle(spec: Spec, req: Any) -> dict[str, Any]:
    if not isinstance(req, dict):
        return _error("bad_value", "a request must be a JSON object")
    op = req.get("op")
    if op == "info":
        return {
            "ok": True,
            "backend": "imcpy",
            "spec_md5": str(imcpy.constants.MD5),
            "messages": len(spec.messages),
        }
    if op == "decode":
        if req.get("strict"):
            return _unsupported("imcpy has no strict decoding (it drops leftover payload bytes)")
        try:
            buf = bytes.fromhex(req["hex"])
        except (KeyError, TypeError, ValueError):
            return _error("bad_value", "decode needs 'hex' (a hex string)")
        try:
            obj = imcpy.Packet.deserialize(buf)
        except RuntimeError as e:
            return _decode_error(buf, str(e))
        try:
            return {"ok": True, "message": to_json(spec, obj)}
        except Unreadable as e:
            return _error("internal", str(e))
    if op == "encode":
        m = req.get("message")
        order = req.get("byte_order", "little")
        if order == "big":
            return _unsupported("imcpy writes little-endian only")
        if order != "little":
            return _error("bad_value", "'byte_order' must be 'little' or 'big'")
        if isinstance(m, dict) and "extra" in m:
            return _unsupported("imcpy cannot write leftover payload bytes ('extra')")
        if _has_null_element(spec, m):
            return _unsupported("imcpy cannot hold a null element in a message-list")
        if not isinstance(m, dict) or not isinstance(m.get("abbrev"), str):
            return _error("bad_value", "encode needs 'message' with an 'abbrev'")
        if m["abbrev"] not in spec.by_abbrev:
            return _error("unknown_message", f"no message {m['abbrev']!r}")
        unknown = _unknown_key(spec, m, True)
        if unknown:
            return _error("bad_value", unknown)
        try:
            return {"ok": True, "hex": imcpy_adapter.serialize(spec, m).hex()}
        except imcpy_adapter.Unsupported as e:
            return _unsupported(str(e))
        except RuntimeError as e:
            if "Failed to cast" in str(e):  # an inline message of a type the field refuses
                return _error("bad_inline", str(e))
            return _error("internal", f"RuntimeError: {e}")
        except TypeError as e:
            return _error("out_of_range", str(e).splitlines()[0])
        except (KeyError, AttributeError, ValueError) as e:
            return _error("bad_value", f"{type(e).__name__}: {e}")
        except Exception as e:  # noqa: BLE001
            return _error("internal", f"{type(e).__name__}: {e}")
    if op == "frame":
        return _unsupported("imcpy has no framer over a byte stream in chunks")
    if op == "describe":
        return _unsupported("imcpy exposes no per-message constants to describe")
    return _error("bad_value", f"unknown op {op!r}")


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--spec", required=True, type=Path, help="imcpy's spec (IMC 5.4.30)")
    args = ap.parse_args()
    spec = load(args.spec)
    for line in sys.stdin.buffer:
        try:
            req = json.loads(line)
        except ValueError as e:
            reply = _error("bad_value", f"not a JSON request: {e}")
        else:
            try:
                reply = handle(spec, req)
            except Exception as e:  # noqa: BLE001 - a bug here: report it, keep serving
                reply = _error("internal", f"{type(e).__name__}: {e}")
        sys.stdout.write(json.dumps(reply, allow_nan=False, separators=(",", ":")) + "\n")
        sys.stdout.flush()
    return 0


if __name__ == "__main__":
    sys.exit(main())
