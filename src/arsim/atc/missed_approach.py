"""What ATC tells an aircraft that aborts its landing at the MAPt.

ATC reads the traffic and the procedure and hands out waypoint sequences; it never
integrates dynamics (the engine builds the reference trajectory and the aircraft flies it).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Any, Literal, Protocol

import numpy as np
import numpy.typing as npt

from arsim.airspace import Procedure, Waypoint
from arsim.atc.decision import Infeasible
from arsim.paths import ReferenceTrajectory
from arsim.performance import PerformanceModel


@dataclass(frozen=True)
class MissedApproachContext:
    """What ATC knows when an aircraft declares a missed approach at the MAPt.

    pose (x, y, heading: m, m, rad), alt (m) and speed (m/s, horizontal) of the aborting
    aircraft at time t (s); ``flow`` the ideal trajectories ATC predicts the other
    arrivals with (index = aircraft id; None for one that has landed or is not in the
    flow); ``spacing_s`` the flow's spacing Ts.
    """

    procedure: Procedure
    t: float
    aircraft: int
    pose: tuple[float, float, float]
    alt: float
    speed: float
    flow: Sequence[ReferenceTrajectory | None]
    spacing_s: float
    performance: PerformanceModel | None = None
    mass_kg: float = math.nan
    delta_temp_k: float = 0.0


class TrailRule(Protocol):
    """Where an aircraft on a cleared route counts as in trail, and its distance to go."""

    def along(
        self, s: npt.NDArray[np.float64], t: npt.NDArray[np.float64]
    ) -> tuple[npt.NDArray[np.bool_], npt.NDArray[np.float64]]:
        """In trail or not, and distance to threshold (m), at route distances s at times t."""
        ...


@dataclass(frozen=True)
class Clearance:
    """Waypoints to fly from the aircraft's present position, and what they are for."""

    procedure: str
    """``conventional`` or ``ars``."""
    waypoints: tuple[Waypoint, ...]
    details: dict[str, Any] = field(default_factory=dict)
    """What the controller worked out (for ARS: gap, ghost, reinjection point)."""
    climb_out_to: str | None = None
    """Waypoint ending the straight climb-out on the runway track: until there the
    aircraft is still in trail ahead of its follower, its distance to the threshold
    running on (negative) along the runway line."""
    ghost: ReferenceTrajectory | None = None
    """ARS: the ghost aircraft whose slot the aircraft takes."""
    reference: ReferenceTrajectory | None = None
    """The reference ATC predicted with, when it built one (the engine then flies it)."""
    trail: TrailRule | None = None
    """How the separation monitor places the aircraft in the sequence (None: as any
    arrival, with the climb-out and in-trail fields above)."""
    phase: Literal["missed_approach", "reinjection"] = "missed_approach"
    """What the aircraft flies: a missed approach (back to the approach), or a
    reinjection into the flow (the engine records it in that phase)."""
    join_fix: str | None = None
    """Reinjection: the waypoint where the aircraft joins the flow (its timing is kept)."""
    fallback: Infeasible | None = None
    """Why a reinjection was not possible, when this clearance replaces one."""


class MissedApproachPolicy(Protocol):
    """How ATC handles a missed approach: the clearance for the aborting aircraft."""

    name: str

    def clearance(self, ctx: MissedApproachContext) -> Clearance: ...


class ConventionalMissedApproach:
    """The charted procedure: climb-out on runway track, XILVI, hold, TOLSU, approach again."""

    name = "conventional"

    def clearance(self, ctx: MissedApproachContext) -> Clearance:
        """The whole conventional missed approach from the MAPt back to the threshold."""
        waypoints = ctx.procedure.conventional_missed_approach(include_mapt=True)
        return Clearance(self.name, tuple(waypoints), climb_out_to=waypoints[0].name)
