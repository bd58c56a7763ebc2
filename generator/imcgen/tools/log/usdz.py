"""A mission's stage as one ``.usdz`` package: a small root layer (the stage's metadata,
/World, /World/NED, the plans) whose subLayers are a crate layer per vehicle, written by
forked worker processes side by side (vehicles dealt longest first), then packed into
one stored, 64-byte-aligned zip (``zip_stored``)."""

from __future__ import annotations

import os
import signal
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import Any

from imcgen.forked import Link, Worker, results
from imcgen.tools.log import reader as lib
from imcgen.tools.log import stage
from imcgen.tools.log.mission import Mission, Vehicle
from imcgen.tools.log.stage import (
    USD_HINT,
    StageInfo,
    _Clock,
    _Frame,
    _info,
    _new_layer,
    _plans_prims,
    _Specs,
    _stage_metadata,
    _time_metadata,
    _world,
)

#: the root layer's name in a .usdz package, and the folder of the vehicles' layers
PACKAGE_ROOT = "root.usda"


PACKAGE_VEHICLES = "vehicles"


def _vehicle_layer(v: Vehicle) -> str:
    """A vehicle's layer's path in the package (and in the folder it is written to
    before it is zipped)."""
    return f"{PACKAGE_VEHICLES}/{v.name}.usdc"


def deal(sizes: Sequence[int], jobs: int) -> list[list[int]]:
    """The indexes of ``sizes`` dealt to at most ``jobs`` bins, longest first, each to
    the bin with the least so far (no empty bin)."""
    bins: list[list[int]] = [[] for _ in range(max(1, min(jobs, len(sizes))))]
    load = [0] * len(bins)
    for i in sorted(range(len(sizes)), key=lambda k: (-sizes[k], k)):
        b = load.index(min(load))
        bins[b].append(i)
        load[b] += sizes[i]
    return bins


def _vehicle_layers(
    vehicles: Sequence[Vehicle],
    which: Sequence[int],
    frame: _Frame,
    end: float,
    package: Path,
    done: Callable[[int], None],
) -> dict[str, float]:
    """The layers of the vehicles ``which`` (indexes into ``vehicles``), one a vehicle,
    at its place in the ``package`` folder: its prims under ``over`` specs of /World/NED/Vehicles and
    /World/NED/Tracks, and the root's time codes per second (a sublayer's own rate would
    scale its times). ``done`` is called with each vehicle's samples once its layer is
    saved. The phases' timings."""
    clock = _Clock(("compute", "samples", "author", "save"))
    s = _Specs()
    for i in which:
        v = vehicles[i]
        path = package / _vehicle_layer(v)
        layer = s.Sdf.Layer.CreateNew(str(path))
        if layer is None:
            raise lib.LogCommandError(f"{path}: cannot write it")
        with s.Sdf.ChangeBlock():
            world = s.Sdf.PrimSpec(layer, "World", s.Sdf.SpecifierOver)
            ned = s.prim(world, "NED", "", over=True)
            groups = [s.prim(ned, n, "", over=True) for n in ("Vehicles", "Tracks")]
            stage._vehicle(s, groups[0], groups[1], v, i, frame, clock)
            _time_metadata(layer, frame, end)
        clock.lap(None)
        if not layer.Save():
            raise lib.LogCommandError(f"{path}: cannot write it")
        del layer
        clock.lap("save")
        done(len(v))
    return clock.timings()


def _run_jobs(
    vehicles: Sequence[Vehicle],
    bins: list[list[int]],
    frame: _Frame,
    end: float,
    package: Path,
    progress: Callable[[int], None] | None,
) -> list[dict[str, float]]:
    """The bins' layers written by a forked process each (by this process for one bin):
    the timings of each. A process that fails or is killed: LogCommandError naming its
    vehicles, the others stopped at once. A worker sends its samples as each vehicle is
    done, then its timings or its error (``imcgen.forked``)."""
    written = [0]

    def count(n: int) -> None:
        written[0] += n
        if progress is not None:
            progress(written[0])

    if len(bins) == 1:
        try:
            return [_vehicle_layers(vehicles, bins[0], frame, end, package, count)]
        except Exception as e:  # noqa: BLE001 - what a forked worker would report
            raise lib.LogCommandError(_failed(vehicles, bins[0], _why(e))) from None

    def work(b: list[int]) -> Callable[[Link], dict[str, float]]:
        return lambda link: _vehicle_layers(vehicles, b, frame, end, package, link.send)

    workers = {Worker(work(b)): b for b in bins}
    timings: dict[Worker[dict[str, float]], dict[str, float]] = {}
    try:
        for w, word in results(list(workers)):
            if word is None:  # the worker is done
                if w in timings:
                    w.wait()
                    continue
                raise lib.LogCommandError(_failed(vehicles, workers[w], w.why()))
            kind, value = word
            if kind == "message":
                count(value)
            elif kind == "result":
                timings[w] = value
            else:
                raise lib.LogCommandError(_failed(vehicles, workers[w], _why(value)))
    finally:
        for w in workers:  # left by an error or Ctrl-C: stopped
            w.stop()
    return [timings[w] for w in workers]


