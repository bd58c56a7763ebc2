"""C++, as the generated tree's ``.clang-format`` (Google based; `STYLES["cpp"]`)
would lay out the few places where a line's wrapping depends on its length.

Each helper lays out one construct the templates write (a comment, a block of
lines with trailing comments, a braced list, a member declaration, a
``return`` of calls joined by ``&&``); everything else the templates write is
already in that style. tests/test_format_cpp.py checks the helpers against
clang-format itself, and the output of every spec it generates.
"""

from __future__ import annotations

import re
from collections.abc import Callable, Sequence

from imcgen.codegen.linebreak import STYLES, fill

CPP = STYLES["cpp"]

#: A word a comment line must not start with: it would read as a numbered list.
_NUMBERED = re.compile(r"[1-9][0-9]?\.")


def reflow(text: str, prefix: str) -> str:
    """A comment written after `prefix` (its indent and ``//`` or ``///``, with
    the space), its lines separated by newlines, each of words with single
    spaces: the lines as they are while they fit in CPP.width; from the first
    that does not, the rest of the comment filled greedily into lines that do,
    each continued with the same prefix. A break never leaves a line ending in
    a backslash nor starts one with ``1.``; a word longer than a line stays
    whole."""
    lines = text.split("\n")
    width = CPP.width - len(prefix)
    over = next((i for i, line in enumerate(lines) if len(line) > width), len(lines))
    out = lines[:over]
    rest = " ".join(lines[over:])
    while len(rest) > width:
        cut = rest.rfind(" ", 0, width + 1)
        while cut > 0 and (rest[cut - 1] == "\\" or _NUMBERED.match(rest, cut + 1)):
            cut = rest.rfind(" ", 0, cut)
        if cut <= 0:
            cut = rest.find(" ", width)
            if cut < 0:
                break
        out.append(rest[:cut])
        rest = rest[cut + 1 :]
    if rest:
        out.append(rest)
    return ("\n" + prefix).join(out)


def _continues(content: str) -> bool:
    """Whether clang-format would reflow a comment line's content into the line
    before it: not a list item, tag or note, nor two punctuation characters."""
    text = content.strip()
    marks = ("@", "TODO", "FIXME", "XXX", "-# ", "- ", "+ ", "* ")
    return (
        len(text) >= 2
        and not text.startswith(marks)
        and not re.match(r"[1-9][0-9]?\. ", text)
        and not text.endswith("\\")
        and not (_punctuation(text[0]) and _punctuation(text[1]))
    )


def _punctuation(char: str) -> bool:
    return char.isascii() and not char.isalnum() and not char.isspace()


def fit_comment(block: str, prefix: str = "// ") -> str:
    """Lines of ``//`` comments (a file's opening comment) as clang-format
    leaves them: each paragraph (a line and those after it that it would
    reflow into it, up to an empty comment line or a line of code) as `reflow`
    lays it out."""
    out: list[str] = []
    para: list[str] = []

    def flush() -> None:
        if para:
            out.append(prefix + reflow("\n".join(para), prefix))
            para.clear()

    for line in block.split("\n"):
        content = line[len(prefix) :] if line.startswith(prefix) else None
        if content is None or not content.strip():
            flush()
            out.append(line)
            continue
        if not _continues(content):
            flush()
        para.append(content)
    flush()
    return "\n".join(out)


def fit_opening_comment(text: str) -> str:
    """A file's text with its opening ``//`` comment (the lines up to the first
    that is not one) laid out by `fit_comment`."""
    lines = text.split("\n")
    count = next((i for i, line in enumerate(lines) if not line.startswith("//")), len(lines))
    return "\n".join([fit_comment("\n".join(lines[:count])), *lines[count:]])


def align_comments(block: str) -> str:
    """A block of lines, some with a trailing comment after two spaces
    (``code;  ///< text``): the comments of consecutive lines start in one
    column, the first past the longest code, as long as they all still fit in
    CPP.width; a comment that would not starts a new run. A comment that does not
    fit even after its own code goes before it, on lines of its own (``///<``
    becomes ``///``), rather than be broken the way clang-format would."""
    out: list[str] = []
    run: list[tuple[str, str]] = []
    low, high = 0, CPP.width

    def flush() -> None:
        out.extend(f"{code.ljust(low - 2)}  {comment}" for code, comment in run)
        run.clear()

    for line in block.split("\n"):
        code, sep, comment = line.partition("  //")
        if not sep or not code.strip():
            flush()
            out.append(line)
            continue
        comment = "//" + comment
        start, end = len(code) + 2, CPP.width - len(comment)
        if start > end:
            # too long even for its own code: a documentation comment before it
            flush()
            indent = code[: len(code) - len(code.lstrip())]
            prefix, text = comment.split(" ", 1)
            prefix = indent + prefix.replace("///<", "///").replace("//!<", "//!") + " "
            out.append(prefix + reflow(text, prefix))
            out.append(code)
            continue
        if run and (start > high or end < low):
            flush()
        if not run:
            low, high = start, end
        else:
            low, high = max(low, start), min(high, end)
        run.append((code, comment))
    flush()
    return "\n".join(out)


