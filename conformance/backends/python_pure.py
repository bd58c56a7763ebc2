"""conformance/testee plug-in for python-pure: the generated pure-Python package.

prepare() generates the ``imc`` package for the spec into build_dir/python (once
per cache key) and returns the argv of the Python testee with that package.
"""

from __future__ import annotations

import hashlib
import sys
from collections.abc import Callable
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
TESTEE = ROOT / "conformance" / "testees" / "python_testee.py"


RUNTIME = ROOT / "runtime" / "python"


def _runtime_hash() -> str:
    """The cache key of conformance/testee does not cover runtime/, so the package is
    also rebuilt when the hand-written runtime it copies changes."""
    h = hashlib.sha256()
    for path in sorted(RUNTIME.rglob("*.py")):
        h.update(path.name.encode() + b"\0" + path.read_bytes() + b"\0")
    return h.hexdigest()


def prepare(spec_path: Path, build_dir: Path, log: Callable[[str], None]) -> list[str]:
    package = build_dir / "python"
    done = build_dir / "python.done"
    stamp = _runtime_hash()
    if not done.is_file() or done.read_text().strip() != stamp:
        sys.path.insert(0, str(ROOT / "generator"))
        from imcgen.codegen.generate import generate

        log(f"generating the python package for {spec_path} into {package}")
        generate(spec_path, build_dir, ["python"])
        done.write_text(stamp + "\n")
    else:
        log(f"using the cached package {package}")
    return [sys.executable, str(TESTEE), "--path", str(package), "--backend", "python-pure"]
