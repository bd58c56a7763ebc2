"""The conformance report: implementations by checks, as Markdown and as one
self-contained HTML page (no scripts, no outside files), with the pass counts,
each failure list with its reasons, the corpus versions and the spec
fingerprints. conformance/run --report DIR writes both."""

from __future__ import annotations

import html
from pathlib import Path
from typing import Any

from runner import CHECKS, Run, run_ok


def _cell(cell: dict[str, int] | None) -> str:
    if cell is None:
        return "-"
    s = f"{cell['passed']}/{cell['total']}"
    if cell["expected_fail"]:
        s += f" ({cell['expected_fail']} xf)"
    if cell["na"]:
        s += f" ({cell['na']} n/a)"
    if cell["misses"]:
        s += f" ({cell['misses']} MISSED)"
    return s


def _totals(rows: dict[str, dict[str, dict[str, int]]], row: str) -> tuple[int, int]:
    cells = rows[row].values()
    return sum(c["passed"] for c in cells), sum(c["total"] for c in cells)


def _imcgen_version() -> str:
    try:
        from imcgen import __version__

        return str(__version__)
    except ImportError:
        return "?"


def _ran(run: Run, row: str) -> str:
    labels = run.ran.get(row)
    return ", ".join(labels) if labels else "none of these specs (it applies to others)"


def markdown(run: Run, argv: dict[str, Any]) -> str:
    mx = run.matrix()
    out = [
        "# IMC conformance report",
        "",
        (
            f"Result: **{'OK' if run_ok(run) else 'FAILED'}** "
            f"({len(run.misses)} misses, {len(run.errors)} errors). "
            f"imcgen {_imcgen_version()}; random messages: {argv.get('random')} per message, "
            f"seed {argv.get('seed')}."
        ),
        "",
        (
            "A cell is passed/total checks; *xf* counts failures the row's failure list names "
            "(expected), *n/a* checks the implementation cannot express (an API it lacks; never "
            "counted as passes), *MISSED* failures not listed or listed cases that pass."
        ),
        "",
        "## Specs and corpora",
        "",
        (
            "| spec | name, version | MD5 | wire fingerprint | messages | corpus "
            "| corpus version | vectors |"
        ),
        "| --- | --- | --- | --- | --- | --- | --- | --- |",
    ]
    for label, s in run.specs.items():
        out.append(
            f"| {label} | {s['name']} {s['version']} | `{s['md5']}` | `{s['wire_fingerprint']}` "
            f"| {s['messages']} | {s['corpus'] or '-'} | `{s['corpus_version'] or '-'}` "
            f"| {s.get('vectors', 0)} |"
        )
    out += ["", "## Implementations", "", "| row | what | ran on |", "| --- | --- | --- |"]
    for row, what in run.rows.items():
        out.append(f"| {row} | {what} | {_ran(run, row)} |")
    for label, rows in mx.items():
        out += ["", f"## {label}", "", "| row | " + " | ".join(CHECKS) + " | passed |"]
        out.append("| --- |" + " --- |" * (len(CHECKS) + 1))
        for row, cells in rows.items():
            p, t = _totals(rows, row)
            out.append(
                f"| {row} | " + " | ".join(_cell(cells.get(c)) for c in CHECKS) + f" | {p}/{t} |"
            )
    out += ["", "## Failure lists", ""]
    for row, fl in run.failure_lists.items():
        where = f" (`{fl.path.name}`)" if fl.path is not None else ""
        if not fl.entries:
            out += [f"- **{row}**{where}: empty (every check must pass)"]
            continue
        out += [f"- **{row}**{where}: {len(fl.entries)} lines"]
        for entry, reason in fl.entries.items():
            out.append(f"  - `{entry}`: {reason or '(no reason given)'}")
    misses = run.misses
    if misses:
        out += ["", f"## Misses ({len(misses)}; the first 50)", ""]
        for r in misses[:50]:
            what = "listed as failing but passes" if r.ok else r.detail
            out.append(f"- [{r.row} {r.check}] `{r.case}`: {what}")
    if run.notes or run.errors:
        out += ["", "## Notes", ""]
        out += [f"- {n}" for n in run.notes]
        out += [f"- error: {e.splitlines()[0]}" for e in run.errors]
    return "\n".join(out) + "\n"


STYLE = """
body { font-family: system-ui, sans-serif; margin: 2rem; color: #222; max-width: 80rem; }
table { border-collapse: collapse; margin: 0.5rem 0 1.5rem; }
th, td { border: 1px solid #ccc; padding: 0.25rem 0.6rem; text-align: left; }
th { background: #f2f2f2; }
td.num { text-align: right; font-variant-numeric: tabular-nums; }
td.ok { background: #e6f4e6; } td.xf { background: #fff4d6; } td.miss { background: #f9d6d6; }
code { font-size: 0.9em; } .ok-badge { color: #1a7f1a; } .bad-badge { color: #b00; }
"""