def braced_list(block: str, indent: int, nested: bool = False) -> str:
    """The items of a braced initializer list that ends in a comma, one per
    line of `block` (each with its comma), as lines at `indent`: in as few
    columns as give the fewest rows, when clang-format would lay them out in
    columns (at least 5 items, or 19 in a nested list; the items of a column
    within 10 columns of each other in length; a row within the line), else
    one per line."""
    items = [line.strip() for line in block.split("\n") if line.strip()]
    pad = " " * indent
    best: list[int] | None = None
    best_rows = 0
    if len(items) >= (19 if nested else 5):
        for count in range(1, CPP.width // 3 + 1):
            if count > len(items):
                break
            sizes = [max(len(s) for s in items[c::count]) for c in range(count)]
            smallest = [min(len(s) for s in items[c::count]) for c in range(count)]
            if any(sizes[c] - smallest[c] > 10 for c in range(count - 1)):
                continue
            total = sum(sizes) + count - 1
            if total > CPP.width - indent and count > 1:
                continue
            rows = -(-len(items) // count)
            if best is None or rows < best_rows:
                best, best_rows = sizes, rows
    if best is None or len(best) == 1:
        return "".join(f"{pad}{s}\n" for s in items)
    lines = []
    for row in range(0, len(items), len(best)):
        cells = items[row : row + len(best)]
        text = " ".join(s.ljust(best[c]) for c, s in enumerate(cells[:-1]))
        lines.append(pad + (text + " " if text else "") + cells[-1])
    return "".join(line + "\n" for line in lines)


def cpp_declaration(
    indent: int, ctype: str, name: str, value: str = "", braces: bool = False
) -> str:
    """A member declaration at `indent`: ``ctype name = value;``, ``ctype name{};``
    (`braces`) or ``ctype name;``: on one line when it fits, else broken after the
    ``=``, and when the type and name alone do not fit, after the type too,
    each continuation 4 columns further in."""
    pad, more = " " * indent, " " * (indent + 4)
    init = f" = {value}" if value else "{}" if braces else ""
    line = f"{pad}{ctype} {name}{init};"
    if len(line) <= CPP.width:
        return line
    if value and len(f"{pad}{ctype} {name} =") <= CPP.width:
        return f"{pad}{ctype} {name} =\n{more}{value};"
    if not value or len(f"{more}{name}{init};") <= CPP.width:
        return f"{pad}{ctype}\n{more}{name}{init};"
    return f"{pad}{ctype}\n{more}{name} =\n{more}    {value};"


class CppCall:
    """A call ``callee(args...)`` as one operand of `chain`."""

    def __init__(self, callee: str, *args: str) -> None:
        self.callee = callee
        self.args = list(args)

    def __str__(self) -> str:
        return f"{self.callee}({', '.join(self.args)})"

    def broken(self, column: int, indent: int | None, end: str) -> list[str]:
        """The call starting at `column` and followed by `end`, its arguments
        packed greedily after the parenthesis; or, when `indent` is given and
        that takes fewer lines, packed from the next line at `indent`. The
        first line's text has no indent."""
        head = f"{self.callee}("
        if not self.args:
            return [head]
        pieces = [a + "," for a in self.args[:-1]] + [self.args[-1] + ")" + end]
        pad = " " * (column + len(head))
        first = [head + pieces[0], *pieces[1:]]
        aligned = fill(first, CPP.width, indent=pad, first_width=CPP.width - column)
        if indent is None:
            return aligned
        after = [head, *fill(pieces, CPP.width, first=" " * indent, indent=" " * indent)]
        return after if len(after) < len(aligned) else aligned


def cpp_chain(lead: str, calls: Sequence[CppCall], indent: int, op: str = "&&") -> str:
    """``lead`` followed by the calls joined by `op` and a semicolon, written at
    `indent`: as many operands on a line as fit, the others on lines aligned
    with the first. An operand that fits on no line is broken in its argument
    list: where it would start a line, unless it is the last and broken where
    the last line ends it takes no more lines; the operand after one broken
    starts a new line."""
    first = " " * indent + lead
    column = len(first)
    # the parenthesis of a call broken after it indents relative to the
    # statement when the call is all of it, else to the operands
    paren_indent = indent + 4 if len(calls) == 1 else column + 4
    lines = [first]
    broke = False
    for i, call in enumerate(calls):
        end = f" {op}" if i + 1 < len(calls) else ";"
        text = str(call) + end
        if i == 0:
            parts = (
                [text]
                if column + len(text) <= CPP.width
                else call.broken(column, paren_indent, end)
            )
        elif not broke and len(lines[-1]) + 1 + len(text) <= CPP.width:
            parts = [" " + text]
        elif column + len(text) <= CPP.width:
            parts = ["", " " * column + text]
        else:
            own = call.broken(column, paren_indent, end)
            here = call.broken(len(lines[-1]) + 1, None, end)
            fits_here = len(lines[-1]) + 1 + len(here[0]) <= CPP.width
            if i + 1 == len(calls) and len(lines) == 1 and fits_here and len(here) <= len(own):
                parts = [" " + here[0], *here[1:]]
            else:
                parts = ["", " " * column + own[0], *own[1:]]
        lines[-1] += parts[0]
        lines.extend(parts[1:])
        broke = len(parts) > (1 if parts[0] else 2)
    return "\n".join(lines)


#: the Jinja2 filters the C++ templates use
FILTERS: dict[str, Callable[..., str]] = {
    "reflow": reflow,
    "fit_comment": fit_comment,
    "align_comments": align_comments,
    "braced_list": braced_list,
}
#: the Jinja2 globals the C++ templates use
GLOBALS: dict[str, object] = {"call": CppCall, "chain": cpp_chain, "declaration": cpp_declaration}
