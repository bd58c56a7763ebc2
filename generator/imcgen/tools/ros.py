"""IMC messages as ROS 2 messages and back, without loss, and logs as rosbag2.

The ROS 2 side is the interface package the ``ros2`` backend generates for the spec
(`imcgen.codegen.backends.ros2`: its mapping, names included, is read from there),
held by `rosbags` (pure Python, no ROS install: the optional extra ``ros``) as typed
message classes registered from the generated ``.msg`` texts. The IMC side is the
canonical JSON dict (`ARCHITECTURE.md`) or a message object of the spec's generated
``imc`` package (``to_dict()`` of it).

    conv = RosConverter(Layout(spec), imc)      # imc: the spec's generated package
    ros_msg = conv.to_ros(imc_msg)              # a rosbags message object
    cdr = conv.serialize(ros_msg)               # its CDR bytes, as rosbag2 keeps them
    same = conv.from_ros(conv.deserialize(cdr, conv.type_name("EstimatedState")))

`to_ros` then `from_ros` gives the same canonical message, so the same bytes once
encoded (inline messages of a set or of any type travel as the bytes IMC writes for
them, which the package encodes and decodes).
"""

from __future__ import annotations

import math
import struct
from collections.abc import Iterator
from pathlib import Path
from types import ModuleType
from typing import Any

from imcgen.codegen.backends import ros2
from imcgen.codegen.backends.ros2 import ANY_TYPE, HEADER_TYPE, RosInterface, RosMessage
from imcgen.codegen.layout import Layout
from imcgen.spec.model import HEADER_SIZE, NULL_MESSAGE_ID


class RosError(Exception):
    """A message that cannot be converted (a type the interface does not have, a
    missing library): the message says why."""


def _rosbags() -> Any:
    try:
        import rosbags.typesys
    except ImportError:
        raise RosError("rosbags is not installed: pip install 'imcgen[ros]'") from None
    return rosbags.typesys


def _np() -> Any:
    import numpy

    return numpy


_HEADER = struct.Struct("<HHHdHBHB")
_SPECIAL = {"NaN": math.nan, "Infinity": math.inf, "-Infinity": -math.inf}


def _float_in(v: Any) -> float:
    return _SPECIAL[v] if isinstance(v, str) else float(v)


def _float_out(v: float) -> float | str:
    if math.isnan(v):
        return "NaN"
    if math.isinf(v):
        return "Infinity" if v > 0 else "-Infinity"
    return float(v)


