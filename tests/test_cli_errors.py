"""Every `imcgen` command against every kind of bad input a user has: one line on stderr,
the documented exit status (1 an error, 3 a log read in part), no traceback, and nothing
valid before a fault lost.

The commands run as a user runs them (``python -m imcgen ...``), with the cache of
generated packages in a temporary folder, warmed once so that no "generating" note
comes between a command and its one line. A missing optional dependency is simulated
by a ``sitecustomize`` on PYTHONPATH whose meta-path finder refuses the modules named in
IMCGEN_TEST_BLOCK, never by uninstalling anything. What "valid before the fault" holds
is counted here independently: the packets of the genuine log framed by hand (20-byte
header, size, 2-byte CRC; the genuine logs are packets back to back) in the bytes that
zlib or bz2 give before the fault.
"""

from __future__ import annotations

import bz2
import csv
import gzip
import json
import os
import random
import struct
import subprocess
import sys
import zlib
from pathlib import Path
from typing import Any

import pytest
from conftest import IMC_5_4_31, ROOT, SHARED

LOGS = SHARED / "logs" / "lauv-xplore-1" / "20261217"
IDLE = LOGS / "082353"
ROWS = LOGS / "082435_rows"
ESTIMATED_STATE = 350

BLOCKER = '''
import os, sys

_BLOCKED = {n for n in os.environ.get("IMCGEN_TEST_BLOCK", "").split(",") if n}


class _Blocker:
    """Refuses the blocked modules, as if they were not installed."""

    def find_spec(self, name, path=None, target=None):
        if name.split(".")[0] in _BLOCKED:
            raise ModuleNotFoundError(f"No module named {name!r}", name=name)
        return None


sys.meta_path.insert(0, _Blocker())
'''


def frame(data: bytes) -> list[tuple[int, int]]:
    """(id, offset) of the whole packets at the start of ``data``, framed by hand."""
    out = []
    off = 0
    while off + 22 <= len(data):
        sync, mgid, size = struct.unpack_from("<HHH", data, off)
        assert sync == 0xFE54, f"not back to back at {off}"
        if off + 22 + size > len(data):
            break
        out.append((mgid, off))
        off += 22 + size
    return out


def gzip_prefix(data: bytes) -> bytes:
    """The bytes of a gzip stream before its fault: every whole member before a damaged
    one, or, for a stream cut short, everything up to the cut."""
    out = []
    rest = data
    while rest[:2] == b"\x1f\x8b":
        d = zlib.decompressobj(31)
        try:
            piece = d.decompress(rest)
        except zlib.error:
            break
        out.append(piece)
        if not d.eof:  # cut short: what came before the cut is valid
            out.append(d.flush())
            break
        rest = d.unused_data
    return b"".join(out)


class Case:
    """A bad input: the log path, the exit status, what its one line says, and how
    many packets (and EstimatedState) are valid before the fault (None: no log)."""

    def __init__(
        self, path: Path, status: int, says: str, valid: bytes | None = None, ceiling: int = 0
    ) -> None:
        self.path, self.status, self.says = path, status, says
        self.packets = frame(valid) if valid is not None else []
        #: at most this many packets may come out (the whole log for a gzip member
        #: damaged in the middle: the reader may give part of it)
        self.ceiling = max(ceiling, len(self.packets))

    @property
    def estimated(self) -> int:
        return sum(1 for i, _ in self.packets if i == ESTIMATED_STATE)


