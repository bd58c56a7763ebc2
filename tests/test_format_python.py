"""The Python outputs are written already formatted: the python backend's files
(the package ``imc``, its stub of the compiled module) pass ``ruff format --check``
and ``ruff check`` with the backend's settings as generated, for the project's spec,
the edge spec, LSTS 5.4.30 and 5.4.31, and for a spec of long names that takes every
wrapping the templates decide; and generating runs no process (no ruff, no formatter).

The orders and wrappings are the templates', ``imcgen.codegen.backends.python``'s (the
orders) and ``imcgen.codegen.linebreak.python``'s (the wrappings); ruff here is only the
judge.
"""

from __future__ import annotations

import ast
import subprocess
import sys
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import pytest
from conftest import EDGE_SPEC, IMC_5_4_30, IMC_5_4_31, PROJECT_SPEC, ROOT
from imcgen.codegen.backends import python as backend
from imcgen.codegen.generate import generate

RUFF = [sys.executable, "-m", "ruff"]
SPECS = {"project": PROJECT_SPEC, "edge": EDGE_SPEC, "lsts30": IMC_5_4_30, "lsts31": IMC_5_4_31}


def ruff(*args: str) -> subprocess.CompletedProcess[str]:
    return subprocess.run(
        [*RUFF, *args, *backend.RUFF_ARGS], capture_output=True, text=True, check=False
    )


def python_files(folder: Path) -> list[str]:
    return sorted(str(p) for p in folder.rglob("*") if p.suffix in (".py", ".pyi"))


def assert_ruff_clean(folder: Path) -> None:
    files = python_files(folder)
    assert any(f.endswith(".pyi") for f in files) and len(files) >= 5, files
    fmt = ruff("format", "--check", *files)
    assert fmt.returncode == 0, fmt.stdout + fmt.stderr
    check = ruff("check", *files)
    assert check.returncode == 0, check.stdout + check.stderr


@pytest.mark.parametrize("which", sorted(SPECS))
def test_generated_python_is_ruff_clean(which: str, tmp_path: Path) -> None:
    generate(SPECS[which], tmp_path, ["python", "pyo3"])
    assert not python_files(tmp_path / "pyo3"), "the stub is the python backend's alone"
    assert_ruff_clean(tmp_path / "python")


def test_runtime_is_copied_verbatim_and_ruff_clean(tmp_path: Path) -> None:
    source = ROOT / "runtime" / "python" / "runtime.py"
    for args in (("format", "--check"), ("check",)):
        proc = ruff(*args, str(source))
        assert proc.returncode == 0, proc.stdout + proc.stderr
    generate(PROJECT_SPEC, tmp_path, ["python"])
    copied = (tmp_path / "python" / "imc" / "_pure" / "runtime.py").read_text()
    assert copied.endswith("by imcgen: do not edit here, edit that file.\n" + source.read_text())


def _long_names_spec(base: str) -> str:
    """The project's spec (which has no groups) with messages whose names grow one
    character at a time, so that each long construct the templates wrap meets the
    line's end at every column: plaintext and rawdata fields, runs of fixed-size
    fields, inline messages and lists of one type (the message before) and of a group,
    long message names."""
    messages = []
    abbrevs = []
    for k, length in enumerate(range(6, 64)):
        word = "w" * (length - 6)
        abbrev = f"Msg{length:02d}{word}"
        fields = [
            f'<field name="Text {k}" abbrev="text{word}" type="plaintext"/>',
            f'<field name="Raw {k}" abbrev="raw_{word}" type="rawdata"/>',
            f'<field name="A {k}" abbrev="a{word}" type="fp32_t"/>',
            f'<field name="B {k}" abbrev="b{word}" type="fp64_t"/>',
            f'<field name="C {k}" abbrev="c{word}" type="uint8_t"/>',
        ]
        if abbrevs:
            one = f'type="message" message-type="{abbrevs[-1]}"'
            many = f'type="message-list" message-type="{abbrevs[-1]}"'
            fields += [
                f'<field name="One {k}" abbrev="one{word}" {one}/>',
                f'<field name="Many {k}" abbrev="many{word}" {many}/>',
                f'<field name="Any {k}" abbrev="g{word}" type="message" message-type="LongGroup"/>',
            ]
        abbrevs.append(abbrev)
        messages.append(
            f'  <message id="{2000 + k}" name="Message {"n" * (length + 20)}" abbrev="{abbrev}" '
            'source="vehicle" category="Autonomy">\n    <description>A message.</description>\n'
            + "".join(f"    {f}\n" for f in fields)
            + "  </message>\n"
        )
    groups = (
        '  <message-groups>\n    <message-group name="Long group" abbrev="LongGroup">\n'
        + "".join(f'      <message-type abbrev="{a}"/>\n' for a in abbrevs)
        + "    </message-group>\n  </message-groups>\n\n"
    )
    head = base[: base.index("  <message id=")].replace("  <flags>", groups + "  <flags>", 1)
    return head + "".join(messages) + "</messages>\n"


