"""LSF logs with the package of their own spec: the library under ``imcgen log``.

A log is always read with a spec that fits it, and says which (``opened_log``): the one
given (``--spec``); else the log's own ``IMC.xml.gz`` (DUNE writes it beside the data);
else the full LSTS spec imcgen ships (``imcgen/data/IMC-5.4.31.xml.gz``), when the log's
packets fit it: every message id in it, every size the message's (fixed, or at least
its minimum). A log that fits no spec is refused with the ``--spec`` hint, never read
with a package that does not know its messages. The package for the spec is chosen by
``imcgen.tools.packages.package_for``: the installed ``imc`` when its wire fingerprints
are the spec's, else a pure-Python package generated from the spec and cached by its
MD5 (``$IMCGEN_CACHE_DIR/packages/``, else ``$XDG_CACHE_HOME/imcgen/packages/``, else
``~/.cache/imcgen/packages/``), so a second run costs nothing. The reading itself is
the package's ``imc.lsf``.

From Python, ``imcgen.tools.log.open(path, spec=None)`` gives that reader.
"""

from __future__ import annotations

import csv
import hashlib
import importlib
import io
import json
import math
import os
import sys
import time
import warnings
import zlib
from collections import Counter
from collections.abc import Iterable, Iterator, Sequence
from dataclasses import dataclass, field
from datetime import UTC, datetime
from pathlib import Path
from types import ModuleType
from typing import Any, NamedTuple, Self, TextIO

