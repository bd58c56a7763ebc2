"""`imcgen log export --format netcdf|mat|kml|gpx|geojson`: files for scientists and maps.

Every file is read back with a library of its format that is not imcgen (netCDF4 and
xarray, scipy.io.loadmat, fastkml (which validates against the KML schema), gpxpy,
shapely) and compared with what ``read_table`` gives, positions with this file's own
WGS-84 (Newton's method, not the code's iteration). The NetCDF files are checked by the
IOOS compliance-checker against CF 1.8. Logs: the genuine DUNE logs of ../shared/logs and
a log of three vehicles made with the encoders (a reference point moved mid-log, a gap,
a CTD on its own times on two vehicles, a pressure sensor sampled with the navigation,
an executed plan)."""

from __future__ import annotations

import gzip
import json
import math
import os
import shutil
import subprocess
import sys
from pathlib import Path
from typing import Any

import pytest
from conftest import ROOT, SHARED

np = pytest.importorskip("numpy")
netCDF4 = pytest.importorskip("netCDF4")
xr = pytest.importorskip("xarray")
sio = pytest.importorskip("scipy.io")

LOGS = SHARED / "logs" / "lauv-xplore-1" / "20261217"
IDLE = LOGS / "082353"
ROWS = LOGS / "082435_rows"

# -- this test's own geodesy -----------------------------------------------------------------------

A = 6378137.0
F = 1 / 298.257223563
E2 = F * (2 - F)


def to_ecef(lat: float, lon: float, h: float) -> Any:
    n = A / math.sqrt(1 - E2 * math.sin(lat) ** 2)
    return np.array(
        [
            (n + h) * math.cos(lat) * math.cos(lon),
            (n + h) * math.cos(lat) * math.sin(lon),
            (n * (1 - E2) + h) * math.sin(lat),
        ]
    )


def ned_to_ecef(lat: float, lon: float) -> Any:
    sl, cl, so, co = math.sin(lat), math.cos(lat), math.sin(lon), math.cos(lon)
    return np.array([[-sl * co, -so, -cl * co], [-sl * so, co, -cl * so], [cl, 0.0, -sl]])


def to_geodetic(p: Any) -> tuple[float, float, float]:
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


def position(s: dict[str, float]) -> tuple[float, float]:
    """(lat, lon) in degrees of one EstimatedState."""
    p = to_ecef(s["lat"], s["lon"], s["height"]) + ned_to_ecef(s["lat"], s["lon"]) @ [
        s["x"],
        s["y"],
        s["z"],
    ]
    lat, lon, _ = to_geodetic(p)
    return math.degrees(lat), math.degrees(lon)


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


def nav(pkg: Any, log: Path) -> dict[int, dict[str, Any]]:
    """Per source: EstimatedState from read_table, in time order, one a time, with this
    file's own positions in degrees."""
    t = pkg.lsf.read_table(pkg.lsf.open(log), "EstimatedState")
    out: dict[int, dict[str, Any]] = {}
    for s in sorted(set(t["src"].tolist())):
        keep = t["src"] == s
        cols = {k: np.asarray(t[k][keep], dtype=np.float64) for k in t.names}
        order = np.argsort(cols["timestamp"], kind="stable")
        cols = {k: v[order] for k, v in cols.items()}
        ts = cols["timestamp"]
        first = np.ones(len(ts), dtype=bool)
        first[1:] = ts[1:] != ts[:-1]
        cols = {k: v[first] for k, v in cols.items()}
        pos = [
            position({k: float(cols[k][i]) for k in ("lat", "lon", "height", "x", "y", "z")})
            for i in range(len(cols["timestamp"]))
        ]
        cols["lat_deg"] = np.array([p[0] for p in pos])
        cols["lon_deg"] = np.array([p[1] for p in pos])
        out[s] = cols
    return out


def compliance(path: Path) -> dict[str, Any]:
    """The IOOS compliance-checker's CF 1.8 report of a file, as JSON."""
    exe = shutil.which("compliance-checker")
    if exe is None:
        pytest.skip("compliance-checker is not installed (pip install 'imcgen[test]')")
    report = path.with_suffix(".cc.json")
    r = subprocess.run(
        [exe, "--test=cf:1.8", "-f", "json", "-o", str(report), str(path)],
        capture_output=True,
        text=True,
        timeout=300,
        check=False,
    )
    got: dict[str, Any] = json.loads(report.read_text())["cf:1.8"]
    got["returncode"] = r.returncode
    return got


