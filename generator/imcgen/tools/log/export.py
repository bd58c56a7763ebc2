"""The log commands' outputs in text and tables: ``dump`` and ``decode`` lines, CSV,
JSON lines and Parquet exports, and ``cat`` (logs merged in time order)."""

from __future__ import annotations

import csv
import hashlib
import io
import json
import math
import os
import sys
import warnings
from collections.abc import Iterable, Iterator, Sequence
from pathlib import Path
from types import ModuleType
from typing import Any, NamedTuple, TextIO

from imcgen.forked import map_forked
from imcgen.tools.log.opening import HEADER_COLUMNS, LogCommandError, OpenLog, opened_log, read_all
from imcgen.tools.log.progress import Progress
from imcgen.tools.log.times import resolve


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
            yield _dumps(m.to_dict())
        if progress is not None and n % 1000 == 0:
            progress.update(n)


def decode_lines(imc: ModuleType, chunks: Iterable[bytes]) -> Iterator[tuple[bool, str]]:
    """(ok, JSON line) for each packet or skipped range in a byte stream."""
    for ev in imc.frames(chunks):
        if isinstance(ev, imc.Skipped):
            yield False, _dumps({"skipped": ev.length, "offset": ev.offset, "reason": ev.reason})
            continue
        try:
            yield True, _dumps(imc.decode(ev.data).to_dict())
        except imc.IMCError as e:
            yield False, _dumps({"offset": ev.offset, "error": e.kind, "detail": e.detail})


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
        return _dumps({"abbrev": v.ABBREV, "fields": v.to_dict()["fields"]})
    if isinstance(v, list):
        return _dumps(
            [
                None if x is None else {"abbrev": x.ABBREV, "fields": x.to_dict()["fields"]}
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


class Decoded:
    """The messages of an opened log that its spec decodes, in order (the filters as
    ``reader.messages`` takes them), with a progress report every 1,000 packets; the
    packets it cannot decode are left out and counted in ``skipped``."""

    def __init__(
        self, log: OpenLog, message: list[str] | None, filters: dict[str, Any], progress: Progress
    ) -> None:
        self.log, self.message, self.filters, self.progress = log, message, filters, progress
        self.skipped = 0

    def __iter__(self) -> Iterator[Any]:
        packet = self.log.lsf.Packet
        for n, m in enumerate(self.log.reader.messages(message=self.message, **self.filters), 1):
            if isinstance(m, packet):
                self.skipped += 1
                continue
            yield m
            if n % 1000 == 0:
                self.progress.update(n)
