"""Rust, by rustfmt's rules (edition 2021, default config; the settings are
`STYLES["rust"]`).

Most of the templates' text has one layout whatever the spec; the helpers here
decide the rest, the constructs whose wrapping depends on how long the spec's
names are: a function signature, a call or a match arm, a struct literal, an
array, a `use` list, an assignment, a sum. Each measures the one-line form
against the width and rustfmt's "small heuristics" and otherwise lays the
construct out the way rustfmt breaks it. A template builds the expression from
`call(...)` and friends and asks for it laid out at its indent.
"""

from __future__ import annotations

from collections.abc import Iterable

from imcgen.codegen.linebreak import STYLES, bracket

RUST = STYLES["rust"]


# The expressions are built once by a template and measured several times while they
# are laid out, so each works out its one-line text and whether it is narrow (see
# _narrow) when it is made.


class RsCall:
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
        elif not (isinstance(lone, RsSum) or (isinstance(lone, RsCall) and "." in lone.tail)):
            narrow = narrow and len(inside) <= RUST.call_width
        self.narrow = narrow


class RsAssign:
    """`lhs = rhs`, an assignment expression (a match arm's body), or with `op`
    ": " a struct literal's field."""

    __slots__ = ("lhs", "narrow", "op", "rhs", "text")
    text: str
    narrow: bool

    def __init__(self, lhs: str, rhs: Expr, op: str = " = ") -> None:
        self.lhs = lhs
        self.rhs = rhs
        self.op = op
        self.text = f"{lhs}{op}{rs_flat(rhs)}"
        self.narrow = _rs_narrow(rhs)


class RsSum:
    """`a + b + ...`: a sum that rustfmt breaks before each `+`."""

    __slots__ = ("narrow", "terms", "text")
    text: str
    narrow: bool

    def __init__(self, terms: tuple[Expr, ...]) -> None:
        self.terms = terms
        self.text = " + ".join(rs_flat(t) for t in terms)
        self.narrow = all(_rs_narrow(t) for t in terms)


class RsArray:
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
        self.narrow = len(inside) <= RUST.array_width


Expr = str | RsCall | RsAssign | RsSum | RsArray


def rs_ids(head: str, items: Iterable[int], close: str) -> RsArray:
    """An array of ids (`Some(&[1, 2])`: head `Some(&[`, close `])`), which rustfmt
    fills line by line."""
    return RsArray(head, tuple(str(i) for i in items), close)


def rs_call(head: str, *args: Expr, tail: str = "") -> RsCall:
    return RsCall(head, tuple(args), tail)


def rs_assign(lhs: str, rhs: Expr) -> RsAssign:
    return RsAssign(lhs, rhs)


def rs_plus(*terms: Expr) -> Expr:
    return terms[0] if len(terms) == 1 else RsSum(tuple(terms))


def rs_flat(e: Expr) -> str:
    """The expression on one line."""
    return e if isinstance(e, str) else e.text


def _rs_narrow(e: Expr) -> bool:
    """Whether every call in `e` keeps its arguments within the call width on
    one line (rustfmt puts wider ones one per line even where the line fits)."""
    return True if isinstance(e, str) else e.narrow


def _rs_one_line(e: Expr, col: int, suffix: str) -> str | None:
    text = rs_flat(e)
    if col + len(text) + len(suffix) <= RUST.width and _rs_narrow(e):
        return text
    return None


def rs_lay(e: Expr, col: int, indent: int, suffix: str = "") -> str:
    """`e` laid out starting at column `col` of a line whose block indent is
    `indent`, followed by `suffix` (which the caller writes): the text from
    `col` on, later lines with their indent."""
    one = _rs_one_line(e, col, suffix)
    if one is not None:
        return one
    if isinstance(e, str):
        return e
    if isinstance(e, RsCall):
        return _rs_lay_call(e, col, indent)
    if isinstance(e, RsAssign):
        return _rs_lay_assign(e, col, indent, suffix)
    if isinstance(e, RsArray):
        return rs_array(indent, e.head, list(e.items), e.close)
    return _rs_lay_sum(e, col, indent)


