"""Where a reinjected aircraft counts as in trail with the flow, and its place in it."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from arsim.atc.ars.maneuver import Maneuver, join_index
from arsim.paths import ReferenceTrajectory


@dataclass(frozen=True)
class TrailMetric:
    """In trail or not, and the distance to the threshold the separation rule uses.

    On the straight climb-out (to W1) the aircraft is still ahead of its follower on the
    runway line: distance ``d0 - s`` (negative past the threshold). From where its
    maneuver merges with the flow (the turn onto final, or the intercept leg) to the join
    it is judged at the place of the ghost whose slot it takes (the ghost's distance to
    threshold at the time the aircraft's own reference is where the aircraft is): a
    joining aircraft's distance along its curved route is no measure of its place in the
    sequence. From the join on, its own remaining distance.
    """

    reference: ReferenceTrajectory
    ghost: ReferenceTrajectory
    d0: float
    climb_end: float
    join_start: float
    join_end: float

    @classmethod
    def of(
        cls,
        reference: ReferenceTrajectory,
        ghost: ReferenceTrajectory,
        d0: float,
        maneuver: Maneuver,
    ) -> TrailMetric:
        s = reference.waypoint_distances
        return cls(
            reference,
            ghost,
            d0,
            float(s[0]),
            maneuver.in_trail_from(reference),
            float(s[join_index(reference)]),
        )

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
