"""The conformance suite's reference framer: the events a framer must report for a
whole byte stream, written straight from the rules in conformance/README.md
("Streams"), independently of the backends' framers.

It is deliberately plain: the whole stream in memory, one verdict per byte, the
ranges formed at the end. It never sees chunks, so the runner's comparison of a
testee fed in chunks with these events checks that chunking changes nothing.
"""

from __future__ import annotations

import struct
from typing import Any

from refcodec import crc16

HEADER = 20
FOOTER = 2
MAX_PACKET = 65535


def frame(data: bytes, sync: int, max_packet: int = MAX_PACKET) -> list[dict[str, Any]]:
    """The events of the stream ``data`` whose packets use the synchronisation number
    ``sync``: ``{"offset", "length", "kind": "packet"}`` and ``{"offset", "length",
    "kind": "skipped", "reason": "garbage" | "bad_crc" | "truncated"}``, in order."""
    n = len(data)
    little = struct.pack("<H", sync)  # the sync as a little-endian writer puts it
    big = struct.pack(">H", sync)
    starts = {little[0], big[0]}
    verdict: list[str | None] = [None] * n  # per byte: the skip reason, None = in a packet
    packets: list[tuple[int, int]] = []
    claim_end = 0
    claim_reason = ""

    def skip(at: int) -> None:
        verdict[at] = claim_reason if at < claim_end else "garbage"

    def reject(at: int, reason: str, end: int) -> None:
        nonlocal claim_end, claim_reason
        if at < claim_end:
            claim_end = max(claim_end, end)
        else:
            claim_end, claim_reason = end, reason
        skip(at)

    i = 0
    while i < n:
        two = data[i : i + 2]
        if two == little:
            order = "<"
        elif two == big:
            order = ">"
        elif i == n - 1 and data[i] in starts:
            reject(i, "truncated", n)  # the stream ends inside a sync number
            i += 1
            continue
        else:
            skip(i)
            i += 1
            continue
        if n - i < 6:
            reject(i, "truncated", n)
            i += 1
            continue
        (size,) = struct.unpack(order + "H", data[i + 4 : i + 6])
        total = HEADER + size + FOOTER
        if total > max_packet:
            skip(i)  # no packet is that long: a false sync
            i += 1
            continue
        if n - i < total:
            reject(i, "truncated", n)
            i += 1
            continue
        end = i + HEADER + size
        (footer,) = struct.unpack(order + "H", data[end : end + FOOTER])
        if crc16(data[i:end]) != footer:
            reject(i, "bad_crc", i + total)
            i += 1
            continue
        packets.append((i, total))
        for k in range(i, i + total):
            verdict[k] = None
        claim_end = 0
        i += total

    events: list[dict[str, Any]] = []
    by_start = dict(packets)
    k = 0
    while k < n:
        if k in by_start:
            events.append({"offset": k, "length": by_start[k], "kind": "packet"})
            k += by_start[k]
            continue
        reason = verdict[k]
        assert reason is not None
        start = k
        while k < n and k not in by_start and verdict[k] == reason:
            k += 1
        events.append({"offset": start, "length": k - start, "kind": "skipped", "reason": reason})
    return events
