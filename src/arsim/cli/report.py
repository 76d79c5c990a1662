"""``arsim report``: one self-contained HTML page of a paper or simulate output directory."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated

import typer

from arsim.atomic import atomic_write_bytes
from arsim.errors import ArsimUserError


def report(
    directory: Annotated[Path, typer.Argument(help="An arsim paper or arsim simulate --out DIR.")],
    output: Annotated[
        Path | None, typer.Option("--output", "-o", help="HTML file (default: DIR/report.html).")
    ] = None,
) -> None:
    """Write an HTML page (offline, interactive plots) of what arsim paper or simulate wrote."""
    from arsim.reports.html import build_report

    if not directory.is_dir():
        raise ArsimUserError(f"{directory} is not a directory", field="DIR")
    out = output if output is not None else directory / "report.html"
    if not out.parent.is_dir():
        raise ArsimUserError(f"{out.parent} is not a directory", field="--output")
    page = build_report(directory)
    atomic_write_bytes(out, page.encode())
    typer.echo(f"wrote {out}")
