"""LSF logs with the package of their own spec: the reader and exporters
(``reader``), the OpenUSD stage (``usd``), the quick-look plot (``plot``), the files for
scientists and maps (``formats``: ``netcdf``, ``matlab``, ``maps``, over ``tracks`` and
``geodesy``)."""

from imcgen.tools.log.formats import export_one
from imcgen.tools.log.reader import export_parquet_one

__all__ = ["export_one", "export_parquet_one"]
