"""The carry-less-multiplication CRC-16's folding constants in both runtimes
(runtime/cpp/src/crc16.cpp, runtime/rust/crc.rs) are the ones that
scripts/crc16_fold_constants.py derives from the polynomial; and the
derivation itself is checked by folding in Python against the bytewise CRC."""

from __future__ import annotations

import importlib.util
import random
import re

from conftest import ROOT

spec_ = importlib.util.spec_from_file_location(
    "crc16_fold_constants", ROOT / "scripts" / "crc16_fold_constants.py"
)
assert spec_ and spec_.loader
constants = importlib.util.module_from_spec(spec_)
spec_.loader.exec_module(constants)


def bytewise(data: bytes, crc: int = 0) -> int:
    for b in data:
        crc ^= b
        for _ in range(8):
            crc = (crc >> 1) ^ 0xA001 if crc & 1 else crc >> 1
    return crc


def clmul(a: int, b: int) -> int:
    r = 0
    while b:
        if b & 1:
            r ^= a
        a <<= 1
        b >>= 1
    return r


def fold(x: int, distance: int) -> int:
    low, high = constants.fold_constants(distance)
    mask = (1 << 64) - 1
    return clmul(x & mask, low) ^ clmul(x >> 64, high)


def test_folding_by_the_constants_gives_the_crc() -> None:
    rng = random.Random(32)
    for distance in constants.DISTANCES:
        for _ in range(20):
            data = rng.randbytes(16 + distance // 8)
            x = int.from_bytes(data[:16], "little")
            folded = fold(x, distance) ^ int.from_bytes(data[-16:], "little")
            # data[16:-16] is zero in the folded message: zero it in the reference too
            reference = data[:16] + bytes(distance // 8 - 16) + data[-16:]
            assert folded < 1 << 128
            assert bytewise(folded.to_bytes(16, "little")) == bytewise(reference)


def test_runtimes_hold_the_derived_constants() -> None:
    cpp = (ROOT / "runtime" / "cpp" / "src" / "crc16.cpp").read_text()
    rust = (ROOT / "runtime" / "rust" / "crc.rs").read_text()
    for distance in constants.DISTANCES:
        low, high = constants.fold_constants(distance)
        m = re.search(rf"k{distance}_low = 0x([0-9A-F]+)u, k{distance}_high = 0x([0-9A-F]+)u", cpp)
        assert m, distance
        assert (int(m[1], 16), int(m[2], 16)) == (low, high)
        m = re.search(rf"\({distance}, 0x([0-9A-F_]+), 0x([0-9A-F_]+)\)", rust)
        assert m, distance
        assert (int(m[1].replace("_", ""), 16), int(m[2].replace("_", ""), 16)) == (low, high)


def reduce_to_crc(x: int) -> int:
    """The runtimes' last step (crc.rs's `fold::reduce`, crc16.cpp's `reduce`) in Python: the CRC
    of the 16 bytes x (little-endian) by two folds and Barrett's reduction."""
    q1, q0, mu = constants.reduction_constants()
    mask = (1 << 64) - 1
    low, high = x & mask, x >> 64
    v = clmul(low & 0xFFFF_FFFF, q1) ^ clmul(low >> 32, q0) ^ high
    assert v <= mask
    q = (v ^ (clmul(v, mu) << 1)) & mask
    q16 = q >> 48
    return ((q16 ^ (q16 << 13) ^ (q16 << 15)) >> 15) & 0xFFFF


def test_reduction_by_the_constants_gives_the_crc() -> None:
    rng = random.Random(3216)
    blocks = [rng.randbytes(16) for _ in range(2000)]
    blocks += [bytes(16), b"\xff" * 16] + [(1 << i).to_bytes(16, "little") for i in range(128)]
    for block in blocks:
        assert reduce_to_crc(int.from_bytes(block, "little")) == bytewise(block), block.hex()


def test_rust_runtime_holds_the_reduction_constants() -> None:
    rust = (ROOT / "runtime" / "rust" / "crc.rs").read_text()
    m = re.search(
        r"REDUCE: \(u64, u64, u64\) = \(\s*0x([0-9A-F_]+),\s*0x([0-9A-F_]+),\s*0x([0-9A-F_]+),?\s*\)",
        rust,
    )
    assert m
    held = tuple(int(g.replace("_", ""), 16) for g in m.groups())
    assert held == constants.reduction_constants()


def test_cpp_runtime_holds_the_reduction_constants() -> None:
    cpp = (ROOT / "runtime" / "cpp" / "src" / "crc16.cpp").read_text()
    m = re.search(
        r"reduce_q1 = 0x([0-9A-F]+)u, reduce_q0 = 0x([0-9A-F]+)u,\s*reduce_mu = 0x([0-9A-F]+)u;",
        cpp,
    )
    assert m
    held = tuple(int(g, 16) for g in m.groups())
    assert held == constants.reduction_constants()
