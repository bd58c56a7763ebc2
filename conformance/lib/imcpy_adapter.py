"""Canonical JSON -> imcpy (DUNE's serializer, IMC 5.4.30) objects and packets.

imcpy's traits, handled here: it lower-cases capitalised field names (camId is
`camid`), takes plaintext as a Python str and writes it as UTF-8 (so only plaintext
whose bytes are valid UTF-8 can go through it), has no way to hold a null element
in a message-list, drops leftover payload bytes (`extra`), and raises TypeError when
reading some Boolean-enum fields back (we never read fields back: we only
serialize). Anything it cannot express raises Unsupported with the reason, so
callers can count what they skipped.
"""

from __future__ import annotations

from typing import Any

from imcgen.spec.model import Spec
from refcodec import HEADER_KEYS, json_to_float


class Unsupported(Exception):
    """The message cannot be expressed as an imcpy object (the reason says why)."""


def available() -> bool:
    try:
        import imcpy  # type: ignore[import-untyped]  # noqa: F401
    except ImportError:
        return False
    return True


def imcpy_md5() -> str:
    import imcpy

    return str(imcpy.constants.MD5)


def to_imcpy(spec: Spec, m: dict[str, Any], top: bool = True) -> Any:
    import imcpy

    cls = getattr(imcpy, m["abbrev"], None)
    if cls is None:
        raise Unsupported(f"imcpy has no {m['abbrev']}")
    obj = cls()
    if top:
        for k in HEADER_KEYS:
            if k in m:
                v = m[k]
                setattr(obj, k, json_to_float(v) if k == "timestamp" else v)
    msg = spec.by_abbrev[m["abbrev"]]
    given = m.get("fields", {})
    for f in msg.fields:
        if f.abbrev not in given:
            continue
        v = given[f.abbrev]
        name = f.abbrev.lower()
        kind = f.type.kind
        if kind == "int":
            setattr(obj, name, v)
        elif kind == "float":
            setattr(obj, name, json_to_float(v))
        elif kind == "plaintext":
            raw = v.encode("latin-1")
            try:
                text = raw.decode("utf-8")
            except UnicodeDecodeError:
                raise Unsupported("plaintext not valid UTF-8") from None
            setattr(obj, name, text)
        elif kind == "rawdata":
            setattr(obj, name, bytes.fromhex(v))
        elif kind == "message":
            if v is not None:
                setattr(obj, name, to_imcpy(spec, v, top=False))
        else:
            lst = getattr(obj, name)
            for e in v:
                if e is None:
                    raise Unsupported("null element in a message-list")
                lst.append(to_imcpy(spec, e, top=False))
    return obj


def serialize(spec: Spec, m: dict[str, Any]) -> bytes:
    """imcpy's packet for m (little-endian; `extra` is dropped, as imcpy drops it)."""
    import imcpy

    return bytes(imcpy.Packet.serialize(to_imcpy(spec, m)))


def _layout(spec: Spec, abbrev: str) -> tuple[object, ...] | None:
    msg = spec.by_abbrev.get(abbrev)
    if msg is None:
        return None
    return (msg.id, tuple((f.abbrev, f.type_name, f.allowed) for f in msg.fields))


def same_layout(spec: Spec, imcpy_spec: Spec, m: dict[str, Any], any_sync: bool = False) -> bool:
    """Whether m, a message of `spec`, means the same bytes in imcpy's spec
    (IMC 5.4.30): the specs have one sync number (any_sync: or not, for a caller that
    compares the packets past the sync and before the CRC, as for IMC 5.5's 0xFE55),
    and it and every message inside it have the same id and fields there."""
    if spec.sync != imcpy_spec.sync and not any_sync:
        return False
    if _layout(spec, m["abbrev"]) != _layout(imcpy_spec, m["abbrev"]):
        return False
    msg = spec.by_abbrev[m["abbrev"]]
    for f in msg.fields:
        v = m.get("fields", {}).get(f.abbrev)
        inner = [v] if f.type.kind == "message" else v if f.type.kind == "message-list" else []
        for e in inner or []:
            if e is not None and not same_layout(spec, imcpy_spec, e, any_sync):
                return False
    return True