def assert_cf_clean(path: Path) -> None:
    c = compliance(path)
    assert c["high_count"] == 0, c["high_priorities"]
    assert c["medium_count"] == 0, c["medium_priorities"]
    assert c["returncode"] == 0
    assert c["scored_points"] == c["possible_points"] > 100


# -- a log of three vehicles made with the encoders ------------------------------------------------

T0 = 1.8e9
NAMES = {0x10: "auv-1", 0x11: "auv 2", 0x12: "boat"}
BASE = {0x10: (41.18, -8.70, 0.0), 0x11: (41.19, -8.69, 2.0), 0x12: (-33.9, 151.2, -1.0)}
RATE = {0x10: 5.0, 0x11: 2.0, 0x12: 1.0}
CTD_ENTITY = {0x10: 5, 0x11: 6}
PRESSURE_ENTITY = 7


def make_fleet(pkg: Any, folder: Path) -> None:
    imc = pkg.module
    xml = gzip.decompress((ROWS / "IMC.xml.gz").read_bytes())
    rnd = np.random.default_rng(23)
    msgs: list[Any] = []
    for src, name in NAMES.items():
        msgs.append(imc.Announce(sys_name=name, timestamp=T0 - 1, src=src))
    for src, ent in CTD_ENTITY.items():
        msgs.append(imc.EntityInfo(id=ent, label="CTD", timestamp=T0 - 1, src=src))
    msgs.append(
        imc.EntityInfo(id=PRESSURE_ENTITY, label="Depth Sensor", timestamp=T0 - 1, src=0x11)
    )
    for src in NAMES:
        lat, lon, h = (math.radians(BASE[src][0]), math.radians(BASE[src][1]), BASE[src][2])
        n = 300
        ts = T0 + np.arange(n) / RATE[src]
        if src == 0x11:
            ts[150:] += 60.0  # a gap of a minute
        x = np.cumsum(rnd.normal(1.0, 0.3, n))
        y = np.cumsum(rnd.normal(0.5, 0.3, n))
        z = np.abs(np.cumsum(rnd.normal(0, 0.1, n)))
        ref = [lat, lon, h]
        for i in range(n):
            xi, yi, zi = float(x[i]), float(y[i]), float(z[i])
            if src == 0x10 and i >= 200:
                if i == 200:  # DUNE moved the reference point to the vehicle
                    p = to_ecef(lat, lon, h) + ned_to_ecef(lat, lon) @ [x[200], y[200], z[200]]
                    ref = list(to_geodetic(p))
                xi, yi, zi = xi - float(x[200]), yi - float(y[200]), zi - float(z[200])
            msgs.append(
                imc.EstimatedState(
                    lat=ref[0],
                    lon=ref[1],
                    height=ref[2],
                    x=xi,
                    y=yi,
                    z=zi,
                    phi=float(rnd.uniform(-0.3, 0.3)),
                    theta=float(rnd.uniform(-0.3, 0.3)),
                    psi=float(rnd.uniform(-math.pi, math.pi)),
                    vx=float(rnd.normal(1, 0.1)),
                    vy=float(rnd.normal(0, 0.1)),
                    depth=float(z[i]),
                    alt=-1.0 if i % 10 == 0 else 5.0,
                    timestamp=float(ts[i]),
                    src=src,
                )
            )
            if src == 0x11:  # a pressure sensor sampled with the navigation
                msgs.append(
                    imc.Pressure(
                        value=1013.25 + 100 * float(z[i]),
                        timestamp=float(ts[i]),
                        src=src,
                        src_ent=PRESSURE_ENTITY,
                    )
                )
    # the CTDs on their own clock: 1 Hz, 0.013 s after the second
    for src, ent in CTD_ENTITY.items():
        for k in range(100):
            common = {"timestamp": T0 + 0.013 + k, "src": src, "src_ent": ent}
            msgs.append(imc.Temperature(value=15.0 + 0.01 * k, **common))
            if src == 0x10:
                msgs.append(imc.Salinity(value=35.0 - 0.001 * k, **common))
                msgs.append(imc.Conductivity(value=4.2 + 0.0001 * k, **common))
    # a plan of two Gotos executed by auv-1
    goto = [imc.Goto(lat=math.radians(41.181), lon=math.radians(-8.701), z=2.0, z_units=1)]
    goto.append(imc.Goto(lat=math.radians(41.182), lon=math.radians(-8.702), z=3.0, z_units=1))
    plan = imc.PlanSpecification(
        plan_id="survey",
        start_man_id="a",
        maneuvers=[
            imc.PlanManeuver(maneuver_id="a", data=goto[0]),
            imc.PlanManeuver(maneuver_id="b", data=goto[1]),
        ],
        transitions=[imc.PlanTransition(source_man="a", dest_man="b", conditions="done")],
        timestamp=T0 + 0.5,
        src=0x10,
    )
    msgs.append(plan)
    msgs.append(imc.PlanControlState(state=3, plan_id="survey", timestamp=T0 + 1, src=0x10))
    msgs.sort(key=lambda m: m.timestamp)
    with pkg.lsf.LogWriter(folder, folder=True, spec=xml) as w:
        w.write_all(msgs)


