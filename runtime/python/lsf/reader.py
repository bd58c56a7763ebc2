"""Reading a log: ``LogReader`` over a folder, a data file or bytes, its filters and
the comparison of the log's own spec with this package's.
"""

from __future__ import annotations

import os
import warnings
from collections import Counter
from collections.abc import Iterable, Iterator, Sequence
from pathlib import Path
from typing import Any, Self

from .. import SPEC_MD5, SPEC_VERSION, WIRE_FINGERPRINTS, IMCError, Message, decode
from .base import _BY_ABBREV, _BY_ID, LogError, LogStats, LogWarning, Packet, _Filter, _np, _set
from .decompress import _chunks
from .headers import _headers, _selected
from .scan import _Block, _Scanner
from .spec import LogSpec, _holds
from .tables import Table, _Columns, _native_rows

#: names of a log folder's data file, in the order they are looked for
DATA_NAMES = ("Data.lsf.gz", "Data.lsf", "Data.lsf.bz2")
SPEC_NAMES = ("IMC.xml.gz", "IMC.xml")
#: decompressed bytes indexed at once (a block); a packet may span two blocks
BLOCK_SIZE = 8 << 20


class LogReader:
    """An LSF log: a folder (with its own spec) or a data file.

    ``packets()``, ``messages()`` and ``table()`` read the log from its start each
    time they are called; each takes the same filters, applied to the header
    before anything is decoded: ``message`` (an abbrev, id or class, or several),
    ``src``, ``src_ent`` (one or several), ``start`` and ``end`` (timestamps,
    inclusive, exclusive).

    ``spec``: the log's spec (a path or a ``LogSpec``) when it is not beside the data.
    ``use_numpy``: False reads with ``imc.Framer`` alone (the default uses numpy when
    it is installed). ``verify_crc=False`` trusts the log: with numpy, packets that
    follow each other back to back are taken without checking their CRCs (a packet
    that does not start where the last one ended is still found by the framer, CRC
    checked). ``fingerprints``: the wire fingerprints to compare the log's spec with
    (default this package's ``WIRE_FINGERPRINTS``)."""

    def __init__(
        self,
        source: str | os.PathLike[str] | bytes,
        *,
        spec: str | os.PathLike[str] | LogSpec | None = None,
        use_numpy: bool | None = None,
        verify_crc: bool = True,
        fingerprints: dict[int, str] | None = None,
    ) -> None:
        self._spec_problems: list[str] = []
        self._read_problems: list[str] = []
        self.stats = LogStats()
        self._use_numpy = use_numpy
        self._verify_crc = verify_crc
        self._bytes: bytes | None = None
        self.folder: Path | None = None
        self.data_path: Path | None = None
        self.spec_path: Path | None = None
        if isinstance(source, (bytes, bytearray, memoryview)):
            self._bytes = bytes(source)
            self.name = "<bytes>"
        else:
            path = Path(source)
            self.name = str(path)
            if path.is_dir():
                self.folder = path
                found = [path / n for n in DATA_NAMES if (path / n).is_file()]
                if not found:
                    raise LogError(f"{path}: not a log folder (no {' or '.join(DATA_NAMES)})")
                self.data_path = found[0]
                specs = [path / n for n in SPEC_NAMES if (path / n).is_file()]
                self.spec_path = specs[0] if specs else None
            elif path.is_file():
                self.data_path = path
                for n in SPEC_NAMES:
                    if (path.parent / n).is_file():
                        self.spec_path = path.parent / n
                        break
            else:
                raise LogError(f"{path}: no such file or folder")
        self.log_spec: LogSpec | None = None
        if isinstance(spec, LogSpec):
            self.log_spec = spec
        elif spec is not None:
            self.log_spec = LogSpec.load(spec)
        elif self.spec_path is not None:
            try:
                self.log_spec = LogSpec.load(self.spec_path)
            except (LogError, OSError) as e:
                raise LogError(f"{self.spec_path}: unreadable spec: {e}") from None
        self.package_fingerprints = WIRE_FINGERPRINTS if fingerprints is None else fingerprints
        #: ids this package decodes in this log
        self.decodable: frozenset[int]
        #: message names of the log's spec whose layout differs from this package's
        self.differ: list[str] = []
        #: message names of the log's spec this package does not have
        self.missing: list[str] = []
        self._compare()

    # -- the log's spec against this package --

    def _compare(self) -> None:
        mine = self.package_fingerprints
        ls = self.log_spec
        if ls is None:
            self.decodable = frozenset(i for i in _BY_ID if i in mine or not mine)
            return
        ok = set()
        for ident, fp in sorted(ls.fingerprints.items()):
            theirs = mine.get(ident)
            if ident not in _BY_ID or theirs is None:
                self.missing.append(ls.names[ident])
            elif theirs != fp:
                self.differ.append(ls.names[ident])
            else:
                ok.add(ident)
        # a message that may hold one laid out differently inline is not decoded either
        # (a message this package lacks inline fails to decode: that packet comes out raw)
        through: list[str] = []
        bad = {i for i in ls.fingerprints if i not in ok and ls.names[i] in self.differ}
        while bad:
            more = {i for i in ok if i in ls.inline and _holds(ls.inline[i], bad)}
            ok -= more
            through += [ls.names[i] for i in sorted(more)]
            bad = more
        self.differ += through
        self.decodable = frozenset(ok)
        if self.differ or self.missing:
            parts = []
            if self.differ:
                direct = self.differ[: len(self.differ) - len(through)]
                text = f"laid out differently: {', '.join(direct)}"
                if through:
                    text += f" (and, holding those inline: {', '.join(through)})"
                parts.append(text)
            if self.missing:
                parts.append(f"not in this package: {', '.join(self.missing)}")
            text = (
                f"{self.name}: the log's spec (IMC {ls.version}, MD5 {ls.md5}) and this "
                f"package (IMC {SPEC_VERSION}, MD5 {SPEC_MD5}) differ; these messages come "
                f"out raw: {'; '.join(parts)}"
            )
            self._spec_problems.append(text)
            warnings.warn(text, LogWarning, stacklevel=3)

    @property
    def problems(self) -> list[str]:
        """What was read around: the spec comparison's warning, and those of the last
        read (a cut gzip stream, ...)."""
        return self._spec_problems + self._read_problems

    @property
    def compatible(self) -> bool:
        """Whether every message of the log's spec decodes with this package."""
        return not self.differ and not self.missing

    def name_of(self, mgid: int) -> str:
        """The message's abbrev (the log's spec first), or its id as text."""
        if self.log_spec is not None and mgid in self.log_spec.names:
            return self.log_spec.names[mgid]
        cls = _BY_ID.get(mgid)
        return cls.ABBREV if cls is not None else str(mgid)

    def id_of(self, message: str | int | type[Message]) -> int:
        if isinstance(message, int):
            return message
        if isinstance(message, type):
            return int(message.ID)
        if self.log_spec is not None:
            for i, a in self.log_spec.names.items():
                if a == message:
                    return i
        cls = _BY_ABBREV.get(message)
        if cls is None:
            if message.isdigit():
                return int(message)
            raise LogError(f"no message {message!r} in the log's spec or this package")
        return int(cls.ID)

    # -- blocks --

    def _raw_chunks(self, stats: LogStats) -> Iterator[bytes]:
        if self._bytes is not None:
            yield self._bytes
            return
        assert self.data_path is not None
        yield from _chunks(self.data_path, self._read_problems, stats)

    def load(self) -> Self:
        """Reads the log once and keeps its packets in memory: later reads do not
        read or decompress the file again.

        A fault that ends the read (a corrupt compressed stream) does not raise
        here: every packet read before it is kept, ``stats`` counts them, and the
        fault's text is the last of ``problems`` (later reads give the kept packets
        and raise nothing). Calling it again does nothing."""
        if self._kept is None:
            blocks: list[_Block] = []
            try:
                blocks.extend(self._blocks())
            except LogError as e:
                self._read_problems.append(str(e))
            self._kept = (blocks, self.stats, list(self._read_problems))
        return self

    @property
    def loaded(self) -> bool:
        """Whether the log is kept in memory (``load()``)."""
        return self._kept is not None

    _kept: tuple[list[_Block], LogStats, list[str]] | None = None

    def headers(self) -> Iterator[dict[str, Any]]:
        """The header columns of every packet of the log, from its start, a block
        of packets at a time: dicts of ``mgid`` and ``HEADER_COLUMNS`` (timestamp,
        src, src_ent, dst, dst_ent), one item per packet in log order (numpy arrays,
        or lists without numpy), nothing decoded and no filter. ``stats`` is filled
        as by ``packets()``; a fault of the log raises LogError after the blocks
        before it (after ``load()``, the kept blocks are given and nothing raises)."""
        for block in self._blocks():
            if len(block.offsets):
                yield _headers(block)

    def _blocks(self) -> Iterator[_Block]:
        """Blocks of found packets; resets and fills ``stats``."""
        if self._kept is not None:
            blocks, st, problems = self._kept
            self.stats = LogStats(
                st.packets,
                Counter(st.counts),
                Counter(),
                list(st.skipped),
                st.first_time,
                st.last_time,
                st.min_time,
                st.max_time,
                st.gzip_members,
            )
            self._read_problems[:] = problems
            yield from blocks
            return
        self.stats = LogStats()
        self._read_problems.clear()
        scanner = _Scanner(self._use_numpy, self._verify_crc)
        pending: list[bytes] = []
        size = 0
        chunks = self._raw_chunks(self.stats)
        done = False
        while not done:
            try:
                chunk = next(chunks)
            except StopIteration:
                done = True
                chunk = b""
            except LogError:
                # what came before the damage is still given, then the error
                yield self._count(scanner, scanner.feed(b"".join(pending), True))
                self.stats.skipped = scanner.skipped
                raise
            if chunk:
                pending.append(chunk)
                size += len(chunk)
            if size >= BLOCK_SIZE or done:
                data = pending[0] if len(pending) == 1 else b"".join(pending)
                pending, size = [], 0
                yield self._count(scanner, scanner.feed(data, done))
        self.stats.skipped = scanner.skipped
        for text in self._read_problems:
            warnings.warn(text, LogWarning, stacklevel=4)

    def _count(self, scanner: _Scanner, block: _Block) -> _Block:
        st = self.stats
        st.skipped = scanner.skipped
        n = len(block.offsets)
        if not n:
            return block
        st.packets += n
        h = _headers(block)
        if _np is not None and not isinstance(h["mgid"], list):
            per_id = _np.bincount(h["mgid"], minlength=1)
            ids = _np.flatnonzero(per_id)
            st.counts.update({int(i): int(per_id[i]) for i in ids})
            t = h["timestamp"]
            tmin, tmax = float(t.min()), float(t.max())
            first, last = float(t[0]), float(t[-1])
        else:
            st.counts.update(h["mgid"])
            t = h["timestamp"]
            tmin, tmax, first, last = min(t), max(t), t[0], t[-1]
        if st.first_time is None:
            st.first_time = first
        st.last_time = last
        st.min_time = tmin if st.min_time is None else min(st.min_time, tmin)
        st.max_time = tmax if st.max_time is None else max(st.max_time, tmax)
        return block

    def _filter(
        self,
        message: Any,
        src: int | Iterable[int] | None,
        src_ent: int | Iterable[int] | None,
        start: float | None,
        end: float | None,
    ) -> _Filter:
        ids = None
        if message is not None:
            items = [message] if isinstance(message, (str, int, type)) else list(message)
            ids = frozenset(self.id_of(m) for m in items)
        return _Filter(ids, _set(src), _set(src_ent), start, end)

    # -- the public readers --

    def packets(
        self,
        message: Any = None,
        *,
        src: int | Iterable[int] | None = None,
        src_ent: int | Iterable[int] | None = None,
        start: float | None = None,
        end: float | None = None,
    ) -> Iterator[Packet]:
        """The packets that pass the filters, raw, in log order."""
        f = self._filter(message, src, src_ent, start, end)
        for block in self._blocks():
            h = _headers(block)
            sel = _selected(block, h, f)
            buf, base = block.buf, block.base
            offs, lens = block.offsets, block.lengths
            mg, ts, sr, se, ds, de = (
                h["mgid"],
                h["timestamp"],
                h["src"],
                h["src_ent"],
                h["dst"],
                h["dst_ent"],
            )
            if _np is not None and not isinstance(mg, list):
                sel = sel.tolist()
                offs, lens = offs.tolist(), lens.tolist()
                mg, ts, sr, se, ds, de = (
                    mg.tolist(),
                    ts.tolist(),
                    sr.tolist(),
                    se.tolist(),
                    ds.tolist(),
                    de.tolist(),
                )
            where = block.positions
            for i in sel:
                o = offs[i]
                yield Packet(
                    base + o if where is None else where[i],
                    mg[i],
                    ts[i],
                    sr[i],
                    se[i],
                    ds[i],
                    de[i],
                    buf[o : o + lens[i]],
                )

    def messages(
        self,
        message: Any = None,
        *,
        src: int | Iterable[int] | None = None,
        src_ent: int | Iterable[int] | None = None,
        start: float | None = None,
        end: float | None = None,
    ) -> Iterator[Message | Packet]:
        """The messages that pass the filters, decoded; a packet this package does
        not decode (unknown id, a layout that differs from the log's spec, or a
        payload that does not decode) is given as a raw ``Packet`` and counted in
        ``stats.raw``."""
        ok = self.decodable
        for p in self.packets(message, src=src, src_ent=src_ent, start=start, end=end):
            if p.mgid in ok:
                try:
                    yield decode(p.data)
                    continue
                except IMCError:
                    pass
            self.stats.raw[p.mgid] += 1
            yield p

    def table(
        self,
        message: str | int | type[Message],
        fields: Sequence[str] | None = None,
        *,
        src: int | Iterable[int] | None = None,
        src_ent: int | Iterable[int] | None = None,
        start: float | None = None,
        end: float | None = None,
        header: bool = True,
    ) -> Table:
        """The packets of one message as columns (see ``read_table``)."""
        if _np is None:
            raise ImportError("read_table needs numpy: pip install numpy")
        ident = self.id_of(message)
        abbrev = self.name_of(ident)
        cls = _BY_ID.get(ident)
        if cls is None or ident not in self.decodable:
            raise LogError(
                f"{abbrev}: this package does not decode it in this log "
                f"({'not in the package' if cls is None else 'its layout differs from the log spec'})"
            )
        cols = _Columns(cls, abbrev, fields, header)
        enums = {}
        if self.log_spec is not None:
            enums = {
                k: v for k, v in self.log_spec.enums.get(abbrev, {}).items() if k in cols.wanted
            }
        f = self._filter(ident, src, src_ent, start, end)
        # a fixed-size message: its rows gathered by the compiled module, else read
        # vectorised from the blocks' bytes; any other: decoded one by one
        if cols.itemsize is not None:
            if not self.loaded and self._use_numpy is not False:
                source = self._bytes if self._bytes is not None else str(self.data_path)
                native = _native_rows(source, self._verify_crc, ident, f, cols)
                if native is not None:
                    self.stats = native[1]
                    self._read_problems.clear()
                    return Table(abbrev, native[0], enums)
            for block in self._blocks():
                short = cols.add_block(block, f)
                if short:
                    self.stats.raw[ident] += short
        else:
            for p in self.packets(ident, src=src, src_ent=src_ent, start=start, end=end):
                try:
                    msg = decode(p.data)
                except IMCError:
                    self.stats.raw[ident] += 1
                    continue
                cols.add(p, msg)
        return Table(abbrev, cols.columns(), enums)

    def __iter__(self) -> Iterator[Message | Packet]:
        return self.messages()

    def __enter__(self) -> Self:
        return self

    def __exit__(self, *exc: object) -> None:
        return None

    def close(self) -> None:
        return None


def read_table(
    log: str | os.PathLike[str] | bytes | LogReader,
    message: str | int | type[Message],
    fields: Sequence[str] | None = None,
    **filters: Any,
) -> Table:
    """The packets of one message in a log as columns (numpy arrays): the header
    columns (timestamp, src, src_ent, dst, dst_ent) and the message's fields (all,
    or ``fields``); filters as ``LogReader.packets``. Fixed-size messages are read
    vectorised from the packets' bytes; others are decoded one by one."""
    reader = log if isinstance(log, LogReader) else LogReader(log)
    return reader.table(message, fields, **filters)


def open(source: str | os.PathLike[str] | bytes, **kwargs: Any) -> LogReader:
    """A log folder or data file (``Data.lsf``, ``.lsf.gz``, ``.lsf.bz2``), or the bytes
    of an uncompressed log."""
    return LogReader(source, **kwargs)
