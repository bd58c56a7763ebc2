#!/usr/bin/env python3
"""Python benchmark: python-native, python-pure and imcpy side by side, in one process.

    benches/python/bench.py [--spec ../shared/imc/IMC-5.4.30.xml] [--time 1] [--json OUT] [--check]

Builds (once, in conformance/testee's cache) the imc package for the spec with both
implementations, then measures messages per second for three messages, read from the canonical
JSON in benches/cases/ (the C++ and Rust benches read the same):

  (a) EstimatedState, a fixed 88-byte payload;
  (b) TrexPlan, 10 tokens of 5 attributes each (a 1015-byte packet);
  (c) Event whose data is a 200-byte TupleList;

each as: decode; decode then read four fields; encode (of a message built
attribute by attribute, as an application would). The three implementations
are measured interleaved, in rounds of one 20 ms batch of each in turn, for
about --time seconds each, so that they see the same machine speed (which
drifts). A rate is the median over the rounds; a ratio to imcpy (DUNE's C++
serializer through pybind11) is the median of the rounds' own ratios, printed
with the spread of the middle half of them. The issue's targets are printed after the table:
python-native decodes >= 3x and encodes >= 1.5x imcpy on (a) and (b), and
python-pure is within 2x of imcpy. The exit status is 0 whether or not the
targets are met (this is a measurement, not a test); --check makes a miss exit 1.
"""

from __future__ import annotations

import argparse
import importlib
import importlib.util
import json
import statistics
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


CASE_DIR = ROOT / "benches" / "cases"
HEADER = ("timestamp", "src", "src_ent", "dst", "dst_ent")


def build_message(m: Any, obj: dict[str, Any]) -> Any:
    """The message of a canonical JSON object, set attribute by attribute and built
    up list by list, as an application would (imcpy has no from_json)."""
    msg = getattr(m, obj["abbrev"])()
    for key in HEADER:
        if key in obj:
            setattr(msg, key, obj[key])
    for key, value in obj["fields"].items():
        if isinstance(value, list):
            items = getattr(msg, key)
            for item in value:
                items.append(build_message(m, item))
        elif isinstance(value, dict):
            setattr(msg, key, build_message(m, value))
        else:
            setattr(msg, key, value)
    return msg


def case(name: str) -> Callable[[Any], Any]:
    """A builder of the message in benches/cases/<name>.json."""
    obj = json.loads((CASE_DIR / f"{name}.json").read_text())
    return lambda m: build_message(m, obj)


def read_es(msg: Any) -> tuple[Any, ...]:
    return (msg.lat, msg.lon, msg.depth, msg.psi)


def read_plan(msg: Any) -> tuple[Any, ...]:
    tokens = msg.tokens
    return (msg.reactor, tokens, tokens[0].predicate, tokens[9].attributes[4].max)


def read_event(msg: Any) -> tuple[Any, ...]:
    return (msg.topic, msg.data, msg.src, msg.timestamp)


CASES: list[tuple[str, Callable[[Any], Any], Callable[[Any], tuple[Any, ...]]]] = [
    ("EstimatedState", case("estimated_state"), read_es),
    ("TrexPlan 10x5", case("trex_plan"), read_plan),
    ("Event 200 B", case("event"), read_event),
]


# -- measuring ------------------------------------------------------------------------


BATCH = 0.02  # seconds per batch


def calls_for(fn: Callable[[], object], seconds: float) -> int:
    """How many calls of fn take about `seconds` (after a warm-up)."""
    n = 1
    while True:
        t0 = time.perf_counter()
        for _ in range(n):
            fn()
        dt = time.perf_counter() - t0
        if dt > seconds / 4:
            return max(1, int(n * seconds / dt))
        n *= 2


def batch_rate(fn: Callable[[], object], calls: int) -> float:
    """Calls per second of fn over one batch of `calls`."""
    t0 = time.perf_counter()
    for _ in range(calls):
        fn()
    return calls / (time.perf_counter() - t0)


