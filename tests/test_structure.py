"""The generator's structure: no import cycle among imcgen's modules, counting every
import (at module level or inside a function, where a cycle is easiest to hide) and
the modules loaded by name (``importlib.import_module``: the command table's module
names, a package loading its own submodules by name). And none in the hand-written
Python runtime (``imc.lsf``, ``imc.net``), counting the imports for the type checker
alone too."""

from __future__ import annotations

import ast
from pathlib import Path

from conftest import ROOT

PACKAGE = ROOT / "generator" / "imcgen"
#: the hand-written Python runtime, read as the package ``imc`` it is copied into
RUNTIME = ROOT / "runtime" / "python"


def module_name(path: Path, top: Path = PACKAGE, package: str = "imcgen") -> str:
    """The module a file of the folder ``top`` is, the folder being the package
    ``package``."""
    rel = path.relative_to(top).with_suffix("")
    parts = [package, *rel.parts]
    if parts[-1] == "__init__":
        parts.pop()
    return ".".join(parts)


def imports(
    path: Path, modules: set[str], top: Path = PACKAGE, package: str = "imcgen"
) -> set[str]:
    """The package's modules that the file imports, anywhere in it (for imcgen, also
    those it names for importlib: the runtime names none, and its texts such as
    ``"imc.net"`` are logger names)."""
    name = module_name(path, top, package)
    by_name = package == "imcgen"
    package = name if path.name == "__init__.py" else name.rpartition(".")[0]
    found: set[str] = set()
    for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"), str(path))):
        if isinstance(node, ast.Import):
            found.update(a.name for a in node.names)
        elif isinstance(node, ast.ImportFrom):
            base = node.module or ""
            if node.level:
                up = package.split(".")[: len(package.split(".")) - (node.level - 1)]
                base = ".".join(up + ([base] if base else []))
            # `from . import x` imports the module x (its package is only passed
            # through); `from .model import Spec` imports the module model
            for a in node.names:
                sub = f"{base}.{a.name}"
                found.add(sub if sub in modules else base)
        elif not by_name:
            continue
        elif isinstance(node, ast.Constant) and isinstance(node.value, str):
            found.add(node.value)  # a module named for importlib (cli.COMMANDS)
        elif (
            isinstance(node, ast.Call)
            and getattr(node.func, "attr", None) == "import_module"
            and node.args
            and isinstance(node.args[0], ast.JoinedStr)
            and "__name__" in ast.dump(node.args[0])
        ):  # f"{__name__}.{name}": any module of this package
            found.update(m for m in modules if m.startswith(name + "."))
    return {m for m in found if m in modules and m != name}


def graph(top: Path = PACKAGE, package: str = "imcgen") -> dict[str, set[str]]:
    files = sorted(top.rglob("*.py"))
    modules = {module_name(p, top, package) for p in files}
    return {module_name(p, top, package): imports(p, modules, top, package) for p in files}


def cycles(g: dict[str, set[str]]) -> list[list[str]]:
    """One cycle through each strongly connected group of more than one module (or a
    module that imports itself), found by Tarjan's algorithm."""
    index: dict[str, int] = {}
    low: dict[str, int] = {}
    stack: list[str] = []
    on: set[str] = set()
    out: list[list[str]] = []

    def visit(v: str) -> None:
        index[v] = low[v] = len(index)
        stack.append(v)
        on.add(v)
        for w in sorted(g[v]):
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in on:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            group = []
            while True:
                w = stack.pop()
                on.discard(w)
                group.append(w)
                if w == v:
                    break
            if len(group) > 1:
                out.append(sorted(group))

    for v in sorted(g):
        if v not in index:
            visit(v)
    return out


def test_the_graph_is_read() -> None:
    """Imports of each kind are seen: relative, from a package, and by name."""
    g = graph()
    assert "imcgen.spec.model" in g["imcgen.codegen.layout"]
    assert {"imcgen.commands.generate", "imcgen.commands.log", "imcgen.commands.net"} <= g[
        "imcgen.cli"
    ]
    assert {"imcgen.codegen.backends.cpp", "imcgen.codegen.backends.docs"} <= g[
        "imcgen.codegen.backends"
    ]
    assert "imcgen.codegen.backends" in g["imcgen.codegen.generate"]


#: the layers, lowest first: a module imports only from its own layer or one below
LAYERS = {
    "base": ("imcgen", "imcgen.resources", "imcgen.report", "imcgen.forked"),
    "spec": ("imcgen.spec",),
    "codegen": ("imcgen.codegen", "imcgen.diff"),
    "tools": ("imcgen.tools", "imcgen.log"),
    "commands": ("imcgen.commands",),
    "cli": ("imcgen.cli", "imcgen.__main__"),
}


def layer(module: str) -> int:
    best, rank = -1, -1
    for i, prefixes in enumerate(LAYERS.values()):
        for p in prefixes:
            if (module == p or module.startswith(p + ".")) and len(p) > best:
                best, rank = len(p), i
    assert rank >= 0, f"{module} is in no layer"
    return rank


def test_the_layers_run_downwards() -> None:
    """The spec imports nothing above it, code generation nothing of the tools or
    commands, the tools no command: no import runs back up (the folders show it)."""
    g = graph()
    up = [
        f"{a} -> {b}"
        for a, bs in sorted(g.items())
        for b in sorted(bs)
        if b.startswith("imcgen") and layer(b) > layer(a)
    ]
    assert up == [], "imports that run back up:\n" + "\n".join(up)


def test_a_cycle_is_found() -> None:
    """The check itself: a made-up graph with a loop of three."""
    g = {"a": {"b"}, "b": {"c"}, "c": {"a"}, "d": {"a"}}
    assert cycles(g) == [["a", "b", "c"]]
    assert cycles({"a": {"b"}, "b": set()}) == []


def test_no_import_cycle_in_the_generator() -> None:
    found = cycles(graph())
    assert found == [], f"import cycles among imcgen's modules: {found}"


def test_no_import_cycle_in_the_python_runtime() -> None:
    """imc.lsf and imc.net run one way: the lower modules know nothing of ``Node`` or
    ``LogReader`` (what they need of them is a Protocol or a parameter), not even for
    the type checker alone."""
    g = graph(RUNTIME, "imc")
    # the graph is read: relative imports, and the package's face
    assert {"imc.lsf.base", "imc.lsf.tables"} <= g["imc.lsf.reader"]
    assert "imc.net.node" in g["imc.net"]
    found = cycles(g)
    assert found == [], f"import cycles in runtime/python: {found}"


def test_an_import_for_the_type_checker_is_counted(tmp_path: Path) -> None:
    """The check itself: a loop closed by an import under ``if TYPE_CHECKING:`` (as
    tcp.py took ``Node`` from node.py, which imports tcp.py) is a cycle."""
    (tmp_path / "net").mkdir()
    (tmp_path / "net" / "__init__.py").write_text("from .node import Node\n")
    (tmp_path / "net" / "node.py").write_text("from .tcp import Link\n")
    (tmp_path / "net" / "tcp.py").write_text(
        "from typing import TYPE_CHECKING\n\nif TYPE_CHECKING:\n    from .node import Node\n"
    )
    (tmp_path / "net" / "udp.py").write_text(
        'import logging\n\nlog = logging.getLogger("imc.net")\n'
    )
    g = graph(tmp_path, "imc")
    assert g["imc.net.udp"] == set()
    assert cycles(g) == [["imc.net.node", "imc.net.tcp"]]
