"""imcgen.tools.pcap and `imcgen log pcap`: pcap files that tshark reads, with correct
checksums, a log's packets at their own times, shown by the generated dissector."""

from __future__ import annotations

import gzip
import os
import re
import shutil
import struct
import subprocess
import sys
import xml.etree.ElementTree as ET
from pathlib import Path

import pytest
from conftest import PROJECT_SPEC, ROOT, SHARED
from imcgen.codegen.backends import wireshark
from imcgen.codegen.layout import layout
from imcgen.spec import load
from imcgen.tools.pcap import PcapWriter, TcpStream, checksum, udp_frame

TSHARK = shutil.which("tshark")
IDLE = SHARED / "logs" / "lauv-xplore-1" / "20261217" / "082353"


def test_checksum_of_a_frame_with_its_checksum_is_zero() -> None:
    frame = udp_frame(b"\x54\xfe" + bytes(23), "10.0.0.1", "10.0.0.2", 6001, 6002)
    ip = frame[14:34]
    assert checksum(ip) == 0
    udp = frame[34:]
    pseudo = ip[12:20] + struct.pack("!BBH", 0, 17, len(udp))
    assert checksum(pseudo + udp) == 0
    with pytest.raises(ValueError, match="IPv4 address"):
        udp_frame(b"", "10.0.0", "10.0.0.2", 1, 2)
    with pytest.raises(ValueError, match="at most 65507"):
        udp_frame(bytes(65508), "10.0.0.1", "10.0.0.2", 1, 2)


def pcap_frames(path: Path) -> int:
    """The frames of a pcap file, counted by walking its records."""
    data = path.read_bytes()
    assert struct.unpack("<I", data[:4])[0] == 0xA1B2C3D4
    at, count = 24, 0
    while at < len(data):
        length = struct.unpack("<I", data[at + 8 : at + 12])[0]
        at += 16 + length
        count += 1
    assert at == len(data)
    return count


def _tshark(pcap: Path, home: Path, *args: str) -> str:
    assert TSHARK is not None
    env = dict(os.environ, HOME=str(home), XDG_CONFIG_HOME=str(home / ".config"))
    proc = subprocess.run(
        [TSHARK, "-n", "-r", str(pcap), *args],
        capture_output=True,
        text=True,
        env=env,
        timeout=300,
        check=False,
    )
    assert proc.returncode == 0, proc.stderr
    return proc.stdout


@pytest.mark.skipif(TSHARK is None, reason="tshark is not installed (scripts/setup)")
def test_tshark_checks_our_checksums(tmp_path: Path) -> None:
    pcap = tmp_path / "c.pcap"
    with pcap.open("wb") as f:
        w = PcapWriter(f)
        w.frame(1.25, udp_frame(b"hello", "127.0.0.1", "127.0.0.2", 1234, 5678))
        tcp = TcpStream(w, dport=7001)
        tcp.send(2.5, b"abc")
        tcp.send(2.5, b"defg")
    out = _tshark(
        pcap,
        tmp_path,
        "-o",
        "ip.check_checksum:TRUE",
        "-o",
        "udp.check_checksum:TRUE",
        "-o",
        "tcp.check_checksum:TRUE",
        "-T",
        "fields",
        "-e",
        "frame.time_epoch",
        "-e",
        "ip.checksum.status",
        "-e",
        "udp.checksum.status",
        "-e",
        "tcp.checksum.status",
        "-e",
        "tcp.len",
    )
    rows = [line.split("\t") for line in out.splitlines()]
    assert len(rows) == 6  # a datagram, the handshake, two segments
    assert float(rows[0][0]) == 1.25
    good = "1"  # Wireshark's checksum status: 0 bad, 1 good, 2 unverified
    assert all(row[1] == good for row in rows)
    assert rows[0][2] == good and all(r[3] == good for r in rows[1:])
    assert [r[4] for r in rows[1:]] == ["0", "0", "0", "3", "4"]


@pytest.mark.skipif(TSHARK is None, reason="tshark is not installed (scripts/setup)")
@pytest.mark.skipif(not IDLE.exists(), reason="the shared logs are not there")
def test_log_pcap_opens_in_wireshark(tmp_path: Path) -> None:
    out = tmp_path / "log.pcap"
    env = dict(os.environ, PYTHONPATH=str(ROOT / "generator"))
    proc = subprocess.run(
        [sys.executable, "-m", "imcgen", "log", "pcap", str(IDLE), "-o", str(out)],
        capture_output=True,
        text=True,
        env=env,
        timeout=300,
        check=False,
    )
    assert proc.returncode == 0, proc.stderr
    found = re.search(r"(\d+) packet\(s\) written", proc.stderr)
    assert found, proc.stderr
    written = int(found.group(1))
    assert written > 0
    spec_xml = tmp_path / "IMC.xml"
    spec_xml.write_bytes(gzip.decompress((IDLE / "IMC.xml.gz").read_bytes()))
    lua = tmp_path / "imc.lua"
    text = wireshark.render(layout(load(spec_xml)))["imc.lua"]
    assert isinstance(text, str)
    lua.write_text(text)
    assert pcap_frames(out) == written
    # the first 200 frames through the dissector (the whole log takes minutes)
    root = ET.fromstring(
        _tshark(out, tmp_path, "-c", "200", "-X", f"lua_script:{lua}", "-T", "pdml")
    )
    packets = root.findall("packet")
    assert len(packets) == min(200, written)
    for packet in packets:
        protos = [p for p in packet.findall("proto") if p.get("name") == "imc"]
        assert len(protos) == 1
        fields = {f.get("name"): f for f in protos[0].iter("field")}
        assert fields["imc.crc.good"].get("show") == "1"
        stamp = float(str(fields["imc.timestamp"].get("show")))
        frame_time = next(
            float(str(f.get("value")))
            for p in packet.findall("proto")
            if p.get("name") == "geninfo"
            for f in p.findall("field")
            if f.get("name") == "timestamp"
        )
        assert abs(frame_time - stamp) < 1e-5 or stamp < 0


def test_log_pcap_bad_port(tmp_path: Path) -> None:
    proc = subprocess.run(
        [
            sys.executable,
            "-m",
            "imcgen",
            "log",
            "pcap",
            str(PROJECT_SPEC),
            "-o",
            str(tmp_path / "x.pcap"),
            "--port",
            "0",
        ],
        capture_output=True,
        text=True,
        check=False,
        env=dict(os.environ, PYTHONPATH=str(ROOT / "generator")),
    )
    assert proc.returncode == 2 and "--port" in proc.stderr and proc.stderr.count("\n") == 1
