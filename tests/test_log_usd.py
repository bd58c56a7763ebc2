"""`imcgen log usd` and `imcgen log plot`: a log's vehicles as an OpenUSD stage and a picture.

The stage is opened with pxr.Usd and every vehicle's world transform at its sampled
times is compared with the pose computed here, with this file's own WGS-84 and
rotation code, from each EstimatedState's lat/lon/height, x/y/z and phi/theta/psi.
Logs: the genuine DUNE logs of ../shared/logs (a Goto and a YoYo), and a log of three
vehicles made with the encoders (a reference point moved mid-log, a gap, attitudes
over the whole circle, names that are not prim names)."""

from __future__ import annotations

import gzip
import json
import math
import os
import subprocess
import sys
from pathlib import Path
from typing import Any

import pytest
from conftest import ROOT, SHARED

np = pytest.importorskip("numpy")
Usd = pytest.importorskip("pxr.Usd")
import itertools

from pxr import Sdf, UsdGeom

LOGS = SHARED / "logs" / "lauv-xplore-1" / "20261217"
IDLE = LOGS / "082353"
ROWS = LOGS / "082435_rows"

# -- this test's own geodesy and rotations ---------------------------------------------------------

A = 6378137.0
F = 1 / 298.257223563
E2 = F * (2 - F)


def to_ecef(lat: float, lon: float, h: float) -> np.ndarray:
    n = A / math.sqrt(1 - E2 * math.sin(lat) ** 2)
    return np.array(
        [
            (n + h) * math.cos(lat) * math.cos(lon),
            (n + h) * math.cos(lat) * math.sin(lon),
            (n * (1 - E2) + h) * math.sin(lat),
        ]
    )


def ned_to_ecef(lat: float, lon: float) -> np.ndarray:
    """Columns: north, east, down at (lat, lon), in ECEF."""
    sl, cl, so, co = math.sin(lat), math.cos(lat), math.sin(lon), math.cos(lon)
    return np.array([[-sl * co, -so, -cl * co], [-sl * so, co, -cl * so], [cl, 0.0, -sl]])


def to_geodetic(p: np.ndarray) -> tuple[float, float, float]:
    """ECEF to geodetic by Newton's method on the latitude (not the code's iteration)."""
    x, y, z = p
    lon = math.atan2(y, x)
    r = math.hypot(x, y)
    lat = math.atan2(z, r)
    for _ in range(50):
        n = A / math.sqrt(1 - E2 * math.sin(lat) ** 2)
        h = r / math.cos(lat) - n
        new = math.atan2(z, r * (1 - E2 * n / (n + h)))
        if abs(new - lat) < 1e-15:
            break
        lat = new
    n = A / math.sqrt(1 - E2 * math.sin(lat) ** 2)
    return lat, lon, r / math.cos(lat) - n


def rot_zyx(phi: float, theta: float, psi: float) -> np.ndarray:
    def rx(a: float) -> np.ndarray:
        return np.array([[1, 0, 0], [0, math.cos(a), -math.sin(a)], [0, math.sin(a), math.cos(a)]])

    def ry(a: float) -> np.ndarray:
        return np.array([[math.cos(a), 0, math.sin(a)], [0, 1, 0], [-math.sin(a), 0, math.cos(a)]])

    def rz(a: float) -> np.ndarray:
        return np.array([[math.cos(a), -math.sin(a), 0], [math.sin(a), math.cos(a), 0], [0, 0, 1]])

    return rz(psi) @ ry(theta) @ rx(phi)


T_ENU = np.array([[0.0, 1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, -1.0]])  # NED to ENU


class Frame:
    def __init__(self, lat: float, lon: float, h: float) -> None:
        self.p0 = to_ecef(lat, lon, h)
        self.r0 = ned_to_ecef(lat, lon)

    @classmethod
    def first(cls, s: dict[str, float]) -> Frame:
        p = to_ecef(s["lat"], s["lon"], s["height"]) + ned_to_ecef(s["lat"], s["lon"]) @ [
            s["x"],
            s["y"],
            s["z"],
        ]
        return cls(*to_geodetic(p))

    def pose(self, s: dict[str, float]) -> tuple[np.ndarray, np.ndarray]:
        """(position, rotation) in the stage's ENU world frame."""
        p = to_ecef(s["lat"], s["lon"], s["height"]) + ned_to_ecef(s["lat"], s["lon"]) @ [
            s["x"],
            s["y"],
            s["z"],
        ]
        ned = self.r0.T @ (p - self.p0)
        return T_ENU @ ned, T_ENU @ rot_zyx(s["phi"], s["theta"], s["psi"])


