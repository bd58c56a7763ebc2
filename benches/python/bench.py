#!/usr/bin/env python3
"""Python benchmark: python-native, python-pure and imcpy side by side, in one process.

    benches/python/bench.py [--spec ../shared/imc/IMC-5.4.30.xml] [--time 0.4] [--repeat 5] [--json OUT]

Builds (once, in conformance/testee's cache) the imc package for the spec with both
implementations, then measures messages per second for three messages:

  (a) EstimatedState, a fixed 88-byte payload;
  (b) TrexPlan, 10 tokens of 5 attributes each (about 1 KB);
  (c) Event whose data is a 200-byte TupleList;

each as: decode; decode then read four fields; encode (of a message built with
the keyword constructors, as an application would). Every figure is the best
of --repeat runs of about --time seconds. Ratios are to imcpy (DUNE's C++
serializer through pybind11); the issue's targets are printed after the table:
python-native decodes >= 3x and encodes >= 1.5x imcpy on (a) and (b), and
python-pure is within 2x of imcpy. The exit status is 0 whether or not the
targets are met (this is a measurement, not a test); --check makes a miss exit 1.
"""

from __future__ import annotations

import argparse
import importlib
import importlib.util
import json
import sys
import time
from collections.abc import Callable
from pathlib import Path
from types import ModuleType
from typing import Any

ROOT = Path(__file__).resolve().parents[2]
DEFAULT_SPEC = ROOT.parent / "shared" / "imc" / "IMC-5.4.30.xml"


def _plugin() -> ModuleType:
    for name in ("python_native.py", "_python_native.py"):
        path = ROOT / "conformance" / "backends" / name
        if path.is_file():
            spec = importlib.util.spec_from_file_location("python_native_plugin", path)
            assert spec and spec.loader
            mod = importlib.util.module_from_spec(spec)
            spec.loader.exec_module(mod)
            return mod
    raise SystemExit("bench: conformance/backends/python_native.py is missing")


def build(spec_path: Path) -> Path:
    """The folder holding the built ``imc`` package for the spec (built if needed,
    into the cache conformance/testee uses, so either builds it for both)."""
    plugin = _plugin()

    def log(msg: str) -> None:
        print(f"bench: {msg}", file=sys.stderr, flush=True)

    return Path(plugin.build(spec_path, plugin.cache_dir(spec_path), log))


# -- the messages ---------------------------------------------------------------------


def new(m: Any, cls: str, **values: Any) -> Any:
    """A message set attribute by attribute (imcpy has no keyword constructor)."""
    msg = getattr(m, cls)()
    for key, value in values.items():
        setattr(msg, key, value)
    return msg


def estimated_state(m: Any) -> Any:
    return new(
        m,
        "EstimatedState",
        lat=0.7188002,
        lon=-0.1532334,
        height=12.5,
        x=102.5,
        y=-33.25,
        z=1.5,
        phi=0.25,
        theta=-0.125,
        psi=1.5,
        u=1.25,
        v=0.0625,
        w=-0.5,
        vx=1.0,
        vy=0.375,
        vz=-0.25,
        p=0.001953125,
        q=0.00390625,
        r=0.0078125,
        depth=3.75,
        alt=12.0,
    )


def trex_plan(m: Any) -> Any:
    plan = new(m, "TrexPlan", reactor="navigator")
    for i in range(10):
        token = new(m, "TrexToken", timeline=f"tl{i:02d}", predicate="Goto")
        for j in range(5):
            token.attributes.append(
                new(m, "TrexAttribute", name=f"at{j}", attr_type=2, min=f"{j}.0", max=f"{j + 9}.5")
            )
        plan.tokens.append(token)
    return plan


def event(m: Any) -> Any:
    pairs: list[str] = []
    n = 0
    while len(";".join(pairs)) < 200:
        pairs.append(f"key{n:02d}=value{n:04d}")
        n += 1
    return new(m, "Event", topic="bench", data=";".join(pairs)[:200])


def read_es(msg: Any) -> tuple[Any, ...]:
    return (msg.lat, msg.lon, msg.depth, msg.psi)


def read_plan(msg: Any) -> tuple[Any, ...]:
    tokens = msg.tokens
    return (msg.reactor, tokens, tokens[0].predicate, tokens[9].attributes[4].max)


def read_event(msg: Any) -> tuple[Any, ...]:
    return (msg.topic, msg.data, msg.src, msg.timestamp)


CASES: list[tuple[str, Callable[[Any], Any], Callable[[Any], tuple[Any, ...]]]] = [
    ("EstimatedState", estimated_state, read_es),
    ("TrexPlan 10x5", trex_plan, read_plan),
    ("Event 200 B", event, read_event),
]


# -- measuring ------------------------------------------------------------------------


def rate(fn: Callable[[], object], seconds: float, repeat: int) -> float:
    """Calls per second of fn: the best of `repeat` runs of about `seconds`."""
    n = 1
    while True:
        t0 = time.perf_counter()
        for _ in range(n):
            fn()
        dt = time.perf_counter() - t0
        if dt > seconds / 10:
            break
        n *= 4
    n = max(1, int(n * seconds / dt))
    best = 0.0
    for _ in range(repeat):
        t0 = time.perf_counter()
        for _ in range(n):
            fn()
        best = max(best, n / (time.perf_counter() - t0))
    return best


