"""The trajectories table with latitude/longitude as CSV or Parquet (pandas).

Same columns as ``trajectories.parquet`` (SI units, lat/lon in degrees WGS-84, the ARS
ghost as aircraft -1 with ``ghost`` True), sorted by aircraft then time; CSV numbers are
written with full precision so that reading the CSV back gives the Parquet table.
"""

from __future__ import annotations

import io

from arsim.exports.run import SimulationRun


def to_csv_bytes(run: SimulationRun) -> bytes:
    """The table as CSV (comma separated, header line, ``.`` decimal point)."""
    buf = io.StringIO()
    run.trajectories.to_csv(buf, index=False, float_format=None)
    return buf.getvalue().encode()


def to_parquet_bytes(run: SimulationRun) -> bytes:
    """The table as Parquet."""
    buf = io.BytesIO()
    run.trajectories.to_parquet(buf, index=False)
    return buf.getvalue()
