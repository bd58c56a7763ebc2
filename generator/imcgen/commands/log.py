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
and cat also take a tree of log folders. Bad input gets one line on stderr and exit
status 1; what could be read before it is still written.
"""

from __future__ import annotations

import argparse
import importlib
import json
import sys
from pathlib import Path
from typing import Any

from imcgen.tools.log import formats as file_formats
from imcgen.tools.log import reader as lib


def add_arguments(p: argparse.ArgumentParser) -> None:
    sub = p.add_subparsers(dest="log_command", metavar="SUBCOMMAND")
    sub.required = True

    def common(q: argparse.ArgumentParser, many: bool = False) -> None:
        q.add_argument(
            "logs" if many else "log",
            nargs="+" if many else None,
            type=Path,
            metavar="LOG",
            help="a log folder or data file" + (" (or a tree of log folders)" if many else ""),
        )
        q.add_argument(
            "--spec",
            type=Path,
            help="the spec to read the log with (default: the log's own IMC.xml.gz)",
        )

    def filters(q: argparse.ArgumentParser) -> None:
        q.add_argument(
            "-m",
            "--message",
            action="append",
            metavar="NAME",
            help="only this message (repeatable)",
        )
        q.add_argument(
            "--from",
            dest="start",
            type=float,
            metavar="T",
            help="only packets stamped at or after T (s since the epoch)",
        )
        q.add_argument(
            "--to", dest="end", type=float, metavar="T", help="only packets stamped before T"
        )
        q.add_argument(
            "--src",
            type=_int,
            action="append",
            metavar="ID",
            help="only packets from this system id (repeatable; 0x1E or 30)",
        )
        q.add_argument(
            "--src-ent",
            type=_int,
            action="append",
            metavar="ID",
            help="only packets from this entity id (repeatable)",
        )

    q = sub.add_parser("info", help="systems, entities, message counts, time span, spec")
    common(q)
    q.add_argument("--json", action="store_true", help="print it as JSON")
    q = sub.add_parser("dump", help="every message as a canonical JSON line")
    common(q)
    filters(q)
    q.add_argument("--raw", action="store_true", help="packets as hex, not decoded")
    q = sub.add_parser("export", help="CSV per message, JSON lines, or a Parquet dataset")
    common(q, many=True)
    filters(q)
    q.add_argument(
        "--format", choices=("csv", "jsonl", "parquet", *file_formats.FORMATS), default="csv"
    )
    q.add_argument(
        "--out",
        "-o",
        type=Path,
        help="folder (csv, parquet) or file (jsonl; default stdout); netcdf, mat, kml, gpx, "
        "geojson: a file for one log, a folder (a file per log) for several",
    )
    q.add_argument("--fields", help="comma-separated fields to keep (header columns are kept)")
    q.add_argument("--jobs", "-j", type=int, help="processes for parquet (default: every core)")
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
        help="Data.lsf, .lsf.gz or .lsf.bz2 file, or a log folder",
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
    q.add_argument("hex", nargs="*", help="packets in hex (none: read stdin as a stream)")
    q.add_argument("--spec", type=Path, help="decode with this spec (default: the installed imc)")
    from imcgen.commands import usd as logusd_cmd

    logusd_cmd.add_arguments(sub, common)
    from imcgen.commands import ros as ros_cmd

    ros_cmd.add_arguments(sub, common, filters)
    from imcgen.commands import mcapexport as mcap_cmd

    mcap_cmd.add_arguments(sub, common, filters)


def _int(text: str) -> int:
    return int(text, 0)


def _filters(args: argparse.Namespace) -> dict[str, Any]:
    return {
        "src": args.src,
        "src_ent": args.src_ent,
        "start": args.start,
        "end": args.end,
    }


def _fail(text: str) -> int:
    print(f"imcgen log: {text}", file=sys.stderr)
    return 1


def run(args: argparse.Namespace) -> int:
    try:
        return int(_COMMANDS[args.log_command](args))
    except lib.LogCommandError as e:
        return _fail(str(e))
    except BrokenPipeError:
        return 0
    except Exception as e:  # a LogError of the package: one line
        if type(e).__name__ == "LogError":
            return _fail(str(e))
        raise


def _info(args: argparse.Namespace) -> int:
    try:
        i = lib.info(args.log, args.spec)
        status = 0
    except lib.PartialResult as e:
        i, status = e.result, 1
    if args.json:
        print(json.dumps(i.to_json(), indent=1))
    else:
        print(lib.format_info(i))
    if status:
        _fail(i.problems[-1])
    return status


def _dump(args: argparse.Namespace) -> int:
    pkg, reader = lib.open_log(args.log, args.spec)
    progress = lib.Progress("dump")
    out = sys.stdout
    try:
        for line in lib.dump_lines(
            reader, raw=args.raw, progress=progress, message=args.message, **_filters(args)
        ):
            out.write(line + "\n")
    except pkg.lsf.LogError as e:
        progress.done()
        out.flush()
        return _fail(str(e))
    progress.done()
    for p in reader.problems:
        print(f"imcgen log: warning: {p}", file=sys.stderr)
    return 0


def _pcap(args: argparse.Namespace) -> int:
    from imcgen.tools.pcap import log_to_pcap

    if not 0 < args.port < 65536:
        return _fail(f"--port must be 1 to 65535, not {args.port}")
    pkg, reader = lib.open_log(args.log, args.spec)
    packets = reader.packets(args.message, **_filters(args))
    try:
        with args.out.open("wb") as f:
            written, left = log_to_pcap(((p.timestamp, p.data) for p in packets), f, args.port)
    except pkg.lsf.LogError as e:
        return _fail(str(e))
    except OSError as e:
        return _fail(f"{args.out}: {e.strerror or e}")
    print(f"imcgen log: {written} packet(s) written to {args.out}", file=sys.stderr)
    if left:
        print(
            f"imcgen log: warning: {left} packet(s) longer than a UDP datagram left out",
            file=sys.stderr,
        )
    for p in reader.problems:
        print(f"imcgen log: warning: {p}", file=sys.stderr)
    return 0


def _export(args: argparse.Namespace) -> int:
    logs = lib.find_logs(args.logs)
    fields = [f.strip() for f in args.fields.split(",")] if args.fields else None
    filters = _filters(args)
    progress = lib.Progress("export", total=len(logs))
    status = 0
    if args.format in file_formats.FORMATS:
        status = file_formats.export_many(
            args.format, logs, args.out, args.spec, args.message, filters, progress
        )
        progress.done()
        return status
    if args.format == "parquet":
        if args.out is None:
            return _fail("--out FOLDER is needed for parquet")
        rows = lib.export_parquet(
            logs, args.out, args.spec, args.message, fields, filters, args.jobs, progress
        )
        progress.done()
        print(
            f"{sum(rows.values()):,} rows of {len(rows)} messages from {len(logs)} log(s) "
            f"into {args.out}",
            file=sys.stderr,
        )
        return 0
    for n, path in enumerate(logs, 1):
        pkg, reader = lib.open_log(path, args.spec)
        try:
            if args.format == "csv":
                if args.out is None:
                    return _fail("--out FOLDER is needed for csv")
                out = args.out if len(logs) == 1 else args.out / _log_dir(path)
                lib.export_csv(reader, pkg.module, out, args.message, fields, **filters)
            else:
                if args.out is None:
                    lib.export_jsonl(reader, pkg.module, sys.stdout, args.message, **filters)
                else:
                    mode = "w" if n == 1 else "a"
                    with args.out.open(mode, encoding="utf-8") as f:
                        lib.export_jsonl(reader, pkg.module, f, args.message, **filters)
        except pkg.lsf.LogError as e:
            _fail(str(e))
            status = 1
        progress.update(n)
    progress.done()
    return status


def _log_dir(path: Path) -> str:
    base = path if path.is_dir() else path.parent
    return "_".join(base.parts[-3:])


def _cat(args: argparse.Namespace) -> int:
    logs = lib.find_logs(args.logs)
    progress = lib.Progress("cat")
    try:
        n = lib.cat(logs, args.out, args.spec, args.message, _filters(args), progress)
    except Exception as e:
        progress.done()
        if type(e).__name__ == "LogError":
            return _fail(f"{e} (the packets before it were written to {args.out})")
        raise
    progress.done()
    print(f"{n:,} packets from {len(logs)} log(s) into {args.out}", file=sys.stderr)
    return 0


def _decode(args: argparse.Namespace) -> int:
    if args.spec:
        imc = lib.package_for(lib.spec_bytes(args.spec), str(args.spec)).module
    else:
        try:
            imc = importlib.import_module("imc")
        except ImportError:
            return _fail("decode: no imc package is installed: pass --spec")
        if not args.hex and not hasattr(imc, "frames"):
            return _fail("decode: the installed imc has no framer (imc.frames): pass --spec")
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
                print(lib._dumps(imc.decode(data).to_json()))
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

    return ros_cmd.run(args)


def _mcap(args: argparse.Namespace) -> int:
    from imcgen.commands import mcapexport as mcap_cmd

    return mcap_cmd.run(args)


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
