"""Peer: DUNE's IMC codec (C++), through the `imcpy` wheel 1.1.2, built from
IMC 5.4.30. Its testee adapter is conformance/testees/imcpy_testee.py; it runs
on the spec imcpy was built from (same MD5) only."""

from __future__ import annotations

import sys
from pathlib import Path
from typing import Any

HERE = Path(__file__).resolve().parent
DESCRIPTION = "DUNE's codec (C++) through imcpy 1.1.2 (IMC 5.4.30)"


def applies(spec: Any) -> bool:
    try:
        import imcpy  # type: ignore[import-untyped]
    except ImportError:
        return False
    return bool(spec.md5 == imcpy.constants.MD5)


def command() -> list[str]:
    return [sys.executable, str(HERE.parent / "testees" / "imcpy_testee.py"), "--spec", "{spec}"]
