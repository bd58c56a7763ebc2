"""Opening a log with a spec that fits it (``opened_log``; see ``imcgen.tools.log.reader``
for the rule), finding the logs under a path, and reading a log whole with what came
before a fault kept (``read_all``)."""

from __future__ import annotations

import importlib
import os
import warnings
from collections import Counter
from collections.abc import Sequence
from pathlib import Path
from types import ModuleType
from typing import Any, NamedTuple

from imcgen.tools import packages as pkgcache
from imcgen.tools.packages import Package, PackageError

DATA_NAMES = ("Data.lsf.gz", "Data.lsf", "Data.lsf.bz2")


SPEC_NAMES = ("IMC.xml.gz", "IMC.xml")


HEADER_COLUMNS = ("timestamp", "src", "src_ent", "dst", "dst_ent")


#: packets looked at to tell whether a log without its own spec fits the shipped one
FIT_SAMPLE = 20_000


#: exit status of a command that read a log only in part (a cut or corrupt gzip or bz2
#: stream, bytes after the last gzip member): what came before the fault was written
PARTIAL = 3


class LogCommandError(Exception):
    """Bad input for a log command: one line for the user."""


def is_log_error(e: BaseException) -> bool:
    """Whether ``e`` is the ``LogError`` of some package's ``imc.lsf`` (each generated
    package has its own class, defined in ``imc.lsf.base`` since ``imc.lsf`` is a
    package of modules)."""
    module = type(e).__module__
    return type(e).__name__ == "LogError" and (module.endswith(".lsf") or ".lsf." in module)


def spec_bytes(path: Path) -> bytes:
    """A spec file's XML (gzipped or not)."""
    try:
        return pkgcache.read_spec(path)
    except PackageError as e:
        raise LogCommandError(str(e)) from None


def installed_package() -> ModuleType | None:
    """The installed ``imc`` with its ``imc.lsf``, or None."""
    mod = pkgcache.installed()
    if mod is None or importlib.util.find_spec(f"{mod.__name__}.lsf") is None:
        return None
    return mod


def package_for(xml: bytes, where: str | Path | None = None) -> Package:
    """The package that reads logs of this spec (``imcgen.tools.packages.package_for``,
    the rule every command follows); ``where`` names the spec file."""
    path = Path(where) if where is not None and Path(where).is_file() else None
    try:
        return pkgcache.package_for(
            xml, path, spec=str(where) if where else None, who="imcgen log", needs="lsf"
        )
    except PackageError as e:
        raise LogCommandError(str(e)) from None


def find_spec(path: Path) -> Path | None:
    """The log's own spec: ``IMC.xml.gz`` or ``IMC.xml`` in its folder."""
    base = path if path.is_dir() else path.parent
    for n in SPEC_NAMES:
        if (base / n).is_file():
            return base / n
    return None


class OpenLog(NamedTuple):
    """A log opened for reading, with what was chosen to read it."""

    pkg: Package
    reader: Any
    #: where the spec came from: "given" (--spec), "log" (its own IMC.xml), "shipped"
    chosen: str
    #: the timestamp of the log's first packet (what --from +S counts from)
    start: float
    #: the problems known once it was opened (the spec against the package)
    spec_problems: tuple[str, ...]
    path: Path

    @property
    def lsf(self) -> ModuleType:
        return self.pkg.lsf

    def faults(self) -> list[str]:
        """What the last read met in the data (a cut or corrupt stream, bytes after
        the last gzip member): the reason for a partial exit status."""
        return [p for p in self.reader.problems if p not in self.spec_problems]


def _data_file(path: Path) -> Path:
    if not path.exists():
        raise LogCommandError(f"{path}: no such file or folder")
    if path.is_dir():
        found = [path / n for n in DATA_NAMES if (path / n).is_file()]
        if not found:
            raise LogCommandError(f"{path}: not a log folder (no {' or '.join(DATA_NAMES)})")
        path = found[0]
    if not path.is_file():
        raise LogCommandError(f"{path}: not a file")
    if not os.access(path, os.R_OK):
        raise LogCommandError(f"{path}: cannot read it (permission denied)")
    return path


def open_log(path: Path, spec: Path | None = None) -> tuple[Package, Any]:
    """A log's package and its reader, the log read into memory (``read_all``: what
    came before a fault is kept, and the fault is one of ``reader.problems``);
    ``opened_log`` gives what was chosen too, without reading."""
    log = opened_log(path, spec)
    read_all(log)
    return log.pkg, log.reader


