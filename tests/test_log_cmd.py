"""`imcgen log`: every subcommand on a genuine DUNE log folder and on bad input.

The commands run as a user runs them (``python3 -m imcgen log ...``), with the cache
of generated packages in a temporary folder (XDG_CACHE_HOME)."""

from __future__ import annotations

import csv
import gzip
import json
import os
import subprocess
import sys
from pathlib import Path

import pytest
from conftest import ROOT, SHARED

LOGS = SHARED / "logs" / "lauv-xplore-1" / "20261217"
IDLE = LOGS / "082353"
ROWS = LOGS / "082435_rows"


@pytest.fixture(scope="module")
def env(tmp_path_factory: pytest.TempPathFactory) -> dict[str, str]:
    e = dict(os.environ)
    e["PYTHONPATH"] = str(ROOT / "generator")
    e["XDG_CACHE_HOME"] = str(tmp_path_factory.mktemp("cache"))
    return e


def log(
    env: dict[str, str], *args: str, stdin: bytes | None = None
) -> subprocess.CompletedProcess[bytes]:
    return subprocess.run(
        [sys.executable, "-m", "imcgen", "log", *args],
        capture_output=True,
        env=env,
        input=stdin,
        timeout=600,
        check=False,
    )


def test_info_and_the_cache(env: dict[str, str]) -> None:
    counts = json.loads((IDLE / "counts.json").read_text())
    first = log(env, "info", str(IDLE), "--json")
    assert first.returncode == 0, first.stderr.decode()
    info = json.loads(first.stdout)
    assert info["packets"] == counts["packets"]
    assert info["counts"] == counts["counts"]
    assert info["systems"] == {"0x001E": "lauv-xplore-1", "0xFFEF": "dune-sendmsg"}
    assert info["entities"]["0x001E/3"] == "Attitude"
    assert info["time"]["first"] == counts["ts_first"] and info["time"]["min"] == counts["ts_min"]
    assert info["spec"]["log"].startswith("IMC 5.4.31 (MD5 22407368013bd2a0edb929a3c736d20d")
    assert info["spec"]["compatible"] is True
    assert info["skipped"] == {}
    # counted in the one read of the data, as DUNE wrote them
    assert info["gzip_members"] == counts["gzip_members"] > 1
    # the package was generated from the log's own spec, once
    found = list(
        (Path(env["XDG_CACHE_HOME"]) / "imcgen" / "packages").glob(
            "22407368013bd2a0edb929a3c736d20d-*"
        )
    )
    assert len(found) == 1, found
    cache = found[0]
    assert (cache / "python" / "imc" / "lsf" / "__init__.py").is_file()
    stamp = (cache / "python" / "imc" / "lsf" / "__init__.py").stat().st_mtime_ns
    text = log(env, "info", str(IDLE))
    assert text.returncode == 0
    assert b"lauv-xplore-1/3    Attitude" in text.stdout
    assert b"packets  43,561" in text.stdout
    assert (cache / "python" / "imc" / "lsf" / "__init__.py").stat().st_mtime_ns == stamp


def test_dump(env: dict[str, str]) -> None:
    r = log(env, "dump", str(IDLE), "-m", "EstimatedState", "--src", "0x1E")
    assert r.returncode == 0, r.stderr.decode()
    lines = [json.loads(x) for x in r.stdout.splitlines()]
    assert len(lines) == 838
    assert {x["abbrev"] for x in lines} == {"EstimatedState"}
    assert set(lines[0]["fields"]) >= {"lat", "lon", "depth"}
    raw = log(env, "dump", str(IDLE), "--raw", "-m", "Heartbeat")
    rows = [json.loads(x) for x in raw.stdout.splitlines()]
    assert len(rows) == 41 and rows[0]["raw"].startswith("54fe9600")
    # the hex decodes back to the same message
    back = log(env, "decode", rows[0]["raw"], "--spec", str(IDLE / "IMC.xml.gz"))
    assert back.returncode == 0, back.stderr.decode()
    assert json.loads(back.stdout)["abbrev"] == "Heartbeat"


def test_export_csv_jsonl(env: dict[str, str], tmp_path: Path) -> None:
    r = log(
        env,
        "export",
        str(ROWS),
        "--format",
        "csv",
        "-o",
        str(tmp_path / "csv"),
        "-m",
        "EstimatedState",
        "-m",
        "EntityState",
        "--fields",
        "x,y,depth,state",
    )
    assert r.returncode == 0, r.stderr.decode()
    with (tmp_path / "csv" / "EstimatedState.csv").open() as f:
        rows = list(csv.DictReader(f))
    assert len(rows) == 1451
    assert list(rows[0]) == ["timestamp", "src", "src_ent", "dst", "dst_ent", "x", "y", "depth"]
    assert max(float(x["depth"]) for x in rows) > 1.0  # the YoYo dives
    with (tmp_path / "csv" / "EntityState.csv").open() as f:
        assert list(next(csv.reader(f))) == [
            "timestamp",
            "src",
            "src_ent",
            "dst",
            "dst_ent",
            "state",
        ]
    t0 = float(rows[100]["timestamp"])
    r = log(
        env,
        "export",
        str(ROWS),
        "--format",
        "jsonl",
        "-o",
        str(tmp_path / "a.jsonl"),
        "-m",
        "EstimatedState",
        "--from",
        repr(t0),
    )
    assert r.returncode == 0, r.stderr.decode()
    got = [json.loads(x) for x in (tmp_path / "a.jsonl").read_text().splitlines()]
    assert len(got) == sum(float(x["timestamp"]) >= t0 for x in rows)


