"""A log as a CF-1.8 NetCDF file of trajectories: ``imcgen log export --format netcdf``.

The layout is CF's discrete sampling geometry, ``featureType = "trajectory"``, in the
incomplete multidimensional array representation (CF 1.8, H.4.2): dimensions
``trajectory`` (one per vehicle, the log's systems that sent EstimatedState) and
``obs`` (the longest track; shorter ones padded with fill values):

- ``trajectory(trajectory)``: the vehicle's name (``cf_role = "trajectory_id"``),
  ``system_id(trajectory)`` its IMC id;
- ``time``, ``lat``, ``lon``, ``depth`` (trajectory, obs): the coordinates. Time in
  ``seconds since 1970-01-01T00:00:00Z`` (IMC's timestamps, kept to the bit); latitude
  and longitude in degrees, each sample's own position (its lat/lon/height displaced by
  its x/y/z along the NED axes there, exact on WGS-84, ``geodesy``); depth from
  EstimatedState.depth;
- ``height``, ``altitude``, ``roll``, ``pitch``, ``yaw``, ``speed_over_ground``,
  ``course_over_ground`` (trajectory, obs): the vehicle's state.

Science messages (category Sensors with only numeric fields: Temperature, Salinity,
Conductivity, Pressure, SoundSpeed, Turbidity, Chlorophyll, DissolvedOxygen, ... and
the navigation sensors too) are grouped by sensor entity (its EntityInfo label). A
group whose samples all fall on its vehicle's EstimatedState times is written on the
``obs`` axis; any other has its own axis ``obs_<label>`` with its own ``time_<label>``
and the vehicle's position at those times (``lat_<label>``, ``lon_<label>``,
``depth_<label>``: linear between the two EstimatedState samples around it, missing
where those are more than ``MAX_GAP`` seconds apart or outside the track). A message's
variable is ``<Message>_<label>`` (one field) or ``<Message>_<field>_<label>``. CF
standard names and canonical units come from ``STANDARD_NAMES`` (facts from the CF
standard name table), other variables get a ``long_name`` from the spec's
description (or its names, where the spec has no description, as DUNE's logs ship
it) and their IMC unit in UDUNITS spelling; enumerations and bitfields are CF flags
(``flag_values`` / ``flag_masks`` with ``flag_meanings``).

Written with ``netCDF4`` (``pip install 'imcgen[netcdf]'``), NETCDF4 format, zlib level 4.
"""

from __future__ import annotations

import datetime
import re
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from imcgen.tools.log import geodesy
from imcgen.tools.log import reader as lib
from imcgen.tools.log.tracks import LogTracks, Track, iso, read_tracks

NETCDF_HINT = "netcdf export needs netCDF4: pip install 'imcgen[netcdf]'"

#: a sensor sample more than this many seconds from the EstimatedState on either side
#: gets no position
MAX_GAP = 10.0

#: (message, field) -> (CF standard name, units the values are written in); facts from
#: the CF standard name table (version 93) and IMC's units
STANDARD_NAMES: dict[tuple[str, str], tuple[str, str]] = {
    ("Temperature", "value"): ("sea_water_temperature", "degree_Celsius"),
    ("Salinity", "value"): ("sea_water_practical_salinity", "1"),
    ("Conductivity", "value"): ("sea_water_electrical_conductivity", "S m-1"),
    ("Pressure", "value"): ("sea_water_pressure", "hPa"),
    ("SoundSpeed", "value"): ("speed_of_sound_in_sea_water", "m s-1"),
    ("Turbidity", "value"): ("sea_water_turbidity", "1"),
    ("Chlorophyll", "value"): ("mass_concentration_of_chlorophyll_in_sea_water", "ug L-1"),
    ("DissolvedOxygen", "value"): (
        "mole_concentration_of_dissolved_molecular_oxygen_in_sea_water",
        "umol L-1",
    ),
    ("AirSaturation", "value"): ("fractional_saturation_of_oxygen_in_sea_water", "percent"),
    ("WaterDensity", "value"): ("sea_water_density", "kg m-3"),
    ("PH", "value"): ("sea_water_ph_reported_on_total_scale", "1"),
    ("Depth", "value"): ("depth", "m"),
    ("RelativeHumidity", "value"): ("relative_humidity", "percent"),
}

