"""`imcgen preview`: live HTML docs of a spec on localhost.

The server watches the spec file (and the compared one), rebuilds the docs when
either changes, and every page it serves polls a small version endpoint and
reloads itself when a new build is there. A spec that fails `check` is shown as
its diagnostics (file:line) instead of stale docs, until it is fixed.

It only ever listens on 127.0.0.1.
"""

from __future__ import annotations

import argparse
import hashlib
import html
import json
import sys
import threading
from collections.abc import Callable
from http import HTTPStatus
from http.server import BaseHTTPRequestHandler, ThreadingHTTPServer
from pathlib import Path
from urllib.parse import unquote, urlsplit

from imcgen import report
from imcgen.codegen.docs import render_compare, render_docs
from imcgen.spec.diagnostics import Diagnostic, SpecError
from imcgen.spec.loader import load
from imcgen.spec.model import Spec

HOST = "127.0.0.1"
VERSION_PATH = "/__imcgen/version"
POLL_MS = 400

#: Injected into every served page: polls the build version and reloads on change.
RELOAD_SCRIPT = f"""<script>
(function () {{
  var seen = null;
  function poll() {{
    fetch("{VERSION_PATH}", {{cache: "no-store"}})
      .then(function (r) {{ return r.json(); }})
      .then(function (v) {{
        if (seen === null) {{ seen = v.version; }}
        else if (v.version !== seen) {{ location.reload(); return; }}
        setTimeout(poll, {POLL_MS});
      }})
      .catch(function () {{ setTimeout(poll, {POLL_MS * 3}); }});
  }}
  poll();
}})();
</script>"""

Renderer = Callable[[Path, Path | None], dict[str, str]]


def _spec_errors(path: Path) -> tuple[Spec | None, list[Diagnostic]]:
    """The checked spec, or None and its errors (the one load-and-check path, spec.load)."""
    try:
        return load(path), []
    except SpecError as e:
        return None, e.diagnostics


def render_html(spec_path: Path, compare: Path | None) -> dict[str, str]:
    """The HTML docs of spec_path (marked against compare, if given), or raise
    _Broken with the diagnostics of whichever spec fails check."""
    spec, errors = _spec_errors(spec_path)
    old = None
    if compare is not None:
        old, old_errors = _spec_errors(compare)
        errors += old_errors
    if errors or spec is None:
        raise _Broken(errors)
    if old is not None:
        return render_compare(old, spec)
    return render_docs(spec, "html")


class _Broken(Exception):
    def __init__(self, diagnostics: list[Diagnostic]) -> None:
        super().__init__(f"{len(diagnostics)} error(s)")
        self.diagnostics = diagnostics


def error_page(diagnostics: list[Diagnostic]) -> str:
    rows = "\n".join(f"<li><code>{html.escape(str(d))}</code></li>" for d in diagnostics)
    return f"""<!DOCTYPE html>
<html lang="en"><head><meta charset="utf-8"><title>imcgen preview: spec has errors</title>
<style>body{{font-family:sans-serif;margin:2em}} li{{margin:.4em 0}}
code{{background:#fee;color:#900;padding:.2em .4em;display:inline-block}}</style></head>
<body><h1 id="imcgen-errors">The spec does not check</h1>
<p>{len(diagnostics)} error(s). The docs come back when the spec is fixed and saved.</p>
<ul>
{rows}
</ul>
</body></html>
"""


class Builder:
    """Holds the current build and rebuilds it when a watched file changes."""

    def __init__(self, spec: Path, compare: Path | None, renderer: Renderer = render_html) -> None:
        self.spec, self.compare, self.renderer = spec, compare, renderer
        self.version = 0
        self.pages: dict[str, str] = {}
        self.errors: list[Diagnostic] = []
        self._stamp: tuple[object, ...] | None = None
        self._lock = threading.Lock()

    def _read_stamp(self) -> tuple[object, ...]:
        out: list[object] = []
        for p in (self.spec, self.compare):
            if p is None:
                continue
            try:
                out.append(hashlib.sha256(p.read_bytes()).hexdigest())
            except OSError as e:
                out.append(f"unreadable: {e.strerror}")
        return tuple(out)

    def refresh(self) -> bool:
        """Rebuild if a watched file changed; True when a new build was made."""
        stamp = self._read_stamp()
        if stamp == self._stamp:
            return False
        try:
            pages, errors = self.renderer(self.spec, self.compare), []
        except _Broken as e:
            pages, errors = {}, e.diagnostics
        with self._lock:
            self._stamp = stamp
            self.pages, self.errors = pages, errors
            self.version += 1
        return True

    def page(self, rel: str) -> str | None:
        with self._lock:
            if self.errors:
                return error_page(self.errors)
            return self.pages.get(rel)

    def watch(self, stop: threading.Event, interval: float = 0.25) -> None:
        while not stop.wait(interval):
            try:
                if self.refresh():
                    state = (
                        f"{len(self.errors)} error(s)"
                        if self.errors
                        else f"{len(self.pages)} page(s)"
                    )
                    report.note(f"rebuilt ({state})")
            except Exception as e:  # noqa: BLE001 - whatever fails, keep serving the last build
                print(f"imcgen preview: rebuild failed: {e}", file=sys.stderr, flush=True)


