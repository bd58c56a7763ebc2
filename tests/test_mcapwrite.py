"""imcgen.tools.mcapwrite, the MCAP writer of the log export: what it writes reads back
with mcap's own readers (seeking, through the summary and chunk indexes, and
streaming, record by record with the CRCs checked), every message on its channel in
order, the statistics and indexes as mcap's Writer keeps them."""

from __future__ import annotations

import io
import random

import pytest

records = pytest.importorskip("mcap.records")
from imcgen.tools import mcapwrite
from mcap.data_stream import RecordBuilder
from mcap.reader import NonSeekingReader, SeekingReader


def written(compression: str, chunk_size: int) -> tuple[bytes, list[tuple[int, int, bytes]]]:
    rng = random.Random(7)
    out = io.BytesIO()
    w = mcapwrite.ChunkedWriter(out, compression, chunk_size=chunk_size)
    w.start(profile="", library="test")
    w.add_metadata("imc", {"spec_md5": "x"})
    w.add_attachment(0, 0, "IMC.xml", "application/xml", b"<messages/>")
    sid = w.register_schema("imc.A", "jsonschema", b"{}")
    channels = [w.register_channel(f"/t{i}", "json", sid, {"i": str(i)}) for i in range(3)]
    sent = []
    for i in range(3000):
        ch = rng.choice(channels)
        data = b'{"n":%d}' % i + b"x" * rng.randrange(200)
        sent.append((ch, 1_000_000_000 + i * 1000, data))
    for i in range(0, len(sent), 700):
        w.add_messages(sent[i : i + 700])
    late = w.register_channel("/late", "json", sid, {})
    sent.append((late, 5_000_000_000, b"{}"))
    w.add_messages(sent[-1:])
    w.finish()
    return out.getvalue(), sent


@pytest.mark.parametrize("compression", ["zstd", "lz4", ""])
def test_what_it_writes_reads_back_with_mcaps_readers(compression: str) -> None:
    data, sent = written(compression, 64 * 1024)
    seeking = SeekingReader(io.BytesIO(data), validate_crcs=True)
    summary = seeking.get_summary()
    assert summary is not None and summary.statistics is not None
    stats = summary.statistics
    assert stats.message_count == len(sent) and stats.chunk_count > 5
    assert stats.message_start_time == sent[0][1] and stats.message_end_time == sent[-1][1]
    per = {c: sum(1 for s in sent if s[0] == c) for c in {s[0] for s in sent}}
    assert dict(stats.channel_message_counts) == per
    assert len(summary.chunk_indexes) == stats.chunk_count
    got = [(c.id, m.log_time, m.data) for _, c, m in seeking.iter_messages()]
    assert got == sent
    # one channel read through the message indexes alone
    only = [(c.id, m.log_time, m.data) for _, c, m in seeking.iter_messages(topics=["/t1"])]
    assert only == [s for s in sent if s[0] == summary_topic(summary, "/t1")]
    streamed = NonSeekingReader(io.BytesIO(data), validate_crcs=True)
    assert [(c.id, m.log_time, m.data) for _, c, m in streamed.iter_messages()] == sent
    assert [a.name for a in seeking.iter_attachments()] == ["IMC.xml"]
    assert [m.metadata for m in seeking.iter_metadata()] == [{"spec_md5": "x"}]


def summary_topic(summary: object, topic: str) -> int:
    return next(c.id for c in summary.channels.values() if c.topic == topic)  # type: ignore[attr-defined]


def test_its_message_index_is_mcaps() -> None:
    pairs = [(5, 0), (7, 40), (2**63, 2**40)]
    b = RecordBuilder()
    records.MessageIndex(channel_id=3, records=pairs).write(b)
    assert mcapwrite._message_index(3, pairs) == b.end()
