"""imc.lsf: LSF logs read and written by the generated Python package.

The genuine DUNE logs of ../shared/logs are read completely and their counts checked
against counts.json (an independent count). Logs made here with the encoders cover
garbage, bad CRCs, truncation, both byte orders, several systems, gzip members cut
or damaged, a log of zeros and a packet of 65535 bytes; the reader's packets and
skipped ranges are compared with imc.Framer's over the same bytes, with numpy and
without, across block boundaries.
"""

from __future__ import annotations

import bz2
import gzip
import importlib
import importlib.util
import io
import itertools
import json
import random
import shutil
import struct
import tempfile
import warnings
import zlib
from pathlib import Path
from types import ModuleType
from typing import Any

import pytest
from conftest import EDGE_SPEC, IMC_5_4_30, IMC_5_4_31, PROJECT_SPEC, SHARED
from imcgen.codegen.generate import generate
from imcgen.spec import load
from imcgen.spec.fingerprint import message_fingerprints
from imcgen.tools import packages as pkgcache

LOGS = SHARED / "logs" / "lauv-xplore-1" / "20261217"
LOG_FOLDERS = sorted(p for p in LOGS.iterdir() if p.is_dir())

np = pytest.importorskip("numpy")


def _load(folder: Path, name: str) -> ModuleType:
    """The package in folder/imc, imported anew as `name` (a test may load another
    implementation or spec under a name used before)."""
    return pkgcache.load(folder, name, fresh=True)


@pytest.fixture(scope="module")
def imc(tmp_path_factory: pytest.TempPathFactory) -> ModuleType:
    """The pure package of IMC 5.4.31 (the logs' version)."""
    base = tmp_path_factory.mktemp("lsts31")
    generate(IMC_5_4_31, base, ["python"])
    return _load(base / "python", "imc_lsf31")


@pytest.fixture(scope="module")
def lsf(imc: ModuleType) -> ModuleType:
    return importlib.import_module("imc_lsf31.lsf")


def _quiet(fn: Any, *args: Any, **kw: Any) -> Any:
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        return fn(*args, **kw)


# -- the genuine logs ------------------------------------------------------------------------------


@pytest.mark.parametrize("folder", LOG_FOLDERS, ids=lambda p: p.name)
@pytest.mark.parametrize("use_numpy", [True, False], ids=["numpy", "framer"])
def test_genuine_log_read_completely(lsf: ModuleType, folder: Path, use_numpy: bool) -> None:
    counts = json.loads((folder / "counts.json").read_text())
    with pytest.warns(lsf.LogWarning, match="not in this package: AckMsg"):
        log = lsf.open(folder, use_numpy=use_numpy)
    packets = list(log.packets())
    assert len(packets) == counts["packets"]
    assert log.stats.packets == counts["packets"]
    assert {log.name_of(i): c for i, c in log.stats.counts.items()} == counts["counts"]
    assert log.stats.skipped == []
    assert log.stats.first_time == counts["ts_first"]
    assert log.stats.last_time == counts["ts_last"]
    assert log.stats.min_time == counts["ts_min"]
    assert log.stats.max_time == counts["ts_max"]
    decreases = sum(b.timestamp < a.timestamp for a, b in itertools.pairwise(packets))
    assert decreases == counts["ts_decreases"]
    sources = {f"0x{p.src:04X}" for p in packets}
    assert sources == set(counts["sources"])
    # every packet is back to back and carries its own bytes
    assert sum(len(p.data) for p in packets) == counts["decompressed_bytes"]
    assert log.log_spec.version == "5.4.31" and len(log.log_spec.names) == 350
    assert log.missing == ["AckMsg"] and log.differ == []


def test_genuine_log_members(lsf: ModuleType) -> None:
    """The data is many gzip members: all of them are read (a reader stopping after
    the first would see a small part)."""
    for folder in LOG_FOLDERS:
        counts = json.loads((folder / "counts.json").read_text())
        raw = (folder / "Data.lsf.gz").read_bytes()
        first = gzip.GzipFile(fileobj=io.BytesIO(raw))
        one_member = len(zlib.decompressobj(31).decompress(raw))
        assert one_member < counts["decompressed_bytes"]
        assert len(first.read()) == counts["decompressed_bytes"]
        log = _quiet(lsf.open, folder / "Data.lsf.gz")
        assert sum(1 for _ in log.packets()) == counts["packets"]


