"""Readers for the BADA 3 performance tables (PTF, PTD) that EUROCONTROL ships as demo data.

The tables were produced by BADA itself: they are the reference arsim's model must meet.
"""

from __future__ import annotations

import re
from dataclasses import dataclass
from pathlib import Path


@dataclass(frozen=True)
class CruiseRow:
    flight_level: int
    tas_kt: float
    fuel_kg_min: dict[str, float]
    """Cruise fuel flow by mass level: ``low``, ``nominal``, ``high``."""


def read_ptf(path: Path) -> tuple[dict[str, float], list[CruiseRow]]:
    """Mass levels (kg) and the cruise rows of a PTF file (rows without cruise data skipped)."""
    text = path.read_text(encoding="latin-1")
    masses = {
        level: float(value)
        for level, value in re.findall(r"\b(low|nominal|high)\s+-\s+(\d+)", text)
    }
    rows = []
    for line in text.splitlines():
        m = re.match(r"^\s*(\d+)\s+\|\s+(\d+)\s+([\d.]+)\s+([\d.]+)\s+([\d.]+)\s+\|", line)
        if m:
            fl, tas, lo, nom, hi = m.groups()
            fuel = {"low": float(lo), "nominal": float(nom), "high": float(hi)}
            rows.append(CruiseRow(int(fl), float(tas), fuel))
    return masses, rows


def read_ptd(path: Path) -> dict[str, list[dict[str, float]]]:
    """PTD blocks by title (e.g. ``Medium mass CLIMBS``), each a list of rows keyed by column."""
    blocks: dict[str, list[dict[str, float]]] = {}
    title, columns = None, None
    for line in path.read_text(encoding="latin-1").splitlines():
        heading = re.match(r"^(\w+ mass (CLIMBS|DESCENTS))", line.strip())
        if heading:
            title, columns = heading.group(1), None
            blocks[title] = []
        elif title and line.strip().startswith("FL["):
            columns = [c.split("[")[0] for c in line.split()]
        elif title and columns and re.match(r"^\s*\d", line):
            values = [float(v) for v in line.split()]
            blocks[title].append(dict(zip(columns, values, strict=True)))
    return blocks
