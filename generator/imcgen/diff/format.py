"""The formats of `imcgen diff`: text (grouped by message), Markdown and JSON, and the
list of change kinds. Each takes a `DiffResult` (imcgen.diff.model) and returns text.

Every format says once what a wire fingerprint covers (FINGERPRINT_NOTE), and
mentions the version only when something changed."""

from __future__ import annotations

import json
from collections.abc import Callable

from imcgen.diff.model import FINGERPRINT_NOTE, KINDS, DiffResult, status_of


def summary_line(r: DiffResult) -> str:
    """One line: the verdict, the two specs, the counts, the version (when anything
    changed) and the fingerprints."""
    n = len(r.changes)
    verdict = "WIRE-BREAKING" if r.wire_breaking else "wire-compatible" if n else "no changes"
    old = f"{r.old.name} {r.old.version}".strip()
    new = f"{r.new.name} {r.new.version}".strip()
    parts = [f"{verdict}: {old} -> {new}"]
    if n:
        parts.append(
            f"{n} change{'s' if n != 1 else ''}: {r.count('wire', 'breaking')} wire-breaking, "
            f"{r.count('wire', 'compatible')} wire-compatible, "
            f"{r.count('api', 'breaking')} API-breaking; "
            + ("version bumped" if r.version_bumped else "version not bumped")
        )
    fingerprint = f"fingerprint {r.old.fingerprint} -> {r.new.fingerprint}"
    return ": ".join(parts) + f"; {fingerprint}"


def format_text(r: DiffResult) -> str:
    lines = [summary_line(r), f"note: {FINGERPRINT_NOTE}"]
    for title, changes in r.sections():
        lines.append("")
        status = status_of(changes) if changes[0].scope == "message" else None
        lines.append(f"{title}" + (f"  [{status}]" if status else ""))
        rows = [
            (c.kind, c.field or "", f"wire {c.wire}", f"api {c.api}", c.detail) for c in changes
        ]
        widths = [max(len(row[k]) for row in rows) for k in range(4)]
        for row in rows:
            cells = [row[k].ljust(widths[k]) for k in range(4)] + [row[4]]
            lines.append("  " + "  ".join(cells).rstrip())
    return "\n".join(lines) + "\n"


def _md_cell(text: str) -> str:
    return text.replace("\\", "\\\\").replace("|", "\\|").replace("\n", " ")


def format_md(r: DiffResult) -> str:
    old, new = r.old, r.new
    lines = [
        f"# {old.name} {old.version} -> {new.name} {new.version}",
        "",
        f"**{_md_cell(summary_line(r))}**",
        "",
        "| | old | new |",
        "| --- | --- | --- |",
        f"| file | `{_md_cell(old.path)}` | `{_md_cell(new.path)}` |",
        f"| version | {_md_cell(old.version)} | {_md_cell(new.version)} |",
        f"| md5 | `{old.md5}` | `{new.md5}` |",
        f"| sync | `0x{old.sync:04X}` | `0x{new.sync:04X}` |",
        f"| wire fingerprint | `{old.fingerprint}` | `{new.fingerprint}` |",
        f"| messages | {old.messages} | {new.messages} |",
        "",
        f"_{FINGERPRINT_NOTE[0].upper() + FINGERPRINT_NOTE[1:]}._",
    ]
    for title, changes in r.sections():
        status = status_of(changes) if changes[0].scope == "message" else None
        lines += ["", f"## {title}" + (f" ({status})" if status else ""), ""]
        lines += ["| kind | field | wire | api | detail |", "| --- | --- | --- | --- | --- |"]
        for c in changes:
            field_cell = f"`{_md_cell(c.field)}`" if c.field else ""
            lines.append(f"| {c.kind} | {field_cell} | {c.wire} | {c.api} | {_md_cell(c.detail)} |")
    return "\n".join(lines) + "\n"


def format_json(r: DiffResult) -> str:
    return json.dumps(r.to_json(), indent=2, ensure_ascii=False) + "\n"


FORMATS: dict[str, Callable[[DiffResult], str]] = {
    "text": format_text,
    "md": format_md,
    "json": format_json,
}


def format_kinds() -> str:
    """Every kind of change with its wire and API classes, one per line."""
    width = max(len(k) for k in KINDS)
    return "".join(f"{kind.ljust(width)}  {text}\n" for kind, text in KINDS.items())


__all__ = ["FORMATS", "format_json", "format_kinds", "format_md", "format_text", "summary_line"]
