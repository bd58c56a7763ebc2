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
bits, so its CRC-16 with initial value 0 is the message's CRC.

Both runtimes take that last CRC of 16 bytes by carry-less multiplication
too (the table's 16 look-ups were a third of a 108-byte packet's CRC), in two
steps. First the 128 bits, M = H1 * x^96 + H0 * x^64 + L (H1 and H0 the low
half's two 32-bit quarters, L the high half), become 64:

    M  ==  H1 * (x^96 mod P) + H0 * (x^64 mod P) + L   (mod P),

each product 31 + 15 bits wide; with the constants reflected in 33 bits (bit j:
x^(32-j)) the two products come out in the same 64-bit convention as L.
Then Barrett's reduction of V * x^16 (V that 64-bit value): with
mu = floor(x^80 / P) = x^64 + mu_low, the quotient is
q = floor(V * mu / x^64) = V + floor(V * mu_low / x^64), whose reflected low 64
bits are V ^ (clmul(V, reflect64(mu_low)) << 1); the CRC is the low 16 terms
of q * P, and only q's low 16 terms count there: with P's low 16 terms reflected
(0xA001: bits 0, 13 and 15) that product is three shifts and xors.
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


def reflect(r: int, bits: int) -> int:
    """r (bit e: x^e, e < bits) with bit e moved to bit bits - 1 - e."""
    return int(f"{r:0{bits}b}"[::-1], 2)


def xpow_div(n: int) -> int:
    """floor(x^n / P), as an integer whose bit e is the coefficient of x^e."""
    q, r = 0, 1 << n
    while r.bit_length() > 16:
        shift = r.bit_length() - 17
        q |= 1 << shift
        r ^= POLY << shift
    return q


def reduction_constants() -> tuple[int, int, int]:
    """(for the low half's low quarter, for its high quarter, Barrett's mu_low):
    reflect33(x^96 mod P), reflect33(x^64 mod P), reflect64(floor(x^80 / P) - x^64)."""
    mu = xpow_div(80)
    assert mu >> 64 == 1
    return reflect(xpow_mod(96), 33), reflect(xpow_mod(64), 33), reflect(mu ^ (1 << 64), 64)


def main() -> None:
    for d in DISTANCES:
        low, high = fold_constants(d)
        print(f"fold by {d:4} bits: low half 0x{low:016X}, high half 0x{high:016X}")
    q1, q0, mu = reduction_constants()
    print(
        f"128 to 64 bits: low quarter 0x{q1:X}, high quarter 0x{q0:X}; Barrett mu_low 0x{mu:016X}"
    )


if __name__ == "__main__":
    main()
