"""A cache of loaded and checked specs, so that a build step that runs `imcgen generate`
on every build does not parse and check an unchanged spec each time.

An entry is the pickled model of one spec file and its warnings, in imcgen's user cache
(resources.user_cache_dir()/specs-<version>/), named by a key made of:

- the MD5 of the spec's bytes (an edited spec is a new key: never served stale),
- the path as given (the model keeps it, and diagnostics name it),
- whether it was checked,
- imcgen's version and the MD5 of the loader's own source (model, loader, checker), so
  that a changed loader in a checkout never reads a model an older one made.

Only a spec that loaded without errors is cached. Any problem with the cache (no
folder, unwritable, a corrupt, truncated or foreign entry) falls back to loading the
spec: the cache can make `load` faster, never different. The folder keeps at most
MAX_ENTRIES entries, the least recently written removed first.
"""

from __future__ import annotations

import hashlib
import os
import pickle
from functools import cache
from pathlib import Path

from imcgen import __version__
from imcgen.resources import user_cache_dir
from imcgen.spec.diagnostics import Diagnostic
from imcgen.spec.model import Spec

#: the most specs the cache holds (a live preview of an edited spec adds one per save)
MAX_ENTRIES = 32

#: the package whose modules decide what a loaded model holds (every module of it)
_PACKAGE = Path(__file__).resolve().parent


@cache
def _source_md5() -> str:
    h = hashlib.md5(__version__.encode())
    for path in sorted(_PACKAGE.glob("*.py")):
        h.update(path.name.encode() + b"\0" + path.read_bytes())
    return h.hexdigest()


def folder() -> Path:
    return user_cache_dir() / f"specs-{__version__}"


def key(path: str, data: bytes, checked: bool) -> str:
    """The entry's name for the spec file at `path` holding `data`."""
    h = hashlib.sha256()
    for part in (_source_md5(), path, "checked" if checked else "unchecked"):
        h.update(part.encode("utf-8", "surrogateescape") + b"\0")
    h.update(hashlib.md5(data).digest())
    return h.hexdigest()


def get(entry: str, path: str, md5: str) -> tuple[Spec, list[Diagnostic]] | None:
    """The cached model and its warnings, or None when there is none or it cannot be
    read."""
    try:
        with (folder() / f"{entry}.pickle").open("rb") as f:
            spec, warnings = pickle.load(f)
    except Exception:  # noqa: BLE001 - missing, truncated, corrupt, foreign: load anew
        return None
    if not isinstance(spec, Spec) or spec.md5 != md5 or spec.path != path:
        return None
    if not isinstance(warnings, list) or not all(isinstance(w, Diagnostic) for w in warnings):
        return None
    return spec, warnings


def put(entry: str, spec: Spec, warnings: list[Diagnostic] | None = None) -> None:
    """Keep the model and its warnings; silently nothing where the cache cannot be
    written."""
    where = folder()
    tmp = where / f"{entry}.{os.getpid()}.tmp"
    try:
        where.mkdir(parents=True, exist_ok=True)
        with tmp.open("wb") as f:
            pickle.dump((spec, list(warnings or [])), f, protocol=pickle.HIGHEST_PROTOCOL)
        os.replace(tmp, where / f"{entry}.pickle")
        _prune(where)
    except Exception:  # noqa: BLE001 - a full disk, a read-only home, an unpicklable model
        try:
            tmp.unlink()
        except OSError:
            pass


def _prune(where: Path) -> None:
    entries = sorted(
        (p.stat().st_mtime_ns, p) for p in where.iterdir() if p.suffix in (".pickle", ".tmp")
    )
    for _, p in entries[:-MAX_ENTRIES] if len(entries) > MAX_ENTRIES else ():
        try:
            p.unlink()
        except OSError:
            pass
