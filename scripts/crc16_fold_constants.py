#!/usr/bin/env python3
"""The folding constants of the carry-less-multiplication CRC-16/ARC
(runtime/cpp/src/crc16.cpp and runtime/rust/crc.rs), derived from the
polynomial: run it to print them; tests/test_crc16_constants.py checks that
both runtimes hold these values.

CRC-16/ARC is reflected: the first bit of the message is bit 0 of its first
byte, and it is the message polynomial's highest term. So 16 bytes loaded
little-endian into a 128-bit register V stand for the polynomial whose x^(127-i)
coefficient is bit i of V: the low 64-bit half holds the high-degree terms.

Folding moves a 128-bit accumulator X by D bits towards the end of the message:
X * x^D, reduced mod P far enough to fit 128 bits again. With X = H * x^64 + L
(H the register's low half, L its high half),

    X * x^D = H * x^(D+64) + L * x^D  ==  H * (x^(D+64) mod P) + L * (x^D mod P)

and each product is one carry-less 64 x 64-bit multiplication. The constants
are stored reflected in 64 bits (bit j stands for x^(63-j)); the product of
two such values comes out with bit k standing for x^(126-k), one lower than the
register's convention, so each constant is taken one power lower:

    for H:  reflect64(x^(D+63) mod P),    for L:  reflect64(x^(D-1) mod P).

The folded value is then congruent to the message so far (mod P) and under 128
bits, so its CRC-16 with initial value 0 (16 bytes, by the table method) is the
message's CRC.
"""

from __future__ import annotations

#: x^16 + x^15 + x^2 + 1, the CRC-16/ARC polynomial (0x8005 with its x^16 term)
POLY = 0x18005

#: the fold distances in bits that the runtimes use: 128 (one block); 256 and
#: 384 (combining four accumulators); 512 (four 16-byte accumulators, 64 bytes a
#: step); 1024, 1536 and 2048 (four 64-byte accumulators, 256 bytes a step)
DISTANCES = (128, 256, 384, 512, 1024, 1536, 2048)


def xpow_mod(n: int) -> int:
    """x^n mod P, as an integer whose bit e is the coefficient of x^e."""
    r = 1
    for _ in range(n):
        r <<= 1
        if r & 0x10000:
            r ^= POLY
    return r


def reflect64(r: int) -> int:
    """r (bit e: x^e, e < 64) with bit e moved to bit 63 - e."""
    return int(f"{r:064b}"[::-1], 2)


def fold_constants(distance: int) -> tuple[int, int]:
    """(for the register's low half, for its high half) to fold by `distance` bits."""
    return reflect64(xpow_mod(distance + 63)), reflect64(xpow_mod(distance - 1))


def main() -> None:
    for d in DISTANCES:
        low, high = fold_constants(d)
        print(f"fold by {d:4} bits: low half 0x{low:016X}, high half 0x{high:016X}")


if __name__ == "__main__":
    main()
