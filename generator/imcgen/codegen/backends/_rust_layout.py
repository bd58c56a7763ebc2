"""Line layout for the Rust templates, by rustfmt's rules (edition 2021, default
config), so the rendered text is already what rustfmt would make of it and no
formatter runs at generation time.

Most of the templates' text has one layout whatever the spec; the helpers here
decide the rest, the constructs whose wrapping depends on how long the spec's
names are: a function signature, a call or a match arm, a struct literal, an
array, a `use` list, an assignment, a sum. Each measures the one-line form
against rustfmt's `max_width` (100) and its "small heuristics" (a call's
arguments at most 60 wide, a struct literal's fields 18, an array's items 60)
and otherwise lays the construct out the way rustfmt breaks it. A template
builds the expression from `call(...)` and friends and asks for it laid out at
its indent; the helpers return the text without the first line's indent.
"""

from __future__ import annotations

from collections.abc import Iterable

MAX_WIDTH = 100
TAB = 4
#: rustfmt's small heuristics (`use_small_heuristics = "Default"` at max_width 100)
FN_CALL_WIDTH = 60
STRUCT_LIT_WIDTH = 18
ARRAY_WIDTH = 60
CHAIN_WIDTH = 60
#: an array whose items are all at most this wide is filled line by line
SHORT_ITEM = 10


# The expressions are built once by a template and measured several times while they
# are laid out, so each works out its one-line text and whether it is narrow (see
# _narrow) when it is made.


class Call:
    """`head(args...)tail`: a call (or tuple struct) whose arguments rustfmt may
    put one per line; `tail` follows the closing parenthesis: `?`, or a method
    chained on (`?.into_any()`), which goes on a line of its own when the call
    is broken."""

    __slots__ = ("args", "head", "narrow", "tail", "text")
    text: str
    narrow: bool

    def __init__(self, head: str, args: tuple[Expr, ...], tail: str = "") -> None:
        self.head = head
        self.args = args
        self.tail = tail
        narrow = True
        parts = []
        for a in args:
            if isinstance(a, str):
                parts.append(a)
            else:
                parts.append(a.text)
                narrow = narrow and a.narrow
        inside = ", ".join(parts)
        self.text = f"{head}({inside}){tail}"
        lone = args[0] if len(args) == 1 else None
        # a lone word, sum or method chain is not held to the call width (only the
        # calls inside it are); a lone call is
        if isinstance(lone, str):
            narrow = True
        elif not (isinstance(lone, Sum) or (isinstance(lone, Call) and "." in lone.tail)):
            narrow = narrow and len(inside) <= FN_CALL_WIDTH
        self.narrow = narrow


class Assign:
    """`lhs = rhs`, an assignment expression (a match arm's body), or with `op`
    ": " a struct literal's field."""

    __slots__ = ("lhs", "narrow", "op", "rhs", "text")
    text: str
    narrow: bool

    def __init__(self, lhs: str, rhs: Expr, op: str = " = ") -> None:
        self.lhs = lhs
        self.rhs = rhs
        self.op = op
        self.text = f"{lhs}{op}{flat(rhs)}"
        self.narrow = _narrow(rhs)


class Sum:
    """`a + b + ...`: a sum that rustfmt breaks before each `+`."""

    __slots__ = ("narrow", "terms", "text")
    text: str
    narrow: bool

    def __init__(self, terms: tuple[Expr, ...]) -> None:
        self.terms = terms
        self.text = " + ".join(flat(t) for t in terms)
        self.narrow = all(_narrow(t) for t in terms)


class Array:
    """`head items close`, an array literal (`&[` ... `]`, or `X(&[` ... `])`)."""

    __slots__ = ("close", "head", "items", "narrow", "text")
    text: str
    narrow: bool

    def __init__(self, head: str, items: tuple[str, ...], close: str) -> None:
        self.head = head
        self.items = items
        self.close = close
        inside = ", ".join(items)
        self.text = head + inside + close
        self.narrow = len(inside) <= ARRAY_WIDTH


Expr = str | Call | Assign | Sum | Array


def ids(head: str, items: Iterable[int], close: str) -> Array:
    """An array of ids (`Some(&[1, 2])`: head `Some(&[`, close `])`), which rustfmt
    fills line by line."""
    return Array(head, tuple(str(i) for i in items), close)


def call(head: str, *args: Expr, tail: str = "") -> Call:
    return Call(head, tuple(args), tail)


def assign(lhs: str, rhs: Expr) -> Assign:
    return Assign(lhs, rhs)


def plus(*terms: Expr) -> Expr:
    return terms[0] if len(terms) == 1 else Sum(tuple(terms))


def flat(e: Expr) -> str:
    """The expression on one line."""
    return e if isinstance(e, str) else e.text


