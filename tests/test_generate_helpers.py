"""The generator's faster helpers give what the plain ones give: docstring wrapping
(textwrap's lines) and natural order (natural_compare's order), on random input."""

from __future__ import annotations

import functools
import random
import textwrap

import pytest
from imcgen.codegen.backends.python import _natural, sort_all, sort_members, sort_slots
from imcgen.codegen.linebreak import wrap_words

DIGITS = frozenset("0123456789")


# the order's definition, compared pair by pair, against which the generator's sort
# key (which sorts without a comparison function per pair) is checked
def natural_compare(a: str, b: str) -> int:
    """-1, 0 or 1 as a sorts before, with or after b in natural order: runs of ASCII
    digits compare as numbers (``u8`` < ``u16``; a run starting with 0 compares digit
    by digit), everything else by code point."""
    i = j = 0
    while i < len(a) and j < len(b):
        if a[i] in DIGITS and b[j] in DIGITS:
            i0, j0 = i, j
            while i < len(a) and a[i] in DIGITS:
                i += 1
            while j < len(b) and b[j] in DIGITS:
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


@pytest.mark.parametrize("seed", range(2))
def test_wrap_words_is_textwrap(seed: int) -> None:
    rng = random.Random(seed)
    alphabet = "abc xyz  ef-gh.\t\nij" + "k" * 3
    for _ in range(1500):
        raw = "".join(rng.choice(alphabet) for _ in range(rng.randint(0, 300)))
        text = " ".join(raw.split())
        width = rng.randint(4, 100)
        assert wrap_words(text, width) == textwrap.wrap(text, width, break_on_hyphens=False)


def _kind(n: str) -> int:
    return 0 if len(n) > 1 and n.isupper() else 1 if n[:1].isupper() else 2


@pytest.mark.parametrize("seed", range(2))
def test_natural_key_is_natural_compare(seed: int) -> None:
    rng = random.Random(seed)
    natural = functools.cmp_to_key(natural_compare)
    alphabet = "aAzZ_0123456789.\x00/é€"
    for _ in range(1500):
        names = [
            "".join(rng.choice(alphabet) for _ in range(rng.randint(0, 8)))
            for _ in range(rng.randint(0, 8))
        ]
        assert sorted(names, key=_natural) == sorted(names, key=natural)
        for a in names[:3]:
            for b in names[:3]:
                by_key = (_natural(a) > _natural(b)) - (_natural(a) < _natural(b))
                assert by_key == natural_compare(a, b), (a, b)
        assert sort_slots(names) == sorted(names, key=natural)
        assert sort_all(names) == sorted(names, key=lambda n: (_kind(n), natural(n)))
        assert sort_members(names) == sorted(
            names, key=lambda n: (_kind(n), natural(n.lower()), natural(n))
        )


def test_natural_order_examples() -> None:
    assert sort_slots(["u16", "u8", "u08", "a", "A", "u"]) == ["A", "a", "u", "u08", "u8", "u16"]


def test_fast_context_renders_as_jinja2() -> None:
    """render.FastContext's shorter ways through a call (plain functions, macros given
    their first arguments by position) give what Jinja2's own context gives, and the
    calls it leaves to Jinja2 (keywords, callers, *varargs, **kwargs, context-taking
    functions) still work."""
    import jinja2
    from imcgen.codegen import render

    source = """\
{%- macro m(a, b='B', c=none) %}[{{ a }}{{ b }}{{ c if c is not none else '-' }}]{% endmacro %}
{%- macro v(a) %}<{{ a }}{{ varargs | join(',') }}{{ kwargs | dictsort | join }}>{% endmacro %}
{%- macro w(x) %}({{ caller(x) }}){% endmacro %}
{%- for i in range(2) %}{{ m(i) }}{{ m(i, 'x') }}{{ m(i, 'x', 'y') }}{{ m(i, c='k') }}
{{- v(i, 1, 2, k=3) }}{% call(y) w(i) %}{{ y * 10 }}{{ loop.index }}{% endcall %}
{{- f(i) }}{{ g() }}{% endfor %}"""

    @jinja2.pass_context
    def g(ctx: jinja2.runtime.Context) -> str:
        return str(ctx.get("i", "?"))

    def f(i: int) -> str:
        return f"f{i}"

    def render_with(fast: bool, text: str = source, escape: bool = False) -> str:
        env = render.make_environment(jinja2.DictLoader({"t": text}), autoescape=escape)
        if not fast:  # the same settings, with Jinja2's own context
            env.context_class = jinja2.runtime.Context
        return env.get_template("t").render(f=f, g=g, html="<i>&</i>")

    fast, plain = render_with(True), render_with(False)
    assert fast == plain
    # escaping (the HTML docs): a macro's text is marked safe once, not escaped again
    page = """{%- macro b(x, y='<hr>') %}<b>{{ x }}</b>{{ y | safe }}{% endmacro %}
{%- macro outer(x) %}<p>{{ b(x) }}</p>{% endmacro %}
{{- outer(html) }}{{ b(html) }}{{ b(html, '<br>') }}"""
    assert render_with(True, page, True) == render_with(False, page, True)
    assert render_with(True, page, True).startswith("<p><b>&lt;i&gt;&amp;&lt;/i&gt;</b><hr></p>")
    assert fast.startswith("[0B-][0x-][0xy][0Bk]<01,2('k', 3)>(01)f0?[1B-]") and "(102)f1" in fast
