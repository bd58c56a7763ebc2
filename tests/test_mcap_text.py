"""The MCAP export's fast path (imcgen.tools.canonical): the canonical JSON text made
straight from a packet's bytes is byte for byte the package's, over every decode vector
of the 5.4.31 and edge corpora and every message of a genuine log; the export's channel
per entity; the same file from one process and from two."""

from __future__ import annotations

import json
import struct
from collections import Counter
from functools import cache
from pathlib import Path
from types import ModuleType
from typing import Any

import pytest
from conftest import EDGE_SPEC, IMC_5_4_31, ROOT, SHARED
from imcgen.codegen.layout import Layout
from imcgen.spec.loader import load
from imcgen.tools import canonical, mcapexport, packages, ros
from imcgen.tools.log import reader as loglib

mcap_reader = pytest.importorskip("mcap.reader")

CORPUS = ROOT / "conformance" / "corpus"
IDLE = SHARED / "logs" / "lauv-xplore-1" / "20261217" / "082353"


@cache
def package(spec: Path) -> tuple[ModuleType, Layout]:
    return packages.package(spec.read_bytes(), path=spec), Layout(load(spec))


def fast_text(texts: canonical.Texts, packet: bytes) -> bytes | None:
    o = "<" if packet[0] == 0x54 else ">"
    mgid, size = struct.unpack_from(o + "HH", packet, 2)
    return texts.text(mgid, size, packet)


@pytest.mark.parametrize(
    ("spec", "corpus"), [(IMC_5_4_31, "IMC-5.4.31"), (EDGE_SPEC, "edge")], ids=["5.4.31", "edge"]
)
def test_the_fast_text_is_the_packages_over_the_corpus(spec: Path, corpus: str) -> None:
    imc, lay = package(spec)
    texts = canonical.Texts(lay)
    fast = slow = 0
    for case in sorted((CORPUS / corpus).glob("*.json")):
        vector = json.loads(case.read_text())
        if vector.get("op") != "decode" or "message" not in vector:
            continue
        packet = case.with_suffix(".bin").read_bytes()
        try:
            msg = imc.decode(packet)
        except imc.IMCError:
            continue  # a bad packet: the reader's CRC check and the package's say so
        text = fast_text(texts, packet)
        if text is None:
            slow += 1
            continue
        assert text == mcapexport.message_text(msg), case.name
        # the same message big-endian
        big = imc.encode(msg, byte_order="big")
        assert fast_text(texts, big) == text, case.name
        fast += 1
    # most of the corpus takes the fast path, and the rest (texts, bytes, inline
    # messages, NaN, leftover bytes) the package's
    assert fast > (300 if corpus == "IMC-5.4.31" else 10) and slow > 10


def test_non_finite_floats_and_leftover_bytes_take_the_general_path() -> None:
    imc, lay = package(IMC_5_4_31)
    texts = canonical.Texts(lay)
    state = imc.EstimatedState.from_dict({"abbrev": "EstimatedState", "fields": {"x": 1.5}})
    packet = imc.encode(state)
    assert fast_text(texts, packet) == mcapexport.message_text(state)
    for value in (float("nan"), float("inf"), float("-inf")):
        state.x = value
        assert fast_text(texts, imc.encode(state)) is None
    state.x = -0.0
    assert b'"x":-0.0' in (fast_text(texts, imc.encode(state)) or b"")
    state.x, state.extra = 1.5, b"\x01"
    assert fast_text(texts, imc.encode(state)) is None


def test_texts_and_bytes_every_byte_value() -> None:
    imc, lay = package(IMC_5_4_31)
    texts = canonical.Texts(lay)
    every = bytes(range(256)).decode("latin-1")
    entry = imc.from_dict(
        {"abbrev": "LogBookEntry", "fields": {"context": every, "text": '"\\%s%%d'}}
    )
    blob = imc.from_dict({"abbrev": "DevDataBinary", "fields": {"value": bytes(range(256)).hex()}})
    for msg in (entry, blob):
        for order in ("little", "big"):
            packet = imc.encode(msg, byte_order=order)
            text = fast_text(texts, packet)
            assert text is not None and text == mcapexport.message_text(msg)
    # a length that runs past the payload, and leftover bytes: the general path
    packet = bytearray(imc.encode(entry))
    assert fast_text(texts, bytes(packet[:-30]) + bytes(packet[-2:])) is None
    entry.extra = b"\x00"
    assert fast_text(texts, imc.encode(entry)) is None


