"""The file formats of ``imcgen log export`` that write one file per log: NetCDF
(``netcdf``), MATLAB (``matlab``), KML, GPX and GeoJSON (``maps``).

One log goes to the file ``-o OUT``; several logs (a tree, an archive) to the folder
``OUT``, one file each, named as ``export --format csv`` names its folders
(``<system>_<date>_<time>.nc``). ``export_one`` is one log's work and is what a Dask
task runs (README: the fleet recipe).
"""

from __future__ import annotations

import shlex
import sys
from collections.abc import Sequence
from pathlib import Path
from typing import Any

from imcgen.tools.log import reader as lib

#: format -> the file suffix
FORMATS = {
    "netcdf": ".nc",
    "mat": ".mat",
    "kml": ".kml",
    "gpx": ".gpx",
    "geojson": ".geojson",
}


def export_one(
    fmt: str,
    log: str | Path,
    out: str | Path,
    spec: str | Path | None = None,
    messages: Sequence[str] | None = None,
    filters: dict[str, Any] | None = None,
    command: str | None = None,
) -> list[str]:
    """One log into one file of format ``fmt``; the warnings, one line each."""
    log, out = Path(log), Path(out)
    sp = Path(spec) if spec else None
    msgs = list(messages) if messages else None
    cmd = command or f"imcgen log export {shlex.quote(str(log))} --format {fmt} -o {out}"
    if fmt == "netcdf":
        from imcgen.tools.log import netcdf

        return netcdf.export_netcdf(log, out, sp, msgs, filters, cmd).warnings
    if fmt == "mat":
        from imcgen.tools.log import matlab

        return matlab.export_mat(log, out, sp, msgs, filters)
    if fmt in ("kml", "gpx", "geojson"):
        from imcgen.tools.log import maps

        return maps.export_map(fmt, log, out, sp, filters)
    raise lib.LogCommandError(f"unknown export format {fmt!r}")


def export_many(
    fmt: str,
    logs: Sequence[Path],
    out: Path | None,
    spec: Path | None,
    messages: Sequence[str] | None,
    filters: dict[str, Any],
    progress: lib.Progress | None = None,
) -> int:
    """Every log into its own file (``out`` a file for one log, else a folder); the
    warnings on stderr; the exit status (1 when a log could not be written: the
    others still are)."""
    if out is None:
        raise lib.LogCommandError(
            f"--out is needed for {fmt} (a file for one log, a folder for several)"
        )
    if len(logs) > 1:
        if out.exists() and not out.is_dir():
            raise lib.LogCommandError(f"{out}: {len(logs)} logs need a folder, not a file")
        out.mkdir(parents=True, exist_ok=True)
    command = " ".join(shlex.quote(a) for a in ["imcgen", *sys.argv[1:]])
    status = 0
    for n, log in enumerate(logs, 1):
        dest = out_path(out, log, len(logs), FORMATS[fmt])
        try:
            for w in export_one(fmt, log, dest, spec, messages, filters, command):
                print(f"imcgen log: warning: {w}", file=sys.stderr)
        except lib.LogCommandError as e:
            if len(logs) == 1:
                raise
            print(f"imcgen log: {e}", file=sys.stderr)
            status = 1
        if progress is not None:
            progress.update(n)
    return status


def out_path(out: Path, log: Path, n_logs: int, suffix: str) -> Path:
    """Where one log's file goes: ``out`` itself for one log, else
    ``out/<system>_<date>_<time>.<suffix>`` (the folder ``export --format csv`` uses)."""
    if n_logs == 1:
        if out.is_dir():
            return out / f"{log_name(log)}{suffix}"
        return out
    return out / f"{log_name(log)}{suffix}"


def log_name(path: Path) -> str:
    base = path if path.is_dir() else path.parent
    return "_".join(base.parts[-3:]) or "log"
