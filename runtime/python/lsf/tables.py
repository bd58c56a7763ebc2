"""One message of a log as columns (numpy arrays): ``Table``, and its columns made
from what the reader gives (``_Columns``): the compiled module's row gatherer, blocks
of packets read vectorised from their bytes, or messages decoded one by one.
"""

from __future__ import annotations

import json
import sys
from collections import Counter
from collections.abc import Sequence
from typing import Any

from .. import Message, Skipped
from .base import (
    _SYNC_HI,
    FOOTER_SIZE,
    HEADER_SIZE,
    LogError,
    LogStats,
    Packet,
    _Filter,
    _np,
    _optional,
)
from .crc import _rows
from .headers import _HEADER_LAYOUT, _HEADER_TYPES, HEADER_COLUMNS, _headers, _selected
from .scan import _Block

# -- tables ------------------------------------------------------------------------------------

_NUMPY_TYPES = {
    "int8_t": "i1",
    "uint8_t": "u1",
    "int16_t": "i2",
    "uint16_t": "u2",
    "int32_t": "i4",
    "uint32_t": "u4",
    "int64_t": "i8",
    "fp32_t": "f4",
    "fp64_t": "f8",
}
_SIZES = {"i1": 1, "u1": 1, "i2": 2, "u2": 2, "i4": 4, "u4": 4, "i8": 8, "f4": 4, "f8": 8}


class Table:
    """The packets of one message as columns: ``table["x"]`` is a numpy array, one
    value per packet; the header columns (timestamp, src, src_ent, dst, dst_ent) come
    first. Enumerated and bitfield fields are integers; ``enums[field]`` maps their
    values to names (from the log's spec, when it has one)."""

    def __init__(
        self, message: str, columns: dict[str, Any], enums: dict[str, dict[int, str]]
    ) -> None:
        self.message = message
        self.columns = columns
        self.enums = enums

    @property
    def names(self) -> list[str]:
        return list(self.columns)

    def __len__(self) -> int:
        for v in self.columns.values():
            return len(v)
        return 0

    def __getitem__(self, name: str) -> Any:
        return self.columns[name]

    def __contains__(self, name: object) -> bool:
        return name in self.columns

    def __repr__(self) -> str:
        return f"Table({self.message!r}, {len(self)} rows, columns {self.names})"

    def names_of(self, field_: str) -> list[str | None]:
        """The enumeration names of a column's values (None where a value has none)."""
        names = self.enums.get(field_, {})
        return [names.get(int(v)) for v in self.columns[field_]]

    def to_arrow(self) -> Any:
        """A pyarrow Table (enumerated columns stay integers; their names are in the
        schema's metadata as JSON)."""
        pa = _optional("pyarrow")
        if pa is None:
            raise ImportError(
                "Table.to_arrow needs pyarrow: pip install pyarrow (or imcgen[parquet])"
            )
        arrays = {}
        for k, v in self.columns.items():
            if getattr(v, "dtype", None) is not None and v.dtype.kind in "iuf":
                arrays[k] = pa.array(_native(v))
            else:
                arrays[k] = pa.array([_plain(x) for x in v])
        meta = {"imc.message": self.message}
        if self.enums:
            meta["imc.enums"] = json.dumps(
                {f: {str(i): n for i, n in vals.items()} for f, vals in self.enums.items()}
            )
        return pa.table(arrays, metadata=meta)

    def to_pandas(self) -> Any:
        pd = _optional("pandas")
        if pd is None:
            raise ImportError("Table.to_pandas needs pandas: pip install pandas")
        return pd.DataFrame(
            {
                k: (_native(v) if getattr(v, "dtype", None) is not None else v)
                for k, v in self.columns.items()
            }
        )


def _native(a: Any) -> Any:
    """An array in the machine's byte order (arrow and pandas want it)."""
    if a.dtype.byteorder not in ("=", "|") and a.dtype.byteorder != (
        "<" if sys.byteorder == "little" else ">"
    ):
        return a.astype(a.dtype.newbyteorder("="))
    return a


def _plain(v: Any) -> Any:
    """A table cell as arrow takes it: inline messages as their JSON text; a text that
    is not UTF-8 as its bytes read as Latin-1 (one character per byte, as the
    canonical JSON writes texts), so that no byte is lost."""
    if isinstance(v, str):
        try:
            v.encode("utf-8")
        except UnicodeEncodeError:
            return v.encode("utf-8", "surrogateescape").decode("latin-1")
        return v
    if isinstance(v, Message):
        return json.dumps({"abbrev": v.ABBREV, "fields": v.to_dict()["fields"]})
    if isinstance(v, list):
        return json.dumps(
            [
                None if x is None else {"abbrev": x.ABBREV, "fields": x.to_dict()["fields"]}
                for x in v
            ]
        )
    return v


