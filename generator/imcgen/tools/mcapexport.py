"""A log as an MCAP file for Foxglove (the ``mcap`` library: the optional extra ``mcap``).

- a channel per message type and source system, ``/imc/<src as 4 hex digits>/<Abbrev>``
  (the rosbag2 export's topics), and per entity where the log has several,
  ``/imc/<src>/<Abbrev>/<entity label>`` (`Topics`), ``json`` messages whose schema (``jsonschema``
  encoding) is the message's JSON Schema (`imcgen.codegen.backends.jsonschema`,
  self-contained), the payload the message's canonical JSON; log and publish time
  the IMC timestamp (ns; 0 for a negative or non-finite one);
- beside them Foxglove's well-known schemas (`imcgen.tools.foxglove`), so that its map,
  3D and log panels need no setup: ``foxglove.LocationFix`` on ``/imc/<src>/fix``,
  ``foxglove.FrameTransform`` on ``/imc/<src>/tf`` and ``foxglove.PoseInFrame`` on
  ``/imc/<src>/pose`` from each EstimatedState, ``foxglove.Log`` from each LogBookEntry on
  ``/imc/<src>/log``;
- the log's spec as an attachment (``IMC.xml``), its name, version and MD5 as
  metadata (``imc``); chunked, zstd (or lz4, or none).

A log's export (`export_log`) reads its packets, not decoded messages: the payload of
most messages is made from the packet's bytes (`imcgen.tools.canonical`, the same text
as the package's), the file written by imcgen's chunk writer (`imcgen.tools.mcapwrite`,
mcap's record classes), in a forked worker when a core is idle (`default_jobs`).
"""

from __future__ import annotations

import contextlib
import json
import os
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, BinaryIO

from imcgen import __version__, forked
from imcgen.codegen.backends import jsonschema
from imcgen.codegen.layout import Layout
from imcgen.tools.foxglove import MAX_SECONDS, FoxgloveViews, nanoseconds
from imcgen.tools.log.opening import is_log_error
from imcgen.tools.ros import topic


class McapError(Exception):
    """No MCAP to write (a missing library): the message says why."""


def _writer_module() -> Any:
    try:
        import mcap.writer
    except ImportError:
        raise McapError("mcap is not installed: pip install 'imcgen[mcap]'") from None
    return mcap.writer


@dataclass
class Result:
    """What an export wrote: messages per channel (topic)."""

    counts: dict[str, int] = field(default_factory=dict)
    #: packets of the log the package does not decode, left out
    skipped: int = 0

    @property
    def messages(self) -> int:
        return sum(self.counts.values())


def _dumps(obj: Any) -> bytes:
    return json.dumps(obj, separators=(",", ":"), allow_nan=False).encode()


# -- the package's messages as canonical JSON --------------------------------------------


def message_dict(m: Any) -> dict[str, Any]:
    """A package message's canonical JSON as a dict."""
    data: dict[str, Any] = m.to_dict()
    return data


def message_text(m: Any) -> bytes:
    """A package message's canonical JSON text."""
    text: str = m.to_json()
    return text.encode()


#: the messages Foxglove's views are made of (FoxgloveViews): always decoded
VIEWED = frozenset(("EstimatedState", "LogBookEntry"))

#: LSF/IMC header and footer bytes around a payload
_FRAME = 22


def entity_label(label: str) -> str:
    """An entity's label as a topic's last part (letters, digits, - _ . kept)."""
    return "".join(c if c.isalnum() or c in "-_." else "_" for c in label.strip()) or "_"


class Topics:
    """The topic of each (message, source, entity): ``/imc/<src>/<Abbrev>``, and
    ``/imc/<src>/<Abbrev>/<entity>`` for a message a source sends from several
    entities (the entity's EntityInfo label as `entity_label` writes it, else
    ``entity<id>``). ``several``: the (message id, src) pairs known to come from
    several entities (the whole log, for an export; what has been seen so far, for the
    live bridge)."""

    def __init__(self) -> None:
        self.labels: dict[tuple[int, int], str] = {}
        self.several: set[tuple[int, int]] = set()

    def learn(self, data: dict[str, Any]) -> None:
        """An EntityInfo's label (one another entity of the system has already is
        followed by ``_<id>``)."""
        if data.get("abbrev") != "EntityInfo":
            return
        f = data.get("fields", {})
        src, ent = int(data.get("src", 0xFFFF)), int(f.get("id", 0))
        label = entity_label(str(f.get("label", "")))
        taken = {v for (s, e), v in self.labels.items() if s == src and e != ent}
        self.labels[(src, ent)] = label if label not in taken else f"{label}_{ent}"

    def of(self, mgid: int, abbrev: str, src: int, ent: int) -> str:
        if (mgid, src) not in self.several:
            return topic(abbrev, src)
        name = self.labels.get((src, ent)) or f"entity{ent}"
        return f"{topic(abbrev, src)}/{name}"


