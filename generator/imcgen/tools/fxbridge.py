"""A live Foxglove bridge: every message an ``imc.net`` node receives, published on a
Foxglove WebSocket server (foxglove-sdk: the optional extra ``foxglove``), on the
channels and with the schemas of the MCAP export (`imcgen.tools.mcapexport`): a channel
per message type and source system, ``/imc/<src as 4 hex digits>/<Abbrev>``, JSON
Schema and canonical JSON, and LocationFix, FrameTransform and Log beside them.

With `allow_send`, a Foxglove client may publish (a panel sending a message): on a
client channel whose topic is ``/imc/send/<system>`` (a name as announced, or an id
such as ``0x001e``), each JSON payload is a canonical message, sent as IMC to that
system by the node. Without it, the server does not offer client publish.

A slow client (one that stops reading): foxglove-sdk keeps what it sends each client
in a queue of its own of ``backlog`` messages (``message_backlog_size``, default 1024)
and drops the oldest when it is full, so the server neither blocks nor grows; other
clients are served as before. The SDK does not tell its caller how many it dropped (its
Python API has no such count), so the bridge cannot report them; what is the bridge's
own is bounded too: at most `MAX_CHANNELS` channels (a message that would need another
is refused and counted), and no queue of its own (each message is handed to the SDK as
it arrives). The bridge counts what it published, what clients sent, and what it refused
(`BridgeStats`).

Channels: as the MCAP export's, ``/imc/<src>/<Abbrev>``, and per entity,
``/imc/<src>/<Abbrev>/<entity label>``, once a source has sent a message type from a
second entity (live, the bridge cannot know it beforehand: the messages before that
stay on the first channel). Labels come from the EntityInfo messages it has seen.
"""

from __future__ import annotations

import asyncio
import json
import threading
from dataclasses import dataclass, field
from typing import Any

from imcgen.codegen.backends import jsonschema
from imcgen.codegen.layout import Layout
from imcgen.tools import foxglove, mcapexport

#: the topic prefix of a client channel whose messages go out as IMC
SEND_PREFIX = "/imc/send/"

#: the most channels the bridge makes (a flood of made-up sources cannot grow it more)
MAX_CHANNELS = 4096

#: foxglove-sdk's default per-client queue (messages)
BACKLOG = 1024


class BridgeError(Exception):
    """No bridge (a missing library, a port taken): the message says why."""


def _foxglove() -> Any:
    try:
        import foxglove
    except ImportError:
        raise BridgeError("foxglove-sdk is not installed: pip install 'imcgen[foxglove]'") from None
    return foxglove


@dataclass
class BridgeStats:
    published: int = 0
    #: messages clients published, sent as IMC
    sent: int = 0
    #: client messages refused, by reason
    refused: dict[str, int] = field(default_factory=dict)

    def refuse(self, reason: str) -> None:
        self.refused[reason] = self.refused.get(reason, 0) + 1


