"""Seeded random canonical messages for every message of a spec.

Values span each field's whole range: integers anywhere in their type (with extra
weight on the limits), enumerations at defined and undefined values, floats from
random bit patterns plus the specials, inline messages of the types the field
allows (nested to a bounded depth), short random plaintext/rawdata and lists.
`imcpy_safe` keeps to what imcpy can express (ASCII plaintext, no null list
elements) so the same messages can go through imcpy too.
"""

from __future__ import annotations

import math
import random
import struct
from typing import Any

from imcgen.spec.model import WIRE_TYPES, Field, Message, Spec
from refcodec import float_to_json

FP_SPECIALS = {
    "fp32_t": (
        0.0,
        -0.0,
        math.nan,
        math.inf,
        -math.inf,
        1.401298464324817e-45,
        3.4028234663852886e38,
    ),
    "fp64_t": (0.0, -0.0, math.nan, math.inf, -math.inf, 5e-324, 1.7976931348623157e308),
}


class RandomMessages:
    def __init__(
        self,
        spec: Spec,
        seed: int | str,
        max_depth: int = 3,
        max_len: int = 8,
        max_items: int = 3,
        imcpy_safe: bool = False,
    ) -> None:
        self.spec = spec
        self.seed = seed
        self.max_depth = max_depth
        self.max_len = max_len
        self.max_items = max_items
        self.imcpy_safe = imcpy_safe

    def message(self, msg: Message, index: int) -> dict[str, Any]:
        """The index-th random message of this type (the same for the same seed)."""
        rng = random.Random(f"{self.seed}:{self.spec.md5}:{msg.abbrev}:{index}")
        return {
            "abbrev": msg.abbrev,
            "timestamp": self._float(rng, "fp64_t"),
            "src": rng.randrange(0x10000),
            "src_ent": rng.randrange(0x100),
            "dst": rng.randrange(0x10000),
            "dst_ent": rng.randrange(0x100),
            "fields": self._fields(rng, msg, 1),
        }

    def _fields(self, rng: random.Random, msg: Message, depth: int) -> dict[str, Any]:
        return {f.abbrev: self._value(rng, f, depth) for f in msg.fields}

    def _value(self, rng: random.Random, f: Field, depth: int) -> Any:
        kind = f.type.kind
        if kind == "int":
            if f.values is not None and f.values.values and rng.random() < 0.6:
                if f.is_bitfield:
                    v = 0
                    for value in f.values.values:
                        if rng.random() < 0.5:
                            v |= value.id
                    return v
                return rng.choice(f.values.values).id
            return self._int(rng, f.type_name)
        if kind == "float":
            return self._float(rng, f.type_name)
        if kind == "plaintext":
            n = rng.randrange(self.max_len + 1)
            if self.imcpy_safe:
                return "".join(chr(rng.randrange(0x20, 0x7F)) for _ in range(n))
            return bytes(rng.randrange(256) for _ in range(n)).decode("latin-1")
        if kind == "rawdata":
            return bytes(rng.randrange(256) for _ in range(rng.randrange(self.max_len + 1))).hex()
        if kind == "message":
            return self._inline(rng, f, depth, allow_null=True)
        n = rng.randrange(self.max_items + 1) if depth < self.max_depth else 0
        return [self._inline(rng, f, depth, allow_null=not self.imcpy_safe) for _ in range(n)]

    def _inline(self, rng: random.Random, f: Field, depth: int, allow_null: bool) -> Any:
        choices = self.spec.allowed_messages(f)
        if not choices or (allow_null and (depth >= self.max_depth or rng.random() < 0.25)):
            return None
        inner = rng.choice(choices)
        return {"abbrev": inner.abbrev, "fields": self._fields(rng, inner, depth + 1)}

    @staticmethod
    def _int(rng: random.Random, type_name: str) -> int:
        t = WIRE_TYPES[type_name]
        lo, hi = t.min_value, t.max_value
        assert lo is not None and hi is not None
        r = rng.random()
        if r < 0.1:
            return lo
        if r < 0.2:
            return hi
        if r < 0.25:
            return 0
        return rng.randint(lo, hi)

    @staticmethod
    def _float(rng: random.Random, type_name: str) -> Any:
        if rng.random() < 0.15:
            return float_to_json(rng.choice(FP_SPECIALS[type_name]))
        if rng.random() < 0.3:
            x = round(rng.uniform(-1000, 1000), rng.randrange(6))
            if type_name == "fp32_t":
                x = struct.unpack("<f", struct.pack("<f", x))[0]
            return x
        while True:
            if type_name == "fp32_t":
                x = struct.unpack("<f", struct.pack("<I", rng.getrandbits(32)))[0]
            else:
                x = struct.unpack("<d", struct.pack("<Q", rng.getrandbits(64)))[0]
            if not math.isnan(x):
                return float_to_json(x)
