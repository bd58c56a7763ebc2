"""The testee protocol's describe request: every backend states each message's
id, abbrev, fixed size, minimum size, flags, deprecation and wire fingerprint
from the generated code's own public constants, and they must equal the model's
(Message.fixed_payload_size, Message.min_payload_size, Message.flags, the wire
fingerprint of imcgen.spec.fingerprint). A constant the generated code lacks is a
failure too (the key is missing from the reply)."""

from __future__ import annotations

import sys
from pathlib import Path
from typing import Any

import pytest
from conftest import EDGE_SPEC, IMC_5_4_30, IMC_5_4_31, PROJECT_SPEC, ROOT
from imcgen.spec import load
from imcgen.spec.fingerprint import message_fingerprint
from imcgen.spec.model import Spec

sys.path.insert(0, str(ROOT / "conformance" / "lib"))

import runner
from testee import Testee

SPECS = {"imc": PROJECT_SPEC, "edge": EDGE_SPEC, "5.4.30": IMC_5_4_30, "5.4.31": IMC_5_4_31}
KEYS = ("id", "abbrev", "fixed_size", "min_size", "flags", "deprecated", "fingerprint")


def expected(spec: Spec) -> dict[int, dict[str, Any]]:
    return {
        m.id: {
            "id": m.id,
            "abbrev": m.abbrev,
            "fixed_size": m.fixed_payload_size,
            "min_size": m.min_payload_size,
            "flags": list(m.flags),
            "deprecated": m.deprecated,
            "fingerprint": message_fingerprint(spec, m),
        }
        for m in spec.messages
    }


def differences(spec: Spec, reply: dict[str, Any]) -> list[str]:
    """Every way the reply differs from the model, one line each."""
    want = expected(spec)
    got = {e.get("id"): e for e in reply.get("messages", []) if isinstance(e, dict)}
    out = [f"{i}: not described" for i in sorted(set(want) - set(got))]
    out += [f"{i}: described but not in the spec" for i in sorted(set(got) - set(want))]
    both = sorted(set(want) & set(got))
    absent = [k for k in KEYS if both and all(k not in got[i] for i in both)]
    out += [f"no message has {k} (the generated code states no such constant)" for k in absent]
    for i in both:
        for k in KEYS:
            if k in absent:
                continue
            if k not in got[i]:
                out.append(f"{want[i]['abbrev']} ({i}): no {k}")
            elif got[i][k] != want[i][k] or type(got[i][k]) is not type(want[i][k]):
                out.append(
                    f"{want[i]['abbrev']} ({i}): {k} {got[i][k]!r}, the model says {want[i][k]!r}"
                )
    return out


def test_the_model_side_is_what_the_docs_print() -> None:
    """The expectations themselves: TrexOperation (an op, a goal id and an inline
    TrexToken, counted at its minimum) is 11+ bytes, deprecated messages say so."""
    spec = load(PROJECT_SPEC)
    e = expected(spec)
    op = e[spec.by_abbrev["TrexOperation"].id]
    assert op["min_size"] == 11 and op["fixed_size"] is None
    assert e[651]["deprecated"] and e[651]["flags"] == ["deprecated"]
    assert all(len(x["fingerprint"]) == 16 for x in e.values())


def test_differences_are_found() -> None:
    """The comparison itself fails on a wrong value, a missing key and a missing message."""
    spec = load(PROJECT_SPEC)
    good = {"ok": True, "messages": list(expected(spec).values())}
    assert differences(spec, good) == []
    bad = {"ok": True, "messages": [dict(m) for m in good["messages"][1:]]}
    bad["messages"][0]["min_size"] += 1
    del bad["messages"][1]["flags"]
    for m in bad["messages"]:
        del m["deprecated"]
    found = differences(spec, bad)
    assert len(found) == 4, found
    assert any("not described" in d for d in found)
    assert any(d.endswith("): no flags") for d in found)
    assert "no message has deprecated (the generated code states no such constant)" in found


@pytest.mark.parametrize("backend", runner.discover_backends())
@pytest.mark.parametrize("spec_name", list(SPECS))
def test_describe_matches_the_model(backend: str, spec_name: str) -> None:
    path: Path = SPECS[spec_name]
    spec = load(path)
    t = Testee(backend, path, max_restarts=0)
    info = t.start()
    assert isinstance(info, dict) and info.get("ok"), (info, t.stderr_tail())
    try:
        reply = t.request_batch([{"op": "describe"}], restart=False)[0]
    finally:
        t.stop()
    assert isinstance(reply, dict) and reply.get("ok"), reply
    found = differences(spec, reply)
    assert not found, f"{backend} on {spec_name}: {len(found)} differences:\n" + "\n".join(found)
