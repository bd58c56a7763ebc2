"""`imcgen log`: read LSF logs (DUNE's) with the package of their own spec.

    imcgen log info LOG                       systems, entities, counts, time span, spec
    imcgen log dump LOG [--raw]               canonical JSON lines (raw packets as hex)
    imcgen log export LOG... --format csv|jsonl|parquet --out OUT
    imcgen log export LOG... --format netcdf|mat|kml|gpx|geojson --out FILE|FOLDER
    imcgen log cat LOG... --out OUT           merge in time order, cut, filter, write LSF
    imcgen log pcap LOG -o out.pcap           the packets as UDP datagrams, for Wireshark
    imcgen log decode [HEX...]                packets from hex arguments, or stdin as a stream
    imcgen log usd LOG... -o mission.usdc     the vehicles as a time-sampled OpenUSD stage
    imcgen log plot LOG... -o tracks.png      a map of the tracks and depth over time
    imcgen log rosbag LOG -o BAG              a rosbag2 of the spec's ROS 2 messages
    imcgen log mcap LOG -o mission.mcap       an MCAP file for Foxglove

LOG is a log folder (``Data.lsf.gz`` with its ``IMC.xml.gz``) or a data file; export
and cat also take a tree of log folders. A thin layer over ``imcgen.tools.log``:
the arguments, and one line on stderr for every failure (``EXIT_STATUS``).
"""

from __future__ import annotations

import argparse
import json
import os
import sys
import warnings
from pathlib import Path
from typing import Any

from imcgen import report
from imcgen.tools import packages as pkgcache
from imcgen.tools.log import formats as file_formats
from imcgen.tools.log import reader as lib
from imcgen.tools.packages import PackageError

EXIT_STATUS = (
    "Exit status: 0 done; 1 an error, said in one line on stderr (no such log, an empty "
    "folder, not an LSF log, a spec missing, broken or fitting no packet of the log, an "
    "output that cannot be written, a missing optional dependency); 2 bad arguments; "
    f"{lib.PARTIAL} read in part: the log's compressed stream is cut short or corrupt "
    "(or has bytes after its last gzip member): every packet before the fault was read "
    "and written, and the fault is the one line on stderr."
)
SPEC_HELP = (
    "the spec to read the log with, IMC.xml or IMC.xml.gz (default: the log's own "
    "IMC.xml.gz, else IMC 5.4.31 shipped with imcgen when the log's packets fit it)"
)
TIME_HELP = (
    "ISO 8601 (UTC unless it has an offset: 2026-12-17T08:24:35Z), +S seconds since the "
    "log's first packet (a number under 1e9 is read so too), or seconds since the epoch"
)