class Impl:
    def __init__(
        self,
        name: str,
        classes: Any,
        decode: Callable[[bytes], Any],
        encode: Callable[[Any], bytes],
    ):
        self.name, self.classes, self.decode, self.encode = name, classes, decode, encode


def implementations(package: Path) -> list[Impl]:
    sys.path.insert(0, str(package))
    native = importlib.import_module("imc._native")
    pure = importlib.import_module("imc._pure.messages")
    pure_runtime = importlib.import_module("imc._pure.runtime")
    imcpy = importlib.import_module("imcpy")

    return [
        Impl("python-native", native, native.decode, native.encode),
        Impl("python-pure", pure, pure.decode, pure_runtime.encode),
        Impl("imcpy", imcpy, imcpy.Packet.deserialize, imcpy.Packet.serialize),
    ]


def measure(impls: list[Impl], seconds: float, repeat: int) -> list[dict[str, Any]]:
    rows = []
    for case, make, read in CASES:
        msgs = {i.name: make(i.classes) for i in impls}
        packets = {i.name: i.encode(msgs[i.name]) for i in impls}
        ref = packets["python-pure"]
        for i in impls:  # the same bytes from every implementation (imcpy's timestamp aside)
            if packets[i.name][:6] != ref[:6] or packets[i.name][20:-2] != ref[20:-2]:
                raise SystemExit(f"bench: {i.name} encodes {case} differently")
        for i in impls:
            rows.append(
                {"case": case, "impl": i.name, "bytes": len(packets[i.name])}
                | figures(i, packets[i.name], msgs[i.name], read, seconds, repeat)
            )
    return rows


def figures(
    i: Impl,
    pkt: bytes,
    msg: Any,
    read: Callable[[Any], tuple[Any, ...]],
    seconds: float,
    repeat: int,
) -> dict[str, float]:
    dec, enc = i.decode, i.encode
    read(dec(pkt))
    return {
        "decode": rate(lambda: dec(pkt), seconds, repeat),
        "decode+read": rate(lambda: read(dec(pkt)), seconds, repeat),
        "encode": rate(lambda: enc(msg), seconds, repeat),
    }


COLUMNS = ("decode", "decode+read", "encode")


def table(rows: list[dict[str, Any]]) -> str:
    base = {(r["case"], c): r[c] for r in rows if r["impl"] == "imcpy" for c in COLUMNS}
    out = [
        "| message | implementation | decode/s | decode + read 4 fields/s | encode/s |",
        "| --- | --- | ---: | ---: | ---: |",
    ]
    for r in rows:
        cells = []
        for c in COLUMNS:
            ratio = r[c] / base[(r["case"], c)]
            cells.append(f"{r[c]:,.0f} ({ratio:.2f}x)")
        out.append(f"| {r['case']} ({r['bytes']} B) | {r['impl']} | " + " | ".join(cells) + " |")
    return "\n".join(out)


def targets(rows: list[dict[str, Any]]) -> list[tuple[str, bool]]:
    by = {(r["case"], r["impl"]): r for r in rows}
    checks = []
    for case in ("EstimatedState", "TrexPlan 10x5"):
        nat, ref, pure = by[(case, "python-native")], by[(case, "imcpy")], by[(case, "python-pure")]
        for col, want in (("decode", 3.0), ("decode+read", 3.0), ("encode", 1.5)):
            got = nat[col] / ref[col]
            checks.append(
                (f"python-native {col} {case}: {got:.2f}x imcpy (target >= {want}x)", got >= want)
            )
        for col in COLUMNS:
            got = pure[col] / ref[col]
            checks.append(
                (f"python-pure {col} {case}: {got:.2f}x imcpy (target >= 0.5x)", got >= 0.5)
            )
    return checks


def main() -> int:
    ap = argparse.ArgumentParser(
        prog="benches/python/bench.py", description=__doc__.split("\n\n")[0]
    )
    ap.add_argument(
        "--spec",
        type=Path,
        default=DEFAULT_SPEC,
        help="an LSTS IMC.xml (default: IMC-5.4.30, imcpy's)",
    )
    ap.add_argument("--time", type=float, default=0.4, help="seconds per run (default 0.4)")
    ap.add_argument("--repeat", type=int, default=5, help="runs per figure, best kept (default 5)")
    ap.add_argument("--json", type=Path, help="also write the figures as JSON here")
    ap.add_argument("--check", action="store_true", help="exit 1 when a target is missed")
    args = ap.parse_args()

    package = build(args.spec.resolve())
    rows = measure(implementations(package), args.time, args.repeat)
    print(table(rows))
    print()
    checks = targets(rows)
    for text, passed in checks:
        print(("met    " if passed else "MISSED ") + text)
    if args.json:
        args.json.write_text(json.dumps({"rows": rows, "targets": checks}, indent=1) + "\n")
    return 1 if args.check and not all(p for _, p in checks) else 0


if __name__ == "__main__":
    sys.exit(main())
