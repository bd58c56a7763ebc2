"""Writing a log: ``LogWriter``, plain, gzip (a new member every so many bytes, as
DUNE does) or bz2, and a log folder with its spec.
"""

from __future__ import annotations

import builtins
import bz2
import gzip
import os
from collections.abc import Iterable
from pathlib import Path
from typing import Any, BinaryIO, Self

from .. import Frame, Message, encode
from .base import Packet


class LogWriter:
    """Writes an LSF data file: messages (encoded), packets or packet bytes, back to
    back. ``compress``: "gzip", "bz2" or None; by default from the name's suffix.
    ``folder=True`` treats the path as a log folder: ``Data.lsf.gz`` inside it, and
    ``spec`` (the XML bytes of the spec) as its ``IMC.xml.gz``. A gzip file gets a new
    member every ``member_size`` bytes of data, as DUNE's do."""

    def __init__(
        self,
        path: str | os.PathLike[str] | BinaryIO,
        *,
        compress: str | None = "auto",
        byte_order: str = "little",
        folder: bool = False,
        spec: bytes | None = None,
        member_size: int = 128 << 10,
    ) -> None:
        self._own = False
        self.byte_order = byte_order
        self.packets = 0
        self._member_size = member_size
        self._member = 0
        if isinstance(path, (str, os.PathLike)):
            p = Path(path)
            if folder:
                p.mkdir(parents=True, exist_ok=True)
                if spec is not None:
                    (p / "IMC.xml.gz").write_bytes(gzip.compress(spec, mtime=0))
                p = p / ("Data.lsf.gz" if compress in ("auto", "gzip") else "Data.lsf")
                compress = "gzip" if compress in ("auto", "gzip") else compress
            if compress == "auto":
                compress = "gzip" if p.suffix == ".gz" else "bz2" if p.suffix == ".bz2" else None
            self.path: Path | None = p
            self._raw: BinaryIO = builtins.open(p, "wb")  # noqa: SIM115 - closed by close()
            self._own = True
        else:
            self.path = None
            self._raw = path
            if compress == "auto":
                compress = None
        self.compress = compress
        self._out: Any
        if compress == "gzip":
            self._out = gzip.GzipFile(fileobj=self._raw, mode="wb", mtime=0)
        elif compress == "bz2":
            self._out = bz2.BZ2File(self._raw, "wb")
        elif compress is None:
            self._out = self._raw
        else:
            raise ValueError(f"compress must be 'gzip', 'bz2' or None, not {compress!r}")

    def write(self, item: Message | Packet | bytes | Frame) -> None:
        if isinstance(item, (Packet, Frame)):
            data = item.data
        elif isinstance(item, (bytes, bytearray, memoryview)):
            data = bytes(item)
        else:
            data = encode(item, byte_order=self.byte_order)
        self._out.write(data)
        self.packets += 1
        if self.compress == "gzip":
            self._member += len(data)
            if self._member >= self._member_size:
                self._new_member()

    def _new_member(self) -> None:
        self._out.close()
        self._out = gzip.GzipFile(fileobj=self._raw, mode="wb", mtime=0)
        self._member = 0

    def write_all(self, items: Iterable[Message | Packet | bytes | Frame]) -> int:
        n = 0
        for item in items:
            self.write(item)
            n += 1
        return n

    def close(self) -> None:
        if self._out is not self._raw:
            self._out.close()
        if self._own:
            self._raw.close()
        else:
            self._raw.flush()

    def __enter__(self) -> Self:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()
