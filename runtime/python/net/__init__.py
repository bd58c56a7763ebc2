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

The package works with either implementation of the package (pure or compiled) and
with any spec that defines ``Announce`` and ``Heartbeat``; a ``Node`` of a spec
without them raises ``SpecUnsupported``.

The package's modules: ``base`` (DUNE's ports and periods, the errors, the spec's
messages a node needs, service lists, this host's addresses), ``peers`` (``Peer``,
the peer table, ``Received``, ``Stats``, ``Subscription``), ``udp`` (the node's socket
and the discovery socket), ``tcp`` (``TcpLink``) and ``node`` (``Node``, over them);
each imports only those before it (a subscription and a TCP link know their node as a
Protocol of what they need of it). This module gives their public names.
"""

from __future__ import annotations

from .base import (
    ANNOUNCE_PERIOD,
    BROADCAST_ADDRESS,
    CONTACT_TIMEOUT,
    DISCOVERY_PORTS,
    DUNE_TCP_PORT,
    DUNE_UDP_PORT,
    HEARTBEAT_PERIOD,
    MULTICAST_GROUP,
    NEPTUS_UDP_PORT,
    NetError,
    SpecUnsupported,
    check_spec,
    local_addresses,
    message_class,
    parse_services,
)
from .base import RECEIVE_BUFFER as RECEIVE_BUFFER
from .base import log as log
from .node import Node
from .peers import Peer, Received, Stats, Subscription
from .tcp import TcpLink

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
