"""The docs backend: the spec's documentation for spec editors, as Markdown
(`markdown/`) and as self-contained HTML (`html/`). The pages are those of
`imcgen docs`; see `imcgen.docs` for what they hold."""

from __future__ import annotations

from ..docs import render_docs
from ..model import Spec

NAME = "docs"
DESCRIPTION = "documentation for spec editors: Markdown pages and self-contained HTML pages"

#: output folder for each docs format
FOLDERS = {"md": "markdown", "html": "html"}


def render(spec: Spec) -> dict[str, str | bytes]:
    files: dict[str, str | bytes] = {}
    for fmt, folder in FOLDERS.items():
        for rel, text in render_docs(spec, fmt).items():
            files[f"{folder}/{rel}"] = text
    return files
