"""Python packages generated on the fly for a spec, for the commands that talk IMC
(`imcgen log`, `imcgen net`).

A spec's package is the pure-Python `imc` generated into the user's cache,
``<cache>/packages/<spec MD5>-<stamp>/python/``, where the stamp hashes what the
package is made from besides the spec (imcgen's version, every module of the
generator, the Python templates and runtime), so changed code makes it anew. It is
generated once, under a lock, into a temporary folder renamed into place, so concurrent commands neither
race nor see half a package; it is imported under a name of its own, so it never
shadows an installed `imc`. The cache is $IMCGEN_CACHE_DIR, else
$XDG_CACHE_HOME/imcgen, else ~/.cache/imcgen.
"""

from __future__ import annotations

import fcntl
import hashlib
import importlib.util
import shutil
import sys
from functools import cache
from pathlib import Path
from types import ModuleType

from imcgen import __version__, resources


class PackageError(Exception):
    """No usable package: the message says why."""


def cache_root() -> Path:
    return resources.user_cache_dir() / "packages"


#: the parts of imcgen whose code decides what a generated package holds
STAMP_PACKAGES = ("spec", "codegen")


@cache
def generator_stamp() -> str:
    """What a generated package depends on besides the spec: imcgen's version, every
    module of the generator (the spec and code generation packages: the model, the
    layout, the naming, the rendering and the backends), the Python templates and the
    Python runtime. Any edit to one of them makes a new stamp, so a package generated
    by older code is never served."""
    digest = hashlib.sha256(__version__.encode())
    package = Path(__file__).resolve().parents[1]
    roots = [package / name for name in STAMP_PACKAGES]
    roots += [resources.templates_root() / "python", resources.runtime_root("python")]
    for root in roots:
        for path in sorted(root.rglob("*")):
            if path.is_file() and "__pycache__" not in path.parts and path.suffix != ".pyc":
                name = f"{root.name}/{path.relative_to(root).as_posix()}"
                digest.update(name.encode() + b"\0" + path.read_bytes() + b"\0")
    return digest.hexdigest()[:12]


def spec_file(xml: bytes) -> Path:
    """The spec's bytes as a file in the cache (named by its MD5)."""
    path = cache_root() / "specs" / f"{hashlib.md5(xml).hexdigest()}.xml"
    if not path.is_file():
        path.parent.mkdir(parents=True, exist_ok=True)
        tmp = path.with_name(path.name + ".tmp")
        tmp.write_bytes(xml)
        tmp.replace(path)
    return path


def generated(xml: bytes, who: str = "imcgen", path: Path | None = None) -> tuple[Path, str]:
    """The folder that holds the generated `imc/` of this spec (generated now when
    it is not in the cache, from `path` when the spec is a file of the user's, so that
    its diagnostics name that file) and the module name to import it under."""
    from imcgen.codegen.generate import generate

    md5 = hashlib.md5(xml).hexdigest()
    key = f"{md5}-{generator_stamp()}"
    folder = cache_root() / key
    root = cache_root()
    (root / "locks").mkdir(parents=True, exist_ok=True)
    with open(root / "locks" / key, "w") as lock:
        fcntl.flock(lock, fcntl.LOCK_EX)
        if not (folder / "python" / "imc" / "__init__.py").is_file():
            print(
                f"{who}: generating the Python package of spec {md5} in {folder}", file=sys.stderr
            )
            tmp = root / "locks" / f"{key}.tmp"
            shutil.rmtree(tmp, ignore_errors=True)
            generate(path or spec_file(xml), tmp, ["python"], jobs=1)
            shutil.rmtree(folder, ignore_errors=True)
            tmp.rename(folder)
    return folder / "python", f"_imcgen_pkg_{md5}_{generator_stamp()}"


def load(folder: Path, name: str, fresh: bool = False) -> ModuleType:
    """The package in folder/imc, imported as `name`: once per process, or anew with
    `fresh` (replacing a module of that name imported before)."""
    if name in sys.modules and not fresh:
        return sys.modules[name]
    init = folder / "imc" / "__init__.py"
    spec = importlib.util.spec_from_file_location(
        name, init, submodule_search_locations=[str(folder / "imc")]
    )
    if spec is None or spec.loader is None:
        raise PackageError(f"cannot import the package in {folder}")
    mod = importlib.util.module_from_spec(spec)
    sys.modules[name] = mod
    try:
        spec.loader.exec_module(mod)
    except BaseException:
        del sys.modules[name]
        raise
    return mod


def package(xml: bytes, who: str = "imcgen", path: Path | None = None) -> ModuleType:
    """The generated package of a spec, imported."""
    folder, name = generated(xml, who, path)
    return load(folder, name)


__all__ = [
    "PackageError",
    "cache_root",
    "generated",
    "generator_stamp",
    "load",
    "package",
    "spec_file",
]
