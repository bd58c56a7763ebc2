"""Finding packets in decompressed bytes, with ``imc.Framer``'s rules: a vectorised
chain of packets back to back (numpy), the framer where it breaks.
"""

from __future__ import annotations

from typing import Any, NamedTuple

from .. import Frame, Framer, Skipped
from .base import _SYNC_HI, _SYNC_LO, FOOTER_SIZE, HEADER_SIZE, MAX_PACKET_SIZE, _np
from .crc import _chain_ok

# -- finding packets --------------------------------------------------------------------------


class _Block(NamedTuple):
    """The packets found in one block of decompressed bytes: packet i is
    ``buf[offsets[i] : offsets[i] + lengths[i]]``, at stream offset
    ``positions[i]`` (``base + offsets[i]`` when positions is None)."""

    base: int
    buf: bytes
    offsets: Any  # numpy int64 array, or a list of ints
    lengths: Any
    positions: list[int] | None = None
    #: the header columns, once computed
    cache: dict[str, Any] | None = None


class _Scanner:
    """Turns decompressed bytes into blocks of packets, with ``imc.Framer``'s rules.

    With numpy, a block is checked vectorised: the chain of packets that follow each
    other back to back from where the last one ended (each next one starting with the
    synchronisation number), and their CRCs, in batches. Where that chain breaks (no
    sync where the next packet should start, a bad CRC, a candidate longer than the
    data) an ``imc.Framer`` takes over until it finds the next good packet, so every
    packet and skipped range is what the framer alone would give. Without numpy the
    framer does all of it."""

    def __init__(self, use_numpy: bool | None = None, verify_crc: bool = True) -> None:
        self.verify_crc = verify_crc
        self.np = _np is not None if use_numpy is None else use_numpy and _np is not None
        self.skipped: list[Skipped] = []
        self._carry = b""
        self._base = 0  # stream offset of the carry's first byte
        self._framer: Framer | None = None  # set while the framer has the stream
        self._fed = 0  # bytes of the carry the framer holds already

    def feed(self, data: bytes, final: bool) -> _Block:
        if not self.np:
            return self._framer_block(data, final)
        np = _np
        assert np is not None
        buf = self._carry + data if self._carry else data
        base = self._base
        n = len(buf)
        offs: list[Any] = []
        lens: list[Any] = []
        pos = 0
        fpos = self._fed
        while True:
            if self._framer is not None:
                pos = self._with_framer(base, buf, fpos, final, offs, lens)
                if self._framer is not None:
                    break
            o, ln, stop, broken = _fast_chain(buf, pos, final, self.verify_crc)
            offs.append(o)
            lens.append(ln)
            pos = stop
            if not broken:
                break
            self._framer = Framer()
            # the framer counts stream offsets from where it starts
            self._framer_start = base + pos
            fpos = pos
        if self._framer is not None:
            held = self._framer.buffered
            self._carry = buf[n - held :] if held else b""
            self._fed = held
            self._base = base + n - held
        else:
            self._carry = buf[pos:]
            self._fed = 0
            self._base = base + pos
        return _Block(
            base,
            buf,
            np.concatenate([np.asarray(x, np.int64) for x in offs])
            if offs
            else np.zeros(0, np.int64),
            np.concatenate([np.asarray(x, np.int64) for x in lens])
            if lens
            else np.zeros(0, np.int64),
            None,
            {},
        )

    _framer_start = 0

    def _with_framer(
        self, base: int, buf: bytes, fpos: int, final: bool, offs: list[Any], lens: list[Any]
    ) -> int:
        """Feeds the framer from buf[fpos:] until it yields a packet; returns where the
        fast path goes on (after that packet), or len(buf) if it found none."""
        framer = self._framer
        assert framer is not None
        n = len(buf)
        step = 1 << 16
        shift = self._framer_start - base  # buffer index of the framer's offset 0
        events: list[Frame | Skipped] = []
        while fpos < n or final:
            if fpos < n:
                events = framer.feed(buf[fpos : fpos + step])
                fpos = min(n, fpos + step)
            else:
                events = framer.finish()
                final = False  # finish once
            for ev in events:
                if isinstance(ev, Skipped):
                    self.skipped.append(
                        Skipped(ev.offset + self._framer_start, ev.length, ev.reason)
                    )
                    continue
                o = ev.offset + shift
                offs.append([o])
                lens.append([len(ev.data)])
                self._framer = None
                return o + len(ev.data)
            if fpos >= n and not final:
                break
        return n

    def _framer_block(self, data: bytes, final: bool) -> _Block:
        if self._framer is None:
            self._framer = Framer()
        events = self._framer.feed(data)
        if final:
            events += self._framer.finish()
        frames_: list[Frame] = []
        for ev in events:
            if isinstance(ev, Skipped):
                self.skipped.append(ev)
            else:
                frames_.append(ev)
        offs: list[int] = []
        lens: list[int] = []
        pos = 0
        for f in frames_:
            offs.append(pos)
            lens.append(len(f.data))
            pos += len(f.data)
        data = b"".join(f.data for f in frames_)
        return _Block(0, data, offs, lens, [f.offset for f in frames_], {})


# CRC-16/ARC tables for the vectorised check: _ZTAB[k][v] is the CRC of byte v followed