@pytest.fixture(scope="module")
def fleet(pkg: Any, tmp_path_factory: pytest.TempPathFactory) -> Path:
    folder = tmp_path_factory.mktemp("fleet") / "fleet" / "20270115" / "120000_survey"
    make_fleet(pkg, folder)
    return folder


@pytest.fixture(scope="module")
def fleet_nc(env: dict[str, str], fleet: Path, tmp_path_factory: pytest.TempPathFactory) -> Path:
    out = tmp_path_factory.mktemp("nc") / "fleet.nc"
    r = run(env, "export", str(fleet), "--format", "netcdf", "-o", str(out))
    assert r.returncode == 0, r.stderr
    return out


# -- geodesy ---------------------------------------------------------------------------------------


def test_geodetic_arrays_is_geodetic_vectorised() -> None:
    from imcgen.tools.log import geodesy

    rnd = np.random.default_rng(5)
    lat = np.concatenate([rnd.uniform(-1.57, 1.57, 300), [0.0, 1.5707, -1.5707, 0.7854]])
    lon = rnd.uniform(-math.pi, math.pi, len(lat))
    h = rnd.uniform(-6000, 9000, len(lat))
    p = geodesy.ecef(lat, lon, h)
    glat, glon, gh = geodesy.geodetic_arrays(p)
    for i in range(len(lat)):
        want = to_geodetic(p[i])
        assert abs(glat[i] - want[0]) < 1e-13 and abs(glon[i] - want[1]) < 1e-15
        assert abs(gh[i] - want[2]) < 1e-6
        assert geodesy.geodetic(p[i]) == pytest.approx((glat[i], glon[i], gh[i]), abs=1e-9)


# -- NetCDF ----------------------------------------------------------------------------------------


def check_nav(ds: Any, want: dict[int, dict[str, Any]], names: dict[int, str]) -> None:
    """The trajectories of a NetCDF file (opened with decode_times=False) against
    read_table and this file's own positions."""
    assert list(ds["trajectory"].values) == [names[s] for s in want]
    assert list(ds["system_id"].values) == list(want)
    for i, w in enumerate(want.values()):
        n = len(w["timestamp"])
        t = ds["time"].values[i]
        assert np.array_equal(t[:n], w["timestamp"])
        assert np.isnan(t[n:]).all()
        assert np.abs(ds["lat"].values[i, :n] - w["lat_deg"]).max() < 1e-9
        assert np.abs(ds["lon"].values[i, :n] - w["lon_deg"]).max() < 1e-9
        assert np.array_equal(ds["depth"].values[i, :n], w["depth"])
        assert np.allclose(ds["yaw"].values[i, :n], np.degrees(w["psi"]), atol=1e-12)
        alt = np.where(w["alt"] < 0, np.nan, w["alt"])
        assert np.array_equal(ds["altitude"].values[i, :n], alt, equal_nan=True)
        sog = np.hypot(w["vx"], w["vy"])
        assert np.allclose(ds["speed_over_ground"].values[i, :n], sog, rtol=1e-12)