def _cls(cell: dict[str, int] | None) -> str:
    if cell is None:
        return ""
    if cell["misses"]:
        return "miss"
    if cell["expected_fail"] or cell["na"]:
        return "xf"
    return "ok"


def page(run: Run, argv: dict[str, Any]) -> str:
    e = html.escape
    mx = run.matrix()
    ok = run_ok(run)
    body = [
        "<h1>IMC conformance report</h1>",
        (
            f"<p>Result: <strong class='{'ok-badge' if ok else 'bad-badge'}'>"
            f"{'OK' if ok else 'FAILED'}</strong> ({len(run.misses)} misses, "
            f"{len(run.errors)} errors). imcgen {e(_imcgen_version())}; random messages: "
            f"{e(str(argv.get('random')))} per message, seed {e(str(argv.get('seed')))}.</p>"
        ),
        (
            "<p>A cell is passed/total checks; <em>xf</em> counts failures the row's failure "
            "list names (expected), <em>n/a</em> checks the implementation cannot express "
            "(never counted as passes), <em>MISSED</em> failures not listed or listed cases "
            "that pass.</p>"
        ),
        (
            "<h2>Specs and corpora</h2><table><tr><th>spec</th><th>name, version</th>"
            "<th>MD5</th><th>wire fingerprint</th><th>messages</th><th>corpus</th>"
            "<th>corpus version</th><th>vectors</th></tr>"
        ),
    ]
    for label, s in run.specs.items():
        body.append(
            f"<tr><td>{e(label)}</td><td>{e(s['name'])} {e(s['version'])}</td>"
            f"<td><code>{e(s['md5'])}</code></td><td><code>{e(s['wire_fingerprint'])}</code></td>"
            f"<td class='num'>{s['messages']}</td><td>{e(s['corpus'] or '-')}</td>"
            f"<td><code>{e(s['corpus_version'] or '-')}</code></td>"
            f"<td class='num'>{s.get('vectors', 0)}</td></tr>"
        )
    body.append(
        "</table><h2>Implementations</h2><table><tr><th>row</th><th>what</th><th>ran on</th></tr>"
    )
    for row, what in run.rows.items():
        body.append(f"<tr><td>{e(row)}</td><td>{e(what)}</td><td>{e(_ran(run, row))}</td></tr>")
    body.append("</table>")
    for label, rows in mx.items():
        body.append(f"<h2>{e(label)}</h2><table><tr><th>row</th>")
        body.append("".join(f"<th>{e(c)}</th>" for c in CHECKS) + "<th>passed</th></tr>")
        for row, cells in rows.items():
            p, t = _totals(rows, row)
            tds = "".join(
                f"<td class='num {_cls(cells.get(c))}'>{e(_cell(cells.get(c)))}</td>"
                for c in CHECKS
            )
            body.append(f"<tr><td>{e(row)}</td>{tds}<td class='num'>{p}/{t}</td></tr>")
        body.append("</table>")
    body.append("<h2>Failure lists</h2>")
    for row, fl in run.failure_lists.items():
        where = f" ({e(fl.path.name)})" if fl.path is not None else ""
        if not fl.entries:
            body.append(f"<p><strong>{e(row)}</strong>{where}: empty (every check must pass)</p>")
            continue
        body.append(f"<p><strong>{e(row)}</strong>{where}: {len(fl.entries)} lines</p><table>")
        body.append("<tr><th>case or pattern</th><th>reason</th></tr>")
        for entry, reason in fl.entries.items():
            body.append(
                f"<tr><td><code>{e(entry)}</code></td><td>{e(reason or '(no reason given)')}</td></tr>"
            )
        body.append("</table>")
    misses = run.misses
    if misses:
        body.append(f"<h2>Misses ({len(misses)}; the first 50)</h2><ul>")
        for r in misses[:50]:
            what = "listed as failing but passes" if r.ok else r.detail
            body.append(f"<li>[{e(r.row)} {e(r.check)}] <code>{e(r.case)}</code>: {e(what)}</li>")
        body.append("</ul>")
    if run.notes or run.errors:
        body.append("<h2>Notes</h2><ul>")
        body += [f"<li>{e(n)}</li>" for n in run.notes]
        body += [f"<li>error: {e(x.splitlines()[0])}</li>" for x in run.errors]
        body.append("</ul>")
    return (
        "<!DOCTYPE html>\n<html lang='en'><head><meta charset='utf-8'>"
        "<title>IMC conformance report</title>"
        f"<style>{STYLE}</style></head><body>\n" + "\n".join(body) + "\n</body></html>\n"
    )


def write(run: Run, out_dir: Path, argv: dict[str, Any]) -> list[Path]:
    out_dir.mkdir(parents=True, exist_ok=True)
    md = out_dir / "report.md"
    md.write_text(markdown(run, argv), encoding="utf-8")
    page_path = out_dir / "report.html"
    page_path.write_text(page(run, argv), encoding="utf-8")
    return [md, page_path]