@pytest.mark.parametrize("folder", LOG_FOLDERS[:1], ids=lambda p: p.name)
def test_genuine_log_decodes_and_tables_agree(
    lsf: ModuleType, imc: ModuleType, folder: Path
) -> None:
    log = _quiet(lsf.open, folder)
    msgs = list(log.messages())
    assert not [m for m in msgs if isinstance(m, lsf.Packet)]
    assert sum(log.stats.raw.values()) == 0
    states = [m for m in msgs if isinstance(m, imc.EstimatedState)]
    table = log.table("EstimatedState")
    assert len(table) == len(states) == 838
    for key in ("timestamp", "src", "src_ent", "dst", "dst_ent"):
        assert table[key].tolist() == [getattr(m, key) for m in states]
    for info in imc.EstimatedState._FIELDS:
        want = np.array([getattr(m, info.attr) for m in states], dtype=table[info.key].dtype)
        assert np.array_equal(table[info.key], want, equal_nan=True), info.key
    # a variable-size message, decoded one by one, and enumeration names from the log's spec
    ent = log.table("EntityState", fields=["state", "description"])
    es = [m for m in msgs if isinstance(m, imc.EntityState)]
    assert ent["state"].tolist() == [m.state for m in es]
    assert list(ent["description"]) == [m.description for m in es]
    assert ent.enums["state"][1] == "NORMAL"
    assert set(ent.names_of("state")) <= {"BOOT", "NORMAL", "FAULT", "ERROR", "FAILURE"}
    # filters on the header, without decoding the rest
    t0 = float(table["timestamp"][100])
    t1 = float(table["timestamp"][200])
    part = log.table("EstimatedState", ["x"], start=t0, end=t1)
    want_t = [m.timestamp for m in states if t0 <= m.timestamp < t1]
    assert part["timestamp"].tolist() == want_t
    assert [m.src for m in log.messages(src=0xFFEF)] and all(
        m.src == 0xFFEF for m in log.messages(src=0xFFEF)
    )


@pytest.mark.parametrize(
    "path",
    [IMC_5_4_30, IMC_5_4_31, PROJECT_SPEC, EDGE_SPEC, LOG_FOLDERS[0] / "IMC.xml.gz"],
    ids=["lsts30", "lsts31", "project", "edge", "log"],
)
def test_fingerprints_match_imcgen(lsf: ModuleType, path: Path) -> None:
    """The package computes a log spec's wire fingerprints without imcgen (its own copy
    of imcgen.spec.fingerprint's computation, as the runtime cannot import the
    generator), the same for every message."""
    mine = lsf.LogSpec.load(path)
    data = path.read_bytes()
    if path.suffix == ".gz":
        tmp = Path(tempfile.mkdtemp()) / "IMC.xml"
        tmp.write_bytes(gzip.decompress(data))
        path = tmp
    spec = load(path)
    theirs = message_fingerprints(spec)
    assert sorted(theirs) == sorted(m.id for m in spec.messages)
    assert mine.fingerprints == theirs


# -- logs made here --------------------------------------------------------------------------------


def _messages(imc: ModuleType, n: int, seed: int) -> list[Any]:
    rnd = random.Random(seed)
    out: list[Any] = []
    for i in range(n):
        kind = rnd.randrange(4)
        src = rnd.choice([0x1E, 0x2A, 0xFFEF])
        if kind == 0:
            m = imc.EstimatedState(x=rnd.random(), depth=rnd.random() * 5)
        elif kind == 1:
            m = imc.EntityState(state=rnd.randrange(5), description="x" * rnd.randrange(40))
        elif kind == 2:
            m = imc.Heartbeat()
        else:
            m = imc.LogBookEntry(text="t" * rnd.randrange(300), context="c")
        m.timestamp = 1000.0 + i * 0.1 - rnd.random() * 0.3
        m.src, m.src_ent, m.dst, m.dst_ent = src, rnd.randrange(256), 0xFFFF, 0xFF
        out.append(imc.decode(imc.encode(m)))  # fp32 values as the wire holds them
    return out


def _framer_view(imc: ModuleType, data: bytes) -> tuple[list[tuple[int, bytes]], list[Any]]:
    frames = list(imc.frames([data]))
    packets = [(f.offset, f.data) for f in frames if isinstance(f, imc.Frame)]
    skipped = [(s.offset, s.length, s.reason) for s in frames if isinstance(s, imc.Skipped)]
    return packets, skipped