from imcgen import report
from imcgen.forked import map_forked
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
    package has its own class)."""
    return type(e).__name__ == "LogError" and type(e).__module__.endswith(".lsf")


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
    """Reads the log once into memory (``reader.load()``), keeping what was read before
    a fault (a corrupt compressed stream: the runtime's own ``load`` drops it); returns
    the faults met (empty when the whole log was read)."""
    reader = log.reader
    if getattr(reader, "_kept", None) is not None:
        return log.faults()
    blocks: list[Any] = []
    try:
        blocks.extend(reader._blocks())  # what came before a fault stays in the list
    except log.lsf.LogError as e:
        reader._read_problems.append(str(e))
    reader._kept = (blocks, reader.stats, list(reader._read_problems))
    return log.faults()


def gzip_members(path: Path) -> int | None:
    """How many gzip members the log's data file holds (None: it is not gzip), up to
    a fault."""
    data = _data_file(path)
    with data.open("rb") as f:
        if f.read(2) != b"\x1f\x8b":
            return None
        f.seek(0)
        members = 0
        d = zlib.decompressobj(31)
        started = False
        while chunk := f.read(1 << 20):
            while chunk:
                try:
                    d.decompress(chunk)
                except zlib.error:
                    return members
                started = True
                if not d.eof:
                    break
                members += 1
                chunk = d.unused_data
                started = False
                if chunk and chunk[:2] != b"\x1f\x8b"[: len(chunk[:2])]:
                    return members
                d = zlib.decompressobj(31)
        return members + (1 if started else 0)


# -- times -----------------------------------------------------------------------------------------


class When(float):
    """A time given on the command line: seconds since the epoch, or since the log's
    first packet (``relative``). A float, so that code which does not ``resolve`` it
    still compares it (as seconds since the epoch)."""

    relative: bool

    def __new__(cls, value: float, relative: bool = False) -> Self:
        self = super().__new__(cls, value)
        self.relative = relative
        return self

    def __eq__(self, other: object) -> bool:
        if isinstance(other, When):
            return float(self) == float(other) and self.relative == other.relative
        return float(self) == other

    def __hash__(self) -> int:
        return hash((float(self), self.relative))

    def __repr__(self) -> str:
        return f"When({float(self)!r}, relative={self.relative})"

    def __reduce__(self) -> tuple[Any, ...]:
        return (When, (float(self), self.relative))

    def at(self, start: float) -> float:
        """The timestamp: seconds since the epoch."""
        return float(self) + start if self.relative else float(self)


#: a plain number below this is seconds since the log's start, not since the epoch (2001)
EPOCH_FLOOR = 1e9


def parse_when(text: str) -> When:
    """``--from``/``--to``: ISO 8601 (UTC unless it names an offset, e.g.
    2026-12-17T08:24:35Z), ``+S`` seconds since the log's first packet, or a number: S
    since the epoch, or since the log's first packet when below 1e9 (2001)."""
    t = text.strip()
    try:
        if t.startswith("+"):
            return When(float(t[1:]), True)
        v = float(t)
        return When(v, abs(v) < EPOCH_FLOOR)
    except ValueError:
        pass
    try:
        d = datetime.fromisoformat(t)
    except ValueError:
        import argparse

        raise argparse.ArgumentTypeError(
            f"{text!r}: not a time (ISO 8601 such as 2026-12-17T08:24:35Z, +S seconds since "
            "the log's start, or seconds since the epoch)"
        ) from None
    if d.tzinfo is None:
        d = d.replace(tzinfo=UTC)
    return When(d.timestamp(), False)


def resolve(filters: dict[str, Any], start: float) -> dict[str, Any]:
    """The filters with --from/--to as timestamps (relative ones from ``start``)."""
    out = dict(filters)
    for k in ("start", "end"):
        v = out.get(k)
        if isinstance(v, When):
            out[k] = v.at(start)
    return out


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


# -- progress --------------------------------------------------------------------------------------


class Progress:
    """A one-line progress report on stderr, when it is a terminal and the work has
    taken longer than a second."""

    def __init__(self, what: str, total: int | None = None, stream: TextIO | None = None) -> None:
        self.what = what
        self.total = total
        self.stream = stream or sys.stderr
        self.start = time.monotonic()
        self.last = 0.0
        self.shown = False
        tty = bool(getattr(self.stream, "isatty", lambda: False)())
        self.enabled = tty and not report.quiet

    def update(self, done: int) -> None:
        if not self.enabled:
            return
        now = time.monotonic()
        if now - self.start < 1.0 or now - self.last < 0.2:
            return
        self.last = now
        if self.total:
            width = 30
            k = min(width, width * done // max(1, self.total))
            bar = "#" * k + "." * (width - k)
            text = f"\r{self.what} [{bar}] {done}/{self.total}"
        else:
            text = f"\r{self.what}: {done:,} ({now - self.start:.1f} s)"
        self.stream.write(text)
        self.stream.flush()
        self.shown = True

    def done(self) -> None:
        if self.shown:
            self.stream.write("\n")
            self.stream.flush()


# -- info ------------------------------------------------------------------------------------------


@dataclass
class LogInfo:
    path: str
    packets: int
    counts: dict[str, int]
    systems: dict[int, str]
    entities: dict[tuple[int, int], str]
    time_first: float | None
    time_last: float | None
    time_min: float | None
    time_max: float | None
    spec: dict[str, Any]
    skipped: dict[str, int]
    raw: dict[str, int]
    problems: list[str] = field(default_factory=list)
    #: gzip members in the data file (None: not gzip)
    gzip_members: int | None = None

    def to_json(self) -> dict[str, Any]:
        return {
            "path": self.path,
            "packets": self.packets,
            "counts": self.counts,
            "systems": {f"0x{k:04X}": v for k, v in sorted(self.systems.items())},
            "entities": {f"0x{s:04X}/{e}": v for (s, e), v in sorted(self.entities.items())},
            "time": {
                "first": self.time_first,
                "last": self.time_last,
                "min": self.time_min,
                "max": self.time_max,
            },
            "spec": self.spec,
            "skipped": self.skipped,
            "raw": self.raw,
            "gzip_members": self.gzip_members,
            "problems": self.problems,
        }


def spec_used(log: OpenLog) -> str:
    """Which spec a log is read with, and why, for the user."""
    pkg = log.pkg
    if log.chosen == "given":
        return f"{pkg.spec} (--spec)"
    if log.chosen == "log":
        return f"{pkg.spec} (the log's own)"
    return f"{pkg.spec} (the log has no IMC.xml.gz; its packets fit this spec)"


def info(path: Path, spec: Path | None = None) -> LogInfo:
    """What a log holds. PartialResult (holding the LogInfo) when the read met a fault."""
    log = opened_log(path, spec)
    reader, imc = log.reader, log.pkg.module
    systems: dict[int, str] = {}
    entities: dict[tuple[int, int], str] = {}
    announce = getattr(imc, "Announce", None)
    entity_info = getattr(imc, "EntityInfo", None)
    wanted = [c for c in (announce, entity_info) if c is not None]
    error: str | None = None
    try:
        # every packet is framed and counted; only these two are decoded
        for m in reader.messages(wanted) if wanted else reader.packets([]):
            if announce is not None and isinstance(m, announce):
                systems[m.src] = m.sys_name
            elif entity_info is not None and isinstance(m, entity_info):
                entities[(m.src, m.id)] = m.label
    except log.lsf.LogError as e:
        error = str(e)
    st = reader.stats
    skipped: dict[str, int] = {}
    for s in st.skipped:
        skipped[s.reason] = skipped.get(s.reason, 0) + s.length
    ls = reader.log_spec
    spec_info: dict[str, Any] = {
        "used": spec_used(log),
        "package": f"IMC {imc.SPEC_VERSION} (MD5 {imc.SPEC_MD5}, {log.pkg.origin})",
        "implementation": getattr(imc, "IMPLEMENTATION", "?"),
    }
    if ls is not None:
        spec_info.update(
            log=f"IMC {ls.version} (MD5 {ls.md5}, {len(ls.names)} messages)",
            compatible=reader.compatible,
            differ=reader.differ,
            missing=reader.missing,
        )
    faults = log.faults() + ([error] if error is not None else [])
    result = LogInfo(
        path=str(path),
        packets=st.packets,
        counts={reader.name_of(i): c for i, c in sorted(st.counts.items())},
        systems=systems,
        entities=entities,
        time_first=st.first_time,
        time_last=st.last_time,
        time_min=st.min_time,
        time_max=st.max_time,
        spec=spec_info,
        skipped=skipped,
        raw={reader.name_of(i): c for i, c in sorted(st.raw.items())},
        problems=list(reader.problems) + ([error] if error is not None else []),
        gzip_members=gzip_members(path),
    )
    if faults:
        raise PartialResult(result, faults[-1])
    return result


class PartialResult(Exception):
    """What could be read before an error, and the error."""

    def __init__(self, result: Any, error: str) -> None:
        super().__init__(error)
        self.result = result
        self.error = error


def format_info(i: LogInfo) -> str:
    lines = [f"log      {i.path}"]
    for k, v in i.spec.items():
        if isinstance(v, list):
            v = ", ".join(v) or "-"
        lines.append(f"spec     {k}: {v}")
    span = ""
    if i.time_first is not None and i.time_last is not None:
        span = f"{i.time_first:.3f} .. {i.time_last:.3f} ({i.time_last - i.time_first:.1f} s)"
        if (
            i.time_min is not None
            and i.time_max is not None
            and (i.time_min, i.time_max) != (i.time_first, i.time_last)
        ):
            span += f"; min {i.time_min:.3f}, max {i.time_max:.3f}"
    lines.append(f"time     {span or '-'}")
    lines.append(f"packets  {i.packets:,}")
    if i.gzip_members is not None:
        lines.append(f"gzip     {i.gzip_members:,} member(s)")
    skipped = ", ".join(f"{r} {n:,}" for r, n in sorted(i.skipped.items())) or "0"
    lines.append(f"skipped  {skipped} bytes")
    if i.raw:
        lines.append("raw      " + ", ".join(f"{k} {v:,}" for k, v in i.raw.items()))
    lines.append("systems")
    for s, name in sorted(i.systems.items()):
        lines.append(f"  0x{s:04X}  {name}")
    lines.append("entities")
    for (s, e), label in sorted(i.entities.items()):
        sysname = i.systems.get(s, f"0x{s:04X}")
        lines.append(f"  {sysname}/{e:<3}  {label}")
    lines.append("messages")
    width = max((len(k) for k in i.counts), default=0)
    for k, v in sorted(i.counts.items(), key=lambda kv: (-kv[1], kv[0])):
        lines.append(f"  {k:<{width}}  {v:>9,}")
    for p in i.problems:
        lines.append(f"warning  {p}")
    return "\n".join(lines)


# -- dump, decode ----------------------------------------------------------------------------------


def _raw_json(reader: Any, p: Any) -> dict[str, Any]:
    return {
        "abbrev": reader.name_of(p.mgid),
        "mgid": p.mgid,
        "timestamp": p.timestamp,
        "src": p.src,
        "src_ent": p.src_ent,
        "dst": p.dst,
        "dst_ent": p.dst_ent,
        "raw": p.payload.hex(),
    }


def _dumps(obj: Any) -> str:
    return json.dumps(obj, ensure_ascii=False, allow_nan=False, separators=(",", ":"))


def dump_lines(
    reader: Any, *, raw: bool = False, progress: Progress | None = None, **filters: Any
) -> Iterator[str]:
    """Canonical JSON lines of a log's messages (raw packets as hex with ``raw``)."""
    lsf = sys.modules[type(reader).__module__]
    source = reader.packets(**filters) if raw else reader.messages(**filters)
    for n, m in enumerate(source, 1):
        if raw:
            yield _dumps({**_raw_json(reader, m), "raw": m.data.hex()})
        elif isinstance(m, lsf.Packet):
            yield _dumps(_raw_json(reader, m))
        else:
            yield _dumps(m.to_json())
        if progress is not None and n % 1000 == 0:
            progress.update(n)


def decode_lines(imc: ModuleType, chunks: Iterable[bytes]) -> Iterator[tuple[bool, str]]:
    """(ok, JSON line) for each packet or skipped range in a byte stream."""
    for ev in imc.frames(chunks):
        if isinstance(ev, imc.Skipped):
            yield False, _dumps({"skipped": ev.length, "offset": ev.offset, "reason": ev.reason})
            continue
        try:
            yield True, _dumps(imc.decode(ev.data).to_json())
        except imc.IMCError as e:
            yield False, _dumps({"offset": ev.offset, "error": e.kind, "detail": e.detail})


# -- export ----------------------------------------------------------------------------------------


def text_cell(v: str) -> str:
    """A plaintext value for a table: the text itself when it is UTF-8, else (some byte
    is not) its bytes read as Latin-1, one character per byte, as the canonical JSON
    writes every text, so that no byte is lost."""
    try:
        v.encode("utf-8")
    except UnicodeEncodeError:
        return v.encode("utf-8", "surrogateescape").decode("latin-1")
    return v


def _cell(v: Any, imc: ModuleType) -> Any:
    if isinstance(v, imc.Message):
        return _dumps({"abbrev": v.ABBREV, "fields": v.to_json()["fields"]})
    if isinstance(v, list):
        return _dumps(
            [
                None if x is None else {"abbrev": x.ABBREV, "fields": x.to_json()["fields"]}
                for x in v
            ]
        )
    if isinstance(v, bytes):
        return v.hex()
    if isinstance(v, str):
        return text_cell(v)
    if isinstance(v, float) and not math.isfinite(v):
        return "NaN" if math.isnan(v) else ("Infinity" if v > 0 else "-Infinity")
    if isinstance(v, int) and type(v) is not int:
        return int(v)  # an IntEnum or IntFlag: its number, as the table's column holds it
    return v


def message_names(reader: Any, messages: Sequence[str] | None) -> list[str]:
    """The messages to export: those asked for, or every message the log holds
    that the package decodes."""
    if messages:
        return list(messages)
    reader.load()
    return [reader.name_of(i) for i in sorted(reader.stats.counts) if i in reader.decodable]


def has_numpy() -> bool:
    try:
        import numpy  # noqa: F401
    except ImportError:
        return False
    return True


def export_csv(
    reader: Any,
    imc: ModuleType,
    out: Path,
    messages: Sequence[str] | None,
    fields: Sequence[str] | None,
    **filters: Any,
) -> dict[str, int]:
    """One CSV file per message in folder ``out``: header columns then fields. With
    numpy the columns come from ``reader.table``; without it, from the decoded
    messages (the same cells, slower)."""
    out.mkdir(parents=True, exist_ok=True)
    rows: dict[str, int] = {}
    tables = has_numpy()
    for name in message_names(reader, messages):
        keep = _fields_of(reader, imc, name, fields)
        if tables:
            table = reader.table(name, keep, **filters)
            names = list(table.names)
            lists = [table[k].tolist() for k in names]
            body: Iterable[Sequence[Any]] = zip(*lists, strict=True)
        else:
            names, body = _message_rows(reader, imc, name, keep, filters)
        n = 0
        with (out / f"{name}.csv").open("w", newline="", encoding="utf-8") as f:
            w = csv.writer(f)
            w.writerow(names)
            for row in body:
                w.writerow([_cell(v, imc) for v in row])
                n += 1
        rows[name] = n
    return rows


def _message_rows(
    reader: Any, imc: ModuleType, name: str, keep: list[str] | None, filters: dict[str, Any]
) -> tuple[list[str], Iterator[list[Any]]]:
    """A message's header columns and fields, row by row, from the decoded messages
    (what ``reader.table`` gives, without numpy)."""
    ident = reader.id_of(name)
    cls = next((c for c in imc.MESSAGES if c.ID == ident), None)
    if cls is None or ident not in reader.decodable:
        raise LogCommandError(f"{name}: this package does not decode it in this log")
    infos = [fi for fi in cls._FIELDS if keep is None or fi.key in keep]

    def rows() -> Iterator[list[Any]]:
        for m in reader.messages(ident, **filters):
            if not isinstance(m, cls):
                continue  # a packet that did not decode: counted raw by the reader
            row = [getattr(m, k) for k in HEADER_COLUMNS]
            row += [getattr(m, fi.attr) for fi in infos]
            yield row

    return [*HEADER_COLUMNS, *(fi.key for fi in infos)], rows()


def _fields_of(
    reader: Any, imc: ModuleType, name: str, fields: Sequence[str] | None
) -> list[str] | None:
    if not fields:
        return None
    known = [c.ABBREV for c in imc.MESSAGES]
    if name not in known:
        raise LogCommandError(f"no message {name!r} in {imc.SPEC_NAME} {imc.SPEC_VERSION}")
    cls = imc.MESSAGES[known.index(name)]
    keys = {fi.key for fi in cls._FIELDS}
    return [f for f in fields if f in keys]


def export_jsonl(
    reader: Any, imc: ModuleType, out: TextIO, messages: Sequence[str] | None, **filters: Any
) -> int:
    n = 0
    for line in dump_lines(reader, message=messages or None, **filters):
        out.write(line + "\n")
        n += 1
    return n


def system_name(reader: Any, imc: ModuleType) -> dict[int, str]:
    names: dict[int, str] = {}
    announce = getattr(imc, "Announce", None)
    if announce is None:
        return names
    for m in reader.messages(announce):
        if isinstance(m, announce):
            names[m.src] = m.sys_name
    return names


def _partition(text: str) -> str:
    return "".join(c if c.isalnum() or c in "-_." else "_" for c in text) or "_"


def export_parquet_one(
    log: str,
    out: str,
    spec: str | None,
    messages: Sequence[str] | None,
    fields: Sequence[str] | None,
    filters: dict[str, Any],
) -> dict[str, int]:
    """One log into the dataset at ``out``: a file per message and source system,
    ``out/message=M/system=S/<log id>.parquet`` (run in a worker process). The rows
    written, by message; a fault in the log (a cut or corrupt stream) is a
    ``UserWarning`` after what came before it was written."""
    rows, faults = _parquet_one(log, out, spec, messages, fields, filters)
    for f in faults:
        warnings.warn(f, UserWarning, stacklevel=2)
    return rows


def _parquet_one(
    log: str,
    out: str,
    spec: str | None,
    messages: Sequence[str] | None,
    fields: Sequence[str] | None,
    filters: dict[str, Any],
) -> tuple[dict[str, int], list[str]]:
    try:
        import pyarrow as pa
        import pyarrow.parquet as pq
    except ImportError:
        raise LogCommandError(
            "parquet export needs pyarrow: pip install 'imcgen[parquet]'"
        ) from None
    opened = opened_log(Path(log), Path(spec) if spec else None)
    reader, imc = opened.reader, opened.pkg.module
    faults = read_all(opened)
    filters = resolve(filters, opened.start)
    systems = system_name(reader, imc)
    log_id = hashlib.md5(str(Path(log).resolve()).encode()).hexdigest()[:12]
    rows: dict[str, int] = {}
    for name in message_names(reader, messages):
        table = reader.table(name, _fields_of(reader, imc, name, fields), **filters)
        if not len(table):
            continue
        arrow = table.to_arrow()
        src = table["src"]
        for s in sorted(set(src.tolist())):
            part = arrow.filter(pa.array(src == s))
            sysname = _partition(systems.get(s, f"0x{s:04X}"))
            folder = Path(out) / f"message={name}" / f"system={sysname}"
            folder.mkdir(parents=True, exist_ok=True)
            part = part.append_column("log", pa.array([str(log)] * len(part)))
            pq.write_table(part, folder / f"{log_id}.parquet")
        rows[name] = rows.get(name, 0) + len(table)
    return rows, faults


def export_parquet(
    logs: Sequence[Path],
    out: Path,
    spec: Path | None,
    messages: Sequence[str] | None,
    fields: Sequence[str] | None,
    filters: dict[str, Any],
    jobs: int | None = None,
    progress: Progress | None = None,
) -> tuple[dict[str, int], list[str]]:
    """Every log into one dataset partitioned by message and system, in parallel
    over the local cores (a forked worker a log, ``imcgen.forked``): the rows by
    message, and the faults met."""
    try:
        import pyarrow  # noqa: F401
    except ImportError:
        raise LogCommandError(
            "parquet export needs pyarrow: pip install 'imcgen[parquet]'"
        ) from None
    out.mkdir(parents=True, exist_ok=True)
    total: dict[str, int] = {}
    faults: list[str] = []
    args = [
        (str(p), str(out), str(spec) if spec else None, messages, fields, filters) for p in logs
    ]
    workers = max(1, min(jobs or os.cpu_count() or 1, len(args)))

    def add(i: int, result: tuple[dict[str, int], list[str]]) -> None:
        for k, v in result[0].items():
            total[k] = total.get(k, 0) + v
        faults.extend(result[1])
        if progress and i:
            progress.update(i)

    if workers == 1:
        for i, a in enumerate(args, 1):
            add(i, _parquet_one(*a))
        return total, faults
    for r in map_forked(_parquet_one, args, workers, progress.update if progress else None):
        add(0, r)
    return total, faults


# -- cat -------------------------------------------------------------------------------------------


def cat(
    logs: Sequence[Path],
    out: Path,
    spec: Path | None,
    messages: Sequence[str] | None,
    filters: dict[str, Any],
    progress: Progress | None = None,
) -> CatResult:
    """Several logs merged in time order (each log's own order kept where its
    timestamps step back), cut to a window, the chosen messages kept, written as
    LSF (a ``.lsf``/``.lsf.gz``/``.lsf.bz2`` file, else a log folder with the first
    log's spec)."""
    import heapq

    opened = [opened_log(p, spec) for p in logs]
    lsf = opened[0].lsf
    start = min(o.start for o in opened)
    streams = [o.reader.packets(messages or None, **resolve(filters, start)) for o in opened]
    keyed = (((p.timestamp, i, n, p) for n, p in enumerate(s)) for i, s in enumerate(streams))
    folder = not out.name.endswith((".lsf", ".lsf.gz", ".lsf.bz2"))
    (out if folder else out.parent).mkdir(parents=True, exist_ok=True)
    xml = opened[0].pkg.xml  # the spec the first log was read with: its own, or the one chosen
    n = 0
    faults: list[str] = []
    with lsf.LogWriter(out, folder=folder, spec=xml) as w:
        try:
            for _, _, _, p in heapq.merge(*keyed, key=lambda t: (t[0], t[1], t[2])):
                w.write(p)
                n += 1
                if progress is not None and n % 1000 == 0:
                    progress.update(n)
        except tuple({o.lsf.LogError for o in opened}) as e:  # any log's package's
            faults.append(str(e))  # the packets before it are written
    for o in opened:
        faults += o.faults()
    return CatResult(n, faults)


class CatResult(NamedTuple):
    packets: int
    #: the faults met (a cut or corrupt stream): the packets before them were written
    faults: list[str]


def read_stdin_chunks(stream: io.BufferedReader | Any, size: int = 1 << 16) -> Iterator[bytes]:
    while chunk := stream.read(size):
        yield chunk
