"""The stable name of the log library for code written against earlier imcgen
(``from imcgen.log import export_parquet_one``): the library is ``imcgen.tools.log``."""

from imcgen.tools.log.reader import export_parquet_one

__all__ = ["export_parquet_one"]
