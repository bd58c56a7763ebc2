"""imcgen.codegen.linebreak's one mechanism: the settings table against the formatters'
configurations, the greedy fill, and the forms of a bracketed list. (The output of
every spec against the formatters themselves: test_format_cpp, _rust, _python.)"""

from __future__ import annotations

import re
import textwrap

from conftest import ROOT
from imcgen.codegen import linebreak
from imcgen.codegen.backends import python
from imcgen.codegen.linebreak import STYLES, Style, bracket, fill


def test_settings_are_the_formatters() -> None:
    """The widths are those the generated code's formatters are run with: the C++
    runtime's .clang-format ColumnLimit, the python backend's ruff line length,
    rustfmt's default max_width (the crate ships no rustfmt.toml)."""
    clang = (ROOT / "runtime" / "cpp" / ".clang-format").read_text()
    limit = re.search(r"^ColumnLimit:\s*(\d+)", clang, re.MULTILINE)
    assert limit is not None and STYLES["cpp"].width == int(limit.group(1))
    ruff = python.RUFF_ARGS
    assert STYLES["python"].width == int(ruff[ruff.index("--line-length") + 1])
    assert not (ROOT / "runtime" / "rust" / "rustfmt.toml").exists()
    assert STYLES["rust"].width == 100 and STYLES["rust"].call_width == 60


def test_fill() -> None:
    words = ["aa", "bb", "cc", "dd", "ee"]
    assert fill(words, 5) == ["aa bb", "cc dd", "ee"]
    assert fill(words, 8, first="> ", indent="  ") == ["> aa bb", "  cc dd", "  ee"]
    assert fill(words, 8, first_width=2) == ["aa", "bb cc dd", "ee"]
    # a word `keep` accepts never starts a line, even past the width
    assert fill(["aa", "-", "bb"], 3, keep=lambda w: w == "-") == ["aa -", "bb"]
    assert fill(["toolongword", "x"], 4) == ["toolongword", "x"]
    assert fill([], 10) == []
    text = "the quick brown fox jumps over the lazy dog " * 3
    assert linebreak.wrap_words(text.strip(), 17) == textwrap.wrap(text, 17)


def test_bracket_forms() -> None:
    s = Style(width=20)
    # flat when it fits
    assert bracket(s, "f(", ["a", "b"], ")", 0) == "f(a, b)"
    # one a line, each with its comma, the close at the indent
    items = ["alpha", "beta", "gamma"]
    assert bracket(s, "f(", items, ");", 2) == "f(\n      alpha,\n      beta,\n      gamma,\n  );"
    # the items together on a line of their own, where the formatter does so
    assert bracket(Style(width=22), "call_me(", items, ")", 0, own_line=True) == (
        "call_me(\n    alpha, beta, gamma\n)"
    )
    # rustfmt's small heuristics: too wide on one line although it fits
    assert bracket(s, "[", ["1", "2"], "]", 0, flat_width=3) == "[\n    1,\n    2,\n]"
    # filled line by line (items short enough), one short of the width
    filled = bracket(s, "[", [str(i) for i in range(10, 18)], "]", 0, fill_short=2)
    assert filled == "[\n    10, 11, 12, 13,\n    14, 15, 16, 17,\n]"
    assert all(len(line) < s.width for line in filled.split("\n"))
    # a display written one a line is never flat; an item alone may go without comma
    assert bracket(s, "(", ["x"], ")", 0, flat=False, comma=False) == "(\n    x\n)"
