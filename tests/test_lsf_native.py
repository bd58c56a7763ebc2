"""Tables at Rust speed: with the compiled module, ``imc.lsf.read_table`` reads a
fixed-size message's rows in Rust (``imc._native._lsf_records``: the log framed and
CRC-checked, gzip or bzip2 decompressed, filtered, each row's bytes gathered, no
Python object per message) and gives the same table and stats as the pure path, on
the genuine DUNE logs (from the folder's Data.lsf.gz, from the decompressed bytes, and
bzip2-compressed here), with filters, both byte orders, garbage and unknown ids; a
damaged log falls back to the pure path and its words.

The package is the python-native build of IMC 5.4.31 (the logs' version) that the
conformance plug-in makes into the testee's cache.
"""

from __future__ import annotations

import bz2
import dataclasses
import gzip
import importlib
import json
import tempfile
import warnings
from pathlib import Path
from types import ModuleType
from typing import Any

import pytest
from conftest import IMC_5_4_31, SHARED
from imcgen.tools import packages as pkgcache
from test_python_native import native_build

np = pytest.importorskip("numpy")

LOGS = SHARED / "logs" / "lauv-xplore-1" / "20261217"
LOG_FOLDERS = sorted(p for p in LOGS.iterdir() if p.is_dir())
NAME = "imc_lsf_native31"


@pytest.fixture(scope="module")
def imc() -> ModuleType:
    folder = native_build(IMC_5_4_31)
    mod = pkgcache.load(folder, NAME)
    assert mod.IMPLEMENTATION == "native"
    return mod


@pytest.fixture(scope="module")
def lsf(imc: ModuleType) -> ModuleType:
    mod = importlib.import_module(f"{NAME}.lsf")
    assert mod.tables._native_records() is not None
    return mod


def _both(lsf: ModuleType, source: Any, message: str, **kw: Any) -> tuple[Any, Any, Any, Any]:
    """The table and stats read natively, then by the pure path (numpy, Python)."""
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        spec = kw.pop("spec", None)
        opts = {"spec": spec} if spec is not None else {}
        verify = kw.pop("verify_crc", True)
        a = lsf.open(source, verify_crc=verify, **opts)
        ta = a.table(message, **kw)
        b = lsf.open(source, verify_crc=verify, **opts)
        real = lsf.tables._native_records
        lsf.tables._native_records = lambda: None
        try:
            tb = b.table(message, **kw)
        finally:
            lsf.tables._native_records = real
    return ta, a, tb, b


def _equal(ta: Any, tb: Any) -> None:
    assert ta.names == tb.names
    assert len(ta) == len(tb)
    for k in ta.names:
        assert ta[k].dtype.kind == tb[k].dtype.kind, k
        assert np.array_equal(ta[k], tb[k], equal_nan=ta[k].dtype.kind == "f"), k


@pytest.mark.parametrize("folder", LOG_FOLDERS, ids=lambda p: p.name)
@pytest.mark.parametrize("stored", ["folder", "bytes"])
def test_genuine_tables_equal_the_pure_ones(lsf: ModuleType, folder: Path, stored: str) -> None:
    counts = json.loads((folder / "counts.json").read_text())
    spec = lsf.LogSpec.load(folder / "IMC.xml.gz")
    source: Any = (
        folder if stored == "folder" else gzip.decompress((folder / "Data.lsf.gz").read_bytes())
    )
    calls = []
    original = lsf.tables._native_records
    real = original()

    def spy(*args: Any) -> Any:
        got = real(*args)
        calls.append(got[-2] == [] and got[-1] is None)
        return got

    for message in ("EstimatedState", "Acceleration", "Heartbeat", "GpsFix", "Rpm"):
        cls = lsf._BY_ABBREV[message]
        assert cls.FIXED_SIZE is not None, message
        lsf.tables._native_records = lambda: spy
        try:
            ta, a, tb, b = _both(lsf, source, message, spec=spec)
        finally:
            lsf.tables._native_records = original
        _equal(ta, tb)
        assert len(ta) == counts["counts"].get(message, 0)
        assert a.stats == b.stats
        assert a.stats.packets == counts["packets"]
        # natively read, the gzip members are counted as the pure reader counts them
        want = counts["gzip_members"] if stored == "folder" else None
        assert a.stats.gzip_members == b.stats.gzip_members == want
    assert calls and all(calls)
    # filters: a source, entities, a window
    t0 = counts["ts_first"]
    for kw in (
        {"src": 0x1E},
        {"src_ent": [0, 1, 2, 3, 50]},
        {"start": t0 + 5, "end": t0 + 20.5},
        {"fields": ["x", "depth", "timestamp"]},
    ):
        ta, a, tb, b = _both(lsf, source, "EstimatedState", spec=spec, **kw)
        _equal(ta, tb)
        assert a.stats == b.stats
        assert 0 < len(ta) or kw.get("src_ent"), kw


