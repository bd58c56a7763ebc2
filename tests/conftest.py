"""Shared paths for the test suite. LSTS specs are read from ../shared, never copied."""

from __future__ import annotations

import os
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
        "test_cpp_size",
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
        "test_views",
        "test_views_walk_rust",
        "test_wireshark",
    }
)


#: single tests of the other modules that build a compiled testee or native module
#: from a cold cache, or wait on processes and signals for seconds, or take seconds of
#: their own (the OpenUSD fleet and plots, the cycle collector run again and again)
SLOW_TESTS = frozenset(
    {
        "test_describe::test_describe_matches_the_model",
        "test_net::test_exchange_between_implementations",
        "test_net::test_discover_and_exchange_10000_both_ways",
        "test_net::test_cli_listen_record_peers_send",
        "test_net::test_survives_a_flood_of_garbage",
        "test_net::test_node_in_process",
        "test_log_usd::test_usdz_ctrl_c",
        "test_log_usd::test_usdz_worker_fails",
        "test_log_usd::test_usdz_equals_usdc",
        "test_conformance_cmd::test_imcgen_conformance_installed_outside_the_repo",
        "test_sweep::test_oceanscan_specs_build_and_run",
        "test_fxbridge::test_a_client_cut_mid_stream_leaves_the_bridge_serving",
        "test_log_cmd::test_cat_merges_and_cuts",
        "test_log_cmd::test_bad_input",
        "test_python_api::test_reference_cycles_are_collected",
        "test_log_usd::test_fleet",
        "test_log_usd::test_genuine_logs",
        "test_log_usd::test_plot",
    }
)


#: modules that build into one folder of .cache between them (test_cpp's session
#: fixture generates the C++ projects the others build against, test_framer builds
#: test_cpp's fuzz folder): each such set is one group, which one pytest-xdist worker
#: runs in order. Every other module is a group of its own, so that its module and
#: session fixtures are made once. Folders shared by other means are locked where they
#: are built (the conformance testees' `prepare.lock`, test_cpp's 5.4.31 library) or are
#: cargo target folders, which cargo locks itself.
SHARED_BUILDS = {
    "test_cpp": "cpp-tests",
    "test_cpp_list_value": "cpp-tests",
    "test_framer": "cpp-tests",
    "test_views": "cpp-tests",
}


def pytest_xdist_auto_num_workers(config: pytest.Config) -> int:
    """`-n auto` (pyproject's default): a worker per core this process may run on, at most
    four. Most slow tests drive a build that uses every core already; more workers would
    only share them."""
    cores = len(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity") else os.cpu_count()
    return max(1, min(cores or 1, 4))


def pytest_collection_modifyitems(items: list[pytest.Item]) -> None:
    for item in items:
        module = getattr(item, "module", None)
        name = getattr(item, "originalname", item.name)
        if module is not None and (
            module.__name__ in SLOW_MODULES or f"{module.__name__}::{name}" in SLOW_TESTS
        ):
            item.add_marker(pytest.mark.slow)
        if module is not None:
            group = SHARED_BUILDS.get(module.__name__, module.__name__)
            item.add_marker(pytest.mark.xdist_group(group))
