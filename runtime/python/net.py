"""Talk to IMC systems (DUNE vehicles, Neptus consoles, ...) over UDP and TCP.

    import asyncio
    import imc.net

    async def main() -> None:
        async with imc.net.Node(0x4001, "my-console") as node:
            vehicle = await node.wait_peer("lauv-xplore-1", timeout=15)
            async for msg in node.subscribe("EstimatedState", src=vehicle.id):
                print(msg.to_json())

    asyncio.run(main())

A ``Node`` is what DUNE expects of a peer: it has a system id and a name, it sends
an ``Announce`` (name, type, position, and its services ``imc+udp://IP:PORT/``,
``imc+tcp://IP:PORT/``) every 10 s to the multicast group 224.0.75.69 and to the
broadcast address, on each discovery port 30100 to 30104, and it sends a
``Heartbeat`` about once a second to every peer heard within the contact timeout
(30 s). DUNE sends its messages only to nodes it has heard within that timeout, so
a node that wants telemetry must do both. The node keeps a table of the peers it
hears (name, id, services, last heard), and sends and receives messages:

- over UDP, one packet per datagram, in either byte order in and the node's own
  byte order out (DUNE listens on 6002, Neptus and imcjava on 6001);
- over TCP, as a byte stream cut into packets by ``imc.Framer``, which skips any
  bytes between packets and resynchronises (DUNE's TCP server is on 7001), both as
  a client (``connect_tcp``, ``send_tcp``) and as a server (``tcp_port``).

Messages reach the program through subscriptions by message type and source, as an
async iterator or through a callback. A packet that does not decode is counted in
``Node.stats`` and logged (logger ``imc.net``), never fatal.

The module works with either implementation of the package (pure or compiled) and
with any spec that defines ``Announce`` and ``Heartbeat``; a ``Node`` of a spec
without them raises ``SpecUnsupported``.
"""

from __future__ import annotations

import asyncio
import collections
import contextlib
import errno
import logging
import socket
import struct
import sys
import time
import urllib.parse
from collections.abc import Callable, Iterable, Sequence
from dataclasses import dataclass, field
from typing import Any, Self

from . import (
    MESSAGES,
    SPEC_MD5,
    SPEC_NAME,
    SPEC_VERSION,
    Frame,
    Framer,
    IMCError,
    Message,
    decode,
    encode,
)

__all__ = [
    "ANNOUNCE_PERIOD",
    "BROADCAST_ADDRESS",
    "CONTACT_TIMEOUT",
    "DISCOVERY_PORTS",
    "DUNE_TCP_PORT",
    "DUNE_UDP_PORT",
    "HEARTBEAT_PERIOD",
    "MULTICAST_GROUP",
    "NEPTUS_UDP_PORT",
    "NetError",
    "Node",
    "Peer",
    "Received",
    "SpecUnsupported",
    "Stats",
    "Subscription",
    "TcpLink",
    "check_spec",
    "local_addresses",
    "message_class",
    "parse_services",
]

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
_TCP_CHUNK = 65536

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


# -- what the node knows ------------------------------------------------------------


@dataclass
class Peer:
    """A system the node has heard: from its Announce (name, type, services,
    position) and from any message with its id as source (last heard, address)."""

    id: int
    name: str = ""
    type: int | None = None
    services: str = ""
    lat: float = 0.0
    lon: float = 0.0
    height: float = 0.0
    #: where its last UDP datagram came from
    address: Address | None = None
    #: time.monotonic() of its last message and of its last Announce
    last_heard: float = 0.0
    last_announce: float | None = None

    @property
    def udp(self) -> list[Address]:
        """Its ``imc+udp`` services, the one on the address it sends from first."""
        return self._endpoints("imc+udp")

    @property
    def tcp(self) -> list[Address]:
        """Its ``imc+tcp`` services, the one on the address it sends from first."""
        return self._endpoints("imc+tcp")

    def _endpoints(self, scheme: str) -> list[Address]:
        found = [(h, p) for s, h, p in parse_services(self.services) if s == scheme]
        source = self.address[0] if self.address else None
        return sorted(found, key=lambda a: a[0] != source)

    def age(self, now: float | None = None) -> float:
        """Seconds since it was last heard."""
        return (time.monotonic() if now is None else now) - self.last_heard

    def describe(self) -> str:
        name = self.name or "?"
        return f"{name} ({self.id} = {self.id:#06x})"