def add_arguments(p: argparse.ArgumentParser) -> None:
    p.epilog = EXIT_STATUS
    sub = p.add_subparsers(dest="log_command", metavar="SUBCOMMAND")
    sub.required = True

    def common(q: argparse.ArgumentParser, many: bool = False) -> None:
        q.epilog = EXIT_STATUS
        q.add_argument(
            "logs" if many else "log",
            nargs="+" if many else None,
            type=Path,
            metavar="LOG",
            help="a log folder or data file" + (" (or a tree of log folders)" if many else ""),
        )
        q.add_argument("--spec", type=Path, help=SPEC_HELP)
        quiet(q)

    def quiet(q: argparse.ArgumentParser) -> None:
        q.add_argument(
            "-q",
            "--quiet",
            action="store_true",
            help="no progress or notes on stderr, only warnings and errors (default: off)",
        )

    def filters(q: argparse.ArgumentParser) -> None:
        q.add_argument(
            "-m",
            "--message",
            action="append",
            metavar="NAME",
            help="only this message (repeatable; default: every message)",
        )
        q.add_argument(
            "--from",
            dest="start",
            type=lib.parse_when,
            metavar="T",
            help=f"only packets stamped at or after T: {TIME_HELP} (default: from the start)",
        )
        q.add_argument(
            "--to",
            dest="end",
            type=lib.parse_when,
            metavar="T",
            help="only packets stamped before T, as --from (default: to the end)",
        )
        q.add_argument(
            "--src",
            type=_int,
            action="append",
            metavar="ID",
            help="only packets from this system id (repeatable; 0x1E or 30; default: all)",
        )
        q.add_argument(
            "--src-ent",
            type=_int,
            action="append",
            metavar="ID",
            help="only packets from this entity id (repeatable; default: all)",
        )

    q = sub.add_parser("info", help="systems, entities, message counts, time span, spec")
    common(q)
    q.add_argument("--json", action="store_true", help="print it as JSON (default: text)")
    q = sub.add_parser("dump", help="every message as a canonical JSON line")
    common(q)
    filters(q)
    q.add_argument(
        "--raw", action="store_true", help="packets as hex, not decoded (default: decoded)"
    )
    q = sub.add_parser("export", help="CSV per message, JSON lines, or a Parquet dataset")
    common(q, many=True)
    filters(q)
    q.add_argument(
        "--format",
        choices=("csv", "jsonl", "parquet", *file_formats.FORMATS),
        default="csv",
        help="csv: a file per message in the folder OUT; jsonl: canonical JSON lines into "
        "the file OUT or stdout; parquet: one dataset in the folder OUT, partitioned by "
        "message and system (needs imcgen[parquet]); netcdf, mat, kml, gpx, geojson: a file "
        "a log (default: csv)",
    )
    q.add_argument(
        "--out",
        "-o",
        type=Path,
        help="folder (csv, parquet; made if missing) or file (jsonl; default stdout); netcdf, "
        "mat, kml, gpx, geojson: a file for one log, a folder (a file per log) for several",
    )
    q.add_argument(
        "--fields",
        help="comma-separated fields to keep; header columns are kept (default: every field)",
    )
    q.add_argument(
        "--jobs",
        "-j",
        type=int,
        help=f"processes for parquet (default: one a core, {os.cpu_count() or 1} here)",
    )
    q = sub.add_parser(
        "cat", help="merge logs in time order, cut a window, keep messages, write LSF"
    )
    common(q, many=True)
    filters(q)
    q.add_argument(
        "--out",
        "-o",
        type=Path,
        required=True,
        help="Data.lsf, .lsf.gz or .lsf.bz2 file, or a log folder (made if missing)",
    )
    q = sub.add_parser(
        "pcap", help="the packets as UDP datagrams in a pcap file (Wireshark: --backend wireshark)"
    )
    common(q)
    filters(q)
    q.add_argument("--out", "-o", type=Path, required=True, help="the pcap file to write")
    q.add_argument(
        "--port", type=int, default=6002, help="the UDP port of the datagrams (default: 6002)"
    )
    q = sub.add_parser("decode", help="packets from hex arguments, or stdin as a byte stream")
    q.epilog = EXIT_STATUS.replace(
        "Exit status: 0 done;", "Exit status: 0 every packet decoded; 1 one did not, or"
    )
    q.add_argument("hex", nargs="*", help="packets in hex (default, none: stdin as a stream)")
    q.add_argument(
        "--spec",
        type=Path,
        help="decode with this spec, IMC.xml or IMC.xml.gz (default: IMC 5.4.31 shipped "
        "with imcgen)",
    )
    quiet(q)
    from imcgen.commands import usd as logusd_cmd

    logusd_cmd.add_arguments(sub, common)
    from imcgen.commands import ros as ros_cmd

    ros_cmd.add_arguments(sub, common, filters)
    from imcgen.commands import mcapexport as mcap_cmd

    mcap_cmd.add_arguments(sub, common, filters)


def _int(text: str) -> int:
    try:
        return int(text, 0)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r}: not an id (30 or 0x1E)") from None


def _filters(args: argparse.Namespace) -> dict[str, Any]:
    return {
        "src": args.src,
        "src_ent": args.src_ent,
        "start": args.start,
        "end": args.end,
    }


def run(args: argparse.Namespace) -> int:
    report.reset("imcgen log", getattr(args, "quiet", False))
    with warnings.catch_warnings():
        # a reader's LogWarning is in its problems, which each command prints once
        warnings.simplefilter("ignore")
        try:
            return int(_COMMANDS[args.log_command](args))
        except (lib.LogCommandError, PackageError) as e:
            return report.error(str(e))
        except BrokenPipeError:
            _quiet_stdout()
            return 0
        except OSError as e:
            where = e.filename if e.filename is not None else "output"
            return report.error(f"{where}: {e.strerror or e}")
        except Exception as e:
            if lib.is_log_error(e):
                return report.error(str(e))
            raise


def _quiet_stdout() -> None:
    """After a closed pipe: no second error when Python flushes stdout at exit."""
    try:
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, sys.stdout.fileno())
    except (OSError, ValueError):
        pass


