"""Exact WGS-84 positions and the local frame, for every export that places a vehicle
(the OpenUSD stage, the plot, the maps and science formats).

Each sample's own (lat, lon, height) goes to ECEF, plus its (x, y, z) displacement along
the NED axes at that (lat, lon), then to the NED frame at one origin (``Origin``), so a
reference point that moves mid-mission (DUNE may move it) does not move the track.
``rotations`` is IMC's Z-Y-X Euler attitude, R = Rz(psi) Ry(theta) Rx(phi), body to NED.
The arrays are numpy's (``need_numpy()`` says how to get it when it is missing)."""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

from imcgen.tools.log import reader as lib

#: WGS-84 semi-major axis (m) and flattening
WGS84_A = 6378137.0


WGS84_F = 1.0 / 298.257223563


WGS84_E2 = WGS84_F * (2.0 - WGS84_F)


def need_numpy(command: str = "usd", extra: str | None = None) -> Any:
    """numpy, or the one line that names the extra to install for ``command``
    (``imcgen[<extra>]``, by default the command's name)."""
    try:
        import numpy
    except ImportError:
        raise lib.LogCommandError(
            f"imcgen log {command} needs numpy: pip install 'imcgen[{extra or command}]'"
        ) from None
    return numpy


def ecef(lat: Any, lon: Any, height: Any) -> Any:
    """Geodetic (rad, rad, m) to ECEF (m), rows of (X, Y, Z)."""
    np = need_numpy()
    lat, lon, height = np.asarray(lat), np.asarray(lon), np.asarray(height)
    s, c = np.sin(lat), np.cos(lat)
    n = WGS84_A / np.sqrt(1.0 - WGS84_E2 * s * s)
    return np.stack(
        [
            (n + height) * c * np.cos(lon),
            (n + height) * c * np.sin(lon),
            (n * (1.0 - WGS84_E2) + height) * s,
        ],
        axis=-1,
    )


def ned_axes(lat: Any, lon: Any) -> Any:
    """The NED axes at (lat, lon) in ECEF: shape (..., 3 axes, 3), rows north, east, down."""
    np = need_numpy()
    sl, cl = np.sin(lat), np.cos(lat)
    so, co = np.sin(lon), np.cos(lon)
    zero = np.zeros_like(sl)
    return np.stack(
        [
            np.stack([-sl * co, -sl * so, cl], axis=-1),
            np.stack([-so, co, zero], axis=-1),
            np.stack([-cl * co, -cl * so, -sl], axis=-1),
        ],
        axis=-2,
    )


def geodetic(p: Any) -> tuple[float, float, float]:
    """ECEF (m) to geodetic (rad, rad, m), by fixed-point iteration on the latitude."""
    x, y, z = (float(v) for v in p)
    lon = math.atan2(y, x)
    r = math.hypot(x, y)
    lat = math.atan2(z, r * (1.0 - WGS84_E2))
    h = 0.0
    for _ in range(10):
        n = WGS84_A / math.sqrt(1.0 - WGS84_E2 * math.sin(lat) ** 2)
        h = (
            r / math.cos(lat) - n
            if abs(lat) < math.pi / 4
            else z / math.sin(lat) - n * (1 - WGS84_E2)
        )
        lat = math.atan2(z, r * (1.0 - WGS84_E2 * n / (n + h)))
    return lat, lon, h


@dataclass
class Origin:
    """The stage's local origin: geodetic (rad, rad, m), its ECEF point and NED axes."""

    lat: float
    lon: float
    height: float

    def __post_init__(self) -> None:
        self.point = ecef(self.lat, self.lon, self.height)
        self.axes = ned_axes(self.lat, self.lon)

    @classmethod
    def parse(cls, text: str) -> Origin:
        """``LAT,LON,HEIGHT`` in degrees, degrees and metres."""
        try:
            lat, lon, h = (float(v) for v in text.split(","))
        except ValueError:
            raise lib.LogCommandError(
                f"--origin {text!r}: expected LAT,LON,HEIGHT (degrees, degrees, metres)"
            ) from None
        if not (abs(lat) <= 90 and abs(lon) <= 360 and math.isfinite(h)):
            raise lib.LogCommandError(f"--origin {text!r}: latitude or longitude out of range")
        return cls(math.radians(lat), math.radians(lon), h)


