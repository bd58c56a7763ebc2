"""Python, as ``ruff format`` leaves it (the python backend's settings: line length
100, py311; `STYLES["python"]`), for the few shapes the python templates write.

Each helper knows the one construct it writes (a call, a bracketed literal, an
assignment of a ``struct`` run, ...) and measures its line against the width, the
way ruff format chooses between writing it flat, with the bracket's contents on a
line of their own, and one item per line with a trailing comma.
"""

from __future__ import annotations

from collections.abc import Sequence

from imcgen.codegen.linebreak import STYLES, bracket

PYTHON = STYLES["python"]


def _py_fits(indent: int, text: str) -> bool:
    return indent + len(text) <= PYTHON.width


def _py_join(indent: int, lines: Sequence[tuple[int, str]]) -> str:
    """Lines given as (extra indentation, text) after the first, which is unindented."""
    first, *rest = lines
    return "\n".join([first[1], *(" " * (indent + extra) + text for extra, text in rest)])


def _py_bracketed(head: str, items: Sequence[str], close: str, indent: int, *, kind: str) -> str:
    """``head`` (ending in an opening bracket), the items, ``close`` (the closing
    bracket and what follows it on its line), as ruff writes them:

    - flat, if that fits;
    - else the items on a line of their own, if that fits: a call's arguments, a
      function's parameters (more than one), a literal of one item;
    - else one item a line, each with a comma (one item: without, for a call).

    ``kind`` is "call", "def", "literal" (a display: a tuple, list, set or dict),
    "tuple" (a tuple display: one item keeps its comma), "magic" (a display the
    template writes one item a line with a trailing comma, which ruff keeps)."""
    one = len(items) == 1
    comma = not (kind == "call" and one)
    if kind == "tuple" and one:
        items, comma = [items[0] + ","], False
    own = {"call": True, "def": not one, "magic": False}.get(kind, one)
    return bracket(
        PYTHON, head, items, close, indent, flat=kind != "magic", own_line=own, comma=comma
    )


def py_call(head: str, args: Sequence[str], indent: int, tail: str = "") -> str:
    """``head(args)tail``: a call (with what comes before it on its line, such as
    ``x = f``), or any bracketed list of arguments (a ``class`` line's bases)."""
    return _py_bracketed(f"{head}(", args, f"){tail}", indent, kind="call")


def py_signature(head: str, params: Sequence[str], indent: int, tail: str) -> str:
    """``def name(params) -> T:`` (head ``def name``, tail `` -> T:``)."""
    return _py_bracketed(f"{head}(", params, f"){tail}", indent, kind="def")


def py_literal(
    head: str, items: Sequence[str], indent: int, tail: str = "", *, magic: bool = False
) -> str:
    """A list, tuple, set or dict display: ``head`` ends in its opening bracket
    (``x = (``, ``groups={``), ``tail`` follows its closing one. A tuple of one item
    keeps its comma; ``magic``: the template writes it one item a line (so ruff keeps
    it so, but for a tuple of one item, whose comma is no trailing comma)."""
    close = {"(": ")", "[": "]", "{": "}"}[head[-1]]
    if not items:
        return f"{head}{close}{tail}"
    tuple_ = head[-1] == "("
    kind = "tuple" if tuple_ else "literal"
    if magic and (len(items) > 1 or not tuple_):
        kind = "magic"
    return _py_bracketed(head, items, close + tail, indent, kind=kind)


def py_tuple_literal(items: Sequence[str]) -> str:
    """A flat tuple: ``()``, ``(a,)``, ``(a, b)``."""
    if len(items) == 1:
        return f"({items[0]},)"
    return "(" + ", ".join(items) + ")"


def py_assign(target: str, value: str, indent: int) -> str:
    """``target = value`` for a value that has no brackets to split (a name, a number,
    a string): in parentheses on a line of its own when only that makes it fit."""
    flat = f"{target} = {value}"
    if _py_fits(indent, flat) or not _py_fits(indent + PYTHON.indent, value):
        return flat
    return _py_join(indent, [(0, f"{target} = ("), (PYTHON.indent, value), (0, ")")])


def py_assign_default(target: str, value: str, test: str, other: str, indent: int) -> str:
    """``target = value if test else other``: flat, else the condition in parentheses
    on a line of its own, else in parentheses on three lines."""
    expr = f"{value} if {test} else {other}"
    if _py_fits(indent, f"{target} = {expr}"):
        return f"{target} = {expr}"
    if _py_fits(indent + PYTHON.indent, expr):
        return _py_join(indent, [(0, f"{target} = ("), (PYTHON.indent, expr), (0, ")")])
    lines = [
        (PYTHON.indent, value),
        (PYTHON.indent, f"if {test}"),
        (PYTHON.indent, f"else {other}"),
    ]
    return _py_join(indent, [(0, f"{target} = ("), *lines, (0, ")")])


def _py_chain(
    lhs: str, obj: str, index: str, method: str, args: str, indent: int
) -> list[tuple[int, str]] | None:
    """``lhs = obj[index].method(args)`` as ruff splits it when it is too long: the
    call's arguments if the line up to them fits, else the subscript if the line up
    to it fits; None if neither does."""
    if _py_fits(indent, f"{lhs} = {obj}[{index}].{method}("):
        return [(0, f"{lhs} = {obj}[{index}].{method}("), (PYTHON.indent, args), (0, ")")]
    if _py_fits(indent, f"{lhs} = {obj}["):
        return [(0, f"{lhs} = {obj}["), (PYTHON.indent, index), (0, f"].{method}({args})")]
    return None