def opened_log(path: Path, spec: Path | None = None) -> OpenLog:
    """A log and the package that decodes it (see the module's text for the order the
    spec is chosen in). LogCommandError when the path is no log, the spec is missing
    or broken, or no spec fits."""
    data = _data_file(path)
    own = find_spec(path)
    try:
        if spec is not None:
            xml = pkgcache.read_spec(spec)
            pkg = pkgcache.package_for(xml, spec, who="imcgen log", needs="lsf")
            chosen = "given"
        elif own is not None:
            try:
                xml = pkgcache.read_spec(own)
                pkg = pkgcache.package_for(xml, own, who="imcgen log", needs="lsf")
            except PackageError as e:
                raise PackageError(f"{e} (the log's own spec; pass --spec to read it with another)")
            chosen = "log"
        else:
            pkg = pkgcache.shipped_package("imcgen log", needs="lsf")
            xml = None
            chosen = "shipped"
    except PackageError as e:
        raise LogCommandError(str(e)) from None
    lsf = pkg.lsf
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        try:
            reader = lsf.open(path, spec=lsf.LogSpec.parse(xml) if xml is not None else None)
        except lsf.LogError as e:
            raise LogCommandError(str(e)) from None
        spec_problems = tuple(reader.problems)  # before any read: the spec's alone
        sample = _probe(reader, data, lsf, FIT_SAMPLE if chosen == "shipped" else 1)
    if chosen == "shipped":
        misfit = _misfits(pkg.module, sample)
        if misfit:
            raise LogCommandError(
                f"{path}: no spec fits it: it has no IMC.xml.gz and {misfit} do not fit "
                f"{pkg.spec}: pass --spec IMC.xml (the spec it was written with)"
            )
    return OpenLog(pkg, reader, chosen, sample[0][2], spec_problems, path)


def _probe(reader: Any, data: Path, lsf: ModuleType, n: int) -> list[tuple[int, int, float]]:
    """(id, payload size, timestamp) of the log's first ``n`` packets; LogCommandError
    when it has none (not an LSF log, or empty) or cannot be read at all."""
    got: list[tuple[int, int, float]] = []
    fault = None
    try:
        for p in reader.packets():
            got.append((p.mgid, len(p.data) - 22, p.timestamp))
            if len(got) >= n:
                break
    except lsf.LogError as e:
        fault = str(e)
    except OSError as e:
        raise LogCommandError(f"{data}: cannot read it ({e.strerror or e})") from None
    if not got:
        if fault is not None:
            raise LogCommandError(fault)
        size = reader.stats.skipped_bytes
        if size:
            raise LogCommandError(f"{data}: not an LSF log: no IMC packet in its {size:,} bytes")
        raise LogCommandError(f"{data}: an empty log: no packets in it")
    return got


def _misfits(imc: ModuleType, sample: list[tuple[int, int, float]]) -> str:
    """The packets of the sample that do not fit the package's spec, as text ('' if all
    fit): an id it does not have, or a size that is not the message's."""
    by_id = {cls.ID: cls for cls in imc.MESSAGES}
    bad: Counter[tuple[int, int]] = Counter()
    for mgid, size, _ in sample:
        cls = by_id.get(mgid)
        fixed = getattr(cls, "FIXED_SIZE", None)
        if (
            cls is None
            or (fixed is not None and size != fixed)
            or size < getattr(cls, "MIN_SIZE", 0)
        ):
            bad[(mgid, size)] += 1
    if not bad:
        return ""
    items = []
    for (mgid, size), n in bad.most_common(3):
        cls = by_id.get(mgid)
        what = f"id {mgid}" if cls is None else f"{cls.ABBREV} (id {mgid})"
        items.append(f"{what} of {size} bytes x{n}")
    more = sum(bad.values())
    return f"{more:,} of its first {len(sample):,} packets ({', '.join(items)})"


def read_all(log: OpenLog) -> list[str]:
    """Reads the log once into memory (``reader.load()``: what was read before a fault
    is kept, and the fault is one of ``reader.problems``); returns the faults met
    (empty when the whole log was read)."""
    log.reader.load()
    return log.faults()


def find_logs(paths: Sequence[Path]) -> list[Path]:
    """Log folders and data files under the paths (a tree of log folders)."""
    out: list[Path] = []
    for p in paths:
        if p.is_file():
            out.append(p)
        elif p.is_dir():
            if any((p / n).is_file() for n in DATA_NAMES):
                out.append(p)
            else:
                found = sorted({q.parent for n in DATA_NAMES for q in p.rglob(n) if q.is_file()})
                if not found:
                    raise LogCommandError(
                        f"{p}: not a log folder, and no log folder in it "
                        f"(no {' or '.join(DATA_NAMES)})"
                    )
                out.extend(found)
        else:
            raise LogCommandError(f"{p}: no such file or folder")
    return out