def _reader_view(
    lsf: ModuleType, source: Any, **kw: Any
) -> tuple[list[tuple[int, bytes]], list[Any]]:
    log = _quiet(lsf.open, source, **kw)
    packets = [(p.offset, p.data) for p in log.packets()]
    skipped = [(s.offset, s.length, s.reason) for s in log.stats.skipped]
    return packets, skipped


def _damaged(imc: ModuleType, seed: int) -> bytes:
    rnd = random.Random(seed)
    parts = []
    for m in _messages(imc, 300, seed):
        p = bytearray(imc.encode(m, byte_order=rnd.choice(["little", "big"])))
        r = rnd.random()
        if r < 0.05:
            p[rnd.randrange(len(p))] ^= 1 << rnd.randrange(8)  # bad CRC (or a bad size)
        elif r < 0.08:
            p = p[: rnd.randrange(1, len(p))]  # cut short
        elif r < 0.12:
            parts.append(bytes(rnd.randrange(256) for _ in range(rnd.randrange(1, 50))))
        elif r < 0.14:
            parts.append(b"\x54\xfe" + bytes(rnd.randrange(256) for _ in range(30)))
        parts.append(bytes(p))
    return b"".join(parts)


@pytest.mark.parametrize("seed", range(8))
@pytest.mark.parametrize("block", [1 << 23, 4096, 777])
def test_damaged_logs_as_the_framer_reads_them(
    lsf: ModuleType, imc: ModuleType, seed: int, block: int, monkeypatch: pytest.MonkeyPatch
) -> None:
    data = _damaged(imc, seed)
    want = _framer_view(imc, data)
    assert want[1], "the damage made no skipped range"
    monkeypatch.setattr(lsf.reader, "BLOCK_SIZE", block)
    monkeypatch.setattr(lsf.decompress, "_READ_SIZE", 1000)
    for use_numpy in (True, False):
        assert _reader_view(lsf, data, use_numpy=use_numpy) == want
    # CRCs checked by XOR groups only (not by spans of little-endian packets)
    monkeypatch.setattr(lsf.crc, "_USE_SPANS", False)
    assert _reader_view(lsf, data) == want
    monkeypatch.setattr(lsf.crc, "_USE_SPANS", True)
    # and from a file, gzipped in several members (blocks are then cut by the chunks)
    assert _reader_view(lsf, data) == want


def test_special_logs(lsf: ModuleType, imc: ModuleType, tmp_path: Path) -> None:
    big = imc.encode(imc.LogBookEntry(text="a" * (65535 - 22 - 13), context=""))
    assert len(big) == 65535
    cases = {
        "zeros": bytes(100_000),
        "empty": b"",
        "one_byte_sync": b"\x54",
        "biggest": big + imc.encode(imc.Heartbeat()) + big,
        "garbage_then": bytes(range(256)) * 3
        + b"".join(imc.encode(m) for m in _messages(imc, 50, 3)),
        "cut_last": b"".join(imc.encode(m) for m in _messages(imc, 20, 4))[:-7],
        "same_length_run": b"".join(imc.encode(imc.EstimatedState(x=i)) for i in range(5000)),
    }
    for name, data in cases.items():
        want = _framer_view(imc, data)
        for use_numpy in (True, False):
            assert _reader_view(lsf, data, use_numpy=use_numpy) == want, name
    zeros = _quiet(lsf.open, cases["zeros"])
    assert list(zeros.packets()) == [] and zeros.stats.skipped_bytes == 100_000


def test_run_with_a_bad_packet_and_equal_errors(lsf: ModuleType, imc: ModuleType) -> None:
    """A long run of one length, as the vectorised check batches it: a bad packet is
    found, and so are two with the same damage (which a plain XOR would cancel)."""
    packets = [
        bytearray(imc.encode(imc.EstimatedState(x=float(i), timestamp=i))) for i in range(9000)
    ]
    for i in (5, 70, 4200, 4201, 8999):
        packets[i][30] ^= 0x10
    data = b"".join(packets)
    want = _framer_view(imc, data)
    assert len(want[0]) == 9000 - 5
    assert _reader_view(lsf, data) == want
    table = _quiet(lsf.read_table, data, "EstimatedState", ["x"])
    assert len(table) == 8995 and 5.0 not in table["x"].tolist()