def _rs_lay_call(e: RsCall, col: int, indent: int) -> str:
    # a lone argument that is itself a call or a sum "overflows": it keeps the
    # line and breaks inside itself (never onto one line: the whole would have
    # been), while what it leaves on the line is within the call width
    if len(e.args) == 1 and isinstance(e.args[0], RsCall | RsSum):
        lone = e.args[0]
        at = col + len(e.head) + 1
        inner = (
            _rs_lay_call(lone, at, indent)
            if isinstance(lone, RsCall)
            else _rs_lay_sum(lone, at, indent)
        )
        first = len(inner.split("\n", 1)[0])
        if first <= RUST.call_width and at + first < RUST.width:
            return f"{e.head}({inner}){e.tail}"
    pad = " " * (indent + RUST.indent)
    lines = [e.head + "("]
    for a in e.args:
        lines.append(pad + rs_lay(a, indent + RUST.indent, indent + RUST.indent, ",") + ",")
    # a method chained after a call broken over lines starts a line of its own
    dot = e.tail.find(".")
    if dot >= 0:
        lines.append(" " * indent + ")" + e.tail[:dot])
        lines.append(" " * indent + e.tail[dot:])
    else:
        lines.append(" " * indent + ")" + e.tail)
    return "\n".join(lines)


def _rs_lay_assign(e: RsAssign, col: int, indent: int, suffix: str) -> str:
    rhs_col = col + len(e.lhs) + len(e.op)
    same = _rs_one_line(e.rhs, rhs_col, suffix)
    if same is not None:
        return f"{e.lhs}{e.op}{same}"
    op = e.op.rstrip()
    pad = " " * (indent + RUST.indent)
    # an assignment moves a right side that then fits on a line under it; a
    # struct field keeps its value beside it, broken, while the first line fits
    nxt = _rs_one_line(e.rhs, indent + RUST.indent, suffix)
    if nxt is not None and op == " =":
        return f"{e.lhs}{op}\n{pad}{nxt}"
    broken = rs_lay(e.rhs, rhs_col, indent, suffix)
    if rhs_col + len(broken.split("\n", 1)[0]) <= RUST.width:
        return f"{e.lhs}{e.op}{broken}"
    return f"{e.lhs}{op}\n{pad}{nxt or rs_lay(e.rhs, indent + RUST.indent, indent + RUST.indent, suffix)}"


def _rs_lay_sum(e: RsSum, col: int, indent: int) -> str:
    cont = indent + RUST.indent
    first = rs_lay(e.terms[0], col, cont)
    lines = [first]
    for t in e.terms[1:]:
        # a first term no wider than the continuation's indent keeps the second
        # term beside it (rustfmt leaves no orphan)
        if len(lines) == 1 and "\n" not in lines[0] and col + len(lines[0]) <= cont:
            lines[0] += " + " + rs_lay(t, col + len(lines[0]) + 3, cont)
            continue
        lines.append(" " * cont + "+ " + rs_lay(t, cont + 2, cont))
    return "\n".join(lines)


# -- what the templates call -------------------------------------------------


def rs_stmt(indent: int, e: Expr, end: str = ";") -> str:
    """A statement or tail expression at `indent` (without the first line's indent)."""
    return rs_lay(e, indent, indent, end) + end


def rs_let(indent: int, head: str, e: Expr) -> str:
    """`head = e;` (head: `let x` or a place), the right side kept on the line
    or moved under it as rustfmt does."""
    return rs_lay(RsAssign(head, e), indent, indent, ";") + ";"