@dataclass(frozen=True, slots=True)
class Received:
    """A message as it arrived: the packet's bytes, how and from where."""

    message: Message
    data: bytes
    #: "udp" or "tcp"
    transport: str
    address: Address
    #: time.time() on arrival
    time: float


@dataclass
class Stats:
    """Counts since the node started."""

    received: int = 0
    sent: int = 0
    #: packets that did not decode, by error kind (``bad_crc``, ``truncated``, ...);
    #: for TCP, byte ranges the framer skipped, by reason (``garbage``, ...)
    bad: collections.Counter[str] = field(default_factory=collections.Counter)
    #: bytes the TCP framer skipped
    skipped_bytes: int = 0
    #: messages a full subscription queue had to drop
    dropped: int = 0
    send_errors: int = 0

    @property
    def bad_total(self) -> int:
        return sum(self.bad.values())


Callback = Callable[[Message, Received], object]
Source = int | str
MessageType = str | int | type[Message]


class Subscription:
    """Messages of some types from some sources, as they arrive.

    ``async for msg in sub`` gives the messages; ``await sub.get()`` the next one as
    ``Received`` (with its bytes, transport and address). With a callback, the node
    calls it for each message instead, in the event loop. ``close()`` ends it (an
    iteration then stops); so does leaving ``with sub:``.
    """

    def __init__(
        self,
        node: Node,
        types: Iterable[MessageType],
        src: Source | Iterable[Source] | None,
        callback: Callback | None,
        maxsize: int,
    ) -> None:
        classes = [message_class(t) for t in types]
        self._ids = frozenset(c.ID for c in classes) or None
        sources = [src] if isinstance(src, (int, str)) else list(src or ())
        self._src_ids = frozenset(s for s in sources if isinstance(s, int))
        self._src_names = frozenset(s for s in sources if isinstance(s, str))
        self._any_src = not sources
        self._node = node
        self._callback = callback
        self._queue: asyncio.Queue[Received | None] = asyncio.Queue(maxsize)
        self.dropped = 0
        self.closed = False

    def matches(self, rec: Received) -> bool:
        msg = rec.message
        if self._ids is not None and msg.ID not in self._ids:
            return False
        if self._any_src or msg.src in self._src_ids:
            return True
        peer = self._node.peers_by_id.get(msg.src)
        return peer is not None and peer.name in self._src_names

    def _deliver(self, rec: Received) -> None:
        if self._callback is not None:
            try:
                self._callback(rec.message, rec)
            except Exception:
                log.exception("a subscription callback failed on %s", rec.message.ABBREV)
            return
        try:
            self._queue.put_nowait(rec)
        except asyncio.QueueFull:
            self.dropped += 1
            self._node.stats.dropped += 1
            if self.dropped == 1:
                log.warning("a subscription's queue is full: messages are dropped")

    async def get(self, timeout: float | None = None) -> Received:
        """The next message; raises StopAsyncIteration once closed, TimeoutError
        after ``timeout`` seconds."""
        if self.closed and self._queue.empty():
            raise StopAsyncIteration
        rec = await asyncio.wait_for(self._queue.get(), timeout)
        if rec is None:
            raise StopAsyncIteration
        return rec

    def __aiter__(self) -> Subscription:
        return self

    async def __anext__(self) -> Message:
        return (await self.get()).message

    def close(self) -> None:
        if self.closed:
            return
        self.closed = True
        self._node._subscriptions.discard(self)
        with contextlib.suppress(asyncio.QueueFull):
            self._queue.put_nowait(None)

    def __enter__(self) -> Self:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()