class RosConverter:
    """Conversions between one spec's IMC messages and its ROS 2 messages."""

    def __init__(self, lay: Layout, imc: ModuleType) -> None:
        self.layout = lay
        self.imc = imc
        self.ros: RosInterface = ros2.interface(lay)
        self.msg_texts = {
            name: str(text)
            for rel, text in ros2.render(lay).items()
            if rel.startswith("msg/")
            for name in [rel[4:-4]]
        }
        typesys = _rosbags()
        self.store = typesys.get_typestore(typesys.Stores.EMPTY)
        types: dict[str, Any] = {}
        for name, text in sorted(self.msg_texts.items()):
            types.update(typesys.get_types_from_msg(text, self.type_name(name)))
        self.store.register(types)
        self._classes = {name: self.store.types[self.type_name(name)] for name in self.msg_texts}
        self._id = {m.abbrev: m.id for m in lay.messages}
        self._abbrev = {m.id: m.abbrev for m in lay.messages}
        self._sync = lay.spec.sync

    # -- names ---------------------------------------------------------------------

    def type_name(self, ros_name: str) -> str:
        """``imc_msgs/msg/<ros_name>``, as rosbag2 names a type."""
        return self.ros.type_name(ros_name)

    def type_of(self, abbrev: str) -> str:
        """The ROS 2 type name of an IMC message (by abbrev)."""
        return self.type_name(self.ros.names.messages[abbrev])

    def msgdef(self, abbrev: str) -> str:
        """The message definition rosbag2 keeps for the type of an IMC message."""
        return self.msg_texts[self.ros.names.messages[abbrev]]

    # -- IMC to ROS 2 --------------------------------------------------------------

    def to_ros(self, msg: Any) -> Any:
        """The ROS 2 message (a rosbags object) of an IMC message: its canonical JSON
        dict or a message object of the package (which has ``to_dict``)."""
        data = msg if isinstance(msg, dict) else msg.to_dict()
        return self._to_ros(data, top=True)

    def _rosmsg(self, abbrev: str) -> RosMessage:
        try:
            return self.ros.by_abbrev(abbrev)
        except KeyError:
            raise RosError(f"{abbrev!r} is no message of {self.layout.spec.name}") from None

    def _bytes(self, data: bytes) -> Any:
        return _np().frombuffer(data, dtype=_np().uint8)

    def _to_ros(self, data: dict[str, Any], top: bool) -> Any:
        m = self._rosmsg(data["abbrev"])
        header = self._classes[HEADER_TYPE](
            timestamp=_float_in(data.get("timestamp", -1.0)) if top else -1.0,
            src=int(data.get("src", 0xFFFF)) if top else 0xFFFF,
            src_ent=int(data.get("src_ent", 0xFF)) if top else 0xFF,
            dst=int(data.get("dst", 0xFFFF)) if top else 0xFFFF,
            dst_ent=int(data.get("dst_ent", 0xFF)) if top else 0xFF,
            extra=self._bytes(bytes.fromhex(data.get("extra", "")) if top else b""),
        )
        values: dict[str, Any] = {"header": header}
        fields = data.get("fields", {})
        np = _np()
        for rf in m.fields:
            f = rf.layout
            if f is None:
                continue
            v = fields.get(f.abbrev)
            if rf.kind == "value":
                if v is None:
                    v = 0
                values[rf.name] = _float_in(v) if f.wire.is_float else int(v)
            elif rf.kind == "text":
                values[rf.name] = self._bytes((v or "").encode("latin-1"))
            elif rf.kind == "bytes":
                values[rf.name] = self._bytes(bytes.fromhex(v or ""))
            elif rf.kind == "optional":
                values[rf.name] = [] if v is None else [self._to_ros(v, top=False)]
            elif rf.kind == "array":
                items = v or []
                values[rf.name] = [self._to_ros(x, top=False) for x in items if x is not None]
                nulls = [i for i, x in enumerate(items) if x is None]
                assert rf.nulls is not None
                values[rf.nulls] = np.array(nulls, dtype=np.uint16)
            elif rf.kind == "any":
                values[rf.name] = self._any(v)
            else:
                values[rf.name] = [self._any(x) for x in (v or [])]
        return self._classes[m.name](**values)

    def _any(self, inline: dict[str, Any] | None) -> Any:
        cls = self._classes[ANY_TYPE]
        if inline is None:
            return cls(mgid=NULL_MESSAGE_ID, data=self._bytes(b""))
        packet = self.imc.encode(self.imc.from_dict(inline))
        return cls(mgid=self._id[inline["abbrev"]], data=self._bytes(packet[HEADER_SIZE:-2]))

    # -- ROS 2 to IMC --------------------------------------------------------------

    def from_ros(self, obj: Any) -> dict[str, Any]:
        """The canonical JSON dict of a ROS 2 message of this interface."""
        return self._from_ros(obj, top=True)

    def _from_ros(self, obj: Any, top: bool) -> dict[str, Any]:
        name = obj.__msgtype__.rpartition("/")[2]
        try:
            m = self.ros.by_name(name)
        except KeyError:
            raise RosError(f"{obj.__msgtype__} is no message of {self.ros.package}") from None
        out: dict[str, Any] = {"abbrev": m.abbrev}
        h = obj.header
        if top:
            out.update(
                timestamp=_float_out(float(h.timestamp)),
                src=int(h.src),
                src_ent=int(h.src_ent),
                dst=int(h.dst),
                dst_ent=int(h.dst_ent),
            )
        fields: dict[str, Any] = {}
        for rf in m.fields:
            f = rf.layout
            if f is None:
                continue
            v = getattr(obj, rf.name)
            if rf.kind == "value":
                fields[f.abbrev] = _float_out(float(v)) if f.wire.is_float else int(v)
            elif rf.kind == "text":
                fields[f.abbrev] = bytes(v).decode("latin-1")
            elif rf.kind == "bytes":
                fields[f.abbrev] = bytes(v).hex()
            elif rf.kind == "optional":
                fields[f.abbrev] = self._from_ros(v[0], top=False) if len(v) else None
            elif rf.kind == "array":
                assert rf.nulls is not None
                nulls = {int(i) for i in getattr(obj, rf.nulls)}
                real = iter(v)
                items: list[dict[str, Any] | None] = []
                for i in range(len(v) + len(nulls)):
                    items.append(None if i in nulls else self._from_ros(next(real), top=False))
                fields[f.abbrev] = items
            elif rf.kind == "any":
                fields[f.abbrev] = self._inline(v)
            else:
                fields[f.abbrev] = [self._inline(x) for x in v]
        out["fields"] = fields
        extra = bytes(h.extra)
        if top and extra:
            out["extra"] = extra.hex()
        return out

    def _inline(self, any_msg: Any) -> dict[str, Any] | None:
        mgid = int(any_msg.mgid)
        data = bytes(any_msg.data)
        if mgid == NULL_MESSAGE_ID:
            if data:
                raise RosError(f"an ImcAny of id {NULL_MESSAGE_ID} (null) holds {len(data)} bytes")
            return None
        if mgid not in self._abbrev:
            raise RosError(f"an ImcAny holds id {mgid}, no message of {self.layout.spec.name}")
        head = _HEADER.pack(self._sync, mgid, len(data), -1.0, 0xFFFF, 0xFF, 0xFFFF, 0xFF)
        body = head + data
        packet = body + struct.pack("<H", self.imc.crc16(body))
        try:
            inner = self.imc.decode(packet, strict=True).to_dict()
        except self.imc.IMCError as e:
            raise RosError(f"an ImcAny of id {mgid} does not decode: {e}") from None
        return {"abbrev": inner["abbrev"], "fields": inner["fields"]}

    # -- CDR -----------------------------------------------------------------------

    def serialize(self, obj: Any) -> bytes:
        """A ROS 2 message's CDR bytes (little-endian), as rosbag2 keeps them."""
        return bytes(self.store.serialize_cdr(obj, obj.__msgtype__))

    def deserialize(self, data: bytes, type_name: str) -> Any:
        return self.store.deserialize_cdr(data, type_name)