def entity_sets(reader: Any) -> set[tuple[int, int]]:
    """The (message id, src) pairs of a log (every packet, the filters aside) with
    more than one source entity: from the reader's header columns (``headers()``;
    vectorised with numpy, else one packet at a time). A fault of the log ends the count
    where it is (the export meets it again and says so)."""
    seen: dict[tuple[int, int], int] = {}
    several: set[tuple[int, int]] = set()

    def note(pair: tuple[int, int], ent: int) -> None:
        if seen.setdefault(pair, ent) != ent:
            several.add(pair)

    try:
        for h in reader.headers():
            mgid, src, ent = h["mgid"], h["src"], h["src_ent"]
            if isinstance(mgid, list):  # no numpy: the columns are lists
                for m, s, e in zip(mgid, src, ent, strict=True):
                    note((m, s), e)
                continue
            import numpy as np  # the reader gave numpy columns

            key = (mgid.astype(np.uint64) << 24) | (src.astype(np.uint64) << 8)
            key |= ent.astype(np.uint64)
            for k in np.unique(key).tolist():
                note((k >> 24, (k >> 8) & 0xFFFF), k & 0xFF)
    except Exception as e:
        # a fault of the log (the reader's LogError) ends the count where it is
        if not is_log_error(e):
            raise
    return several


def _decoded_dict(decode: Any, data: bytes) -> dict[str, Any] | None:
    """A packet's canonical dict, or None when the package does not decode it."""
    try:
        return message_dict(decode(data))
    except Exception:  # noqa: BLE001 (the package's IMCError)
        return None


def entity_labels(topics: Topics, reader: Any, decode: Any, info_id: int) -> None:
    """The labels of the log's EntityInfo messages into `topics` (up to a fault of the
    log, which the export meets again and says)."""
    with contextlib.suppress(Exception):
        for p in reader.packets([info_id]):
            data = _decoded_dict(decode, p.data)
            if data is not None:
                topics.learn(data)


def _open_writer(out: BinaryIO, lay: Layout, spec_xml: bytes, compression: str) -> Any:
    """The MCAP writer on `out` (`imcgen.tools.mcapwrite`: mcap's records, the
    messages packed into chunks in one step each), started: the header, the spec's
    metadata, the spec attached."""
    _writer_module()
    from imcgen.tools.mcapwrite import ChunkedWriter

    writer = ChunkedWriter(out, compression)
    writer.start(profile="", library=f"imcgen {__version__}")
    spec = lay.spec
    writer.add_metadata(
        "imc", {"spec_name": spec.name, "spec_version": spec.version, "spec_md5": spec.md5}
    )
    writer.add_attachment(
        create_time=0, log_time=0, name="IMC.xml", media_type="application/xml", data=spec_xml
    )
    return writer


class _Sink:
    """An MCAP file being written: channels registered as they are first used, the
    messages gathered in ``batch`` as (channel, log time, payload) and written by
    ``flush`` (the caller flushes every few thousand). Channel ids are the sink's own
    (1, 2, ...); ``counts`` holds the messages of each."""

    def __init__(self, lay: Layout, result: Result) -> None:
        self.lay = lay
        self.result = result
        self.schemas: dict[str, int] = {}
        self.channels: dict[str, int] = {}
        self.counts: list[int] = [0]
        self.topics: list[str] = [""]
        self.batch: list[tuple[int, int, bytes]] = []

    # what a sink does with its writer, here or in a worker
    def _schema(self, name: str, data: bytes) -> None:
        raise NotImplementedError

    def _channel(self, name: str, schema: int, meta: dict[str, str]) -> None:
        raise NotImplementedError

    def flush(self) -> None:
        raise NotImplementedError

    def close(self) -> None:
        raise NotImplementedError

    def channel(self, name: str, schema_name: str, schema: Any, meta: dict[str, str]) -> int:
        ch = self.channels.get(name)
        if ch is None:
            sid = self.schemas.get(schema_name)
            if sid is None:
                data = schema() if callable(schema) else schema
                sid = self.schemas[schema_name] = len(self.schemas) + 1
                self._schema(schema_name, _dumps(data))
            ch = self.channels[name] = len(self.channels) + 1
            self._channel(name, sid, meta)
            self.counts.append(0)
            self.topics.append(name)
        return ch

    def imc_channel(self, name: str, abbrev: str, src: int, ent: int | None, system: str) -> int:
        meta = {"src": str(src), "system": system, "message": abbrev}
        if ent is not None:
            meta["src_ent"] = str(ent)
        lay = self.lay
        return self.channel(
            name, f"imc.{abbrev}", lambda: jsonschema.message_schema(lay, abbrev), meta
        )

    def put(self, ch: int, ns: int, data: bytes) -> None:
        self.batch.append((ch, ns, data))
        self.counts[ch] += 1

    def views(self, views: FoxgloveViews, data: dict[str, Any], ns: int, system: str) -> None:
        meta = {"src": str(data.get("src", 0xFFFF)), "system": system}
        for xname, sname, schema, payload in views.of(data, ns, system):
            self.put(self.channel(xname, sname, schema, meta), ns, _dumps(payload))

    def finish(self) -> None:
        """Write what is left and the file's summary; the counts into the result."""
        self.flush()
        self.close()
        counts = self.result.counts
        for name, n in zip(self.topics, self.counts, strict=True):
            if n:
                counts[name] = counts.get(name, 0) + n