class _Columns:
    """The columns of one message's table as its packets come in: the fields asked for
    (checked here), and, for a fixed-size message, where each column lies in the
    packet (``layout``, for the vectorised reads)."""

    def __init__(
        self, cls: type[Message], abbrev: str, fields: Sequence[str] | None, header: bool
    ) -> None:
        infos = list(cls._FIELDS)
        keys = [fi.key for fi in infos]
        if fields is None:
            wanted = keys
        else:
            wanted = list(fields)
            unknown = [f for f in wanted if f not in keys and f not in HEADER_COLUMNS]
            if unknown:
                raise LogError(f"{abbrev} has no field {unknown[0]!r} (fields: {', '.join(keys)})")
            wanted = [f for f in wanted if f not in HEADER_COLUMNS]
        hdr = list(HEADER_COLUMNS) if header else []
        self._infos = infos
        self._hdr = hdr
        #: the message's fields asked for (the header columns apart)
        self.wanted = wanted
        #: every column, in the table's order
        self.names = [*hdr, *wanted]
        self._pieces: dict[str, list[Any]] = {k: [] for k in self.names}
        #: a fixed-size packet's size, and each column's name, numpy type and offset in
        #: it (None and empty for a message of variable size)
        self.itemsize: int | None = None
        self.layout: list[tuple[str, str, int]] = []
        fixed = cls.FIXED_SIZE
        if fixed is not None:
            self.itemsize = HEADER_SIZE + fixed
            self.layout = [(k, t, o) for k, t, o in _HEADER_LAYOUT if k in hdr]
            pos = HEADER_SIZE
            for fi in infos:
                t = _NUMPY_TYPES[fi.wire]
                self.layout.append((fi.key, t, pos))
                pos += _SIZES[t]

    def add_block(self, found: _Block, f: _Filter) -> int:
        """The packets of a block that pass the filter, read vectorised from their
        bytes (a fixed-size message); returns how many of them are too short to hold
        it (given raw)."""
        np = _np
        assert np is not None and self.itemsize is not None
        block = found
        if isinstance(found.offsets, list):  # read by the framer alone
            block = found._replace(
                offsets=np.asarray(found.offsets, np.int64),
                lengths=np.asarray(found.lengths, np.int64),
                cache={},
            )
        h = _headers(block)
        sel = _selected(block, h, f)
        if not len(sel):
            return 0
        every = len(sel) == len(block.offsets)
        offs = block.offsets if every else block.offsets[sel]
        lens = block.lengths if every else block.lengths[sel]
        good = lens >= self.itemsize + FOOTER_SIZE
        short = 0
        if not good.all():
            short = int((~good).sum())
            sel, offs = sel[good], offs[good]
        if not len(offs):
            return short
        cols = _fixed_columns(block.buf, offs, self.layout, self.itemsize, self.names)
        for k, piece in self._pieces.items():
            col = cols[k]
            if piece:
                # more than one block: copies, not views that keep whole blocks alive
                if len(piece) == 1:
                    piece[0] = _native(piece[0]).copy()
                col = _native(col).copy()
            piece.append(col)
        return short

    def add(self, p: Packet, msg: Message) -> None:
        """A packet and its message, decoded (a message of variable size)."""
        for k in self._hdr:
            self._pieces[k].append(getattr(p, k))
        for fi in self._infos:
            if fi.key in self._pieces:
                self._pieces[fi.key].append(getattr(msg, fi.attr))

    def columns(self) -> dict[str, Any]:
        """The columns of what was added: numpy arrays (of objects for what is not
        a number)."""
        np = _np
        assert np is not None
        columns: dict[str, Any] = {}
        if self.itemsize is None:
            numeric: dict[str, str | None] = {
                fi.key: _NUMPY_TYPES.get(fi.wire) for fi in self._infos
            }
            numeric.update(_HEADER_TYPES)
            for k, v in self._pieces.items():
                kind = numeric.get(k)
                if kind:
                    columns[k] = np.array(v, dtype=kind)
                else:
                    arr = np.empty(len(v), dtype=object)
                    arr[:] = v
                    columns[k] = arr
            return columns
        types = dict(_HEADER_TYPES)
        for fi in self._infos:
            types[fi.key] = _NUMPY_TYPES[fi.wire]
        for k, v in self._pieces.items():
            if len(v) == 1:
                columns[k] = v[0]
            elif v:
                columns[k] = np.concatenate([_native(x) for x in v])
            else:
                columns[k] = np.zeros(0, types[k])
        return columns


