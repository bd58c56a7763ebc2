"""The docs backend: the spec's documentation for spec editors, as Markdown
(`markdown/`) and as self-contained HTML (`html/`). The pages are those of
`imcgen docs`; see `imcgen.codegen.docs` for what they hold."""

from __future__ import annotations

from imcgen.codegen.docs import environment, render_docs
from imcgen.codegen.layout import Layout

NAME = "docs"
DESCRIPTION = "documentation for spec editors: Markdown pages and self-contained HTML pages"

#: how long it renders a large spec, relative to the others (see `Backend`)
COST = 2.6

#: output folder for each docs format
FOLDERS = {"md": "markdown", "html": "html"}


#: the folders `render_part` renders one by one (imcgen generate may render them in
#: two processes)
PARTS = tuple(FOLDERS.values())


def render_part(lay: Layout, part: str) -> dict[str, str | bytes]:
    """The files of one folder of PARTS (their paths start with it). The docs read
    the model (`lay.spec`), not the layout."""
    fmt = next(f for f, folder in FOLDERS.items() if folder == part)
    files: dict[str, str | bytes] = {
        f"{part}/{rel}": text for rel, text in render_docs(lay.spec, fmt).items()
    }
    if fmt == "md":
        # what the tree is and how it was made (beside the pages: the docs' parts are
        # written folder by folder, and nothing is kept beside them)
        files[f"{part}/README.md"] = (
            environment(lay.spec, fmt).get_template("README.md.j2").render()
        )
    return files


def render(lay: Layout) -> dict[str, str | bytes]:
    files: dict[str, str | bytes] = {}
    for part in PARTS:
        files.update(render_part(lay, part))
    return files