def _fast_chain(
    buf: bytes, start: int, final: bool, verify_crc: bool = True
) -> tuple[Any, Any, int, bool]:
    """The packets back to back from ``start``, checked: (offsets, lengths, where the
    chain stops, whether it stopped at a break rather than at the data's end)."""
    np = _np
    assert np is not None
    b = np.frombuffer(buf, np.uint8)
    n = len(b)
    offs, lens, stop = _probe_chain(b, start, n)
    broken = stop < n
    if broken and n - stop >= 6 and _is_sync(b, stop):
        length = _length_at(b, stop)
        if stop + length > n and not final and length <= MAX_PACKET_SIZE:
            broken = False  # the rest of this packet is in the next block
    elif broken and n - stop < 6 and not final and _maybe_sync(b, stop):
        broken = False
    if len(offs):
        # CRCs, by length
        ok = _chain_ok(b, buf, offs, lens) if verify_crc else None
        if ok is not None and not ok.all():
            first = int(np.argmin(ok))
            stop = int(offs[first])
            offs, lens = offs[:first], lens[:first]
            broken = True
    return offs, lens, stop, broken


def _is_sync(b: Any, i: int) -> bool:
    lo, hi = b[i], b[i + 1]
    return bool((lo == _SYNC_LO and hi == _SYNC_HI) or (lo == _SYNC_HI and hi == _SYNC_LO))


def _maybe_sync(b: Any, i: int) -> bool:
    n = len(b)
    if i >= n:
        return False
    if n - i == 1:
        return bool(b[i] in (_SYNC_LO, _SYNC_HI))
    return _is_sync(b, i)


def _length_at(b: Any, i: int) -> int:
    if b[i] == _SYNC_LO:
        size = int(b[i + 4]) | int(b[i + 5]) << 8
    else:
        size = int(b[i + 4]) << 8 | int(b[i + 5])
    return HEADER_SIZE + size + FOOTER_SIZE


def _probe_chain(b: Any, start: int, n: int) -> tuple[Any, Any, int]:
    """Offsets and lengths of the packets that follow each other from ``start``,
    each starting with a sync and ending within the data (CRCs not checked)."""
    np = _np
    assert np is not None
    if n - start < 6 or not _is_sync(b, start):
        return np.zeros(0, np.int64), np.zeros(0, np.int64), start
    # a run of packets of one length, probed at its stride
    length = _length_at(b, start)
    if length > MAX_PACKET_SIZE:
        return np.zeros(0, np.int64), np.zeros(0, np.int64), start
    count = (n - start) // length
    if count >= 64:
        # the sync and size of every packet-length step, read through a strided view
        probe = _np.ndarray(
            (count,),
            _np.dtype({"names": ["sync", "size"], "formats": ["<u2", "<u2"], "offsets": [0, 4]}),
            buffer=b,
            offset=start,
            strides=(length,),
        )
        same = (probe["sync"] == probe["sync"][0]) & (probe["size"] == probe["size"][0])
        run = count if bool(same.all()) else int(np.argmin(same))
        if run >= 64:
            offs = start + length * np.arange(run, dtype=np.int64)
            rest_o, rest_l, stop = _probe_chain(b, start + run * length, n)
            return (
                np.concatenate([offs, rest_o]),
                np.concatenate([np.full(run, length, np.int64), rest_l]),
                stop,
            )
    # any lengths: every sync candidate, each one's successor, and the path from start
    # found by pointer doubling
    view = b[start:]
    lo = np.flatnonzero((view[:-1] == _SYNC_LO) & (view[1:] == _SYNC_HI))
    hi = np.flatnonzero((view[:-1] == _SYNC_HI) & (view[1:] == _SYNC_LO))
    cand = (lo if not len(hi) else np.sort(np.concatenate([lo, hi]))).astype(np.int64) + start
    cand = cand[cand <= n - 6]
    little = b[cand] == _SYNC_LO
    s4 = b[cand + 4].astype(np.int64)
    s5 = b[cand + 5].astype(np.int64)
    size = np.where(little, s4 | s5 << 8, s4 << 8 | s5)
    length_a = size + HEADER_SIZE + FOOTER_SIZE
    nxt = cand + length_a
    m = len(cand)
    k = np.searchsorted(cand, nxt)
    k_clipped = np.minimum(k, m - 1)
    linked = (k < m) & (cand[k_clipped] == nxt) & (length_a <= MAX_PACKET_SIZE)
    sink = m
    succ = np.where(linked, k, sink)
    # a candidate that ends exactly at the data's end ends the chain well
    ends = (nxt == n) & (length_a <= MAX_PACKET_SIZE)
    succ = np.append(succ, sink)
    on = np.zeros(m + 1, bool)
    on[0] = True
    jump = succ.copy()
    count_on = 1
    while True:
        idx = np.flatnonzero(on)
        on[jump[idx]] = True
        new = int(on.sum())
        if new == count_on:
            break
        count_on = new
        jump = jump[jump]
    path = np.flatnonzero(on[:m])
    last = int(path[-1])
    if succ[last] == sink and not ends[last]:
        # the last one's successor is not a sync: the chain breaks after it (or at
        # it, when it runs past the data or is too long)
        if nxt[last] > n or length_a[last] > MAX_PACKET_SIZE:
            path = path[:-1]
            stop = int(cand[last])
        else:
            stop = int(nxt[last])
    else:
        stop = int(nxt[last])
    return cand[path], length_a[path], stop