def topic(abbrev: str, src: int) -> str:
    """The rosbag2 topic of a message type from one source system:
    ``/imc/<src as 4 hex digits>/<abbrev>``."""
    return f"/imc/{src:04x}/{abbrev}"


def write_rosbag(
    out: Path,
    conv: RosConverter,
    messages: Iterator[Any],
    storage: str = "mcap",
) -> dict[str, int]:
    """A rosbag2 folder `out` (a new one) of IMC messages (canonical dicts or the
    package's objects): a topic per message type and source system (`topic`), each
    message's log time its IMC timestamp (in ns; 0 for a negative one), CDR. Returns
    the count per topic. An error of `messages` (a cut or corrupt log) is raised
    after the bag is closed with every message before it."""
    from rosbags.rosbag2 import StoragePlugin, Writer

    plugin = {"mcap": StoragePlugin.MCAP, "sqlite3": StoragePlugin.SQLITE3}[storage]
    counts: dict[str, int] = {}
    conns: dict[str, Any] = {}
    failure: Exception | None = None
    with Writer(out, version=8, storage_plugin=plugin) as writer:
        while True:
            try:
                msg = next(messages)
            except StopIteration:
                break
            except Exception as e:  # noqa: BLE001 (raised again once the bag is closed)
                failure = e
                break
            data = msg if isinstance(msg, dict) else msg.to_dict()
            name = topic(data["abbrev"], int(data.get("src", 0xFFFF)))
            conn = conns.get(name)
            if conn is None:
                conn = conns[name] = writer.add_connection(
                    name, conv.type_of(data["abbrev"]), typestore=conv.store
                )
            ros_msg = conv.to_ros(data)
            stamp = _float_in(data.get("timestamp", 0.0))
            ns = int(stamp * 1e9) if math.isfinite(stamp) and stamp > 0 else 0
            writer.write(conn, ns, conv.serialize(ros_msg))
            counts[name] = counts.get(name, 0) + 1
    if failure is not None:
        raise failure
    return counts


def read_rosbag(path: Path, conv: RosConverter) -> Iterator[tuple[str, dict[str, Any]]]:
    """The messages of a rosbag2 `write_rosbag` wrote: (topic, canonical dict), in
    the bag's order."""
    from rosbags.rosbag2 import Reader

    with Reader(path) as reader:
        for conn, _, raw in reader.messages():
            yield conn.topic, conv.from_ros(conv.deserialize(raw, conn.msgtype))