def interleaved(fns: list[Callable[[], object]], seconds: float) -> list[list[float]]:
    """Calls per second of each fn, in rounds of one short batch of each in turn (so
    that all of them see the same machine speed, which drifts): per fn, per round."""
    calls = [calls_for(fn, BATCH) for fn in fns]
    rates: list[list[float]] = [[] for _ in fns]
    for _ in range(max(5, round(seconds / BATCH))):
        for fn, n, out in zip(fns, calls, rates):
            out.append(batch_rate(fn, n))
    return rates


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


COLUMNS = ("decode", "decode+read", "encode")


def measure(impls: list[Impl], seconds: float) -> list[dict[str, Any]]:
    """Per case and implementation: each column's median rate over the rounds, and
    its ratio to imcpy, the median of the rounds' own ratios with the spread of the
    middle half of them."""
    rows = []
    ref = [i.name for i in impls].index("imcpy")
    for case, make, read in CASES:
        msgs = {i.name: make(i.classes) for i in impls}
        packets = {i.name: i.encode(msgs[i.name]) for i in impls}
        first = packets["python-pure"]
        for i in impls:  # the same bytes from every implementation (imcpy's timestamp aside)
            if packets[i.name][:6] != first[:6] or packets[i.name][20:-2] != first[20:-2]:
                raise SystemExit(f"bench: {i.name} encodes {case} differently")
        case_rows: list[dict[str, Any]] = [
            {"case": case, "impl": i.name, "bytes": len(packets[i.name])} for i in impls
        ]
        for col in COLUMNS:
            fns = [task(i, col, packets[i.name], msgs[i.name], read) for i in impls]
            rates = interleaved(fns, seconds)
            for row, own in zip(case_rows, rates):
                ratios = [r / b for r, b in zip(own, rates[ref])]
                row[col] = statistics.median(own)
                row[col + " ratio"] = [quantile(ratios, q) for q in (0.5, 0.25, 0.75)]
        rows += case_rows
    return rows


def task(
    i: Impl, col: str, pkt: bytes, msg: Any, read: Callable[[Any], tuple[Any, ...]]
) -> Callable[[], object]:
    dec, enc = i.decode, i.encode
    read(dec(pkt))
    if col == "decode":
        return lambda: dec(pkt)
    if col == "decode+read":
        return lambda: read(dec(pkt))
    return lambda: enc(msg)


def quantile(values: list[float], q: float) -> float:
    """The value at fraction q (0 to 1) of the sorted values."""
    ordered = sorted(values)
    return ordered[round(q * (len(ordered) - 1))]


def table(rows: list[dict[str, Any]]) -> str:
    out = [
        "| message | implementation | decode/s | decode + read 4 fields/s | encode/s |",
        "| --- | --- | ---: | ---: | ---: |",
    ]
    for r in rows:
        cells = []
        for c in COLUMNS:
            if r["impl"] == "imcpy":
                cells.append(f"{r[c]:,.0f}")
            else:
                mid, low, high = r[c + " ratio"]
                cells.append(f"{r[c]:,.0f} ({mid:.2f}x; {low:.2f}-{high:.2f})")
        out.append(f"| {r['case']} ({r['bytes']} B) | {r['impl']} | " + " | ".join(cells) + " |")
    return "\n".join(out)


def targets(rows: list[dict[str, Any]]) -> list[tuple[str, bool]]:
    by = {(r["case"], r["impl"]): r for r in rows}
    checks = []
    for case in ("EstimatedState", "TrexPlan 10x5"):
        nat, pure = by[(case, "python-native")], by[(case, "python-pure")]
        for col, want in (("decode", 3.0), ("decode+read", 3.0), ("encode", 1.5)):
            got = nat[col + " ratio"][0]
            checks.append(
                (f"python-native {col} {case}: {got:.2f}x imcpy (target >= {want}x)", got >= want)
            )
        for col in COLUMNS:
            got = pure[col + " ratio"][0]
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
    ap.add_argument(
        "--time",
        type=float,
        default=1.0,
        help="seconds per figure of each implementation, in 20 ms batches (default 1)",
    )
    ap.add_argument("--json", type=Path, help="also write the figures as JSON here")
    ap.add_argument("--check", action="store_true", help="exit 1 when a target is missed")
    args = ap.parse_args()

    package = build(args.spec.resolve())
    rows = measure(implementations(package), args.time)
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