@pytest.mark.slow
def test_netcdf_genuine_logs(env: dict[str, str], pkg: Any, tmp_path: Path) -> None:
    """Both genuine logs, as a tree: a file each, each CF 1.8 without a remark."""
    r = run(env, "export", str(LOGS), "--format", "netcdf", "-o", str(tmp_path))
    assert r.returncode == 0, r.stderr
    idle = tmp_path / "lauv-xplore-1_20261217_082353.nc"
    out = tmp_path / "lauv-xplore-1_20261217_082435_rows.nc"
    assert sorted(tmp_path.glob("*.nc")) == [idle, out]
    for f in (idle, out):
        assert_cf_clean(f)
    check_nav(xr.open_dataset(idle, decode_times=False), nav(pkg, IDLE), {0x1E: "lauv-xplore-1"})
    ds = xr.open_dataset(out, decode_times=False)
    assert ds.attrs["imc_spec_name"] == "IMC"
    assert ds.attrs["featureType"] == "trajectory" and ds.attrs["Conventions"] == "CF-1.8"
    assert ds.attrs["imc_spec_md5"] == "22407368013bd2a0edb929a3c736d20d"
    assert ds.attrs["imc_spec_version"] == "5.4.31"
    assert ds.attrs["vehicles"] == "lauv-xplore-1"
    assert "imcgen log export" in ds.attrs["history"] and str(LOGS) in ds.attrs["history"]
    assert ds.attrs["source"] == f"LSF log {ROWS}"
    want = nav(pkg, ROWS)
    counts = json.loads((ROWS / "counts.json").read_text())["counts"]
    assert len(want[0x1E]["timestamp"]) == counts["EstimatedState"] == 1451
    check_nav(ds, want, {0x1E: "lauv-xplore-1"})
    assert ds.attrs["geospatial_lat_min"] == pytest.approx(want[0x1E]["lat_deg"].min(), abs=1e-12)
    assert ds["time"].attrs["units"] == "seconds since 1970-01-01T00:00:00Z"
    # decoded, the times are the log's to the microsecond
    dec = xr.open_dataset(out)
    first = dec["time"].values[0, 0].astype("datetime64[us]").astype(np.int64) / 1e6
    assert first == pytest.approx(want[0x1E]["timestamp"][0], abs=1e-6)
    # the science: Temperature of the CTD and SoundSpeed, each on its own times
    table = pkg.lsf.read_table(pkg.lsf.open(ROWS), "Temperature")
    order = np.argsort(table["timestamp"], kind="stable")
    ctd = xr.open_dataset(out, group="sensors/CTD_Simulator", decode_times=False)
    assert ctd["Temperature"].attrs["standard_name"] == "sea_water_temperature"
    assert ctd["Temperature"].attrs["units"] == "degree_Celsius"
    assert np.array_equal(ctd["time"].values[0], table["timestamp"][order])
    assert np.array_equal(ctd["Temperature"].values[0], table["value"][order])
    assert len(ctd["time"].values[0]) == counts["Temperature"] == 73
    # the vehicle's position at a CTD sample lies between the two fixes around it
    t = ctd["time"].values[0][40]
    k = int(np.searchsorted(want[0x1E]["timestamp"], t))
    lo, hi = sorted(want[0x1E]["lat_deg"][k - 1 : k + 1])
    assert lo - 1e-12 <= ctd["lat"].values[0][40] <= hi + 1e-12
    ss = xr.open_dataset(out, group="sensors/Sound_Speed_Simulator", decode_times=False)
    assert ss["SoundSpeed"].attrs["standard_name"] == "speed_of_sound_in_sea_water"
    assert int(np.isfinite(ss["SoundSpeed"].values[0]).sum()) == counts["SoundSpeed"]


