"""A quick-look picture of a log's tracks: the library under ``imcgen log plot``.

Two panels, drawn with matplotlib's Agg backend (``pip install 'imcgen[plot]'``): a map
(east and north in metres from the same local origin as ``imcgen log usd``, one colour
per vehicle, a circle at the start and a square at the end, tracks split at gaps, the
executed plans' waypoints as crosses) and depth over time (seconds since the first
EstimatedState).
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

from imcgen.tools.log import reader as lib
from imcgen.tools.log.geodesy import Origin, local_ned, need_numpy
from imcgen.tools.log.mission import Mission, first_origin, segments, waypoint_ned
from imcgen.tools.log.stage import colour

PLOT_HINT = (
    "imcgen log plot needs matplotlib: pip install 'imcgen[plot]' (or pip install matplotlib)"
)


def matplotlib_pyplot() -> Any:
    """matplotlib's pyplot on the Agg backend, or the one line naming the extra."""
    try:
        import matplotlib

        matplotlib.use("Agg")
        from matplotlib import pyplot as plt
    except ImportError:
        raise lib.LogCommandError(PLOT_HINT) from None
    return plt


def plot(
    mission: Mission,
    out: Path,
    *,
    origin: Origin | None = None,
    gap: float = 30.0,
) -> None:
    """The mission's tracks into ``out`` (.png or .svg)."""
    vehicles = [v for v in mission.vehicles if len(v)]
    if not vehicles:
        where = ", ".join(mission.logs) or "the logs"
        raise lib.LogCommandError(f"{where}: no EstimatedState in it: no track to draw")
    if out.suffix.lower() not in (".png", ".svg"):
        raise lib.LogCommandError(f"{out}: the picture's name ends in .png or .svg")
    plt = matplotlib_pyplot()
    np: Any = need_numpy("plot")
    origin = origin or first_origin(vehicles)
    t0 = min(float(v.columns["timestamp"][0]) for v in vehicles)
    fig, (ax_map, ax_depth) = plt.subplots(
        1, 2, figsize=(13, 6), gridspec_kw={"width_ratios": [1.1, 1]}
    )
    try:
        for i, v in enumerate(vehicles):
            rgb = colour(i)
            # the name as announced and the id (matplotlib hides labels that start with "_")
            label = f"{v.label or v.name} (0x{v.src:04X})"
            pos = local_ned(v.columns, origin)
            t = v.columns["timestamp"]
            north, east = pos[:, 0], pos[:, 1]
            start = 0
            for k, n in enumerate(segments(t, gap)):
                sl = slice(start, start + n)
                ax_map.plot(east[sl], north[sl], color=rgb, lw=1.2, label=label if k == 0 else None)
                ax_depth.plot(
                    t[sl] - t0,
                    v.columns["depth"][sl],
                    color=rgb,
                    lw=1.0,
                    label=label if k == 0 else None,
                )
                start += n
            ax_map.plot(east[0], north[0], "o", color=rgb, ms=8, mfc="white", mew=2)
            ax_map.plot(east[-1], north[-1], "s", color=rgb, ms=8)
            for p in mission.plans:
                if p.src == v.src and p.waypoints:
                    wp = waypoint_ned(p, float(v.columns["height"][0]), origin)
                    ax_map.plot(
                        wp[:, 1],
                        wp[:, 0],
                        "x--",
                        color=rgb,
                        lw=0.6,
                        ms=6,
                        alpha=0.7,
                        label=f"{label}: plan {p.plan_id}",
                    )
        ax_map.plot([], [], "o", color="k", mfc="white", mew=2, label="start")
        ax_map.plot([], [], "s", color="k", label="end")
        ax_map.set_aspect("equal", adjustable="datalim")
        ax_map.set_xlabel("east (m)")
        ax_map.set_ylabel("north (m)")
        lat, lon = np.degrees(origin.lat), np.degrees(origin.lon)
        ax_map.set_title(f"tracks (origin {lat:.6f}, {lon:.6f}, {origin.height:.1f} m)")
        ax_map.grid(True, alpha=0.3)
        ax_map.legend(loc="best", fontsize=8)
        ax_depth.invert_yaxis()
        ax_depth.set_xlabel("time since the first EstimatedState (s)")
        ax_depth.set_ylabel("depth (m)")
        ax_depth.set_title("depth")
        ax_depth.grid(True, alpha=0.3)
        ax_depth.legend(loc="best", fontsize=8)
        fig.tight_layout()
        try:
            fig.savefig(out, dpi=110)
        except OSError as e:
            raise lib.LogCommandError(f"{out}: cannot write it ({e.strerror})") from None
    finally:
        plt.close(fig)