class _LocalSink(_Sink):
    """A sink whose writer is in this process (its ids are the sink's: both count from
    1 in the same order)."""

    def __init__(
        self, out: BinaryIO, lay: Layout, spec_xml: bytes, compression: str, result: Result
    ) -> None:
        super().__init__(lay, result)
        self.writer = _open_writer(out, lay, spec_xml, compression)

    def _schema(self, name: str, data: bytes) -> None:
        self.writer.register_schema(name=name, encoding="jsonschema", data=data)

    def _channel(self, name: str, schema: int, meta: dict[str, str]) -> None:
        self.flush()  # the messages before it keep their place
        self.writer.register_channel(
            topic=name, message_encoding="json", schema_id=schema, metadata=meta
        )

    def flush(self) -> None:
        self.writer.add_messages(self.batch)
        self.batch.clear()

    def close(self) -> None:
        self.writer.finish()


def _sink_worker(path: str, lay: Layout, spec_xml: bytes, compression: str) -> Any:
    """The body of a forked writer: the ops its parent sends, until "end"."""

    def run(link: Any) -> int:
        with open(path, "wb") as out:
            writer = _open_writer(out, lay, spec_xml, compression)
            while True:
                op = link.recv()
                if op is None or op[0] == "end":
                    break
                if op[0] == "batch":
                    writer.add_messages(op[1])
                elif op[0] == "schema":
                    writer.register_schema(name=op[2], encoding="jsonschema", data=op[3])
                else:
                    _, _, name, sid, meta = op
                    writer.register_channel(
                        topic=name, message_encoding="json", schema_id=sid, metadata=meta
                    )
            writer.finish()
        return 0

    return run


class _ForkedSink(_Sink):
    """A sink whose writer runs in a forked worker (`imcgen.forked`), fed batches over
    a pipe: the writer's work (records, chunks, zstd) on the other core. The pipe is
    bounded, so a slow writer holds the reader back."""

    def __init__(
        self, path: Path, lay: Layout, spec_xml: bytes, compression: str, result: Result
    ) -> None:
        super().__init__(lay, result)
        _writer_module()  # a missing library said here, not in the worker
        self.worker = forked.Worker(_sink_worker(str(path), lay, spec_xml, compression))

    def _schema(self, name: str, data: bytes) -> None:
        self.worker.send(("schema", len(self.schemas), name, data))

    def _channel(self, name: str, schema: int, meta: dict[str, str]) -> None:
        self.flush()
        self.worker.send(("channel", len(self.channels), name, schema, meta))

    def flush(self) -> None:
        if self.batch:
            self.worker.send(("batch", self.batch))
            self.batch = []

    def close(self) -> None:
        self.worker.send(("end",))
        outcome = None
        while True:
            word = self.worker.recv()
            if word is None:
                break
            outcome = word
        if outcome is None:
            raise McapError(f"the MCAP writer {self.worker.why()}")
        self.worker.wait()
        if outcome[0] == "error":
            raise outcome[1]

    def stop(self) -> None:
        self.worker.stop()


def write_log_mcap(
    out: BinaryIO,
    lay: Layout,
    spec_xml: bytes,
    reader: Any,
    decode: Any,
    *,
    compression: str = "zstd",
    result: Result | None = None,
    **kw: Any,
) -> Result:
    """The MCAP of a log's packets into `out` (``reader``: the package's LogReader,
    ``decode``: the package's decoder of the log's spec, whose layout is ``lay``): see
    `_write_log` for the rest, `export_log` for the same on two cores."""
    result = result if result is not None else Result()
    sink = _LocalSink(out, lay, spec_xml, compression, result)
    return _write_log(sink, lay, reader, decode, **kw)


def default_jobs() -> int:
    """2 (the writer forked) when the machine has a core to spare: two cores or more,
    ``fork``, and a load average below the cores less one; else 1. The file is the
    same either way; on a machine whose cores are all busy, the second process only
    adds the pipe's work."""
    cores = os.cpu_count() or 1
    if cores < 2 or not hasattr(os, "fork"):
        return 1
    try:
        load = os.getloadavg()[0]
    except OSError:
        return 2
    return 2 if load < cores - 0.5 else 1


