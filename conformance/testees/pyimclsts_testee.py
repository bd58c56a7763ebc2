#!/usr/bin/env python3
"""The testee adapter of pyimclsts (LSTS's pure-Python IMC library, PyPI).

    pyimclsts_testee.py --spec PATH [--cache DIR]

Generates pyimclsts's bindings for the spec with its own generator
(`python -m pyimclsts.extract`, run in a cache folder holding the spec as
IMC.xml; pyimclsts then imports them from its working folder as
`pyimc_generated`), and speaks the JSON-lines testee protocol
(conformance/README.md) over them:

- decode frames the packet as pyimclsts's own stream reader does (sync in
  either byte order, the size field, core.CRC16IMB over header and payload),
  then calls pyimclsts.network.unpack(packet, fast_mode=True), the call its
  message bus makes for every packet it receives;
- encode builds the message with its class's constructor (the fields it is
  given, canonical defaults for the rest), sets its header and calls
  message.pack(is_big_endian=...).

pyimclsts has no strict decoding: a strict request is answered `unsupported`
(not applicable). Its exceptions map to error kinds below; anything else is
`internal`.
"""

from __future__ import annotations

import argparse
import hashlib
import json
import os
import shutil
import struct
import subprocess
import sys
from importlib.metadata import version
from pathlib import Path
from typing import Any

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE.parent / "lib"))

from imcgen.spec import load
from imcgen.spec.model import Field, Message, Spec
from refcodec import HEADER_FIELDS, float_to_json, json_to_float

#: header keys -> DUNE's defaults (canonical JSON's rule for a missing header value)
HEADER_DEFAULTS = {k: d for k, _, d in HEADER_FIELDS}


def _error(kind: str, detail: str) -> dict[str, Any]:
    return {"ok": False, "error": kind, "detail": detail}


def cache_root() -> Path:
    env = os.environ.get("IMCGEN_CACHE")
    if env:
        return Path(env) / "pyimclsts"
    repo = HERE.parents[1]
    if (repo / "generator").is_dir():  # a checkout: beside the testees' own cache
        return repo / ".cache" / "pyimclsts"
    return Path.home() / ".cache" / "imcgen" / "pyimclsts"  # an installed imcgen


def generate(spec_path: Path, cache: Path) -> Path:
    """pyimclsts's bindings for the spec, made once per spec and pyimclsts version."""
    md5 = hashlib.md5(spec_path.read_bytes()).hexdigest()
    folder = cache / f"{md5}-{version('pyimclsts')}"
    done = folder / "pyimc_generated" / "__init__.py"
    if done.is_file():
        return folder
    tmp = cache / f"{folder.name}.{os.getpid()}.tmp"
    shutil.rmtree(tmp, ignore_errors=True)
    tmp.mkdir(parents=True)
    # the generator reads IMC.xml from its working folder (and downloads one if
    # there is none: there always is one here)
    shutil.copy(spec_path, tmp / "IMC.xml")
    proc = subprocess.run(
        [sys.executable, "-m", "pyimclsts.extract"],
        cwd=tmp,
        stdout=sys.stderr,
        stderr=sys.stderr,
        stdin=subprocess.DEVNULL,
        check=False,
    )
    if proc.returncode != 0 or not (tmp / "pyimc_generated" / "__init__.py").is_file():
        raise RuntimeError(f"pyimclsts.extract failed (exit {proc.returncode})")
    try:
        tmp.rename(folder)
    except OSError:  # another testee made it first
        shutil.rmtree(tmp, ignore_errors=True)
    return folder