def group_alone(nc: Path, group: str, dest: Path) -> None:
    """A sensor group with the root's trajectory names, as a file of its own."""
    with netCDF4.Dataset(nc) as src, netCDF4.Dataset(dest, "w") as dst:
        dst.setncatts(
            {k: src.getncattr(k) for k in ("Conventions", "featureType", "title", "history")}
        )
        g = src[group]
        for d in ("trajectory", "name_strlen"):
            dst.createDimension(d, len(src.dimensions[d]))
        dst.createDimension("obs", len(g.dimensions["obs"]))
        for v in [src["trajectory"], *g.variables.values()]:
            v.set_auto_chartostring(False)
            fill = v.getncattr("_FillValue") if "_FillValue" in v.ncattrs() else None
            c = dst.createVariable(v.name, v.datatype, v.dimensions, fill_value=fill)
            c.setncatts({k: v.getncattr(k) for k in v.ncattrs() if k != "_FillValue"})
            c.set_auto_chartostring(False)
            c[:] = v[:]


@pytest.mark.slow
def test_netcdf_fleet_is_cf_and_holds_the_sensors(pkg: Any, fleet: Path, fleet_nc: Path) -> None:
    assert_cf_clean(fleet_nc)
    ds = xr.open_dataset(fleet_nc, decode_times=False)
    want = nav(pkg, fleet)
    check_nav(ds, want, NAMES)
    assert ds.attrs["vehicles"] == "auv-1, auv 2, boat"
    assert ds.attrs["geospatial_lat_min"] < -33 and ds.attrs["geospatial_lat_max"] > 41
    # the pressure sampled with auv 2's navigation is on the trajectory's axis
    p = ds["Pressure_Depth_Sensor"]
    assert p.dims == ("trajectory", "obs")
    assert p.attrs["standard_name"] == "sea_water_pressure" and p.attrs["units"] == "hPa"
    n = len(want[0x11]["timestamp"])
    pt = pkg.lsf.read_table(pkg.lsf.open(fleet), "Pressure")
    assert np.array_equal(pt["timestamp"], want[0x11]["timestamp"])
    assert np.array_equal(p.values[1, :n], pt["value"])
    assert np.allclose(p.values[1, :n], 1013.25 + 100 * want[0x11]["depth"], rtol=1e-6)
    assert np.isnan(p.values[0]).all() and np.isnan(p.values[2]).all()
    # the CTDs of two vehicles share their group, each on its own row
    ctd = xr.open_dataset(fleet_nc, group="sensors/CTD", decode_times=False)
    ts = T0 + 0.013 + np.arange(100)
    k = np.arange(100)
    for row in (0, 1):
        assert np.array_equal(ctd["time"].values[row, :100], ts)
        assert np.allclose(ctd["Temperature"].values[row, :100], 15.0 + 0.01 * k, rtol=1e-6)
    assert np.isnan(ctd["time"].values[2]).all()
    assert np.allclose(ctd["Salinity"].values[0, :100], 35.0 - 0.001 * k, rtol=1e-6)
    assert np.isnan(ctd["Salinity"].values[1]).all()  # auv 2's CTD has no salinity
    assert ctd["Salinity"].attrs["standard_name"] == "sea_water_practical_salinity"
    assert ctd["Conductivity"].attrs["units"] == "S m-1"
    # positions at the CTD samples: linear in time between the fixes, none in auv 2's gap
    w = want[0x10]
    inside = ts <= w["timestamp"][-1]
    lat = np.interp(ts[inside], w["timestamp"], w["lat_deg"])
    assert 50 < inside.sum() < 100
    assert np.abs(ctd["lat"].values[0, :100][inside] - lat).max() < 1e-9
    assert np.isnan(ctd["lat"].values[0, :100][~inside]).all()  # after the track
    t2 = want[0x11]["timestamp"]
    gap = (ts > t2[149]) & (ts < t2[150])
    assert gap.any() and np.isnan(ctd["lat"].values[1, :100][gap]).all()
    assert np.isfinite(ctd["lat"].values[1, :100][~gap & (ts < t2[-1])]).all()
    # the group alone, as a file of its own, is CF 1.8 too
    alone = fleet_nc.with_name("ctd.nc")
    group_alone(fleet_nc, "sensors/CTD", alone)
    assert_cf_clean(alone)