# -- transports --------------------------------------------------------------------


class _Datagrams(asyncio.DatagramProtocol):
    def __init__(self, node: Node, what: str) -> None:
        self.node = node
        self.what = what

    def datagram_received(self, data: bytes, addr: Any) -> None:
        self.node._on_datagram(data, (str(addr[0]), int(addr[1])))

    def error_received(self, exc: Exception) -> None:
        self.node._on_send_error(exc, self.what)


class TcpLink:
    """A TCP connection to a peer, either end: packets out, the stream in through
    ``imc.Framer`` (bytes between packets are skipped and counted)."""

    def __init__(
        self,
        node: Node,
        reader: asyncio.StreamReader,
        writer: asyncio.StreamWriter,
        server_side: bool,
    ) -> None:
        self.node = node
        self.server_side = server_side
        peer = writer.get_extra_info("peername") or ("?", 0)
        self.remote: Address = (str(peer[0]), int(peer[1]))
        #: the source ids of the messages that came over this link
        self.systems: set[int] = set()
        self._reader = reader
        self._writer = writer
        self._framer = Framer()
        self._task = asyncio.ensure_future(self._read())
        self.closed = False

    async def _read(self) -> None:
        try:
            while True:
                data = await self._reader.read(_TCP_CHUNK)
                if not data:
                    break
                for event in self._framer.feed(data):
                    self._event(event)
            for event in self._framer.finish():
                self._event(event)
        except (ConnectionError, OSError) as e:
            log.info("TCP link %s:%d: %s", *self.remote, e)
        finally:
            self._shut()

    def _event(self, event: object) -> None:
        if isinstance(event, Frame):
            rec = self.node._on_packet(event.data, "tcp", self.remote)
            if rec is not None:
                self.systems.add(rec.message.src)
        else:
            reason = str(getattr(event, "reason", "garbage"))
            length = int(getattr(event, "length", 0))
            self.node._note_bad(reason, f"{length} bytes skipped in the stream", self.remote)
            self.node.stats.skipped_bytes += length

    async def send(self, msg: Message, dst: int | None = None) -> bytes:
        """Encodes ``msg`` (header filled as ``Node.send`` does) and writes it."""
        data = self.node._encode(msg, dst)
        self.write(data)
        await self.drain()
        self.node.stats.sent += 1
        return data

    def write(self, data: bytes) -> None:
        """Writes raw bytes to the stream (for packets encoded elsewhere, or tests)."""
        if self.closed:
            raise NetError(f"the TCP link to {self.remote[0]}:{self.remote[1]} is closed")
        self._writer.write(data)

    async def drain(self) -> None:
        await self._writer.drain()

    def _shut(self) -> None:
        if not self.closed:
            self.closed = True
            self._writer.close()
            self.node._links.discard(self)

    async def close(self) -> None:
        """Closes the connection and waits for its reader to stop."""
        self._shut()
        self._task.cancel()
        with contextlib.suppress(asyncio.CancelledError, ConnectionError, OSError):
            await self._task
        with contextlib.suppress(ConnectionError, OSError):
            await self._writer.wait_closed()


# -- the node -----------------------------------------------------------------------