class Adapter:
    def __init__(self, spec: Spec) -> None:
        from pyimclsts import (
            core,  # type: ignore[import-untyped]
            network,  # type: ignore[import-untyped]
        )

        self.spec = spec
        self.core = core
        self.network = network
        self.pg = network._pg  # the generated package, as pyimclsts imported it
        self.sync = int(self.pg._base._sync_number)

    # decode -----------------------------------------------------------------

    def decode(self, buf: bytes) -> dict[str, Any]:
        # framing as pyimclsts's stream reader (network.py) does it
        if len(buf) < 2:
            return _error("truncated", "shorter than a sync number")
        if int.from_bytes(buf[:2], "little") == self.sync:
            order = "little"
        elif int.from_bytes(buf[:2], "big") == self.sync:
            order = "big"
        else:
            return _error("bad_sync", f"sync {buf[:2].hex()}")
        if len(buf) < 6:
            return _error("truncated", "shorter than a header")
        size = int.from_bytes(buf[4:6], order)
        if len(buf) < size + 22:
            return _error("truncated", f"{len(buf)} bytes of {size + 22}")
        packet = buf[: size + 22]
        if self.core.CRC16IMB(packet[:-2]) != int.from_bytes(packet[-2:], order):
            return _error("bad_crc", "CRC mismatch")
        try:
            msg = self.network.unpack(packet, fast_mode=True)
        except KeyError as e:
            return _error("bad_inline", str(e))
        except (struct.error, IndexError) as e:
            return _error("bad_payload", f"{type(e).__name__}: {e}")
        except RecursionError:
            return _error("too_deep", "Python's recursion limit")
        if type(msg).__name__ == "Unknown":
            return _error("unknown_message", f"id {msg._header.mgid}")
        h = msg._header
        out = {
            "abbrev": msg.Attributes.abbrev,
            "timestamp": float_to_json(float(h.timestamp)),
            "src": int(h.src),
            "src_ent": int(h.src_ent),
            "dst": int(h.dst),
            "dst_ent": int(h.dst_ent),
            "fields": self._fields(msg),
        }
        return {"ok": True, "message": out}

    def _fields(self, obj: Any) -> dict[str, Any]:
        return {name: self._value(getattr(obj, "_" + name)) for name in obj.Attributes.fields}

    def _value(self, v: Any) -> Any:
        if isinstance(v, bool):
            return int(v)
        if isinstance(v, int):
            return int(v)
        if isinstance(v, float):
            return float_to_json(v)
        if isinstance(v, str):  # read as ASCII with surrogateescape: the bytes are kept
            return v.encode("ascii", "surrogateescape").decode("latin-1")
        if isinstance(v, bytes | bytearray):
            return bytes(v).hex()
        if v is None:
            return None
        if isinstance(v, list):
            return [self._value(e) for e in v]
        return {"abbrev": v.Attributes.abbrev, "fields": self._fields(v)}

    # encode -----------------------------------------------------------------

    def encode(self, m: Any, order: str) -> dict[str, Any]:
        if not isinstance(m, dict) or not isinstance(m.get("abbrev"), str):
            return _error("bad_value", "encode needs 'message' with an 'abbrev'")
        extra = m.get("extra")
        for k in m:
            if k not in ("abbrev", "fields", "extra", *HEADER_DEFAULTS):
                return _error("bad_value", f"unknown key {k!r}")
        if extra is not None:
            return {
                "ok": False,
                "error": "unsupported",
                "detail": "pyimclsts cannot write leftover payload bytes",
            }
        try:
            obj = self._object(m)
            header = []
            for k, d in HEADER_DEFAULTS.items():
                v = m.get(k, d)
                if k == "timestamp":
                    v = json_to_float(v)
                    if v is None:
                        raise ValueError("timestamp: not a number")
                elif type(v) is not int:
                    raise ValueError(f"{k}: not an integer")
                header.append(v)
            obj._header = self.pg._base.header_data(self.sync, obj.Attributes.id, 0, *header)
            data = obj.pack(is_big_endian=order == "big")
        except _Refused as e:
            return _error(e.kind, e.detail)
        except struct.error as e:
            return _error("out_of_range", f"struct.error: {e}")
        except (TypeError, ValueError, AttributeError) as e:
            return _error("bad_value", f"{type(e).__name__}: {e}")
        return {"ok": True, "hex": bytes(data).hex()}

    def _object(self, m: dict[str, Any]) -> Any:
        msg = self.spec.by_abbrev.get(m["abbrev"])
        cls = getattr(self.pg.messages, m["abbrev"], None)
        if msg is None or cls is None:
            raise _Refused("unknown_message", f"no message {m['abbrev']!r}")
        given = m.get("fields", {})
        if not isinstance(given, dict):
            raise _Refused("bad_value", "fields: not an object")
        names = {f.abbrev: f for f in msg.fields}
        for k in given:
            if k not in names:
                raise _Refused("bad_value", f"{msg.abbrev} has no field {k!r}")
        args = {f.abbrev: self._arg(msg, f, given.get(f.abbrev, _MISSING)) for f in msg.fields}
        return cls(**args)

    def _arg(self, msg: Message, f: Field, v: Any) -> Any:
        kind = f.type.kind
        if kind == "int":
            if v is _MISSING:
                return 0
            if type(v) is not int:
                raise _Refused("bad_value", f"{f.abbrev}: not an integer")
            return v
        if kind == "float":
            x = json_to_float(0.0 if v is _MISSING else v)
            if x is None or isinstance(v, bool):
                raise _Refused("bad_value", f"{f.abbrev}: not a number")
            return x
        if kind == "plaintext":
            if v is _MISSING:
                return ""
            if not isinstance(v, str):
                raise _Refused("bad_value", f"{f.abbrev}: not a string")
            try:
                raw = v.encode("latin-1")
            except UnicodeEncodeError:
                raise _Refused("bad_value", f"{f.abbrev}: a code point above U+00FF") from None
            return raw.decode("ascii", "surrogateescape")  # how pyimclsts holds bytes
        if kind == "rawdata":
            if v is _MISSING:
                return b""
            try:
                return bytes.fromhex(v)
            except (TypeError, ValueError):
                raise _Refused("bad_value", f"{f.abbrev}: not hex") from None
        if kind == "message":
            if v is _MISSING or v is None:
                return None
            return self._inline(v)
        if v is _MISSING:
            return []
        if not isinstance(v, list):
            raise _Refused("bad_value", f"{f.abbrev}: not a list")
        if any(e is None for e in v):
            raise _Refused("unsupported", "pyimclsts cannot hold a null element in a message-list")
        return [self._inline(e) for e in v]

    def _inline(self, v: Any) -> Any:
        if not isinstance(v, dict) or not isinstance(v.get("abbrev"), str):
            raise _Refused("bad_value", "an inline message is an object with an 'abbrev'")
        for k in v:
            if k not in ("abbrev", "fields"):
                raise _Refused("bad_value", f"unknown key {k!r} in an inline message")
        if v["abbrev"] not in self.spec.by_abbrev:
            raise _Refused("bad_inline", f"no message {v['abbrev']!r}")
        return self._object(v)