def export_log(
    path: Path,
    lay: Layout,
    spec_xml: bytes,
    reader: Any,
    decode: Any,
    *,
    compression: str = "zstd",
    result: Result | None = None,
    jobs: int | None = None,
    **kw: Any,
) -> Result:
    """`write_log_mcap` into a new file at `path`; with ``jobs`` > 1 (default:
    `default_jobs`) the MCAP writer runs in a forked worker while this process reads
    the log and makes the payloads."""
    result = result if result is not None else Result()
    if jobs is None:
        jobs = default_jobs()
    if jobs > 1:
        path.write_bytes(b"")  # the worker opens it; a folder or a denied path fails here
        forked_sink = _ForkedSink(path, lay, spec_xml, compression, result)
        try:
            return _write_log(forked_sink, lay, reader, decode, **kw)
        except BaseException:
            forked_sink.stop()
            raise
    with path.open("wb") as f:
        return _write_log(
            _LocalSink(f, lay, spec_xml, compression, result), lay, reader, decode, **kw
        )


def _write_log(
    sink: _Sink,
    lay: Layout,
    reader: Any,
    decode: Any,
    *,
    message: Any = None,
    filters: dict[str, Any] | None = None,
    systems: dict[int, str] | None = None,
    progress: Any = None,
) -> Result:
    """The log's packets, the filters as ``reader.packets`` takes them, into `sink`: a
    channel per message type and source, and per entity where the log has several
    (`Topics`). The payload of a fixed-size message of numbers is made from its bytes
    (`imcgen.tools.canonical`), the others' by the package: the same text. A packet the
    package does not decode is left out and counted (``result.skipped``). An error of
    the reader (a cut or corrupt log) is raised after the file is finished with every
    message before it."""
    from imcgen.tools.canonical import Texts

    names = systems or {}
    result = sink.result
    decodable = frozenset(reader.decodable)
    fast = Texts(lay, decodable).text
    topics = Topics()
    topics.several = entity_sets(reader)
    info_id = lay.by_abbrev["EntityInfo"].id if "EntityInfo" in lay.by_abbrev else None
    if topics.several and info_id is not None:
        entity_labels(topics, reader, decode, info_id)
    by_id = {m.id: m.abbrev for m in lay.by_id}
    viewed = frozenset(m.id for m in lay.by_id if m.abbrev in VIEWED)
    views = FoxgloveViews()
    counts = sink.counts
    #: the sink's channel by (message id, src, src_ent); 0: a packet left out
    chans: dict[tuple[int, int, int], int] = {}
    failure: Exception | None = None
    n = 0
    try:
        try:
            put = sink.batch.append
            for p in reader.packets(message, **(filters or {})):
                n += 1
                if not n & 4095:
                    sink.flush()
                    put = sink.batch.append
                    if progress is not None:
                        progress.update(n)
                mgid, data, ts = p.mgid, p.data, p.timestamp
                key = (mgid, p.src, p.src_ent)
                ch = chans.get(key)
                if ch is None:
                    if mgid not in decodable:
                        ch = chans[key] = 0
                    else:
                        abbrev, src, ent = by_id[mgid], p.src, p.src_ent
                        several = (mgid, src) in topics.several
                        ch = chans[key] = sink.imc_channel(
                            topics.of(mgid, abbrev, src, ent),
                            abbrev,
                            src,
                            ent if several else None,
                            names.get(src, f"0x{src:04X}"),
                        )
                        put = sink.batch.append
                if not ch:
                    result.skipped += 1
                    continue
                text = fast(mgid, len(data) - _FRAME, data)
                if text is not None:
                    ns = round(ts * 1e9) if 0.0 < ts < MAX_SECONDS else 0
                    put((ch, ns, text))
                    counts[ch] += 1
                    if mgid in viewed:  # the views' fields from the text: no decode
                        src = p.src
                        sink.views(views, json.loads(text), ns, names.get(src, f"0x{src:04X}"))
                        put = sink.batch.append
                    continue
                try:
                    m = decode(data)
                except Exception:  # noqa: BLE001 (the package's IMCError: left out)
                    result.skipped += 1
                    continue
                ns = nanoseconds(ts)
                sink.put(ch, ns, message_text(m))
                if mgid in viewed:
                    src = p.src
                    sink.views(views, message_dict(m), ns, names.get(src, f"0x{src:04X}"))
                put = sink.batch.append
        except Exception as e:  # noqa: BLE001 (raised again once the file is finished)
            failure = e
    finally:
        sink.finish()
    if failure is not None:
        raise failure
    return result
