"""The generator's faster helpers give what the plain ones give: docstring wrapping
(textwrap's lines) and natural order (natural_compare's order), on random input."""

from __future__ import annotations

import functools
import random
import textwrap

import pytest
from imcgen.backends._pyformat import (
    _natural,
    natural_compare,
    sort_all,
    sort_members,
    sort_slots,
    wrap_words,
)


@pytest.mark.parametrize("seed", range(2))
def test_wrap_words_is_textwrap(seed: int) -> None:
    rng = random.Random(seed)
    alphabet = "abc xyz  ef-gh.\t\nij" + "k" * 3
    for _ in range(1500):
        raw = "".join(rng.choice(alphabet) for _ in range(rng.randint(0, 300)))
        text = " ".join(raw.split())
        width = rng.randint(4, 100)
        assert wrap_words(text, width) == textwrap.wrap(text, width, break_on_hyphens=False)


def _kind(n: str) -> int:
    return 0 if len(n) > 1 and n.isupper() else 1 if n[:1].isupper() else 2


@pytest.mark.parametrize("seed", range(2))
def test_natural_key_is_natural_compare(seed: int) -> None:
    rng = random.Random(seed)
    natural = functools.cmp_to_key(natural_compare)
    alphabet = "aAzZ_0123456789.\x00/é€"
    for _ in range(1500):
        names = [
            "".join(rng.choice(alphabet) for _ in range(rng.randint(0, 8)))
            for _ in range(rng.randint(0, 8))
        ]
        assert sorted(names, key=_natural) == sorted(names, key=natural)
        for a in names[:3]:
            for b in names[:3]:
                by_key = (_natural(a) > _natural(b)) - (_natural(a) < _natural(b))
                assert by_key == natural_compare(a, b), (a, b)
        assert sort_slots(names) == sorted(names, key=natural)
        assert sort_all(names) == sorted(names, key=lambda n: (_kind(n), natural(n)))
        assert sort_members(names) == sorted(
            names, key=lambda n: (_kind(n), natural(n.lower()), natural(n))
        )


def test_natural_order_examples() -> None:
    assert sort_slots(["u16", "u8", "u08", "a", "A", "u"]) == ["A", "a", "u", "u08", "u8", "u16"]
