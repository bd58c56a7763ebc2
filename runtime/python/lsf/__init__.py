"""LSF logs: DUNE's log files, read and written.

DUNE logs into a folder ``log/<system>/<date>/<time>[_<label>]/`` holding
``Data.lsf.gz`` (the packets back to back, no file header; the gzip stream is made of
many members), ``IMC.xml.gz`` (the spec DUNE was built with), ``Config.ini`` and
``Output.txt``. This package opens such a folder or a data file (``.lsf``, ``.lsf.gz``
with any number of members, ``.lsf.bz2``; the compression is told by the first bytes,
not the name) and gives its packets, raw or decoded, and tables of one message::

    from imc import lsf
    with lsf.open("log/lauv-xplore-1/20261217/082435_rows") as log:
        for msg in log.messages("EstimatedState", src=0x1E, start=t0, end=t1):
            ...
        table = log.table("EstimatedState", fields=["x", "y", "depth"])  # numpy columns
    lsf.read_table(path, "EstimatedState").to_pandas()

Nothing is lost silently:

- Bytes that are not packets (garbage, a bad CRC, a packet cut short) are skipped
  with the rules of ``imc.Framer`` and counted in ``log.stats.skipped``.
- A gzip stream cut short yields every packet before the cut and a ``LogWarning``
  (``log.problems`` keeps it); a corrupt one raises ``LogError`` after every packet
  before the damage has been yielded.
- A packet whose id this package does not know, or whose layout differs between
  the log's own spec and this package (compared through the wire fingerprints), is
  given as a raw ``Packet`` and counted in ``log.stats.raw``; one warning names the
  messages of the log's spec that this package will not decode.

This package is the same in both implementations of the package (pure Python and
compiled): it uses the package's API (decode, encode, the message classes and their
``_FIELDS``, the framer, the wire fingerprints), which both have. Reading is fastest with numpy
installed (packets are then found and checked vectorised, and fixed-size messages
become columns without one Python object per message); without numpy it uses
``imc.Framer``. ``Table.to_arrow()`` needs pyarrow and ``Table.to_pandas()`` pandas.

The package's modules, from the bottom up: ``base`` (sizes, errors, ``Packet``, the
statistics), ``spec`` (the log's own IMC.xml), ``decompress`` (gzip members, bz2),
``crc`` and ``scan`` (finding and checking packets, vectorised with numpy),
``headers`` (a block's header columns, the header filter), ``tables`` (``Table``,
and its columns made from what the reader gives), ``reader`` (``LogReader``,
``open``, ``read_table``) and ``writer`` (``LogWriter``); each imports only those
before it. This module gives their public names.
"""

from __future__ import annotations

# the public names (``__all__``), and the constants and the message tables that code
# outside this package has read, as they were when this was one module (values: to
# change one in a test, set it on the module that reads it, such as
# ``reader.BLOCK_SIZE``)
from .base import _BY_ABBREV as _BY_ABBREV
from .base import _BY_ID as _BY_ID
from .base import FOOTER_SIZE as FOOTER_SIZE
from .base import HEADER_SIZE as HEADER_SIZE
from .base import MAX_PACKET_SIZE as MAX_PACKET_SIZE
from .base import LogError, LogStats, LogWarning, Packet
from .headers import HEADER_COLUMNS as HEADER_COLUMNS
from .reader import BLOCK_SIZE as BLOCK_SIZE
from .reader import DATA_NAMES as DATA_NAMES
from .reader import SPEC_NAMES as SPEC_NAMES
from .reader import LogReader, open, read_table
from .spec import LogSpec
from .tables import Table
from .writer import LogWriter

__all__ = [
    "LogError",
    "LogReader",
    "LogSpec",
    "LogStats",
    "LogWarning",
    "LogWriter",
    "Packet",
    "Table",
    "open",
    "read_table",
]
