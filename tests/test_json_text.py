"""One canonical JSON text: the reference text the conformance runner compares every
backend's with (compare.canonical_text: key order, float layout, escapes), and every
backend's decode of every corpus vector giving that text byte for byte (the runner's
json column; C++ and Rust are built, so those are slow)."""

from __future__ import annotations

import shutil
import sys
from pathlib import Path

import pytest
from conftest import EDGE_SPEC, PROJECT_SPEC, ROOT
from imcgen.spec import load

sys.path.insert(0, str(ROOT / "conformance" / "lib"))

import corpus
import runner
from compare import canonical_text


@pytest.mark.parametrize(
    ("value", "text"),
    [
        (1.5, "1.5"),
        (0.0, "0.0"),
        (-0.0, "-0.0"),
        (100.0, "100.0"),
        (1e15, "1000000000000000.0"),
        (1e16, "1e+16"),
        (1.25e-4, "0.000125"),
        (1e-5, "1e-05"),
        (1.7976931348623157e308, "1.7976931348623157e+308"),
        (5e-324, "5e-324"),
        # the fp32 170.845f: exactly between two 17-digit forms, the even one
        (170.845001220703125, "170.84500122070312"),
        (float("nan"), '"NaN"'),
        (float("-inf"), '"-Infinity"'),
    ],
)
def test_reference_text_lays_floats_out_as_repr(value: float, text: str) -> None:
    spec = load(EDGE_SPEC)
    m = {"abbrev": "Floats", "timestamp": value, "src": 1, "src_ent": 2, "dst": 3, "dst_ent": 4}
    m["fields"] = {"f32": 0.0, "f64": value, "bounded": 0.0, "step": 0.0, "percent": 0}
    got = canonical_text(spec, m)
    assert got == (
        '{"abbrev":"Floats","timestamp":' + text + ',"src":1,"src_ent":2,"dst":3,"dst_ent":4,'
        '"fields":{"f32":0.0,"f64":' + text + ',"bounded":0.0,"step":0.0,"percent":0}}'
    )


def test_reference_text_orders_keys_and_escapes() -> None:
    spec = load(PROJECT_SPEC)
    # keys given out of order, fp32 not yet at its width, text past U+007E
    m = {
        "fields": {"data": '\u00e9\x7f\n"', "topic": "t"},
        "extra": "a1",
        "dst_ent": 7,
        "dst": 6,
        "src_ent": 5,
        "src": 4,
        "timestamp": 2,
        "abbrev": "Event",
    }
    assert canonical_text(spec, m) == (
        '{"abbrev":"Event","timestamp":2.0,"src":4,"src_ent":5,"dst":6,"dst_ent":7,'
        '"fields":{"topic":"t","data":"\\u00e9\\u007f\\n\\""},"extra":"a1"}'
    )


def _json_cells(backend: str, spec: Path) -> dict[str, int]:
    run = runner.run_all([spec], [backend], 1, 7, use_imcpy=False, log=lambda s: None)
    assert not run.errors, run.errors
    label = runner.spec_label(load(spec), spec)
    cell = run.matrix()[label][backend]["json"]
    vectors = corpus.load_vectors(corpus.corpus_dir_for(spec))
    assert cell["total"] == sum("error" not in v for v in vectors) > 0, cell
    return cell


@pytest.mark.parametrize("spec", [PROJECT_SPEC, EDGE_SPEC], ids=lambda p: p.stem)
def test_python_writes_the_one_text_for_every_vector(spec: Path) -> None:
    cell = _json_cells("python-pure", spec)
    assert cell["passed"] == cell["total"], cell


@pytest.mark.slow
@pytest.mark.skipif(shutil.which("cargo") is None, reason="cargo is needed")
@pytest.mark.parametrize("spec", [PROJECT_SPEC, EDGE_SPEC], ids=lambda p: p.stem)
def test_rust_writes_the_one_text_for_every_vector(spec: Path) -> None:
    cell = _json_cells("rust", spec)
    assert cell["passed"] == cell["total"], cell


@pytest.mark.slow
@pytest.mark.skipif(shutil.which("cmake") is None, reason="cmake is needed")
@pytest.mark.parametrize("spec", [PROJECT_SPEC, EDGE_SPEC], ids=lambda p: p.stem)
def test_cpp_writes_the_one_text_for_every_vector(spec: Path) -> None:
    cell = _json_cells("cpp", spec)
    assert cell["passed"] == cell["total"], cell