def _narrow(e: Expr) -> bool:
    """Whether every call in `e` keeps its arguments within the call width on
    one line (rustfmt puts wider ones one per line even where the line fits)."""
    return True if isinstance(e, str) else e.narrow


def _one_line(e: Expr, col: int, suffix: str) -> str | None:
    text = flat(e)
    if col + len(text) + len(suffix) <= MAX_WIDTH and _narrow(e):
        return text
    return None


def lay(e: Expr, col: int, indent: int, suffix: str = "") -> str:
    """`e` laid out starting at column `col` of a line whose block indent is
    `indent`, followed by `suffix` (which the caller writes): the text from
    `col` on, later lines with their indent."""
    one = _one_line(e, col, suffix)
    if one is not None:
        return one
    if isinstance(e, str):
        return e
    if isinstance(e, Call):
        return _lay_call(e, col, indent)
    if isinstance(e, Assign):
        return _lay_assign(e, col, indent, suffix)
    if isinstance(e, Array):
        return array(indent, e.head, list(e.items), e.close)
    return _lay_sum(e, col, indent)


def _lay_call(e: Call, col: int, indent: int) -> str:
    # a lone argument that is itself a call or a sum "overflows": it keeps the
    # line and breaks inside itself (never onto one line: the whole would have
    # been), while what it leaves on the line is within the call width
    if len(e.args) == 1 and isinstance(e.args[0], Call | Sum):
        lone = e.args[0]
        at = col + len(e.head) + 1
        inner = (
            _lay_call(lone, at, indent) if isinstance(lone, Call) else _lay_sum(lone, at, indent)
        )
        first = len(inner.split("\n", 1)[0])
        if first <= FN_CALL_WIDTH and at + first < MAX_WIDTH:
            return f"{e.head}({inner}){e.tail}"
    pad = " " * (indent + TAB)
    lines = [e.head + "("]
    for a in e.args:
        lines.append(pad + lay(a, indent + TAB, indent + TAB, ",") + ",")
    # a method chained after a call broken over lines starts a line of its own
    dot = e.tail.find(".")
    if dot >= 0:
        lines.append(" " * indent + ")" + e.tail[:dot])
        lines.append(" " * indent + e.tail[dot:])
    else:
        lines.append(" " * indent + ")" + e.tail)
    return "\n".join(lines)


def _lay_assign(e: Assign, col: int, indent: int, suffix: str) -> str:
    rhs_col = col + len(e.lhs) + len(e.op)
    same = _one_line(e.rhs, rhs_col, suffix)
    if same is not None:
        return f"{e.lhs}{e.op}{same}"
    op = e.op.rstrip()
    pad = " " * (indent + TAB)
    # an assignment moves a right side that then fits on a line under it; a
    # struct field keeps its value beside it, broken, while the first line fits
    nxt = _one_line(e.rhs, indent + TAB, suffix)
    if nxt is not None and op == " =":
        return f"{e.lhs}{op}\n{pad}{nxt}"
    broken = lay(e.rhs, rhs_col, indent, suffix)
    if rhs_col + len(broken.split("\n", 1)[0]) <= MAX_WIDTH:
        return f"{e.lhs}{e.op}{broken}"
    return f"{e.lhs}{op}\n{pad}{nxt or lay(e.rhs, indent + TAB, indent + TAB, suffix)}"


def _lay_sum(e: Sum, col: int, indent: int) -> str:
    cont = indent + TAB
    first = lay(e.terms[0], col, cont)
    lines = [first]
    for t in e.terms[1:]:
        # a first term no wider than the continuation's indent keeps the second
        # term beside it (rustfmt leaves no orphan)
        if len(lines) == 1 and "\n" not in lines[0] and col + len(lines[0]) <= cont:
            lines[0] += " + " + lay(t, col + len(lines[0]) + 3, cont)
            continue
        lines.append(" " * cont + "+ " + lay(t, cont + 2, cont))
    return "\n".join(lines)


# -- what the templates call -------------------------------------------------


def stmt(indent: int, e: Expr, end: str = ";") -> str:
    """A statement or tail expression at `indent` (without the first line's indent)."""
    return lay(e, indent, indent, end) + end


def let(indent: int, head: str, e: Expr) -> str:
    """`head = e;` (head: `let x` or a place), the right side kept on the line
    or moved under it as rustfmt does."""
    return lay(Assign(head, e), indent, indent, ";") + ";"


def arm(indent: int, pat: str, body: Expr) -> str:
    """A match arm `pat => body,`: on one line if it fits, else the body in a
    block of its own, or (a call that fits neither way) broken after `pat =>`."""
    col = indent + len(pat) + 4
    one = _one_line(body, col, ",")
    if one is not None:
        return f"{pat} => {one},"
    inner = indent + TAB
    nxt = lay(body, inner, inner)
    if "\n" not in nxt or not isinstance(body, Call):
        return f"{pat} => {{\n{' ' * inner}{nxt}\n{' ' * indent}}}"
    return f"{pat} => {lay(body, col, indent, ',')},"


