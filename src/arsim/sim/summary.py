"""What a run measured, as the JSON summary and the table files a person opens."""

from __future__ import annotations

import json
import math
from pathlib import Path
from typing import Any

import pandas as pd

from arsim.atc import SeparationMinima, check_separation
from arsim.atomic import atomic_write, atomic_write_bytes
from arsim.performance import co2_from_fuel
from arsim.sim.engine import PHASE_NAMES, SimulationResult


def trajectories(result: SimulationResult) -> pd.DataFrame:
    """The 1 Hz records with latitude/longitude and phase names."""
    return result.records.to_frame(result.procedure.frame, PHASE_NAMES)


def summarize(result: SimulationResult, records: pd.DataFrame | None = None) -> dict[str, Any]:
    """The run in numbers: the missed approach MAPt to MAPt, landings, separation."""
    sc = result.scenario
    df = trajectories(result) if records is None else records
    minima = SeparationMinima(time_s=sc.spacing_s)
    separation = check_separation(df.assign(aircraft=df["aircraft"].astype(int)), minima)
    out: dict[str, Any] = {
        "procedure": result.procedure.name,
        "aircraft_type": result.performance.aircraft,
        "performance_data": result.performance.coefficients.describe_source(),
        "spacing_s": sc.spacing_s,
        "aircraft_to_gap": sc.aircraft_to_gap,
        "dt_s": sc.dt_s,
        "n_aircraft": sc.n_aircraft,
        "entry_times_s": [float(t) for t in result.flow.entry_times],
        "missed_aircraft": sc.missed_index if sc.missed_approach != "none" else None,
        "missed_approach": sc.missed_approach,
        "mapt_to_mapt_s": None,
        "mapt_to_mapt_fuel_kg": None,
        "co2_kg": None,
        "landed": {str(i): round(t, 3) for i, t in sorted(result.landed.items())},
        "all_landed": len(result.landed) == sc.n_aircraft,
        "separation": separation.to_dict(),
    }
    if result.missed_at is not None and result.back_at is not None:
        fuel = result.back_at[1] - result.missed_at[1]
        out["mapt_to_mapt_s"] = result.back_at[0] - result.missed_at[0]
        out["mapt_to_mapt_fuel_kg"] = fuel
        out["co2_kg"] = float(co2_from_fuel(fuel))
        out["missed_approach_at_s"] = result.missed_at[0]
        out["back_at_mapt_s"] = result.back_at[0]
    if result.clearance is not None:
        out["clearance"] = [w.name for w in result.clearance.waypoints]
    return out


def write_outputs(result: SimulationResult, out_dir: Path) -> dict[str, Any]:
    """Write ``trajectories.parquet`` and ``summary.json`` into out_dir, each atomically."""
    df = trajectories(result)
    summary = summarize(result, df)
    out_dir.mkdir(parents=True, exist_ok=True)
    atomic_write(out_dir / "trajectories.parquet", lambda fh: df.to_parquet(fh, index=False))
    text = json.dumps(_finite(summary), indent=2, allow_nan=False) + "\n"
    atomic_write_bytes(out_dir / "summary.json", text.encode())
    return summary


def _finite(value: Any) -> Any:
    """NaN and infinities as None, so the JSON is strict."""
    if isinstance(value, float) and not math.isfinite(value):
        return None
    if isinstance(value, dict):
        return {k: _finite(v) for k, v in value.items()}
    if isinstance(value, list | tuple):
        return [_finite(v) for v in value]
    return value