def test_both_byte_orders_in_a_table(lsf: ModuleType, imc: ModuleType) -> None:
    msgs = [
        imc.EstimatedState(x=float(i), lat=i * 0.5, timestamp=i, src=7 + i % 2) for i in range(200)
    ]
    data = b"".join(
        imc.encode(m, byte_order="big" if i % 3 else "little") for i, m in enumerate(msgs)
    )
    t = _quiet(lsf.read_table, data, "EstimatedState")
    assert t["x"].tolist() == [float(i) for i in range(200)]
    framed = _quiet(lsf.open, data, use_numpy=False).table("EstimatedState")
    assert all(framed[k].tolist() == t[k].tolist() for k in t.names)
    assert t["lat"].tolist() == [i * 0.5 for i in range(200)]
    assert t["src"].tolist() == [7 + i % 2 for i in range(200)]
    only = _quiet(lsf.read_table, data, "EstimatedState", src=8)
    assert only["x"].tolist() == [float(i) for i in range(1, 200, 2)]
    big = b"".join(imc.encode(m, byte_order="big") for m in msgs)
    assert _quiet(lsf.read_table, big, "EstimatedState")["x"].tolist() == t["x"].tolist()
    pd = pytest.importorskip("pandas")
    frame = t.to_pandas()
    assert isinstance(frame, pd.DataFrame) and list(frame["x"]) == t["x"].tolist()
    pytest.importorskip("pyarrow")
    assert t.to_arrow().column("lat").to_pylist() == t["lat"].tolist()


def test_writer_and_compressions(lsf: ModuleType, imc: ModuleType, tmp_path: Path) -> None:
    msgs = _messages(imc, 3000, 9)
    for name in ("Data.lsf", "Data.lsf.gz", "Data.lsf.bz2"):
        path = tmp_path / name
        with lsf.LogWriter(path, member_size=4096) as w:
            for m in msgs:
                w.write(m)
        back = list(_quiet(lsf.open, path).messages())
        assert back == msgs, name
    raw = (tmp_path / "Data.lsf").read_bytes()
    assert gzip.decompress((tmp_path / "Data.lsf.gz").read_bytes()) == raw
    assert bz2.decompress((tmp_path / "Data.lsf.bz2").read_bytes()) == raw
    # a folder with its spec
    spec_xml = gzip.decompress((LOG_FOLDERS[0] / "IMC.xml.gz").read_bytes())
    with lsf.LogWriter(tmp_path / "folder", folder=True, spec=spec_xml) as w:
        w.write_all(msgs[:10])
    log = _quiet(lsf.open, tmp_path / "folder")
    assert log.log_spec.md5 == "22407368013bd2a0edb929a3c736d20d"
    assert list(log.messages()) == msgs[:10]


