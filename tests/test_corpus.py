"""The committed conformance corpus: rebuilding it gives the same bytes, every
vector agrees with the reference codec, and every positive vector imcpy (DUNE's
serializer, IMC 5.4.30) can express is serialized by imcpy to the same bytes (for an
IMC 5.5 spec, sync 0xFE55: the same bytes between the sync and the CRC)."""

from __future__ import annotations

import sys
from collections import Counter
from pathlib import Path
from typing import Any

import pytest
from conftest import IMC_5_4_30, ROOT
from imcgen.spec import load

sys.path.insert(0, str(ROOT / "conformance" / "lib"))

import corpus
import imcpy_adapter
from refcodec import Codec, CodecError

CORPORA = sorted(p for p in corpus.CORPUS.iterdir() if p.is_dir())


def _report(capsys: pytest.CaptureFixture[str], line: str) -> None:
    """A line in pytest's output whatever the capture mode (skips are never silent)."""
    with capsys.disabled():
        print(f"\n{line}")


def test_rebuild_gives_the_same_bytes() -> None:
    built = corpus.build_all()
    on_disk = {
        str(p.relative_to(corpus.CORPUS)): p.read_bytes()
        for p in sorted(corpus.CORPUS.rglob("*"))
        if p.is_file()
    }
    assert sorted(built) == sorted(on_disk), (
        "a vector is missing or stale: run conformance/build_corpus"
    )
    differ = [rel for rel in built if built[rel] != on_disk[rel]]
    assert not differ, f"rebuilt vectors differ: {differ[:5]}"


def test_corpus_covers_every_message_and_error_kind() -> None:
    from refcodec import DECODE_KINDS, ENCODE_KINDS

    for d in CORPORA:
        vectors = corpus.load_vectors(d)
        spec = load(corpus.spec_path(vectors[0]["spec"]))
        covered = {v["message"]["abbrev"] for v in vectors if "message" in v and "error" not in v}
        assert covered == set(spec.by_abbrev), f"{d.name}: messages without a vector"
    kinds = Counter()
    for d in (corpus.CORPUS / "imc", corpus.CORPUS / "edge"):
        for v in corpus.load_vectors(d):
            if "error" in v:
                kinds[(v["op"], v["error"])] += 1
    for k in DECODE_KINDS:
        assert kinds[("decode", k)] >= 1, f"no negative decode vector of kind {k}"
    for k in ENCODE_KINDS:
        assert kinds[("encode", k)] >= 1, f"no negative encode vector of kind {k}"


@pytest.mark.parametrize("corpus_dir", CORPORA, ids=[d.name for d in CORPORA])
def test_vectors_agree_with_the_reference(corpus_dir: Path) -> None:
    vectors = corpus.load_vectors(corpus_dir)
    spec = load(corpus.spec_path(vectors[0]["spec"]))
    codec = Codec(spec)
    for v in vectors:
        assert v["case"] == f"{corpus_dir.name}/{Path(v['case']).name}"
        if v.get("op") == "encode":
            assert v["bin"] is None, f"{v['case']}: a negative encode vector has no .bin"
            with pytest.raises(CodecError) as e:
                codec.encode(v["message"], v["byte_order"])
            assert e.value.kind == v["error"], v["case"]
        elif "error" in v:
            with pytest.raises(CodecError) as e:
                codec.decode(v["bin"], strict=v["strict"])
            assert e.value.kind == v["error"], v["case"]
        else:
            assert codec.decode(v["bin"]) == v["message"], v["case"]
            assert codec.encode(v["message"], v["byte_order"]) == v["bin"], v["case"]


