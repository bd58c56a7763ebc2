"""Writing pcap files: IMC packets as the UDP datagrams or TCP segments that carried
them, over Ethernet and IPv4, in the classic pcap format (microsecond timestamps),
which Wireshark and tshark open with the generated dissector (`--backend wireshark`).

Only the standard library: the frames are built by hand, with correct IPv4, UDP and
TCP checksums.
"""

from __future__ import annotations

import struct
from collections.abc import Iterable
from dataclasses import dataclass, field
from types import TracebackType
from typing import BinaryIO, Self

#: pcap's magic number (microsecond timestamps), its version, and Ethernet's link type
PCAP_MAGIC = 0xA1B2C3D4
PCAP_VERSION = (2, 4)
LINKTYPE_ETHERNET = 1
#: the largest frame a reader is told to expect (the snapshot length)
SNAPLEN = 262144

_ETH_IPV4 = 0x0800
_PROTO_TCP = 6
_PROTO_UDP = 17
#: the largest UDP payload one IPv4 datagram holds (65535 - 20 - 8)
MAX_UDP_PAYLOAD = 65507

TCP_FIN = 0x01
TCP_SYN = 0x02
TCP_PSH = 0x08
TCP_ACK = 0x10


def checksum(data: bytes) -> int:
    """The Internet checksum (RFC 1071): the ones' complement of the ones'-complement
    sum of the 16-bit big-endian words (an odd last byte padded with zero)."""
    if len(data) % 2:
        data += b"\0"
    total: int = sum(struct.unpack(f"!{len(data) // 2}H", data))
    while total >> 16:
        total = (total & 0xFFFF) + (total >> 16)
    return ~total & 0xFFFF


def ipv4_address(text: str) -> bytes:
    """'127.0.0.1' as its 4 bytes; a clear error for anything else."""
    parts = text.split(".")
    if len(parts) != 4 or not all(p.isdigit() and int(p) < 256 for p in parts):
        raise ValueError(f"not an IPv4 address: {text!r}")
    return bytes(int(p) for p in parts)


def _mac(ip: bytes) -> bytes:
    """A locally administered MAC address made from an IPv4 address."""
    return b"\x02\x00" + ip


def _ipv4(src: bytes, dst: bytes, proto: int, payload: bytes, ident: int) -> bytes:
    total = 20 + len(payload)
    if total > 0xFFFF:
        raise ValueError(f"an IPv4 datagram holds at most 65535 bytes, not {total}")
    head = struct.pack(
        "!BBHHHBBH4s4s", 0x45, 0, total, ident & 0xFFFF, 0x4000, 64, proto, 0, src, dst
    )
    return head[:10] + struct.pack("!H", checksum(head)) + head[12:] + payload


def _ethernet(src: bytes, dst: bytes, ip_packet: bytes) -> bytes:
    return _mac(dst) + _mac(src) + struct.pack("!H", _ETH_IPV4) + ip_packet


def udp_frame(payload: bytes, src: str, dst: str, sport: int, dport: int, ident: int = 0) -> bytes:
    """An Ethernet frame of one IPv4 UDP datagram carrying `payload`."""
    if len(payload) > MAX_UDP_PAYLOAD:
        raise ValueError(
            f"a UDP datagram holds at most {MAX_UDP_PAYLOAD} bytes, not {len(payload)}"
        )
    s, d = ipv4_address(src), ipv4_address(dst)
    length = 8 + len(payload)
    pseudo = s + d + struct.pack("!BBH", 0, _PROTO_UDP, length)
    head = struct.pack("!HHHH", sport, dport, length, 0)
    csum = checksum(pseudo + head + payload) or 0xFFFF
    udp = struct.pack("!HHHH", sport, dport, length, csum) + payload
    return _ethernet(s, d, _ipv4(s, d, _PROTO_UDP, udp, ident))


def tcp_frame(
    payload: bytes,
    src: str,
    dst: str,
    sport: int,
    dport: int,
    seq: int,
    ack: int,
    flags: int = TCP_ACK | TCP_PSH,
    ident: int = 0,
) -> bytes:
    """An Ethernet frame of one IPv4 TCP segment carrying `payload`."""
    s, d = ipv4_address(src), ipv4_address(dst)
    head = struct.pack(
        "!HHIIBBHHH", sport, dport, seq & 0xFFFFFFFF, ack & 0xFFFFFFFF, 5 << 4, flags, 65535, 0, 0
    )
    pseudo = s + d + struct.pack("!BBH", 0, _PROTO_TCP, len(head) + len(payload))
    csum = checksum(pseudo + head + payload)
    tcp = head[:16] + struct.pack("!H", csum) + head[18:] + payload
    return _ethernet(s, d, _ipv4(s, d, _PROTO_TCP, tcp, ident))


