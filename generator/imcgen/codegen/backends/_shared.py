"""Facts more than one backend reads, kept here so that no backend imports another
for them: the version a spec's packages carry, and building a context once per spec.
"""

from __future__ import annotations

import functools
import re
import weakref
from collections.abc import Callable
from typing import TypeVar

from imcgen.spec.model import Spec

T = TypeVar("T")


def package_version(version: str, md5: str) -> str:
    """The spec's version as semver, with the spec's MD5 (16 digits) as build metadata:
    the Rust crates and the Python package of one spec carry it. Crates made from two
    specs of one version are then two packages to cargo, which otherwise mixes up their
    builds in a shared target folder."""
    nums = re.findall(r"\d+", version)[:3]
    while len(nums) < 3:
        nums.append("0")
    return ".".join(str(int(n)) for n in nums) + f"+{md5[:16]}"


def per_spec(build: Callable[[Spec], T]) -> Callable[[Spec], T]:
    """``build`` made once per Spec object: a run that renders several backends
    reading one context (the Rust crate and the PyO3 crate over it) builds it once.
    The result is shared, so a reader must not change it."""
    cache: dict[int, tuple[weakref.ref[Spec], T]] = {}

    @functools.wraps(build)
    def once(spec: Spec) -> T:
        key = id(spec)
        hit = cache.get(key)
        if hit is not None and hit[0]() is spec:
            return hit[1]
        value = build(spec)
        cache[key] = (weakref.ref(spec, lambda _: cache.pop(key, None)), value)
        return value

    return once