def _inject(page: str) -> str:
    i = page.rfind("</body>")
    return page + RELOAD_SCRIPT if i < 0 else page[:i] + RELOAD_SCRIPT + "\n" + page[i:]


def make_handler(builder: Builder) -> type[BaseHTTPRequestHandler]:
    class Handler(BaseHTTPRequestHandler):
        server_version = "imcgen-preview"

        def log_message(self, format: str, *args: object) -> None:  # quiet
            return

        def _send(self, status: HTTPStatus, body: str, ctype: str) -> None:
            data = body.encode("utf-8")
            self.send_response(status)
            self.send_header("Content-Type", ctype)
            self.send_header("Content-Length", str(len(data)))
            self.send_header("Cache-Control", "no-store")
            self.end_headers()
            self.wfile.write(data)

        def do_GET(self) -> None:
            path = unquote(urlsplit(self.path).path)
            if path == VERSION_PATH:
                self._send(
                    HTTPStatus.OK, json.dumps({"version": builder.version}), "application/json"
                )
                return
            rel = path.lstrip("/") or "index.html"
            page = builder.page(rel)
            if page is None:
                self._send(
                    HTTPStatus.NOT_FOUND,
                    _inject(f"<html><body><p>No page {html.escape(rel)}</p></body></html>"),
                    "text/html; charset=utf-8",
                )
                return
            self._send(HTTPStatus.OK, _inject(page), "text/html; charset=utf-8")

    return Handler


def serve(
    spec: Path, compare: Path | None, port: int, ready: Callable[[int], None] | None = None
) -> None:
    builder = Builder(spec, compare)
    builder.refresh()
    httpd = ThreadingHTTPServer((HOST, port), make_handler(builder))
    httpd.daemon_threads = True
    stop = threading.Event()
    watcher = threading.Thread(target=builder.watch, args=(stop,), daemon=True)
    watcher.start()
    actual = httpd.server_address[1]
    print(f"imcgen preview: serving {spec} on http://{HOST}:{actual}/ (Ctrl-C stops)", flush=True)
    if ready:
        ready(actual)
    try:
        httpd.serve_forever(poll_interval=0.2)
    finally:
        stop.set()
        httpd.server_close()


def add_arguments(p: argparse.ArgumentParser) -> None:
    p.epilog = (
        "Listens on 127.0.0.1 only. FILE (and OLD) are watched: on every save the docs are"
        " rebuilt and open pages reload by themselves. While a spec fails `imcgen check`,"
        " the page shows its diagnostics (file:line) instead of stale docs. Ctrl-C stops."
    )
    p.add_argument(
        "--spec", required=True, type=Path, metavar="FILE", help="the IMC.xml to preview and watch"
    )
    p.add_argument(
        "--compare",
        type=Path,
        metavar="OLD",
        help="mark the changes against this older IMC.xml (default: none)",
    )
    p.add_argument(
        "--port",
        type=int,
        default=8000,
        help="port on 127.0.0.1 (default 8000; 0 picks a free one)",
    )


def run(args: argparse.Namespace) -> int:
    if not 0 <= args.port <= 65535:
        print(f"imcgen preview: port {args.port} is not in 0..65535", file=sys.stderr)
        return 1
    try:
        serve(args.spec, args.compare, args.port)
    except OSError as e:
        print(f"imcgen preview: cannot listen on {HOST}:{args.port}: {e.strerror}", file=sys.stderr)
        return 1
    except KeyboardInterrupt:
        pass
    return 0


__all__ = ["Builder", "error_page", "render_html", "serve"]