def chain(indent: int, root: str, links: list[str], end: str = "") -> str:
    """A method chain `root.a().b()`: on one line while it is at most 60 wide,
    else a link per line under the root (a root longer than the indent)."""
    one = root + "".join(links)
    if len(one) <= CHAIN_WIDTH and indent + len(one) + len(end) <= MAX_WIDTH:
        return one + end
    pad = "\n" + " " * (indent + TAB)
    return root + "".join(pad + link for link in links) + end


def cond(indent: int, head: str, terms: list[str]) -> str:
    """`head a && b {` (head: `if`, `while`): on one line if it fits, else a
    term per line and the brace on a line of its own."""
    one = f"{head} {' && '.join(terms)} {{"
    if indent + len(one) <= MAX_WIDTH:
        return one
    pad = "\n" + " " * (indent + TAB) + "&& "
    return f"{head} {terms[0]}{pad}{pad.join(terms[1:])}\n{' ' * indent}{{"


def sig(indent: int, head: str, params: list[str], ret: str = "", end: str = " {") -> str:
    """A function signature `head(params) -> ret {`: on one line if it fits,
    else a parameter per line."""
    arrow = f" -> {ret}" if ret else ""
    one = f"{head}({', '.join(params)}){arrow}{end}"
    if indent + len(one) <= MAX_WIDTH:
        return one
    pad = " " * (indent + TAB)
    body = "".join(f"{pad}{p},\n" for p in params)
    return f"{head}(\n{body}{' ' * indent}){arrow}{end}"


def field(name: str, value: Expr) -> Assign:
    """A struct literal's field `name: value`."""
    return Assign(name, value, ": ")


def struct_lit(indent: int, name: str, fields: list[Expr], end: str = "") -> str:
    """A struct literal or definition `name { a: x, b: y }`: on one line while
    the fields are short, else a field per line."""
    if not fields:
        return f"{name} {{}}{end}"
    inside = ", ".join(flat(f) for f in fields)
    one = f"{name} {{ {inside} }}{end}"
    if len(inside) <= STRUCT_LIT_WIDTH and indent + len(one) <= MAX_WIDTH:
        return one
    inner = indent + TAB
    body = "".join(f"{' ' * inner}{lay(f, inner, inner, ',')},\n" for f in fields)
    return f"{name} {{\n{body}{' ' * indent}}}{end}"


def array(indent: int, head: str, items: list[str], end: str = "];") -> str:
    """`head` (ending in `[`), the items, `end`: on one line if short, else
    filled line by line (short items) or an item per line."""
    inside = ", ".join(items)
    if len(inside) <= ARRAY_WIDTH and indent + len(head) + len(inside) + len(end) <= MAX_WIDTH:
        return f"{head}{inside}{end}"
    pad = " " * (indent + TAB)
    if all(len(i) <= SHORT_ITEM for i in items):
        return f"{head}\n{_fill(pad, items)}\n{' ' * indent}{end}"
    body = "".join(f"{pad}{i},\n" for i in items)
    return f"{head}\n{body}{' ' * indent}{end}"


def _fill(pad: str, items: list[str]) -> str:
    lines: list[str] = []
    line = ""
    for item in items:
        # rustfmt fills to one short of the width
        if line and len(line) + 1 + len(item) + 1 < MAX_WIDTH:
            line += " " + item + ","
        else:
            if line:
                lines.append(line)
            line = pad + item + ","
    lines.append(line)
    return "\n".join(lines)


def use(indent: int, path: str, items: list[str]) -> str:
    """`use path::{items};` (items in rustfmt's order already): one item without
    braces; a list that does not fit filled line by line."""
    if len(items) == 1:
        return f"use {path}::{items[0]};"
    one = f"use {path}::{{{', '.join(items)}}};"
    if indent + len(one) <= MAX_WIDTH:
        return one
    return f"use {path}::{{\n{_fill(' ' * (indent + TAB), items)}\n{' ' * indent}}};"


#: the Jinja globals the Rust templates use
GLOBALS: dict[str, object] = {
    "call": call,
    "rs_ids": ids,
    "rs_flat": flat,
    "assign": assign,
    "field": field,
    "plus": plus,
    "rs_stmt": stmt,
    "rs_let": let,
    "rs_arm": arm,
    "rs_sig": sig,
    "rs_struct": struct_lit,
    "rs_array": array,
    "rs_use": use,
    "rs_chain": chain,
    "rs_cond": cond,
}
