"""LSF logs with the package of their own spec: the reader and exporters
(``reader``), the OpenUSD stage (``usd``), the quick-look plot (``plot``), the files for
scientists and maps (``formats``: ``netcdf``, ``matlab``, ``maps``, over ``tracks`` and
``geodesy``).

``open(path, spec=None)`` is the one call to read a log from Python::

    from imcgen.tools import log
    reader = log.open("log/lauv-xplore-1/20261217/082435_rows")
    table = reader.table("EstimatedState")        # numpy columns, as imc.lsf gives them
    for msg in reader.messages("Announce"): ...
"""

from __future__ import annotations

import os
from typing import Any

from imcgen.tools.log.formats import export_one
from imcgen.tools.log.reader import LogCommandError, export_parquet_one, opened_log

__all__ = ["LogCommandError", "export_one", "export_parquet_one", "open"]


def open(  # the name of imc.lsf.open, which this mirrors
    path: str | os.PathLike[str], spec: str | os.PathLike[str] | None = None
) -> Any:
    """The ``imc.lsf.LogReader`` of a log folder or data file, decoding with the log's own
    spec: ``spec`` (an IMC.xml or IMC.xml.gz) when given, else the ``IMC.xml.gz`` beside
    the data, else IMC 5.4.31 (shipped with imcgen) when the log's packets fit it. Its
    package is the installed ``imc`` when that lays out every message of the spec the
    same way, else one generated from the spec (cached). ``reader.imcgen_spec`` says
    which spec was used. LogCommandError (one line) when the path is no log, the spec
    is missing or broken, or no spec fits."""
    from pathlib import Path

    log = opened_log(Path(path), Path(spec) if spec is not None else None)
    from imcgen.tools.log.reader import spec_used

    log.reader.imcgen_spec = spec_used(log)
    return log.reader
