"""`imcgen docs`: documentation for people who edit the spec, in Markdown or HTML.

One page per category, a page of the global enumerations and bitfields, and an
index. Each message is laid out as the IMC documentation lays it out: name,
description, Abbreviation, Identification Number, Payload Size, Message Size,
Flags, the field table (Name, Abbreviation, Unit, Type, Description, Range), then
each inline enumeration or bitfield with its Abbreviation, Prefix and values.

All the text is in `templates/docs/md/` and `templates/docs/html/`. This module
only names pages and anchors and spells the table cells the IMC docs way
("Enumerated (Enum Command)", "message (TREX Token)", "Same as field type").

`render_docs(spec, fmt)` returns {relative path: text}; the `docs` backend and the
other tools call it. `badges` adds short labels under a message's heading (a slot
for facts other tools compute, such as a wire fingerprint).
"""

from __future__ import annotations

import argparse
import re
import sys
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING

import jinja2
from markupsafe import Markup

from imcgen import __version__
from imcgen.codegen.render import banner_lines, make_environment, render_all, write_tree
from imcgen.resources import templates_root
from imcgen.spec.fingerprint import message_fingerprints, spec_fingerprint
from imcgen.spec.loader import load
from imcgen.spec.model import Enumeration, Field, Message, Spec, Value

if TYPE_CHECKING:
    from imcgen.diff.engine import Change, DiffResult

#: The formats `imcgen docs` writes, by --format value: (template folder, file suffix).
FORMATS: dict[str, tuple[str, str]] = {"md": ("md", ".md"), "html": ("html", ".html")}
DEFAULT_FORMAT = "md"
DEFAULT_SPEC = "spec/IMC.xml"

INDEX_PAGE = "index"
CHANGES_PAGE = "changes"
ENUMS_PAGE = "enumerations"
NO_DESCRIPTION = "No description"
SAME_AS_TYPE = "Same as field type"


# -- pages and anchors ----------------------------------------------------------------


@dataclass(frozen=True)
class Ref:
    """A link target: a page (without suffix) and an anchor on it."""

    label: str
    page: str
    anchor: str


@dataclass(frozen=True)
class Cell:
    """A table cell as the IMC docs spell it: a word, optionally followed by a
    parenthesised name that links somewhere: "message (TREX Token)"."""

    word: str
    ref: Ref | None = None
    label: str | None = None  # a parenthesised name with no link target

    @property
    def text(self) -> str:
        name = self.ref.label if self.ref is not None else self.label
        return f"{self.word} ({name})" if name else self.word


def _slug(text: str) -> str:
    s = re.sub(r"[^a-z0-9]+", "-", text.lower()).strip("-")
    return s or "category"


def anchor_id(*parts: str) -> str:
    """An HTML id / Markdown anchor from name parts, safe in a URL fragment."""
    return "-".join(re.sub(r"[^A-Za-z0-9_.]+", "_", p) for p in parts)


class Pages:
    """Page names (file stems) for categories, and anchors for everything linked."""

    def __init__(self, spec: Spec) -> None:
        self.spec = spec
        self.categories: dict[str, str] = {}
        taken = {INDEX_PAGE, ENUMS_PAGE}
        for cat in spec.categories_used:
            base = _slug(cat)
            stem, n = base, 2
            while stem in taken:
                stem, n = f"{base}-{n}", n + 1
            taken.add(stem)
            self.categories[cat] = stem

    def category_of(self, m: Message) -> str:
        return m.category or "Uncategorized"

    def page_of(self, m: Message) -> str:
        return self.categories[self.category_of(m)]

    def message(self, m: Message) -> Ref:
        return Ref(m.name, self.page_of(m), anchor_id(m.abbrev))

    def group(self, abbrev: str) -> Ref:
        g = self.spec.group_by_abbrev[abbrev]
        return Ref(g.name or g.abbrev, INDEX_PAGE, anchor_id("group", g.abbrev))

    def values(self, e: Enumeration, owner: Message | None = None) -> Ref:
        label = values_title(e)
        if e.is_global or owner is None:
            return Ref(label, ENUMS_PAGE, anchor_id(e.kind, e.abbrev))
        return Ref(label, self.page_of(owner), anchor_id(owner.abbrev, e.abbrev))


# -- comparing with an older spec ---------------------------------------------------

#: How each message status reads on the page.
STATUS_LABELS: dict[str, str] = {
    "added": "added",
    "removed": "removed",
    "wire-breaking": "wire-breaking",
    "compatible": "wire-compatible",
    "api-only": "API change only",
    "docs-only": "docs only",
}