def py_unpack(targets: Sequence[str], struct: str, indent: int) -> str:
    """``(targets) = struct[o].unpack_from(p, pos)``: a run of fixed-size fields read.
    ruff splits, in this order of preference, the call's arguments, the subscript,
    the whole right side in parentheses, then the targets one a line."""
    lhs = py_tuple_literal(targets)
    rhs = f"{struct}[o].unpack_from(p, pos)"
    if _py_fits(indent, f"{lhs} = {rhs}"):
        return f"{lhs} = {rhs}"
    split = _py_chain(lhs, struct, "o", "unpack_from", "p, pos", indent)
    if split:
        return _py_join(indent, split)
    if _py_fits(indent, f"{lhs} = (") and _py_fits(indent + PYTHON.indent, rhs):
        return _py_join(indent, [(0, f"{lhs} = ("), (PYTHON.indent, rhs), (0, ")")])
    return _py_join(
        indent, [(0, "("), *((PYTHON.indent, t + ",") for t in targets), (0, f") = {rhs}")]
    )


def py_read_text(target: str, indent: int) -> str:
    """``target = p[pos + 2 : end].decode("utf-8", "surrogateescape")``: a plaintext
    field read."""
    args = '"utf-8", "surrogateescape"'
    flat = f"{target} = p[pos + 2 : end].decode({args})"
    if _py_fits(indent, flat):
        return flat
    split = _py_chain(target, "p", "pos + 2 : end", "decode", args, indent)
    return _py_join(indent, split) if split else flat


def _top_level_union(hint: str) -> list[str]:
    """The members of a hint's outermost ``|`` (``list[A | None] | None`` -> the list
    and None)."""
    parts, depth, start = [], 0, 0
    for i, c in enumerate(hint):
        depth += (c == "[") - (c == "]")
        if depth == 0 and hint.startswith(" | ", i):
            parts.append(hint[start:i])
            start = i + 3
    return [*parts, hint[start:]]


def _subscripted(head: str, hint: str, tail: str, indent: int) -> list[tuple[int, str]]:
    """``head + hint + tail`` with a hint ``X[inner]`` split inside its brackets if
    the whole is too long."""
    if _py_fits(indent, head + hint + tail) or not hint.endswith("]") or "[" not in hint:
        return [(0, head + hint + tail)]
    outer, inner = hint[:-1].split("[", 1)
    return [(0, f"{head}{outer}["), (PYTHON.indent, inner), (0, "]" + tail)]


def py_annotation(name: str, hint: str, indent: int) -> str:
    """``name: hint``, a class body's annotation of an attribute."""
    return _py_join(indent, _subscripted(f"{name}: ", hint, "", indent))


def py_parameter(name: str, hint: str, default: str, indent: int) -> str:
    """``name: hint = default,``: one parameter of a signature written one a line.
    A hint ``T | None`` too long is split before ``| None``; ``T`` then, if it is
    still too long and has brackets, inside them."""
    flat = f"{name}: {hint} = {default},"
    first, *rest = _top_level_union(hint)
    if _py_fits(indent, flat) or not rest:
        return flat
    lines = _subscripted(f"{name}: ", first, "", indent)
    lines += [(0, f"| {part}") for part in rest]
    last = lines.pop()
    return _py_join(indent, [*lines, (last[0], f"{last[1]} = {default},")])


def py_annotated_literal(
    target: str, hint: str, head: str, items: Sequence[str], indent: int, *, magic: bool = False
) -> str:
    """``target: hint = {items}`` (``head`` is the literal's opening bracket): as
    ``literal``, with a hint ``X[inner]`` split inside its brackets first when the
    line up to the literal's bracket is too long."""
    start = f"{target}: {hint} = {head}"
    if _py_fits(indent, start) or not hint.endswith("]"):
        return py_literal(start, items, indent, magic=magic)
    outer, inner = hint[:-1].split("[", 1)
    rest = py_literal(f"] = {head}", items, indent, magic=magic)
    return _py_join(indent, [(0, f"{target}: {outer}["), (PYTHON.indent, inner), (0, rest)])


def py_append_packed(struct: str, args: Sequence[str], indent: int) -> str:
    """``out.append(struct[o].pack(args))``: a run of fixed-size fields written."""
    inner = f"{struct}[o].pack({', '.join(args)})"
    if _py_fits(indent, f"out.append({inner})"):
        return f"out.append({inner})"
    if _py_fits(indent + PYTHON.indent, inner):
        return _py_join(indent, [(0, "out.append("), (PYTHON.indent, inner), (0, ")")])
    packed = _py_bracketed(f"{struct}[o].pack(", args, ")", indent + PYTHON.indent, kind="call")
    return f"out.append(\n{' ' * (indent + PYTHON.indent)}{packed}\n{' ' * indent})"


def py_import_as(module: str, name: str, indent: int = 0) -> str:
    """``from module import name as name`` (a stub's explicit re-export)."""
    flat = f"from {module} import {name} as {name}"
    if _py_fits(indent, flat):
        return flat
    # isort writes a split import one name a line, with a trailing comma
    return _py_join(
        indent, [(0, f"from {module} import ("), (PYTHON.indent, f"{name} as {name},"), (0, ")")]
    )


#: the helpers the python templates call
GLOBALS: dict[str, object] = {
    "py_call": py_call,
    "py_signature": py_signature,
    "py_literal": py_literal,
    "py_assign": py_assign,
    "py_assign_default": py_assign_default,
    "py_unpack": py_unpack,
    "py_read_text": py_read_text,
    "py_annotation": py_annotation,
    "py_parameter": py_parameter,
    "py_annotated_literal": py_annotated_literal,
    "py_append_packed": py_append_packed,
    "py_import_as": py_import_as,
}