def test_imcpy_serializes_every_vector_it_can(capsys: pytest.CaptureFixture[str]) -> None:
    if not imcpy_adapter.available():
        pytest.fail("imcpy is a test dependency (pip install imcpy==1.1.2)")
    imcpy_spec = load(IMC_5_4_30)
    assert imcpy_adapter.imcpy_md5() == imcpy_spec.md5, (
        "imcpy is not built from ../shared/imc/IMC-5.4.30.xml"
    )
    checked: Counter[str] = Counter()
    skipped: Counter[str] = Counter()
    mismatches: list[str] = []
    for d in CORPORA:
        vectors = corpus.load_vectors(d)
        spec = load(corpus.spec_path(vectors[0]["spec"]))
        codec = Codec(spec)
        for v in vectors:
            if "error" in v:
                continue
            m: dict[str, Any] = dict(v["message"])
            if not imcpy_adapter.same_layout(spec, imcpy_spec, m, any_sync=True):
                skipped["message not in IMC 5.4.30 with this layout"] += 1
                continue
            m.pop("extra", None)  # imcpy drops leftover bytes: compare without them
            want = codec.encode(m, "little")  # imcpy writes little-endian only
            if v["byte_order"] == "little" and "extra" not in v["message"]:
                assert want == v["bin"]
            try:
                got = imcpy_adapter.serialize(spec, m)
            except imcpy_adapter.Unsupported as e:
                skipped[str(e)] += 1
                continue
            if spec.sync != imcpy_spec.sync:
                # IMC 5.5 (0xFE55): imcpy writes 5.4's sync, and so its CRC: the rest,
                # header and payload, must be the same bytes
                assert got[:2] == b"\x54\xfe" and want[:2] == b"\x55\xfe"
                got, want = got[2:-2], want[2:-2]
            checked[d.name] += 1
            if got != want:
                at = next(
                    (i for i, (a, b) in enumerate(zip(got, want)) if a != b),
                    min(len(got), len(want)),
                )
                mismatches.append(f"{v['case']}: imcpy differs at byte {at}")
    _report(
        capsys,
        f"imcpy agreed on {sum(checked.values())} vectors ({dict(checked)}); skipped: {dict(skipped)}",
    )
    assert not mismatches, mismatches[:10]
    assert checked["imc"] >= 60 and checked["IMC-5.4.30"] >= 1400 and checked["IMC-5.4.31"] >= 500
    # OceanScan 5.5.10's LSTS messages, past the sync
    assert checked["oceanscan-5.5"] >= 1500 and checked["imc55"] >= 30
    # skips are only for what imcpy cannot express or does not know
    assert set(skipped) <= {
        "message not in IMC 5.4.30 with this layout",
        "plaintext not valid UTF-8",
        "null element in a message-list",
    }, skipped


def test_reference_crc_check_value() -> None:
    from refcodec import crc16

    assert crc16(b"123456789") == 0xBB3D


def test_edge_spec_is_valid_and_covers_what_lsts_uses() -> None:
    from conftest import EDGE_SPEC, SHARED
    from lxml import etree

    schema = etree.XMLSchema(etree.parse(str(SHARED / "imc" / "IMC.xsd")))
    assert schema.validate(etree.parse(str(EDGE_SPEC))), schema.error_log
    spec = load(EDGE_SPEC)
    fields = [f for m in spec.messages for f in m.fields]
    types = {f.type_name for f in fields}
    int_float = {"int8_t", "uint8_t", "int16_t", "uint16_t", "int32_t", "uint32_t", "int64_t"}
    assert (
        int_float | {"fp32_t", "fp64_t", "rawdata", "plaintext", "message", "message-list"} <= types
    )
    assert any(f.type_name == "message" and f.allowed is None for f in fields), "untyped inline"
    assert any(f.type_name == "message-list" and f.allowed is None for f in fields)
    group_names = {g.abbrev for g in spec.groups}
    assert any(f.message_type in group_names for f in fields), "a field typed by a group"
    assert any(f.enum_def for f in fields) and any(f.bitfield_def for f in fields)
    inline_bits = {f.type_name for f in fields if f.is_bitfield and f.bitfield_def is None}
    assert {"uint8_t", "uint16_t", "uint32_t"} <= inline_bits
    assert any(f.is_enum and f.enum_def is None for f in fields), "an inline enumeration"
    assert any(c.isupper() for f in fields for c in f.abbrev), "a capitalised abbrev"
    assert any(f.value is not None for f in fields) and any(f.min and f.max for f in fields)
    assert any(m.fixed_payload_size for m in spec.messages) and any(
        not m.fields for m in spec.messages
    )
    assert all(m.id >= 1000 for m in spec.messages)