@dataclass(frozen=True)
class Comparison:
    """What the docs need to mark NEW against OLD: the diff and the old messages."""

    old: Spec
    result: DiffResult

    @classmethod
    def of(cls, old: Spec, new: Spec) -> Comparison:
        from imcgen.diff.engine import diff_specs  # here: only a comparison needs the diff engine

        return cls(old, diff_specs(old, new))

    def status(self, m: Message) -> str | None:
        return self.result.message_status(m.id)

    def label(self, status: str) -> str:
        return STATUS_LABELS.get(status, status)

    def changes(self, m: Message) -> tuple[Change, ...]:
        return tuple(c for c in self.result.changes if c.scope == "message" and c.id == m.id)

    def old_message(self, m: Message) -> Message | None:
        old_id = self.result.old_id(m.id)
        return None if old_id is None else self.old.by_id.get(old_id)

    def removed(self) -> list[Message]:
        """OLD's messages that NEW no longer has, by id."""
        ids = {c.id for c in self.result.changes if c.kind == "message_removed"}
        return sorted((m for m in self.old.messages if m.id in ids), key=lambda m: m.id)

    def sections(self) -> list[tuple[str, tuple[Change, ...]]]:
        return self.result.sections()

    def header_changes(self) -> tuple[Change, ...]:
        """The changes of the packet header and footer (the sync number included),
        which the index shows: they concern every message."""
        return self.result.header_changes()


# -- how the IMC docs spell things ---------------------------------------------------


def values_title(e: Enumeration) -> str:
    """ "Enum Command", "Bitfield ServiceType", "Special values of Depth"."""
    if e.kind == "enum":
        return f"Enum {e.name}"
    if e.kind == "bitfield":
        return f"Bitfield {e.name}"
    return f"Special values of {e.name}"


def description(text: str) -> str:
    return text if text.strip() else NO_DESCRIPTION


def flags_text(m: Message) -> str:
    return ", ".join(m.flags)


def unit_cell(pages: Pages, m: Message, f: Field) -> Cell:
    """ "-" with no unit; the unit; for enumerated and bitfield fields the unit and
    the values' title in parentheses: "Enumerated (Enum Command)"."""
    e = f.values
    if e is not None and e.kind in ("enum", "bitfield"):
        word = f.unit or ("Enumerated" if e.kind == "enum" else "Bitfield")
        return Cell(word, pages.values(e, m))
    if e is not None and not e.is_global:  # special values: the unit, and where they are listed
        return Cell(f.unit or "-", pages.values(e, m))
    if f.unit is None and f.enum_def is not None:
        return Cell("Enumerated", label=f"Enum {f.enum_def}")
    if f.unit is None and f.bitfield_def is not None:
        return Cell("Bitfield", label=f"Bitfield {f.bitfield_def}")
    return Cell(f.unit or "-")


def type_cell(pages: Pages, f: Field) -> Cell:
    """The wire type; for inline fields the message or group they hold:
    "message (TREX Token)", "message-list (TREX Attribute)", "message (Maneuver)"."""
    if not f.type.is_inline or f.message_type is None:
        return Cell(f.type_name)
    mt = f.message_type
    spec = pages.spec
    if mt in spec.by_abbrev:
        return Cell(f.type_name, pages.message(spec.by_abbrev[mt]))
    if mt in spec.group_by_abbrev:
        return Cell(f.type_name, pages.group(mt))
    return Cell(f.type_name, label=mt)


def range_text(f: Field) -> str:
    """ "Same as field type" without bounds, else "min=0, max=100" as written."""
    parts = []
    if f.min is not None:
        parts.append(f"min={f.min.strip()}")
    if f.max is not None:
        parts.append(f"max={f.max.strip()}")
    return ", ".join(parts) if parts else SAME_AS_TYPE


def value_id_text(e: Enumeration, v: Value, type_size: int | None = None) -> str:
    """Enumeration values in decimal; bitfield values in hex, as wide as the type."""
    if e.kind != "bitfield" or v.id < 0:
        return str(v.id)
    size = type_size
    if not size:
        top = max((x.id for x in e.values), default=0)
        size = next((n for n in (1, 2, 4, 8) if top < 1 << (8 * n)), 8)
    return f"0x{v.id:0{2 * size}X}"


def inline_values(m: Message) -> list[tuple[Field, Enumeration]]:
    """The fields of m with values of their own (not a global definition)."""
    return [(f, f.values) for f in m.fields if f.values is not None and not f.values.is_global]