#: IMC units (as the spec writes them) in UDUNITS spelling; a unit whose quantity
#: UDUNITS has no name for (NTU, PSU, dB) is written "1" with the IMC unit kept in
#: ``imc_unit``
UNITS: dict[str, str] = {
    "%": "percent",
    "1/m": "m-1",
    "A": "A",
    "G": "gauss",
    "Hz": "Hz",
    "N": "N",
    "Nm": "N m",
    "PPB": "1e-9",
    "S/m": "S m-1",
    "V": "V",
    "W": "W",
    "cm/s": "cm s-1",
    "dm": "dm",
    "g": "g",
    "hPa": "hPa",
    "kg/m/m/m": "kg m-3",
    "kn": "knot",
    "m": "m",
    "m/s": "m s-1",
    "m/s/s": "m s-2",
    "mAh": "mA h",
    "min": "min",
    "ms": "ms",
    "rad": "rad",
    "rad/s": "rad s-1",
    "rpm": "min-1",
    "rpm/s": "min-1 s-1",
    "s": "s",
    "°": "degree",
    "°C": "degree_Celsius",
    "µM": "umol L-1",
    "µg/L": "ug L-1",
    "µs": "us",
}

TIME_UNITS = "seconds since 1970-01-01T00:00:00Z"
_FILL = float("nan")
_INT_FILL = {"i1": -127, "u1": 255, "i2": -32767, "u2": 65535, "i4": -2147483647}
_INT_FILL.update({"u4": 4294967295, "i8": -9223372036854775806})


def _nc() -> Any:
    try:
        import netCDF4
    except ImportError:
        raise lib.LogCommandError(NETCDF_HINT) from None
    return netCDF4


@dataclass
class Series:
    """One sensor entity's samples of one vehicle: the keys (time, repeat) in order,
    and each message field's column on them (missing values where a message has no
    sample at a key)."""

    src: int
    label: str
    time: Any
    #: (message, field) -> values on ``time`` (float64 with NaN, or the field's type
    #: with its fill)
    columns: dict[tuple[str, str], Any] = field(default_factory=dict)


@dataclass
class NetcdfInfo:
    out: Path
    vehicles: int
    samples: int
    variables: int
    warnings: list[str] = field(default_factory=list)


def var_name(text: str) -> str:
    """A NetCDF/CF variable name: letters, digits and underscores, starting with a letter."""
    name = re.sub(r"[^A-Za-z0-9_]+", "_", text).strip("_")
    if not name or not name[0].isalpha():
        name = "v_" + name
    return name


def science_messages(log: LogTracks, spec_model: Any, wanted: list[str] | None) -> list[Any]:
    """The spec's messages that are written as science variables: category Sensors
    (or named in ``STANDARD_NAMES``), every field a number, present and decodable in
    the log; ``wanted`` keeps only those named."""
    reader = log.reader
    present = {reader.name_of(i) for i in reader.stats.counts if i in reader.decodable}
    known = {m for m, _ in STANDARD_NAMES}
    out = []
    for m in spec_model.messages:
        if m.abbrev not in present or m.abbrev == "EstimatedState":
            continue
        if wanted and m.abbrev not in wanted:
            continue
        if m.category != "Sensors" and m.abbrev not in known:
            continue
        if not m.fields or any(f.type.kind not in ("int", "float") for f in m.fields):
            continue
        if not hasattr(log.pkg.module, m.abbrev):
            continue
        out.append(m)
    return out


def _keys(np: Any, t: Any) -> Any:
    """For sorted times, each sample's repeat index among the samples of its time."""
    if not len(t):
        return np.zeros(0, np.int64)
    start = np.ones(len(t), dtype=bool)
    start[1:] = t[1:] != t[:-1]
    first = np.maximum.accumulate(np.where(start, np.arange(len(t)), 0))
    return np.arange(len(t)) - first


