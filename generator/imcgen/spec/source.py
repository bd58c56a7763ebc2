"""A spec file's bytes: a regular file of bounded size, its XML gunzipped when it is
gzipped (``IMC.xml.gz``, as every DUNE log carries it), so that neither a FIFO, nor
/dev/zero, nor a small gzip bomb can hang the loader or fill memory."""

from __future__ import annotations

from pathlib import Path

#: The largest spec file the loader reads (LSTS's IMC.xml is under 1 MiB).
MAX_SPEC_BYTES = 64 * 1024 * 1024


class Unreadable(ValueError):
    """The file is no spec the loader can read: the message says why."""


def read_spec_file(path: Path) -> bytes:
    """The file's bytes; only a regular file of at most MAX_SPEC_BYTES (so neither a
    FIFO nor /dev/zero can hang the loader or fill memory)."""
    import stat

    st = path.stat()
    if stat.S_ISDIR(st.st_mode):
        raise Unreadable("is a directory")
    if not stat.S_ISREG(st.st_mode):
        raise Unreadable("not a regular file")
    with path.open("rb") as f:
        data = f.read(MAX_SPEC_BYTES + 1)
    if len(data) > MAX_SPEC_BYTES:
        raise Unreadable(f"larger than {MAX_SPEC_BYTES} bytes")
    return gunzip(data)


def gunzip(data: bytes) -> bytes:
    """The XML of a spec that may be gzipped (``IMC.xml.gz``, as every DUNE log carries
    it; told by its first bytes, not its name): every member, at most MAX_SPEC_BYTES
    of XML, so a small file cannot fill memory."""
    import zlib

    if data[:2] != b"\x1f\x8b":
        return data
    out: list[bytes] = []
    size = 0
    rest = data
    while rest:
        d = zlib.decompressobj(31)
        try:
            piece = d.decompress(rest, MAX_SPEC_BYTES + 1 - size)
        except zlib.error as e:
            raise Unreadable(f"corrupt gzip ({e})") from None
        size += len(piece)
        out.append(piece)
        if size > MAX_SPEC_BYTES or d.unconsumed_tail:
            raise Unreadable(f"larger than {MAX_SPEC_BYTES} bytes of XML")
        if not d.eof:
            raise Unreadable("the gzip stream is cut short")
        rest = d.unused_data
        if rest and rest[:2] != b"\x1f\x8b":
            break  # bytes after the last member: ignored, as gzip(1) does
    return b"".join(out)