def global_users(spec: Spec, e: Enumeration) -> list[tuple[Message, Field]]:
    """Fields that name a global enumeration or bitfield, in message id order."""
    out = []
    for m in sorted(spec.messages, key=lambda m: m.id):
        for f in m.fields:
            named = f.enum_def if e.kind == "enum" else f.bitfield_def
            if named == e.abbrev:
                out.append((m, f))
    return out


def global_users_of(spec: Spec) -> Callable[[Enumeration], list[tuple[Message, Field]]]:
    """global_users for every definition from one pass over the fields (the
    enumerations page asks for each)."""
    index: dict[tuple[str, str], list[tuple[Message, Field]]] = {}
    for m in sorted(spec.messages, key=lambda m: m.id):
        for f in m.fields:
            if f.enum_def is not None:
                index.setdefault(("enum", f.enum_def), []).append((m, f))
            if f.bitfield_def is not None:
                index.setdefault(("bitfield", f.bitfield_def), []).append((m, f))

    def users(e: Enumeration) -> list[tuple[Message, Field]]:
        return index.get(("enum" if e.kind == "enum" else "bitfield", e.abbrev), [])

    return users


# -- escaping -----------------------------------------------------------------------

_MD_SPECIAL = re.compile(r"[\\`*\[\]<&|]|^[#>]|(?<![A-Za-z0-9])_|_(?![A-Za-z0-9])", re.MULTILINE)


def md_escape(text: str) -> str:
    """Escape Markdown's inline syntax (CommonMark backslash escapes), keeping
    line breaks."""
    if _MD_SPECIAL.search(text) is None:  # most names and sentences: nothing to escape
        return text
    return _MD_SPECIAL.sub(lambda mo: "\\" + mo.group(0), text)


def md_cell(text: str) -> str:
    """One table cell: whitespace collapsed to single spaces, then escaped."""
    return md_escape(" ".join(text.split()))


def md_block(text: str) -> str:
    """A paragraph block: lines kept (without their indentation, which Markdown
    would read as code), escaped."""
    lines = [md_escape(line.strip()) for line in text.strip().splitlines()]
    return "\n".join(line for i, line in enumerate(lines) if line or lines[i - 1])


def md_code(text: str) -> str:
    """A code span holding text exactly, whatever backticks it contains."""
    text = " ".join(text.split())
    ticks = "`" * (max((len(r) for r in re.findall(r"`+", text)), default=0) + 1)
    pad = " " if text.startswith("`") or text.endswith("`") else ""
    return f"{ticks}{pad}{text}{pad}{ticks}"


def comment_safe(text: str) -> str:
    """Text that can sit inside an HTML/XML comment."""
    while "--" in text:
        text = text.replace("--", "- -")
    return text


def banner_comment(spec: Spec) -> str:
    lines = "\n".join(f"  {comment_safe(line)}" for line in banner_lines(spec))
    return f"<!--\n{lines}\n-->"


# -- rendering ----------------------------------------------------------------------


def environment(spec: Spec, fmt: str, compare: Comparison | None = None) -> jinja2.Environment:
    """The Jinja2 environment for one format: the project's settings
    (StrictUndefined, trim_blocks, lstrip_blocks), autoescape for HTML."""
    folder, suffix = FORMATS[fmt]
    html = fmt == "html"
    env = make_environment(
        jinja2.FileSystemLoader(str(templates_root() / "docs" / folder)), autoescape=html
    )
    pages = Pages(spec)

    def href(ref: Ref, here: str) -> str:
        page = "" if ref.page == here else ref.page + suffix
        return f"{page}#{ref.anchor}"

    def page_href(stem: str) -> str:
        return stem + suffix

    banner = banner_comment(spec)
    users = global_users_of(spec)
    fingerprints = message_fingerprints(spec)
    old_fingerprints = message_fingerprints(compare.old) if compare is not None else {}
    old_pages = Pages(compare.old) if compare is not None else None
    env.globals.update(
        spec=spec,
        compare=compare,
        fingerprint=lambda m: fingerprints[m.id],
        old_fingerprint=lambda m: old_fingerprints[m.id],
        spec_fingerprint=spec_fingerprint(spec),
        old_unit_cell=lambda m, f: unit_cell(old_pages or pages, m, f),
        old_type_cell=lambda f: type_cell(old_pages or pages, f),
        CHANGES_PAGE=CHANGES_PAGE,
        imcgen_version=__version__,
        banner_comment=Markup(banner) if html else banner,
        pages=pages,
        href=href,
        page_href=page_href,
        unit_cell=lambda m, f: unit_cell(pages, m, f),
        type_cell=lambda f: type_cell(pages, f),
        range_text=range_text,
        value_id_text=value_id_text,
        values_title=values_title,
        inline_values=inline_values,
        global_users=users,
        description=description,
        flags_text=flags_text,
        INDEX_PAGE=INDEX_PAGE,
        ENUMS_PAGE=ENUMS_PAGE,
    )
    env.filters.update(md=md_escape, md_cell=md_cell, md_block=md_block, md_code=md_code)
    return env


