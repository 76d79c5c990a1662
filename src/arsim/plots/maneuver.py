"""Top view of a missed approach as flown: the approach, the maneuver, the ARS waypoints.

The aborting aircraft's flown track after the MAPt is dotted; for ARS the three
auxiliary waypoints are green dots, the ghost's track (the slot taken) dashed, and the
gap's leader and follower drawn thin. Axes in km; matplotlib with the Agg backend only.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import pandas as pd

from arsim.atomic import atomic_write
from arsim.rundir import GHOST_ID
from arsim.sim.engine import SimulationResult
from arsim.sim.summary import trajectories

FORMATS = {".png": "png", ".pdf": "pdf", ".svg": "svg"}


def maneuver_axes(ax: Any, result: SimulationResult, records: pd.DataFrame | None = None) -> None:
    """Draw the maneuver of ``result`` on a matplotlib Axes (top view, km)."""
    df = trajectories(result) if records is None else records
    p, sc = result.procedure, result.scenario
    approach = result.procedure.approach_from(p.entry.name, include_mapt=True)
    xs = [w.x / 1e3 for w in approach]
    ys = [w.y / 1e3 for w in approach]
    ax.plot(xs, ys, "-", color="tab:blue", lw=1.5, label="approach")
    for w in approach:
        ax.annotate(
            w.name, (w.x / 1e3, w.y / 1e3), fontsize=7, xytext=(3, 3), textcoords="offset points"
        )
    rwy = p.runway
    ax.plot(
        [rwy.threshold.x / 1e3, rwy.end.x / 1e3],
        [rwy.threshold.y / 1e3, rwy.end.y / 1e3],
        "-",
        color="tab:green",
        lw=4,
        label=f"runway {rwy.name}",
    )
    a1 = df[df.aircraft == sc.missed_index]
    if result.missed_at is not None:
        after = a1[a1.t_s >= result.missed_at[0]]
        ax.plot(
            after.x_m / 1e3,
            after.y_m / 1e3,
            ":",
            color="black",
            lw=1.6,
            label=f"aircraft {sc.missed_index}, {sc.missed_approach} missed approach",
        )
        m = p.mapt
        ax.plot(m.x / 1e3, m.y / 1e3, "x", color="tab:red", ms=8, label="MAPt")
    clearance = result.clearance
    if clearance is not None and clearance.procedure == "ars":
        wps = clearance.details["waypoints"]
        ax.plot(
            [w["x_m"] / 1e3 for w in wps],
            [w["y_m"] / 1e3 for w in wps],
            "o",
            color="tab:green",
            ms=7,
            label="ARS waypoints",
        )
        for w in wps:
            ax.annotate(
                w["name"],
                (w["x_m"] / 1e3, w["y_m"] / 1e3),
                fontsize=8,
                color="tab:green",
                xytext=(4, -10),
                textcoords="offset points",
            )
        ghost = df[df.aircraft == GHOST_ID]
        ax.plot(
            ghost.x_m / 1e3,
            ghost.y_m / 1e3,
            "--",
            color="tab:gray",
            lw=1.2,
            label="ghost (the slot taken)",
        )
        gap = clearance.details["gap"]
        for role in ("leader", "follower"):
            j = gap.get(role)
            if j is None:
                continue
            t0 = result.missed_at[0] if result.missed_at is not None else -float("inf")
            track = df[(df.aircraft == j) & (df.t_s >= t0)]
            ax.plot(
                track.x_m / 1e3,
                track.y_m / 1e3,
                "-",
                lw=0.8,
                color="tab:orange" if role == "leader" else "tab:purple",
                label=f"gap {role} (aircraft {j})",
            )
    ax.set_xlabel("x east (km)")
    ax.set_ylabel("y north (km)")
    ax.set_aspect("equal")
    ax.grid(True, lw=0.3)
    ax.legend(fontsize=7, loc="best")


def maneuver_figure(result: SimulationResult, records: pd.DataFrame | None = None) -> Any:
    """A matplotlib Figure with the top view of the maneuver."""
    import matplotlib

    matplotlib.use("Agg")
    from matplotlib.figure import Figure

    fig = Figure(figsize=(9, 8), layout="constrained")
    ax = fig.add_subplot(1, 1, 1)
    maneuver_axes(ax, result, records)
    sc = result.scenario
    ax.set_title(
        f"{result.procedure.name}: {sc.missed_approach} missed approach, "
        f"Ts = {sc.spacing_s:g} s, {sc.aircraft_to_gap} aircraft to the gap"
    )
    return fig


def save_maneuver(result: SimulationResult, out: Path, records: pd.DataFrame | None = None) -> Path:
    """Draw the maneuver to ``out`` (.png, .pdf or .svg) through a temporary file."""
    fmt = FORMATS[out.suffix.lower()]
    fig = maneuver_figure(result, records)
    return atomic_write(out, lambda fh: fig.savefig(fh, format=fmt, dpi=130))
