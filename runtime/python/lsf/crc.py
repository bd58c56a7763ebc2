"""The vectorised CRC check of packets found by the scanner (numpy): XOR groups of
packets of one length, and spans of little-endian packets back to back.
"""

from __future__ import annotations

from typing import Any

from .. import crc16
from .base import _SYNC_HI, FOOTER_SIZE, _np

# by k zero bytes (the CRC is linear, init 0 and no final xor: a packet's CRC is the
# XOR over its bytes of each one's entry).
_ZTAB: Any = None


def _ztab(rows: int) -> Any:
    global _ZTAB
    assert _np is not None
    if _ZTAB is None or len(_ZTAB) < rows:
        have = 0 if _ZTAB is None else len(_ZTAB)
        size = max(rows, 2 * have, 256)
        table = _np.zeros((size, 256), _np.uint16)
        if have:
            table[:have] = _ZTAB
        else:
            base = []
            for i in range(256):
                c = i
                for _ in range(8):
                    c = (c >> 1) ^ 0xA001 if c & 1 else c >> 1
                base.append(c)
            table[0] = base
            have = 1
        first = table[0].astype(_np.uint32)
        for k in range(have, size):
            prev = table[k - 1].astype(_np.uint32)
            table[k] = (prev >> 8) ^ first[prev & 0xFF]
        _ZTAB = table
    return _ZTAB


def _crc_ok(b: Any, offs: Any, length: int) -> Any:
    """Whether each packet of one length at offsets ``offs`` in the byte array ``b``
    has a good CRC (numpy; both byte orders).

    The CRC is linear (initial value 0, no final xor), so the CRC of the XOR of
    several packets of one length is the XOR of their CRCs: packets are checked in
    groups, each group's XOR against the XOR of its footers. Each packet is in two
    groups: the B consecutive packets around it, and the B packets at its index
    modulo B among B*B consecutive ones (B is 64, or less for fewer packets). A bad packet makes both its groups fail,
    unless the other errors of a group cancel its own; two packets share at most
    one group, so equal errors in two packets (a stuck bit) cannot hide. A group
    of several bad packets passes with a chance of 2^-16, the CRC-16's own odds
    against random damage. The packets of a failing group are checked one by one,
    and so are those in no whole group."""
    np = _np
    assert np is not None
    n = len(offs)
    ok = np.ones(n, bool)
    if n == 0:
        return ok
    body = length - FOOTER_SIZE
    contiguous = n > 1 and bool(offs[-1] - offs[0] == (n - 1) * length)
    if contiguous and bool(np.all(np.diff(offs) == length)):
        rows = np.ndarray((n, length), np.uint8, buffer=b, offset=int(offs[0]), strides=(length, 1))
    else:
        rows = _rows(b, offs, length)
    big = rows[:, 0] == _SYNC_HI
    lo = rows[:, body].astype(np.uint16)
    hi = rows[:, body + 1].astype(np.uint16)
    foot = np.where(big, lo << 8 | hi, hi << 8 | lo)
    batch = next((k for k in (64, 32, 16, 8, 4) if k * k <= n), 1)
    square = batch * batch
    full = n - n % square if batch > 1 else 0
    tab = _ztab(body)
    suspects = np.zeros(n, bool)
    suspects[full:] = True
    if full:
        sb = full // square
        grid = rows[:full].reshape(sb, batch, batch, length)
        feet = foot[:full].reshape(sb, batch, batch)
        # consecutive groups: (super block, batch); residue groups: (super block, residue)
        for axis in (2, 1):
            x = np.bitwise_xor.reduce(grid, axis=axis).reshape(-1, length)
            expect = np.bitwise_xor.reduce(feet, axis=axis).reshape(-1)
            bad = np.flatnonzero(_crc_rows(x, body, tab) != expect)
            if len(bad):
                s_, g = bad // batch, bad % batch
                if axis == 2:  # batch g of square s_: rows s_*B*B + g*B + j
                    idx = (s_ * square + g * batch)[:, None] + np.arange(batch)
                else:  # residue g: rows s_*B*B + j*B + g
                    idx = (s_ * square + g)[:, None] + batch * np.arange(batch)
                suspects[idx.reshape(-1)] = True
    check = np.flatnonzero(suspects)
    if len(check) * body < 4096:
        for i in check.tolist():
            ok[i] = crc16(rows[i, :body].tobytes()) == int(foot[i])
    elif len(check):
        ok[check] = _crc_rows(rows[check], body, tab) == foot[check]
    return ok