def test_long_names_are_wrapped_as_ruff_does(tmp_path: Path) -> None:
    spec_file = tmp_path / "long.xml"
    spec_file.write_text(_long_names_spec(PROJECT_SPEC.read_text()))
    generate(spec_file, tmp_path / "out", ["python"])
    folder = tmp_path / "out" / "python"
    messages = (folder / "imc" / "_pure" / "messages.py").read_text()
    # the sweep reaches each wrapping the templates decide
    for shape in (
        "        self._one",  # check_inline split
        "    NAME = (\n",  # a long string in parentheses
        ") = _S_",  # targets one a line
        "].unpack_from(p, pos)",  # the subscript split
        "out.append(\n",
        "= p[pos + 2 : end].decode(\n",
        "= (\n            []\n            if ",  # a default in three lines
        "    def one",  # a property
    ):
        assert shape in messages, shape
    assert_ruff_clean(folder)


# -- generating runs no process ------------------------------------------------------------

_SPAWNS: list[tuple[str, Any]] | None = None
_PROCESS_EVENTS = ("subprocess.Popen", "os.system", "os.posix_spawn", "os.exec", "os.fork")


def _audit(event: str, args: tuple[Any, ...]) -> None:
    if _SPAWNS is not None and (event in _PROCESS_EVENTS or event.startswith("os.spawn")):
        _SPAWNS.append((event, args))


sys.addaudithook(_audit)


@pytest.fixture
def spawns() -> Iterator[list[tuple[str, Any]]]:
    """Every process started (any way: subprocess, os.system, spawn, fork, exec) while
    the test runs, from Python's audit events."""
    global _SPAWNS
    _SPAWNS = []
    try:
        yield _SPAWNS
    finally:
        _SPAWNS = None


def test_the_audit_sees_a_process(spawns: list[tuple[str, Any]]) -> None:
    subprocess.run([sys.executable, "-c", "pass"], check=True)
    assert [e for e, _ in spawns] == ["subprocess.Popen"]


@pytest.mark.parametrize("which", ["project", "lsts31"])
def test_python_backend_runs_no_process(
    which: str, tmp_path: Path, spawns: list[tuple[str, Any]]
) -> None:
    generate(SPECS[which], tmp_path, ["python"])
    assert (tmp_path / "python" / "imc" / "_native.pyi").is_file()
    assert spawns == []


def test_pyo3_backend_runs_no_process(tmp_path: Path, spawns: list[tuple[str, Any]]) -> None:
    """The pyo3 backend writes Rust laid out by its templates: no rustfmt, no ruff."""
    generate(PROJECT_SPEC, tmp_path, ["pyo3"])
    assert spawns == []


# -- the python and pyo3 backends stand apart --------------------------------------------------


