"""``imcgen log info``: a log's systems, entities, counts, time span and spec."""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from imcgen.tools.log.opening import OpenLog, opened_log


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
    #: gzip members in the data file, counted in the one read: the members begun, a
    #: last one cut short or corrupt included (None: not gzip)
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
        gzip_members=st.gzip_members,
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