def read_series(
    log: LogTracks, messages: list[Any], filters: dict[str, Any]
) -> dict[str, list[Series]]:
    """Sensor label -> one ``Series`` per vehicle carrying that sensor."""
    np = geodesy.need_numpy()
    filters = {k: v for k, v in filters.items() if v is not None}
    pieces: dict[tuple[int, str], list[tuple[str, str, Any, Any]]] = {}
    for m in messages:
        try:
            table = log.reader.table(m.abbrev, **filters)
        except log.pkg.lsf.LogError as e:
            log.warnings.append(f"{log.path}: {m.abbrev}: {e}")
            continue
        if not len(table):
            continue
        src = np.asarray(table["src"])
        ent = np.asarray(table["src_ent"])
        for s, ent_id in sorted(set(zip(src.tolist(), ent.tolist(), strict=True))):
            keep = (src == s) & (ent == ent_id)
            label = log.entities.get((s, ent_id), f"entity {ent_id}")
            t = np.asarray(table["timestamp"][keep], dtype=np.float64)
            order = np.argsort(t, kind="stable")
            for f in m.fields:
                col = np.asarray(table[f.abbrev][keep])[order]
                pieces.setdefault((s, label), []).append((m.abbrev, f.abbrev, t[order], col))
    out: dict[str, list[Series]] = {}
    for (s, label), cols in sorted(pieces.items(), key=lambda kv: (kv[0][1], kv[0][0])):
        # the axis: every (time, repeat) any message of the sensor has, in order; at
        # each time the repeats are 0..k-1, so a sample's place is its time's first
        # place plus its repeat
        keys = np.rec.fromarrays(
            [
                np.concatenate([t for _, _, t, _ in cols]),
                np.concatenate([_keys(np, t) for _, _, t, _ in cols]),
            ]
        )
        axis_t = np.asarray(np.unique(keys)["f0"], dtype=np.float64)
        series = Series(s, label, axis_t)
        for msg, fname, t, col in cols:
            pos = np.searchsorted(axis_t, t, side="left") + _keys(np, t)
            if col.dtype.kind == "f":
                full = np.full(len(axis_t), np.nan, dtype=col.dtype)
            else:
                kind = _signed(np, col.dtype)
                full = np.full(len(axis_t), _INT_FILL[_code(kind)], dtype=kind)
            full[pos] = col
            series.columns[(msg, fname)] = full
        out.setdefault(label, []).append(series)
    return out


def _code(dtype: Any) -> str:
    return f"{dtype.kind}{dtype.itemsize}"


def _on_track(np: Any, series: list[Series], tracks: dict[int, Track]) -> bool:
    """Whether every sample of the sensor falls on its vehicle's EstimatedState times
    (and no time repeats)."""
    for s in series:
        tr = tracks.get(s.src)
        if tr is None or not len(s.time):
            return False
        if len(np.unique(s.time)) != len(s.time):
            return False
        if not np.isin(s.time, tr.time).all():
            return False
    return True


def _interp(np: Any, tr: Track, t: Any) -> tuple[Any, Any, Any]:
    """The vehicle's latitude, longitude and depth at times ``t``: linear between the
    EstimatedState samples around each (longitude unwrapped across 180 degrees), NaN
    where they are more than ``MAX_GAP`` apart or ``t`` is outside the track."""
    nan = np.full(len(t), np.nan)
    if len(tr) < 1:
        return nan, nan.copy(), nan.copy()
    lon_u = np.degrees(np.unwrap(np.radians(tr.lon)))
    lat = np.interp(t, tr.time, tr.lat)
    lon = np.interp(t, tr.time, lon_u)
    dep = np.interp(t, tr.time, tr.depth)
    i = np.searchsorted(tr.time, t, side="right")
    lo = np.clip(i - 1, 0, len(tr) - 1)
    hi = np.clip(i, 0, len(tr) - 1)
    exact = tr.time[lo] == t
    bad = (t < tr.time[0]) | (t > tr.time[-1])
    bad |= ~exact & ((tr.time[hi] - tr.time[lo]) > MAX_GAP)
    lon = (lon + 180.0) % 360.0 - 180.0
    for a in (lat, lon, dep):
        a[bad] = np.nan
    return lat, lon, dep


def _description(text: str) -> str:
    text = " ".join(text.split())
    return text


def _attrs(spec_msg: Any, f: Any, label: str, log: LogTracks) -> dict[str, Any]:
    """The CF attributes of one message field's variable."""
    a: dict[str, Any] = {}
    std = STANDARD_NAMES.get((spec_msg.abbrev, f.abbrev))
    desc = _description(f.description) or _description(spec_msg.description)
    long = f"{spec_msg.name}: {f.name}" if len(spec_msg.fields) > 1 else spec_msg.name
    a["long_name"] = f"{long} ({label})"
    if desc:
        a["comment"] = desc
    if f.values is not None and f.values.kind in ("enum", "bitfield"):
        vals = sorted(f.values.values, key=lambda v: v.id)
        if vals:
            meanings = " ".join(var_name(v.abbrev or v.name) for v in vals)
            key = "flag_masks" if f.values.kind == "bitfield" else "flag_values"
            a[key] = [v.id for v in vals]
            a["flag_meanings"] = meanings
        return a
    if std is not None:
        a["standard_name"], a["units"] = std
    elif f.unit in UNITS:
        a["units"] = UNITS[f.unit]
    else:
        a["units"] = "1"
    if f.unit and UNITS.get(f.unit) != a["units"]:
        a["imc_unit"] = f.unit
    a["imc_message"] = spec_msg.abbrev
    a["imc_field"] = f.abbrev
    a["imc_entity"] = label
    return a


