"""Differential testing of the backends on hostile input.

Packets are made by mutating corpus vectors and random messages (bit flips,
bytes inserted or deleted, length and count fields edited, two packets spliced,
inline ids swapped, plaintext made invalid UTF-8), each also with its size and
CRC made right so the payload checks are reached. Every testee decodes each
packet (normal and strict); all must agree: the same error kind, or the same
canonical message and the same bytes when it is re-encoded. A disagreement
comes out as a ready case for conformance/cases/ (what the reference codec
says the packet is), to be checked and added by hand.
"""

from __future__ import annotations

import random
import struct
import time
from collections.abc import Callable, Iterator
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass, field
from itertools import islice
from pathlib import Path
from typing import Any

import corpus
from compare import message_diff
from imcgen.spec.model import FOOTER_SIZE, HEADER_SIZE, NULL_MESSAGE_ID, Field, Message, Spec
from randmsg import RandomMessages
from refcodec import Codec, CodecError, crc16
from testee import NoReply, Testee

BATCH = 500
#: cases held at once: made, sent to every testee, compared, then dropped
CHUNK = 20000
#: disagreements kept in full (all are counted)
KEEP = 200
MAX_PACKET = 65535


# -- where the length, count and id fields of a packet are --------------------------


@dataclass
class Spots:
    """Payload landmarks of a packet, as absolute offsets."""

    lengths: list[int] = field(default_factory=list)  # u16 length of plaintext/rawdata
    counts: list[int] = field(default_factory=list)  # u16 count of a message-list
    ids: list[int] = field(default_factory=list)  # u16 inline id
    texts: list[tuple[int, int]] = field(default_factory=list)  # plaintext (offset, length)


def byte_order(sync: int, buf: bytes) -> str | None:
    """The struct byte order of a packet that starts with the sync number `sync`
    (the spec's, written in either order), or None."""
    if buf[:2] == sync.to_bytes(2, "little"):
        return "<"
    if buf[:2] == sync.to_bytes(2, "big"):
        return ">"
    return None


def spots(spec: Spec, buf: bytes) -> Spots:
    """Walk a packet's payload with the spec and note where its length, count and
    inline id fields are (as far as the payload can be read)."""
    out = Spots()
    order = byte_order(spec.sync, buf)
    if order is None or len(buf) < HEADER_SIZE:
        return out
    mgid, size = struct.unpack(order + "HH", buf[2:6])
    msg = spec.by_id.get(mgid)
    end = min(len(buf), HEADER_SIZE + size)
    if msg is None:
        return out
    pos = [HEADER_SIZE]

    def u16() -> int:
        if pos[0] + 2 > end:
            raise IndexError
        v: int = struct.unpack(order + "H", buf[pos[0] : pos[0] + 2])[0]
        pos[0] += 2
        return v

    def inline(f: Field, depth: int) -> None:
        out.ids.append(pos[0])
        ident = u16()
        if ident == NULL_MESSAGE_ID or depth > 40:
            return
        inner = spec.by_id.get(ident)
        if inner is None:
            raise IndexError
        fields(inner, depth + 1)

    def fields(m: Message, depth: int) -> None:
        for f in m.fields:
            kind = f.type.kind
            if kind in ("int", "float"):
                pos[0] += f.type.size or 0
            elif kind in ("plaintext", "rawdata"):
                out.lengths.append(pos[0])
                n = u16()
                if kind == "plaintext":
                    out.texts.append((pos[0], n))
                pos[0] += n
            elif kind == "message":
                inline(f, depth)
            else:
                out.counts.append(pos[0])
                for _ in range(min(u16(), 1000)):
                    inline(f, depth)
            if pos[0] > end:
                raise IndexError

    try:
        fields(msg, 1)
    except IndexError:
        pass
    return out


# -- mutations ------------------------------------------------------------------------


def fix_framing(spec: Spec, buf: bytes) -> bytes:
    """The packet with its size field and CRC made right for its bytes (in its own
    byte order), so a decoder gets past the framing to the payload."""
    order = byte_order(spec.sync, buf)
    if order is None or len(buf) < HEADER_SIZE + FOOTER_SIZE:
        return buf
    body = bytearray(buf[:-FOOTER_SIZE])
    size = len(body) - HEADER_SIZE
    if size > MAX_PACKET - HEADER_SIZE - FOOTER_SIZE:
        return buf
    body[4:6] = struct.pack(order + "H", size)
    return bytes(body) + struct.pack(order + "H", crc16(bytes(body)))


