"""What the parts of a node share: DUNE's ports, addresses and periods, the errors,
the spec's messages a node needs, service lists and this host's addresses.
"""

from __future__ import annotations

import contextlib
import logging
import socket
import struct
import sys
import urllib.parse

from .. import MESSAGES, SPEC_MD5, SPEC_NAME, SPEC_VERSION, Message

log = logging.getLogger("imc.net")

#: DUNE's UDP port (Transports.UDP)
DUNE_UDP_PORT = 6002
#: the UDP port of Neptus and imcjava
NEPTUS_UDP_PORT = 6001
#: DUNE's TCP server port (Transports.TCP.Server)
DUNE_TCP_PORT = 7001
#: the multicast group of Announce messages
MULTICAST_GROUP = "224.0.75.69"
#: the ports Announce messages are sent to; a node listens on the first one free
DISCOVERY_PORTS = (30100, 30101, 30102, 30103, 30104)
BROADCAST_ADDRESS = "255.255.255.255"
#: seconds between Announce messages
ANNOUNCE_PERIOD = 10.0
#: seconds between Heartbeat messages
HEARTBEAT_PERIOD = 1.0
#: seconds after which a peer not heard from is no longer a contact
CONTACT_TIMEOUT = 30.0
#: the receive buffer a node asks for (the kernel may grant less)
RECEIVE_BUFFER = 4 << 20

_NO_SYSTEM = 0xFFFF
_NO_ENTITY = 0xFF
_HEADER_ATTRS = ("timestamp", "src", "src_ent", "dst", "dst_ent")
_ANNOUNCE_FIELDS = ("sys_name", "sys_type", "services")
_BY_ABBREV: dict[str, type[Message]] = {cls.ABBREV: cls for cls in MESSAGES}
_BY_ID: dict[int, type[Message]] = {cls.ID: cls for cls in MESSAGES}
_BAD_LOG_INTERVAL = 10.0

Address = tuple[str, int]


class NetError(Exception):
    """A request the node cannot carry out: an unknown peer or message, a peer
    without the service asked for, a port that cannot be bound."""


class SpecUnsupported(NetError):
    """The package's spec lacks a message the node needs (Announce, Heartbeat)."""


def check_spec() -> None:
    """Raises ``SpecUnsupported`` unless the package's spec has what a node needs."""
    missing = [a for a in ("Announce", "Heartbeat") if a not in _BY_ABBREV]
    if not missing and "Announce" in _BY_ABBREV:
        fields = {f.attr for f in getattr(_BY_ABBREV["Announce"], "_FIELDS", ())}
        if fields and not fields.issuperset(_ANNOUNCE_FIELDS):
            missing.append("Announce with fields " + ", ".join(_ANNOUNCE_FIELDS))
    if missing:
        raise SpecUnsupported(
            f"imc.net needs the messages Announce and Heartbeat (discovery and contact, as "
            f"DUNE does), and the spec of this imc package ({SPEC_NAME} {SPEC_VERSION}, "
            f"MD5 {SPEC_MD5}) does not define {' and '.join(missing)}: generate the package "
            "from a spec that has them, such as LSTS's IMC 5.4.x"
        )


def message_class(which: str | int | type[Message]) -> type[Message]:
    """The message class of an abbrev (``"EstimatedState"``), an id or a class."""
    if isinstance(which, type):
        return which
    cls = _BY_ID.get(which) if isinstance(which, int) else _BY_ABBREV.get(which)
    if cls is None:
        raise NetError(f"the spec {SPEC_NAME} {SPEC_VERSION} has no message {which!r}")
    return cls


def parse_services(services: str) -> list[tuple[str, str, int]]:
    """The ``imc+udp`` and ``imc+tcp`` services of an Announce's service list, as
    (scheme, host, port), in the order given; other services are left out."""
    out = []
    for item in services.split(";"):
        url = urllib.parse.urlsplit(item.strip())
        if url.scheme not in ("imc+udp", "imc+tcp"):
            continue
        try:
            host, port = url.hostname, url.port
        except ValueError:
            continue
        if host and port:
            out.append((url.scheme, host, port))
    return out


def local_addresses() -> list[str]:
    """The IPv4 addresses of this host's interfaces, loopback only if there is no
    other (the addresses a node announces its services on)."""
    found: list[str] = []
    if sys.platform.startswith("linux"):
        import fcntl

        siocgifaddr = 0x8915
        with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as s:
            for _, name in socket.if_nameindex():
                request = struct.pack("256s", name.encode()[:15])
                try:
                    reply = fcntl.ioctl(s.fileno(), siocgifaddr, request)
                except OSError:
                    continue
                address = socket.inet_ntoa(reply[20:24])
                if address not in found:
                    found.append(address)
    if not found:
        with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as s, contextlib.suppress(OSError):
            s.connect((MULTICAST_GROUP, DISCOVERY_PORTS[0]))  # sends nothing
            address = s.getsockname()[0]
            if address != "0.0.0.0":
                found.append(address)
    others = [a for a in found if not a.startswith("127.")]
    return others or found or ["127.0.0.1"]


def parse_system_type(value: int | str) -> int:
    """A SystemType value, or the value of a SystemType name (CCU, UUV, ...)."""
    if isinstance(value, int):
        return value
    # the package this module is in (imc, unless imported under another name)
    package = sys.modules[__name__.rsplit(".", 2)[0]]
    enum = getattr(package, "SystemType", None)
    member = getattr(enum, value.upper(), None) if enum is not None else None
    if member is None:
        if value.upper() == "CCU":
            return 0
        raise NetError(f"unknown system type {value!r}")
    return int(member)
