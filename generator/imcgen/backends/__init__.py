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


def available() -> dict[str, ModuleType]:
    """All backend modules in this package, by NAME, in name order."""
    found: dict[str, ModuleType] = {}
    for info in pkgutil.iter_modules(__path__):
        if info.name.startswith("_"):
            continue
        mod = importlib.import_module(f"{__name__}.{info.name}")
        name = getattr(mod, "NAME", None)
        if isinstance(name, str) and callable(getattr(mod, "render", None)):
            found[name] = mod
    return dict(sorted(found.items()))
