"""Backends: per language, the spellings a template can't express (identifiers, type
names, literals) over the layout layer, and the list of files to render.

A backend is a module of this package named as the backend, which is a `Backend`:
everything `imcgen.codegen.generate` reads of it is named there. A module may leave
out the attributes marked optional; `get` gives it their defaults.
"""

from __future__ import annotations

import importlib
import pkgutil
from typing import TYPE_CHECKING, Protocol, cast

if TYPE_CHECKING:
    from imcgen.codegen.layout import Layout

#: what one backend renders: relative path to file content
Files = dict[str, str | bytes]


class Backend(Protocol):
    """The interface of a backend module.

    - ``NAME``: the backend's name (``--backend NAME``), also its output folder;
    - ``DESCRIPTION``: one line for ``--help``;
    - ``render(layout)``: relative path to file content, already in the language's
      formatter style, for the spec of `layout` (the one layout of the run, built
      once and passed to every backend: what a backend derives from it for another
      backend too, it keeps with `Layout.derived`);
    - ``PARTS`` (optional, default none): folders of its own output it can render one
      by one, as ``render_part(layout, part)`` (files whose paths start with
      ``part/``), so that ``generate`` may render them in several processes;
    - ``COST`` (optional, default 2.0): about how long it takes to render a large
      spec (IMC 5.4.31), relative to the others: ``generate`` deals the backends to
      its processes by it. Only the split depends on it, never the output.
    """

    NAME: str
    DESCRIPTION: str
    PARTS: tuple[str, ...]
    COST: float

    def render(self, layout: Layout, /) -> Files: ...

    def render_part(self, layout: Layout, part: str, /) -> Files: ...


#: the optional attributes' defaults
DEFAULTS: dict[str, object] = {"PARTS": (), "COST": 2.0}


def _no_parts(layout: Layout, part: str) -> Files:
    raise ValueError(f"this backend renders no part {part!r} (it has no PARTS)")


def names() -> list[str]:
    """The backends' names, in name order, without importing them (a backend's
    module is named as the backend)."""
    return sorted(
        info.name for info in pkgutil.iter_modules(__path__) if not info.name.startswith("_")
    )


def get(name: str) -> Backend:
    """One backend, its module imported now (and only it), the optional attributes
    it leaves out given their defaults."""
    mod = importlib.import_module(f"{__name__}.{name}")
    if getattr(mod, "NAME", None) != name or not callable(getattr(mod, "render", None)):
        raise ImportError(f"imcgen.codegen.backends.{name} is not a backend (NAME and render)")
    for attr, default in DEFAULTS.items():
        if not hasattr(mod, attr):
            setattr(mod, attr, default)
    if not hasattr(mod, "render_part"):
        mod.render_part = _no_parts  # type: ignore[attr-defined]
    return cast(Backend, mod)


def available() -> dict[str, Backend]:
    """All backends in this package, by NAME, in name order."""
    return {name: get(name) for name in names()}
