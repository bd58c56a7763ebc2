"""Python source as ``ruff check --fix`` and ``ruff format`` leave it, for the few
shapes the python templates write (the backend's settings: line length 100,
py311), so that generating runs no formatter.

Two kinds of helper, both called from the templates:

- orders: the names of an ``__all__`` (ruff's RUF022, "isort-style"), of a
  ``__slots__`` (RUF023, natural order) and of the members of a ``from``-import
  (isort's order, rule I001);
- layouts: one statement whose length decides how it is wrapped. Each helper
  knows the one construct it writes (a call, a bracketed literal, an assignment
  of a ``struct`` run, ...) and measures its line against ``LINE_LENGTH``, the
  way ruff format chooses between writing it flat, with the bracket's contents
  on a line of their own, and one item per line with a trailing comma.

A layout returns the statement's text with its first line unindented (the
template line supplies that indentation) and its other lines indented for
``indent``, the column the statement starts at.
"""

from __future__ import annotations

import re
from collections.abc import Iterable, Sequence

#: ruff's line length for the generated Python (the backend's ``--line-length``)
LINE_LENGTH = 100
_STEP = 4

# -- orders ---------------------------------------------------------------------------


def natural_compare(a: str, b: str) -> int:
    """-1, 0 or 1 as a sorts before, with or after b in natural order: runs of ASCII
    digits compare as numbers (``u8`` < ``u16``; a run starting with 0 compares digit
    by digit), everything else by code point."""
    i = j = 0
    while i < len(a) and j < len(b):
        if a[i] in _DIGITS and b[j] in _DIGITS:
            i0, j0 = i, j
            while i < len(a) and a[i] in _DIGITS:
                i += 1
            while j < len(b) and b[j] in _DIGITS:
                j += 1
            ra, rb = a[i0:i], b[j0:j]
            if ra[0] != "0" and rb[0] != "0" and len(ra) != len(rb):
                return -1 if len(ra) < len(rb) else 1
            if ra != rb:
                return -1 if ra < rb else 1
            continue
        if a[i] != b[j]:
            return -1 if a[i] < b[j] else 1
        i += 1
        j += 1
    return (len(a) - i > 0) - (len(b) - j > 0)


_DIGITS = frozenset("0123456789")
_RUN = re.compile(r"[0-9]+")


def _run_key(mo: re.Match[str]) -> str:
    run = mo.group(0)
    if run[0] == "0":
        return "0\x00" + run + "\x00"
    return "0\x01" + chr(len(run)) + run + "\x00"


def _natural(name: str) -> bytes:
    """A sort key for natural_compare's order (the same order, checked on random
    names, without a comparison function per pair): the name's UTF-8 bytes (whose
    order is the code points'), each run of digits written as "0" (where the digits'
    code points are; no other character is there), then a run starting with 0 as its
    digits, before any other, which go by length, then digits (by value), and an end
    below every digit."""
    return _RUN.sub(_run_key, name).encode("utf-8", "surrogatepass")


def _kind(name: str) -> int:
    """0 for a CONSTANT, 1 for a Class, 2 for anything else (ruff's and isort's
    reading of a name's case)."""
    if len(name) > 1 and name.isupper():
        return 0
    return 1 if name[:1].isupper() else 2


def _has_digits(names: list[str]) -> bool:
    return any(not _DIGITS.isdisjoint(n) for n in names)


# Without digits natural order is code-point order (natural_compare then compares
# character by character, a prefix first), so plain strings sort the same, faster.


def sort_all(names: Iterable[str]) -> list[str]:
    """The order ruff's fix (RUF022) gives an ``__all__``: constants, then classes,
    then the rest, each in natural order."""
    items = list(names)
    if not _has_digits(items):
        return sorted(items, key=lambda n: (_kind(n), n))
    return sorted(items, key=lambda n: (_kind(n), _natural(n)))


def sort_slots(names: Iterable[str]) -> list[str]:
    """The order ruff's fix (RUF023) gives a ``__slots__``: natural order."""
    items = list(names)
    if not _has_digits(items):
        return sorted(items)
    return sorted(items, key=_natural)


def sort_members(names: Iterable[str]) -> list[str]:
    """The order of the names of a ``from``-import (ruff's isort, I001): constants,
    then classes, then the rest, each in natural order ignoring case."""
    items = list(names)
    if not _has_digits(items):
        return sorted(items, key=lambda n: (_kind(n), n.lower(), n))
    return sorted(items, key=lambda n: (_kind(n), _natural(n.lower()), _natural(n)))


