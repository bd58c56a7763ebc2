"""The wireshark backend: the generated Lua dissector run by the real tshark over pcaps
of every corpus vector (both byte orders, UDP and reassembled TCP), every field it
shows compared with the vector's canonical JSON, every negative vector flagged with
its expert info; and `luac -p` on the generated file."""

from __future__ import annotations

import json
import math
import os
import shutil
import struct
import subprocess
import sys
import xml.etree.ElementTree as ET
from collections.abc import Iterator
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import pytest
from conftest import EDGE_SPEC, IMC_5_4_30, IMC_5_4_31, PROJECT_SPEC, ROOT
from imcgen.codegen.backends import wireshark
from imcgen.codegen.layout import Layout, MessageLayout, layout
from imcgen.spec import load
from imcgen.tools.pcap import MAX_UDP_PAYLOAD, PcapWriter, TcpStream, udp_frame

sys.path.insert(0, str(ROOT / "conformance" / "lib"))

from refcodec import Codec, CodecError

CORPUS = ROOT / "conformance" / "corpus"
IMC55_SPEC = ROOT / "spec" / "tests" / "imc55.xml"

#: each corpus folder and its spec
CORPORA = {
    "imc": PROJECT_SPEC,
    "edge": EDGE_SPEC,
    "imc55": IMC55_SPEC,
    "IMC-5.4.30": IMC_5_4_30,
    "IMC-5.4.31": IMC_5_4_31,
}

TSHARK = shutil.which("tshark")
LUAC = shutil.which("luac5.2") or shutil.which("luac") or shutil.which("luajit")

needs_tshark = pytest.mark.skipif(TSHARK is None, reason="tshark is not installed (scripts/setup)")

#: the expert infos a good packet may carry
BENIGN = {"imc.expert.extra", "imc.expert.deprecated"}


def _spec_or_skip(name: str) -> Path:
    path = CORPORA[name]
    if not path.exists():
        pytest.skip(f"{path} is not there")
    return path


@dataclass
class Vector:
    case: str
    data: bytes
    #: the canonical message, or None for bytes to refuse
    message: dict[str, Any] | None
    #: the expert info expected (negative vectors)
    expert: str | None
    byte_order: str


def vectors(corpus: str, codec: Codec) -> list[Vector]:
    """Every decode vector of a corpus; each good one also in the other byte order."""
    out: list[Vector] = []
    for meta_path in sorted((CORPUS / corpus).glob("*.json")):
        meta = json.loads(meta_path.read_text())
        if meta.get("op") != "decode":
            continue
        data = meta_path.with_suffix(".bin").read_bytes()
        if "message" in meta:
            order = meta.get("byte_order", "little")
            out.append(Vector(meta["case"], data, meta["message"], None, order))
            other = "big" if order == "little" else "little"
            swapped = codec.encode(meta["message"], other)
            out.append(Vector(meta["case"] + "/" + other, swapped, meta["message"], None, other))
            continue
        kind = meta["error"]
        if meta.get("strict"):
            try:
                codec.decode(data, strict=False)
                kind = "extra"  # strict only: the leftover bytes are what is wrong
            except CodecError:
                pass
        out.append(Vector(meta["case"], data, None, f"imc.expert.{kind}", "?"))
    return out


