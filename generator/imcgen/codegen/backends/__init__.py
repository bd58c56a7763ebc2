"""Backends: per language, the naming and type maps a template can't express,
and the list of files to render. Each backend module defines:

- ``NAME``: the backend's name (``--backend NAME``), also its output folder;
- ``DESCRIPTION``: one line for ``--help``;
- ``render(spec) -> dict[str, str | bytes]``: relative path to file content,
  already formatted by the language's formatter.
"""

from __future__ import annotations

import importlib
import pkgutil
from types import ModuleType


def names() -> list[str]:
    """The backends' names, in name order, without importing them (a backend's
    module is named as the backend)."""
    return sorted(
        info.name for info in pkgutil.iter_modules(__path__) if not info.name.startswith("_")
    )


def get(name: str) -> ModuleType:
    """One backend's module, imported now (and only it)."""
    mod = importlib.import_module(f"{__name__}.{name}")
    if getattr(mod, "NAME", None) != name or not callable(getattr(mod, "render", None)):
        raise ImportError(f"imcgen.codegen.backends.{name} is not a backend (NAME and render)")
    return mod


def available() -> dict[str, ModuleType]:
    """All backend modules in this package, by NAME, in name order."""
    return {name: get(name) for name in names()}
