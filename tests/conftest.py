"""Shared paths for the test suite. LSTS specs are read from ../shared, never copied."""

from __future__ import annotations

from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
SHARED = ROOT.parent / "shared"
IMC_5_4_30 = SHARED / "imc" / "IMC-5.4.30.xml"
IMC_5_4_31 = SHARED / "imc" / "IMC-5.4.31.xml"
PROJECT_SPEC = ROOT / "spec" / "IMC.xml"
EDGE_SPEC = ROOT / "spec" / "tests" / "edge.xml"


@pytest.fixture(scope="session")
def root() -> Path:
    return ROOT
