"""``arsim export``: a simulate output directory as KML, GeoJSON, BlueSky .scn, CSV or Parquet."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated

import typer
from rich.console import Console


def export(
    directory: Annotated[
        Path,
        typer.Argument(
            metavar="DIR",
            help="Output directory of arsim simulate (summary.json, trajectories.parquet).",
        ),
    ],
    format: Annotated[
        str, typer.Option("--format", "-f", help="kml, geojson, scn (BlueSky), csv or parquet.")
    ],
    output: Annotated[
        Path | None,
        typer.Option(
            "--out",
            "-o",
            "--output",
            help="File to write (default: DIR/trajectories.<format>; for parquet "
            "DIR/trajectories_latlon.parquet).",
        ),
    ] = None,
    extrude: Annotated[
        bool, typer.Option(help="KML: drop a curtain from each track to the ground.")
    ] = False,
    force: Annotated[
        bool, typer.Option(help="Overwrite an existing file (never the run's own files).")
    ] = False,
) -> None:
    """Write a run's trajectories, waypoints and maneuver for Google Earth, QGIS or BlueSky."""
    from arsim.exports import export as run_export  # pandas, simplekml: only when used

    path = run_export(directory, format, output, extrude=extrude, force=force)
    Console().print(f"wrote {path}", soft_wrap=True)