def check_poses(
    prim: Any, samples: list[dict[str, float]], frame: Frame, t0: float, rate: float
) -> None:
    xf = UsdGeom.Xformable(prim)
    times = xf.GetTimeSamples()
    assert len(times) == len(samples)
    # the pose is one time-sampled matrix op: a rigid transform at every sample
    ops = xf.GetOrderedXformOps()
    assert [op.GetOpName() for op in ops] == ["xformOp:transform"]
    assert ops[0].GetNumTimeSamples() == len(samples)
    for tc in times[:: max(1, len(times) // 50)]:
        r = np.array(ops[0].Get(tc))[:3, :3]
        assert np.abs(r @ r.T - np.eye(3)).max() < 1e-12
        assert np.linalg.det(r) == pytest.approx(1.0, abs=1e-12)
    worst_p = worst_r = 0.0
    for s in samples[:: max(1, len(samples) // 300)] + samples[-1:]:
        tc = (s["timestamp"] - t0) * rate
        m = np.array(xf.ComputeLocalToWorldTransform(Usd.TimeCode(tc)))
        pos, rot = frame.pose(s)
        worst_p = max(worst_p, float(np.abs(m[3, :3] - pos).max()))
        worst_r = max(worst_r, float(np.abs(m[:3, :3].T - rot).max()))
    assert worst_p < 1e-3, worst_p
    assert worst_r < 1e-6, worst_r


def test_rotations_and_transforms() -> None:
    """The matrices the stage holds, against this file's own Rz(psi) Ry(theta) Rx(phi):
    over the whole circle and at the poles of the pitch (theta = +-pi/2)."""
    from imcgen.tools.log import usd as logusd

    rnd = np.random.default_rng(7)
    n = 500
    phi = rnd.uniform(-math.pi, math.pi, n)
    theta = np.concatenate(
        [rnd.uniform(-math.pi / 2, math.pi / 2, n - 2), [math.pi / 2, -math.pi / 2]]
    )
    psi = rnd.uniform(-math.pi, math.pi, n)
    pos = rnd.normal(0, 1000, (n, 3))
    rot = logusd.rotations(phi, theta, psi)
    m = logusd.transforms(pos, rot)
    for i in range(n):
        want = rot_zyx(phi[i], theta[i], psi[i])
        assert np.abs(rot[i] - want).max() < 1e-15
        # USD's row vectors: p' = p M, the rotation transposed, the translation last
        p = np.array([1.0, -2.0, 3.0])
        got = np.append(p, 1.0) @ m[i]
        assert np.abs(got[:3] - (want @ p + pos[i])).max() < 1e-9 and got[3] == 1.0


def test_write_stage_from_arrays(tmp_path: Path) -> None:
    """``write_stage`` on columns made as arrays (what the bench gives it): one
    time-sampled pose and three time-sampled values a sample, the raw fields as arrays
    in time-sample order, and the timings of each phase."""
    from imcgen.tools.log import usd as logusd

    rnd = np.random.default_rng(3)
    vehicles = []
    for i, k in enumerate((301, 157)):
        cols = {f: rnd.normal(0, 0.5, k) for f in logusd.FIELDS}
        cols["timestamp"] = 1.8e9 + i * 0.01 + np.arange(k) * 0.05
        cols["lat"] = np.full(k, math.radians(41.18 + 0.001 * i))
        cols["lon"] = np.full(k, math.radians(-8.7))
        cols["depth"] = np.abs(cols["z"]).astype(np.float32).astype(np.float64)
        vehicles.append(logusd.Vehicle(0x20 + i, f"v{i}", cols))
    timings: dict[str, float] = {}
    out = tmp_path / "arrays.usdc"
    logusd.write_stage(logusd.Mission(vehicles, logs=["arrays"]), out, rate=20.0, timings=timings)
    assert set(timings) == {
        f"{p}{c}" for p in ("compute", "samples", "author", "save") for c in ("", " cpu")
    }
    assert all(v >= 0 for v in timings.values()) and timings["samples"] > 0
    stage = Usd.Stage.Open(str(out))
    for v in vehicles:
        prim = stage.GetPrimAtPath(f"/World/NED/Vehicles/{v.name}")
        sampled = sorted(a.GetName() for a in prim.GetAttributes() if a.GetNumTimeSamples())
        assert sampled == [
            "imc:altitude",
            "imc:depth",
            "imc:speedOverGround",
            "xformOp:transform",
        ]
        assert all(prim.GetAttribute(a).GetNumTimeSamples() == len(v) for a in sampled)
        tcs = list(prim.GetAttribute("imc:timeCode").Get())
        assert tcs == prim.GetAttribute("imc:depth").GetTimeSamples()
        depth = prim.GetAttribute("imc:depth")
        raw = list(prim.GetAttribute("imc:EstimatedState:depth").Get())
        assert [depth.Get(t) for t in tcs[::37]] == raw[::37]
        assert list(prim.GetAttribute("imc:EstimatedState:timestamp").Get()) == list(
            v.columns["timestamp"]
        )


# -- running the command ---------------------------------------------------------------------------


@pytest.fixture(scope="module")
def env(tmp_path_factory: pytest.TempPathFactory) -> dict[str, str]:
    e = dict(os.environ)
    e["PYTHONPATH"] = str(ROOT / "generator")
    e["XDG_CACHE_HOME"] = str(tmp_path_factory.mktemp("cache"))
    return e


def run(env: dict[str, str], *args: str) -> subprocess.CompletedProcess[str]:
    return subprocess.run(
        [sys.executable, "-m", "imcgen", "log", *args],
        capture_output=True,
        env=env,
        text=True,
        timeout=600,
        check=False,
    )


@pytest.fixture(scope="module")
def pkg(env: dict[str, str]) -> Any:
    """The package of the genuine logs' spec, generated into the test's cache."""
    old = os.environ.get("XDG_CACHE_HOME")
    os.environ["XDG_CACHE_HOME"] = env["XDG_CACHE_HOME"]
    try:
        from imcgen.tools.log import reader as lib

        return lib.package_for(gzip.decompress((ROWS / "IMC.xml.gz").read_bytes()), "test")
    finally:
        if old is None:
            del os.environ["XDG_CACHE_HOME"]
        else:
            os.environ["XDG_CACHE_HOME"] = old


def samples_of(pkg: Any, *logs: Path) -> dict[int, list[dict[str, float]]]:
    """Every EstimatedState per source, decoded one by one, in time order."""
    out: dict[int, list[dict[str, float]]] = {}
    for log in logs:
        for m in pkg.lsf.open(log).messages("EstimatedState"):
            f = m.to_dict()["fields"]
            out.setdefault(m.src, []).append({**f, "timestamp": m.timestamp})
    for v in out.values():
        v.sort(key=lambda s: s["timestamp"])
    return out


def gaps(samples: list[dict[str, float]], gap: float) -> list[int]:
    counts, n = [], 1
    for a, b in itertools.pairwise(samples):
        if b["timestamp"] - a["timestamp"] > gap:
            counts.append(n)
            n = 0
        n += 1
    return counts + [n]


# -- the genuine logs ------------------------------------------------------------------------------


def no_temp_files(folder: Path) -> None:
    """Nothing left of a writer's temporary layers, folders or packages."""
    left = [p.name for p in folder.iterdir() if p.name.startswith(".") or ".tmp" in p.name]
    assert left == []


#: the serial writer (one layer) and the parallel one (.usdz: -j 1 writes the vehicles'
#: layers in the command's own process, -j 2 in two forked workers)
WRITERS = [
    pytest.param(".usdc", [], id="usdc"),
    pytest.param(".usdz", ["-j", "1"], id="usdz-j1"),
    pytest.param(".usdz", ["-j", "2"], id="usdz-j2"),
]


@pytest.mark.parametrize(("suffix", "jobs"), WRITERS)
def test_genuine_logs(
    env: dict[str, str], pkg: Any, tmp_path: Path, suffix: str, jobs: list[str]
) -> None:
    out = tmp_path / f"mission{suffix}"
    r = run(env, "usd", str(ROWS), str(IDLE), "-o", str(out), "--gap", "0.052", *jobs)
    assert r.returncode == 0, r.stderr
    no_temp_files(tmp_path)
    stage = Usd.Stage.Open(str(out))
    assert UsdGeom.GetStageUpAxis(stage) == UsdGeom.Tokens.z
    assert UsdGeom.GetStageMetersPerUnit(stage) == 1.0
    assert stage.GetTimeCodesPerSecond() == 20.0  # DUNE's EstimatedState here: 20 Hz
    assert stage.GetDefaultPrim().GetPath() == "/World"
    samples = samples_of(pkg, IDLE, ROWS)
    counts = [
        json.loads((d / "counts.json").read_text())["counts"]["EstimatedState"]
        for d in (IDLE, ROWS)
    ]
    assert list(samples) == [0x1E] and len(samples[0x1E]) == sum(counts) == 2289
    s = samples[0x1E]
    t0 = s[0]["timestamp"]
    assert stage.GetStartTimeCode() == 0
    assert stage.GetEndTimeCode() == pytest.approx((s[-1]["timestamp"] - t0) * 20)
    prim = stage.GetPrimAtPath("/World/NED/Vehicles/lauv_xplore_1")
    assert prim.IsValid()
    check_poses(prim, s, Frame.first(s[0]), t0, 20.0)
    # depth, altitude and speed at a sampled time; the raw values as arrays
    k = 1500
    tc = (s[k]["timestamp"] - t0) * 20
    assert prim.GetAttribute("imc:depth").Get(tc) == pytest.approx(s[k]["depth"], abs=1e-6)
    assert prim.GetAttribute("imc:altitude").Get(tc) == pytest.approx(s[k]["alt"], abs=1e-6)
    speed = math.sqrt(s[k]["u"] ** 2 + s[k]["v"] ** 2 + s[k]["w"] ** 2)
    assert prim.GetAttribute("imc:speedOverGround").Get(tc) == pytest.approx(speed, rel=1e-6)
    assert prim.GetAttribute("imc:depth").GetNumTimeSamples() == 2289
    assert list(prim.GetAttribute("imc:EstimatedState:psi").Get())[k] == pytest.approx(s[k]["psi"])
    assert max(prim.GetAttribute("imc:EstimatedState:depth").Get()) > 2.5  # the YoYo to 3 m
    # the track split where EstimatedState stops longer than 0.052 s (DUNE: 20 Hz)
    curve = UsdGeom.BasisCurves(stage.GetPrimAtPath("/World/NED/Tracks/lauv_xplore_1"))
    got = list(curve.GetCurveVertexCountsAttr().Get())
    assert got == gaps(s, 0.052) and len(got) >= 2 and sum(got) == 2289
    assert curve.GetTypeAttr().Get() == "linear"
    # the executed plan's waypoints: a Goto, ten YoYos and a PopUp
    pts = UsdGeom.Points(stage.GetPrimAtPath("/World/NED/Plans/lauv_xplore_1_rows/Waypoints"))
    assert len(pts.GetPointsAttr().Get()) == 12
    assert list(pts.GetPrim().GetAttribute("imc:maneuver").Get())[:2] == ["Goto", "YoYo"]
    # the default gap (30 s) keeps one curve; a .usda stage too
    out2 = tmp_path / ("mission.usda" if suffix == ".usdc" else "mission2.usdz")
    r = run(env, "usd", str(LOGS), "-o", str(out2), *jobs)
    assert r.returncode == 0, r.stderr
    st2 = Usd.Stage.Open(str(out2))
    c2 = UsdGeom.BasisCurves(st2.GetPrimAtPath("/World/NED/Tracks/lauv_xplore_1"))
    assert list(c2.GetCurveVertexCountsAttr().Get()) == [2289]


# -- a log of several vehicles made with the encoders ----------------------------------------------


def make_fleet(pkg: Any, folder: Path, far: bool = True) -> None:
    """Three vehicles; with ``far`` the third off Sydney, else beside the others."""
    imc = pkg.module
    xml = gzip.decompress((ROWS / "IMC.xml.gz").read_bytes())
    rnd = np.random.default_rng(19)
    msgs = []
    names = {0x10: "auv-1", 0x11: "2nd boat", 0x12: "auv-1"}  # invalid names, one twice
    t_start = 1.8e9
    for src, name in names.items():
        msgs.append(imc.Announce(sys_name=name, timestamp=t_start - 1, src=src))
    base = {0x10: (41.18, -8.70, 0.0), 0x11: (41.19, -8.69, 2.0), 0x12: (-33.9, 151.2, -1.0)}
    if not far:
        base[0x12] = (41.185, -8.705, 0.0)
    rate = {0x10: 5.0, 0x11: 2.0, 0x12: 10.0}
    for src in names:
        lat, lon, h = (math.radians(base[src][0]), math.radians(base[src][1]), base[src][2])
        n = 400
        ts = t_start + np.arange(n) / rate[src]
        if src == 0x11:
            ts[200:] += 60.0  # a gap of a minute
        x = np.cumsum(rnd.normal(1.0, 0.3, n))
        y = np.cumsum(rnd.normal(0.5, 0.3, n))
        z = np.abs(np.cumsum(rnd.normal(0, 0.1, n)))
        ref = [lat, lon, h]
        for i in range(n):
            xi, yi, zi = float(x[i]), float(y[i]), float(z[i])
            if src == 0x10 and i >= 250:
                # DUNE moved the reference point to where the vehicle was at sample 250
                if i == 250:
                    p = to_ecef(lat, lon, h) + ned_to_ecef(lat, lon) @ [x[250], y[250], z[250]]
                    ref = list(to_geodetic(p))
                xi, yi, zi = xi - float(x[250]), yi - float(y[250]), zi - float(z[250])
            msgs.append(
                imc.EstimatedState(
                    lat=ref[0],
                    lon=ref[1],
                    height=ref[2],
                    x=xi,
                    y=yi,
                    z=zi,
                    phi=float(rnd.uniform(-math.pi, math.pi)),
                    theta=float(rnd.uniform(-1.5, 1.5)),
                    psi=float(rnd.uniform(-math.pi, math.pi)),
                    u=1.0,
                    v=0.1,
                    w=-0.2,
                    depth=float(z[i]),
                    alt=5.0,
                    timestamp=float(ts[i]),
                    src=src,
                )
            )
    msgs.sort(key=lambda m: m.timestamp)
    with pkg.lsf.LogWriter(folder, folder=True, spec=xml) as w:
        w.write_all(msgs)


@pytest.mark.parametrize(("suffix", "jobs"), WRITERS)
def test_fleet(env: dict[str, str], pkg: Any, tmp_path: Path, suffix: str, jobs: list[str]) -> None:
    log = tmp_path / "fleet"
    make_fleet(pkg, log)
    out = tmp_path / ("fleet.usd" if suffix == ".usdc" else "fleet.usdz")
    r = run(env, "usd", str(log), "-o", str(out), "--rate", "10", *jobs)
    assert r.returncode == 0, r.stderr
    no_temp_files(tmp_path)
    stage = Usd.Stage.Open(str(out))
    assert UsdGeom.GetStageUpAxis(stage) == "Z" and stage.GetTimeCodesPerSecond() == 10
    samples = samples_of(pkg, log)
    t0 = min(v[0]["timestamp"] for v in samples.values())
    first = min(samples.values(), key=lambda v: v[0]["timestamp"])[0]
    frame = Frame.first(first)
    paths = {0x10: "auv_1", 0x11: "_2nd_boat", 0x12: "auv_1_2"}
    for src, name in paths.items():
        prim = stage.GetPrimAtPath(f"/World/NED/Vehicles/{name}")
        assert prim.IsValid(), name
        assert prim.GetCustomDataByKey("imc")["src"] == src
        check_poses(prim, samples[src], frame, t0, 10.0)
        curve = UsdGeom.BasisCurves(stage.GetPrimAtPath(f"/World/NED/Tracks/{name}"))
        assert list(curve.GetCurveVertexCountsAttr().Get()) == gaps(samples[src], 30.0)
    c = UsdGeom.BasisCurves(stage.GetPrimAtPath("/World/NED/Tracks/_2nd_boat"))
    assert list(c.GetCurveVertexCountsAttr().Get()) == [200, 200]
    # the reference point moved, the track did not jump
    pts = np.array(
        UsdGeom.BasisCurves(stage.GetPrimAtPath("/World/NED/Tracks/auv_1")).GetPointsAttr().Get()
    )
    steps = np.linalg.norm(np.diff(pts, axis=0), axis=1)
    assert steps[249] < 3.0 and steps.max() < 5.0, steps[245:255]
    # an origin given: the first sample of vehicle 0x12 (Sydney) at the origin
    s = samples[0x12][0]
    out2 = tmp_path / ("sydney.usda" if suffix == ".usdc" else "sydney.usdz")
    origin = f"{math.degrees(s['lat'])!r},{math.degrees(s['lon'])!r},{s['height']!r}"
    r = run(env, "usd", str(log), "-o", str(out2), f"--origin={origin}", "--rate", "10", *jobs)
    assert r.returncode == 0, r.stderr
    st2 = Usd.Stage.Open(str(out2))
    prim = st2.GetPrimAtPath("/World/NED/Vehicles/auv_1_2")
    check_poses(prim, samples[0x12], Frame(s["lat"], s["lon"], s["height"]), t0, 10.0)


def test_plot(env: dict[str, str], pkg: Any, tmp_path: Path) -> None:
    image = pytest.importorskip("matplotlib.image")

    log = tmp_path / "fleet"
    make_fleet(pkg, log, far=False)
    out = tmp_path / "tracks.png"
    r = run(env, "plot", str(log), "-o", str(out))
    assert r.returncode == 0, r.stderr
    img = image.imread(str(out))[:, :, :3]
    from imcgen.tools.log.usd import colour

    for i in range(3):  # each vehicle's colour is drawn
        hit = np.all(np.abs(img - np.array(colour(i))) < 0.02, axis=-1)
        assert hit.sum() > 200, (i, hit.sum())
    svg = tmp_path / "rows.svg"
    r = run(env, "plot", str(ROWS), "-o", str(svg))
    assert r.returncode == 0, r.stderr
    assert svg.read_text().count("<path") > 10


def test_no_estimated_state_and_bad_input(env: dict[str, str], pkg: Any, tmp_path: Path) -> None:
    imc = pkg.module
    xml = gzip.decompress((ROWS / "IMC.xml.gz").read_bytes())
    log = tmp_path / "quiet"
    with pkg.lsf.LogWriter(log, folder=True, spec=xml) as w:
        w.write(imc.Announce(sys_name="idle", timestamp=1.0, src=5))
    for cmd, name in (("usd", "m.usdc"), ("plot", "t.png")):
        r = run(env, cmd, str(log), "-o", str(tmp_path / name))
        assert r.returncode == 1
        assert "no EstimatedState" in r.stderr and "Traceback" not in r.stderr
        assert not (tmp_path / name).exists()
    r = run(env, "usd", str(ROWS), "-o", str(tmp_path / "m.txt"))
    assert r.returncode == 1 and ".usda, .usdc, .usd or .usdz" in r.stderr
    r = run(env, "usd", str(ROWS), "-o", str(tmp_path / "m.usda"), "--origin", "1,2")
    assert r.returncode == 1 and "LAT,LON,HEIGHT" in r.stderr
    # without usd-core (or matplotlib): how to get it
    for cmd, name, hint in (
        ("usd", "m.usda", "imcgen[usd]"),
        ("usd", "m.usdz", "imcgen[usd]"),
        ("plot", "t.png", "imcgen[plot]"),
    ):
        code = (
            "import sys; sys.modules['pxr'] = None; sys.modules['matplotlib'] = None; "
            "from imcgen.cli import main; sys.exit(main())"
        )
        r = subprocess.run(
            [sys.executable, "-c", code, "log", cmd, str(ROWS), "-o", str(tmp_path / name)],
            capture_output=True,
            env=env,
            text=True,
            timeout=600,
            check=False,
        )
        assert r.returncode == 1, r.stderr
        assert hint in r.stderr and "Traceback" not in r.stderr
        assert not (tmp_path / name).exists() and not list(tmp_path.glob(f".{name}*"))


# -- the .usdz package: the vehicles' layers written in parallel -----------------------------------


def flat(path: Path) -> str:
    """The composed stage as one layer's text, without what composing adds: Flatten's
    ``doc`` and the root layer's order of the vehicles (``primOrder``, which the single
    layer has by writing them in that order)."""
    layer = Usd.Stage.Open(str(path)).Flatten()
    layer.documentation = ""
    for group in ("Vehicles", "Tracks"):
        spec = layer.GetPrimAtPath(f"/World/NED/{group}")
        if spec:
            spec.ClearInfo("primOrder")
    return str(layer.ExportToString())


def test_usdz_equals_usdc(env: dict[str, str], pkg: Any, tmp_path: Path) -> None:
    """The package's composed stage is the single layer's, spec for spec and sample for
    sample, with one job and two; the package is a usdz: stored (no compression), the
    root layer first, every file's data on a 64-byte boundary."""
    import zipfile

    log = tmp_path / "fleet"
    make_fleet(pkg, log)
    for name, logs, more in (
        ("fleet", [str(log)], ["--rate", "10"]),
        ("genuine", [str(ROWS), str(IDLE)], ["--gap", "0.052"]),
    ):
        one = tmp_path / f"{name}.usdc"
        r = run(env, "usd", *logs, "-o", str(one), *more)
        assert r.returncode == 0, r.stderr
        want = flat(one)
        single = Usd.Stage.Open(str(one))
        vehicles = [p.GetName() for p in single.GetPrimAtPath("/World/NED/Vehicles").GetChildren()]
        assert len(vehicles) == (3 if name == "fleet" else 1)
        for jobs in ("1", "2"):
            out = tmp_path / f"{name}-{jobs}.usdz"
            r = run(env, "usd", *logs, "-o", str(out), "-j", jobs, *more)
            assert r.returncode == 0, r.stderr
            got = flat(out)
            assert got == want, (name, jobs)
            with zipfile.ZipFile(out) as z:
                infos = z.infolist()
                assert z.testzip() is None  # every CRC-32 right
                data = out.read_bytes()
            # usd-core's own reader of packages finds the same files, aligned, stored
            pkg_zip = Sdf.ZipFile.Open(str(out))
            assert list(pkg_zip.GetFileNames()) == [i.filename for i in infos]
            for i in infos:
                fi = pkg_zip.GetFileInfo(i.filename)
                assert fi.dataOffset % 64 == 0 and fi.compressionMethod == 0
                assert fi.size == fi.uncompressedSize == i.file_size and fi.crc == i.CRC
            assert [i.filename for i in infos] == ["root.usda"] + [
                f"vehicles/{v}.usdc" for v in vehicles
            ]
            for i in infos:
                assert i.compress_type == zipfile.ZIP_STORED
                # the local header: 30 bytes, the name, the extra field, then the data
                h = i.header_offset
                n, m = (int.from_bytes(data[h + k : h + k + 2], "little") for k in (26, 28))
                assert (h + 30 + n + m) % 64 == 0, i.filename
            # the root layer holds the stage; the vehicles' layers only their prims
            stage = Usd.Stage.Open(str(out))
            root = stage.GetRootLayer()
            assert [str(p) for p in root.subLayerPaths] == [f"vehicles/{v}.usdc" for v in vehicles]
            assert not root.GetPrimAtPath(f"/World/NED/Vehicles/{vehicles[0]}")
        no_temp_files(tmp_path)


def arrays_mission(vehicles: int = 3, k: int = 200) -> Any:
    from imcgen.tools.log import usd as logusd

    rnd = np.random.default_rng(5)
    out = []
    for i in range(vehicles):
        cols = {f: rnd.normal(0, 0.5, k) for f in logusd.FIELDS}
        cols["timestamp"] = 1.8e9 + i * 0.01 + np.arange(k) * 0.05
        cols["lat"] = np.full(k, math.radians(41.18 + 0.001 * i))
        cols["lon"] = np.full(k, math.radians(-8.7))
        out.append(logusd.Vehicle(0x20 + i, f"v{i}", cols))
    return logusd.Mission(out, logs=["arrays"])


def test_usdz_timings_and_deal(tmp_path: Path) -> None:
    """The package's timings (the workers' phases summed, the workers' wall clock and
    CPU, the packaging), and the vehicles dealt longest first to the emptiest job."""
    from imcgen.tools.log import usd as logusd

    assert logusd.deal([5, 50, 20, 30, 10], 2) == [[1, 4], [3, 2, 0]]
    assert logusd.deal([5, 50], 4) == [[1], [0]]
    assert logusd.deal([7], 1) == [[0]]
    timings: dict[str, float] = {}
    out = tmp_path / "arrays.usdz"
    info = logusd.write_stage(arrays_mission(), out, rate=20.0, timings=timings, jobs=2)
    assert info.vehicles == {"v0": 200, "v1": 200, "v2": 200}
    phases = ("compute", "samples", "author", "save", "workers", "package")
    assert set(timings) == {f"{p}{c}" for p in phases for c in ("", " cpu")}
    assert timings["samples"] > 0 and timings["workers cpu"] > timings["samples cpu"] / 2
    stage = Usd.Stage.Open(str(out))
    assert [p.GetName() for p in stage.GetPrimAtPath("/World/NED/Vehicles").GetChildren()] == [
        "v0",
        "v1",
        "v2",
    ]
    assert (
        stage.GetPrimAtPath("/World/NED/Vehicles/v2").GetAttribute("imc:depth").GetNumTimeSamples()
        == 200
    )
    assert sorted(p.name for p in tmp_path.iterdir()) == ["arrays.usdz"]
    with pytest.raises(logusd.lib.LogCommandError, match="--jobs 0"):
        logusd.write_stage(arrays_mission(), tmp_path / "x.usdz", jobs=0)


@pytest.mark.parametrize(("name", "jobs"), [("a.usdc", None), ("a.usdz", 1), ("a.usdz", 2)])
def test_progress(tmp_path: Path, name: str, jobs: int | None) -> None:
    """The writers report the samples written as each vehicle is done (from forked
    workers too): growing, once a vehicle, up to every sample; and the command's
    progress line is drawn on a terminal."""
    from imcgen.tools.log import usd as logusd

    mission = arrays_mission(vehicles=3, k=200)
    mission.vehicles[1].columns = {k: v[:150] for k, v in mission.vehicles[1].columns.items()}
    seen: list[int] = []
    logusd.write_stage(mission, tmp_path / name, rate=20.0, jobs=jobs, progress=seen.append)
    steps = [b - a for a, b in zip([0, *seen], seen, strict=False)]
    assert sorted(steps) == [150, 200, 200]  # a vehicle at a time, each once
    if jobs is None:  # one layer: in the vehicles' order
        assert seen == [200, 350, 550]


def test_progress_line(tmp_path: Path) -> None:
    """What the command draws with those reports on a terminal after a second."""
    import io

    from imcgen.tools.log import reader as lib

    class Tty(io.StringIO):
        def isatty(self) -> bool:
            return True

    out = Tty()
    bar = lib.Progress("usd", total=550, stream=out)
    bar.start -= 2  # as if two seconds had gone by
    for n in (200, 350, 550):
        bar.last = 0.0
        bar.update(n)
    bar.done()
    text = out.getvalue()
    assert "usd [" in text and "550/550" in text and text.endswith("\n")


@pytest.mark.parametrize("how", ["error", "killed", "interrupted", "in-process"])
def test_usdz_worker_fails(tmp_path: Path, monkeypatch: pytest.MonkeyPatch, how: str) -> None:
    """A worker that fails (an error, a signal, a Ctrl-C of its own) or, with one job,
    the vehicles' writer in this process: one clear LogCommandError naming the
    vehicles, no stage and nothing of the temporary layers left."""
    import signal

    from imcgen.tools.log import stage
    from imcgen.tools.log import usd as logusd

    real = stage._vehicle

    def failing(s: Any, vehicles: Any, tracks: Any, v: Any, *rest: Any) -> None:
        if v.name == "v1":
            if how == "killed":
                os.kill(os.getpid(), signal.SIGKILL)
            if how == "interrupted":
                raise KeyboardInterrupt
            raise ValueError("an injected fault")
        real(s, vehicles, tracks, v, *rest)

    monkeypatch.setattr(stage, "_vehicle", failing)
    out = tmp_path / "out" / "broken.usdz"
    jobs = 1 if how == "in-process" else 2
    with pytest.raises(logusd.lib.LogCommandError) as e:
        logusd.write_stage(arrays_mission(), out, rate=20.0, jobs=jobs)
    text = str(e.value)
    assert "the worker writing the layer(s) of " in text and "v1" in text, text
    want = {
        "error": "ValueError: an injected fault",
        "killed": "ended by signal 9",
        "interrupted": "KeyboardInterrupt",
        "in-process": "ValueError: an injected fault",
    }[how]
    assert text.endswith(want), text
    assert list(out.parent.iterdir()) == []


@pytest.mark.parametrize("how", ["ctrl-c", "sigterm"])
def test_usdz_ctrl_c(tmp_path: Path, how: str) -> None:
    """Ctrl-C (SIGINT to the process group) or SIGTERM to the command alone (``kill``)
    while the workers write: the command stops, its workers with it, and leaves no stage
    and no temporary layers."""
    import signal
    import time

    folder = tmp_path / "out"
    folder.mkdir()
    marks = tmp_path / "marks"
    marks.mkdir()
    code = f"""
import signal, sys, time
from pathlib import Path
# Ctrl-C as at a terminal, even when this test runs where SIGINT is ignored (a background job)
signal.signal(signal.SIGINT, signal.default_int_handler)
sys.path.insert(0, {str(ROOT / "generator")!r})
sys.path.insert(0, {str(ROOT / "tests")!r})
from imcgen.tools.log import stage, usd as logusd
from test_log_usd import arrays_mission
real = stage._vehicle
def slow(s, vehicles, tracks, v, *rest):
    real(s, vehicles, tracks, v, *rest)
    (Path({str(marks)!r}) / v.name).touch()
    time.sleep(120)
stage._vehicle = slow
logusd.write_stage(arrays_mission(2), Path({str(folder / "m.usdz")!r}), rate=20.0, jobs=2)
"""
    p = subprocess.Popen(
        [sys.executable, "-c", code], start_new_session=True, stderr=subprocess.PIPE
    )
    try:
        deadline = time.monotonic() + 120
        while len(list(marks.iterdir())) < 2:
            assert p.poll() is None, p.stderr.read() if p.stderr else ""
            assert time.monotonic() < deadline
            time.sleep(0.05)
        assert [q.name for q in folder.iterdir()] != []  # the workers' temporary folder
        if how == "ctrl-c":
            os.killpg(p.pid, signal.SIGINT)
        else:
            os.kill(p.pid, signal.SIGTERM)
        _, err = p.communicate(timeout=60)
        workers = subprocess.run(
            ["pgrep", "-s", str(p.pid)], capture_output=True, text=True, check=False
        ).stdout.split()
        assert workers == []  # none of its session left
    finally:
        if p.poll() is None:
            os.killpg(p.pid, signal.SIGKILL)
            p.wait()
    if how == "ctrl-c":
        assert p.returncode != 0 and b"KeyboardInterrupt" in err
    else:
        assert p.returncode == 143, err
    assert list(folder.iterdir()) == []