def export_netcdf(
    log: Path,
    out: Path,
    spec: Path | None = None,
    messages: list[str] | None = None,
    filters: dict[str, Any] | None = None,
    command: str = "imcgen log export --format netcdf",
) -> NetcdfInfo:
    """One log (folder or data file) into one NetCDF file ``out``."""
    nc = _nc()
    np = geodesy.need_numpy()
    filters = dict(filters or {})
    data = read_tracks(log, spec, filters)
    model = _spec_model(data)
    msgs = science_messages(data, model, messages) if model is not None else []
    if model is None:
        data.warnings.append(
            f"{log}: no spec (IMC.xml) to tell sensor messages by: only the navigation "
            "written (pass --spec)"
        )
    sensors = read_series(data, msgs, filters)
    info = NetcdfInfo(out, len(data.tracks), sum(len(t) for t in data.tracks), 0, data.warnings)
    if not data.tracks:
        raise lib.LogCommandError(
            f"{log}: no EstimatedState{' in the filtered window' if filters else ''}: "
            "no trajectory to write"
        )
    have = {t.src for t in data.tracks}
    for label, series in list(sensors.items()):
        for s in series:
            if s.src not in have:
                info.warnings.append(
                    f"{log}: {label} of 0x{s.src:04X}: a system with no EstimatedState, left out"
                )
        sensors[label] = [s for s in series if s.src in have]
        if not sensors[label]:
            del sensors[label]
    out.parent.mkdir(parents=True, exist_ok=True)
    tmp = out.with_name(f".{out.name}.tmp")
    try:
        with nc.Dataset(tmp, "w", format="NETCDF4") as ds:
            info.variables = _write(ds, np, data, model, msgs, sensors, command)
        tmp.replace(out)
    finally:
        tmp.unlink(missing_ok=True)
    return info


def _spec_model(data: LogTracks) -> Any:
    """The log's spec as imcgen's model (units, descriptions, categories), or None."""
    ls = data.reader.log_spec
    if ls is None:
        return None
    from imcgen.spec.diagnostics import SpecError
    from imcgen.spec.loader import load
    from imcgen.tools import packages as pkgcache

    try:
        return load(pkgcache.spec_file(ls.xml))
    except SpecError:
        return None


