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


#: the modules whose every test builds a toolchain's output (C++, Rust, the native
#: module, a wheel), drives a browser, tshark or a fuzzer, or runs every backend over the
#: corpus: they run in the full suite only. A test elsewhere that does the same carries
#: ``@pytest.mark.slow`` itself. The quick tier: ``python3 -m pytest -m "not slow"``.
SLOW_MODULES = frozenset(
    {
        "test_benches",
        "test_conformance",
        "test_cpp",
        "test_differential",
        "test_format_cpp",
        "test_format_rust",
        "test_framer",
        "test_install",
        "test_jsonschema",
        "test_lsf_native",
        "test_preview",
        "test_python_native",
        "test_rust",
        "test_rust_lsf",
        "test_wireshark",
    }
)


def pytest_collection_modifyitems(items: list[pytest.Item]) -> None:
    for item in items:
        module = getattr(item, "module", None)
        if module is not None and module.__name__ in SLOW_MODULES:
            item.add_marker(pytest.mark.slow)
