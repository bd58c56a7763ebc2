"""The packages generated for a spec (imcgen.tools.packages): the stamp that names a
cached package covers everything that decides its contents, so a package generated
by older code is never served."""

from __future__ import annotations

import shutil
import subprocess
import sys
from pathlib import Path

from conftest import ROOT


def stamp(tree: Path) -> str:
    r = subprocess.run(
        [
            sys.executable,
            "-c",
            "from imcgen.tools.packages import generator_stamp; print(generator_stamp())",
        ],
        env={"PYTHONPATH": str(tree / "generator"), "PATH": "/usr/bin:/bin"},
        capture_output=True,
        text=True,
        check=True,
    )
    return r.stdout.strip()


def test_every_kind_of_source_changes_the_stamp(tmp_path: Path) -> None:
    tree = tmp_path / "imcgen"
    ignore = shutil.ignore_patterns("__pycache__", "*.pyc", "target")
    for part in ("generator", "templates", "runtime"):
        shutil.copytree(ROOT / part, tree / part, ignore=ignore)
    first = stamp(tree)
    assert len(first) == 12
    assert stamp(tree) == first  # the same tree, the same stamp
    seen = {first}
    # one file of each kind that decides what a generated package holds
    for rel in (
        "generator/imcgen/spec/model.py",
        "generator/imcgen/spec/loader.py",
        "generator/imcgen/codegen/layout.py",
        "generator/imcgen/codegen/render.py",
        "generator/imcgen/codegen/backends/python.py",
        "generator/imcgen/codegen/naming.py",
        "generator/imcgen/codegen/linebreak/python.py",
        "templates/python/messages.py.j2",
        "runtime/python/runtime.py",
    ):
        path = tree / rel
        assert path.is_file(), rel
        path.write_text(path.read_text() + "\n# an edit\n")
        now = stamp(tree)
        assert now not in seen, f"an edit to {rel} left the stamp as it was"
        seen.add(now)
    # a new module of the generator counts too
    (tree / "generator/imcgen/codegen/extra.py").write_text("X = 1\n")
    now = stamp(tree)
    assert now not in seen
    # what does not decide the package's contents does not change it
    plot = tree / "generator/imcgen/tools/log/plot.py"
    plot.write_text(plot.read_text() + "\n# an edit\n")
    assert stamp(tree) == now