@pytest.fixture(scope="module")
def world(tmp_path_factory: pytest.TempPathFactory) -> dict[str, Any]:
    tmp = tmp_path_factory.mktemp("cli_errors")
    site = tmp / "site"
    site.mkdir()
    (site / "sitecustomize.py").write_text(BLOCKER)
    env = dict(os.environ)
    env.pop("IMCGEN_CACHE_DIR", None)
    env.pop("IMCGEN_TRACEBACK", None)
    env["PYTHONPATH"] = os.pathsep.join([str(site), str(ROOT / "generator")])
    env["XDG_CACHE_HOME"] = str(tmp / "cache")
    whole = (IDLE / "Data.lsf.gz").read_bytes()
    raw = gzip.decompress(whole)
    spec = (IDLE / "IMC.xml.gz").read_bytes()

    def folder(name: str, data_name: str, data: bytes, with_spec: bool = True) -> Path:
        f = tmp / name
        f.mkdir()
        (f / data_name).write_bytes(data)
        if with_spec:
            (f / "IMC.xml.gz").write_bytes(spec)
        return f

    (tmp / "empty").mkdir()
    rng = random.Random(29)
    corrupt = bytearray(whole)
    mid = len(corrupt) // 2
    corrupt[mid : mid + 300] = bytes(300)
    cut = whole[: len(whole) // 2]
    bz = bz2.compress(raw, 1)  # 100 kB blocks: a cut in the middle leaves whole blocks
    bz_cut = bz[: len(bz) // 2]
    d = bz2.BZ2Decompressor()
    cases = {
        "missing": Case(tmp / "nothing", 1, "no such file or folder"),
        "empty folder": Case(tmp / "empty", 1, "not a log folder"),
        "random bytes": Case(
            folder("random", "Data.lsf", rng.randbytes(200_000), False), 1, "not an LSF log"
        ),
        "empty file": Case(folder("zero", "Data.lsf", b""), 1, "empty log"),
        "cut gzip": Case(folder("cut", "Data.lsf.gz", cut), 3, "cut short", gzip_prefix(cut)),
        "corrupt gzip": Case(
            folder("corrupt", "Data.lsf.gz", bytes(corrupt)),
            3,
            "corrupt gzip",
            gzip_prefix(bytes(corrupt)),
            ceiling=len(frame(raw)),
        ),
        "cut bz2": Case(
            folder("cutbz2", "Data.lsf.bz2", bz_cut),
            3,
            "bz2 stream is cut short",
            d.decompress(bz_cut),
        ),
    }
    alone = folder("alone", "Data.lsf.gz", whole, False)
    broken = tmp / "broken.xml"
    broken.write_text('<?xml version="1.0"?>\n<messages>\n<message id="1" abbrev="A"\n')
    w = {"tmp": tmp, "env": env, "cases": cases, "alone": alone, "broken": broken}
    # warm the cache: the packages of the log's spec and of the shipped one
    for log in (IDLE, alone):
        r = imcgen(w, "log", "info", str(log))
        assert r.returncode == 0, r.stderr
    return w


def imcgen(
    world: dict[str, Any], *args: str, block: str = "", stdin: bytes | None = None
) -> subprocess.CompletedProcess[str]:
    env = dict(world["env"])
    if block:
        env["IMCGEN_TEST_BLOCK"] = block
    return subprocess.run(
        [sys.executable, "-m", "imcgen", *args],
        capture_output=True,
        env=env,
        text=True,
        timeout=600,
        check=False,
    )


def one_line(r: subprocess.CompletedProcess[str], status: int, says: str) -> str:
    """The run's exit status, and its one line on stderr saying ``says``."""
    assert "Traceback" not in r.stderr and "Traceback" not in r.stdout, r.stderr
    lines = r.stderr.splitlines()
    assert r.returncode == status, (r.returncode, r.stderr)
    assert len(lines) == 1, lines
    assert says in lines[0] and lines[0].startswith("imcgen "), lines[0]
    return lines[0]


#: each log subcommand: its arguments after the log, given the output folder
SUBCOMMANDS = {
    "info": lambda out: ["log", "info", "{log}"],
    "info --json": lambda out: ["log", "info", "{log}", "--json"],
    "dump": lambda out: ["log", "dump", "{log}"],
    "export csv": lambda out: ["log", "export", "{log}", "-o", str(out / "csv")],
    "export jsonl": lambda out: [
        "log",
        "export",
        "{log}",
        "--format",
        "jsonl",
        "-o",
        str(out / "a.jsonl"),
    ],
    "export parquet": lambda out: [
        "log",
        "export",
        "{log}",
        "--format",
        "parquet",
        "-o",
        str(out / "pq"),
    ],
    "export kml": lambda out: [
        "log",
        "export",
        "{log}",
        "--format",
        "kml",
        "-o",
        str(out / "t.kml"),
    ],
    "cat": lambda out: ["log", "cat", "{log}", "-o", str(out / "c.lsf")],
    "pcap": lambda out: ["log", "pcap", "{log}", "-o", str(out / "p.pcap")],
    "mcap": lambda out: ["log", "mcap", "{log}", "-o", str(out / "m.mcap")],
    "rosbag": lambda out: ["log", "rosbag", "{log}", "-o", str(out / "bag")],
    "export netcdf": lambda out: [
        "log",
        "export",
        "{log}",
        "--format",
        "netcdf",
        "-o",
        str(out / "t.nc"),
    ],
    "export mat": lambda out: [
        "log",
        "export",
        "{log}",
        "--format",
        "mat",
        "-o",
        str(out / "t.mat"),
    ],
    "usd": lambda out: ["log", "usd", "{log}", "-o", str(out / "m.usda")],
    "plot": lambda out: ["log", "plot", "{log}", "-o", str(out / "t.png")],
}
KINDS = (
    "missing",
    "empty folder",
    "random bytes",
    "empty file",
    "cut gzip",
    "corrupt gzip",
    "cut bz2",
)


def _packets_out(world: dict[str, Any], sub: str, r: Any, out: Path) -> int | None:
    """How many packets (EstimatedState for csv, usd and plot: None) the run wrote."""
    if sub == "dump":
        return len(r.stdout.splitlines())
    if sub == "info --json":
        return int(json.loads(r.stdout)["packets"])
    if sub == "info":
        line = next(x for x in r.stdout.splitlines() if x.startswith("packets"))
        return int(line.split()[1].replace(",", ""))
    if sub == "export jsonl":
        return len((out / "a.jsonl").read_text().splitlines())
    if sub == "cat":
        info = imcgen(world, "log", "info", str(out / "c.lsf"), "--json", "--spec", str(IMC_5_4_31))
        assert info.returncode == 0, info.stderr
        return int(json.loads(info.stdout)["packets"])
    if sub == "mcap":  # the IMC channels' messages (Foxglove's channels come beside them)
        from mcap.reader import make_reader

        with (out / "m.mcap").open("rb") as f:
            summary = make_reader(f).get_summary()
        assert summary is not None and summary.statistics is not None
        schemas = summary.schemas
        imc = {
            c.id for c in summary.channels.values() if schemas[c.schema_id].name.startswith("imc.")
        }
        assert imc
        return sum(n for c, n in summary.statistics.channel_message_counts.items() if c in imc)
    if sub == "rosbag":
        from rosbags.highlevel import AnyReader

        with AnyReader([out / "bag"]) as bag:
            return int(bag.message_count)
    if sub == "pcap":  # the records after the 24-byte header, each with a 16-byte header
        data, off, n = (out / "p.pcap").read_bytes(), 24, 0
        while off + 16 <= len(data):
            off += 16 + struct.unpack_from("<I", data, off + 8)[0]
            n += 1
        assert off == len(data)
        return n
    return None


@pytest.mark.slow
@pytest.mark.parametrize("kind", KINDS)
@pytest.mark.parametrize("sub", list(SUBCOMMANDS))
def test_every_log_subcommand_on_bad_logs(
    world: dict[str, Any], sub: str, kind: str, tmp_path: Path
) -> None:
    if sub == "export parquet":
        pytest.importorskip("pyarrow")
    if sub in ("export netcdf", "export mat") and kind not in ("missing", "cut gzip"):
        pytest.skip("netcdf and mat cost seconds a run: the missing log and a cut gzip only")
    pytest.importorskip({"export netcdf": "netCDF4", "export mat": "scipy"}.get(sub, "csv"))
    case: Case = world["cases"][kind]
    args = [a.replace("{log}", str(case.path)) for a in SUBCOMMANDS[sub](tmp_path / "out")]
    r = imcgen(world, *args)
    one_line(r, case.status, case.says)
    if case.status != 3:
        return
    # read in part: every packet before the fault came out
    out = tmp_path / "out"
    n = _packets_out(world, sub, r, out)
    if n is not None:
        assert len(case.packets) <= n <= case.ceiling, (n, len(case.packets))
        assert n > 1000
    elif sub == "export csv":
        with (out / "csv" / "EstimatedState.csv").open() as f:
            rows = len(list(csv.reader(f))) - 1
        assert case.estimated <= rows and rows > 100
    elif sub == "export parquet":
        import pyarrow.parquet as pq

        rows = pq.read_table(out / "pq" / "message=EstimatedState").num_rows
        assert case.estimated <= rows and rows > 100
    else:  # usd, plot, kml: the stage, picture or map was written
        written = {
            "usd": "m.usda",
            "plot": "t.png",
            "export kml": "t.kml",
            "export netcdf": "t.nc",
            "export mat": "t.mat",
        }[sub]
        assert (out / written).stat().st_size > 1000


@pytest.mark.slow
def test_decode_and_the_other_commands_on_bad_input(world: dict[str, Any]) -> None:
    tmp: Path = world["tmp"]
    broken: Path = world["broken"]
    nothing = tmp / "nothing.xml"
    for command in (
        ["check"],
        ["generate", "--out", str(tmp / "g"), "--spec"],
        ["docs", "--out", str(tmp / "d"), "--spec"],
    ):
        r = imcgen(world, *command, str(nothing))
        assert r.returncode == 1 and "Traceback" not in r.stderr, r.stderr
        errors = [x for x in r.stderr.splitlines() if ": error:" in x]
        assert len(errors) == 1 and str(nothing) in errors[0], r.stderr
        r = imcgen(world, *command, str(broken))
        errors = [x for x in r.stderr.splitlines() if ": error:" in x]
        assert r.returncode == 1 and "Traceback" not in r.stderr, r.stderr
        assert errors and errors[0].startswith(f"{broken}:4: error: malformed XML"), errors
    r = imcgen(world, "diff", str(nothing), str(IMC_5_4_31))
    assert r.returncode == 1 and "Traceback" not in r.stderr and str(nothing) in r.stderr
    # decode without --spec: the shipped IMC 5.4.31, not the installed project package
    raw = gzip.decompress((IDLE / "Data.lsf.gz").read_bytes())
    at = next(off for mgid, off in frame(raw) if mgid == ESTIMATED_STATE)
    size = struct.unpack_from("<H", raw, at + 4)[0]
    packet = raw[at : at + 22 + size].hex()
    r = imcgen(world, "log", "decode", packet, "-q")
    assert r.returncode == 0, r.stderr
    assert json.loads(r.stdout)["abbrev"] == "EstimatedState" and r.stderr == ""
    r = imcgen(world, "log", "decode", "zz", "54fe00", "-q")
    assert r.returncode == 1 and "Traceback" not in r.stderr
    assert [json.loads(x)["error"] for x in r.stdout.splitlines()] == ["bad_value", "truncated"]
    for spec, says in ((nothing, f"{nothing}: no such spec file"), (broken, f"{broken}:4:")):
        one_line(imcgen(world, "log", "decode", packet, "--spec", str(spec)), 1, says)
        one_line(imcgen(world, "net", "listen", "--spec", str(spec), "--duration", "0"), 1, says)


@pytest.mark.slow
@pytest.mark.parametrize("sub", ["info", "dump", "export csv", "cat", "usd", "plot"])
def test_a_missing_or_broken_spec_names_the_users_file(
    world: dict[str, Any], sub: str, tmp_path: Path
) -> None:
    broken: Path = world["broken"]
    missing = tmp_path / "missing.xml"
    cut = tmp_path / "cut.xml.gz"
    cut.write_bytes((IDLE / "IMC.xml.gz").read_bytes()[:5000])
    args = [a.replace("{log}", str(IDLE)) for a in SUBCOMMANDS[sub](tmp_path / "out")]
    for spec, says in (
        (missing, f"{missing}: no such spec file"),
        (broken, f"{broken}:4: error: malformed XML"),
        (cut, f"{cut}: cannot read the spec: the gzip stream is cut short"),
    ):
        line = one_line(imcgen(world, *args, "--spec", str(spec)), 1, says)
        assert ".cache" not in line  # the user's file, never the cache's copy
    # the log's own spec broken: named, with the hint
    log = tmp_path / "log"
    log.mkdir()
    (log / "Data.lsf.gz").write_bytes((IDLE / "Data.lsf.gz").read_bytes())
    (log / "IMC.xml").write_text(broken.read_text())
    args = [a.replace("{log}", str(log)) for a in SUBCOMMANDS[sub](tmp_path / "out")]
    line = one_line(imcgen(world, *args), 1, f"{log / 'IMC.xml'}:4: error: malformed XML")
    assert "--spec" in line


@pytest.mark.slow
def test_a_log_alone_is_read_with_the_shipped_spec(world: dict[str, Any], tmp_path: Path) -> None:
    counts = json.loads((IDLE / "counts.json").read_text())
    alone: Path = world["alone"]
    r = imcgen(world, "log", "info", str(alone), "--json")
    assert r.returncode == 0, r.stderr
    got = json.loads(r.stdout)
    assert got["counts"] == counts["counts"] and got["packets"] == counts["packets"]
    assert got["raw"] == {} and got["gzip_members"] == counts["gzip_members"]
    assert "IMC-5.4.31, the LSTS spec shipped with imcgen" in got["spec"]["used"]
    own = json.loads(imcgen(world, "log", "info", str(IDLE), "--json").stdout)
    assert own["counts"] == got["counts"] and own["systems"] == got["systems"]
    assert str(IDLE / "IMC.xml.gz") in own["spec"]["used"]
    # dump names the spec on stderr, once, and decodes every EstimatedState
    r = imcgen(world, "log", "dump", str(alone), "-m", "EstimatedState")
    assert r.returncode == 0 and len(r.stdout.splitlines()) == 838
    assert r.stderr.splitlines() == [
        (
            f"imcgen log: {alone}: read with IMC-5.4.31, the LSTS spec shipped with imcgen "
            "(the log has no IMC.xml.gz; its packets fit this spec)"
        )
    ]
    assert imcgen(world, "log", "dump", str(alone), "-q", "-m", "Announce").stderr == ""
    # a log whose packets do not fit the shipped spec: refused, with the hint
    raw = bytearray(gzip.decompress((IDLE / "Data.lsf.gz").read_bytes()))
    at = next(off for mgid, off in frame(bytes(raw)) if mgid == ESTIMATED_STATE)
    struct.pack_into("<H", raw, at + 2, 4000)  # an id IMC 5.4.31 does not have
    body = bytes(raw[at : at + 20 + struct.unpack_from("<H", raw, at + 4)[0]])
    crc = 0
    for b in body:
        crc ^= b
        for _ in range(8):
            crc = (crc >> 1) ^ 0xA001 if crc & 1 else crc >> 1
    struct.pack_into("<H", raw, at + len(body), crc)
    odd = tmp_path / "odd"
    odd.mkdir()
    (odd / "Data.lsf").write_bytes(bytes(raw))
    line = one_line(imcgen(world, "log", "info", str(odd)), 1, "no spec fits it")
    assert "id 4000" in line and "--spec" in line


@pytest.mark.slow
def test_python_open_gives_the_same_table_without_the_spec(
    world: dict[str, Any], monkeypatch: pytest.MonkeyPatch
) -> None:
    np = pytest.importorskip("numpy")
    monkeypatch.setenv("XDG_CACHE_HOME", world["env"]["XDG_CACHE_HOME"])
    monkeypatch.delenv("IMCGEN_CACHE_DIR", raising=False)
    sys.path.insert(0, str(ROOT / "generator"))
    from imcgen.tools import log

    alone = log.open(world["alone"])
    own = log.open(IDLE)
    assert "shipped with imcgen" in alone.imcgen_spec and "the log's own" in own.imcgen_spec
    a, b = alone.table("EstimatedState"), own.table("EstimatedState")
    assert len(a) == 838 and a.names == b.names
    for k in a.names:
        assert np.array_equal(a[k], b[k]), k


@pytest.mark.slow
def test_an_output_folder_that_does_not_exist_is_made(
    world: dict[str, Any], tmp_path: Path
) -> None:
    for sub, make in SUBCOMMANDS.items():
        if sub.startswith("info") or sub == "dump":
            continue
        if sub == "export parquet" and not _has("pyarrow"):
            continue
        out = tmp_path / sub.replace(" ", "_") / "not" / "yet"
        args = [a.replace("{log}", str(ROWS)) for a in make(out)]
        r = imcgen(world, *args, "-q")
        assert r.returncode == 0 and r.stderr == "" and "Traceback" not in r.stdout, r.stderr
        assert out.is_dir() and any(out.iterdir())
    # an output that cannot be written: one line
    blocker = tmp_path / "file"
    blocker.write_text("")
    r = imcgen(world, "log", "export", str(ROWS), "-o", str(blocker / "csv"))
    one_line(r, 1, str(blocker))


def _has(name: str) -> bool:
    try:
        __import__(name)
    except ImportError:
        return False
    return True


@pytest.mark.slow
def test_missing_optional_dependencies(world: dict[str, Any], tmp_path: Path) -> None:
    # CSV and JSON lines need no numpy, and give the same bytes as with it
    for fmt, out in (("csv", "csv"), ("jsonl", "a.jsonl")):
        with_np = imcgen(
            world, "log", "export", str(ROWS), "--format", fmt, "-o", str(tmp_path / "np" / out)
        )
        without = imcgen(
            world,
            "log",
            "export",
            str(ROWS),
            "--format",
            fmt,
            "-o",
            str(tmp_path / "no" / out),
            block="numpy",
        )
        assert with_np.returncode == 0 and without.returncode == 0, without.stderr
        a, b = tmp_path / "np" / out, tmp_path / "no" / out
        if fmt == "csv":
            names = sorted(p.name for p in a.iterdir())
            assert names == sorted(p.name for p in b.iterdir()) and "EstimatedState.csv" in names
            for n in names:
                assert (a / n).read_bytes() == (b / n).read_bytes(), n
        else:
            assert a.read_bytes() == b.read_bytes() and len(a.read_bytes()) > 10_000
    for sub, block, extra in (
        ("usd", "numpy", "imcgen[usd]"),
        ("usd", "pxr", "imcgen[usd]"),
        ("plot", "numpy", "imcgen[plot]"),
        ("plot", "matplotlib", "imcgen[plot]"),
        ("export parquet", "pyarrow", "imcgen[parquet]"),
        ("export kml", "numpy", "imcgen[maps]"),
        ("export netcdf", "netCDF4", "imcgen[netcdf]"),
        ("export netcdf", "numpy", "imcgen[netcdf]"),
        ("export mat", "scipy", "imcgen[mat]"),
    ):
        args = [a.replace("{log}", str(ROWS)) for a in SUBCOMMANDS[sub](tmp_path / "dep")]
        one_line(imcgen(world, *args, block=block), 1, extra)


def _actions(p: Any, name: str) -> Any:
    import argparse

    for a in p._actions:
        if isinstance(a, argparse._SubParsersAction):
            for n, sp in a.choices.items():
                yield from _actions(sp, f"{name} {n}")
        elif not isinstance(a, (argparse._HelpAction, argparse._VersionAction)):
            yield name, p, a


def test_help_tells_the_whole_truth() -> None:
    """Every option has help that gives its default (or says it is required) and its
    choices; every parser's epilog gives the exit status; the summaries list every
    subcommand."""
    import argparse

    sys.path.insert(0, str(ROOT / "generator"))
    from imcgen import cli

    parser = cli.build_parser()
    bad = []
    epilogs = set()
    for name, p, a in _actions(parser, "imcgen"):
        text = a.help or ""
        prints_and_exits = text.endswith(" and exit")  # as --help and --version: no default
        if a.option_strings and not a.required and "default" not in text and not prints_and_exits:
            bad.append(f"{name} {a.option_strings[0]}: no default in {text!r}")
        if not text:
            bad.append(f"{name} {a.dest}: no help")
        bad += [
            f"{name} {a.dest}: choice {c} not in its help"
            for c in a.choices or ()
            if str(c) not in text
        ]
        epilogs.add((name, "xit status" in (p.epilog or "")))
    assert not bad, "\n".join(bad)
    assert all(ok for _, ok in epilogs), sorted(n for n, ok in epilogs if not ok)
    assert len(epilogs) > 15
    top = parser.format_help()
    for command in cli.COMMANDS:
        assert f"    {command}" in top and f"{command}:" in top  # listed, with its exit status
    sub = next(a for a in parser._actions if isinstance(a, argparse._SubParsersAction))
    log = sub.choices["log"]
    log_help = log.format_help()
    names = next(a for a in log._actions if isinstance(a, argparse._SubParsersAction)).choices
    assert set(names) == {
        "info",
        "dump",
        "export",
        "cat",
        "decode",
        "pcap",
        "mcap",
        "rosbag",
        "usd",
        "plot",
    }
    for n in names:
        assert f"    {n}" in log_help and n in cli.COMMANDS["log"][1]


def test_times_in_iso_8601_and_since_the_start() -> None:
    sys.path.insert(0, str(ROOT / "generator"))
    from imcgen.tools.log.reader import When, parse_when, resolve

    assert parse_when("2026-12-17T08:24:35Z") == When(1797495875.0, False)
    assert parse_when("2026-12-17T08:24:35") == When(1797495875.0, False)  # UTC
    assert parse_when("2026-12-17T09:24:35+01:00") == When(1797495875.0, False)
    assert parse_when("+12.5") == When(12.5, True) and parse_when("30") == When(30.0, True)
    assert parse_when("1797495875.25") == When(1797495875.25, False)
    got = resolve({"start": parse_when("+10"), "end": parse_when("1797495875"), "src": None}, 100.0)
    assert got == {"start": 110.0, "end": 1797495875.0, "src": None}
    import argparse

    with pytest.raises(argparse.ArgumentTypeError, match="not a time"):
        parse_when("yesterday")


@pytest.mark.slow
def test_from_and_to_since_the_start_cut_the_same_window(
    world: dict[str, Any], tmp_path: Path
) -> None:
    counts = json.loads((IDLE / "counts.json").read_text())
    t0 = counts["ts_first"]
    epoch = imcgen(
        world,
        "log",
        "dump",
        str(IDLE),
        "-m",
        "EstimatedState",
        "--from",
        repr(t0 + 5),
        "--to",
        repr(t0 + 15),
    )
    rel = imcgen(
        world, "log", "dump", str(IDLE), "-m", "EstimatedState", "--from", "+5", "--to", "+15"
    )
    assert epoch.returncode == 0 and rel.returncode == 0, rel.stderr
    lines = epoch.stdout.splitlines()
    assert lines and rel.stdout.splitlines() == lines
    assert all(t0 + 5 <= json.loads(x)["timestamp"] < t0 + 15 for x in lines)
    bad = imcgen(world, "log", "dump", str(IDLE), "--from", "soon")
    assert bad.returncode == 2 and "not a time" in bad.stderr and "Traceback" not in bad.stderr


@pytest.mark.slow
def test_gzipped_specs_are_read_by_every_command(world: dict[str, Any], tmp_path: Path) -> None:
    """IMC.xml.gz, as every DUNE log carries it, is a spec like any other."""
    gz = IDLE / "IMC.xml.gz"
    plain = tmp_path / "IMC.xml"
    plain.write_bytes(gzip.decompress(gz.read_bytes()))
    r = imcgen(world, "check", str(gz))
    assert r.returncode == 0 and "ok: IMC 5.4.31, 350 messages" in r.stdout, r.stderr
    assert "md5 22407368013bd2a0edb929a3c736d20d" in r.stdout  # the XML's, as the log names it
    r = imcgen(world, "diff", str(gz), str(plain))
    assert r.returncode == 0, r.stderr
    r = imcgen(world, "docs", "--spec", str(gz), "--out", str(tmp_path / "docs"), "-q")
    assert r.returncode == 0 and r.stdout == "" and r.stderr == "", r.stderr
    assert any((tmp_path / "docs").iterdir())
    out = tmp_path / "gen"
    r = imcgen(world, "generate", "--spec", str(gz), "--out", str(out), "--backend", "python")
    assert r.returncode == 0, r.stderr
    assert (
        "22407368013bd2a0edb929a3c736d20d"
        in (out / "python" / "imc" / "_pure" / "messages.py").read_text()
    )
    # a gzip cut short is one diagnostic naming the file
    cut = tmp_path / "cut.xml.gz"
    cut.write_bytes(gz.read_bytes()[:4000])
    r = imcgen(world, "generate", "--spec", str(cut), "--out", str(out))
    assert r.returncode == 1 and r.stderr.splitlines() == [
        f"{cut}:0: error: cannot read spec: the gzip stream is cut short"
    ]
