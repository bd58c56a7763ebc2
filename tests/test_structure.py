"""The generator's structure: no import cycle among imcgen's modules, counting every
import (at module level or inside a function, where a cycle is easiest to hide) and
the modules loaded by name (``importlib.import_module``: the command table's module
names, a package loading its own submodules by name)."""

from __future__ import annotations

import ast
from pathlib import Path

from conftest import ROOT

PACKAGE = ROOT / "generator" / "imcgen"


def module_name(path: Path) -> str:
    rel = path.relative_to(PACKAGE.parent).with_suffix("")
    parts = list(rel.parts)
    if parts[-1] == "__init__":
        parts.pop()
    return ".".join(parts)


def imports(path: Path, modules: set[str]) -> set[str]:
    """The imcgen modules that the file imports, anywhere in it."""
    name = module_name(path)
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


def graph() -> dict[str, set[str]]:
    files = sorted(PACKAGE.rglob("*.py"))
    modules = {module_name(p) for p in files}
    return {module_name(p): imports(p, modules) for p in files}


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