def _why(e: BaseException) -> str:
    text = str(e).strip()
    if not isinstance(e, lib.LogCommandError):
        text = f"{type(e).__name__}: {text}" if text else type(e).__name__
    return text[:500]


def _failed(vehicles: Sequence[Vehicle], which: Sequence[int], why: str) -> str:
    names = ", ".join(vehicles[i].name for i in which)
    return f"the worker writing the layer(s) of {names} failed: {why}"


def zip_stored(dest: Path, files: Sequence[tuple[Path, str]]) -> None:
    """A zip of ``files`` ((path, name in the archive), in that order) as a usdz package
    wants it: stored (no compression), each file's data on a 64-byte boundary (padded
    by the local header's extra field). The data is copied by the kernel
    (``os.copy_file_range``) and checksummed once: 0.3 s of CPU for 256 MB of layers,
    where ``Sdf.ZipFileWriter`` takes 1.1 s (usd-core 26.11). No zip64: past 4 GiB,
    LogCommandError."""
    import struct
    import time
    import zlib

    now = time.localtime()
    dos_time = (now.tm_hour << 11) | (now.tm_min << 5) | (now.tm_sec // 2)
    dos_date = ((now.tm_year - 1980) << 9) | (now.tm_mon << 5) | now.tm_mday
    central = []
    with open(dest, "wb") as z:
        for path, name in files:
            raw = name.encode("ascii")
            with open(path, "rb") as src:
                size = os.fstat(src.fileno()).st_size
                offset = z.tell()
                pad = -(offset + 30 + len(raw)) % 64
                if 0 < pad < 4:  # an extra field is at least its 4-byte header
                    pad += 64
                if offset + 30 + len(raw) + pad + size >= 1 << 32:
                    raise lib.LogCommandError(
                        f"{dest.name}: over 4 GiB, more than a zip without zip64 holds "
                        "(write a .usdc stage)"
                    )
                crc = 0
                while chunk := src.read(1 << 24):
                    crc = zlib.crc32(chunk, crc)
                extra = struct.pack("<HH", 0x1986, pad - 4) + bytes(pad - 4) if pad else b""
                fixed = (20, 0, 0, dos_time, dos_date, crc, size, size, len(raw))
                z.write(struct.pack("<IHHHHHIIIHH", 0x04034B50, *fixed, len(extra)))
                z.write(raw + extra)
                z.flush()
                src.seek(0)
                _copy(src, z, size)
            central.append(
                struct.pack(
                    "<IHHHHHHIIIHHHHHII",
                    0x02014B50,
                    (3 << 8) | 20,  # made by: Unix, zip 2.0
                    *fixed,
                    0,  # extra field
                    0,  # comment
                    0,  # disk
                    0,  # internal attributes
                    0o100644 << 16,  # a regular file, rw-r--r--
                    offset,
                )
                + raw
            )
        start = z.tell()
        z.writelines(central)
        end = z.tell()
        n = len(central)
        z.write(struct.pack("<IHHHHIIH", 0x06054B50, 0, 0, n, n, end - start, start, 0))


def _copy(src: Any, dst: Any, size: int) -> None:
    """``size`` bytes from ``src`` to ``dst`` at their offsets, by the kernel where it
    can (else through this process)."""
    import errno
    import shutil

    done = 0
    try:
        while done < size:
            n = os.copy_file_range(src.fileno(), dst.fileno(), size - done)
            if n <= 0:
                raise OSError(errno.EIO, f"{src.name}: shorter than it was")
            done += n
    except OSError as e:
        if e.errno not in (errno.EXDEV, errno.ENOSYS, errno.EINVAL, errno.EOPNOTSUPP) or done:
            raise
        shutil.copyfileobj(src, dst)
    dst.seek(0, os.SEEK_END)


def _on_sigterm() -> Any:
    """SIGTERM (``timeout``, ``kill``) made SystemExit(143) in the main thread while the
    package is written, so the workers are stopped and the temporary layers removed as
    on Ctrl-C: the handler it replaced (None off the main thread)."""
    import threading

    if threading.current_thread() is not threading.main_thread():
        return None

    def stop(signum: int, _frame: Any) -> None:
        raise SystemExit(128 + signum)

    return signal.signal(signal.SIGTERM, stop)


def _write_package(
    mission: Mission,
    vehicles: list[Vehicle],
    frame: _Frame,
    end: float,
    out: Path,
    timings: dict[str, float] | None,
    jobs: int | None,
    progress: Callable[[int], None] | None = None,
) -> StageInfo:
    """The stage as a .usdz package (uncompressed zip, the root layer first): the root
    layer (the stage's metadata, /World, /World/NED, empty Vehicles and Tracks scopes
    whose ``primOrder`` keeps the vehicles' order, the plans) with the vehicles' layers
    as its subLayers, those written in parallel by ``jobs`` processes (vehicles dealt
    longest first). The layers are written to a temporary folder beside ``out`` that
    goes away whatever happens; ``out`` appears only once complete."""
    import importlib.util
    import shutil
    import tempfile
    import time

    if importlib.util.find_spec("pxr") is None:  # said before any work, as _Specs says it
        raise lib.LogCommandError(USD_HINT)
    jobs = jobs or os.cpu_count() or 1
    bins = deal([len(v) for v in vehicles], jobs)
    try:
        out.parent.mkdir(parents=True, exist_ok=True)
        tmpdir = Path(tempfile.mkdtemp(prefix=f".{out.name}.", dir=out.parent))
    except OSError as e:
        raise lib.LogCommandError(f"{out}: cannot write it ({e.strerror})") from None
    old = _on_sigterm()
    try:
        (tmpdir / PACKAGE_VEHICLES).mkdir()
        wall, cpu0, child0 = time.perf_counter(), time.process_time(), os.times()
        parts = _run_jobs(vehicles, bins, frame, end, tmpdir, progress)
        child1 = os.times()
        workers_wall = time.perf_counter() - wall
        workers_cpu = (
            time.process_time()
            - cpu0
            + child1.children_user
            + child1.children_system
            - child0.children_user
            - child0.children_system
        )
        # usd-core is used here only once the workers are done: a fork is safe before
        # it has started threads of its own (it does at its first layer)
        s = _Specs()
        clock = _Clock(("package",))
        root = _new_layer(s, out, tmpdir / PACKAGE_ROOT)
        with s.Sdf.ChangeBlock():
            ned = _world(s, root)
            for n in ("Vehicles", "Tracks"):
                g = s.prim(ned, n, "Scope")
                g.nameChildrenOrder = [v.name for v in vehicles]
            plans = _plans_prims(s, ned, mission, vehicles, frame)
            _stage_metadata(s, root, mission, frame, end)
            layers = [_vehicle_layer(v) for v in vehicles]
            root.subLayerPaths[:] = layers
        if not root.Save():
            raise lib.LogCommandError(f"{out}: cannot write it")
        del root
        zipped = tmpdir / f"package{out.suffix}"
        zip_stored(zipped, [(tmpdir / n, n) for n in [PACKAGE_ROOT, *layers]])
        os.replace(zipped, out)
        clock.lap("package")
    except RuntimeError as e:  # Tf.ErrorException
        raise lib.LogCommandError(f"{out}: cannot write it ({str(e).strip()[:300]})") from None
    except OSError as e:
        raise lib.LogCommandError(f"{out}: cannot write it ({e.strerror})") from None
    finally:
        shutil.rmtree(tmpdir, ignore_errors=True)
        if old is not None:
            signal.signal(signal.SIGTERM, old)
    if timings is not None:
        for k in ("compute", "samples", "author", "save"):
            for c in ("", " cpu"):
                timings[k + c] = sum(p[k + c] for p in parts)
        timings.update({"workers": workers_wall, "workers cpu": workers_cpu})
        timings.update(clock.timings())
    return _info(out, {v.name: len(v) for v in vehicles}, frame, end, plans)