class Mutator:
    def __init__(self, spec: Spec, seeds: list[bytes], rng: random.Random) -> None:
        self.spec = spec
        self.seeds = seeds
        self.rng = rng
        self.ids = [m.id for m in spec.messages]
        self.kinds: list[tuple[str, Callable[[bytes], bytes]]] = [
            ("bit-flip", self.flip),
            ("insert", self.insert),
            ("delete", self.delete),
            ("length", self.length),
            ("count", self.count),
            ("splice", self.splice),
            ("inline-id", self.inline_id),
            ("invalid-utf8", self.invalid_utf8),
        ]

    def one(self) -> tuple[str, bytes]:
        """(what was done, the mutated packet) from a random seed packet."""
        base = self.rng.choice(self.seeds)
        name, fn = self.rng.choice(self.kinds)
        out = fn(base)
        if self.rng.random() < 0.3:  # now and then a second mutation on top
            name2, fn2 = self.rng.choice(self.kinds)
            out, name = fn2(out), f"{name}+{name2}"
        return name, out[:MAX_PACKET]

    def _payload_at(self, b: bytes) -> int:
        lo, hi = HEADER_SIZE, max(HEADER_SIZE, len(b) - FOOTER_SIZE)
        return self.rng.randrange(lo, hi) if hi > lo else min(len(b), lo)

    def flip(self, b: bytes) -> bytes:
        if not b:
            return b
        out = bytearray(b)
        at = self._payload_at(b) if self.rng.random() < 0.8 else self.rng.randrange(len(b))
        if at < len(out):
            out[at] ^= 1 << self.rng.randrange(8)
        return bytes(out)

    def insert(self, b: bytes) -> bytes:
        at = self._payload_at(b)
        extra = bytes(self.rng.randrange(256) for _ in range(self.rng.choice((1, 1, 2, 3, 8))))
        return b[:at] + extra + b[at:]

    def delete(self, b: bytes) -> bytes:
        at = self._payload_at(b)
        return b[:at] + b[at + self.rng.choice((1, 1, 2, 3, 8)) :]

    def _edit_u16(self, b: bytes, offsets: list[int]) -> bytes:
        order = byte_order(self.spec.sync, b) or "<"
        if not offsets:
            return self.flip(b)
        at = self.rng.choice(offsets)
        if at + 2 > len(b):
            return b
        old = struct.unpack(order + "H", b[at : at + 2])[0]
        new = self.rng.choice(
            (0, 1, 0xFFFF, 0xFFFE, old + 1, old - 1, old * 2, self.rng.randrange(0x10000))
        )
        return b[:at] + struct.pack(order + "H", new & 0xFFFF) + b[at + 2 :]

    def length(self, b: bytes) -> bytes:
        return self._edit_u16(b, spots(self.spec, b).lengths)

    def count(self, b: bytes) -> bytes:
        s = spots(self.spec, b)
        return self._edit_u16(b, s.counts or s.lengths)

    def inline_id(self, b: bytes) -> bytes:
        offsets = spots(self.spec, b).ids
        if not offsets:
            return self.flip(b)
        order = byte_order(self.spec.sync, b) or "<"
        at = self.rng.choice(offsets)
        new = self.rng.choice(self.ids + [NULL_MESSAGE_ID, 0, 65000])
        return b[:at] + struct.pack(order + "H", new) + b[at + 2 :]

    def invalid_utf8(self, b: bytes) -> bytes:
        texts = [(o, n) for o, n in spots(self.spec, b).texts if n > 0 and o + n <= len(b)]
        if not texts:
            return self.flip(b)
        o, n = self.rng.choice(texts)
        bad = bytes(self.rng.choice((0xFF, 0xFE, 0x80, 0xC3, 0xED, 0x00)) for _ in range(n))
        return b[:o] + bad + b[o + n :]

    def splice(self, b: bytes) -> bytes:
        other = self.rng.choice(self.seeds)
        cut_a = self._payload_at(b)
        cut_b = self._payload_at(other)
        return b[:cut_a] + other[cut_b:]