def test_maps_equal_the_netcdf(env: dict[str, str], fleet: Path, fleet_nc: Path) -> None:
    """KML, GPX and GeoJSON of the fleet read back with their own libraries: one track
    per vehicle, the NetCDF's times and positions (1e-9 degrees), the plan's waypoints."""
    fastkml = pytest.importorskip("fastkml")
    gpxpy = pytest.importorskip("gpxpy")
    shapely = pytest.importorskip("shapely.geometry")
    ds = xr.open_dataset(fleet_nc, decode_times=False)
    nc_t, nc_lat, nc_lon = ds["time"].values, ds["lat"].values, ds["lon"].values
    nc_depth = ds["depth"].values
    lengths = [int(np.isfinite(r).sum()) for r in nc_t]
    assert lengths == [300, 300, 300]
    out = fleet_nc.parent
    files = {}
    for fmt in ("kml", "gpx", "geojson"):
        files[fmt] = out / f"fleet.{fmt}"
        r = run(env, "export", str(fleet), "--format", fmt, "-o", str(files[fmt]))
        assert r.returncode == 0, r.stderr

    def same(i: int, t: Any, lat: Any, lon: Any, time_tol: float = 0.0) -> None:
        n = lengths[i]
        assert len(t) == len(lat) == len(lon) == n
        assert np.abs(np.asarray(lat) - nc_lat[i, :n]).max() < 1e-9
        assert np.abs(np.asarray(lon) - nc_lon[i, :n]).max() < 1e-9
        assert np.abs(np.asarray(t) - nc_t[i, :n]).max() <= time_tol

    # KML (fastkml validates the file against the KML 2.2 schema as it parses)
    k = fastkml.kml.KML.parse(str(files["kml"]))
    doc = k.features[0]
    vehicles, plans = doc.features
    assert [p.name for p in vehicles.features] == list(NAMES.values())
    for i, pm in enumerate(vehicles.features):
        items = pm.kml_geometry.track_items
        t = [it.when.dt.timestamp() for it in items]
        same(i, t, [it.coord.y for it in items], [it.coord.x for it in items], 1e-6)
        assert np.array_equal([-it.coord.z for it in items], nc_depth[i, : lengths[i]])
        yaw = np.mod(ds["yaw"].values[i, : lengths[i]], 360.0)
        assert np.array_equal([it.angle.heading for it in items], yaw)
        assert np.array_equal([it.angle.roll for it in items], ds["roll"].values[i, : lengths[i]])
    assert [f.name for f in plans.features] == ["survey (auv-1)"]
    pts = [p.geometry for p in plans.features[0].features]
    assert [(round(p.y, 9), round(p.x, 9)) for p in pts] == [(41.181, -8.701), (41.182, -8.702)]
    # GPX
    g = gpxpy.parse(files["gpx"].read_text())
    assert [t.name for t in g.tracks] == list(NAMES.values())
    for i, trk in enumerate(g.tracks):
        assert len(trk.segments) == 1
        p = trk.segments[0].points
        t = [q.time.timestamp() for q in p]
        same(i, t, [q.latitude for q in p], [q.longitude for q in p], 1e-6)
        depth = [float(q.extensions[0].find("{*}depth").text) for q in p]
        assert np.array_equal(depth, nc_depth[i, : lengths[i]])
    assert [w.name for w in g.waypoints] == ["survey 1 a", "survey 2 b"]
    # GeoJSON (RFC 7946): a LineString per vehicle, times as a property
    gj = json.loads(files["geojson"].read_text())
    assert gj["type"] == "FeatureCollection"
    tracks = [f for f in gj["features"] if f["properties"]["kind"] == "track"]
    assert [f["properties"]["name"] for f in tracks] == list(NAMES.values())
    for i, f in enumerate(tracks):
        line = shapely.shape(f["geometry"])
        assert line.geom_type == "LineString" and line.is_valid
        xy = np.asarray(line.coords)
        same(i, f["properties"]["timestamps"], xy[:, 1], xy[:, 0])
        assert f["properties"]["times"][0].endswith("Z")
    south, east = gj["bbox"][1], gj["bbox"][2]
    assert south == pytest.approx(np.nanmin(nc_lat), abs=1e-12)
    assert east == pytest.approx(np.nanmax(nc_lon), abs=1e-12)
    assert sum(f["properties"]["kind"] == "waypoint" for f in gj["features"]) == 2