def wrap_words(text: str, width: int) -> list[str]:
    """``textwrap.wrap(text, width, break_on_hyphens=False)`` for a text whose words
    are single-space separated with none around (``" ".join(text.split())``), the
    same lines, faster: each line takes words while they fit. A word wider than the
    line, which textwrap breaks, goes to textwrap."""
    words = text.split(" ")
    if not text or any(len(w) > width or not w for w in words):
        import textwrap

        return textwrap.wrap(text, width, break_on_hyphens=False)
    lines: list[str] = []
    line = words[0]
    for w in words[1:]:
        if len(line) + 1 + len(w) <= width:
            line += " " + w
        else:
            lines.append(line)
            line = w
    lines.append(line)
    return lines


# -- layouts --------------------------------------------------------------------------


def _fits(indent: int, text: str) -> bool:
    return indent + len(text) <= LINE_LENGTH


def _join(indent: int, lines: Sequence[tuple[int, str]]) -> str:
    """Lines given as (extra indentation, text) after the first, which is unindented."""
    first, *rest = lines
    return "\n".join([first[1], *(" " * (indent + extra) + text for extra, text in rest)])


def _bracketed(
    head: str, items: Sequence[str], close: str, indent: int, *, kind: str
) -> list[tuple[int, str]]:
    """``head`` (ending in an opening bracket), the items, ``close`` (the closing
    bracket and what follows it on its line), as ruff writes them:

    - flat, if that fits;
    - else the items on a line of their own, if that fits: a call's arguments, a
      function's parameters (more than one), a literal of one item;
    - else one item a line, each with a comma (one item: without, for a call).

    ``kind`` is "call", "def", "literal" (a display: a tuple, list, set or dict),
    "tuple" (a tuple display: one item keeps its comma), "magic" (a display the
    template writes one item a line with a trailing comma, which ruff keeps)."""
    inner = ", ".join(items)
    if kind == "tuple" and len(items) == 1:
        inner += ","
    if kind != "magic" and _fits(indent, head + inner + close):
        return [(0, head + inner + close)]
    on_own_line = {"call": True, "def": len(items) > 1, "magic": False}.get(kind, len(items) == 1)
    if on_own_line and _fits(indent + _STEP, inner):
        return [(0, head), (_STEP, inner), (0, close)]
    if kind == "call" and len(items) == 1:
        return [(0, head), (_STEP, items[0]), (0, close)]
    return [(0, head), *((_STEP, item + ",") for item in items), (0, close)]


def call(head: str, args: Sequence[str], indent: int, tail: str = "") -> str:
    """``head(args)tail``: a call (with what comes before it on its line, such as
    ``x = f``), or any bracketed list of arguments (a ``class`` line's bases)."""
    return _join(indent, _bracketed(f"{head}(", args, f"){tail}", indent, kind="call"))


def signature(head: str, params: Sequence[str], indent: int, tail: str) -> str:
    """``def name(params) -> T:`` (head ``def name``, tail `` -> T:``)."""
    return _join(indent, _bracketed(f"{head}(", params, f"){tail}", indent, kind="def"))


