"""TCP: a link to a peer, either end, its stream cut into packets by ``imc.Framer``."""

from __future__ import annotations

import asyncio
import contextlib
import logging
from typing import Protocol

from .. import Frame, Framer, Message
from .base import Address, NetError
from .peers import Received, Stats

log = logging.getLogger("imc.net")

#: bytes read from the stream at once
_TCP_CHUNK = 65536


class _LinkNode(Protocol):
    """What a link needs of its node (a ``Node``): the packets it sends made (the
    header filled in), the packets it receives handled, the byte ranges its framer
    skips noted and counted, and its place among the node's links, which it leaves
    once shut."""

    @property
    def stats(self) -> Stats: ...

    @property
    def _links(self) -> set[TcpLink]: ...

    def _encode(self, msg: Message, dst: int | None) -> bytes: ...

    def _on_packet(self, data: bytes, transport: str, address: Address) -> Received | None: ...

    def _note_bad(self, kind: str, detail: str, address: Address) -> None: ...


class TcpLink:
    """A TCP connection to a peer, either end: packets out, the stream in through
    ``imc.Framer`` (bytes between packets are skipped and counted)."""

    def __init__(
        self,
        node: _LinkNode,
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