class Node:
    """An IMC node on the network: announces itself, sends Heartbeat to its
    contacts, keeps a table of peers, sends and receives messages.

    ``system_id`` and ``name`` are its IMC address and system name, ``system_type``
    a SystemType value or name (CCU, UUV, ...), ``position`` its (lat, lon, height)
    in radians and metres for the Announce. The defaults are DUNE's (see the
    module's docstring): UDP on ``port`` (6001, a console's port as in Neptus; trying
    the next ``port_tries - 1`` ports when it is taken; 0 picks any free port),
    messages out in ``byte_order`` from entity ``entity``, Announce every
    ``announce_period`` seconds to ``multicast_group`` and ``broadcast`` on each of
    ``discovery_ports`` (None or () turns a destination off), Heartbeat every
    ``heartbeat_period`` seconds (None: never) to every contact (a peer heard
    within ``contact_timeout`` seconds) that has a UDP address, and to each of the
    static ``destinations``. ``tcp_port`` starts a TCP server there (0: any free
    port); it is announced as ``imc+tcp://``. ``addresses`` are the addresses the
    services are announced on (default: ``host`` if it is one address, else every
    interface's). ``multicast_ttl``, ``multicast_interface`` and ``multicast_loop``
    set the socket options of that name (the default TTL 1 stays on the local
    network; TTL 0 and interface 127.0.0.1 keep announces inside the host).
    ``receive_buffer`` is the UDP receive buffer asked for (the kernel may grant
    less: ``receive_buffer_granted``), ``queue_size`` the messages a subscription
    keeps unread before it drops new ones (counted in ``stats.dropped``).

    Use it as ``async with Node(...) as node:``, or ``await node.start()`` and
    ``await node.close()``.
    """

    def __init__(
        self,
        system_id: int,
        name: str,
        *,
        system_type: int | str = "CCU",
        host: str = "0.0.0.0",
        port: int = NEPTUS_UDP_PORT,
        port_tries: int = 10,
        tcp_port: int | None = None,
        byte_order: str = "little",
        entity: int = _NO_ENTITY,
        announce_period: float | None = ANNOUNCE_PERIOD,
        heartbeat_period: float | None = HEARTBEAT_PERIOD,
        contact_timeout: float = CONTACT_TIMEOUT,
        multicast_group: str | None = MULTICAST_GROUP,
        broadcast: Sequence[str] | None = (BROADCAST_ADDRESS,),
        discovery_ports: Sequence[int] | None = DISCOVERY_PORTS,
        multicast_ttl: int = 1,
        multicast_interface: str | None = None,
        multicast_loop: bool = True,
        addresses: Sequence[str] | None = None,
        destinations: Sequence[Address] = (),
        position: tuple[float, float, float] = (0.0, 0.0, 0.0),
        receive_buffer: int = RECEIVE_BUFFER,
        queue_size: int = 65536,
    ) -> None:
        check_spec()
        if not 0 <= system_id < _NO_SYSTEM:
            raise NetError(f"system id {system_id} is not in 0..{_NO_SYSTEM - 1}")
        if byte_order not in ("little", "big"):
            raise NetError(f"byte order {byte_order!r} is not 'little' or 'big'")
        self.system_id = system_id
        self.name = name
        self.system_type = _system_type(system_type)
        self.host = host
        self.port = port
        self.port_tries = max(1, port_tries)
        self.tcp_port = tcp_port
        self.byte_order = byte_order
        self.entity = entity
        self.announce_period = announce_period
        self.heartbeat_period = heartbeat_period
        self.contact_timeout = contact_timeout
        self.multicast_group = multicast_group
        self.broadcast = tuple(broadcast or ())
        self.discovery_ports = tuple(discovery_ports or ())
        self.multicast_ttl = multicast_ttl
        self.multicast_interface = multicast_interface
        self.multicast_loop = multicast_loop
        self.addresses = list(addresses) if addresses else None
        self.destinations = list(destinations)
        self.position = position
        self.receive_buffer = receive_buffer
        self.queue_size = queue_size
        #: the discovery port this node listens on (None: none was free)
        self.discovery_port: int | None = None
        #: the receive buffer the kernel granted
        self.receive_buffer_granted = 0
        self.stats = Stats()
        self.peers_by_id: dict[int, Peer] = {}
        self._subscriptions: set[Subscription] = set()
        self._links: set[TcpLink] = set()
        self._udp: asyncio.DatagramTransport | None = None
        self._discovery: asyncio.DatagramTransport | None = None
        self._server: asyncio.Server | None = None
        self._tasks: list[asyncio.Task[None]] = []
        self._changed = asyncio.Event()
        self._last_bad_log = -_BAD_LOG_INTERVAL
        self._send_errors_logged: set[tuple[str, int]] = set()
        self._warned_clash = False
        self._started = False

    # -- lifecycle

    async def start(self) -> Node:
        if self._started:
            return self
        self._started = True
        loop = asyncio.get_running_loop()
        try:
            sock = self._udp_socket()
            transport, _ = await loop.create_datagram_endpoint(
                lambda: _Datagrams(self, "udp"), sock=sock
            )
            self._udp = transport
            self.port = sock.getsockname()[1]
            if self.discovery_ports:
                dsock = self._discovery_socket()
                if dsock is not None:
                    transport, _ = await loop.create_datagram_endpoint(
                        lambda: _Datagrams(self, "discovery"), sock=dsock
                    )
                    self._discovery = transport
            if self.tcp_port is not None:
                # IPv4, as UDP (None would also bind IPv6, on another port when 0)
                self._server = await asyncio.start_server(
                    self._accept, self.host or "0.0.0.0", self.tcp_port
                )
                self.tcp_port = self._server.sockets[0].getsockname()[1]
        except BaseException:
            await self.close()
            raise
        if self.announce_period is not None:
            self._tasks.append(
                asyncio.ensure_future(self._every(self.announce_period, self.announce))
            )
        if self.heartbeat_period is not None:
            self._tasks.append(
                asyncio.ensure_future(self._every(self.heartbeat_period, self.heartbeat))
            )
        log.info(
            "node %s (%d) on UDP port %d%s, discovery port %s",
            self.name,
            self.system_id,
            self.port,
            f", TCP port {self.tcp_port}" if self._server else "",
            self.discovery_port,
        )
        return self

    async def close(self) -> None:
        """Stops the timers, closes every socket and link."""
        for task in self._tasks:
            task.cancel()
        for task in self._tasks:
            with contextlib.suppress(asyncio.CancelledError):
                await task
        self._tasks.clear()
        for link in list(self._links):
            await link.close()
        if self._server is not None:
            self._server.close()
            await self._server.wait_closed()
            self._server = None
        for transport in (self._udp, self._discovery):
            if transport is not None:
                transport.close()
        self._udp = self._discovery = None
        for sub in list(self._subscriptions):
            sub.close()

    async def __aenter__(self) -> Self:
        await self.start()
        return self

    async def __aexit__(self, *exc: object) -> None:
        await self.close()

    # -- sockets

    def _udp_socket(self) -> socket.socket:
        sock = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
        try:
            sock.setblocking(False)
            sock.setsockopt(socket.SOL_SOCKET, socket.SO_BROADCAST, 1)
            sock.setsockopt(socket.IPPROTO_IP, socket.IP_MULTICAST_TTL, self.multicast_ttl)
            sock.setsockopt(
                socket.IPPROTO_IP, socket.IP_MULTICAST_LOOP, 1 if self.multicast_loop else 0
            )
            if self.multicast_interface:
                sock.setsockopt(
                    socket.IPPROTO_IP,
                    socket.IP_MULTICAST_IF,
                    socket.inet_aton(self.multicast_interface),
                )
            with contextlib.suppress(OSError):
                sock.setsockopt(socket.SOL_SOCKET, socket.SO_RCVBUF, self.receive_buffer)
                sock.setsockopt(socket.SOL_SOCKET, socket.SO_SNDBUF, self.receive_buffer)
            self.receive_buffer_granted = sock.getsockopt(socket.SOL_SOCKET, socket.SO_RCVBUF)
            tries = 1 if self.port == 0 else self.port_tries
            for port in range(self.port, self.port + tries):
                try:
                    sock.bind((self.host, port))
                    return sock
                except OSError as e:
                    if e.errno != errno.EADDRINUSE or port == self.port + tries - 1:
                        raise NetError(
                            f"cannot bind UDP {self.host}:{port}"
                            + (f" (nor the {tries - 1} ports before it)" if tries > 1 else "")
                            + f": {e.strerror}"
                        ) from None
            raise AssertionError("unreachable")
        except BaseException:
            sock.close()
            raise

    def _discovery_socket(self) -> socket.socket | None:
        for port in self.discovery_ports:
            sock = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
            try:
                sock.bind(("", port))
            except OSError:
                sock.close()
                continue
            sock.setblocking(False)
            if self.multicast_group:
                iface = socket.inet_aton(self.multicast_interface or "0.0.0.0")
                mreq = socket.inet_aton(self.multicast_group) + iface
                try:
                    sock.setsockopt(socket.IPPROTO_IP, socket.IP_ADD_MEMBERSHIP, mreq)
                except OSError as e:
                    log.warning(
                        "cannot join the multicast group %s (%s): only broadcast and direct "
                        "Announces will be heard",
                        self.multicast_group,
                        e.strerror,
                    )
            self.discovery_port = port
            return sock
        log.warning(
            "no discovery port free among %s: Announces of other nodes will not be heard "
            "(only their direct messages)",
            ", ".join(map(str, self.discovery_ports)),
        )
        return None

    @property
    def links(self) -> list[TcpLink]:
        """The open TCP links, either end."""
        return [link for link in self._links if not link.closed]

    async def _accept(self, reader: asyncio.StreamReader, writer: asyncio.StreamWriter) -> None:
        self._links.add(TcpLink(self, reader, writer, server_side=True))

    # -- what the node says about itself

    @property
    def services(self) -> str:
        """The service list of its Announce."""
        if self.addresses:
            hosts = self.addresses
        elif self.host not in ("", "0.0.0.0"):
            hosts = [self.host]
        else:
            hosts = local_addresses()
        items = [f"imc+udp://{h}:{self.port}/" for h in hosts]
        if self._server is not None:
            items += [f"imc+tcp://{h}:{self.tcp_port}/" for h in hosts]
        return ";".join(items)

    def announce_message(self) -> Message:
        msg = _BY_ABBREV["Announce"]()
        values: dict[str, object] = {
            "sys_name": self.name,
            "sys_type": self.system_type,
            "owner": _NO_SYSTEM,
            "lat": self.position[0],
            "lon": self.position[1],
            "height": self.position[2],
            "services": self.services,
        }
        for attr, value in values.items():
            if hasattr(msg, attr):
                setattr(msg, attr, value)
        return msg

    def announce(self) -> None:
        """Sends an Announce to every discovery destination now."""
        data = self._encode(self.announce_message(), None)
        for port in self.discovery_ports:
            if self.multicast_group:
                self.send_bytes(data, (self.multicast_group, port))
            for address in self.broadcast:
                self.send_bytes(data, (address, port))

    def heartbeat(self) -> None:
        """Sends a Heartbeat to every contact with a UDP address and each destination."""
        msg = _BY_ABBREV["Heartbeat"]()
        for peer in self.peers():
            address = self._udp_address(peer)
            if address is not None:
                self.send_bytes(self._encode(msg, peer.id), address)
        for address in self.destinations:
            self.send_bytes(self._encode(msg, None), address)

    async def _every(self, period: float, action: Callable[[], None]) -> None:
        while True:
            try:
                action()
            except Exception:
                log.exception("periodic %s failed", action.__name__)
            await asyncio.sleep(period)

    # -- the peer table

    def peers(self, include_stale: bool = False) -> list[Peer]:
        """The peers heard within the contact timeout (with ``include_stale``, all),
        ordered by id."""
        now = time.monotonic()
        return [
            p
            for _, p in sorted(self.peers_by_id.items())
            if include_stale or p.age(now) <= self.contact_timeout
        ]

    def peer(self, key: Source | Peer) -> Peer | None:
        """The peer of an id or a system name (None if not heard)."""
        if isinstance(key, Peer):
            return key
        if isinstance(key, int):
            return self.peers_by_id.get(key)
        found = [p for p in self.peers_by_id.values() if p.name == key]
        return max(found, key=lambda p: p.last_heard) if found else None

    async def wait_peer(self, key: Source, timeout: float | None = None) -> Peer:
        """The peer of an id or name, waiting until it is heard (by an Announce, for
        a name); TimeoutError after ``timeout`` seconds."""

        async def wait() -> Peer:
            while True:
                changed = self._changed
                peer = self.peer(key)
                if peer is not None and (isinstance(key, int) or peer.services):
                    return peer
                await changed.wait()

        return await asyncio.wait_for(wait(), timeout)

    def _changed_now(self) -> None:
        self._changed.set()
        self._changed = asyncio.Event()

    # -- receiving

    def subscribe(
        self,
        *types: MessageType,
        src: Source | Iterable[Source] | None = None,
        callback: Callback | None = None,
    ) -> Subscription:
        """Messages of these types (abbrevs, ids or classes; none: every type) from
        these sources (system ids or names; None: any). Without a callback, iterate
        the subscription; with one, it is called as ``callback(msg, received)``."""
        sub = Subscription(self, types, src, callback, self.queue_size)
        self._subscriptions.add(sub)
        return sub

    def _on_datagram(self, data: bytes, address: Address) -> None:
        self._on_packet(data, "udp", address)

    def _on_packet(self, data: bytes, transport: str, address: Address) -> Received | None:
        try:
            msg = decode(data)
        except IMCError as e:
            self._note_bad(str(e.kind), str(e), address)
            return None
        except Exception as e:  # noqa: BLE001 (a decoder bug: counted, never fatal)
            self._note_bad("error", f"{type(e).__name__}: {e}", address)
            return None
        rec = Received(msg, bytes(data), transport, address, time.time())
        if msg.ID == _BY_ABBREV["Announce"].ID and not self._on_announce(rec):
            return rec
        self.stats.received += 1
        if msg.src != _NO_SYSTEM and msg.src != self.system_id:
            peer = self.peers_by_id.get(msg.src)
            if peer is None:
                peer = self.peers_by_id[msg.src] = Peer(msg.src)
                self._changed_now()
            peer.last_heard = time.monotonic()
            if transport == "udp":
                peer.address = address
        for sub in list(self._subscriptions):
            if sub.matches(rec):
                sub._deliver(rec)
        return rec

    def _on_announce(self, rec: Received) -> bool:
        """Updates the peer table; False for the node's own Announce (dropped)."""
        msg = rec.message
        name = str(getattr(msg, "sys_name", ""))
        if msg.src == self.system_id:
            if name == self.name:
                return False
            if not self._warned_clash:
                self._warned_clash = True
                log.warning("%s announces this node's own system id %d", name, msg.src)
            return True
        peer = self.peers_by_id.get(msg.src)
        if peer is None:
            peer = self.peers_by_id[msg.src] = Peer(msg.src)
            log.info("new peer %s: %s", name, getattr(msg, "services", ""))
        peer.name = name
        peer.type = int(getattr(msg, "sys_type", 0))
        peer.services = str(getattr(msg, "services", ""))
        peer.lat = float(getattr(msg, "lat", 0.0))
        peer.lon = float(getattr(msg, "lon", 0.0))
        peer.height = float(getattr(msg, "height", 0.0))
        peer.last_announce = time.monotonic()
        self._changed_now()
        return True

    def _note_bad(self, kind: str, detail: str, address: Address) -> None:
        self.stats.bad[kind] += 1
        log.debug("bad packet from %s:%d: %s", address[0], address[1], detail)
        now = time.monotonic()
        if now - self._last_bad_log >= _BAD_LOG_INTERVAL:
            self._last_bad_log = now
            counts = ", ".join(f"{k} {n}" for k, n in sorted(self.stats.bad.items()))
            log.warning(
                "a packet from %s:%d did not decode (%s); so far: %s",
                address[0],
                address[1],
                detail,
                counts,
            )

    def _on_send_error(self, exc: Exception, what: str) -> None:
        self.stats.send_errors += 1
        key = (what, getattr(exc, "errno", 0) or 0)
        level = logging.DEBUG if key in self._send_errors_logged else logging.WARNING
        self._send_errors_logged.add(key)
        log.log(level, "%s socket: %s", what, exc)

    # -- sending

    def _encode(self, msg: Message, dst: int | None) -> bytes:
        """The packet of ``msg``, with the header values left at their defaults
        filled in (timestamp now, src this node, src_ent its entity, dst ``dst``);
        ``msg`` itself is left as it was."""
        saved = [getattr(msg, a) for a in _HEADER_ATTRS]
        try:
            if msg.timestamp == -1.0:
                msg.timestamp = time.time()
            if msg.src == _NO_SYSTEM:
                msg.src = self.system_id
            if msg.src_ent == _NO_ENTITY:
                msg.src_ent = self.entity
            if msg.dst == _NO_SYSTEM and dst is not None:
                msg.dst = dst
            return encode(msg, byte_order=self.byte_order)
        finally:
            for attr, value in zip(_HEADER_ATTRS, saved, strict=True):
                setattr(msg, attr, value)

    def _udp_address(self, peer: Peer) -> Address | None:
        udp = peer.udp
        if udp:
            return udp[0]
        return peer.address

    def _resolve(self, to: Source | Peer | Address) -> tuple[Address, int | None]:
        if isinstance(to, tuple):
            return (str(to[0]), int(to[1])), None
        peer = self.peer(to)
        if peer is None:
            raise NetError(f"no peer {to!r} has been heard")
        address = self._udp_address(peer)
        if address is None:
            raise NetError(f"peer {peer.describe()} has no imc+udp service")
        return address, peer.id

    def send(self, msg: Message, to: Source | Peer | Address) -> bytes:
        """Sends ``msg`` over UDP to a peer (a ``Peer``, an id or a name) or to an
        address (host, port); returns the packet sent. Header values left at their
        defaults are filled in (see ``_encode``)."""
        address, dst = self._resolve(to)
        data = self._encode(msg, dst)
        self.send_bytes(data, address)
        self.stats.sent += 1
        return data

    def send_bytes(self, data: bytes, address: Address) -> None:
        """Sends one datagram as it is (a packet encoded elsewhere, or anything)."""
        if self._udp is None:
            raise NetError("the node is not started")
        self._udp.sendto(data, address)

    async def connect_tcp(self, host: str, port: int = DUNE_TCP_PORT) -> TcpLink:
        """A TCP link to host:port (an open link to it is reused)."""
        for link in self._links:
            if not link.server_side and link.remote == (host, port) and not link.closed:
                return link
        try:
            reader, writer = await asyncio.open_connection(host, port)
        except OSError as e:
            raise NetError(f"cannot connect to {host}:{port} over TCP: {e.strerror or e}") from None
        link = TcpLink(self, reader, writer, server_side=False)
        link.remote = (host, port)
        self._links.add(link)
        return link

    async def send_tcp(self, msg: Message, to: Source | Peer | Address | TcpLink) -> bytes:
        """Sends ``msg`` over TCP: on a link, to an address, or to a peer (over a
        link its messages came in on, else to its ``imc+tcp`` service)."""
        if isinstance(to, TcpLink):
            return await to.send(msg)
        if isinstance(to, tuple):
            link = await self.connect_tcp(str(to[0]), int(to[1]))
            return await link.send(msg)
        peer = self.peer(to)
        if peer is None:
            raise NetError(f"no peer {to!r} has been heard")
        for link in self._links:
            if peer.id in link.systems and not link.closed:
                return await link.send(msg, peer.id)
        tcp = peer.tcp
        if not tcp:
            raise NetError(f"peer {peer.describe()} has no imc+tcp service")
        link = await self.connect_tcp(*tcp[0])
        return await link.send(msg, peer.id)


def _system_type(value: int | str) -> int:
    if isinstance(value, int):
        return value
    enum = getattr(sys.modules[__name__.rpartition(".")[0]], "SystemType", None)
    member = getattr(enum, value.upper(), None) if enum is not None else None
    if member is None:
        if value.upper() == "CCU":
            return 0
        raise NetError(f"unknown system type {value!r}")
    return int(member)
