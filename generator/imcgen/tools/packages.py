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

One rule chooses the package for a spec, for every command (``package_for``): the
installed `imc` when it lays out every message of the spec as the spec does (the
wire fingerprints, computed by imcgen from the spec) and has the module the command
needs (`imc.lsf`, `imc.net`), else the spec's generated package. A command given no
spec uses the full LSTS spec imcgen ships (``shipped``), never the installed package
by default: that may be a small project spec that merely shares a version number.
"""

from __future__ import annotations

import fcntl
import hashlib
import importlib
import importlib.util
import json
import shutil
import sys
from dataclasses import dataclass
from functools import cache
from pathlib import Path
from types import ModuleType

from imcgen import __version__, report, resources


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
            report.note(f"generating the Python package of spec {md5} in {folder}")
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


# -- choosing the package for a spec ---------------------------------------------------------------


@dataclass
class Package:
    """The ``imc`` package a command decodes with, and what it was chosen for."""

    module: ModuleType
    #: "installed" (the imc on sys.path) or "generated" (from the spec, cached)
    origin: str
    #: the spec as the user knows it: a path, or the name of the spec imcgen ships
    spec: str
    #: the spec's XML (decompressed)
    xml: bytes
    folder: Path | None = None

    @property
    def md5(self) -> str:
        return hashlib.md5(self.xml).hexdigest()

    @property
    def name(self) -> str:
        return self.module.__name__

    def submodule(self, name: str) -> ModuleType:
        """``imc.<name>`` of this package (``lsf``, ``net``)."""
        return importlib.import_module(f"{self.module.__name__}.{name}")

    @property
    def lsf(self) -> ModuleType:
        return self.submodule("lsf")

    def describe(self) -> str:
        """e.g. ``IMC 5.4.31 (MD5 2240..., generated) from Data/IMC.xml.gz``."""
        m = self.module
        return f"IMC {m.SPEC_VERSION} (MD5 {m.SPEC_MD5}, {self.origin}) from {self.spec}"


def read_spec(path: Path) -> bytes:
    """A spec file's XML (gzipped or not), or a PackageError naming the file."""
    from imcgen.spec.source import MAX_SPEC_BYTES, gunzip

    try:
        if not path.is_file():
            raise PackageError(
                f"{path}: no such spec file" if not path.exists() else f"{path}: not a file"
            )
        data = path.read_bytes()
    except OSError as e:
        raise PackageError(f"{path}: cannot read the spec: {e.strerror or e}") from None
    if len(data) > MAX_SPEC_BYTES:
        raise PackageError(f"{path}: cannot read the spec: larger than {MAX_SPEC_BYTES} bytes")
    try:
        return gunzip(data)
    except ValueError as e:  # a corrupt or cut gzip, too much XML
        raise PackageError(f"{path}: cannot read the spec: {e}") from None


def fingerprints(xml: bytes, path: Path | None = None) -> dict[int, str]:
    """The spec's wire fingerprints by message id, computed by imcgen (the spec is
    loaded and checked: a broken one is a PackageError with the first diagnostic,
    naming ``path``, the user's own file, and its line), cached by the spec's MD5."""
    from imcgen.spec.diagnostics import SpecError
    from imcgen.spec.fingerprint import message_fingerprints
    from imcgen.spec.loader import load

    cached = cache_root() / "specs" / f"{hashlib.md5(xml).hexdigest()}.fingerprints.json"
    if cached.is_file():
        try:
            return {int(k): v for k, v in json.loads(cached.read_text()).items()}
        except (OSError, ValueError):
            pass  # a damaged cache entry is made again
    try:
        prints = dict(message_fingerprints(load(path if path is not None else spec_file(xml))))
    except SpecError as e:
        first = str(e.diagnostics[0]) if e.diagnostics else f"{path}: unreadable spec"
        more = len(e.diagnostics) - 1
        raise PackageError(
            first + (f" (and {more} more: imcgen check {path})" if more > 0 and path else "")
        ) from None
    cached.parent.mkdir(parents=True, exist_ok=True)
    tmp = cached.with_name(cached.name + f".{id(prints)}.tmp")
    tmp.write_text(json.dumps(prints))
    tmp.replace(cached)
    return prints


def installed() -> ModuleType | None:
    """The ``imc`` package on sys.path, or None."""
    try:
        return importlib.import_module("imc")
    except ImportError:
        return None


def package_for(
    xml: bytes,
    path: Path | None = None,
    *,
    spec: str | None = None,
    who: str = "imcgen",
    needs: str | None = None,
) -> Package:
    """The package for a spec: the installed ``imc`` when its wire fingerprints are the
    spec's for every message of the spec, it has ``imc.<needs>`` and today's API
    (``Message.to_dict``), else the spec's own
    package generated into the cache. ``path``: the user's file (diagnostics name it);
    ``spec``: how the spec is named in what the command prints (default ``path``)."""
    prints = fingerprints(xml, path)
    name = spec or (str(path) if path is not None else f"spec {hashlib.md5(xml).hexdigest()}")
    mine = installed()
    if mine is not None:
        theirs = getattr(mine, "WIRE_FINGERPRINTS", {})
        same = all(theirs.get(i) == fp for i, fp in prints.items())
        has = needs is None or importlib.util.find_spec(f"{mine.__name__}.{needs}") is not None
        # a package from before to_json() gave the text (and to_dict() the dict) has
        # not the API the tools call
        current = hasattr(getattr(mine, "Message", None), "to_dict")
        if same and has and current:
            return Package(mine, "installed", name, xml)
    folder, modname = generated(xml, who, path)
    return Package(load(folder, modname), "generated", name, xml, folder)


def shipped() -> tuple[Path, bytes]:
    """The newest full LSTS spec imcgen ships (IMC 5.4.31 today) and its XML."""
    specs = resources.shipped_specs()
    if not specs:
        raise PackageError("imcgen's own IMC spec (imcgen/data/IMC-*.xml.gz) is missing: reinstall")
    return specs[0], read_spec(specs[0])


def shipped_package(who: str = "imcgen", needs: str | None = None) -> Package:
    """The package of the spec imcgen ships, named as such."""
    path, xml = shipped()
    label = f"{path.name.removesuffix('.xml.gz')}, the LSTS spec shipped with imcgen"
    return package_for(xml, None, spec=label, who=who, needs=needs)


__all__ = [
    "Package",
    "PackageError",
    "cache_root",
    "fingerprints",
    "generated",
    "generator_stamp",
    "installed",
    "load",
    "package",
    "package_for",
    "read_spec",
    "shipped",
    "shipped_package",
    "spec_file",
]