def test_export_parquet_tree_queried_by_duckdb(env: dict[str, str], tmp_path: Path) -> None:
    duckdb = pytest.importorskip("duckdb")
    pytest.importorskip("pyarrow")
    out = tmp_path / "pq"
    r = log(env, "export", str(SHARED / "logs"), "--format", "parquet", "-o", str(out), "-j", "2")
    assert r.returncode == 0, r.stderr.decode()
    con = duckdb.connect()
    glob = f"{out}/**/*.parquet"
    rows = con.execute(
        f"select count(*) from read_parquet('{glob}', hive_partitioning=true, union_by_name=true) "
        "where message = 'EstimatedState' and system = 'lauv-xplore-1'"
    ).fetchone()
    assert rows == (838 + 1451,)
    total = {
        m: n
        for m, n in con.execute(
            f"select message, count(*) from read_parquet('{glob}', hive_partitioning=true, "
            "union_by_name=true) group by message"
        ).fetchall()
    }
    want: dict[str, int] = {}
    for folder in (IDLE, ROWS):
        for k, v in json.loads((folder / "counts.json").read_text())["counts"].items():
            want[k] = want.get(k, 0) + v
    assert total == want
    depth = con.execute(
        f"select max(depth) from read_parquet('{out}/message=EstimatedState/*/*.parquet', "
        "hive_partitioning=true)"
    ).fetchone()
    assert depth is not None and depth[0] > 1.0


def test_cat_merges_and_cuts(env: dict[str, str], tmp_path: Path) -> None:
    idle = json.loads((IDLE / "counts.json").read_text())
    rows = json.loads((ROWS / "counts.json").read_text())
    out = tmp_path / "merged"
    r = log(
        env, "cat", str(IDLE), str(ROWS), "-o", str(out), "-m", "EstimatedState", "-m", "Announce"
    )
    assert r.returncode == 0, r.stderr.decode()
    assert (out / "Data.lsf.gz").is_file() and (out / "IMC.xml.gz").is_file()
    info = json.loads(log(env, "info", str(out), "--json").stdout)
    assert info["counts"] == {
        "Announce": idle["counts"]["Announce"] + rows["counts"]["Announce"],
        "EstimatedState": 838 + 1451,
    }
    dumped = [json.loads(x) for x in log(env, "dump", str(out)).stdout.splitlines()]
    stamps = [d["timestamp"] for d in dumped]
    assert stamps == sorted(stamps)  # these two messages are monotonic in each log
    t0, t1 = rows["ts_first"] + 10, rows["ts_first"] + 20
    cut = tmp_path / "cut.lsf"
    r = log(env, "cat", str(ROWS), "-o", str(cut), "--from", repr(t0), "--to", repr(t1))
    assert r.returncode == 0, r.stderr.decode()
    got = [
        json.loads(x)
        for x in log(env, "dump", str(cut), "--spec", str(ROWS / "IMC.xml.gz")).stdout.splitlines()
    ]
    assert got and all(t0 <= d["timestamp"] < t1 for d in got)


def test_decode_stdin_stream(env: dict[str, str]) -> None:
    data = gzip.decompress((IDLE / "Data.lsf.gz").read_bytes())[:5000]
    r = log(env, "decode", "--spec", str(IDLE / "IMC.xml.gz"), stdin=b"\x00garbage" + data)
    lines = [json.loads(x) for x in r.stdout.splitlines()]
    assert lines[0] == {"skipped": 8, "offset": 0, "reason": "garbage"}
    assert lines[1]["abbrev"] == "LoggingControl"
    assert lines[-1].get("reason") == "truncated"  # the 5000 bytes cut the last packet
    assert r.returncode == 1
    bad = log(env, "decode", "--spec", str(IDLE / "IMC.xml.gz"), "54fe00", "zz")
    assert bad.returncode == 1
    assert [json.loads(x)["error"] for x in bad.stdout.splitlines()] == ["truncated", "bad_value"]


