"""UDP: the node's socket (messages in and out, its Announces to the multicast group
and the broadcast address) and the discovery socket (the Announces of others, heard
on the first free discovery port, in the multicast group).
"""

from __future__ import annotations

import asyncio
import contextlib
import errno
import logging
import socket
from collections.abc import Callable, Sequence
from typing import Any

from .base import Address, NetError

log = logging.getLogger("imc.net")


class Datagrams(asyncio.DatagramProtocol):
    """The datagrams of one socket handed to the node (``on_datagram``), and its send
    errors (``on_error``, with which socket: ``what``)."""

    def __init__(
        self,
        on_datagram: Callable[[bytes, Address], None],
        on_error: Callable[[Exception, str], None],
        what: str,
    ) -> None:
        self.on_datagram = on_datagram
        self.on_error = on_error
        self.what = what

    def datagram_received(self, data: bytes, addr: Any) -> None:
        self.on_datagram(data, (str(addr[0]), int(addr[1])))

    def error_received(self, exc: Exception) -> None:
        self.on_error(exc, self.what)


def udp_socket(
    host: str,
    port: int,
    tries: int,
    *,
    multicast_ttl: int,
    multicast_loop: bool,
    multicast_interface: str | None,
    buffer: int,
) -> tuple[socket.socket, int]:
    """The node's UDP socket, non-blocking, able to broadcast and to send to the
    multicast group, bound to ``host`` on ``port`` or, when that is taken, on one of
    the next ``tries - 1`` ports (0: any free port); and the receive buffer the kernel
    granted of the ``buffer`` bytes asked for."""
    sock = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    try:
        sock.setblocking(False)
        sock.setsockopt(socket.SOL_SOCKET, socket.SO_BROADCAST, 1)
        sock.setsockopt(socket.IPPROTO_IP, socket.IP_MULTICAST_TTL, multicast_ttl)
        sock.setsockopt(socket.IPPROTO_IP, socket.IP_MULTICAST_LOOP, 1 if multicast_loop else 0)
        if multicast_interface:
            sock.setsockopt(
                socket.IPPROTO_IP,
                socket.IP_MULTICAST_IF,
                socket.inet_aton(multicast_interface),
            )
        with contextlib.suppress(OSError):
            sock.setsockopt(socket.SOL_SOCKET, socket.SO_RCVBUF, buffer)
            sock.setsockopt(socket.SOL_SOCKET, socket.SO_SNDBUF, buffer)
        granted = sock.getsockopt(socket.SOL_SOCKET, socket.SO_RCVBUF)
        tries = 1 if port == 0 else tries
        for candidate in range(port, port + tries):
            try:
                sock.bind((host, candidate))
                return sock, granted
            except OSError as e:
                if e.errno != errno.EADDRINUSE or candidate == port + tries - 1:
                    raise NetError(
                        f"cannot bind UDP {host}:{candidate}"
                        + (f" (nor the {tries - 1} ports before it)" if tries > 1 else "")
                        + f": {e.strerror}"
                    ) from None
        raise AssertionError("unreachable")
    except BaseException:
        sock.close()
        raise


def discovery_socket(
    ports: Sequence[int], multicast_group: str | None, multicast_interface: str | None
) -> tuple[socket.socket, int] | None:
    """A non-blocking socket on the first free port of ``ports``, in the multicast
    group (when one is given and it can be joined), and that port; None (with a
    warning) when every port is taken."""
    for port in ports:
        sock = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
        try:
            sock.bind(("", port))
        except OSError:
            sock.close()
            continue
        sock.setblocking(False)
        if multicast_group:
            iface = socket.inet_aton(multicast_interface or "0.0.0.0")
            mreq = socket.inet_aton(multicast_group) + iface
            try:
                sock.setsockopt(socket.IPPROTO_IP, socket.IP_ADD_MEMBERSHIP, mreq)
            except OSError as e:
                log.warning(
                    "cannot join the multicast group %s (%s): only broadcast and direct "
                    "Announces will be heard",
                    multicast_group,
                    e.strerror,
                )
        return sock, port
    log.warning(
        "no discovery port free among %s: Announces of other nodes will not be heard "
        "(only their direct messages)",
        ", ".join(map(str, ports)),
    )
    return None