def render_docs(
    spec: Spec,
    fmt: str = DEFAULT_FORMAT,
    badges: Mapping[str, Sequence[str]] | None = None,
    compare: Spec | None = None,
) -> dict[str, str]:
    """The docs of a spec in one format ("md" or "html"): {relative path: text}.
    `badges` maps a message abbrev to short labels shown under its heading.
    `compare` (HTML only) is an older spec: every changed message is then marked,
    its old and new field tables are shown side by side, and a changes page lists
    every change, linked."""
    if fmt not in FORMATS:
        raise ValueError(f"unknown docs format {fmt!r} (known: {', '.join(FORMATS)})")
    if compare is not None and fmt != "html":
        raise ValueError("comparing two specs is shown in HTML only (--format html)")
    comparison = Comparison.of(compare, spec) if compare is not None else None
    env = environment(spec, fmt, comparison)
    pages: Pages = env.globals["pages"]  # type: ignore[assignment]
    suffix = FORMATS[fmt][1]
    by_cat: dict[str, list[Message]] = {c: [] for c in spec.categories_used}
    for m in spec.messages:
        by_cat[pages.category_of(m)].append(m)
    categories = [
        (c, pages.categories[c], sorted(ms, key=lambda m: m.id)) for c, ms in by_cat.items()
    ]
    common = {"categories": categories, "badges": dict(badges or {})}
    jobs: dict[str, tuple[str, Mapping[str, object]]] = {
        INDEX_PAGE + suffix: ("index" + suffix + ".j2", {**common, "here": INDEX_PAGE}),
        ENUMS_PAGE + suffix: ("enumerations" + suffix + ".j2", {**common, "here": ENUMS_PAGE}),
    }
    for cat, stem, messages in categories:
        jobs[stem + suffix] = (
            "category" + suffix + ".j2",
            {**common, "here": stem, "category": cat, "messages": messages},
        )
    if comparison is not None:
        jobs[CHANGES_PAGE + suffix] = ("changes" + suffix + ".j2", {**common, "here": CHANGES_PAGE})
    return render_all(env, jobs)


def render_compare(old: Spec, new: Spec) -> dict[str, str]:
    """The HTML docs of NEW with every change from OLD marked (see render_docs)."""
    return render_docs(new, "html", compare=old)


# -- command line -------------------------------------------------------------------


def add_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument(
        "--spec",
        default=DEFAULT_SPEC,
        help=f"the IMC.xml (or IMC.xml.gz) to read (default: {DEFAULT_SPEC})",
    )
    p.add_argument(
        "--out", required=True, metavar="DIR", help="folder to write the pages into (required)"
    )
    p.add_argument(
        "--format",
        choices=list(FORMATS),
        default=None,
        help=f"md: Markdown pages; html: self-contained HTML pages"
        f" (default: {DEFAULT_FORMAT}, or html with --compare)",
    )
    p.add_argument(
        "--compare",
        metavar="OLD",
        help="an older IMC.xml (default: none): mark every message changed since OLD (added, wire-breaking,"
        " compatible, docs only), show old and new field tables side by side, and add a"
        " changes page (HTML; implies --format html)",
    )
    p.add_argument(
        "-v",
        "--verbose",
        action="store_true",
        help="list every file written or removed (default: only the count)",
    )


def run(args: argparse.Namespace) -> int:
    spec = load(args.spec)
    old = load(args.compare) if args.compare else None
    if old is not None and args.format == "md":
        print("imcgen docs: --compare is shown in HTML only; use --format html", file=sys.stderr)
        return 1
    args.format = args.format or ("html" if old is not None else DEFAULT_FORMAT)
    files = render_docs(spec, args.format, compare=old)
    log = (lambda s: print(s, file=sys.stderr)) if args.verbose else None
    try:
        changed = write_tree(Path(args.out), files, log=log)
    except OSError as e:
        print(f"imcgen docs: cannot write {args.out}: {e.strerror or e}", file=sys.stderr)
        return 1
    if not getattr(args, "quiet", False):
        print(
            f"{len(files)} {args.format} page(s) for {spec.name} {spec.version}"
            f" ({len(spec.messages)} messages) in {args.out}, {len(changed)} changed"
        )
    return 0