def _write(
    ds: Any,
    np: Any,
    data: LogTracks,
    model: Any,
    msgs: list[Any],
    sensors: dict[str, list[Series]],
    command: str,
) -> int:
    tracks = data.tracks
    n = max(len(t) for t in tracks)
    ds.createDimension("trajectory", len(tracks))
    ds.createDimension("obs", n)
    row = {t.src: i for i, t in enumerate(tracks)}
    count = 0

    def var(
        name: str, dtype: Any, dims: tuple[str, ...], attrs: dict[str, Any], where: Any = None
    ) -> Any:
        nonlocal count
        fill: Any = None
        if len(dims) == 2:
            fill = _FILL if np.dtype(dtype).kind == "f" else _INT_FILL[_code(np.dtype(dtype))]
        v = (where if where is not None else ds).createVariable(
            name, dtype, dims, zlib=True, complevel=4, fill_value=fill
        )
        for k, val in attrs.items():
            if k in ("flag_values", "flag_masks"):
                val = np.array(val, dtype=np.dtype(dtype))
            v.setncattr(k, val)
        count += 1
        return v

    # the names as a char array (trajectory, name_strlen), as CF's examples write them
    # (a string variable named like its dimension trips the compliance checker)
    encoded = [t.name.encode("utf-8") for t in tracks]
    width = max(1, *(len(b) for b in encoded))
    ds.createDimension("name_strlen", width)
    traj = ds.createVariable("trajectory", "S1", ("trajectory", "name_strlen"))
    traj.setncatts(
        {
            "cf_role": "trajectory_id",
            "long_name": "vehicle name (IMC Announce sys_name)",
            "_Encoding": "utf-8",
        }
    )
    traj[:] = np.array([t.name for t in tracks], dtype=str)
    count += 1
    sysid = var("system_id", "i4", ("trajectory",), {"long_name": "IMC system id (header src)"})
    sysid[:] = np.array([t.src for t in tracks], dtype=np.int32)
    nav: list[tuple[str, dict[str, Any], Any]] = [
        (
            "time",
            {
                "standard_name": "time",
                "long_name": "time of the EstimatedState",
                "units": TIME_UNITS,
                "calendar": "standard",
                "axis": "T",
            },
            lambda t: t.time,
        ),
        (
            "lat",
            {
                "standard_name": "latitude",
                "long_name": "latitude (WGS-84)",
                "units": "degrees_north",
                "axis": "Y",
            },
            lambda t: t.lat,
        ),
        (
            "lon",
            {
                "standard_name": "longitude",
                "long_name": "longitude (WGS-84)",
                "units": "degrees_east",
                "axis": "X",
            },
            lambda t: t.lon,
        ),
        (
            "depth",
            {
                "standard_name": "depth",
                "long_name": "depth (EstimatedState.depth)",
                "units": "m",
                "positive": "down",
                "axis": "Z",
            },
            lambda t: t.depth,
        ),
        (
            "height",
            {
                "standard_name": "height_above_reference_ellipsoid",
                "long_name": "height above the WGS-84 ellipsoid",
                "units": "m",
            },
            lambda t: t.height,
        ),
        (
            "altitude",
            {
                "standard_name": "height_above_sea_floor",
                "long_name": "altitude above the bottom (EstimatedState.alt; "
                "missing where DUNE gives it as negative)",
                "units": "m",
            },
            lambda t: t.altitude,
        ),
        (
            "roll",
            {"standard_name": "platform_roll", "long_name": "roll (phi)", "units": "degree"},
            lambda t: t.degrees("phi"),
        ),
        (
            "pitch",
            {"standard_name": "platform_pitch", "long_name": "pitch (theta)", "units": "degree"},
            lambda t: t.degrees("theta"),
        ),
        (
            "yaw",
            {"standard_name": "platform_yaw", "long_name": "yaw (psi)", "units": "degree"},
            lambda t: t.degrees("psi"),
        ),
        (
            "speed_over_ground",
            {
                "standard_name": "platform_speed_wrt_ground",
                "long_name": "horizontal speed over ground |(vx, vy)|",
                "units": "m s-1",
            },
            lambda t: t.speed,
        ),
        (
            "course_over_ground",
            {
                "standard_name": "platform_course",
                "long_name": "course over ground, clockwise from north",
                "units": "degree",
            },
            lambda t: t.course,
        ),
    ]
    coords = "time lat lon depth"
    for name, attrs, get in nav:
        if name not in ("time", "lat", "lon", "depth"):
            attrs = {**attrs, "coordinates": coords}
        v = var(name, "f8", ("trajectory", "obs"), attrs)
        for i, t in enumerate(tracks):
            v[i, : len(t)] = np.asarray(get(t), dtype=np.float64)
    spec_msgs = {m.abbrev: m for m in msgs}
    suffixes: set[str] = set()
    for label, series in sensors.items():
        suffix = base_suffix = var_name(label)
        n_same = 2
        while suffix in suffixes:  # two labels that make the same name
            suffix, n_same = f"{base_suffix}_{n_same}", n_same + 1
        suffixes.add(suffix)
        on = _on_track(np, series, {t.src: t for t in tracks})
        if on:
            where_ds, dim, scoords = ds, "obs", coords
        else:
            where_ds = sensors_group(ds).createGroup(suffix)
            where_ds.setncattr("title", f"{label}: its own time series")
            dim = "obs"
            where_ds.createDimension(dim, max(len(s.time) for s in series))
            scoords = "time lat lon depth"
            where = f" of {label}"
            tv = var(
                "time",
                "f8",
                ("trajectory", dim),
                {
                    "standard_name": "time",
                    "long_name": f"time of the samples{where}",
                    "units": TIME_UNITS,
                    "calendar": "standard",
                },
                where_ds,
            )
            pos = [
                ("lat", "latitude", "degrees_north"),
                ("lon", "longitude", "degrees_east"),
                ("depth", "depth", "m"),
            ]
            pvars = []
            for short, std, unit in pos:
                attrs = {
                    "standard_name": std,
                    "long_name": f"{std} of the vehicle at the samples{where}",
                    "units": unit,
                    "comment": "linear between the EstimatedState samples around each "
                    f"sample; missing more than {MAX_GAP:g} s from them",
                }
                if short == "depth":
                    attrs["positive"] = "down"
                pvars.append(var(short, "f8", ("trajectory", dim), attrs, where_ds))
            for s in series:
                i = row[s.src]
                tv[i, : len(s.time)] = s.time
                for pv, vals in zip(pvars, _interp(np, by_src(tracks, s.src), s.time), strict=True):
                    pv[i, : len(s.time)] = vals
        names_used: set[str] = set()
        for msg, fname in series[0].columns:
            m = spec_msgs[msg]
            f = m.field(fname)
            base = msg if len(m.fields) == 1 else f"{msg}_{fname}"
            name = var_name(f"{base}_{suffix}" if on else base)
            if name in names_used or name in where_ds.variables:
                continue
            names_used.add(name)
            col0 = series[0].columns[(msg, fname)]
            attrs = _attrs(m, f, label, data)
            attrs["coordinates"] = scoords
            v = var(name, _signed(np, col0.dtype), ("trajectory", dim), attrs, where_ds)
            for s in series:
                i = row[s.src]
                col = s.columns.get((msg, fname))
                if col is None:
                    continue
                if on:
                    tr = by_src(tracks, s.src)
                    full = np.full(len(tr), v._FillValue, dtype=col.dtype)
                    full[np.searchsorted(tr.time, s.time)] = col
                    v[i, : len(tr)] = full
                else:
                    v[i, : len(col)] = col
    _globals(ds, np, data, model, command)
    return count