def _mutator(spec: Spec, seed: int) -> Mutator:
    rng = random.Random(f"differential:{seed}:{spec.md5}")
    codec = Codec(spec)
    seeds: list[bytes] = []
    d = corpus.corpus_dir_for(spec.path) if getattr(spec, "path", None) else None
    if d is not None and d.is_dir():
        seeds += [v["bin"] for v in corpus.load_vectors(d) if v.get("bin")]
    rm = RandomMessages(spec, f"differential:{seed}")
    for msg in spec.messages:
        for i in range(2):
            try:
                seeds.append(codec.encode(rm.message(msg, i), "big" if i else "little"))
            except CodecError:
                pass
    seeds = [s for s in seeds if len(s) <= 4096] or seeds
    return Mutator(spec, seeds, rng)


def iter_cases(spec: Spec, n: int, seed: int) -> Iterator[tuple[str, bytes]]:
    """n hostile packets (what was done, bytes), made as they are taken: mutated
    corpus vectors and random messages; every other one has its size and CRC made
    right."""
    mut = _mutator(spec, seed)
    made = 0
    while made < n:
        what, b = mut.one()
        yield what, b
        made += 1
        if made < n:
            yield what + "+fixed", fix_framing(spec, b)
            made += 1


def make_cases(spec: Spec, n: int, seed: int) -> list[tuple[str, bytes]]:
    """The first n cases of ``iter_cases`` as a list."""
    return list(iter_cases(spec, n, seed))


# -- running ------------------------------------------------------------------------


def _outcome(reply: dict[str, Any] | NoReply) -> tuple[str, Any]:
    """('error', kind) | ('message', M) | ('none', why)."""
    if isinstance(reply, NoReply):
        return ("none", reply.why)
    if reply.get("ok"):
        return ("message", reply.get("message"))
    return ("error", reply.get("error"))


@dataclass
class Disagreement:
    what: str
    packet: bytes
    strict: bool
    outcomes: dict[str, str]  # backend -> short description
    reference: str

    def case(self, spec: Spec, name: str) -> dict[str, Any]:
        """A case for conformance/cases/ saying what the reference codec makes of it."""
        outcomes = "; ".join(f"{b}: {o}" for b, o in self.outcomes.items())
        notes = f"differential ({self.what}{', strict' if self.strict else ''}): {outcomes}"
        try:
            m = Codec(spec).decode(self.packet, strict=self.strict)
        except CodecError as e:
            case: dict[str, Any] = {"name": name, "notes": notes, "error": e.kind}
            if self.strict:
                case["strict"] = True
            case["hex"] = self.packet.hex()
            return case
        return {
            "name": name,
            "notes": notes,
            "byte_order": "big" if byte_order(spec.sync, self.packet) == ">" else "little",
            "message": m,
        }


@dataclass
class Result:
    cases: int
    decodes: int
    seconds: float  # wall, from the first case made to the last compared
    disagreements: list[Disagreement]  # the first KEEP in full
    errors: list[str]
    disagreement_count: int = 0


def _short(kind: str, v: Any) -> str:
    if kind == "message":
        return f"decodes ({v.get('abbrev') if isinstance(v, dict) else '?'})"
    if kind == "error":
        return f"error {v}"
    return f"no reply ({v})"