# -- MATLAB ----------------------------------------------------------------------------------------


def check_mat(pkg: Any, log: Path, mat: Path) -> int:
    """Every message type's columns in the .mat against read_table; how many types."""
    m = sio.loadmat(mat, simplify_cells=False, squeeze_me=False)
    reader = pkg.lsf.open(log)
    reader.load()
    names = [reader.name_of(i) for i in sorted(reader.stats.counts) if i in reader.decodable]
    assert sorted(k for k in m if not k.startswith("__") and k != "imc_log") == sorted(names)
    enums = 0
    for name in names:
        t = pkg.lsf.read_table(reader, name)
        s = m[name][0, 0]
        for col in t.names:
            got = s[col]
            assert got.shape[0] == len(t), (name, col)
            want = t[col]
            values = t.enums.get(col)
            if values is not None and got.dtype.kind == "U":  # an enumeration: its names
                names_of = [values.get(int(v), str(int(v))) for v in want]
                assert [x.rstrip(" ") for x in got] == names_of, (name, col)
                enums += 1
            elif want.dtype.kind in "iuf":
                assert got.dtype == (
                    want.dtype
                    if want.dtype.itemsize == 8 and want.dtype.kind in "iu"
                    else np.float64
                )
                assert np.array_equal(got[:, 0].astype(want.dtype), want, equal_nan=True), (
                    name,
                    col,
                )
            else:
                for a, b in zip(got[:, 0], want, strict=True):
                    if isinstance(b, bytes):
                        assert bytes(a.astype(np.uint8).ravel()) == b, (name, col)
                    elif isinstance(b, str):
                        assert (str(a[0]) if a.size else "") == b, (name, col)
                    elif b is not None and not isinstance(b, list):  # an inline message
                        assert json.loads(str(a[0]))["abbrev"] == b.ABBREV, (name, col)
        assert s["src_name"].shape[0] == len(t)
    assert enums > 0
    return len(names)


def test_mat_fleet(env: dict[str, str], pkg: Any, fleet: Path, tmp_path: Path) -> None:
    out = tmp_path / "fleet.mat"
    r = run(env, "export", str(fleet), "--format", "mat", "-o", str(out))
    assert r.returncode == 0, r.stderr
    assert check_mat(pkg, fleet, out) == 9  # Announce, EntityInfo, 3 CTD, ES, Pressure, 2 plan
    m = sio.loadmat(out, simplify_cells=True)
    es = m["EstimatedState"]
    assert {v.rstrip(" ") for v in es["src_name"]} == set(NAMES.values())
    t = m["Temperature"]
    pairs = {
        (a.rstrip(" "), b.rstrip(" "))
        for a, b in zip(t["src_name"], t["src_ent_name"], strict=True)
    }
    assert pairs == {("auv-1", "CTD"), ("auv 2", "CTD")}
    assert m["PlanControlState"]["state"] == "EXECUTING"
    assert m["PlanSpecification"]["plan_id"] == "survey"
    assert m["imc_log"]["spec_md5"] == "22407368013bd2a0edb929a3c736d20d"


@pytest.mark.slow
def test_mat_genuine_log(env: dict[str, str], pkg: Any, tmp_path: Path) -> None:
    out = tmp_path / "rows.mat"
    r = run(env, "export", str(ROWS), "--format", "mat", "-o", str(out))
    assert r.returncode == 0, r.stderr
    counts = json.loads((ROWS / "counts.json").read_text())["counts"]
    assert check_mat(pkg, ROWS, out) == len(counts) == 50
    m = sio.loadmat(out, simplify_cells=True)
    gps = m["GpsFix"]
    assert {"VALID_POS", "VALID_TIME"} <= set(gps["bitfields"]["validity"]["name"])
    assert len(gps["timestamp"]) == counts["GpsFix"]
    kinds = {v.rstrip(" ") for v in gps["type"]}
    assert kinds <= {"STANDALONE", "DIFFERENTIAL", "MANUAL_INPUT", "SIMULATION"}


# -- a tree of logs, bad input ---------------------------------------------------------------------