def sensors_group(ds: Any) -> Any:
    """The group ``/sensors`` (made on first use): one subgroup per sensor entity."""
    if "sensors" not in ds.groups:
        g = ds.createGroup("sensors")
        g.setncattr("title", "sensor entities sampled on their own times, one group each")
    return ds.groups["sensors"]


def _signed(np: Any, dtype: Any) -> Any:
    """CF 1.8 has no unsigned types: an unsigned column goes into the next wider
    signed one, every value kept."""
    d = np.dtype(dtype)
    if d.kind == "u":
        return np.dtype(f"i{min(8, d.itemsize * 2)}")
    return d


def by_src(tracks: list[Track], src: int) -> Track:
    return next(t for t in tracks if t.src == src)


def _globals(ds: Any, np: Any, data: LogTracks, model: Any, command: str) -> None:
    tracks = data.tracks
    t = np.concatenate([tr.time for tr in tracks])
    lat = np.concatenate([tr.lat for tr in tracks])
    lon = np.concatenate([tr.lon for tr in tracks])
    dep = np.concatenate([tr.depth for tr in tracks])
    now = datetime.datetime.now(datetime.UTC).strftime("%Y-%m-%dT%H:%M:%SZ")
    names = ", ".join(tr.name for tr in tracks)
    ls = data.reader.log_spec
    a: dict[str, Any] = {
        "Conventions": "CF-1.8",
        "featureType": "trajectory",
        "title": f"IMC log {data.path.name}: {names}",
        "summary": "The vehicles' navigation (IMC EstimatedState) and sensor messages of an "
        "LSF log, one trajectory per vehicle.",
        "source": f"LSF log {data.path}",
        "history": f"{now} {command}",
        "date_created": now,
        "vehicles": names,
        "vehicle_ids": ", ".join(f"0x{tr.src:04X}" for tr in tracks),
        "time_coverage_start": iso(float(t.min())),
        "time_coverage_end": iso(float(t.max())),
        "geospatial_lat_min": float(np.nanmin(lat)),
        "geospatial_lat_max": float(np.nanmax(lat)),
        "geospatial_lon_min": float(np.nanmin(lon)),
        "geospatial_lon_max": float(np.nanmax(lon)),
        "geospatial_lat_units": "degrees_north",
        "geospatial_lon_units": "degrees_east",
        "geospatial_vertical_min": float(np.nanmin(dep)),
        "geospatial_vertical_max": float(np.nanmax(dep)),
        "geospatial_vertical_units": "m",
        "geospatial_vertical_positive": "down",
    }
    if model is not None:
        a["imc_spec_name"] = model.name
        a["imc_spec_long_name"] = model.long_name
        a["imc_spec_version"] = model.version
        a["imc_spec_md5"] = model.md5
    elif ls is not None:
        a["imc_spec_version"] = ls.version
        a["imc_spec_md5"] = ls.md5
    else:
        imc = data.pkg.module
        a["imc_spec_version"] = imc.SPEC_VERSION
        a["imc_spec_md5"] = imc.SPEC_MD5
    ds.setncatts(a)