def _decode_and_reencode(
    t: Testee, sync: int, cases: list[tuple[str, bytes]]
) -> tuple[list[dict[str, Any] | NoReply], dict[int, str | None]]:
    """One testee's replies to decoding every case (normal, then strict), and the
    bytes it re-encodes each decoded message to, in the packet's byte order."""
    reqs = [
        {"op": "decode", "hex": b.hex(), "strict": strict}
        for _, b in cases
        for strict in (False, True)
    ]
    replies: list[dict[str, Any] | NoReply] = []
    for i in range(0, len(reqs), BATCH):
        replies.extend(t.request_batch(reqs[i : i + BATCH]))
    todo = [(i, r["message"]) for i, r in enumerate(replies) if isinstance(r, dict) and r.get("ok")]
    enc_reqs = [
        {
            "op": "encode",
            "message": m,
            "byte_order": "big" if byte_order(sync, cases[i // 2][1]) == ">" else "little",
        }
        for i, m in todo
    ]
    enc: list[dict[str, Any] | NoReply] = []
    for j in range(0, len(enc_reqs), BATCH):
        enc.extend(t.request_batch(enc_reqs[j : j + BATCH]))
    return replies, {
        i: (e.get("hex") if isinstance(e, dict) and e.get("ok") else None)
        for (i, _), e in zip(todo, enc)
    }


def _compare(
    spec: Spec,
    codec: Codec,
    cases: list[tuple[str, bytes]],
    decoded: dict[str, list[dict[str, Any] | NoReply]],
    reencoded: dict[str, dict[int, str | None]],
) -> Iterator[Disagreement]:
    names = list(decoded)
    for i in range(2 * len(cases)):
        what, packet = cases[i // 2]
        strict = bool(i % 2)
        outs = {b: _outcome(decoded[b][i]) for b in names}
        kinds = {o[0] for o in outs.values()}
        agree = True
        if kinds != {"message"} and kinds != {"error"}:
            agree = False
        elif kinds == {"error"}:
            agree = len({o[1] for o in outs.values()}) == 1
        else:
            m0 = outs[names[0]][1]
            for b in names[1:]:
                if message_diff(spec, m0, outs[b][1]) is not None:
                    agree = False
            if agree and len({reencoded[b].get(i) for b in names}) != 1:
                agree = False
        if agree:
            continue
        try:
            ref_m = codec.decode(packet, strict=strict)
            ref = f"decodes ({ref_m['abbrev']})"
        except CodecError as e:
            ref = f"error {e.kind}"
        desc = {}
        for b in names:
            k, v = outs[b]
            s = _short(k, v)
            if k == "message" and len(names) > 1:
                diff = message_diff(spec, outs[names[0]][1], v) if b != names[0] else None
                if diff:
                    s += f", differs from {names[0]}: {diff}"
                elif reencoded[b].get(i) != reencoded[names[0]].get(i):
                    s += f", re-encodes to {str(reencoded[b].get(i))[:24]}..."
            desc[b] = s
        yield Disagreement(what, packet, strict, desc, ref)


def run(
    spec: Spec,
    spec_path: Path,
    backends: list[str],
    n: int,
    seed: int,
    log: Callable[[str], None] = print,
    argv_for: dict[str, list[str]] | None = None,
    chunk: int = CHUNK,
) -> Result:
    """Run n cases through every backend, ``chunk`` cases at a time (all testees
    at once, each in its own process), comparing as it goes: memory stays bounded
    whatever n is. ``log`` gets one progress line per chunk."""
    errors: list[str] = []
    testees: dict[str, Testee] = {}
    for b in backends:
        t = Testee(b, spec_path, argv=(argv_for or {}).get(b))
        info = t.start()
        if isinstance(info, NoReply) or not info.get("ok"):
            errors.append(f"{b}: the testee did not start: {info}\n{t.stderr_tail()}")
            t.stop()
            continue
        testees[b] = t
    codec = Codec(spec)
    found: list[Disagreement] = []
    count = done = 0
    busy = {b: 0.0 for b in testees}
    t0 = time.monotonic()
    source = iter_cases(spec, n, seed)
    try:
        with ThreadPoolExecutor(max_workers=max(1, len(testees))) as pool:
            while cases := list(islice(source, chunk)):

                def one(b: str, cases: list[tuple[str, bytes]] = cases) -> Any:
                    t1 = time.monotonic()
                    out = _decode_and_reencode(testees[b], spec.sync, cases)
                    busy[b] += time.monotonic() - t1
                    return out

                got = dict(zip(testees, pool.map(one, testees)))
                decoded = {b: g[0] for b, g in got.items()}
                reencoded = {b: g[1] for b, g in got.items()}
                for d in _compare(spec, codec, cases, decoded, reencoded):
                    count += 1
                    if len(found) < KEEP:
                        found.append(d)
                done += len(cases)
                wall = time.monotonic() - t0
                log(
                    f"  {done}/{n} cases, {done / wall:.0f} cases/s, "
                    f"{count} disagreements, about {(n - done) * wall / done:.0f} s left"
                )
    finally:
        for b, t in testees.items():
            if t.restarts:
                errors.append(f"{b}: the testee was restarted {t.restarts} times")
            t.stop()
    for b, s in busy.items():
        log(f"  {b}: {2 * done} decodes and their re-encodes in {s:.1f} s")
    return Result(done, 2 * done * len(testees), time.monotonic() - t0, found, errors, count)