def ecef_positions(cols: dict[str, Any]) -> Any:
    """Each sample's position in ECEF: its (lat, lon, height) displaced by (x, y, z)
    along the NED axes there."""
    np = need_numpy()
    base = ecef(cols["lat"], cols["lon"], cols["height"])
    axes = ned_axes(cols["lat"], cols["lon"])
    d = np.stack([cols["x"], cols["y"], cols["z"]], axis=-1)
    return base + np.einsum("ni,nij->nj", d, axes)


def local_ned(cols: dict[str, Any], origin: Origin) -> Any:
    """Positions (n, 3) in the origin's NED frame, metres."""
    np = need_numpy()
    return np.asarray((ecef_positions(cols) - origin.point) @ origin.axes.T)


def rotations(phi: Any, theta: Any, psi: Any) -> Any:
    """R = Rz(psi) Ry(theta) Rx(phi) (body to NED, column vectors), shape (n, 3, 3): IMC's
    Z-Y-X Euler angles."""
    np = need_numpy()
    cf, sf = np.cos(phi), np.sin(phi)
    ct, st = np.cos(theta), np.sin(theta)
    cp, sp = np.cos(psi), np.sin(psi)
    r = np.empty((len(cf), 3, 3))
    r[:, 0, 0] = cp * ct
    r[:, 0, 1] = cp * st * sf - sp * cf
    r[:, 0, 2] = cp * st * cf + sp * sf
    r[:, 1, 0] = sp * ct
    r[:, 1, 1] = sp * st * sf + cp * cf
    r[:, 1, 2] = sp * st * cf - cp * sf
    r[:, 2, 0] = -st
    r[:, 2, 1] = ct * sf
    r[:, 2, 2] = ct * cf
    return r


def transforms(pos: Any, rot: Any) -> Any:
    """USD's row-vector 4x4 matrices (n, 4, 4) of rotations ``rot`` (column-vector, as
    ``rotations`` gives them) then translations ``pos``: the rotation transposed in the
    upper 3x3, the translation in the last row."""
    np = need_numpy()
    m = np.zeros((len(pos), 4, 4))
    m[:, :3, :3] = rot.transpose(0, 2, 1)
    m[:, 3, :3] = pos
    m[:, 3, 3] = 1.0
    return m


def geodetic_arrays(p: Any) -> tuple[Any, Any, Any]:
    """ECEF rows (n, 3) (m) to geodetic arrays (rad, rad, m): ``geodetic`` vectorised,
    the same fixed-point iteration on the latitude (ten steps: converged to a
    micrometre)."""
    np = need_numpy()
    p = np.asarray(p, dtype=np.float64).reshape(-1, 3)
    x, y, z = p[:, 0], p[:, 1], p[:, 2]
    lon = np.arctan2(y, x)
    r = np.hypot(x, y)
    lat = np.arctan2(z, r * (1.0 - WGS84_E2))
    h = np.zeros_like(lat)
    with np.errstate(divide="ignore", invalid="ignore"):
        for _ in range(10):
            s = np.sin(lat)
            n = WGS84_A / np.sqrt(1.0 - WGS84_E2 * s * s)
            h = np.where(
                np.abs(lat) < math.pi / 4,
                r / np.cos(lat) - n,
                z / s - n * (1 - WGS84_E2),
            )
            lat = np.arctan2(z, r * (1.0 - WGS84_E2 * n / (n + h)))
    return lat, lon, h


def positions_deg(cols: dict[str, Any]) -> tuple[Any, Any, Any]:
    """Each EstimatedState's own position (``ecef_positions``) as latitude and longitude
    in degrees (longitude in [-180, 180]) and height above the ellipsoid in metres."""
    np = need_numpy()
    if not len(cols["lat"]):
        empty = np.zeros(0)
        return empty, empty.copy(), empty.copy()
    lat, lon, h = geodetic_arrays(ecef_positions(cols))
    return np.degrees(lat), np.degrees(lon), h