class PcapWriter:
    """A pcap file being written: `frame(time, data)` adds one frame."""

    def __init__(self, out: BinaryIO) -> None:
        self.out = out
        self.frames = 0
        out.write(
            struct.pack("<IHHiIII", PCAP_MAGIC, *PCAP_VERSION, 0, 0, SNAPLEN, LINKTYPE_ETHERNET)
        )

    def frame(self, time: float, data: bytes) -> None:
        """One frame captured at `time` (seconds since the epoch; a time before 1970
        or past 2106, such as DUNE's unset -1.0, is written as 0)."""
        if not 0 <= time < 2**32:
            time = 0.0
        sec = int(time)
        usec = min(999999, round((time - sec) * 1e6))
        self.out.write(struct.pack("<IIII", sec, usec, len(data), len(data)) + data)
        self.frames += 1

    def __enter__(self) -> Self:
        return self

    def __exit__(
        self,
        kind: type[BaseException] | None,
        value: BaseException | None,
        tb: TracebackType | None,
    ) -> None:
        self.out.flush()


@dataclass
class TcpStream:
    """One direction of a TCP connection written to a pcap: the handshake once, then
    `send(time, data)` for each segment (sequence numbers follow the bytes sent)."""

    pcap: PcapWriter
    src: str = "127.0.0.1"
    dst: str = "127.0.0.1"
    sport: int = 40000
    dport: int = 7001
    seq: int = 1000
    peer_seq: int = 5000
    _open: bool = field(default=False, init=False)

    def _handshake(self, time: float) -> None:
        p = self.pcap
        p.frame(
            time, tcp_frame(b"", self.src, self.dst, self.sport, self.dport, self.seq, 0, TCP_SYN)
        )
        p.frame(
            time,
            tcp_frame(
                b"",
                self.dst,
                self.src,
                self.dport,
                self.sport,
                self.peer_seq,
                self.seq + 1,
                TCP_SYN | TCP_ACK,
            ),
        )
        self.seq += 1
        self.peer_seq += 1
        p.frame(
            time,
            tcp_frame(b"", self.src, self.dst, self.sport, self.dport, self.seq, self.peer_seq),
        )
        self._open = True

    def send(self, time: float, data: bytes) -> None:
        if not self._open:
            self._handshake(time)
        self.pcap.frame(
            time,
            tcp_frame(data, self.src, self.dst, self.sport, self.dport, self.seq, self.peer_seq),
        )
        self.seq += len(data)


def write_udp(
    out: BinaryIO,
    packets: Iterable[tuple[float, bytes]],
    src: str = "127.0.0.1",
    dst: str = "127.0.0.1",
    sport: int = 6002,
    dport: int = 6002,
) -> int:
    """Each (time, packet) as one UDP datagram; returns the frames written."""
    w = PcapWriter(out)
    for i, (time, data) in enumerate(packets):
        w.frame(time, udp_frame(data, src, dst, sport, dport, ident=i))
    return w.frames


def log_to_pcap(
    packets: Iterable[tuple[float, bytes]],
    out: BinaryIO,
    dport: int = 6002,
) -> tuple[int, int]:
    """A log's packets (time, bytes) as UDP datagrams to `dport` on 127.0.0.1, each
    stamped with its own time. A packet longer than one datagram holds (65507
    bytes) is left out. Returns (frames written, packets left out)."""
    w = PcapWriter(out)
    left = 0
    for i, (time, data) in enumerate(packets):
        if len(data) > MAX_UDP_PAYLOAD:
            left += 1
            continue
        w.frame(time, udp_frame(data, "127.0.0.1", "127.0.0.1", dport, dport, ident=i))
    return w.frames, left


__all__ = [
    "MAX_UDP_PAYLOAD",
    "PcapWriter",
    "TcpStream",
    "checksum",
    "log_to_pcap",
    "tcp_frame",
    "udp_frame",
    "write_udp",
]
