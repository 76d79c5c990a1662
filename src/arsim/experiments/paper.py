"""The paper's study: conventional against ARS for every spacing Ts and distance k to the gap.

For each (Ts, k) two runs of the same flow (the gap k aircraft behind the aborting one):
the conventional missed approach, and ARS restricted to that gap (the room behind the
last aircraft is not offered, so ARS either takes the designated gap or is reported
infeasible with its reason). Time and fuel are measured MAPt to MAPt, as in the paper.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from concurrent.futures import ProcessPoolExecutor
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Any

import pandas as pd

from arsim.airspace import Procedure, load_procedure
from arsim.atc.ars import AircraftReinjectionSystem, ArsSettings
from arsim.performance import PerformanceModel, co2_from_fuel, load_performance
from arsim.sim import Batch, Scenario, Simulation, SimulationResult, summarize
from arsim.units import NM

EXAMPLE = (90.0, 4)
"""The paper's worked example: Ts = 90 s, 4 aircraft between the aborting one and the gap."""

COLUMNS = [
    "spacing_s", "aircraft_to_gap", "ars_feasible", "conventional_time_s", "ars_time_s",
    "time_saving", "conventional_fuel_kg", "ars_fuel_kg", "fuel_saving", "fuel_saved_kg",
    "co2_saved_kg", "ars_join_distance_nm", "ars_timing_error_s", "conflicts_involving_aborting",
    "fallback_reason",
]  # fmt: skip


@dataclass(frozen=True)
class PaperStudy:
    """The grid of the paper's evaluation and the model it runs with."""

    spacings: tuple[float, ...] = (60.0, 90.0, 120.0, 150.0, 180.0)
    max_aircraft_to_gap: int = 8
    aircraft: str = "A320"
    performance: str = "bada3"
    bada_dir: Path | None = None
    procedure: str = "lemg-rwy13"
    dt_s: float = 1.0
    t1_s: float = 240.0
    ars: ArsSettings = field(default_factory=lambda: ArsSettings(use_flow_end=False))

    def cases(self) -> list[tuple[float, int]]:
        """(Ts, k) of every case, k from 1 (the gap right behind the next aircraft)."""
        return [(ts, k) for ts in self.spacings for k in range(1, self.max_aircraft_to_gap + 1)]

    def scenario(self, spacing_s: float, k: int, missed_approach: str) -> Scenario:
        return Scenario(
            procedure=self.procedure, spacing_s=spacing_s, aircraft_to_gap=k,
            missed_approach=missed_approach, aircraft=self.aircraft,  # type: ignore[arg-type]
            performance=self.performance, bada_dir=self.bada_dir, dt_s=self.dt_s, t1_s=self.t1_s,
        )  # fmt: skip

    def simulation(
        self,
        spacing_s: float,
        k: int,
        missed_approach: str,
        *,
        stop_on_fallback: bool = False,
        performance: PerformanceModel | None = None,
        procedure: Procedure | None = None,
    ) -> Simulation:
        """One run, ready to fly alone or in a batch; an ARS run with ``stop_on_fallback``
        stops when ATC falls back to the chart (only what it decided matters then)."""
        sc = self.scenario(spacing_s, k, missed_approach)
        policy = None
        if missed_approach == "ars":
            policy = AircraftReinjectionSystem(replace(self.ars, t1_s=self.t1_s))
        return Simulation(
            sc,
            policy=policy,
            performance=performance,
            procedure=procedure,
            until=_fell_back if stop_on_fallback else None,
        )

    def simulate(
        self, spacing_s: float, k: int, missed_approach: str, *, stop_on_fallback: bool = False
    ) -> SimulationResult:
        """One run, flown alone."""
        return self.simulation(
            spacing_s, k, missed_approach, stop_on_fallback=stop_on_fallback
        ).run()


def _fell_back(result: SimulationResult) -> bool:
    return result.clearance is not None and result.clearance.procedure != "ars"


@dataclass(frozen=True)
class Example:
    """The worked example's two runs, for the figures."""

    conventional: SimulationResult
    ars: SimulationResult


def conventional_outcome(result: SimulationResult) -> dict[str, Any]:
    """The conventional missed approach of a run, MAPt to MAPt (time s, fuel kg).

    The study flies it once per Ts (with k = the example's): the aborting aircraft's
    conventional maneuver does not interact with the flow behind it, so it is the same
    for every k (the tests check this).
    """
    s = summarize(result)
    return {"time_s": s["mapt_to_mapt_s"], "fuel_kg": s["mapt_to_mapt_fuel_kg"]}


