"""LSF logs with the package of their own spec: the library under ``imcgen log``.

A log is always read with a spec that fits it, and says which (``opened_log``): the one
given (``--spec``); else the log's own ``IMC.xml.gz`` (DUNE writes it beside the data);
else the full LSTS spec imcgen ships (``imcgen/data/IMC-5.4.31.xml.gz``), when the log's
packets fit it: every message id in it, every size the message's (fixed, or at least
its minimum). A log that fits no spec is refused with the ``--spec`` hint, never read
with a package that does not know its messages. The package for the spec is chosen by
``imcgen.tools.packages.package_for``: the installed ``imc`` when its wire fingerprints
are the spec's, else a pure-Python package generated from the spec and cached by its
MD5 (``$IMCGEN_CACHE_DIR/packages/``, else ``$XDG_CACHE_HOME/imcgen/packages/``, else
``~/.cache/imcgen/packages/``), so a second run costs nothing. The reading itself is
the package's ``imc.lsf``.

From Python, ``imcgen.tools.log.open(path, spec=None)`` gives that reader.
"""

from __future__ import annotations

from imcgen.tools.log.export import (
    CatResult,
    Decoded,
    _cell,
    _dumps,
    _fields_of,
    _message_rows,
    _parquet_one,
    _partition,
    _raw_json,
    cat,
    decode_lines,
    dump_lines,
    export_csv,
    export_jsonl,
    export_parquet,
    export_parquet_one,
    has_numpy,
    message_names,
    read_stdin_chunks,
    system_name,
    text_cell,
)
from imcgen.tools.log.info import (
    LogInfo,
    PartialResult,
    format_info,
    info,
    spec_used,
)
from imcgen.tools.log.opening import (
    DATA_NAMES,
    FIT_SAMPLE,
    HEADER_COLUMNS,
    PARTIAL,
    SPEC_NAMES,
    LogCommandError,
    OpenLog,
    _data_file,
    _misfits,
    _probe,
    find_logs,
    find_spec,
    installed_package,
    is_log_error,
    open_log,
    opened_log,
    package_for,
    read_all,
    spec_bytes,
)
from imcgen.tools.log.progress import (
    Progress,
)
from imcgen.tools.log.times import (
    EPOCH_FLOOR,
    When,
    parse_when,
    resolve,
)

__all__ = [
    "DATA_NAMES",
    "EPOCH_FLOOR",
    "FIT_SAMPLE",
    "HEADER_COLUMNS",
    "PARTIAL",
    "SPEC_NAMES",
    "CatResult",
    "Decoded",
    "LogCommandError",
    "LogInfo",
    "OpenLog",
    "PartialResult",
    "Progress",
    "When",
    "_cell",
    "_data_file",
    "_dumps",
    "_fields_of",
    "_message_rows",
    "_misfits",
    "_parquet_one",
    "_partition",
    "_probe",
    "_raw_json",
    "cat",
    "decode_lines",
    "dump_lines",
    "export_csv",
    "export_jsonl",
    "export_parquet",
    "export_parquet_one",
    "find_logs",
    "find_spec",
    "format_info",
    "has_numpy",
    "info",
    "installed_package",
    "is_log_error",
    "message_names",
    "open_log",
    "opened_log",
    "package_for",
    "parse_when",
    "read_all",
    "read_stdin_chunks",
    "resolve",
    "spec_bytes",
    "spec_used",
    "system_name",
    "text_cell",
]
