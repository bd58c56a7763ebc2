"""The header columns (timestamp, source, destination, ...) of a block's packets, and
the packets that pass a header filter."""

from __future__ import annotations

import struct
from typing import Any

from .base import _SYNC_HI, HEADER_SIZE, _Filter, _np
from .crc import _rows
from .scan import _Block

_HEADER = (struct.Struct("<HHHdHBHB"), struct.Struct(">HHHdHBHB"))


_HEADER_DTYPES: dict[bool, Any] = {}


def _header_dtype(big: bool) -> Any:
    assert _np is not None
    if big not in _HEADER_DTYPES:
        e = ">" if big else "<"
        _HEADER_DTYPES[big] = _np.dtype(
            {
                "names": ["sync", "mgid", "size", "timestamp", "src", "src_ent", "dst", "dst_ent"],
                "formats": [e + "u2", e + "u2", e + "u2", e + "f8", e + "u2", "u1", e + "u2", "u1"],
                "offsets": [0, 2, 4, 6, 14, 16, 17, 19],
                "itemsize": 20,
            }
        )
    return _HEADER_DTYPES[big]


HEADER_COLUMNS = ("timestamp", "src", "src_ent", "dst", "dst_ent")
_HEADER_TYPES = {"timestamp": "f8", "src": "u2", "src_ent": "u1", "dst": "u2", "dst_ent": "u1"}
#: the header columns' numpy types and offsets in the packet
_HEADER_LAYOUT = (
    ("timestamp", "f8", 6),
    ("src", "u2", 14),
    ("src_ent", "u1", 16),
    ("dst", "u2", 17),
    ("dst_ent", "u1", 19),
)


def _headers(block: _Block) -> dict[str, Any]:
    """Header columns of a block's packets (numpy arrays, or lists without numpy)."""
    if block.cache is not None and "mgid" in block.cache:
        return block.cache
    found = _headers_of(block)
    if block.cache is not None:
        block.cache.update(found)
    return found


def _headers_of(block: _Block) -> dict[str, Any]:
    offs = block.offsets
    if _np is None or isinstance(offs, list):
        cols: dict[str, list[Any]] = {k: [] for k in ("mgid", *HEADER_COLUMNS)}
        for o in offs:
            big = block.buf[o] == _SYNC_HI
            _, mgid, _, ts, src, se, dst, de = _HEADER[big].unpack_from(block.buf, o)
            for k, v in zip(("mgid", *HEADER_COLUMNS), (mgid, ts, src, se, dst, de), strict=True):
                cols[k].append(v)
        return cols
    return _gather_headers(block.buf, offs)


def _gather_headers(buf: bytes, offs: Any) -> dict[str, Any]:
    np = _np
    assert np is not None
    b = np.frombuffer(buf, np.uint8)
    n = len(offs)
    if n == 0:
        rec = np.zeros(0, _header_dtype(False))
    elif n > 1 and bool(np.all(np.diff(offs) == offs[1] - offs[0])) and offs[1] > offs[0]:
        # evenly spaced: a strided view over the packets, no copy
        rec = np.ndarray(
            (n,),
            _header_dtype(False),
            buffer=buf,
            offset=int(offs[0]),
            strides=(int(offs[1] - offs[0]),),
        )
    else:
        rec = _rows(b, offs, HEADER_SIZE).view(_header_dtype(False)).reshape(n)
    big = np.flatnonzero(b[offs] == _SYNC_HI) if n else np.zeros(0, np.int64)
    out = {k: rec[k] for k in ("mgid", *HEADER_COLUMNS)}
    if len(big):
        out = {k: v.copy() for k, v in out.items()}
        swapped = _rows(b, offs[big], HEADER_SIZE).view(_header_dtype(True))
        for k in out:
            out[k][big] = swapped[k].reshape(len(big))
    return out


def _selected(block: _Block, h: dict[str, Any], f: _Filter) -> Any:
    """Indices of the block's packets (``h``: their header columns) that pass the
    filter."""
    n = len(block.offsets)
    if _np is not None and not isinstance(h["mgid"], list):
        keep = _np.ones(n, bool)
        for key, wanted in (("mgid", f.ids), ("src", f.src), ("src_ent", f.src_ent)):
            if wanted is None:
                continue
            if len(wanted) == 1:
                keep &= h[key] == next(iter(wanted))
            else:
                keep &= _np.isin(h[key], list(wanted))
        if f.start is not None:
            keep &= h["timestamp"] >= f.start
        if f.end is not None:
            keep &= h["timestamp"] < f.end
        return _np.flatnonzero(keep)
    return [
        i
        for i in range(n)
        if (f.ids is None or h["mgid"][i] in f.ids)
        and (f.src is None or h["src"][i] in f.src)
        and (f.src_ent is None or h["src_ent"][i] in f.src_ent)
        and (f.start is None or h["timestamp"][i] >= f.start)
        and (f.end is None or h["timestamp"][i] < f.end)
    ]