def test_backends_import_neither_the_other() -> None:
    for name, other in (("python", "pyo3"), ("pyo3", "python")):
        source = (ROOT / "generator" / "imcgen" / "codegen" / "backends" / f"{name}.py").read_text()
        tree = ast.parse(source)
        imported = {
            alias.name
            for node in ast.walk(tree)
            if isinstance(node, ast.ImportFrom)
            for alias in node.names
        } | {node.module or "" for node in ast.walk(tree) if isinstance(node, ast.ImportFrom)}
        assert other not in imported and f"imcgen.codegen.backends.{other}" not in imported, name


def test_each_context_is_built_once_per_run(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    """The Rust crate's context, which the PyO3 crate reads too, is built once per run
    (kept by the run's one layout), as is each other backend's."""
    from imcgen.codegen.backends import pyo3, rust

    built: list[str] = []

    def counted(name: str, build: Any) -> Any:
        def wrapper(lay: Any) -> Any:
            built.append(name)
            return build(lay)

        return wrapper

    monkeypatch.setattr(backend, "context", counted("python", backend.context))
    monkeypatch.setattr(pyo3, "context", counted("pyo3", pyo3.context))
    monkeypatch.setattr(rust, "_build_context", counted("rust", rust._build_context))
    generate(PROJECT_SPEC, tmp_path, ["rust", "python", "pyo3"], jobs=1)
    assert sorted(built) == ["pyo3", "python", "rust"]
    stubs = sorted(str(p.relative_to(tmp_path)) for p in tmp_path.rglob("*.pyi"))
    assert stubs == ["python/imc/_native.pyi"]


# -- the orders ------------------------------------------------------------------------------


def test_orders_are_ruffs() -> None:
    names = ["b10", "B2", "a", "_x", "ADCPBeam", "AcousticLink", "U16_PACK", "X", "i16", "i8"]
    assert backend.sort_slots(names) == [
        "ADCPBeam", "AcousticLink", "B2", "U16_PACK", "X", "_x", "a", "b10", "i8", "i16"
    ]  # fmt: skip
    # constants (two or more characters, all capitals), classes, the rest
    assert backend.sort_all(names) == [
        "B2", "U16_PACK", "ADCPBeam", "AcousticLink", "X", "_x", "a", "b10", "i8", "i16"
    ]  # fmt: skip
    # the same kinds, in each case ignored
    assert backend.sort_members(names) == [
        "B2", "U16_PACK", "AcousticLink", "ADCPBeam", "X", "_x", "a", "b10", "i8", "i16"
    ]  # fmt: skip
    # runs of digits: by value, but digit by digit when one starts with 0
    assert backend.sort_slots(["a10", "a9", "a010", "a09"]) == ["a010", "a09", "a9", "a10"]


def test_orders_agree_with_ruffs_fixes(tmp_path: Path) -> None:
    """ruff itself sorts a module's __all__, __slots__ and import members as ours do."""
    names = [
        f"{p}{n}" for p in ("a", "A", "AB", "Ab", "_a", "a_", "ab") for n in ("", "1", "9", "10", "01")
    ]  # fmt: skip
    text = (
        f"from m import ({', '.join(reversed(names))})\n\n"
        f"__all__ = [{', '.join(repr(n) for n in reversed(names))}]\n\n\n"
        f"class C:\n    __slots__ = ({', '.join(repr(n) for n in reversed(names))})\n"
    )
    src = tmp_path / "orders.py"
    src.write_text(text)
    done = ruff("check", "--fix-only", "--select", "I001,RUF022,RUF023", str(src))
    assert done.returncode == 0, done.stderr
    fixed = ruff("format", str(src))
    assert fixed.returncode == 0, fixed.stderr
    tree = ast.parse(src.read_text())
    imported, all_, cls = tree.body
    assert isinstance(imported, ast.ImportFrom) and isinstance(all_, ast.Assign)
    assert isinstance(cls, ast.ClassDef) and isinstance(cls.body[0], ast.Assign)
    assert [a.name for a in imported.names] == backend.sort_members(names)
    assert ast.literal_eval(all_.value) == backend.sort_all(names)
    assert list(ast.literal_eval(cls.body[0].value)) == backend.sort_slots(names)