def _native_records() -> Any:
    """The compiled module's row gatherer (``imc._native._lsf_records``) when this
    package runs compiled, else None."""
    from .. import IMPLEMENTATION

    if IMPLEMENTATION != "native":
        return None
    # the package this module is in (imc, unless imported under another name)
    package = __name__.rsplit(".", 2)[0]
    native = sys.modules.get(f"{package}._native")
    return getattr(native, "_lsf_records", None)


def _native_rows(
    source: bytes | str, verify_crc: bool, ident: int, f: _Filter, cols: _Columns
) -> tuple[dict[str, Any], LogStats] | None:
    """The columns of a fixed-size message read in Rust (the compiled module), and
    the stats of that read: the log (its bytes, or its data file's path) framed,
    filtered and each row's bytes gathered there, no Python object per message; the
    columns are views through one structured dtype (of the log's bytes themselves
    when the rows lie there evenly spaced and little-endian, as in the pure path, else
    of the rows copied once); plain, gzip and bzip2 logs alike (the reader does not
    ask for a log it keeps in memory, or when numpy is turned off). None when it does
    not apply (the pure implementation, a message of variable size) or when the read
    was not clean (a cut or corrupt stream, whose problems and error the pure path
    reports in its own words): the caller then reads the log itself."""
    np = _np
    records = _native_records()
    if np is None or records is None or cols.itemsize is None:
        return None
    layout, itemsize, wanted = cols.layout, cols.itemsize, cols.names
    # every multi-byte field of the row, header ones included, is swapped in a
    # big-endian packet
    swaps = [(o, _SIZES[t]) for _, t, o in layout if _SIZES[t] > 1]
    got = records(
        source,
        ident,
        itemsize,
        swaps,
        None if f.src is None else sorted(f.src),
        None if f.src_ent is None else sorted(f.src_ent),
        f.start,
        f.end,
        verify_crc,
    )
    rows_buf, rows, first, step, short, packets, counts, skipped, times, members = got[:10]
    problems, error = got[10:]
    if problems or error is not None:
        return None
    st = LogStats(packets, Counter(counts), Counter(), [Skipped(*s) for s in skipped])
    st.gzip_members = members
    if times is not None:
        st.first_time, st.last_time, st.min_time, st.max_time = times
    if short:
        st.raw[ident] += short
    want = [x for x in layout if x[0] in wanted]
    dtype = np.dtype(
        {
            "names": [k for k, _, _ in want],
            "formats": ["<" + t if _SIZES[t] > 1 else t for _, t, _ in want],
            "offsets": [o for _, _, o in want],
            "itemsize": itemsize,
        }
    )
    if rows_buf is not None:
        rec = np.frombuffer(rows_buf, dtype, count=rows)
    elif rows:
        # evenly spaced little-endian rows: a strided view of the log's bytes, no copy
        rec = np.ndarray((rows,), dtype, buffer=source, offset=first, strides=(step,))
    else:
        rec = np.zeros(0, dtype)
    return {k: rec[k] for k in wanted}, st


def _fixed_columns(
    buf: bytes, offs: Any, layout: list[tuple[str, str, int]], itemsize: int, wanted: list[str]
) -> dict[str, Any]:
    """Columns of fixed-size packets at ``offs``: a structured dtype over their bytes
    (a strided view when the packets are evenly spaced, else their bytes gathered),
    one per byte order."""
    np = _np
    assert np is not None
    b = np.frombuffer(buf, np.uint8)
    n = len(offs)
    want = [x for x in layout if x[0] in wanted]

    def dtype(e: str) -> Any:
        return np.dtype(
            {
                "names": [k for k, _, _ in want],
                "formats": [e + t if _SIZES[t] > 1 else t for _, t, _ in want],
                "offsets": [o for _, _, o in want],
                "itemsize": itemsize,
            }
        )

    big = b[offs] == _SYNC_HI
    out: dict[str, Any] = {}
    if not big.any() or big.all():
        e = ">" if big.any() else "<"
        step = int(offs[1] - offs[0]) if n > 1 else 0
        if n > 1 and step >= itemsize and bool(np.all(np.diff(offs) == step)):
            rec = np.ndarray((n,), dtype(e), buffer=buf, offset=int(offs[0]), strides=(step,))
        else:
            rec = _rows(b, offs, itemsize).view(dtype(e)).reshape(n)
        for k, _, _ in want:
            out[k] = rec[k]
        return out
    raw = _rows(b, offs, itemsize)
    little = raw[~big].view(dtype("<")).reshape(-1)
    swapped = raw[big].view(dtype(">")).reshape(-1)
    for k, t, _ in want:
        col = np.empty(n, np.dtype(t))
        col[~big] = little[k]
        col[big] = swapped[k]
        out[k] = col
    return out
