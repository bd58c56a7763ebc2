"""Comparing canonical JSON messages and packets, naming the first difference.

Floats compare by exact value at their width (a testee may write 0.1 or
0.10000000149011612 for the same fp32), NaN by NaN-ness, and -0.0 differs from 0.0.
"""

from __future__ import annotations

import json
import math
import struct
from typing import Any

from imcgen.spec.model import Message, Spec
from refcodec import HEADER_KEYS, json_to_float, round_to


def first_byte_diff(a: bytes, b: bytes) -> int | None:
    """Offset of the first differing byte (the shorter length when one is a prefix); None if equal."""
    if a == b:
        return None
    for i, (x, y) in enumerate(zip(a, b)):
        if x != y:
            return i
    return min(len(a), len(b))


def _same_float(a: Any, b: Any, type_name: str) -> bool:
    x, y = json_to_float(a), json_to_float(b)
    if x is None or y is None:
        return False
    x, y = round_to(x, type_name), round_to(y, type_name)
    if math.isnan(x) or math.isnan(y):
        return math.isnan(x) and math.isnan(y)
    return struct.pack("<d", x) == struct.pack("<d", y)


def message_diff(
    spec: Spec, expected: Any, actual: Any, top: bool = True, path: str = ""
) -> str | None:
    """None when the messages are the same; else where and how they first differ."""
    if not isinstance(actual, dict) or not isinstance(expected, dict):
        return f"{path or 'message'}: expected {_short(expected)}, got {_short(actual)}"
    if actual.get("abbrev") != expected.get("abbrev"):
        return f"{path}abbrev: expected {expected.get('abbrev')!r}, got {actual.get('abbrev')!r}"
    msg: Message = spec.by_abbrev[expected["abbrev"]]
    allowed = {"abbrev", "fields"} | ({"extra", *HEADER_KEYS} if top else set())
    for k in actual:
        if k not in allowed:
            return f"{path}{k}: unexpected key"
    if top:
        for k in HEADER_KEYS:
            if k not in actual:
                return f"{path}{k}: missing"
            if k == "timestamp":
                if not _same_float(expected[k], actual[k], "fp64_t"):
                    return f"{path}timestamp: expected {expected[k]!r}, got {actual[k]!r}"
            elif type(actual[k]) is not int or actual[k] != expected[k]:
                return f"{path}{k}: expected {expected[k]!r}, got {actual[k]!r}"
        if expected.get("extra", "") != actual.get("extra", ""):
            return f"{path}extra: expected {expected.get('extra', '')!r}, got {actual.get('extra', '')!r}"
        if "extra" in actual and actual["extra"] == "":
            return f"{path}extra: present but empty (omit it)"
    ef, af = expected.get("fields", {}), actual.get("fields")
    if not isinstance(af, dict):
        return f"{path}fields: expected an object, got {_short(af)}"
    for k in af:
        if k not in ef:
            return f"{path}fields.{k}: unexpected key"
    for f in msg.fields:
        where = f"{path}fields.{f.abbrev}"
        if f.abbrev not in af:
            return f"{where}: missing"
        e, a = ef[f.abbrev], af[f.abbrev]
        kind = f.type.kind
        if kind == "int":
            if type(a) is not int or a != e:
                return f"{where}: expected {e!r}, got {_short(a)}"
        elif kind == "float":
            if not _same_float(e, a, f.type_name):
                return f"{where}: expected {e!r}, got {_short(a)}"
        elif kind in ("plaintext", "rawdata"):
            if a != e:
                return f"{where}: expected {_short(e)}, got {_short(a)}"
        elif kind == "message":
            if e is None or a is None:
                if e is not a:
                    return f"{where}: expected {_short(e)}, got {_short(a)}"
            else:
                d = message_diff(spec, e, a, False, where + ".")
                if d:
                    return d
        else:
            if not isinstance(a, list) or len(a) != len(e):
                return f"{where}: expected a list of {len(e)}, got {_short(a)}"
            for i, (ee, aa) in enumerate(zip(e, a)):
                if ee is None or aa is None:
                    if ee is not aa:
                        return f"{where}[{i}]: expected {_short(ee)}, got {_short(aa)}"
                    continue
                d = message_diff(spec, ee, aa, False, f"{where}[{i}].")
                if d:
                    return d
    return None


def _short(v: Any) -> str:
    r = repr(v)
    return r if len(r) <= 60 else r[:57] + "..."


def _float_form(v: Any, type_name: str) -> float | str:
    x = json_to_float(v)
    if x is None:
        raise ValueError(f"{v!r} is not a float")
    x = round_to(x, type_name)
    if math.isnan(x):
        return "NaN"
    if math.isinf(x):
        return "Infinity" if x > 0 else "-Infinity"
    return x


def _canonical(spec: Spec, m: dict[str, Any], top: bool) -> dict[str, Any]:
    msg: Message = spec.by_abbrev[m["abbrev"]]
    out: dict[str, Any] = {"abbrev": m["abbrev"]}
    if top:
        for k in HEADER_KEYS:
            out[k] = _float_form(m[k], "fp64_t") if k == "timestamp" else m[k]
    given = m.get("fields", {})
    fields: dict[str, Any] = {}
    for f in msg.fields:
        v = given[f.abbrev]
        kind = f.type.kind
        if kind == "float":
            v = _float_form(v, f.type_name)
        elif kind == "message":
            v = None if v is None else _canonical(spec, v, False)
        elif kind not in ("int", "plaintext", "rawdata"):
            v = [None if e is None else _canonical(spec, e, False) for e in v]
        fields[f.abbrev] = v
    out["fields"] = fields
    if top and m.get("extra"):
        out["extra"] = m["extra"]
    return out


def canonical_text(spec: Spec, message: dict[str, Any]) -> str:
    """The one canonical JSON text of a message (ARCHITECTURE.md), the reference every
    testee's "json" is compared with byte for byte: compact, keys in the order abbrev,
    timestamp, src, src_ent, dst, dst_ent, fields (in spec order), extra; floats at their
    width as Python's repr writes them; every code point past U+007E escaped."""
    return json.dumps(_canonical(spec, message, True), separators=(",", ":"), ensure_ascii=True)


def text_diff(want: str, got: Any) -> str:
    """'' when got is the text want; else where they first differ."""
    if not isinstance(got, str):
        return f"json: expected a string, got {_short(got)}"
    if got == want:
        return ""
    at = next((i for i, (a, b) in enumerate(zip(want, got)) if a != b), min(len(want), len(got)))
    return f"json text differs at {at}: got {got[max(0, at - 20) : at + 20]!r}, want {want[max(0, at - 20) : at + 20]!r}"