def _open(path: Path, spec: Path | None, messages: list[str] | None = None) -> lib.OpenLog:
    """The log, a note on stderr when it is read with the shipped spec, and the
    messages asked for checked against its spec."""
    log = lib.opened_log(path, spec)
    if log.chosen == "shipped":
        report.note(f"{path}: read with {lib.spec_used(log)}")
    for m in messages or ():
        try:
            log.reader.id_of(m)
        except log.lsf.LogError as e:
            raise lib.LogCommandError(f"{path}: {e}") from None
    return log


def finish(problems: list[str], faults: list[str]) -> int:
    """``report.finish`` with the partial exit status of the log commands."""
    return report.finish(problems, faults, lib.PARTIAL)


def _info(args: argparse.Namespace) -> int:
    try:
        i = lib.info(args.log, args.spec)
        fault = None
    except lib.PartialResult as e:
        i, fault = e.result, e.error
    if args.json:
        print(json.dumps(i.to_json(), indent=1))
    else:
        print(lib.format_info(i))
    sys.stdout.flush()
    return finish([], [fault] if fault else [])


def _dump(args: argparse.Namespace) -> int:
    log = _open(args.log, args.spec, args.message)
    progress = lib.Progress("dump")
    out = sys.stdout
    faults: list[str] = []
    try:
        for line in lib.dump_lines(
            log.reader,
            raw=args.raw,
            progress=progress,
            message=args.message,
            **lib.resolve(_filters(args), log.start),
        ):
            out.write(line + "\n")
    except log.lsf.LogError as e:
        faults.append(str(e))
    progress.done()
    out.flush()
    return finish(log.reader.problems, log.faults() + faults)


def _pcap(args: argparse.Namespace) -> int:
    from imcgen.tools.pcap import log_to_pcap

    if not 0 < args.port < 65536:
        return report.error(f"--port must be 1 to 65535, not {args.port}", 2)
    log = _open(args.log, args.spec, args.message)
    packets = log.reader.packets(args.message, **lib.resolve(_filters(args), log.start))
    faults: list[str] = []
    args.out.parent.mkdir(parents=True, exist_ok=True)
    try:
        with args.out.open("wb") as f:
            written, left = log_to_pcap(((p.timestamp, p.data) for p in packets), f, args.port)
    except log.lsf.LogError as e:
        faults.append(str(e))
        written, left = 0, 0
    except OSError as e:
        return report.error(f"{args.out}: {e.strerror or e}")
    if left:
        report.warn(f"{left} packet(s) longer than a UDP datagram left out")
    faults = log.faults() + faults
    if not faults:
        report.note(f"{written} packet(s) written to {args.out}")
    return finish(log.reader.problems, faults)


def _export(args: argparse.Namespace) -> int:
    logs = lib.find_logs(args.logs)
    fields = [f.strip() for f in args.fields.split(",")] if args.fields else None
    filters = _filters(args)
    progress = lib.Progress("export", total=len(logs))
    if args.format in file_formats.FORMATS:
        return _export_files(args, logs, filters, progress)
    if args.format in ("csv", "parquet") and args.out is None:
        return report.error(f"--out FOLDER is needed for {args.format}")
    if args.format == "parquet":
        for path in logs:
            _open(path, args.spec, args.message)  # every log's problem before any work
        rows, faults = lib.export_parquet(
            logs, args.out, args.spec, args.message, fields, filters, args.jobs, progress
        )
        progress.done()
        if not faults:  # else the fault's line is the one line
            report.note(
                f"{sum(rows.values()):,} rows of {len(rows)} messages from {len(logs)} "
                f"log(s) into {args.out}"
            )
        return finish([], faults)
    problems: list[str] = []
    faults = []
    if args.format == "jsonl" and args.out is not None:
        args.out.parent.mkdir(parents=True, exist_ok=True)
        args.out.write_text("", encoding="utf-8")
    for n, path in enumerate(logs, 1):
        log = _open(path, args.spec, args.message)
        reader, imc = log.reader, log.pkg.module
        here = lib.resolve(filters, log.start)
        try:
            if args.format == "csv":
                faults += lib.read_all(log)
                out = args.out if len(logs) == 1 else args.out / _log_dir(path)
                lib.export_csv(reader, imc, out, args.message, fields, **here)
            elif args.out is None:
                lib.export_jsonl(reader, imc, sys.stdout, args.message, **here)
            else:
                with args.out.open("a", encoding="utf-8") as f:
                    lib.export_jsonl(reader, imc, f, args.message, **here)
        except log.lsf.LogError as e:
            faults.append(str(e))
        problems += reader.problems
        faults += [f for f in log.faults() if f not in faults]
        progress.update(n)
    progress.done()
    return finish(problems, faults)


