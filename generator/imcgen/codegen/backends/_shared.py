"""Facts more than one backend reads, kept here so that no backend imports another
for them: the version a spec's packages carry, a field's one-line summary.
"""

from __future__ import annotations

import re

from imcgen.spec.model import Field


def package_version(version: str, md5: str) -> str:
    """The spec's version as semver, with the spec's MD5 (16 digits) as build metadata:
    the Rust crates and the Python package of one spec carry it. Crates made from two
    specs of one version are then two packages to cargo, which otherwise mixes up their
    builds in a shared target folder."""
    nums = re.findall(r"\d+", version)[:3]
    while len(nums) < 3:
        nums.append("0")
    return ".".join(str(int(n)) for n in nums) + f"+{md5[:16]}"


def field_doc(f: Field) -> str:
    """A field's one-line summary, as both Python implementations document it: its
    name and unit ("Speed (m/s).")."""
    unit = f" ({f.unit})" if f.unit else ""
    return " ".join(f"{f.name}{unit}.".split())
