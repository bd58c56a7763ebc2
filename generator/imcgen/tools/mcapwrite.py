"""An MCAP writer for many small messages (the log export's): each message record
packed into the open chunk with one ``struct.pack`` and two appends, where ``mcap``'s
own Writer spends a dozen calls on it (a record object, its fields one by one, the
statistics, the chunk's index). Everything else is ``mcap``'s record classes
(``mcap.records``: the header, schemas, channels, metadata, attachments, chunks,
message indexes, the summary and the footer), laid out as its Writer lays them out:
chunks of about 1 MiB (zstd, lz4 or none), each followed by its message indexes, the
schemas and channels in the chunk where they are first used and repeated in the
summary, with the statistics, the chunk, attachment and metadata indexes and the
summary offsets; CRCs of each chunk's records and of the summary.

MCAP's Message record: opcode 0x05, the record's length (u64), channel id (u16),
sequence (u32), log time (u64), publish time (u64), then the payload.
"""

from __future__ import annotations

import importlib
import struct
import zlib
from collections.abc import Callable, Iterable
from typing import Any, BinaryIO

#: MCAP's magic, at both ends of the file
MAGIC = b"\x89MCAP0\r\n"
_MESSAGE = struct.Struct("<BQHIQQ")
_MESSAGE_OP = 0x05
#: the bytes a Message record takes besides its payload, after the opcode and length
_MESSAGE_FIELDS = 2 + 4 + 8 + 8
CHUNK_SIZE = 1024 * 1024


def _mcap() -> Any:
    import mcap.data_stream
    import mcap.records

    return mcap


def _message_index(channel: int, records: list[tuple[int, int]]) -> bytes:
    """A MessageIndex record (opcode 0x07): the channel (u16), then its (log time,
    offset in the chunk's records) pairs as an array (u32 byte length, u64 pairs)."""
    n = len(records)
    flat = [v for pair in records for v in pair]
    return struct.pack(f"<BQHI{2 * n}Q", 0x07, 2 + 4 + 16 * n, channel, 16 * n, *flat)