def test_the_fast_text_is_the_packages_over_a_genuine_log() -> None:
    pkg, reader = loglib.open_log(IDLE)
    lay = Layout(load(packages.spec_file(pkg.xml)))
    texts = canonical.Texts(lay, set(reader.decodable))
    fast = 0
    for p in reader.packets():
        text = texts.text(p.mgid, len(p.data) - 22, p.data)
        if text is not None:
            assert text == mcapexport.message_text(pkg.module.decode(p.data))
            fast += 1
    assert fast > 30_000


def export(tmp: Path, name: str, jobs: int) -> Path:
    pkg, reader = loglib.open_log(IDLE)
    lay = Layout(load(packages.spec_file(pkg.xml)))
    out = tmp / name
    mcapexport.export_log(
        out,
        lay,
        pkg.xml,
        reader,
        pkg.module.decode,
        systems=loglib.system_name(reader, pkg.module),
        jobs=jobs,
    )
    return out


def test_a_channel_per_entity_where_the_log_has_several(tmp_path: Path) -> None:
    out = export(tmp_path, "idle.mcap", 1)
    _, reader = loglib.open_log(IDLE)
    entities: dict[tuple[int, int], set[int]] = {}
    per: Counter[tuple[str, int, int]] = Counter()
    for p in reader.packets():
        entities.setdefault((p.mgid, p.src), set()).add(p.src_ent)
        per[(reader.name_of(p.mgid), p.src, p.src_ent)] += 1
    labels = {(m.src, m.id): m.label for m in reader.messages("EntityInfo") if hasattr(m, "label")}
    with out.open("rb") as f:
        r = mcap_reader.make_reader(f)
        summary = r.get_summary()
        got: Counter[tuple[str, int, int]] = Counter()
        for _, channel, message in r.iter_messages():
            meta: dict[str, Any] = channel.metadata
            if "message" not in meta:
                continue
            data = json.loads(message.data)
            got[(data["abbrev"], data["src"], data["src_ent"])] += 1
            several = len(entities[(reader.id_of(data["abbrev"]), data["src"])]) > 1
            plain = ros.topic(data["abbrev"], data["src"])
            if several:
                # its own channel, named by the entity's label
                assert int(meta["src_ent"]) == data["src_ent"]
                label = labels.get((data["src"], data["src_ent"]))
                want = mcapexport.entity_label(label) if label else f"entity{data['src_ent']}"
                assert channel.topic in (f"{plain}/{want}", f"{plain}/{want}_{data['src_ent']}")
            else:
                assert channel.topic == plain and "src_ent" not in meta
    assert got == per
    split = [c for c in summary.channels.values() if "src_ent" in c.metadata]
    assert len(split) > 50 and any(c.topic.endswith("/EntityState/Navigation") for c in split)


def test_one_process_or_two_write_the_same_file(tmp_path: Path) -> None:
    one = export(tmp_path, "one.mcap", 1)
    two = export(tmp_path, "two.mcap", 2)
    assert one.read_bytes() == two.read_bytes()
    assert one.stat().st_size > 100_000


def test_entity_sets_from_the_readers_headers(tmp_path: Path) -> None:
    """``entity_sets`` reads the reader's public header columns: the same pairs with
    numpy columns and with lists, as counted from the packets; a corrupt gzip ends
    the count at the fault (nothing raised), a bug in it is not hidden."""
    pkg, reader = loglib.open_log(IDLE)
    several: dict[tuple[int, int], set[int]] = {}
    for p in reader.packets():
        several.setdefault((p.mgid, p.src), set()).add(p.src_ent)
    want = {k for k, v in several.items() if len(v) > 1}
    assert len(want) > 5
    assert mcapexport.entity_sets(reader) == want
    lists = pkg.lsf.open(IDLE, spec=reader.log_spec, use_numpy=False)
    assert isinstance(next(iter(lists.headers()))["mgid"], list)
    assert mcapexport.entity_sets(lists) == want
    data = bytearray((IDLE / "Data.lsf.gz").read_bytes())
    data[len(data) // 2 : len(data) // 2 + 64] = bytes(64)
    (tmp_path / "Data.lsf.gz").write_bytes(bytes(data))
    cut = pkg.lsf.open(tmp_path / "Data.lsf.gz", spec=reader.log_spec)
    assert mcapexport.entity_sets(cut) <= want
    assert loglib.is_log_error(pkg.lsf.LogError("a fault"))
    assert not loglib.is_log_error(RuntimeError("a bug"))

    class Broken:
        def headers(self) -> Any:
            raise RuntimeError("a bug")

    with pytest.raises(RuntimeError, match="a bug"):
        mcapexport.entity_sets(Broken())
