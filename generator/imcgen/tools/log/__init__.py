"""LSF logs with the package of their own spec: the reader and exporters
(``reader``), the OpenUSD stage (``usd``) and the quick-look plot (``plot``)."""

from imcgen.tools.log.reader import export_parquet_one

__all__ = ["export_parquet_one"]
