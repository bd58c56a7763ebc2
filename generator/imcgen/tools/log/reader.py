"""LSF logs with the package of their own spec: the library under ``imcgen log``.

A log folder carries the spec it was written with (``IMC.xml.gz``). ``package_for``
gives the Python package ``imc`` that decodes it: the installed one (compiled, when
built) if its wire fingerprints are the spec's, else a pure-Python package generated
from that spec on the fly and cached by the spec's MD5 (``imcgen.tools.packages``:
``$IMCGEN_CACHE_DIR/packages/``, else ``$XDG_CACHE_HOME/imcgen/packages/``, else
``~/.cache/imcgen/packages/``), so a second run costs nothing. The reading itself is the package's ``imc.lsf``.
"""

from __future__ import annotations

import csv
import gzip
import hashlib
import importlib
import importlib.util
import io
import json
import math
import os
import sys
import time
from collections.abc import Iterable, Iterator, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from types import ModuleType
from typing import Any, TextIO

from imcgen.forked import map_forked
from imcgen.tools import packages as pkgcache

DATA_NAMES = ("Data.lsf.gz", "Data.lsf", "Data.lsf.bz2")
SPEC_NAMES = ("IMC.xml.gz", "IMC.xml")


class LogCommandError(Exception):
    """Bad input for a log command: one line for the user."""


def spec_bytes(path: Path) -> bytes:
    data = path.read_bytes()
    if data[:2] == b"\x1f\x8b":
        try:
            data = gzip.decompress(data)
        except (OSError, EOFError) as e:
            raise LogCommandError(f"{path}: unreadable spec: corrupt gzip ({e})") from None
    return data


def _fingerprints(xml: bytes, where: str) -> dict[int, str]:
    """The spec's wire fingerprints, computed by imcgen (the spec is checked too)."""
    from imcgen.spec.diagnostics import SpecError
    from imcgen.spec.fingerprint import message_fingerprints
    from imcgen.spec.loader import load

    try:
        return dict(message_fingerprints(load(pkgcache.spec_file(xml))))
    except SpecError as e:
        first = e.diagnostics[0] if e.diagnostics else "?"
        raise LogCommandError(f"{where}: unreadable spec: {first}") from None


@dataclass
class Package:
    """The ``imc`` package that decodes a log, and where it came from."""

    module: ModuleType
    lsf: ModuleType
    #: "installed" (the imc on sys.path) or "generated" (from the log's spec, cached)
    origin: str
    folder: Path | None = None
    name: str = "imc"


def installed_package() -> ModuleType | None:
    try:
        mod = importlib.import_module("imc")
        importlib.import_module("imc.lsf")
    except ImportError:
        return None
    return mod


def package_for(xml: bytes | None, where: str = "log") -> Package:
    """The package for a spec (the XML bytes), or the installed one for None."""
    mine = installed_package()
    if xml is None:
        if mine is None:
            raise LogCommandError(
                f"{where}: the log has no spec (IMC.xml) and no imc package is installed: "
                "pass --spec"
            )
        return Package(mine, importlib.import_module(f"{mine.__name__}.lsf"), "installed")
    md5 = hashlib.md5(xml).hexdigest()
    cached = pkgcache.cache_root() / "specs" / f"{md5}.fingerprints.json"
    if cached.is_file():
        prints = {int(k): v for k, v in json.loads(cached.read_text()).items()}
    else:
        prints = _fingerprints(xml, where)
        cached.write_text(json.dumps(prints))
    if mine is not None and all(mine.WIRE_FINGERPRINTS.get(i) == fp for i, fp in prints.items()):
        return Package(mine, importlib.import_module(f"{mine.__name__}.lsf"), "installed")
    folder, name = pkgcache.generated(xml, "imcgen log")
    module = pkgcache.load(folder, name)
    return Package(module, importlib.import_module(f"{name}.lsf"), "generated", folder, name)


def find_spec(path: Path) -> Path | None:
    base = path if path.is_dir() else path.parent
    for n in SPEC_NAMES:
        if (base / n).is_file():
            return base / n
    return None


def open_log(path: Path, spec: Path | None = None) -> tuple[Package, Any]:
    """A log and the package that decodes it."""
    if not path.exists():
        raise LogCommandError(f"{path}: no such file or folder")
    if path.is_dir() and not any((path / n).is_file() for n in DATA_NAMES):
        raise LogCommandError(f"{path}: not a log folder (no {' or '.join(DATA_NAMES)})")
    spec_path = spec or find_spec(path)
    xml = spec_bytes(spec_path) if spec_path is not None else None
    pkg = package_for(xml, str(spec_path or path))
    lsf = pkg.lsf
    import warnings

    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        try:
            reader = lsf.open(
                path,
                spec=lsf.LogSpec.parse(xml) if xml is not None else None,
            )
        except lsf.LogError as e:
            raise LogCommandError(str(e)) from None
    return pkg, reader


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
                    raise LogCommandError(f"{p}: no log folder in it")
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
        self.enabled = bool(getattr(self.stream, "isatty", lambda: False)())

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
            "problems": self.problems,
        }