def ars_outcome(result: SimulationResult) -> dict[str, Any]:
    """ARS into the gap k aircraft behind, MAPt to MAPt, or why it is not feasible."""
    k = result.scenario.aircraft_to_gap
    if _fell_back(result):
        reason = result.clearance.details.get("fallback_reason") if result.clearance else None
        return {
            "feasible": False, "time_s": math.nan, "fuel_kg": math.nan, "join_nm": math.nan,
            "timing_error_s": math.nan, "conflicts": 0, "fallback_reason": reason,
        }  # fmt: skip
    s = summarize(result)
    rein = s.get("reinjection")
    a1 = result.scenario.missed_index
    feasible = rein is not None and rein.get("aircraft_between") == k
    return {
        "feasible": feasible,
        "time_s": s["mapt_to_mapt_s"] if feasible else math.nan,
        "fuel_kg": s["mapt_to_mapt_fuel_kg"] if feasible else math.nan,
        "join_nm": rein["reinjection_point"]["distance_to_threshold_m"] / NM
        if rein is not None and feasible
        else math.nan,
        "timing_error_s": rein["timing_error_s"] if rein is not None and feasible else math.nan,
        "conflicts": sum(
            a1 in (c["aircraft_a"], c["aircraft_b"]) for c in s["separation"]["conflicts"]
        ),
        "fallback_reason": None if feasible else (s.get("fallback_reason") or "another gap"),
    }


def case_row(spacing_s: float, k: int, conv: dict[str, Any], ars: dict[str, Any]) -> dict[str, Any]:
    """The table row of one (Ts, k): savings are fractions of the conventional figures."""
    t_conv, f_conv, t_ars, f_ars = conv["time_s"], conv["fuel_kg"], ars["time_s"], ars["fuel_kg"]
    return {
        "spacing_s": spacing_s,
        "aircraft_to_gap": k,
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
        "fallback_reason": ars["fallback_reason"],
    }


Run = tuple[float, int | None]
"""One run of the study: (Ts, k) of an ARS run, (Ts, None) of the conventional one."""


def _fly(study: PaperStudy, runs: list[Run]) -> list[SimulationResult]:
    """The runs, flown together in one batch (one performance model, one procedure)."""
    performance = load_performance(study.performance, study.aircraft, study.bada_dir)
    procedure = load_procedure(study.procedure)
    sims = [
        study.simulation(ts, EXAMPLE[1], "conventional", performance=performance,
                         procedure=procedure)
        if k is None
        else study.simulation(ts, k, "ars", stop_on_fallback=True, performance=performance,
                              procedure=procedure)
        for ts, k in runs
    ]  # fmt: skip
    return Batch(sims).run()


def _outcomes(study: PaperStudy, runs: list[Run]) -> list[dict[str, Any]]:
    """What the study keeps of each run (what crosses a process boundary)."""
    return [
        conventional_outcome(res) if k is None else ars_outcome(res)
        for (_, k), res in zip(runs, _fly(study, runs), strict=True)
    ]


def run_study(
    study: PaperStudy,
    jobs: int = 1,
    progress: Callable[[int, int], None] | None = None,
) -> tuple[pd.DataFrame, Example]:
    """Every case of the study, on ``jobs`` processes; the table and the worked example.

    The runs are dealt out into ``jobs`` batches (:class:`~arsim.sim.Batch`); this
    process flies the first, with the worked example's two runs (Ts = 90 s, k = 4),
    whose trajectories the figures need; the others go to a pool of processes and send
    back only their outcomes. ``progress(runs done, total)`` as batches finish.
    """
    cases = study.cases()
    runs: list[Run] = [(ts, None) for ts in study.spacings] + list(cases)
    example_runs: list[Run] = [(EXAMPLE[0], None), EXAMPLE]
    shares = [runs[i::jobs] for i in range(max(jobs, 1))]
    away = [share for share in shares[1:] if share]
    here = [r for r in shares[0] if r not in example_runs] + example_runs
    total = len(runs) + sum(r not in runs for r in example_runs)
    outcomes: dict[Run, dict[str, Any]] = {}
    pool = ProcessPoolExecutor(max_workers=jobs - 1) if jobs > 1 else None
    try:
        futures = (
            [pool.submit(_outcomes, study, share) for share in shares[1:] if share] if pool else []
        )
        results = _fly(study, here)
        for run, res in zip(here, results, strict=True):
            outcomes[run] = conventional_outcome(res) if run[1] is None else ars_outcome(res)
        done = len(here)
        if progress:
            progress(done, total)
        for future, share in zip(futures, away, strict=True):
            outcomes.update(zip(share, future.result(), strict=True))
            done += len(share)
            if progress:
                progress(done, total)
    finally:
        if pool is not None:
            pool.shutdown(cancel_futures=True)
    rows = [case_row(ts, k, outcomes[(ts, None)], outcomes[(ts, k)]) for ts, k in cases]
    example = Example(results[here.index(example_runs[0])], results[here.index(example_runs[1])])
    return pd.DataFrame(rows, columns=COLUMNS), example
