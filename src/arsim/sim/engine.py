"""The time-stepping engine: the arrival flow flown by flyable aircraft, ATC on events.

Fixed step ``dt`` (1 s, the paper's, or a divisor of it); every aircraft advances at once
(:class:`~arsim.flight.Fleet`); events are found with array comparisons and handled one
by one (they are rare): an aircraft passing a waypoint, the aborting aircraft reaching
the MAPt (ATC gives it a clearance and the engine builds its new reference), an aircraft
landing (passing the threshold). Records are taken at 1 Hz after each whole second.
No global state: everything lives in the :class:`Simulation` object.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np

from arsim.airspace import Procedure, load_procedure
from arsim.atc.ars import AUX_NAMES, AircraftReinjectionSystem, ArsSettings
from arsim.atc.missed_approach import (
    Clearance,
    ConventionalMissedApproach,
    MissedApproachContext,
    MissedApproachPolicy,
    TrailRule,
)
from arsim.errors import ArsimUserError
from arsim.flight import Fleet, FlightLimits, RouteTable
from arsim.paths import ReferenceTrajectory
from arsim.performance import PerformanceModel, load_performance
from arsim.sim.records import RecordBuffer
from arsim.sim.scenario import Scenario
from arsim.sim.traffic import ArrivalFlow, arrival_flow

APPROACH, MISSED_APPROACH, REINJECTION = 0, 1, 2
PHASE_NAMES = {APPROACH: "approach", MISSED_APPROACH: "missed_approach", REINJECTION: "reinjection"}


class SimulationError(RuntimeError):
    """The simulation could not produce a valid result (NaN state, an aircraft never lands)."""


@dataclass(frozen=True)
class Event:
    """Something that happened to one aircraft at time t_s (interpolated within the step)."""

    t_s: float
    aircraft: int
    kind: str
    """``waypoint``, ``missed_approach``, ``landed``."""
    name: str
    fuel_kg: float


@dataclass
class SimulationResult:
    """What a run produced: records, events, and the missed approach measured MAPt to MAPt."""

    scenario: Scenario
    procedure: Procedure
    performance: PerformanceModel
    flow: ArrivalFlow
    records: RecordBuffer
    events: list[Event]
    references: list[ReferenceTrajectory | None]
    clearance: Clearance | None = None
    missed_at: tuple[float, float] | None = None
    """(t_s, fuel_kg) of the aborting aircraft at its first passage over the MAPt."""
    back_at: tuple[float, float] | None = None
    """(t_s, fuel_kg) at its second passage over the MAPt."""
    landed: dict[int, float] = field(default_factory=dict)
    reinjected_at: float | None = None
    """ARS: time the aborting aircraft flew over the reinjection point, s."""


class Simulation:
    """One scenario on one procedure with one performance model."""

    def __init__(
        self,
        scenario: Scenario,
        *,
        procedure: Procedure | None = None,
        performance: PerformanceModel | None = None,
        policy: MissedApproachPolicy | None = None,
        limits: FlightLimits | None = None,
    ):
        self.scenario = sc = scenario
        self.procedure = procedure or load_procedure(sc.procedure)
        self.performance = performance or load_performance(sc.performance, sc.aircraft, sc.bada_dir)
        c = self.performance.coefficients
        self.mass = c.reference_mass if sc.mass_kg is None else sc.mass_kg
        if not c.min_mass <= self.mass <= c.max_mass:
            raise ArsimUserError(
                f"{self.mass:g} kg is outside the {c.aircraft} envelope "
                f"{c.min_mass:.0f}-{c.max_mass:.0f} kg",
                field="--mass-kg",
            )
        self.policy = policy or (
            AircraftReinjectionSystem(ArsSettings(t1_s=sc.t1_s))
            if sc.missed_approach == "ars"
            else ConventionalMissedApproach()
        )
        self.flow = arrival_flow(sc.n_aircraft, sc.spacing_s, gap_after=sc.gap_leader)
        self.routes = RouteTable()
        approach = self.procedure.approach_from(self.procedure.entry.name, include_mapt=True)
        self.approach = ReferenceTrajectory(approach)
        self.approach_route = self.routes.add(self.approach)
        self.fleet = Fleet(
            sc.n_aircraft,
            self.performance,
            self.routes,
            limits=limits or FlightLimits(),
            constant_mass=sc.constant_mass,
            delta_temp=sc.delta_temp_k,
        )
        n = sc.n_aircraft
        self.phase = np.zeros(n, dtype=np.int8)
        self.next_wp = np.zeros(n, dtype=np.intp)
        self.wp_end = np.zeros(n, dtype=np.intp)
        self.final_start = np.full(n, math.inf)
        """Along-route distance from which each aircraft is in trail on final, m."""
        self.climb_end = np.zeros(n)
        """Along-route distance where a missed approach's straight climb-out ends, m."""
        self.climb_d0 = np.zeros(n)
        """Distance to threshold where that climb-out began (runs on negative), m."""
        self.trail_rules: dict[int, TrailRule] = {}
        """Aircraft whose place in the sequence their clearance defines (ARS)."""
        self._t = 0.0
        self.references: list[ReferenceTrajectory | None] = [
            self.approach.shifted(t) for t in self.flow.entry_times
        ]

    # -- routes -------------------------------------------------------------------------

    def _give_route(self, i: int, route: int) -> None:
        """Aircraft i follows ``route`` from its start; watch that route's waypoints.

        It counts as in trail on final from the procedure's in-trail fix, if the route
        passes it (a clearance's own trail rule, ARS's, takes over in the records).
        """
        self.fleet.assign(i, route)
        first, end = self.routes.waypoint_range(route)
        self.next_wp[i], self.wp_end[i] = first, end
        self.climb_end[i] = 0.0
        self.final_start[i] = self._waypoint_distance(route, self.procedure.in_trail_from.name)

    def _waypoint_distance(self, route: int, name: str) -> float:
        """Along-route distance of the last waypoint ``name`` of ``route``, m (inf if none)."""
        first, end = self.routes.waypoint_range(route)
        names = self.routes.wp_name[first:end]
        if name not in names:
            return math.inf
        return float(self.routes.wp_s[first + len(names) - 1 - names[::-1].index(name)])

    def _spawn(self, i: int) -> None:
        self.fleet.spawn(i, self.approach_route, self.mass)
        self._give_route(i, self.approach_route)
        self.next_wp[i] += 1  # the entry fix: it is where the aircraft appears

    # -- the run ------------------------------------------------------------------------

    def run(
        self,
        progress: Callable[[int, int], None] | None = None,
        until: Callable[[SimulationResult], bool] | None = None,
    ) -> SimulationResult:
        """Fly until every aircraft has landed; ``progress(landed, total)`` after each landing.

        ``until(result)``, checked after every step, stops the run early: the result is
        then partial (a study that only needs to know what ATC decided stops there).
        """
        sc, fleet = self.scenario, self.fleet
        dt = sc.dt_s
        per_record = round(1.0 / dt)
        records = RecordBuffer()
        result = SimulationResult(
            sc, self.procedure, self.performance, self.flow, records, [], self.references
        )
        entry = self.flow.entry_times
        spawned = np.zeros(sc.n_aircraft, dtype=bool)
        t_limit = float(entry[-1]) + 3.0 * self.approach.duration + 7200.0
        step = 0
        while True:
            t = step * dt
            for i in np.flatnonzero(~spawned & (entry <= t + 1e-9)):
                self._spawn(int(i))
                spawned[i] = True
                result.events.append(Event(t, int(i), "waypoint", self.procedure.entry.name, 0.0))
            s_before, fuel_before = fleet.progress(), fleet.fuel.copy()
            fleet.step(dt)
            step += 1
            t = self._t = step * dt
            self._check_finite(t)
            self._events(result, s_before, fuel_before, t, dt, progress)
            if step % per_record == 0:
                records.append(
                    t,
                    fleet,
                    self.phase,
                    self.routes,
                    self.final_start,
                    self.climb_end,
                    self.climb_d0,
                    self.trail_rules,
                )
            if (spawned.all() and not fleet.active.any()) or (until is not None and until(result)):
                return result
            if t > t_limit:
                airborne = ", ".join(str(i) for i in np.flatnonzero(fleet.active))
                raise SimulationError(f"aircraft {airborne} still airborne at t = {t:.0f} s")

    def _check_finite(self, t: float) -> None:
        f = self.fleet
        bad = f.active & ~(
            np.isfinite(f.x)
            & np.isfinite(f.y)
            & np.isfinite(f.alt)
            & np.isfinite(f.fuel)
            & (f.gs > 0)
        )
        if bad.any():
            i = int(np.flatnonzero(bad)[0])
            raise SimulationError(f"aircraft {i}: non-physical state at t = {t:.1f} s")

    def _events(
        self,
        result: SimulationResult,
        s_before: np.ndarray,
        fuel_before: np.ndarray,
        t: float,
        dt: float,
        progress: Callable[[int, int], None] | None,
    ) -> None:
        """Waypoints passed during the step that ended at t, in time order per aircraft."""
        f, routes = self.fleet, self.routes
        while True:
            watching = f.active & (self.next_wp < self.wp_end)
            target = routes.wp_s[np.minimum(self.next_wp, len(routes.wp_s) - 1)]
            s_after = f.progress()
            hit = np.flatnonzero(watching & (s_after >= target))
            if hit.size == 0:
                return
            for hit_i in hit:
                i = int(hit_i)
                w = int(self.next_wp[i])
                span = s_after[i] - s_before[i]
                frac = 1.0 if span <= 0 else float(np.clip((target[i] - s_before[i]) / span, 0, 1))
                t_cross = t - dt + frac * dt
                fuel = float(fuel_before[i] + frac * (f.fuel[i] - fuel_before[i]))
                self.next_wp[i] += 1
                self._passed(result, i, routes.wp_name[w], t_cross, fuel, w == self.wp_end[i] - 1)
                if not f.active[i] and progress is not None:
                    progress(len(result.landed), self.scenario.n_aircraft)

    def _passed(
        self, result: SimulationResult, i: int, name: str, t: float, fuel: float, last: bool
    ) -> None:
        sc, mapt = self.scenario, self.procedure.mapt.name
        result.events.append(Event(t, i, "waypoint", name, fuel))
        if (
            name == mapt
            and self.phase[i] == APPROACH
            and i == sc.missed_index
            and (sc.missed_approach != "none")
        ):
            result.missed_at = (t, fuel)
            result.events.append(Event(t, i, "missed_approach", name, fuel))
            self._missed_approach(result, i)
        elif name == mapt and self.phase[i] != APPROACH and result.back_at is None:
            result.back_at = (t, fuel)
        elif name == AUX_NAMES[2] and self.phase[i] == REINJECTION:
            result.reinjected_at = t
        elif last:
            result.landed[i] = t
            result.events.append(Event(t, i, "landed", name, fuel))
            self.fleet.active[i] = False
            self.references[i] = None
            self.trail_rules.pop(i, None)

    def _missed_approach(self, result: SimulationResult, i: int) -> None:
        """ATC's clearance for aircraft i, flown from where it is at the end of this step."""
        f = self.fleet
        t = self._t
        pose = (float(f.x[i]), float(f.y[i]), float(f.heading[i]))
        ctx = MissedApproachContext(
            self.procedure,
            t,
            i,
            pose,
            float(f.alt[i]),
            float(f.gs[i]),
            tuple(self.references),
            self.scenario.spacing_s,
        )
        clearance = self.policy.clearance(ctx)
        result.clearance = clearance
        reference = clearance.reference or ReferenceTrajectory(
            clearance.waypoints, pose, start_alt=float(f.alt[i]), start_speed=float(f.gs[i]), t0=t
        )
        self.references[i] = reference
        remaining = float(self.routes.s_end[f.last_piece[i]] - f.progress()[i])
        route = self.routes.add(reference)
        self._give_route(i, route)
        if clearance.climb_out_to is not None:
            self.climb_end[i] = self._waypoint_distance(route, clearance.climb_out_to)
            self.climb_d0[i] = remaining
        if clearance.trail is not None:
            self.trail_rules[i] = clearance.trail
        self.phase[i] = REINJECTION if clearance.procedure == "ars" else MISSED_APPROACH