#: bytes of a span given to the runtime's CRC at once (its fastest size, measured)
_SPAN_CHUNK = 16384
#: whether _chain_ok checks by spans (else by XOR groups, by length)
_USE_SPANS = True


def _chain_ok(b: Any, buf: bytes, offs: Any, lens: Any) -> Any:
    """Whether each packet of a chain has a good CRC.

    A long run of one length is checked in XOR groups (``_crc_ok``). Otherwise the
    little-endian packets are checked by spans of packets that follow each other:
    a packet followed by its CRC written little-endian has a CRC-16/ARC of 0, and so
    has a span of such packets (the CRC is linear, with initial value 0), so one
    CRC over a span's bytes (the runtime's, a few KiB at a time) checks every packet
    in it; a span whose CRC is not 0 is halved until the bad packets are found. A
    span hides its bad packets only if their errors cancel, a chance of 2^-16 for
    two or more (the CRC-16's own odds); one bad packet is always found.
    Big-endian packets are checked in XOR groups, by length."""
    np = _np
    n = len(offs)
    if n >= 4096 and lens[0] == lens[-1] and bool((lens == lens[0]).all()):
        return _crc_ok(b, offs, int(lens[0]))
    ok = np.ones(n, bool)
    big = b[offs] == _SYNC_HI
    parts: list[tuple[Any, str]] = [(np.arange(n), "groups")]
    if _USE_SPANS:
        parts = [(np.flatnonzero(big), "groups"), (np.flatnonzero(~big), "spans")]
    for which, check in parts:
        if not len(which):
            continue
        o, ln = offs[which], lens[which]
        if check == "groups":
            order = np.argsort(ln, kind="stable")
            cuts = np.flatnonzero(np.diff(ln[order])) + 1
            for sel in np.split(order, cuts):
                ok[which[sel]] = _crc_ok(b, o[sel], int(ln[sel[0]]))
            continue
        view = memoryview(buf)
        ends = o + ln
        cuts = (np.flatnonzero(o[1:] != ends[:-1]) + 1).tolist()
        starts, stops = o.tolist(), ends.tolist()
        todo = list(zip([0, *cuts], [*cuts, len(o)], strict=True))
        while todo:
            lo, hi = todo.pop()
            start, stop = starts[lo], stops[hi - 1]
            crc = 0
            for at in range(start, stop, _SPAN_CHUNK):
                crc = crc16(view[at : min(stop, at + _SPAN_CHUNK)], crc)
            if crc == 0:
                continue
            if hi - lo == 1:
                ok[which[lo]] = False
                continue
            mid = (lo + hi) // 2
            todo += [(lo, mid), (mid, hi)]
    return ok


def _rows(b: Any, offs: Any, width: int) -> Any:
    """The ``width`` bytes at each offset, as the rows of a new array."""
    np = _np
    if not len(offs):
        return np.zeros((0, width), np.uint8)
    return np.lib.stride_tricks.sliding_window_view(b, width)[offs]


def _crc_rows(rows: Any, body: int, tab: Any) -> Any:
    """The CRC-16 of the first ``body`` bytes of each row, a column at a time."""
    np = _np
    crc = np.zeros(len(rows), np.uint16)
    for i in range(body):
        crc ^= tab[body - 1 - i][rows[:, i]]
    return crc
