"""Line breaking for the generated code of every language, in one place.

Generation runs no formatter: each template writes its language's formatter style
itself (rustfmt for Rust, ruff format for Python, the runtime's .clang-format for
C++), and the few constructs whose breaking depends on how long the spec's names are
(a call, a signature, a bracketed list, a struct literal, an assignment, a comment)
are laid out here, by one mechanism: measure the construct's flat form at its column
against the language's `Style` (the table `STYLES`), and when it does not fit, break
it the way that language's formatter does (its rules are in `rust`, `python` and
`cpp` of this package). Every helper returns the construct's text with its first line
unindented (the template's line supplies that) and its other lines indented for the
column it starts at. Words of prose (doc comments, docstrings, arrays of short items)
are filled by one greedy `fill`.

tests/test_format_rust.py, test_format_python.py and test_format_cpp.py check the
output of every spec against the formatters themselves.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass


@dataclass(frozen=True)
class Style:
    """How one language's formatter lays out a line."""

    #: the column limit (rustfmt's max_width, ruff's line-length, ColumnLimit)
    width: int
    #: the indent of a block or of a continuation line
    indent: int = 4
    #: rustfmt's small heuristics (use_small_heuristics = "Default" at max_width 100):
    #: the widest a call's arguments, a struct literal's fields, an array's items and
    #: a method chain may be on one line
    call_width: int = 0
    struct_lit_width: int = 0
    array_width: int = 0
    chain_width: int = 0
    #: an array whose items are all at most this wide is filled line by line
    short_item: int = 0


#: each language's settings, as the generated code's formatter configuration has them
STYLES: dict[str, Style] = {
    "rust": Style(
        width=100, call_width=60, struct_lit_width=18, array_width=60, chain_width=60, short_item=10
    ),
    "python": Style(width=100),
    "cpp": Style(width=100),
}


def fits(style: Style, column: int, text: str) -> bool:
    """Whether `text` (one line) starting at `column` stays within the style's width."""
    return column + len(text) <= style.width


def fill(
    words: Sequence[str],
    width: int,
    *,
    first: str = "",
    indent: str = "",
    keep: Callable[[str], bool] | None = None,
    first_width: int | None = None,
) -> list[str]:
    """The words in lines of at most `width` (the first line `first_width`, when
    given; but for a word longer than that), each line taking words while they fit,
    one space apart: the first line starts with `first`, the others with `indent`; a
    word `keep` accepts never starts a line."""
    lines: list[str] = []
    line: str | None = None
    for w in words:
        limit = first_width if first_width is not None and not lines else width
        if line is None:
            line = first + w
        elif len(line) + 1 + len(w) <= limit or (keep is not None and keep(w)):
            line += " " + w
        else:
            lines.append(line)
            line = indent + w
    if line is not None:
        lines.append(line)
    return lines


def bracket(
    style: Style,
    head: str,
    items: Sequence[str],
    close: str,
    indent: int,
    *,
    flat: bool = True,
    flat_width: int | None = None,
    own_line: bool = False,
    fill_short: int = 0,
    comma: bool = True,
) -> str:
    """A bracketed list at `indent`: `head` (ending in its opening bracket), the items,
    `close` (the closing bracket and what follows it on its line), laid out by the
    first form that fits:

    - flat, on one line (unless not `flat`; the items no wider than `flat_width`,
      when given: rustfmt's small heuristics);
    - the items together on a line of their own (where the formatter does that:
      `own_line`, ruff for a call's arguments);
    - filled line by line after the bracket, each with its comma (rustfmt, for items
      all at most `fill_short` wide), one short of the width as rustfmt fills;
    - else one item a line, each with a comma (or, not `comma`, without).
    """
    inner = ", ".join(items)
    narrow = flat_width is None or len(inner) <= flat_width
    if flat and narrow and fits(style, indent, head + inner + close):
        return head + inner + close
    pad = " " * (indent + style.indent)
    end = " " * indent + close
    if own_line and fits(style, indent + style.indent, inner):
        return f"{head}\n{pad}{inner}\n{end}"
    if fill_short and all(len(i) <= fill_short for i in items):
        lines = fill([i + "," for i in items], style.width - 1, first=pad, indent=pad)
        return "\n".join([head, *lines, end])
    return "\n".join([head, *(pad + item + ("," if comma else "") for item in items), end])


def wrap_words(text: str, width: int) -> list[str]:
    """``textwrap.wrap(text, width, break_on_hyphens=False)`` for a text whose words
    are single-space separated with none around (``" ".join(text.split())``), the
    same lines, faster (`fill`). A word wider than the line, which textwrap breaks,
    goes to textwrap."""
    words = text.split(" ")
    if not text or any(len(w) > width or not w for w in words):
        import textwrap

        return textwrap.wrap(text, width, break_on_hyphens=False)
    return fill(words, width)