@pytest.fixture(scope="module")
def home(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """A home folder of its own, so that no personal plugin or preference applies."""
    return tmp_path_factory.mktemp("home")


def dissector(spec_path: Path, out: Path) -> Path:
    files = wireshark.render(layout(load(spec_path)))
    lua = out / "imc.lua"
    text = files["imc.lua"]
    assert isinstance(text, str)
    lua.write_text(text, encoding="utf-8")
    return lua


def tshark(pcap: Path, lua: Path, home: Path) -> ET.Element:
    env = dict(os.environ, HOME=str(home), XDG_CONFIG_HOME=str(home / ".config"))
    assert TSHARK is not None
    proc = subprocess.run(
        [TSHARK, "-n", "-r", str(pcap), "-X", f"lua_script:{lua}", "-T", "pdml"],
        capture_output=True,
        env=env,
        timeout=600,
        check=False,
    )
    err = proc.stderr.decode(errors="replace")
    assert proc.returncode == 0, err
    assert "Lua" not in err and "error" not in err.lower(), err
    return ET.fromstring(proc.stdout)


def imc_protos(packet: ET.Element) -> list[ET.Element]:
    return [p for p in packet.findall("proto") if p.get("name") == "imc"]


def experts(node: ET.Element) -> set[str]:
    return {
        str(e.get("name"))
        for e in node.iter("field")
        if str(e.get("name", "")).startswith("imc.expert.")
    }


def children(node: ET.Element) -> list[ET.Element]:
    return [c for c in node.findall("field") if c.get("name") != "_ws.expert"]


# --- comparison ----------------------------------------------------------------------


def same_float(shown: float, expected: Any) -> bool:
    if isinstance(expected, str):
        want = {"NaN": math.nan, "Infinity": math.inf, "-Infinity": -math.inf}[expected]
    else:
        want = float(expected)
    if math.isnan(want):
        return math.isnan(shown)
    return shown == want and math.copysign(1, shown) == math.copysign(1, want)


def shown_float(item: ET.Element, label: str, unit: str = "") -> float:
    """The value of a float item as its label shows it (`Depth: 2.5 m`)."""
    text = str(item.get("showname"))
    assert text.startswith(label + ": "), text
    text = text[len(label) + 2 :]
    if unit:
        assert text.endswith(" " + unit), text
        text = text[: -len(unit) - 1]
    specials = {"NaN": math.nan, "Infinity": math.inf, "-Infinity": -math.inf}
    return specials[text] if text in specials else float(text)


class Checker:
    def __init__(self, lay: Layout) -> None:
        self.lay = lay
        self.filters = wireshark.message_filters(lay)

    def packet(self, proto: ET.Element, m: dict[str, Any], order: str, where: str) -> None:
        items = children(proto)
        by_name: dict[str, ET.Element] = {}
        for item in items:
            by_name.setdefault(str(item.get("name")), item)
        ml = self.lay.by_abbrev[m["abbrev"]]
        assert by_name["imc.byte_order"].get("show") == f"{order}-endian", where
        assert by_name["imc.abbrev"].get("show") == m["abbrev"], where
        assert int(str(by_name["imc.mgid"].get("show"))) == ml.id, where
        for key in ("src", "src_ent", "dst", "dst_ent"):
            assert int(str(by_name[f"imc.{key}"].get("show")), 0) == m[key], (where, key)
        stamp = shown_float(by_name["imc.timestamp"], "Timestamp", "s")
        assert same_float(stamp, m["timestamp"]), (where, stamp, m["timestamp"])
        assert by_name["imc.crc.good"].get("show") == "1", where
        node = by_name[self.filters[m["abbrev"]]]
        self.fields(node, ml, m["fields"], where)
        found = experts(proto)
        assert found <= BENIGN, (where, found)
        assert ("imc.expert.deprecated" in found) == ml.deprecated, where
        if "extra" in m:
            assert by_name["imc.extra"].get("value") == m["extra"], where
            assert "imc.expert.extra" in found, where
        else:
            assert "imc.extra" not in by_name and "imc.expert.extra" not in found, where

    def fields(
        self, node: ET.Element, ml: MessageLayout, values: dict[str, Any], where: str
    ) -> None:
        items = children(node)
        mfilter = self.filters[ml.abbrev]
        names = [str(i.get("name")) for i in items]
        assert names == [wireshark.field_filter(mfilter, f) for f in ml.fields], where
        assert list(values) == [f.abbrev for f in ml.fields], where
        for item, f in zip(items, ml.fields):
            self.field(item, f, values[f.abbrev], f"{where}.{f.abbrev}")

    def field(self, item: ET.Element, f: Any, value: Any, where: str) -> None:
        shape = f.shape
        show = str(item.get("show"))
        raw = item.get("value") or ""
        label = f.field.name or f.abbrev
        if shape in ("int", "enum", "bitfield"):
            assert int(show, 0) == value, (where, show, value)
            assert int.from_bytes(bytes.fromhex(raw), "big") in (
                value % (1 << f.wire.bits),
                int.from_bytes((value % (1 << f.wire.bits)).to_bytes(f.wire.size, "little"), "big"),
            ), where
            if shape == "enum" and f.values.value_by_id(value) is not None:
                name = f.values.value_by_id(value).name
                assert f"{name} ({value})" in str(item.get("showname")), (where, name)
            if shape == "bitfield":
                bits = children(item)
                defined = wireshark.single_bits(f.values)
                assert len(bits) == len(defined), where
                for bit, v in zip(bits, defined):
                    assert bit.get("show") == ("1" if value & v.id == v.id else "0"), where
        elif shape == "float":
            unit = f.field.unit or ""
            if unit in wireshark.KIND_UNITS:
                unit = ""
            assert same_float(shown_float(item, label, unit), value), (where, value)
        elif shape == "plaintext":
            assert bytes.fromhex(raw).decode("latin-1") == value, (where, raw, value)
            if value.isascii() and value.isprintable():
                assert show == value, (where, show, value)
        elif shape == "rawdata":
            assert raw == value, (where, raw, value)
        elif f.is_inline:
            self.inline(item, value, where)
        else:
            assert int(show) == len(value), (where, show, len(value))
            elements = children(item)
            assert len(elements) == len(value), where
            for i, (element, v) in enumerate(zip(elements, value)):
                assert element.get("name") == "imc.element", where
                self.inline(element, v, f"{where}[{i}]")

    def inline(self, item: ET.Element, value: Any, where: str) -> None:
        if value is None:
            assert int(str(item.get("show"))) == 0xFFFF, where
            assert not children(item), where
            return
        inner = self.lay.by_abbrev[value["abbrev"]]
        assert int(str(item.get("show"))) == inner.id, where
        assert f"{inner.abbrev} ({inner.id})" in str(item.get("showname")), where
        self.fields(item, inner, value["fields"], where)


# --- pcaps ---------------------------------------------------------------------------


def udp_pcap(path: Path, packets: list[bytes]) -> None:
    with path.open("wb") as f:
        w = PcapWriter(f)
        for i, data in enumerate(packets):
            w.frame(1700000000 + i, udp_frame(data, "127.0.0.1", "127.0.0.1", 40000, 6002, i))


#: TCP segment sizes, in turn: a packet split across several segments, several
#: packets in one segment, a segment of one byte
SEGMENTS = (7, 1460, 1, 300, 5000, 64, 2, 20000, 3)


def segments(stream: bytes) -> Iterator[bytes]:
    i = 0
    k = 0
    while i < len(stream):
        n = SEGMENTS[k % len(SEGMENTS)]
        yield stream[i : i + n]
        i += n
        k += 1


def tcp_pcap(path: Path, stream: bytes) -> None:
    with path.open("wb") as f:
        tcp = TcpStream(PcapWriter(f), dport=7001)
        for i, seg in enumerate(segments(stream)):
            tcp.send(1700000000 + i * 0.001, seg)


# --- tests ---------------------------------------------------------------------------


@pytest.mark.skipif(LUAC is None, reason="luac is not installed (scripts/setup: lua5.2)")
@pytest.mark.parametrize("corpus", ["imc", "edge", "imc55", "IMC-5.4.31"])
def test_generated_lua_compiles_and_is_tidy(corpus: str, tmp_path: Path) -> None:
    lua = dissector(_spec_or_skip(corpus), tmp_path)
    assert LUAC is not None
    args = [LUAC, "-p", str(lua)] if "luac" in LUAC else [LUAC, "-bl", str(lua), os.devnull]
    proc = subprocess.run(args, capture_output=True, text=True, check=False)
    assert proc.returncode == 0, proc.stderr
    for n, line in enumerate(lua.read_text().splitlines(), 1):
        assert line == line.rstrip(), f"line {n}: trailing whitespace"
        assert "\t" not in line, f"line {n}: a tab"
        indent = len(line) - len(line.lstrip(" "))
        assert indent % 4 == 0, f"line {n}: indented by {indent}"


@needs_tshark
@pytest.mark.parametrize("corpus", list(CORPORA))
def test_tshark_udp_shows_every_field(corpus: str, tmp_path: Path, home: Path) -> None:
    spec_path = _spec_or_skip(corpus)
    spec = load(spec_path)
    # a packet longer than one IPv4 UDP datagram holds goes over TCP only (below); an
    # empty datagram is handed to no dissector
    vs = [v for v in vectors(corpus, Codec(spec)) if 0 < len(v.data) <= MAX_UDP_PAYLOAD]
    assert vs
    pcap = tmp_path / "udp.pcap"
    udp_pcap(pcap, [v.data for v in vs])
    root = tshark(pcap, dissector(spec_path, tmp_path), home)
    packets = root.findall("packet")
    assert len(packets) == len(vs)
    check = Checker(layout(spec))
    for v, packet in zip(vs, packets):
        protos = imc_protos(packet)
        assert len(protos) == 1, v.case
        if v.message is not None:
            check.packet(protos[0], v.message, v.byte_order, v.case)
        else:
            found = experts(protos[0])
            assert v.expert in found, (v.case, v.expert, found)


@needs_tshark
@pytest.mark.parametrize("corpus", list(CORPORA))
def test_tshark_tcp_reassembles_and_resyncs(corpus: str, tmp_path: Path, home: Path) -> None:
    """Every good vector (both orders) in one TCP stream cut into segments of
    several sizes, each bad-CRC vector and a few garbage bytes between them, then
    every well-framed negative vector: every good packet comes out once, in order,
    as over UDP; the bad CRCs are skipped; each negative one raises its expert info."""
    spec_path = _spec_or_skip(corpus)
    spec = load(spec_path)
    vs = vectors(corpus, Codec(spec))
    good = [v for v in vs if v.message is not None]
    bad = [v for v in vs if v.expert == "imc.expert.bad_crc"]
    # well-framed packets whose payload is wrong: packets of the stream, flagged
    framed = [
        v
        for v in vs
        if v.expert is not None
        and v.expert not in ("imc.expert.bad_sync", "imc.expert.truncated", "imc.expert.bad_crc")
    ]
    stream = bytearray()
    for i, v in enumerate(good):
        stream += v.data
        if i < len(bad):
            stream += bad[i].data + b"\x00\x13"
    for v in framed:
        stream += v.data
    pcap = tmp_path / "tcp.pcap"
    tcp_pcap(pcap, bytes(stream))
    root = tshark(pcap, dissector(spec_path, tmp_path), home)
    protos = [p for packet in root.findall("packet") for p in imc_protos(packet)]
    assert len(protos) == len(good) + len(framed)
    check = Checker(layout(spec))
    for v, proto in zip(good, protos):
        check.packet(proto, v.message or {}, v.byte_order, v.case)
    for v, proto in zip(framed, protos[len(good) :]):
        assert v.expert in experts(proto), (v.case, v.expert, experts(proto))
    skipped = [
        f
        for packet in root.findall("packet")
        for f in packet.iter("field")
        if f.get("name") == "imc.skipped"
    ]
    if bad:
        assert skipped, "the bad packets were not skipped"
    assert sum(int(str(f.get("size"))) for f in skipped) == sum(
        len(v.data) + 2 for v in bad[: len(good)]
    )


def test_filter_names_are_lowercased_and_unique() -> None:
    lay = layout(load(EDGE_SPEC))
    filters = wireshark.message_filters(lay)
    assert len(set(filters.values())) == len(filters)
    for abbrev, name in filters.items():
        assert name.startswith("imc." + abbrev.lower())
        assert name == name.lower()


def test_lua_string_escapes() -> None:
    assert wireshark.lua_string('a"b\\c\nd°') == '"a\\"b\\\\c\\nd\\194\\176"'


def test_cli_generates_the_dissector(tmp_path: Path) -> None:
    proc = subprocess.run(
        [
            sys.executable,
            "-m",
            "imcgen",
            "generate",
            "--spec",
            str(EDGE_SPEC),
            "--backend",
            "wireshark",
            "--out",
            str(tmp_path),
        ],
        capture_output=True,
        text=True,
        check=False,
        cwd=ROOT,
    )
    assert proc.returncode == 0, proc.stderr
    text = (tmp_path / "wireshark" / "imc.lua").read_text()
    assert "Generated by imcgen" in text and 'Proto("imc"' in text
    assert struct.pack("<H", load(EDGE_SPEC).sync)  # the spec's sync, in the file:
    assert f"sync = 0x{load(EDGE_SPEC).sync:04X}," in text


@needs_tshark
def test_display_filter_and_heuristic(tmp_path: Path, home: Path) -> None:
    """`imc.estimatedstate.depth > 2 && imc.src == 0x1e` picks the packets it says, in
    either byte order, on a UDP port no table names (the heuristic dissector)."""
    spec_path = _spec_or_skip("IMC-5.4.31")
    codec = Codec(load(spec_path))
    pcap = tmp_path / "f.pcap"
    with pcap.open("wb") as f:
        w = PcapWriter(f)
        for i, (depth, src, order) in enumerate(
            [(1.0, 30, "little"), (3.0, 30, "big"), (5.5, 30, "little"), (9.0, 31, "big")]
        ):
            m = {"abbrev": "EstimatedState", "src": src, "fields": {"depth": depth}}
            w.frame(i, udp_frame(codec.encode(m, order), "10.0.0.1", "10.0.0.2", 12345, 45678))
    env = dict(os.environ, HOME=str(home), XDG_CONFIG_HOME=str(home / ".config"))
    assert TSHARK is not None
    proc = subprocess.run(
        [
            TSHARK,
            "-n",
            "-r",
            str(pcap),
            "-X",
            f"lua_script:{dissector(spec_path, tmp_path)}",
            "-Y",
            "imc.estimatedstate.depth > 2 && imc.src == 0x1e",
            "-T",
            "fields",
            "-e",
            "frame.number",
            "-e",
            "imc.byte_order",
        ],
        capture_output=True,
        text=True,
        env=env,
        timeout=300,
        check=False,
    )
    assert proc.returncode == 0, proc.stderr
    assert proc.stdout.split() == ["2", "big-endian", "3", "little-endian"]


@needs_tshark
@pytest.mark.parametrize("corpus", list(CORPORA))
def test_tcp_finds_the_framers_packets(corpus: str, tmp_path: Path, home: Path) -> None:
    """Each stream vector (conformance/streams/: garbage, bad CRCs, cut packets, false
    syncs, both orders) as a TCP connection of its own, cut into segments: the
    dissector shows exactly the packets the reference framer finds, in order. A stream
    that ends inside a candidate (`truncated`) may hide the packets after it: the
    dissector waits for the rest of that candidate as a live stream must, so there it
    shows the packets before it."""
    spec_path = _spec_or_skip(corpus)
    folder = ROOT / "conformance" / "streams" / corpus
    if not folder.is_dir():
        pytest.skip(f"no stream vectors for {corpus}")
    streams = []
    for meta_path in sorted(folder.glob("*.json")):
        meta = json.loads(meta_path.read_text())
        data = meta_path.with_suffix(".bin").read_bytes()
        if data:
            streams.append((meta, data))
    assert streams
    pcap = tmp_path / "streams.pcap"
    with pcap.open("wb") as f:
        w = PcapWriter(f)
        for i, (_, data) in enumerate(streams):
            tcp = TcpStream(w, sport=41000 + i, dport=7001)
            for seg in segments(data):
                tcp.send(1700000000 + i, seg)
    root = tshark(pcap, dissector(spec_path, tmp_path), home)
    shown: dict[int, list[tuple[str, str, str]]] = {}
    for packet in root.findall("packet"):
        tcp_proto = next(p for p in packet.findall("proto") if p.get("name") == "tcp")
        sport = next(
            int(str(x.get("show")))
            for x in tcp_proto.iter("field")
            if x.get("name") == "tcp.srcport"
        )
        for proto in imc_protos(packet):
            items = {str(x.get("name")): x for x in children(proto)}
            key = tuple(str(items[n].get("value")) for n in ("imc.sync", "imc.mgid", "imc.crc"))
            shown.setdefault(sport - 41000, []).append(key)  # type: ignore[arg-type]
    for i, (meta, data) in enumerate(streams):
        want = []
        for ev in meta["events"]:
            if ev["kind"] == "packet":
                p = data[ev["offset"] : ev["offset"] + ev["length"]]
                want.append((p[0:2].hex(), p[2:4].hex(), p[-2:].hex()))
        got = shown.get(i, [])
        truncated = any(ev.get("reason") == "truncated" for ev in meta["events"])
        if truncated:
            assert got == want[: len(got)], meta["case"]
        else:
            assert got == want, meta["case"]


@needs_tshark
def test_port_preference(tmp_path: Path, home: Path) -> None:
    """A datagram on a port of no table that does not start with the sync number is
    no IMC; with the port added in the preferences it is, flagged as a bad sync."""
    pcap = tmp_path / "p.pcap"
    data = b"\x12\x34" + bytes(30)
    with pcap.open("wb") as f:
        PcapWriter(f).frame(1, udp_frame(data, "127.0.0.1", "127.0.0.1", 40000, 7777))
    lua = dissector(PROJECT_SPEC, tmp_path)
    assert not imc_protos(tshark(pcap, lua, home).findall("packet")[0])
    env = dict(os.environ, HOME=str(home), XDG_CONFIG_HOME=str(home / ".config"))
    assert TSHARK is not None
    proc = subprocess.run(
        [
            TSHARK,
            "-n",
            "-r",
            str(pcap),
            "-X",
            f"lua_script:{lua}",
            "-o",
            "imc.udp_ports:7777",
            "-T",
            "pdml",
        ],
        capture_output=True,
        env=env,
        timeout=300,
        check=False,
    )
    assert proc.returncode == 0, proc.stderr
    (proto,) = imc_protos(ET.fromstring(proc.stdout).findall("packet")[0])
    assert experts(proto) == {"imc.expert.bad_sync"}
