"""Options several commands share, declared once (typer reads them from the annotations)."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated

import typer

Aircraft = Annotated[str, typer.Option(help="ICAO aircraft designator.")]
Performance = Annotated[
    str, typer.Option(help="Performance model: bada3 or openap (open data, no licence).")
]
BadaDir = Annotated[
    Path | None,
    typer.Option(help="Directory of your BADA 3 files (default: pyBADA's demo data)."),
]
