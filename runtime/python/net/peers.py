"""What a node knows: the peers it has heard, the messages as they arrive, its counts,
and the subscriptions that hand messages to the program.
"""

from __future__ import annotations

import asyncio
import collections
import contextlib
import logging
import time
from collections.abc import Callable, Iterable
from dataclasses import dataclass, field
from typing import Protocol, Self

from .. import Message
from .base import (
    Address,
    message_class,
    parse_services,
)

log = logging.getLogger("imc.net")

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


class _SubscriptionNode(Protocol):
    """What a subscription needs of its node (a ``Node``): the peers heard (a source
    given by name is matched through them), the counts (of messages dropped) and the
    node's subscriptions (a closed one leaves them)."""

    @property
    def peers_by_id(self) -> dict[int, Peer]: ...

    @property
    def stats(self) -> Stats: ...

    @property
    def _subscriptions(self) -> set[Subscription]: ...


class Subscription:
    """Messages of some types from some sources, as they arrive.

    ``async for msg in sub`` gives the messages; ``await sub.get()`` the next one as
    ``Received`` (with its bytes, transport and address). With a callback, the node
    calls it for each message instead, in the event loop. ``close()`` ends it (an
    iteration then stops); so does leaving ``with sub:``.
    """

    def __init__(
        self,
        node: _SubscriptionNode,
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


class PeerTable:
    """The peers a node has heard, by id: from their Announces (name, type, services,
    position) and from any message they send (last heard, UDP address); and the
    waiting for one to be heard."""

    def __init__(self) -> None:
        self.by_id: dict[int, Peer] = {}
        self._changed = asyncio.Event()

    def heard(self, src: int, transport: str, address: Address) -> None:
        """A message from system ``src`` arrived (over UDP: from ``address``)."""
        peer = self.by_id.get(src)
        if peer is None:
            peer = self.by_id[src] = Peer(src)
            self._changed_now()
        peer.last_heard = time.monotonic()
        if transport == "udp":
            peer.address = address

    def announced(self, msg: Message) -> None:
        """Another system's Announce arrived: its name, type, services and position."""
        name = str(getattr(msg, "sys_name", ""))
        peer = self.by_id.get(msg.src)
        if peer is None:
            peer = self.by_id[msg.src] = Peer(msg.src)
            log.info("new peer %s: %s", name, getattr(msg, "services", ""))
        peer.name = name
        peer.type = int(getattr(msg, "sys_type", 0))
        peer.services = str(getattr(msg, "services", ""))
        peer.lat = float(getattr(msg, "lat", 0.0))
        peer.lon = float(getattr(msg, "lon", 0.0))
        peer.height = float(getattr(msg, "height", 0.0))
        peer.last_announce = time.monotonic()
        self._changed_now()

    def contacts(self, timeout: float, include_stale: bool = False) -> list[Peer]:
        """The peers heard within ``timeout`` seconds (with ``include_stale``, all),
        ordered by id."""
        now = time.monotonic()
        return [p for _, p in sorted(self.by_id.items()) if include_stale or p.age(now) <= timeout]

    def find(self, key: Source | Peer) -> Peer | None:
        """The peer of an id or a system name (None if not heard)."""
        if isinstance(key, Peer):
            return key
        if isinstance(key, int):
            return self.by_id.get(key)
        found = [p for p in self.by_id.values() if p.name == key]
        return max(found, key=lambda p: p.last_heard) if found else None

    async def wait(self, key: Source, timeout: float | None = None) -> Peer:
        """The peer of an id or name, waiting until it is heard (by an Announce, for
        a name); TimeoutError after ``timeout`` seconds."""

        async def wait() -> Peer:
            while True:
                changed = self._changed
                peer = self.find(key)
                if peer is not None and (isinstance(key, int) or peer.services):
                    return peer
                await changed.wait()

        return await asyncio.wait_for(wait(), timeout)

    def _changed_now(self) -> None:
        self._changed.set()
        self._changed = asyncio.Event()
