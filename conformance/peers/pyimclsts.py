"""Peer: pyimclsts, LSTS's pure-Python IMC library (PyPI, pinned in the test
extra), its bindings generated at test time for IMC 5.4.30 with its own
generator (in a cache folder). Its testee adapter is
conformance/testees/pyimclsts_testee.py."""

from __future__ import annotations

import sys
from pathlib import Path
from typing import Any

HERE = Path(__file__).resolve().parent
PINNED = "0.1.2.1"
#: the spec it is run on: LSTS's IMC 5.4.30 (../shared/imc/IMC-5.4.30.xml)
SPEC_MD5 = "6e8033743562af8755e5e0350f6d63ca"


def _version() -> str | None:
    from importlib.metadata import PackageNotFoundError, version

    try:
        return version("pyimclsts")
    except PackageNotFoundError:
        return None


DESCRIPTION = f"pyimclsts {_version() or '(not installed)'} (LSTS, pure Python; IMC 5.4.30)"


def applies(spec: Any) -> bool:
    return _version() is not None and spec.md5 == SPEC_MD5


def command() -> list[str]:
    return [
        sys.executable,
        str(HERE.parent / "testees" / "pyimclsts_testee.py"),
        "--spec",
        "{spec}",
    ]