_MISSING = object()


class _Refused(Exception):
    def __init__(self, kind: str, detail: str) -> None:
        super().__init__(detail)
        self.kind, self.detail = kind, detail


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--spec", required=True, type=Path, help="the IMC.xml to generate for")
    ap.add_argument("--cache", type=Path, help="where generated bindings are kept")
    args = ap.parse_args()
    spec_path = args.spec.resolve()
    spec = load(spec_path)
    folder = generate(spec_path, args.cache or cache_root())
    os.chdir(folder)  # pyimclsts.network imports ./pyimc_generated
    sys.path.insert(0, str(folder))
    adapter = Adapter(spec)
    sys.setrecursionlimit(20000)
    for line in sys.stdin.buffer:
        try:
            req = json.loads(line)
        except ValueError as e:
            reply = _error("bad_value", f"not a JSON request: {e}")
        else:
            try:
                reply = handle(adapter, spec, req)
            except Exception as e:  # noqa: BLE001 - a bug here or in pyimclsts: report it, keep serving
                reply = _error("internal", f"{type(e).__name__}: {e}")
        sys.stdout.write(json.dumps(reply, allow_nan=False, separators=(",", ":")) + "\n")
        sys.stdout.flush()
    return 0


def handle(adapter: Adapter, spec: Spec, req: Any) -> dict[str, Any]:
    if not isinstance(req, dict):
        return _error("bad_value", "a request must be a JSON object")
    op = req.get("op")
    if op == "info":
        return {
            "ok": True,
            "backend": f"pyimclsts {version('pyimclsts')}",
            "spec_md5": spec.md5,
            "messages": len(adapter.pg.messages._message_ids),
        }
    if op == "decode":
        if req.get("strict"):
            return {
                "ok": False,
                "error": "unsupported",
                "detail": "pyimclsts has no strict decoding",
            }
        try:
            buf = bytes.fromhex(req["hex"])
        except (KeyError, TypeError, ValueError):
            return _error("bad_value", "decode needs 'hex' (a hex string)")
        return adapter.decode(buf)
    if op == "encode":
        order = req.get("byte_order", "little")
        if order not in ("little", "big"):
            return _error("bad_value", "'byte_order' must be 'little' or 'big'")
        return adapter.encode(req.get("message"), order)
    if op == "frame":
        return _error("unsupported", "pyimclsts has no framer over a byte stream in chunks")
    if op == "describe":
        return _error("unsupported", "pyimclsts exposes no per-message constants to describe")
    return _error("bad_value", f"unknown op {op!r}")


if __name__ == "__main__":
    sys.exit(main())
