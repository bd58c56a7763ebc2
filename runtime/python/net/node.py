"""The node: what DUNE expects of a peer (Announce, Heartbeat to its contacts), over
the peer table and the transports.
"""

from __future__ import annotations

import asyncio
import contextlib
import logging
import socket
import time
from collections.abc import Callable, Iterable, Sequence
from typing import Self

from .. import IMCError, Message, decode, encode
from .base import (
    _BAD_LOG_INTERVAL,
    _BY_ABBREV,
    _HEADER_ATTRS,
    _NO_ENTITY,
    _NO_SYSTEM,
    ANNOUNCE_PERIOD,
    BROADCAST_ADDRESS,
    CONTACT_TIMEOUT,
    DISCOVERY_PORTS,
    DUNE_TCP_PORT,
    HEARTBEAT_PERIOD,
    MULTICAST_GROUP,
    NEPTUS_UDP_PORT,
    RECEIVE_BUFFER,
    Address,
    NetError,
    check_spec,
    local_addresses,
    parse_system_type,
)
from .peers import (
    Callback,
    MessageType,
    Peer,
    PeerTable,
    Received,
    Source,
    Stats,
    Subscription,
)
from .tcp import TcpLink
from .udp import Datagrams, discovery_socket, udp_socket

log = logging.getLogger("imc.net")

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
        self.system_type = parse_system_type(system_type)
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
        self._peers = PeerTable()
        #: the peers heard, by id (the peer table's)
        self.peers_by_id: dict[int, Peer] = self._peers.by_id
        self._subscriptions: set[Subscription] = set()
        self._links: set[TcpLink] = set()
        self._udp: asyncio.DatagramTransport | None = None
        self._discovery: asyncio.DatagramTransport | None = None
        self._server: asyncio.Server | None = None
        self._tasks: list[asyncio.Task[None]] = []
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
                lambda: Datagrams(self._on_datagram, self._on_send_error, "udp"), sock=sock
            )
            self._udp = transport
            self.port = sock.getsockname()[1]
            if self.discovery_ports:
                dsock = self._discovery_socket()
                if dsock is not None:
                    transport, _ = await loop.create_datagram_endpoint(
                        lambda: Datagrams(self._on_datagram, self._on_send_error, "discovery"),
                        sock=dsock,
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
        sock, self.receive_buffer_granted = udp_socket(
            self.host,
            self.port,
            self.port_tries,
            multicast_ttl=self.multicast_ttl,
            multicast_loop=self.multicast_loop,
            multicast_interface=self.multicast_interface,
            buffer=self.receive_buffer,
        )
        return sock

    def _discovery_socket(self) -> socket.socket | None:
        found = discovery_socket(
            self.discovery_ports, self.multicast_group, self.multicast_interface
        )
        if found is None:
            return None
        sock, self.discovery_port = found
        return sock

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
        return self._peers.contacts(self.contact_timeout, include_stale)

    def peer(self, key: Source | Peer) -> Peer | None:
        """The peer of an id or a system name (None if not heard)."""
        return self._peers.find(key)

    async def wait_peer(self, key: Source, timeout: float | None = None) -> Peer:
        """The peer of an id or name, waiting until it is heard (by an Announce, for
        a name); TimeoutError after ``timeout`` seconds."""
        return await self._peers.wait(key, timeout)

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
            self._peers.heard(msg.src, transport, address)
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
        self._peers.announced(msg)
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