def test_bad_input(env: dict[str, str], tmp_path: Path) -> None:
    def one_line(r: subprocess.CompletedProcess[bytes], what: str, status: int = 1) -> None:
        assert r.returncode == status
        err = r.stderr.decode().strip().splitlines()
        assert len(err) == 1 and what in err[0] and "Traceback" not in r.stderr.decode(), err

    one_line(log(env, "info", str(tmp_path / "nothing")), "no such file")
    one_line(log(env, "info", str(tmp_path)), "not a log folder")
    for sub in ("dump", "export", "cat"):
        extra = ["-o", str(tmp_path / "o")] if sub in ("export", "cat") else []
        one_line(
            log(env, sub, str(tmp_path), *extra),
            "no log folder" if sub != "dump" else "not a log folder",
        )
    # a corrupt gzip: what could be read is still written
    folder = tmp_path / "corrupt"
    folder.mkdir()
    (folder / "IMC.xml.gz").write_bytes((IDLE / "IMC.xml.gz").read_bytes())
    data = bytearray((IDLE / "Data.lsf.gz").read_bytes())
    mid = len(data) // 2
    data[mid : mid + 200] = bytes(200)
    (folder / "Data.lsf.gz").write_bytes(bytes(data))
    r = log(env, "dump", str(folder))
    one_line(r, "corrupt gzip", status=3)  # partial: what came before was written
    assert len(r.stdout.splitlines()) > 5000
    r = log(env, "info", str(folder))
    assert r.returncode == 3 and b"corrupt gzip" in r.stderr and b"packets" in r.stdout
    # an unreadable spec
    bad = tmp_path / "badspec"
    bad.mkdir()
    (bad / "Data.lsf.gz").write_bytes((IDLE / "Data.lsf.gz").read_bytes())
    (bad / "IMC.xml").write_text("<messages><message abbrev='x'")
    one_line(log(env, "info", str(bad)), f"{bad / 'IMC.xml'}:1: error: malformed XML")
    # a truncated gzip is read up to the cut, with one line, and exit 3 (partial)
    cut = tmp_path / "cut"
    cut.mkdir()
    (cut / "IMC.xml.gz").write_bytes((IDLE / "IMC.xml.gz").read_bytes())
    whole = (IDLE / "Data.lsf.gz").read_bytes()
    (cut / "Data.lsf.gz").write_bytes(whole[: len(whole) // 2])
    r = log(env, "dump", str(cut))
    one_line(r, "cut short", status=3)
    assert 10000 < len(r.stdout.splitlines()) < 43561


def test_progress_only_on_a_terminal_after_a_second(monkeypatch: pytest.MonkeyPatch) -> None:
    import io

    sys.path.insert(0, str(ROOT / "generator"))
    from imcgen.tools.log import progress as lib

    class Tty(io.StringIO):
        def isatty(self) -> bool:
            return True

    clock = [100.0]
    monkeypatch.setattr(lib.time, "monotonic", lambda: clock[0])
    tty, pipe = Tty(), io.StringIO()
    shown, hidden = lib.Progress("export", total=10, stream=tty), lib.Progress("x", stream=pipe)
    shown.update(1)
    assert tty.getvalue() == ""  # under a second: nothing
    clock[0] += 1.5
    shown.update(5)
    hidden.update(5)
    shown.done()
    assert tty.getvalue() == "\rexport [###############...............] 5/10\n"
    assert pipe.getvalue() == ""


def test_installed_package_used_when_its_fingerprints_match(
    monkeypatch: pytest.MonkeyPatch, tmp_path: Path
) -> None:
    """package_for takes the installed imc when it lays out every message of the
    log's spec the same way, and generates one from the spec otherwise."""
    import importlib
    import importlib.util

    sys.path.insert(0, str(ROOT / "generator"))
    from imcgen.codegen.generate import generate
    from imcgen.tools.log import reader as lib

    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path / "cache"))
    generate(SHARED / "imc" / "IMC-5.4.31.xml", tmp_path / "pkg", ["python"])
    init = tmp_path / "pkg" / "python" / "imc" / "__init__.py"
    spec = importlib.util.spec_from_file_location(
        "imc_installed_31", init, submodule_search_locations=[str(init.parent)]
    )
    assert spec and spec.loader
    mod = importlib.util.module_from_spec(spec)
    sys.modules["imc_installed_31"] = mod
    spec.loader.exec_module(mod)
    importlib.import_module("imc_installed_31.lsf")
    from imcgen.tools import packages

    monkeypatch.setattr(packages, "installed", lambda: mod)
    xml = gzip.decompress((IDLE / "IMC.xml.gz").read_bytes())
    # the log's spec has AckMsg, which 5.4.31's package lacks: generated
    assert lib.package_for(xml).origin == "generated"
    # a spec of only the messages both hold: the installed package
    start = xml.index(b'<message id="2040"')
    end = xml.index(b"</message>", start) + len(b"</message>")
    both = xml[:start] + xml[end:]
    chosen = lib.package_for(both)
    assert chosen.origin == "installed" and chosen.module is mod