class Bridge:
    """One Foxglove WebSocket server fed by one ``imc.net`` node (`attach`)."""

    def __init__(
        self,
        lay: Layout,
        imc: Any,
        host: str = "127.0.0.1",
        port: int = 8765,
        allow_send: bool = False,
        name: str = "imcgen",
        backlog: int = BACKLOG,
    ) -> None:
        fg = _foxglove()
        self.fg = fg
        self.layout = lay
        self.imc = imc
        self.allow_send = allow_send
        self.stats = BridgeStats()
        self.context = fg.Context()
        self._channels: dict[str, Any] = {}
        self._schemas: dict[str, Any] = {}
        self._client_topics: dict[tuple[int, int], str] = {}
        self._lock = threading.Lock()
        self._views = foxglove.FoxgloveViews()
        self._topics = mcapexport.Topics()
        self._entities: dict[tuple[int, int], int] = {}
        self.backlog = backlog
        self._node: Any = None
        self._loop: asyncio.AbstractEventLoop | None = None
        caps = [fg.Capability.ClientPublish] if allow_send else []
        bridge = self

        class Listener(fg.ServerListener):  # type: ignore[misc,name-defined]
            def on_client_advertise(self, client: Any, channel: Any) -> None:
                bridge.on_client_advertise(client, channel)

            def on_client_unadvertise(self, client: Any, client_channel_id: int) -> None:
                bridge.on_client_unadvertise(client, client_channel_id)

            def on_message_data(self, client: Any, client_channel_id: int, data: bytes) -> None:
                bridge.on_message_data(client, client_channel_id, data)

        try:
            self.server = fg.start_server(
                name=name,
                host=host,
                port=port,
                capabilities=caps,
                server_listener=Listener() if allow_send else None,
                supported_encodings=["json"],
                context=self.context,
                message_backlog_size=backlog,
            )
        except Exception as e:  # noqa: BLE001 (the SDK's error for a port taken, ...)
            raise BridgeError(f"cannot serve Foxglove on {host}:{port}: {e}") from None

    @property
    def port(self) -> int:
        return int(self.server.port)

    def stop(self) -> None:
        self.server.stop()

    def attach(self, node: Any, loop: asyncio.AbstractEventLoop) -> None:
        """Publish every message `node` receives; send clients' messages through it."""
        self._node = node
        self._loop = loop
        node.subscribe(callback=lambda msg, rec: self.publish(mcapexport.message_dict(msg)))

    def _schema(self, name: str, schema: Any) -> Any:
        s = self._schemas.get(name)
        if s is None:
            data = schema() if callable(schema) else schema
            s = self._schemas[name] = self.fg.Schema(
                name=name, encoding="jsonschema", data=json.dumps(data).encode()
            )
        return s

    def _channel(
        self, topic: str, schema_name: str, schema: Any, meta: dict[str, str]
    ) -> Any | None:
        ch = self._channels.get(topic)
        if ch is None:
            if len(self._channels) >= MAX_CHANNELS:
                self.stats.refuse("too many channels")
                return None
            ch = self._channels[topic] = self.fg.Channel(
                topic,
                schema=self._schema(schema_name, schema),
                message_encoding="json",
                context=self.context,
                metadata=meta,
            )
        return ch

    def _system(self, src: int) -> str:
        node = self._node
        peer = node.peer(src) if node is not None else None
        return str(peer.name) if peer is not None and peer.name else f"0x{src:04X}"

    def publish(self, data: dict[str, Any]) -> None:
        """One IMC message (canonical JSON) on its channel, and its Foxglove views."""
        abbrev = data["abbrev"]
        if abbrev not in self.layout.by_abbrev:
            return
        src = int(data.get("src", 0xFFFF))
        ent = int(data.get("src_ent", 0xFF))
        ns = foxglove.nanoseconds(data.get("timestamp"))
        system = self._system(src)
        meta = {"src": str(src), "system": system}
        lay = self.layout
        mgid = lay.by_abbrev[abbrev].id
        topics = self._topics
        topics.learn(data)
        if self._entities.setdefault((mgid, src), ent) != ent:
            topics.several.add((mgid, src))
        several = (mgid, src) in topics.several
        ch = self._channel(
            topics.of(mgid, abbrev, src, ent),
            f"imc.{abbrev}",
            lambda: jsonschema.message_schema(lay, abbrev),
            {**meta, "message": abbrev, **({"src_ent": str(ent)} if several else {})},
        )
        if ch is None:
            return
        ch.log(json.dumps(data, separators=(",", ":"), allow_nan=False), log_time=ns)
        self.stats.published += 1
        for topic, sname, schema, payload in self._views.of(data, ns, system):
            view = self._channel(topic, sname, schema, meta)
            if view is not None:
                view.log(json.dumps(payload, separators=(",", ":"), allow_nan=False), log_time=ns)

    # -- the SDK's ServerListener (called on the SDK's threads) ----------------------

    def on_client_advertise(self, client: Any, channel: Any) -> None:
        with self._lock:
            self._client_topics[(client.id, channel.id)] = channel.topic

    def on_client_unadvertise(self, client: Any, client_channel_id: int) -> None:
        with self._lock:
            self._client_topics.pop((client.id, client_channel_id), None)

    def on_message_data(self, client: Any, client_channel_id: int, data: bytes) -> None:
        with self._lock:
            topic = self._client_topics.get((client.id, client_channel_id))
        if not self.allow_send:
            self.stats.refuse("send not allowed")
            return
        if topic is None or not topic.startswith(SEND_PREFIX):
            self.stats.refuse(f"topic is not {SEND_PREFIX}<system>")
            return
        target: int | str = topic[len(SEND_PREFIX) :]
        try:
            target = int(str(target), 0)
        except ValueError:
            pass
        try:
            msg = self.imc.from_dict(json.loads(data))
        except (ValueError, self.imc.IMCError):
            self.stats.refuse("not a message")
            return
        loop, node = self._loop, self._node
        if loop is None or node is None:
            self.stats.refuse("no node")
            return

        def send() -> None:
            try:
                node.send(msg, target)
                self.stats.sent += 1
            except Exception:  # noqa: BLE001 (an unknown system: counted, never fatal)
                self.stats.refuse("unknown system")

        loop.call_soon_threadsafe(send)
