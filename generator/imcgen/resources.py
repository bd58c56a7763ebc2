"""Where imcgen's data lives: the templates, the hand-written runtimes, the
conformance suite, the CMake package config and the build-time crate.

In a checkout they are the top-level folders `templates/`, `runtime/` and
`conformance/` beside `generator/`. In an installed distribution (wheel or sdist)
the same folders are packaged inside imcgen as `imcgen/_data/<name>/`. The
environment variable IMCGEN_TEMPLATES overrides the templates folder.
"""

from __future__ import annotations

import os
from functools import cache
from pathlib import Path

_PACKAGE = Path(__file__).resolve().parent


@cache
def data_root(name: str) -> Path:
    """The folder `name` (templates, runtime or conformance): packaged data of an
    installed imcgen first, else the checkout's top-level folder."""
    packaged = _PACKAGE / "_data" / name
    if packaged.is_dir():
        return packaged
    checkout = _PACKAGE.parents[1] / name
    if checkout.is_dir():
        return checkout
    raise RuntimeError(
        f"imcgen's {name}/ folder is missing (looked in {packaged} and {checkout}): "
        "reinstall imcgen"
    )


def templates_root() -> Path:
    """The `templates/` folder: $IMCGEN_TEMPLATES, or imcgen's own."""
    env = os.environ.get("IMCGEN_TEMPLATES")
    return Path(env) if env else data_root("templates")


def runtime_root(lang: str) -> Path:
    """The hand-written runtime of one language: runtime/<lang>/."""
    return data_root("runtime") / lang


def user_cache_dir() -> Path:
    """imcgen's cache of things made on this machine (compiled templates, packages
    generated for a spec): $IMCGEN_CACHE_DIR, else $XDG_CACHE_HOME/imcgen, else
    ~/.cache/imcgen."""
    if os.environ.get("IMCGEN_CACHE_DIR"):
        return Path(os.environ["IMCGEN_CACHE_DIR"])
    base = os.environ.get("XDG_CACHE_HOME") or os.path.join(os.path.expanduser("~"), ".cache")
    return Path(base) / "imcgen"


def cmake_dir() -> Path:
    """The folder holding imcgenConfig.cmake (find_package(imcgen), imc_generate())."""
    return data_root("cmake")


def cargo_dir() -> Path:
    """The crate `imc` that generates itself from $IMC_SPEC at build time (a path
    dependency of a user's Cargo project)."""
    return data_root("crates") / "imc"


def conformance_root() -> Path:
    """The conformance suite: corpus, cases, testees, runner."""
    return data_root("conformance")


def shipped_specs() -> list[Path]:
    """The full LSTS specs imcgen ships as data (``imcgen/data/IMC-*.xml.gz``), newest
    first: what a log without its own ``IMC.xml.gz`` is read with when its packets fit."""

    def version(p: Path) -> tuple[int, ...]:
        text = p.name.removeprefix("IMC-").removesuffix(".xml.gz")
        return tuple(int(x) for x in text.split(".") if x.isdigit())

    return sorted((_PACKAGE / "data").glob("IMC-*.xml.gz"), key=version, reverse=True)
