"""What a study keeps of a missed-approach run: MAPt to MAPt time and fuel, ARS's outcome.

Shared by the paper's study and by sweeps: each case is two runs of the same flow, the
conventional missed approach and ARS, and its row sets them side by side.
"""

from __future__ import annotations

import math
from typing import Any

from arsim.atc.decision import Infeasible
from arsim.performance import co2_from_fuel
from arsim.sim import SimulationResult
from arsim.sim.summary import reinjection, separation
from arsim.units import NM

SAVINGS_COLUMNS = [
    "ars_feasible", "conventional_time_s", "ars_time_s", "time_saving", "conventional_fuel_kg",
    "ars_fuel_kg", "fuel_saving", "fuel_saved_kg", "co2_saved_kg", "ars_join_distance_nm",
    "ars_timing_error_s", "conflicts_involving_aborting", "fallback_code", "fallback_rule",
    "fallback_margin", "fallback_unit", "fallback_reason", "ars_maneuver", "ars_alternatives",
]  # fmt: skip


def fell_back(result: SimulationResult) -> bool:
    """ATC gave the aborting aircraft the charted procedure instead of a reinjection."""
    return result.clearance is not None and result.clearance.procedure != "ars"


def conventional_outcome(result: SimulationResult) -> dict[str, Any]:
    """The conventional missed approach of a run, MAPt to MAPt (time s, fuel kg)."""
    if result.missed_at is None or result.back_at is None:
        return {"time_s": math.nan, "fuel_kg": math.nan}
    return {
        "time_s": result.back_at[0] - result.missed_at[0],
        "fuel_kg": result.back_at[1] - result.missed_at[1],
    }


def ars_outcome(result: SimulationResult, *, any_gap: bool = False) -> dict[str, Any]:
    """ARS into the gap k aircraft behind (any gap when ``any_gap``), MAPt to MAPt, or why
    it is not feasible. The conflicts involving the aborting aircraft are judged on the
    run's record arrays (records kept at level ``separation`` suffice)."""
    k = result.scenario.aircraft_to_gap
    if fell_back(result):
        why = result.clearance.fallback if result.clearance else None
        return {
            "feasible": False, "time_s": math.nan, "fuel_kg": math.nan, "join_nm": math.nan,
            "timing_error_s": math.nan, "conflicts": 0, **_fallback(why),
            "aircraft_between": None, "maneuver": None, "alternatives": None,
        }  # fmt: skip
    rein = reinjection(result)["reinjection"] if result.scenario.missed_approach == "ars" else None
    a1 = result.scenario.missed_index
    between = None if rein is None else rein.get("aircraft_between")
    feasible = rein is not None and (any_gap or between == k)
    return {
        "feasible": feasible,
        "aircraft_between": between,
        "time_s": mapt_to_mapt(result)[0] if feasible else math.nan,
        "fuel_kg": mapt_to_mapt(result)[1] if feasible else math.nan,
        "join_nm": rein["reinjection_point"]["distance_to_threshold_m"] / NM
        if rein is not None and feasible
        else math.nan,
        "timing_error_s": rein["timing_error_s"] if rein is not None and feasible else math.nan,
        "conflicts": len(separation(result, only=a1).conflicts),
        **(_fallback(None) if feasible else _another_gap(between)),
        "maneuver": rein["maneuver_name"] if rein is not None and feasible else None,
        "alternatives": rein["alternatives"] if rein is not None and feasible else None,
    }


def mapt_to_mapt(result: SimulationResult) -> tuple[float | None, float | None]:
    """MAPt to MAPt (time s, fuel kg) as the run's summary gives it (None: not flown)."""
    if result.missed_at is None or result.back_at is None:
        return None, None
    return result.back_at[0] - result.missed_at[0], result.back_at[1] - result.missed_at[1]


def _fallback(why: Infeasible | None) -> dict[str, Any]:
    """The typed reason ARS was not flown, as the table's columns."""
    if why is None:
        return {"fallback_code": None, "fallback_rule": None, "fallback_margin": math.nan,
                "fallback_unit": None, "fallback_reason": None}  # fmt: skip
    margin = math.nan if why.margin is None else why.margin
    return {"fallback_code": why.code, "fallback_rule": why.rule, "fallback_margin": margin,
            "fallback_unit": why.unit or None, "fallback_reason": why.message()}  # fmt: skip


def _another_gap(between: int | None) -> dict[str, Any]:
    """ARS took a gap other than the case's (only when any gap was offered)."""
    return _fallback(
        Infeasible("no_gap", "gap", None, "", f"reinjected into another gap ({between} between)")
    )


def savings_row(conv: dict[str, Any], ars: dict[str, Any]) -> dict[str, Any]:
    """Columns ``SAVINGS_COLUMNS`` of one case: savings are fractions of the conventional."""
    t_conv, f_conv, t_ars, f_ars = conv["time_s"], conv["fuel_kg"], ars["time_s"], ars["fuel_kg"]
    return {
        "ars_feasible": ars["feasible"],
        "conventional_time_s": t_conv,
        "ars_time_s": t_ars,
        "time_saving": 1.0 - t_ars / t_conv,
        "conventional_fuel_kg": f_conv,
        "ars_fuel_kg": f_ars,
        "fuel_saving": 1.0 - f_ars / f_conv,
        "fuel_saved_kg": f_conv - f_ars,
        "co2_saved_kg": float(co2_from_fuel(f_conv - f_ars)),
        "ars_join_distance_nm": ars["join_nm"],
        "ars_timing_error_s": ars["timing_error_s"],
        "conflicts_involving_aborting": ars["conflicts"],
        "fallback_code": ars["fallback_code"],
        "fallback_rule": ars["fallback_rule"],
        "fallback_margin": ars["fallback_margin"],
        "fallback_unit": ars["fallback_unit"],
        "fallback_reason": ars["fallback_reason"],
        "ars_maneuver": ars["maneuver"],
        "ars_alternatives": ars["alternatives"],
    }
