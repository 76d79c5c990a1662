"""The Aircraft Reinjection System (ARS): put the aborting aircraft back into a gap of the flow.

Steps, as in the paper (section "Aircraft Reinjection System") and its prior work:

1. Gap search: the arrival flow ordered by its ideal (Dubins) ETA at the threshold; two
   consecutive aircraft (leader L, follower F) whose ETAs differ by at least 2 Ts. The
   paper says "greater than twice" but its generator makes gaps of exactly 2 Ts, where
   a ghost Ts behind L is exactly Ts ahead of F, so arsim accepts >= 2 Ts (to
   ``gap_tolerance_s``). Behind the last aircraft of the flow there is room too.
2. Ghost: an aircraft Ts behind L on L's reference. It must be at least T1 behind the
   aborting aircraft a1 (its ETA at the MAPt T1 or more after a1's missed approach) and
   past the search limit waypoint (default the IAF) when a1 aborts.
3. Three auxiliary waypoints, a rectangular circuit: W1 at the end of a climb-out on
   the runway track; W2 at the start of a downwind leg offset ``lateral_offset_m``
   (3 NM + 0.5 NM) from the approach course, reached on the downwind course after a
   crosswind leg; W3 the reinjection point on the approach path, reached on the
   approach course after the base leg. (Issue 5's sketch put W2 at the end of the
   downwind; with legs that turn then fly straight, the downwind would then converge
   on the final course from 2 R instead of lying at the offset.) Speeds: the
   procedure's missed-approach climb speed (Málaga 220 kt) to W1 and W2 and along the
   downwind, slowing at the end of the leg to reach the approach speed at W3. The
   along-path distance s of W3 is the one unknown: a1's
   arrival time at W3 grows with s and the ghost's falls, so the root of
   T_a1(s) - T_ghost(s) is unique and brentq finds it between the nearest allowed join
   (``min_join_distance_m`` from the threshold, 4 NM) and the search limit.
4. Separation: the predicted trajectories (a1's new reference against every other
   aircraft's) are checked with the separation monitor; a plan with a conflict is
   rejected. Both downwind sides are tried; the conflict-free one with the larger
   minimum distance to other traffic is kept. a1 counts as in trail (time-based rule)
   from the start of its turn onto final (base): on that tangent join it is never
   closer to its follower than the in-trail distance V Ts of the flow itself.

When no gap works, the conventional procedure is flown and the reason is given.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any, Literal

import numpy as np
from scipy.optimize import brentq

from arsim.airspace import Waypoint
from arsim.atc.missed_approach import (
    Clearance,
    ConventionalMissedApproach,
    MissedApproachContext,
)
from arsim.atc.separation import SeparationMinima, check_separation_arrays, pairwise_distances
from arsim.paths import ReferenceTrajectory
from arsim.units import NM

Side = Literal["left", "right"]
AUX_NAMES = ("ARS1", "ARS2", "ARS3")
HISTORY_S = 600
"""How far back before the missed approach the predicted separation check starts, s."""


@dataclass(frozen=True)
class ArsSettings:
    """Parameters of the ARS (defaults: the paper's T1, ICAO 3 NM plus a margin)."""

    t1_s: float = 240.0
    """No reinjection into a gap closer than T1 behind the aborting aircraft, s."""
    search_limit: str | None = None
    """Waypoint the gap must be past (default: the procedure's IAF)."""
    min_join_distance_m: float = 4.0 * NM
    """Nearest reinjection point to the threshold along the approach, m."""
    lateral_offset_m: float = 3.5 * NM
    """Downwind offset from the approach path, m (3 NM radar separation + 0.5 NM)."""
    climb_out_m: float = 1.5 * NM
    """Length of the climb-out on the runway track to W1, m."""
    climb_gradient: float = 0.07
    """Climb gradient the reference asks for after the MAPt (7 %, about 4 degrees)."""
    speed_mps: float | None = None
    """Speed on the climb-out and downwind, m/s (default: the FAP's approach speed)."""
    gap_tolerance_s: float = 1.0
    use_flow_end: bool = True
    """Also consider the room behind the last aircraft of the flow."""
    check_separation: bool = True


@dataclass(frozen=True)
class Gap:
    """Two consecutive arrivals at least 2 Ts apart, and the ghost placed Ts behind the leader."""

    leader: int
    follower: int | None
    time_difference_s: float
    aircraft_between: int
    ghost: ReferenceTrajectory

    def to_dict(self) -> dict[str, Any]:
        return {
            "leader": self.leader,
            "follower": self.follower,
            "time_difference_s": None
            if math.isinf(self.time_difference_s)
            else self.time_difference_s,
        }


@dataclass(frozen=True)
class Plan:
    """One reinjection: the three waypoints and a1's reference through them."""

    gap: Gap
    side: Side
    waypoints: tuple[Waypoint, Waypoint, Waypoint]
    reference: ReferenceTrajectory
    join_distance_m: float
    """Along-path distance of W3 on the approach, m."""
    distance_to_threshold_m: float
    predicted_arrival_s: float
    ghost_arrival_s: float
    min_horizontal_nm: float


@dataclass(frozen=True)
class TrailMetric:
    """Where a reinjected aircraft counts as in trail, and its distance to the threshold.

    On the straight climb-out (to W1) it is still ahead of its follower on the runway
    line: distance ``d0 - s`` (negative past the threshold). From the start of its turn
    onto final to W3 it is judged at the place of the ghost whose slot it takes (the
    ghost's distance to threshold at the time the aircraft's own reference is where the
    aircraft is): a joining aircraft's distance along its curved route is no measure of
    its place in the sequence. From W3 on, its own remaining distance.
    """

    reference: ReferenceTrajectory
    ghost: ReferenceTrajectory
    d0: float
    climb_end: float
    join_start: float
    join_end: float

    @classmethod
    def of(
        cls, reference: ReferenceTrajectory, ghost: ReferenceTrajectory, d0: float
    ) -> TrailMetric:
        s = reference.waypoint_distances
        return cls(reference, ghost, d0, float(s[0]), in_trail_from(reference), float(s[2]))

    def along(self, s: np.ndarray, t: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """In trail or not, and distance to threshold (m), at route distances s (m)."""
        del t  # the ghost is placed by the aircraft's own progress, not by the clock
        climbing = s < self.climb_end
        joining = (s >= self.join_start) & (s < self.join_end)
        own = np.where(climbing, self.d0 - s, self.reference.length - s)
        if np.any(joining):
            tau = self.reference.time_at_distance(s[joining])
            own[joining] = self.ghost.length - self.ghost.distance_at_time(tau)
        return climbing | (s >= self.join_start), own


def in_trail_from(reference: ReferenceTrajectory) -> float:
    """Distance along a reinjection reference where the turn onto final begins, m.

    The leg to W3 (the third) ends with the arc that puts the aircraft on the approach
    course; from its start the aircraft is judged in trail with the flow.
    """
    leg = reference.legs[2]
    return float(reference.waypoint_distances[2] - leg.segments[-1])


class AircraftReinjectionSystem:
    """ATC's ARS: a :class:`~arsim.atc.missed_approach.MissedApproachPolicy`."""

    name = "ars"

    def __init__(self, settings: ArsSettings | None = None):
        self.settings = settings or ArsSettings()
        self.fallback = ConventionalMissedApproach()

    # -- the policy ---------------------------------------------------------------------

    def clearance(self, ctx: MissedApproachContext) -> Clearance:
        """The reinjection clearance, or the conventional one with the reason ARS failed."""
        reasons: list[str] = []
        gaps = self.find_gaps(ctx)
        if not gaps:
            reasons.append("no gap of 2 Ts or more in the flow behind the aircraft")
        for gap in gaps:
            why = self._gap_unusable(ctx, gap)
            if why:
                reasons.append(f"gap behind aircraft {gap.leader}: {why}")
                continue
            plans: list[Plan] = []
            sides: tuple[Side, ...] = ("right", "left")
            for side in sides:
                outcome = self.plan(ctx, gap, side)
                if isinstance(outcome, Plan):
                    plans.append(outcome)
                else:
                    reasons.append(f"gap behind aircraft {gap.leader}, {side} downwind: {outcome}")
            if plans:
                best = max(plans, key=lambda p: p.min_horizontal_nm)
                return self._clearance(ctx, best)
        fallback = self.fallback.clearance(ctx)
        return Clearance(
            fallback.procedure,
            fallback.waypoints,
            {"fallback_reason": "; ".join(reasons) or "ARS found nothing to do"},
            climb_out_to=fallback.climb_out_to,
        )

    def _clearance(self, ctx: MissedApproachContext, plan: Plan) -> Clearance:
        w3 = plan.waypoints[2]
        details = {
            "gap": plan.gap.to_dict(),
            "aircraft_between": plan.gap.aircraft_between,
            "ghost_eta_s": plan.gap.ghost.eta_threshold,
            "side": plan.side,
            "waypoints": [
                {"name": w.name, "x_m": w.x, "y_m": w.y, "alt_m": w.z, "speed_mps": w.speed}
                for w in plan.waypoints
            ],
            "reinjection_point": {
                "name": w3.name,
                "x_m": w3.x,
                "y_m": w3.y,
                "alt_m": w3.z,
                "course_deg": math.degrees(w3.course) % 360.0,
                "distance_to_threshold_m": plan.distance_to_threshold_m,
            },
            "predicted_arrival_s": plan.predicted_arrival_s,
            "ghost_arrival_s": plan.ghost_arrival_s,
            "predicted_min_horizontal_nm": plan.min_horizontal_nm,
        }
        return Clearance(
            self.name,
            tuple(plan.reference.waypoints),
            details,
            climb_out_to=AUX_NAMES[0],
            reference=plan.reference,
            trail=TrailMetric.of(plan.reference, plan.gap.ghost, _remaining(ctx)),
            ghost=plan.gap.ghost,
        )

    # -- 1-2: gaps and the ghost --------------------------------------------------------

    def find_gaps(self, ctx: MissedApproachContext) -> list[Gap]:
        """Gaps of the flow behind the aborting aircraft, nearest first (no T1 check yet)."""
        ts, tol = ctx.spacing_s, self.settings.gap_tolerance_s
        flow = [
            (ref.eta_threshold, j)
            for j, ref in enumerate(ctx.flow)
            if ref is not None and j != ctx.aircraft and ref.eta_threshold > ctx.t
        ]
        flow.sort()
        gaps = []
        for n, (eta, j) in enumerate(flow):
            nxt = flow[n + 1] if n + 1 < len(flow) else None
            if nxt is None and not self.settings.use_flow_end:
                break
            diff = math.inf if nxt is None else nxt[0] - eta
            if diff >= 2.0 * ts - tol:
                leader = ctx.flow[j]
                assert leader is not None
                gaps.append(
                    Gap(j, None if nxt is None else nxt[1], diff, n + 1, leader.shifted(ts))
                )
        return gaps

    def _gap_unusable(self, ctx: MissedApproachContext, gap: Gap) -> str | None:
        mapt = ctx.procedure.mapt.name
        behind = gap.ghost.eta(mapt) - ctx.t
        if behind < self.settings.t1_s:
            return f"ghost only {behind:.0f} s behind, T1 is {self.settings.t1_s:.0f} s"
        limit = self._search_limit(ctx)
        if gap.ghost.eta(limit) > ctx.t:
            return f"ghost not yet past the search limit {limit}"
        return None

    def _search_limit(self, ctx: MissedApproachContext) -> str:
        return self.settings.search_limit or ctx.procedure.iaf.name

    # -- 3: the three waypoints ---------------------------------------------------------

    def plan(self, ctx: MissedApproachContext, gap: Gap, side: Side) -> Plan | str:
        """The reinjection into ``gap`` with a downwind on ``side``, or why there is none."""
        approach = gap.ghost
        s_min = approach.length - self.settings.min_join_distance_m
        names = [w.name for w in approach.waypoints]
        # Join where the flow is in trail (from the procedure's in-trail fix) and not
        # upstream of the search limit.
        s_max = max(
            float(approach.waypoint_distances[names.index(self._search_limit(ctx))]),
            float(approach.waypoint_distances[names.index(ctx.procedure.in_trail_from.name)]),
        )
        if not s_min > s_max:
            return "the in-trail fix is closer to the threshold than the nearest join"

        def mismatch(s: float) -> float:
            ref = self._reference(ctx, approach, s, side)
            return ref.eta(AUX_NAMES[2]) - float(approach.time_at_distance(s))

        near, far = mismatch(s_min), mismatch(s_max)
        if near > 0.0:
            return f"too close: even the nearest join is reached {near:.0f} s after the ghost"
        if far < 0.0:
            return f"too far: even the search limit is reached {-far:.0f} s before the ghost"
        s3 = float(brentq(mismatch, s_max, s_min, xtol=0.05))
        ref = self._reference(ctx, approach, s3, side)
        w = tuple(ref.waypoints[:3])
        min_nm = self._separation(ctx, gap, ref)
        if isinstance(min_nm, str):
            return min_nm
        return Plan(
            gap=gap,
            side=side,
            waypoints=(w[0], w[1], w[2]),
            reference=ref,
            join_distance_m=s3,
            distance_to_threshold_m=approach.length - s3,
            predicted_arrival_s=ref.eta(AUX_NAMES[2]),
            ghost_arrival_s=float(approach.time_at_distance(s3)),
            min_horizontal_nm=min_nm,
        )

    def _reference(
        self, ctx: MissedApproachContext, approach: ReferenceTrajectory, s3: float, side: Side
    ) -> ReferenceTrajectory:
        """a1's reference through W1, W2, W3, joining the approach at distance s3.

        A rectangular circuit: climb-out on the runway track to W1; crosswind turn onto
        W2, the start of a downwind leg offset ``lateral_offset_m`` from the approach
        course (W2 carries the downwind course, so the leg is turn-straight-turn and the
        whole downwind lies at that offset); downwind, then base and the turn to final
        onto W3, which carries the approach course.
        """
        st = approach.state_at_distance(s3)
        x3, y3, z3, h3 = float(st.x), float(st.y), float(st.alt), float(st.heading)
        normal = (1.0 if side == "right" else -1.0) * self.settings.lateral_offset_m
        procedure = ctx.procedure
        speed = self.settings.speed_mps or procedure.missed_approach.climb_out_end.speed
        track = procedure.runway.track
        x0, y0, _ = ctx.pose
        d1 = self.settings.climb_out_m
        x1, y1 = x0 + d1 * math.sin(track), y0 + d1 * math.cos(track)
        z1 = max(ctx.alt, min(z3, ctx.alt + self.settings.climb_gradient * d1))
        downwind = (h3 + math.pi) % (2.0 * math.pi)
        w1 = Waypoint(AUX_NAMES[0], x1, y1, z1, speed, course=track)
        w2 = Waypoint(
            AUX_NAMES[1],
            x1 + normal * math.cos(h3),
            y1 - normal * math.sin(h3),
            max(z3, z1),
            speed,
            course=downwind,
        )
        w3 = Waypoint(AUX_NAMES[2], x3, y3, z3, float(st.ground_speed), course=h3)
        rest = [
            wp
            for wp, s in zip(approach.waypoints, approach.waypoint_distances, strict=True)
            if s > s3 + 1.0
        ]
        return ReferenceTrajectory(
            [w1, w2, w3, *rest],
            ctx.pose,
            start_alt=ctx.alt,
            start_speed=ctx.speed,
            t0=ctx.t,
            arrive_at_speed=(AUX_NAMES[2],),
        )

    # -- 4: separation of the predicted trajectories ------------------------------------

    def _separation(
        self, ctx: MissedApproachContext, gap: Gap, ref: ReferenceTrajectory
    ) -> float | str:
        """Minimum horizontal distance (NM) of the plan to other traffic, or its conflict.

        The ideal trajectories of everyone from ``HISTORY_S`` before the missed approach
        (so the time-based rule has each leader's history) to a1's landing; a1 before the
        missed approach on its old reference, after it on the plan.
        """
        if not self.settings.check_separation:
            return math.nan
        t = np.arange(math.ceil(ctx.t) - HISTORY_S, math.floor(ref.t_end) + 1.0)
        trail_fix = ctx.procedure.in_trail_from.name
        rows: list[tuple[np.ndarray, ...]] = []
        for j, traj in enumerate(ctx.flow):
            if traj is None:
                continue
            tt = t[(t >= traj.t0) & (t <= traj.t_end)]
            if j == ctx.aircraft:
                tt = tt[tt < ctx.t]
            if tt.size == 0:
                continue
            names = [w.name for w in traj.waypoints]
            start = (
                float(traj.waypoint_distances[names.index(trail_fix)])
                if trail_fix in names
                else math.inf
            )
            st = traj.state_at(tt)
            rows.append(
                (
                    tt,
                    np.full(tt.size, j),
                    st.x,
                    st.y,
                    st.alt,
                    st.distance >= start,
                    traj.length - st.distance,
                    st.ground_speed,
                )
            )
        tt = t[t >= ctx.t]
        st = ref.state_at(tt)
        trail = TrailMetric.of(ref, gap.ghost, _remaining(ctx))
        on, dist = trail.along(st.distance, tt)
        rows.append(
            (tt, np.full(tt.size, ctx.aircraft), st.x, st.y, st.alt, on, dist, st.ground_speed)
        )
        cols = [np.concatenate(c) for c in zip(*rows, strict=True)]
        report = check_separation_arrays(
            cols[0],
            cols[1],
            cols[2],
            cols[3],
            cols[4],
            on_final=cols[5],
            dist_to_threshold_m=cols[6],
            speed_mps=cols[7],
            minima=SeparationMinima(time_s=ctx.spacing_s),
        )
        mine = report.involving(ctx.aircraft)
        mine = mine[mine.t_end_s >= ctx.t]
        if len(mine):
            c = mine.iloc[0]
            other = c.aircraft_b if c.aircraft_a == ctx.aircraft else c.aircraft_a
            return f"predicted {c.rule} conflict with aircraft {other} at t = {c.t_start_s:.0f} s"
        # Safety margin of the plan: closest horizontal approach to any other aircraft at
        # the same time while not both in trail.
        ids, in_trail = cols[1], cols[5]
        after = cols[0] >= ctx.t
        pairs = pairwise_distances(
            cols[0][after], ids[after], cols[2][after], cols[3][after], cols[4][after]
        )
        mine_rows, both = ids[after] == ctx.aircraft, in_trail[after]
        involve = (mine_rows[pairs.i] | mine_rows[pairs.j]) & ~(both[pairs.i] & both[pairs.j])
        if not np.any(involve):
            return math.inf
        return float(pairs.horizontal_m[involve].min() / NM)


def _remaining(ctx: MissedApproachContext) -> float:
    """The aborting aircraft's distance to the threshold on its approach when it aborts, m."""
    old = ctx.flow[ctx.aircraft]
    return old.length - float(old.distance_at_time(ctx.t)) if old is not None else 0.0