def _made_log(imc: ModuleType) -> bytes:
    """EstimatedState in both byte orders from two sources, garbage, a bad CRC, an
    unknown id, a short EstimatedState, and other messages between."""
    out = bytearray()
    for i in range(3000):
        m = imc.EstimatedState(
            x=float(i), y=-0.5 * i, depth=i % 7, lat=0.1 * i, timestamp=1e9 + 0.25 * i
        )
        m.src = 0x1E if i % 3 else 0x2F
        m.src_ent = i % 5
        p = imc.encode(m, byte_order="big" if i % 4 == 1 else "little")
        if i % 97 == 3:
            out += b"\x54\xfe\x00garbage"
        if i % 211 == 7:
            bad = bytearray(p)
            bad[30] ^= 1
            out += bad
        if i % 50 == 9:
            out += imc.encode(imc.Heartbeat(timestamp=1e9 + 0.25 * i))
        if i % 301 == 11:
            # an id no spec has, and an EstimatedState one byte short
            hdr = bytearray(p[:20])
            hdr[2:4] = (65000).to_bytes(2, "little" if p[0] == 0x54 else "big")
            hdr[4:6] = (3).to_bytes(2, "little" if p[0] == 0x54 else "big")
            body = bytes(hdr) + b"abc"
            out += body + imc.crc16(body).to_bytes(2, "little" if p[0] == 0x54 else "big")
        out += p
    return bytes(out) + b"\x54\xfe\x10"


def test_made_log_both_orders_garbage_filters(
    lsf: ModuleType, imc: ModuleType, tmp_path: Path
) -> None:
    data = _made_log(imc)
    (tmp_path / "Data.lsf.gz").write_bytes(gzip.compress(data))
    for source in (data, tmp_path, tmp_path / "Data.lsf.gz"):
        for kw in ({}, {"src": 0x2F}, {"src_ent": [1, 3]}, {"start": 1e9 + 100, "end": 1e9 + 400}):
            ta, a, tb, b = _both(lsf, source, "EstimatedState", **kw)
            _equal(ta, tb)
            assert a.stats == b.stats
            assert a.stats.skipped and a.stats.counts[65000] == 10
        assert len(ta) < 3000
    ta, a, _, _ = _both(lsf, data, "EstimatedState")
    assert len(ta) == 3000
    assert list(ta["x"][:6]) == [0.0, 1.0, 2.0, 3.0, 4.0, 5.0]
    assert set(ta["src"].tolist()) == {0x1E, 0x2F}
    checked = a.stats.packets
    # trusting the log: what starts with a sync where the last packet ended is taken
    # as it is (a bad-CRC copy, garbage that swallows packets): the same in both
    ta, a, tb, b = _both(lsf, data, "EstimatedState", verify_crc=False)
    _equal(ta, tb)
    assert a.stats == b.stats
    assert a.stats.packets != checked