def info(path: Path, spec: Path | None = None) -> LogInfo:
    pkg, reader = open_log(path, spec)
    imc = pkg.module
    systems: dict[int, str] = {}
    entities: dict[tuple[int, int], str] = {}
    announce = getattr(imc, "Announce", None)
    entity_info = getattr(imc, "EntityInfo", None)
    wanted = [c for c in (announce, entity_info) if c is not None]
    error: str | None = None
    try:
        for m in reader.messages(wanted) if wanted else ():
            if announce is not None and isinstance(m, announce):
                systems[m.src] = m.sys_name
            elif entity_info is not None and isinstance(m, entity_info):
                entities[(m.src, m.id)] = m.label
    except pkg.lsf.LogError as e:
        error = str(e)
    st = reader.stats
    skipped: dict[str, int] = {}
    for s in st.skipped:
        skipped[s.reason] = skipped.get(s.reason, 0) + s.length
    ls = reader.log_spec
    spec_info: dict[str, Any] = {
        "package": f"IMC {imc.SPEC_VERSION} (MD5 {imc.SPEC_MD5}, {pkg.origin})",
        "implementation": getattr(imc, "IMPLEMENTATION", "?"),
    }
    if ls is not None:
        spec_info.update(
            log=f"IMC {ls.version} (MD5 {ls.md5}, {len(ls.names)} messages)",
            compatible=reader.compatible,
            differ=reader.differ,
            missing=reader.missing,
        )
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
        problems=list(reader.problems),
    )
    if error is not None:
        result.problems.append(error)
        raise PartialResult(result, error)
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
    return v


def message_names(reader: Any, messages: Sequence[str] | None) -> list[str]:
    """The messages to export: those asked for, or every message the log holds
    that the package decodes."""
    if messages:
        return list(messages)
    reader.load()
    return [reader.name_of(i) for i in sorted(reader.stats.counts) if i in reader.decodable]


def export_csv(
    reader: Any,
    imc: ModuleType,
    out: Path,
    messages: Sequence[str] | None,
    fields: Sequence[str] | None,
    **filters: Any,
) -> dict[str, int]:
    """One CSV file per message in folder ``out``: header columns then fields."""
    out.mkdir(parents=True, exist_ok=True)
    rows: dict[str, int] = {}
    for name in message_names(reader, messages):
        table = reader.table(name, _fields_of(reader, imc, name, fields), **filters)
        cols = [table[k] for k in table.names]
        with (out / f"{name}.csv").open("w", newline="", encoding="utf-8") as f:
            w = csv.writer(f)
            w.writerow(table.names)
            lists = [c.tolist() for c in cols]
            for row in zip(*lists, strict=True):
                w.writerow([_cell(v, imc) for v in row])
        rows[name] = len(table)
    return rows


def _fields_of(
    reader: Any, imc: ModuleType, name: str, fields: Sequence[str] | None
) -> list[str] | None:
    if not fields:
        return None
    cls = imc.MESSAGES[[c.ABBREV for c in imc.MESSAGES].index(name)]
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
    ``out/message=M/system=S/<log id>.parquet`` (run in a worker process)."""
    try:
        import pyarrow as pa
        import pyarrow.parquet as pq
    except ImportError:
        raise LogCommandError(
            "parquet export needs pyarrow: pip install 'imcgen[parquet]'"
        ) from None
    pkg, reader = open_log(Path(log), Path(spec) if spec else None)
    imc = pkg.module
    reader.load()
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
    return rows


def export_parquet(
    logs: Sequence[Path],
    out: Path,
    spec: Path | None,
    messages: Sequence[str] | None,
    fields: Sequence[str] | None,
    filters: dict[str, Any],
    jobs: int | None = None,
    progress: Progress | None = None,
) -> dict[str, int]:
    """Every log into one dataset partitioned by message and system, in parallel
    over the local cores (a forked worker a log, ``imcgen.forked``)."""
    try:
        import pyarrow  # noqa: F401
    except ImportError:
        raise LogCommandError(
            "parquet export needs pyarrow: pip install 'imcgen[parquet]'"
        ) from None
    out.mkdir(parents=True, exist_ok=True)
    total: dict[str, int] = {}
    args = [
        (str(p), str(out), str(spec) if spec else None, messages, fields, filters) for p in logs
    ]
    workers = max(1, min(jobs or os.cpu_count() or 1, len(args)))
    if workers == 1:
        results = (export_parquet_one(*a) for a in args)
        for i, r in enumerate(results, 1):
            for k, v in r.items():
                total[k] = total.get(k, 0) + v
            if progress:
                progress.update(i)
        return total
    for r in map_forked(export_parquet_one, args, workers, progress.update if progress else None):
        for k, v in r.items():
            total[k] = total.get(k, 0) + v
    return total


# -- cat -------------------------------------------------------------------------------------------


def cat(
    logs: Sequence[Path],
    out: Path,
    spec: Path | None,
    messages: Sequence[str] | None,
    filters: dict[str, Any],
    progress: Progress | None = None,
) -> int:
    """Several logs merged in time order (each log's own order kept where its
    timestamps step back), cut to a window, the chosen messages kept, written as
    LSF (a ``.lsf``/``.lsf.gz``/``.lsf.bz2`` file, else a log folder with the first
    log's spec)."""
    import heapq

    opened = [open_log(p, spec) for p in logs]
    pkg = opened[0][0]
    lsf = pkg.lsf
    streams = [r.packets(messages or None, **filters) for _, r in opened]
    keyed = (((p.timestamp, i, n, p) for n, p in enumerate(s)) for i, s in enumerate(streams))
    folder = not out.name.endswith((".lsf", ".lsf.gz", ".lsf.bz2"))
    xml = opened[0][1].log_spec.xml if opened[0][1].log_spec is not None else None
    n = 0
    with lsf.LogWriter(out, folder=folder, spec=xml) as w:
        for _, _, _, p in heapq.merge(*keyed, key=lambda t: (t[0], t[1], t[2])):
            w.write(p)
            n += 1
            if progress is not None and n % 1000 == 0:
                progress.update(n)
    return n


def read_stdin_chunks(stream: io.BufferedReader | Any, size: int = 1 << 16) -> Iterator[bytes]:
    while chunk := stream.read(size):
        yield chunk