def _export_files(
    args: argparse.Namespace, logs: list[Path], filters: dict[str, Any], progress: lib.Progress
) -> int:
    """netcdf, mat, kml, gpx, geojson: a file a log (``imcgen.tools.log.formats``), each
    log's times resolved, its faults the partial exit status as for the other formats."""
    from imcgen.tools.log.geodesy import need_numpy

    out = args.out
    if out is None:
        return report.error(
            f"--out is needed for {args.format} (a file for one log, a folder for several)"
        )
    extra = {"netcdf": "netcdf", "mat": "mat"}.get(args.format, "maps")
    need_numpy(f"export --format {args.format}", extra)  # before any log is read
    if len(logs) > 1:
        if out.exists() and not out.is_dir():
            return report.error(f"{out}: {len(logs)} logs need a folder, not a file")
        out.mkdir(parents=True, exist_ok=True)
    else:
        out.parent.mkdir(parents=True, exist_ok=True)
    command = " ".join(["imcgen", *sys.argv[1:]])
    problems: list[str] = []
    faults: list[str] = []
    status = 0
    for n, path in enumerate(logs, 1):
        log = _open(path, args.spec, args.message)
        found = lib.read_all(log)
        dest = file_formats.out_path(out, path, len(logs), file_formats.FORMATS[args.format])
        try:
            said = file_formats.export_one(
                args.format,
                path,
                dest,
                args.spec,
                args.message,
                lib.resolve(filters, log.start),
                command,
            )
        except lib.LogCommandError as e:
            if len(logs) == 1:
                raise
            report.error(str(e))
            status = 1
            continue
        faults += found
        problems += [w for w in said if not any(f in w for f in found)]
        progress.update(n)
    progress.done()
    return max(status, finish(problems, faults))


def _log_dir(path: Path) -> str:
    base = path if path.is_dir() else path.parent
    return "_".join(base.parts[-3:])


def _cat(args: argparse.Namespace) -> int:
    logs = lib.find_logs(args.logs)
    for path in logs:
        _open(path, args.spec, args.message)  # every log's problem before any is written
    progress = lib.Progress("cat")
    result = lib.cat(logs, args.out, args.spec, args.message, _filters(args), progress)
    progress.done()
    if result.faults:  # the one line: the fault, and what was written
        return finish(
            [],
            [
                f"{f} (the {result.packets:,} packets before it were written to {args.out})"
                for f in result.faults
            ],
        )
    report.note(f"{result.packets:,} packets from {len(logs)} log(s) into {args.out}")
    return 0


def _decode(args: argparse.Namespace) -> int:
    if args.spec:
        imc = pkgcache.package_for(pkgcache.read_spec(args.spec), args.spec).module
    else:
        pkg = pkgcache.shipped_package("imcgen log")
        report.note(f"decoding with {pkg.spec} (--spec for another)")
        imc = pkg.module
    status = 0
    if args.hex:
        for text in args.hex:
            try:
                data = bytes.fromhex(text)
            except ValueError:
                print(json.dumps({"error": "bad_value", "detail": f"not hex: {text[:40]}"}))
                status = 1
                continue
            try:
                print(lib._dumps(imc.decode(data).to_dict()))
            except imc.IMCError as e:
                print(lib._dumps({"error": e.kind, "detail": e.detail}))
                status = 1
        return status
    for ok, line in lib.decode_lines(imc, lib.read_stdin_chunks(sys.stdin.buffer)):
        print(line)
        if not ok:
            status = 1
    return status


def _usd(args: argparse.Namespace) -> int:
    from imcgen.commands import usd as logusd_cmd

    return logusd_cmd.run(args)


def _rosbag(args: argparse.Namespace) -> int:
    from imcgen.commands import ros as ros_cmd

    log = _open(args.log, args.spec, args.message)
    return ros_cmd.run(args, log, lib.resolve(_filters(args), log.start))


def _mcap(args: argparse.Namespace) -> int:
    from imcgen.commands import mcapexport as mcap_cmd

    log = _open(args.log, args.spec, args.message)
    return mcap_cmd.run(args, log, lib.resolve(_filters(args), log.start))


_COMMANDS = {
    "info": _info,
    "dump": _dump,
    "pcap": _pcap,
    "export": _export,
    "cat": _cat,
    "decode": _decode,
    "usd": _usd,
    "plot": _usd,
    "rosbag": _rosbag,
    "mcap": _mcap,
}