def test_damaged_gzip_falls_back_to_the_pure_words(
    lsf: ModuleType, imc: ModuleType, tmp_path: Path
) -> None:
    data = _made_log(imc)
    gz = b"".join(gzip.compress(data[i : i + 20000]) for i in range(0, len(data), 20000))
    (tmp_path / "Data.lsf.gz").write_bytes(gz[:-40])
    with pytest.warns(lsf.LogWarning, match="cut short"):
        ta = lsf.read_table(tmp_path, "EstimatedState")
    assert 2000 < len(ta) < 3000
    bad = bytearray(gz)
    bad[len(gz) // 2 : len(gz) // 2 + 50] = bytes(50)
    (tmp_path / "Data.lsf.gz").write_bytes(bytes(bad))
    with pytest.raises(lsf.LogError, match="corrupt gzip in member"):
        lsf.read_table(tmp_path, "EstimatedState")


def _spied(lsf: ModuleType, monkeypatch: pytest.MonkeyPatch) -> list[Any]:
    """What each call of the native row gatherer gives, from now on."""
    calls: list[Any] = []
    real = lsf.tables._native_records()

    def spy(*args: Any) -> Any:
        got = real(*args)
        calls.append(got)
        return got

    monkeypatch.setattr(lsf.tables, "_native_records", lambda: spy)
    return calls


def _open(lsf: ModuleType, source: Any, spec: Any) -> Any:
    """The log opened, without the warning that the log's spec lacks AckMsg."""
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        return lsf.open(source, spec=spec)


def _pure_bz2_fails(*args: Any) -> Any:
    raise AssertionError("the pure path decompressed the bzip2 log")


@pytest.mark.parametrize("streams", [1, 2])
def test_bzip2_tables_are_read_natively(lsf: ModuleType, tmp_path: Path, streams: int) -> None:
    """A genuine log bzip2-compressed (one stream, or two cut in the middle of a packet)
    is read in Rust, the pure path's bz2 decompression never called, and gives the
    table and stats of the pure path and of the same log gzipped."""
    folder = LOG_FOLDERS[-1]
    counts = json.loads((folder / "counts.json").read_text())
    spec = lsf.LogSpec.load(folder / "IMC.xml.gz")
    data = gzip.decompress((folder / "Data.lsf.gz").read_bytes())
    cut = len(data) // 2 + 7 if streams == 2 else len(data)
    bz = bz2.compress(data[:cut]) + (bz2.compress(data[cut:]) if streams == 2 else b"")
    assert bz.count(b"BZh9") == streams
    (tmp_path / "Data.lsf.bz2").write_bytes(bz)
    for message in ("EstimatedState", "Acceleration", "Rpm"):
        native = _open(lsf, tmp_path, spec)
        with pytest.MonkeyPatch.context() as mp:
            calls = _spied(lsf, mp)
            mp.setattr(lsf.decompress, "_bz2_chunks", _pure_bz2_fails)
            with warnings.catch_warnings():
                warnings.simplefilter("error")
                ta = native.table(message)
        assert len(calls) == 1
        problems, error = calls[0][-2:]
        assert problems == [] and error is None
        _, _, tb, pure = _both(lsf, tmp_path, message, spec=spec)
        _equal(ta, tb)
        assert native.stats == pure.stats
        assert len(ta) == counts["counts"][message]
        assert native.stats.packets == counts["packets"]
        gz = _open(lsf, folder, spec)
        _equal(ta, gz.table(message))
        # the same stats but the gzip members, which only the gzipped log has
        assert native.stats.gzip_members is None
        assert gz.stats.gzip_members == counts["gzip_members"]
        assert dataclasses.replace(native.stats, gzip_members=gz.stats.gzip_members) == gz.stats


def test_damaged_bzip2_falls_back_to_the_pure_words(
    lsf: ModuleType, imc: ModuleType, tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    """A bzip2 log cut short: Rust reads it, reports the cut, and the pure path gives
    the table of every packet before the cut with its own warning; a corrupt one ends
    in the pure path's error."""
    folder = LOG_FOLDERS[-1]
    data = gzip.decompress((folder / "Data.lsf.gz").read_bytes())
    spec = lsf.LogSpec.load(folder / "IMC.xml.gz")
    bz = bz2.compress(data)
    (tmp_path / "Data.lsf.bz2").write_bytes(bz[: len(bz) * 3 // 5])
    calls = _spied(lsf, monkeypatch)
    with pytest.warns(lsf.LogWarning, match="the bz2 stream is cut short"):
        ta = lsf.read_table(_open(lsf, tmp_path, spec), "EstimatedState")
    assert len(calls) == 1 and calls[0][-2] and calls[0][-1] is None
    assert "cut short" in calls[0][-2][0]
    whole = lsf.read_table(_open(lsf, folder, spec), "EstimatedState")
    assert 0 < len(ta) < len(whole)
    for k in ta.names:
        assert np.array_equal(ta[k], whole[k][: len(ta)], equal_nan=ta[k].dtype.kind == "f"), k
    bad = bytearray(bz)
    bad[len(bz) // 2 : len(bz) // 2 + 50] = bytes(50)
    (tmp_path / "Data.lsf.bz2").write_bytes(bytes(bad))
    with pytest.raises(lsf.LogError, match="corrupt bz2"):
        lsf.read_table(_open(lsf, tmp_path, spec), "EstimatedState")
    assert len(calls) == 3 and "corrupt bz2" in calls[-1][-1]


def test_large_logs_equal_the_pure_ones(lsf: ModuleType, imc: ModuleType) -> None:
    """Logs of several megabytes: the genuine one twice over (evenly spaced rows it is
    not), the made one (bad CRCs, garbage) many times, and EstimatedState alone (rows
    viewed in place), checked and trusted."""
    folder = LOG_FOLDERS[-1]
    genuine = gzip.decompress((folder / "Data.lsf.gz").read_bytes())
    spec = lsf.LogSpec.load(folder / "IMC.xml.gz")
    one = imc.encode(imc.EstimatedState(x=1.5, depth=2.0, timestamp=1e9))
    for data, opts in (
        (genuine * 2, {"spec": spec}),
        (_made_log(imc) * 14, {}),
        (one * 60_000, {}),
    ):
        assert len(data) > 4 << 20
        for verify in (True, False):
            ta, a, tb, b = _both(lsf, data, "EstimatedState", verify_crc=verify, **opts)
            _equal(ta, tb)
            assert a.stats == b.stats
            assert len(ta) > 2000


def test_load_keeps_what_came_before_a_corrupt_gzip(lsf: ModuleType, imc: ModuleType) -> None:
    """The compiled package's reader keeps, on ``load()``, every packet before a
    corrupt gzip member (the fault the last problem, nothing raised); its tables
    are then read from what was kept, and equal a streaming read's up to the fault."""
    data = _made_log(imc)
    members = [gzip.compress(data[i : i + 20000]) for i in range(0, len(data), 20000)]
    gz = b"".join(members)
    bad = bytearray(gz)
    mid = len(gz) // 2
    bad[mid : mid + 50] = bytes(50)
    starts = [sum(len(m) for m in members[:i]) for i in range(len(members))]
    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / "Data.lsf.gz"
        path.write_bytes(bytes(bad))
        streamed: list[Any] = []
        with pytest.raises(lsf.LogError, match="corrupt gzip in member") as fault:
            streamed.extend(_quiet_open(lsf, path).packets())
        log = _quiet_open(lsf, path).load()
        assert log.loaded and log.problems[-1] == str(fault.value)
        assert log.stats.packets == len(streamed) > 1000
        # the members begun: those starting before the damage, and the damaged one
        assert log.stats.gzip_members == sum(s <= mid for s in starts) > 1
        assert [(p.offset, p.data) for p in log.packets()] == [(p.offset, p.data) for p in streamed]
        ids = [i for h in log.headers() for i in h["mgid"].tolist()]
        assert ids == [p.mgid for p in streamed]
        t = log.table("EstimatedState")
        size = 22 + imc.EstimatedState.FIXED_SIZE
        want = [p for p in streamed if p.mgid == imc.EstimatedState.ID and len(p.data) == size]
        assert len(t) == len(want) > 500
        assert t["timestamp"].tolist() == [p.timestamp for p in want]


def _quiet_open(lsf: ModuleType, path: Path) -> Any:
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        return lsf.open(path)
