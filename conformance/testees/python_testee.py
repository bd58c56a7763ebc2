#!/usr/bin/env python3
"""The testee of the Python backends (python-pure, and python-native later).

    python_testee.py --path DIR [--backend NAME]

Imports the generated package ``imc`` from DIR and speaks the JSON-lines protocol
of ../shared/ARCHITECTURE.md: one request per line on stdin, one reply per line
on stdout, until EOF. It uses only the public ``imc`` API, so every Python
implementation is tested the same way. A malformed request gets a ``bad_value``
reply and the testee goes on; an unexpected exception (a bug) gets a reply of
kind ``internal``, never a crash.
"""

from __future__ import annotations

import argparse
import json
import os
import sys
from typing import Any

MAX_LINE = 1 << 22  # 4 MiB: more than any 65535-byte packet's request needs


def _no_constants(name: str) -> Any:
    raise ValueError(f"{name} is not JSON")


def describe(imc: Any) -> dict[str, Any]:
    """The describe reply: each message's public constants, as the generated
    package states them (not the spec's model)."""
    prints = imc.WIRE_FINGERPRINTS
    return {
        "ok": True,
        "messages": [
            {
                "id": m.ID,
                "abbrev": m.ABBREV,
                "fixed_size": m.FIXED_SIZE,
                "min_size": m.MIN_SIZE,
                "flags": list(m.FLAGS),
                "deprecated": bool(m.DEPRECATED),
                "fingerprint": prints.get(m.ID),
            }
            for m in imc.MESSAGES
        ],
    }


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--path", required=True, help="folder holding the imc package")
    ap.add_argument("--backend", default="python-pure", help="name to report in info")
    args = ap.parse_args()
    if args.backend == "python-pure":
        os.environ["IMC_PURE"] = "1"  # never the compiled module, should one be built
    sys.path.insert(0, args.path)
    import imc

    if args.backend == "python-pure" and getattr(imc, "IMPLEMENTATION", "pure") != "pure":
        print(f"testee: {args.path} gave the {imc.IMPLEMENTATION} implementation", file=sys.stderr)
        return 1

    def error(kind: str, detail: str) -> dict[str, Any]:
        return {"ok": False, "error": kind, "detail": detail}

    def frame(req: dict[str, Any]) -> dict[str, Any]:
        """The events of imc.Framer for the stream ``hex`` fed ``chunk`` bytes at a time."""
        text, chunk = req.get("hex"), req.get("chunk")
        if not isinstance(text, str) or not (chunk is None or type(chunk) is int and chunk > 0):
            return error("bad_value", "frame needs 'hex' (string) and optional 'chunk' (int > 0)")
        try:
            data = bytes.fromhex(text)
        except ValueError:
            return error("bad_value", "'hex' is not a hex string")
        step = chunk or max(len(data), 1)
        framer = imc.Framer()
        found = []
        for at in range(0, len(data), step):
            found += framer.feed(data[at : at + step])
        found += framer.finish()
        events: list[dict[str, Any]] = []
        for e in found:
            if isinstance(e, imc.Frame):
                events.append(
                    {
                        "offset": e.offset,
                        "length": len(e.data),
                        "kind": "packet",
                        "hex": e.data.hex(),
                    }
                )
            else:
                events.append(
                    {"offset": e.offset, "length": e.length, "kind": "skipped", "reason": e.reason}
                )
        return {"ok": True, "events": events}

    def handle(line: bytes) -> dict[str, Any]:
        if len(line) > MAX_LINE:
            return error("bad_value", f"request line of {len(line)} bytes")
        try:
            req = json.loads(line.decode("utf-8"), parse_constant=_no_constants)
        except (ValueError, RecursionError) as e:
            return error("bad_value", f"not a JSON request: {e}")
        if not isinstance(req, dict):
            return error("bad_value", "a request must be a JSON object")
        op = req.get("op")
        try:
            if op == "info":
                return {
                    "ok": True,
                    "backend": args.backend,
                    "spec_md5": imc.SPEC_MD5,
                    "messages": len(imc.MESSAGES),
                }
            if op == "describe":
                return describe(imc)
            if op == "decode":
                text = req.get("hex")
                strict = req.get("strict", False)
                if not isinstance(text, str) or not isinstance(strict, bool):
                    return error(
                        "bad_value", "decode needs 'hex' (string) and optional 'strict' (bool)"
                    )
                try:
                    buf = bytes.fromhex(text)
                except ValueError:
                    return error("bad_value", "'hex' is not a hex string")
                msg = imc.decode(buf, strict=strict)
                # the implementation's own canonical text, and its dict
                return {"ok": True, "message": msg.to_dict(), "json": msg.to_json()}
            if op == "encode":
                order = req.get("byte_order", "little")
                if order not in ("little", "big"):
                    return error("bad_value", "'byte_order' must be 'little' or 'big'")
                if "message" not in req:
                    return error("bad_value", "encode needs 'message'")
                msg = imc.from_dict(req["message"])
                return {"ok": True, "hex": imc.encode(msg, byte_order=order).hex()}
            if op == "frame":
                return frame(req)
            return error("bad_value", f"unknown op {op!r}")
        except imc.IMCError as e:
            return error(e.kind, str(getattr(e, "detail", e)))
        except RecursionError:
            return error("too_deep", "nested too deep")
        except Exception as e:  # noqa: BLE001 - a bug in the backend: report it, keep serving
            return error("internal", f"{type(e).__name__}: {e}")

    out, stdin = sys.stdout, sys.stdin.buffer
    while True:
        line = stdin.readline(MAX_LINE + 1)
        if not line:
            return 0
        if len(line) > MAX_LINE and not line.endswith(b"\n"):
            while True:  # skip the rest of an overlong line, holding at most MAX_LINE bytes
                rest = stdin.readline(MAX_LINE)
                if not rest or rest.endswith(b"\n"):
                    break
        reply = handle(line.strip())
        out.write(json.dumps(reply, allow_nan=False, separators=(",", ":")) + "\n")
        out.flush()


if __name__ == "__main__":
    sys.exit(main())