def test_truncated_gzip_yields_everything_before(
    lsf: ModuleType, imc: ModuleType, tmp_path: Path
) -> None:
    msgs = _messages(imc, 3000, 11)
    path = tmp_path / "Data.lsf.gz"
    with lsf.LogWriter(path, member_size=8192) as w:
        w.write_all(msgs)
    whole = path.read_bytes()
    cut = tmp_path / "cut" / "Data.lsf.gz"
    cut.parent.mkdir()
    cut.write_bytes(whole[: len(whole) * 2 // 3])
    plain = gzip.GzipFile(fileobj=io.BytesIO(cut.read_bytes()))
    got = b""
    try:
        while chunk := plain.read(1):
            got += chunk
    except EOFError:
        pass
    expect = _framer_view(imc, got)[0]
    log = lsf.open(cut)
    with pytest.warns(lsf.LogWarning, match="cut short"):
        packets = list(log.packets())
    assert [(p.offset, p.data) for p in packets] == [e for e in expect]
    assert len(packets) > 1500
    assert any("cut short" in p for p in log.problems)


def test_corrupt_gzip_raises_after_what_it_read(
    lsf: ModuleType, imc: ModuleType, tmp_path: Path
) -> None:
    msgs = _messages(imc, 3000, 12)
    path = tmp_path / "Data.lsf.gz"
    with lsf.LogWriter(path, member_size=8192) as w:
        w.write_all(msgs)
    data = bytearray(path.read_bytes())
    mid = len(data) // 2
    data[mid : mid + 64] = bytes(64)
    path.write_bytes(bytes(data))
    log = lsf.open(path)
    got: list[Any] = []
    with pytest.raises(lsf.LogError, match="corrupt gzip"):
        got.extend(log.messages())
    assert len(got) > 500
    assert got == msgs[: len(got)]


def _members_begun(gz: bytes) -> int:
    """The gzip members a stream begins (a last one cut short or corrupt included),
    counted here with zlib apart from the reader."""
    begun, rest = 0, gz
    while rest[:2] == b"\x1f\x8b":
        begun += 1
        d = zlib.decompressobj(31)
        try:
            d.decompress(rest)
        except zlib.error:
            break
        if not d.eof:
            break
        rest = d.unused_data
    return begun


def _gz_log(lsf: ModuleType, imc: ModuleType, path: Path, seed: int) -> list[Any]:
    msgs = _messages(imc, 3000, seed)
    path.parent.mkdir(parents=True, exist_ok=True)
    with lsf.LogWriter(path, member_size=8192) as w:
        w.write_all(msgs)
    return msgs


_HEADER_COLUMNS = ("timestamp", "src", "src_ent", "dst", "dst_ent")


def _header_rows(log: Any) -> list[tuple[Any, ...]]:
    """The header columns of ``log.headers()``, one tuple per packet."""
    rows: list[tuple[Any, ...]] = []
    for h in log.headers():
        cols = [h[k] for k in ("mgid", *_HEADER_COLUMNS)]
        cols = [c.tolist() if hasattr(c, "tolist") else c for c in cols]
        assert len({len(c) for c in cols}) == 1
        rows.extend(zip(*cols, strict=True))
    return rows


def _packet_rows(packets: list[Any]) -> list[tuple[Any, ...]]:
    return [(p.mgid, p.timestamp, p.src, p.src_ent, p.dst, p.dst_ent) for p in packets]


def test_load_keeps_what_came_before_a_corrupt_gzip(
    lsf: ModuleType, imc: ModuleType, tmp_path: Path
) -> None:
    """``load()`` on a corrupt gzip raises nothing: the packets before the fault are
    kept and counted, the fault is the last problem, later reads give them again."""
    path = tmp_path / "Data.lsf.gz"
    msgs = _gz_log(lsf, imc, path, 13)
    data = bytearray(path.read_bytes())
    mid = len(data) // 2
    data[mid : mid + 64] = bytes(64)
    path.write_bytes(bytes(data))
    # what a streaming read gives before the error, independently of load()
    streamed: list[Any] = []
    with pytest.raises(lsf.LogError, match="corrupt gzip") as fault:
        streamed.extend(lsf.open(path).packets())
    assert len(streamed) > 500
    for use_numpy in (True, False):
        log = lsf.open(path, use_numpy=use_numpy)
        assert not log.loaded
        assert log.load() is log and log.loaded
        assert log.problems[-1] == str(fault.value)
        assert log.stats.packets == len(streamed)
        assert log.stats.gzip_members == _members_begun(bytes(data))
        assert log.stats.gzip_members > 1
        for _ in range(2):  # kept: read again without the file
            got = list(log.packets())
            assert [(p.offset, p.data) for p in got] == [(p.offset, p.data) for p in streamed]
            assert log.problems[-1] == str(fault.value)
        assert list(log.messages()) == msgs[: len(streamed)]
        assert _header_rows(log) == _packet_rows(streamed)
        log.load()  # once only
        assert log.problems.count(str(fault.value)) == 1
    # headers() without load(): the columns before the fault, then the error
    rows: list[Any] = []
    log = lsf.open(path)
    with pytest.raises(lsf.LogError, match="corrupt gzip"):
        for h in log.headers():
            rows.extend(h["mgid"].tolist())
    assert rows == [p.mgid for p in streamed]


def test_load_keeps_what_came_before_a_cut_gzip(
    lsf: ModuleType, imc: ModuleType, tmp_path: Path
) -> None:
    path = tmp_path / "whole" / "Data.lsf.gz"
    _gz_log(lsf, imc, path, 14)
    whole = path.read_bytes()
    assert lsf.open(path).load().stats.gzip_members == _members_begun(whole)
    cut = tmp_path / "cut" / "Data.lsf.gz"
    cut.parent.mkdir()
    cut.write_bytes(whole[: len(whole) * 3 // 5])
    plain = gzip.GzipFile(fileobj=io.BytesIO(cut.read_bytes()))
    got = b""
    try:
        while chunk := plain.read(1):
            got += chunk
    except EOFError:
        pass
    expect = _framer_view(imc, got)[0]
    assert len(expect) > 1000
    log = lsf.open(cut)
    with pytest.warns(lsf.LogWarning, match="cut short"):
        log.load()
    assert "cut short" in log.problems[-1]
    assert log.stats.packets == len(expect)
    assert log.stats.gzip_members == _members_begun(cut.read_bytes())
    assert log.stats.gzip_members < _members_begun(whole)
    packets = list(log.packets())
    assert [(p.offset, p.data) for p in packets] == expect
    assert _header_rows(log) == _packet_rows(packets)
    assert log.stats.gzip_members == _members_begun(cut.read_bytes())


def test_gzip_members_counted_in_stats(lsf: ModuleType, imc: ModuleType, tmp_path: Path) -> None:
    """``stats.gzip_members``: every member of a genuine log (its counts.json), None
    for plain or bz2 data and for bytes."""
    for folder in LOG_FOLDERS:
        counts = json.loads((folder / "counts.json").read_text())
        log = _quiet(lsf.open, folder)
        assert log.stats.gzip_members is None
        assert sum(1 for _ in log.packets()) == counts["packets"]
        assert log.stats.gzip_members == counts["gzip_members"]
    data = b"".join(imc.encode(m) for m in _messages(imc, 50, 15))
    (tmp_path / "Data.lsf").write_bytes(data)
    (tmp_path / "Data.lsf.bz2").write_bytes(bz2.compress(data))
    for source in (data, tmp_path / "Data.lsf", tmp_path / "Data.lsf.bz2"):
        log = lsf.open(source).load()
        assert log.stats.packets == 50 and log.stats.gzip_members is None


def test_headers_are_the_packets_headers(lsf: ModuleType, imc: ModuleType) -> None:
    """``headers()``: the header columns of every packet, both byte orders, garbage
    between, with numpy and without, across blocks."""
    data = _damaged(imc, 5)
    for use_numpy in (True, False):
        log = lsf.open(data, use_numpy=use_numpy)
        rows = _header_rows(log)
        packets = list(log.packets())
        assert len(packets) > 200
        assert rows == _packet_rows(packets)
        assert log.stats.packets == len(rows)
        assert {p.big_endian for p in packets} == {True, False}


def test_not_a_log(lsf: ModuleType, tmp_path: Path) -> None:
    with pytest.raises(lsf.LogError, match="not a log folder"):
        lsf.open(tmp_path)
    with pytest.raises(lsf.LogError, match="no such file"):
        lsf.open(tmp_path / "nothing")
    (tmp_path / "Data.lsf").write_bytes(b"")
    (tmp_path / "IMC.xml").write_text("<messages><message")
    with pytest.raises(lsf.LogError, match="unreadable spec"):
        lsf.open(tmp_path)


def test_log_spec_that_differs(lsf: ModuleType, imc: ModuleType, tmp_path: Path) -> None:
    """A log whose spec lays out some messages differently: those come out raw and
    one warning names them; the rest decode."""
    xml = gzip.decompress((LOG_FOLDERS[0] / "IMC.xml.gz").read_bytes()).decode()
    # EntityState's flags become a uint16_t; Heartbeat gains a field
    start = xml.index('abbrev="EntityState"')
    i = xml.index('abbrev="flags" type="uint8_t"', start)
    xml = (
        xml[:i] + 'abbrev="flags" type="uint16_t"' + xml[i + len('abbrev="flags" type="uint8_t"') :]
    )
    hb = xml.index('abbrev="Heartbeat"')
    close = xml.index("</message>", hb)
    xml = xml[:close] + '<field name="N" abbrev="n" type="uint8_t"/>\n' + xml[close:]
    msgs = _messages(imc, 400, 13)
    folder = tmp_path / "log"
    with lsf.LogWriter(folder, folder=True, spec=xml.encode()) as w:
        w.write_all(msgs)
    with pytest.warns(lsf.LogWarning) as record:
        log = lsf.open(folder)
    texts = [str(r.message) for r in record if "differ" in str(r.message)]
    assert len(texts) == 1
    assert "laid out differently: EntityState, Heartbeat" in texts[0]
    assert "AckMsg" in texts[0]
    # a message that may hold one of those inline is not decoded either (MsgList holds
    # any message): its packets would be misread, not rejected
    assert "holding those inline: " in texts[0] and "MsgList" in log.differ
    held = imc.encode(imc.MsgList(msgs=[imc.EstimatedState(x=1.0)]))
    listed = _quiet(lsf.open, held, spec=log.log_spec)
    assert [type(m).__name__ for m in listed.messages()] == ["Packet"]
    out = list(log.messages())
    raw = [m for m in out if isinstance(m, lsf.Packet)]
    assert {r.mgid for r in raw} == {imc.EntityState.ID, imc.Heartbeat.ID}
    assert len(out) == len(msgs)
    decoded = [m for m in out if not isinstance(m, lsf.Packet)]
    assert decoded == [m for m in msgs if m.ID not in (imc.EntityState.ID, imc.Heartbeat.ID)]
    assert log.stats.raw[imc.EntityState.ID] == sum(isinstance(m, imc.EntityState) for m in msgs)
    with pytest.raises(lsf.LogError, match="layout differs"):
        log.table("EntityState")


def test_unknown_ids_are_raw_and_counted(lsf: ModuleType, imc: ModuleType) -> None:
    def packet(mgid: int, payload: bytes) -> bytes:
        body = struct.pack("<HHHdHBHB", 0xFE54, mgid, len(payload), 1.0, 1, 2, 3, 4) + payload
        return body + struct.pack("<H", imc.crc16(body))

    data = (
        imc.encode(imc.Heartbeat())
        + packet(4000, b"abc")
        + packet(4000, b"")
        + imc.encode(imc.Heartbeat())
    )
    log = _quiet(lsf.open, data)
    out = list(log.messages())
    assert [type(m).__name__ for m in out] == ["Heartbeat", "Packet", "Packet", "Heartbeat"]
    assert out[1].payload == b"abc" and out[1].src_ent == 2
    assert log.stats.raw == {4000: 2}
    assert log.stats.counts[4000] == 2


@pytest.fixture(scope="module")
def project_build() -> Path:
    """The folder holding the package of spec/IMC.xml with its compiled module, built
    from this tree by conformance/backends' python-native plug-in (as
    tests/test_python_native.py builds it, into the conformance testee's cache)."""
    from test_python_native import native_build

    return native_build(PROJECT_SPEC)


def _package_copy(build: Path, folder: Path, native: bool) -> Path:
    """A copy of the built package in folder/imc, with its compiled module or without
    it (a copy of the library is a library of its own: loaded under another package
    name, it is initialised anew)."""
    shutil.copytree(
        build / "imc",
        folder / "imc",
        ignore=None if native else shutil.ignore_patterns("_native*.so", "_native*.pyd"),
    )
    return folder


@pytest.mark.slow  # builds the native module (once per tree, cached)
def test_native_implementation_reads_the_same(project_build: Path, tmp_path: Path) -> None:
    """imc.lsf is one package for both implementations: with the compiled imc._native
    (of spec/IMC.xml, built from this tree) it reads what the pure one reads."""
    assert sorted((project_build / "imc").glob("_native*.so")), "the build has no module"
    native = _load(_package_copy(project_build, tmp_path / "native", True), "imc_lsf_native")
    assert native.IMPLEMENTATION == "native"
    pure = _load(_package_copy(project_build, tmp_path / "pure", False), "imc_lsf_pure_project")
    assert pure.IMPLEMENTATION == "pure"
    msgs = [
        native.TrexCommand(command=1, goal_id=f"g{i}", goal_xml="<x/>" * (i % 5), timestamp=i)
        for i in range(500)
    ] + [native.Event(topic="t", data=f"d{i}", timestamp=500 + i) for i in range(300)]
    data = (
        b"".join(
            native.encode(m, byte_order="big" if i % 4 == 0 else "little")
            for i, m in enumerate(msgs)
        )
        + b"\x54\xfe tail"
    )
    nl = importlib.import_module("imc_lsf_native.lsf")
    pl = importlib.import_module("imc_lsf_pure_project.lsf")
    got_native = [m.to_dict() for m in nl.open(data).messages()]
    got_pure = [m.to_dict() for m in pl.open(data).messages()]
    assert got_native == got_pure == [native.decode(native.encode(m)).to_dict() for m in msgs]
    tn = nl.read_table(data, "TrexCommand")
    tp = pl.read_table(data, "TrexCommand")
    assert tn.names == tp.names and len(tn) == 500
    for k in tn.names:
        assert list(tn[k]) == list(tp[k]), k


def test_table_over_several_blocks(
    lsf: ModuleType, imc: ModuleType, monkeypatch: pytest.MonkeyPatch
) -> None:
    """A table built over several blocks holds copies, and the same values."""
    msgs = [imc.EstimatedState(x=float(i), timestamp=i) for i in range(3000)]
    data = b"".join(imc.encode(m) for m in msgs)
    whole = _quiet(lsf.read_table, data, "EstimatedState", ["x"])
    monkeypatch.setattr(lsf.reader, "BLOCK_SIZE", 10_000)
    path = Path(tempfile.mkdtemp()) / "Data.lsf"
    path.write_bytes(data)
    monkeypatch.setattr(lsf.decompress, "_READ_SIZE", 1000)
    parts = _quiet(lsf.read_table, path, "EstimatedState", ["x"])
    assert parts["x"].tolist() == whole["x"].tolist() == [float(i) for i in range(3000)]
    assert (
        parts["x"].flags["OWNDATA"] or parts["x"].base is None or parts["x"].base.flags["OWNDATA"]
    )


def test_text_that_is_not_utf8_in_a_table(lsf: ModuleType, imc: ModuleType) -> None:
    pytest.importorskip("pyarrow")
    texts = ["plain", "caf\u00e9", b"\xff\xfe raw".decode("utf-8", "surrogateescape")]
    data = b"".join(imc.encode(imc.EntityState(state=1, description=t)) for t in texts)
    table = _quiet(lsf.read_table, data, "EntityState")
    assert list(table["description"]) == texts
    arrow = table.to_arrow().column("description").to_pylist()
    assert arrow == ["plain", "caf\u00e9", "\u00ff\u00fe raw"]


@pytest.fixture(scope="module")
def imc55(tmp_path_factory: pytest.TempPathFactory) -> ModuleType:
    """The pure package of IMC 5.4.31 with IMC 5.5's sync number, 0xFE55."""
    base = tmp_path_factory.mktemp("lsts31-fe55")
    text = IMC_5_4_31.read_text(encoding="utf-8")
    old = 'value="0xFE54" fixed="true"'
    assert text.count(old) == 1
    spec = base / "IMC-5.4.31-fe55.xml"
    spec.write_text(text.replace(old, 'value="0xFE55" fixed="true"'), encoding="utf-8")
    generate(spec, base, ["python"])
    return _load(base / "python", "imc_lsf31_fe55")


def test_another_sync_number(imc55: ModuleType, monkeypatch: pytest.MonkeyPatch) -> None:
    """A log of a spec whose sync number is 0xFE55: with numpy its packets are found by
    the reader's own scan (the byte-by-byte framer is not needed for a clean log, as for
    0xFE54; it was, and read 2,000 rows in 10 s), in both byte orders, and a damaged
    one reads as the framer reads it."""
    lsf55 = importlib.import_module("imc_lsf31_fe55.lsf")
    msgs = _messages(imc55, 400, 3)
    data = b"".join(
        imc55.encode(m, byte_order="big" if i % 3 == 0 else "little") for i, m in enumerate(msgs)
    )
    assert data[:2] == b"\xfe\x55"
    want = _framer_view(imc55, data)
    assert len(want[0]) == 400 and not want[1]

    def no_framer() -> None:
        raise AssertionError("a clean log went to the byte-by-byte framer")

    assert _reader_view(lsf55, data, use_numpy=False) == want  # the framer's path
    with monkeypatch.context() as m:
        m.setattr(lsf55.scan, "Framer", no_framer)
        assert _reader_view(lsf55, data) == want
        table = lsf55.read_table(lsf55.open(data), "EstimatedState")
        assert len(table) == sum(isinstance(x, imc55.EstimatedState) for x in msgs)
    damaged = _damaged(imc55, 5)
    want = _framer_view(imc55, damaged)
    assert want[1]
    assert _reader_view(lsf55, damaged) == want