class ChunkedWriter:
    """An MCAP file written to `out` (``start`` first, ``finish`` last)."""

    def __init__(self, out: BinaryIO, compression: str = "zstd", chunk_size: int = CHUNK_SIZE):
        m = _mcap()
        self.rec = m.records
        self.RecordBuilder = m.data_stream.RecordBuilder
        self.out = out
        self.chunk_size = chunk_size
        self._compress: Callable[[bytes], bytes] | None = None
        self.compression = ""
        if compression == "zstd":
            import zstandard

            self.compression, self._compress = "zstd", zstandard.ZstdCompressor().compress
        elif compression == "lz4":
            self.compression = "lz4"
            self._compress = importlib.import_module("lz4.frame").compress
        self.pos = 0
        self.schemas: dict[int, Any] = {}
        self.channels: dict[int, Any] = {}
        self.chunk_indexes: list[Any] = []
        self.attachment_indexes: list[Any] = []
        self.metadata_indexes: list[Any] = []
        self.channel_counts: dict[int, int] = {}
        self.message_count = 0
        self.start_time: int | None = None
        self.end_time = 0
        self.attachments = 0
        self.metadata = 0
        self.chunks = 0
        self._new_chunk()

    # -- the file ---------------------------------------------------------------------

    def _write(self, data: bytes) -> None:
        self.out.write(data)
        self.pos += len(data)

    def _record(self, record: Any) -> bytes:
        b = self.RecordBuilder()
        record.write(b)
        return bytes(b.end())

    def start(self, profile: str = "", library: str = "") -> None:
        self._write(MAGIC)
        self._write(self._record(self.rec.Header(profile=profile, library=library)))

    def add_metadata(self, name: str, data: dict[str, str]) -> None:
        record = self._record(self.rec.Metadata(name=name, metadata=data))
        self.metadata_indexes.append(
            self.rec.MetadataIndex(offset=self.pos, length=len(record), name=name)
        )
        self._write(record)
        self.metadata += 1

    def add_attachment(
        self, create_time: int, log_time: int, name: str, media_type: str, data: bytes
    ) -> None:
        record = self._record(
            self.rec.Attachment(
                create_time=create_time,
                log_time=log_time,
                name=name,
                media_type=media_type,
                data=data,
            )
        )
        self.attachment_indexes.append(
            self.rec.AttachmentIndex(
                offset=self.pos,
                length=len(record),
                create_time=create_time,
                log_time=log_time,
                data_size=len(data),
                name=name,
                media_type=media_type,
            )
        )
        self._write(record)
        self.attachments += 1

    # -- schemas, channels, messages ---------------------------------------------------

    def register_schema(self, name: str, encoding: str, data: bytes) -> int:
        sid = len(self.schemas) + 1
        schema = self.schemas[sid] = self.rec.Schema(
            id=sid, data=data, encoding=encoding, name=name
        )
        self._in_chunk(self._record(schema))
        return sid

    def register_channel(
        self, topic: str, message_encoding: str, schema_id: int, metadata: dict[str, str]
    ) -> int:
        cid = len(self.channels) + 1
        channel = self.channels[cid] = self.rec.Channel(
            id=cid,
            topic=topic,
            message_encoding=message_encoding,
            schema_id=schema_id,
            metadata=metadata,
        )
        self._in_chunk(self._record(channel))
        self.channel_counts[cid] = 0
        return cid

    def _new_chunk(self) -> None:
        self.parts: list[bytes] = []
        self.size = 0
        self.index: dict[int, list[tuple[int, int]]] = {}
        self.chunk_start: int | None = None
        self.chunk_end = 0

    def _in_chunk(self, record: bytes) -> None:
        self.parts.append(record)
        self.size += len(record)

    def add_messages(self, messages: Iterable[tuple[int, int, bytes]]) -> None:
        """(channel id, log time = publish time, payload) each, sequence 0."""
        parts, index, pack = self.parts, self.index, _MESSAGE.pack
        size, counts = self.size, self.channel_counts
        lo, hi = self.chunk_start, self.chunk_end
        n = 0
        for ch, ns, data in messages:
            at = index.get(ch)
            if at is None:
                at = index[ch] = []
            at.append((ns, size))
            parts.append(pack(_MESSAGE_OP, _MESSAGE_FIELDS + len(data), ch, 0, ns, ns))
            parts.append(data)
            size += 31 + len(data)
            counts[ch] += 1
            n += 1
            if lo is None or ns < lo:
                lo = ns
            if ns > hi:  # noqa: PLR1730 (a call a message costs more)
                hi = ns
            if size > self.chunk_size:
                self.size, self.chunk_start, self.chunk_end = size, lo, hi
                self.message_count += n
                n = 0
                self._finish_chunk()
                parts, index, size = self.parts, self.index, 0
                lo, hi = None, 0
        self.size, self.chunk_start, self.chunk_end = size, lo, hi
        self.message_count += n

    def _finish_chunk(self) -> None:
        if self.chunk_start is None:  # no message in it: its schemas and channels wait
            return
        rec = self.rec
        data = b"".join(self.parts)
        packed = self._compress(data) if self._compress is not None else data
        start, end = self.chunk_start, self.chunk_end
        self.start_time = start if self.start_time is None else min(self.start_time, start)
        self.end_time = max(self.end_time, end)
        chunk = self._record(
            rec.Chunk(
                compression=self.compression,
                data=packed,
                message_start_time=start,
                message_end_time=end,
                uncompressed_crc=zlib.crc32(data),
                uncompressed_size=len(data),
            )
        )
        chunk_at = self.pos
        self._write(chunk)
        offsets: dict[int, int] = {}
        indexes = []
        at = self.pos
        for ch, records in self.index.items():
            record = _message_index(ch, records)
            offsets[ch] = at
            at += len(record)
            indexes.append(record)
        self._write(b"".join(indexes))
        self.chunk_indexes.append(
            rec.ChunkIndex(
                message_start_time=start,
                message_end_time=end,
                chunk_start_offset=chunk_at,
                chunk_length=len(chunk),
                message_index_offsets=offsets,
                message_index_length=at - chunk_at - len(chunk),
                compression=self.compression,
                compressed_size=len(packed),
                uncompressed_size=len(data),
            )
        )
        self.chunks += 1
        self._new_chunk()

    def finish(self) -> None:
        """The last chunk, the data end, the summary and the footer."""
        rec = self.rec
        self._finish_chunk()
        self._write(self._record(rec.DataEnd(data_section_crc=0)))
        summary_start = self.pos
        groups: list[tuple[int, list[bytes]]] = [
            (0x03, [self._record(s) for s in self.schemas.values()]),
            (0x04, [self._record(c) for c in self.channels.values()]),
            (
                0x0B,
                [
                    self._record(
                        rec.Statistics(
                            attachment_count=self.attachments,
                            channel_count=len(self.channels),
                            channel_message_counts=dict(self.channel_counts),
                            chunk_count=self.chunks,
                            message_count=self.message_count,
                            message_end_time=self.end_time,
                            message_start_time=self.start_time or 0,
                            metadata_count=self.metadata,
                            schema_count=len(self.schemas),
                        )
                    )
                ],
            ),
            (0x08, [self._record(i) for i in self.chunk_indexes]),
            (0x0A, [self._record(i) for i in self.attachment_indexes]),
            (0x0D, [self._record(i) for i in self.metadata_indexes]),
        ]
        summary: list[bytes] = []
        offsets: list[bytes] = []
        at = summary_start
        for opcode, records in groups:
            body = b"".join(records)
            offsets.append(
                self._record(
                    rec.SummaryOffset(group_opcode=opcode, group_start=at, group_length=len(body))
                )
            )
            summary.append(body)
            at += len(body)
        offset_start = at
        data = b"".join(summary) + b"".join(offsets)
        crc = zlib.crc32(data)
        crc = zlib.crc32(struct.pack("<BQQQ", 0x02, 8 + 8 + 4, summary_start, offset_start), crc)
        self._write(data)
        self._write(
            self._record(
                rec.Footer(
                    summary_start=summary_start, summary_offset_start=offset_start, summary_crc=crc
                )
            )
        )
        self._write(MAGIC)