def test_a_tree_of_logs_one_file_each(env: dict[str, str], tmp_path: Path) -> None:
    out = tmp_path / "maps"
    r = run(env, "export", str(LOGS), "--format", "geojson", "-o", str(out))
    assert r.returncode == 0, r.stderr
    files = sorted(out.iterdir())
    assert [p.name for p in files] == [
        "lauv-xplore-1_20261217_082353.geojson",
        "lauv-xplore-1_20261217_082435_rows.geojson",
    ]
    for p, log in zip(files, (IDLE, ROWS), strict=True):
        features = json.loads(p.read_text())["features"]
        (track,) = [f for f in features if f["properties"]["kind"] == "track"]
        n = json.loads((log / "counts.json").read_text())["counts"]["EstimatedState"]
        assert len(track["geometry"]["coordinates"]) == n


def test_bad_input(env: dict[str, str], pkg: Any, tmp_path: Path) -> None:
    def one_line(r: subprocess.CompletedProcess[str], *words: str) -> None:
        assert r.returncode == 1
        lines = r.stderr.strip().splitlines()
        assert "Traceback" not in r.stderr and len(lines) == 1, r.stderr
        assert all(w in r.stderr for w in words), r.stderr

    one_line(run(env, "export", str(ROWS), "--format", "netcdf"), "--out")
    nope = str(tmp_path / "nope")
    one_line(run(env, "export", nope, "--format", "kml", "-o", "x.kml"), "no such")
    a_file = tmp_path / "file.nc"
    a_file.write_text("")
    one_line(run(env, "export", str(LOGS), "--format", "netcdf", "-o", str(a_file)), "folder")
    # a log with no EstimatedState: nothing to draw, said so
    log = tmp_path / "quiet"
    xml = gzip.decompress((ROWS / "IMC.xml.gz").read_bytes())
    with pkg.lsf.LogWriter(log, folder=True, spec=xml) as w:
        w.write(pkg.module.Temperature(value=1.0, timestamp=T0, src=1))
    for fmt in ("netcdf", "gpx"):
        r = run(env, "export", str(log), "--format", fmt, "-o", str(tmp_path / "q"))
        one_line(r, "EstimatedState")
    # a window with nothing in it (2033, after the log): no file, no temporary file left
    dest = tmp_path / "w.nc"
    r = run(
        env,
        "export",
        str(ROWS),
        "--format",
        "netcdf",
        "--from",
        "2000000000",
        "--to",
        "2000000001",
        "-o",
        str(dest),
    )
    one_line(r, "EstimatedState")
    assert not dest.exists() and not list(tmp_path.glob(".*tmp"))


def test_filters_and_the_v5_limit(
    env: dict[str, str], pkg: Any, fleet: Path, tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    """--src keeps one vehicle (and its plans); a struct over what MATLAB's v5 holds is an
    error that says how to cut the log, and leaves no file."""
    out = tmp_path / "auv2.nc"
    r = run(env, "export", str(fleet), "--format", "netcdf", "--src", "0x11", "-o", str(out))
    assert r.returncode == 0, r.stderr
    ds = xr.open_dataset(out, decode_times=False)
    assert list(ds["trajectory"].values) == ["auv 2"]
    ctd = xr.open_dataset(out, group="sensors/CTD", decode_times=False)
    assert ctd["Temperature"].shape == (1, 100) and "Salinity" not in ctd
    gj = tmp_path / "auv1.geojson"
    r = run(env, "export", str(fleet), "--format", "geojson", "--src", "16", "-o", str(gj))
    assert r.returncode == 0, r.stderr
    kinds = [f["properties"]["kind"] for f in json.loads(gj.read_text())["features"]]
    assert kinds == ["track", "waypoint", "waypoint"]
    from imcgen.tools.log import matlab
    from imcgen.tools.log import reader as lib

    monkeypatch.setenv("XDG_CACHE_HOME", env["XDG_CACHE_HOME"])
    monkeypatch.setattr(matlab, "V5_LIMIT", 10_000)
    with pytest.raises(lib.LogCommandError, match="more than a MATLAB v5 variable holds"):
        matlab.export_mat(fleet, tmp_path / "big.mat")
    assert not list(tmp_path.glob("*.mat")) and not list(tmp_path.glob(".*"))