def literal(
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
    return _join(indent, _bracketed(head, items, close + tail, indent, kind=kind))


def tuple_literal(items: Sequence[str]) -> str:
    """A flat tuple: ``()``, ``(a,)``, ``(a, b)``."""
    if len(items) == 1:
        return f"({items[0]},)"
    return "(" + ", ".join(items) + ")"


def assign(target: str, value: str, indent: int) -> str:
    """``target = value`` for a value that has no brackets to split (a name, a number,
    a string): in parentheses on a line of its own when only that makes it fit."""
    flat = f"{target} = {value}"
    if _fits(indent, flat) or not _fits(indent + _STEP, value):
        return flat
    return _join(indent, [(0, f"{target} = ("), (_STEP, value), (0, ")")])


def assign_default(target: str, value: str, test: str, other: str, indent: int) -> str:
    """``target = value if test else other``: flat, else the condition in parentheses
    on a line of its own, else in parentheses on three lines."""
    expr = f"{value} if {test} else {other}"
    if _fits(indent, f"{target} = {expr}"):
        return f"{target} = {expr}"
    if _fits(indent + _STEP, expr):
        return _join(indent, [(0, f"{target} = ("), (_STEP, expr), (0, ")")])
    lines = [(_STEP, value), (_STEP, f"if {test}"), (_STEP, f"else {other}")]
    return _join(indent, [(0, f"{target} = ("), *lines, (0, ")")])


def _chain(
    lhs: str, obj: str, index: str, method: str, args: str, indent: int
) -> list[tuple[int, str]] | None:
    """``lhs = obj[index].method(args)`` as ruff splits it when it is too long: the
    call's arguments if the line up to them fits, else the subscript if the line up
    to it fits; None if neither does."""
    if _fits(indent, f"{lhs} = {obj}[{index}].{method}("):
        return [(0, f"{lhs} = {obj}[{index}].{method}("), (_STEP, args), (0, ")")]
    if _fits(indent, f"{lhs} = {obj}["):
        return [(0, f"{lhs} = {obj}["), (_STEP, index), (0, f"].{method}({args})")]
    return None


def unpack(targets: Sequence[str], struct: str, indent: int) -> str:
    """``(targets) = struct[o].unpack_from(p, pos)``: a run of fixed-size fields read.
    ruff splits, in this order of preference, the call's arguments, the subscript,
    the whole right side in parentheses, then the targets one a line."""
    lhs = tuple_literal(targets)
    rhs = f"{struct}[o].unpack_from(p, pos)"
    if _fits(indent, f"{lhs} = {rhs}"):
        return f"{lhs} = {rhs}"
    split = _chain(lhs, struct, "o", "unpack_from", "p, pos", indent)
    if split:
        return _join(indent, split)
    if _fits(indent, f"{lhs} = (") and _fits(indent + _STEP, rhs):
        return _join(indent, [(0, f"{lhs} = ("), (_STEP, rhs), (0, ")")])
    return _join(indent, [(0, "("), *((_STEP, t + ",") for t in targets), (0, f") = {rhs}")])


def read_text(target: str, indent: int) -> str:
    """``target = p[pos + 2 : end].decode("utf-8", "surrogateescape")``: a plaintext
    field read."""
    args = '"utf-8", "surrogateescape"'
    flat = f"{target} = p[pos + 2 : end].decode({args})"
    if _fits(indent, flat):
        return flat
    split = _chain(target, "p", "pos + 2 : end", "decode", args, indent)
    return _join(indent, split) if split else flat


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
    if _fits(indent, head + hint + tail) or not hint.endswith("]") or "[" not in hint:
        return [(0, head + hint + tail)]
    outer, inner = hint[:-1].split("[", 1)
    return [(0, f"{head}{outer}["), (_STEP, inner), (0, "]" + tail)]


def annotation(name: str, hint: str, indent: int) -> str:
    """``name: hint``, a class body's annotation of an attribute."""
    return _join(indent, _subscripted(f"{name}: ", hint, "", indent))


def parameter(name: str, hint: str, default: str, indent: int) -> str:
    """``name: hint = default,``: one parameter of a signature written one a line.
    A hint ``T | None`` too long is split before ``| None``; ``T`` then, if it is
    still too long and has brackets, inside them."""
    flat = f"{name}: {hint} = {default},"
    first, *rest = _top_level_union(hint)
    if _fits(indent, flat) or not rest:
        return flat
    lines = _subscripted(f"{name}: ", first, "", indent)
    lines += [(0, f"| {part}") for part in rest]
    last = lines.pop()
    return _join(indent, [*lines, (last[0], f"{last[1]} = {default},")])


def annotated_literal(
    target: str, hint: str, head: str, items: Sequence[str], indent: int, *, magic: bool = False
) -> str:
    """``target: hint = {items}`` (``head`` is the literal's opening bracket): as
    ``literal``, with a hint ``X[inner]`` split inside its brackets first when the
    line up to the literal's bracket is too long."""
    start = f"{target}: {hint} = {head}"
    if _fits(indent, start) or not hint.endswith("]"):
        return literal(start, items, indent, magic=magic)
    outer, inner = hint[:-1].split("[", 1)
    rest = literal(f"] = {head}", items, indent, magic=magic)
    return _join(indent, [(0, f"{target}: {outer}["), (_STEP, inner), (0, rest)])


def append_packed(struct: str, args: Sequence[str], indent: int) -> str:
    """``out.append(struct[o].pack(args))``: a run of fixed-size fields written."""
    inner = f"{struct}[o].pack({', '.join(args)})"
    if _fits(indent, f"out.append({inner})"):
        return f"out.append({inner})"
    if _fits(indent + _STEP, inner):
        return _join(indent, [(0, "out.append("), (_STEP, inner), (0, ")")])
    packed = _bracketed(f"{struct}[o].pack(", args, ")", indent + _STEP, kind="call")
    return _join(
        indent, [(0, "out.append("), *((_STEP + extra, text) for extra, text in packed), (0, ")")]
    )


def import_as(module: str, name: str, indent: int = 0) -> str:
    """``from module import name as name`` (a stub's explicit re-export)."""
    flat = f"from {module} import {name} as {name}"
    if _fits(indent, flat):
        return flat
    # isort writes a split import one name a line, with a trailing comma
    return _join(indent, [(0, f"from {module} import ("), (_STEP, f"{name} as {name},"), (0, ")")])


#: the helpers the python templates call
TEMPLATE_GLOBALS = {
    "py_call": call,
    "py_signature": signature,
    "py_literal": literal,
    "py_assign": assign,
    "py_assign_default": assign_default,
    "py_unpack": unpack,
    "py_read_text": read_text,
    "py_annotation": annotation,
    "py_parameter": parameter,
    "py_annotated_literal": annotated_literal,
    "py_append_packed": append_packed,
    "py_import_as": import_as,
}
TEMPLATE_FILTERS = {
    "sort_all": sort_all,
    "sort_slots": sort_slots,
    "sort_members": sort_members,
}