def rs_arm(indent: int, pat: str, body: Expr) -> str:
    """A match arm `pat => body,`: on one line if it fits, else the body in a
    block of its own, or (a call that fits neither way) broken after `pat =>`."""
    col = indent + len(pat) + 4
    one = _rs_one_line(body, col, ",")
    if one is not None:
        return f"{pat} => {one},"
    inner = indent + RUST.indent
    nxt = rs_lay(body, inner, inner)
    if "\n" not in nxt or not isinstance(body, RsCall):
        return f"{pat} => {{\n{' ' * inner}{nxt}\n{' ' * indent}}}"
    return f"{pat} => {rs_lay(body, col, indent, ',')},"


def rs_chain(indent: int, root: str, links: list[str], end: str = "") -> str:
    """A method chain `root.a().b()`: on one line while it is at most 60 wide,
    else a link per line under the root (a root longer than the indent)."""
    one = root + "".join(links)
    if len(one) <= RUST.chain_width and indent + len(one) + len(end) <= RUST.width:
        return one + end
    pad = "\n" + " " * (indent + RUST.indent)
    return root + "".join(pad + link for link in links) + end


def rs_cond(indent: int, head: str, terms: list[str]) -> str:
    """`head a && b {` (head: `if`, `while`): on one line if it fits, else a
    term per line and the brace on a line of its own."""
    one = f"{head} {' && '.join(terms)} {{"
    if indent + len(one) <= RUST.width:
        return one
    pad = "\n" + " " * (indent + RUST.indent) + "&& "
    return f"{head} {terms[0]}{pad}{pad.join(terms[1:])}\n{' ' * indent}{{"


def rs_sig(indent: int, head: str, params: list[str], ret: str = "", end: str = " {") -> str:
    """A function signature `head(params) -> ret {`: on one line if it fits,
    else a parameter per line."""
    arrow = f" -> {ret}" if ret else ""
    return bracket(RUST, head + "(", params, f"){arrow}{end}", indent)


def rs_field(name: str, value: Expr) -> RsAssign:
    """A struct literal's field `name: value`."""
    return RsAssign(name, value, ": ")


def rs_struct(indent: int, name: str, fields: list[Expr], end: str = "") -> str:
    """A struct literal or definition `name { a: x, b: y }`: on one line while
    the fields are short, else a field per line."""
    if not fields:
        return f"{name} {{}}{end}"
    inside = ", ".join(rs_flat(f) for f in fields)
    one = f"{name} {{ {inside} }}{end}"
    if len(inside) <= RUST.struct_lit_width and indent + len(one) <= RUST.width:
        return one
    inner = indent + RUST.indent
    body = "".join(f"{' ' * inner}{rs_lay(f, inner, inner, ',')},\n" for f in fields)
    return f"{name} {{\n{body}{' ' * indent}}}{end}"


def rs_array(indent: int, head: str, items: list[str], end: str = "];") -> str:
    """`head` (ending in `[`), the items, `end`: on one line if short, else
    filled line by line (short items) or an item per line."""
    short = RUST.short_item
    return bracket(RUST, head, items, end, indent, flat_width=RUST.array_width, fill_short=short)


def rs_use(indent: int, path: str, items: list[str]) -> str:
    """`use path::{items};` (items in rustfmt's order already): one item without
    braces; a list that does not fit filled line by line."""
    if len(items) == 1:
        return f"use {path}::{items[0]};"
    return bracket(RUST, f"use {path}::{{", items, "};", indent, fill_short=RUST.width)


#: the Jinja globals the Rust templates use
GLOBALS: dict[str, object] = {
    "call": rs_call,
    "rs_ids": rs_ids,
    "rs_flat": rs_flat,
    "assign": rs_assign,
    "field": rs_field,
    "plus": rs_plus,
    "rs_stmt": rs_stmt,
    "rs_let": rs_let,
    "rs_arm": rs_arm,
    "rs_sig": rs_sig,
    "rs_struct": rs_struct,
    "rs_array": rs_array,
    "rs_use": rs_use,
    "rs_chain": rs_chain,
    "rs_cond": rs_cond,
}
