"""Holding pattern: a standard racetrack whose inbound leg ends at the holding fix.

Geometry (x east, y north, metres; courses in radians clockwise from north): from the
fix F on the inbound course, a 180-degree turn (right turns by default) to the abeam
point A, 2R to the turn side of F; the outbound leg, flown for the leg time at the
holding speed, to O; a 180-degree turn to the start of the inbound leg I = F - L u
(u the unit vector of the inbound course, L the leg length); the inbound leg back to F.
The outbound timing starts abeam the fix, as ICAO's still-air racetrack.

As waypoints a turn-then-straight follower can fly, one circuit is A, O, I, F: A and I
lie exactly on the turn circle of radius R entered at F and O, so a follower with that
radius flies pure half circles there and straight legs to O and F. The turn radius is
the ICAO rule: bank 25 degrees or a rate-one turn (3 deg/s), whichever needs less bank.
No entry procedure is modelled: an aircraft arriving at F off the inbound course flies
its first circuit from whatever heading it has (a direct entry).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace
from typing import Literal

import numpy as np

from arsim.airspace.frame import LocalFrame
from arsim.airspace.waypoint import Waypoint
from arsim.units import G0

Turn = Literal["right", "left"]


def holding_turn_radius(
    speed: float, bank: float = math.radians(25.0), turn_rate: float = math.radians(3.0)
) -> float:
    """Turn radius in m at ``speed`` m/s: the larger of V^2/(g tan bank) and V/turn_rate."""
    return max(speed**2 / (G0 * math.tan(bank)), speed / turn_rate)


@dataclass(frozen=True)
class Holding:
    """A racetrack holding at ``fix``; SI units, courses in radians clockwise from north.

    ``speed`` (m/s) and ``altitude`` (m MSL) are those flown in the holding; ``turns`` is
    the number of complete circuits flown before leaving the fix (0: no holding).
    """

    fix: Waypoint
    inbound_course: float
    turn: Turn = "right"
    leg_time: float = 60.0
    turns: int = 1
    speed: float = math.nan
    altitude: float = math.nan
    radius: float = math.nan
    frame: LocalFrame | None = None

    def __post_init__(self) -> None:
        if math.isnan(self.speed):
            object.__setattr__(self, "speed", self.fix.speed)
        if math.isnan(self.altitude):
            object.__setattr__(self, "altitude", self.fix.z)
        if math.isnan(self.radius):
            object.__setattr__(self, "radius", holding_turn_radius(self.speed))

    @property
    def outbound_course(self) -> float:
        """Course of the outbound leg, radians in [0, 2 pi)."""
        return (self.inbound_course + math.pi) % (2.0 * math.pi)

    @property
    def leg_length(self) -> float:
        """Length of each straight leg, m (holding speed times leg time)."""
        return self.speed * self.leg_time

    @property
    def circuit_length(self) -> float:
        """Length of one circuit, m: two straight legs and two half circles."""
        return 2.0 * self.leg_length + 2.0 * math.pi * self.radius

    @property
    def circuit_time(self) -> float:
        """Duration of one circuit at the holding speed, s."""
        return self.circuit_length / self.speed

    def _axes(self) -> tuple[np.ndarray, np.ndarray]:
        c = self.inbound_course
        u = np.array([math.sin(c), math.cos(c)])
        side = 1.0 if self.turn == "right" else -1.0
        return u, side * np.array([math.cos(c), -math.sin(c)])

    def corners(self, extension_s: float = 0.0) -> dict[str, tuple[float, float]]:
        """(x, y) of the fix F, abeam point A, outbound end O and inbound start I, m; legs
        ``extension_s`` / 2 s longer each (a circuit stretched by that time)."""
        u, s = self._axes()
        f = np.array([self.fix.x, self.fix.y])
        leg = self.leg_length + 0.5 * extension_s * self.speed
        a = f + 2.0 * self.radius * s
        o = a - leg * u
        i = f - leg * u
        return {k: (float(v[0]), float(v[1])) for k, v in zip("FAOI", (f, a, o, i), strict=True)}

    def waypoints(self, extension_s: float = 0.0) -> list[Waypoint]:
        """The circuits as waypoints after the fix: (A, O, I, F) repeated ``turns`` times.

        The generated points are named ``FIX.H<k>.ABEAM``, ``.OUTBOUND`` and ``.INBOUND``
        (k = 1..turns); the last point of each circuit is the fix itself at the holding
        altitude and speed. ``extension_s``: the last circuit's legs are lengthened so that
        it lasts that much longer (ATC timing the exit from the holding).
        """
        tags = (("A", "ABEAM"), ("O", "OUTBOUND"), ("I", "INBOUND"))
        fix = replace(self.fix, z=self.altitude, speed=self.speed)
        out: list[Waypoint] = []
        for k in range(1, self.turns + 1):
            corners = self.corners(extension_s if k == self.turns else 0.0)
            for key, tag in tags:
                x, y = corners[key]
                lat, lon = self.frame.to_geodetic(x, y) if self.frame else (math.nan, math.nan)
                name = f"{self.fix.name}.H{k}.{tag}"
                out.append(Waypoint(name, x, y, self.altitude, self.speed, lat, lon))
            out.append(fix)
        return out

    def polyline(self, points_per_turn: int = 64) -> tuple[np.ndarray, np.ndarray]:
        """(x, y) arrays of one circuit from the fix back to it, turns drawn as arcs."""
        u, s = self._axes()
        corners = self.corners()
        delta = np.linspace(0.0, math.pi, points_per_turn)
        outbound_turn = _half_circle(corners["F"], u, s, self.radius, delta)
        inbound_turn = _half_circle(corners["O"], -u, -s, self.radius, delta)
        xy = np.vstack([outbound_turn, inbound_turn, [corners["F"]]])
        return xy[:, 0], xy[:, 1]


def _half_circle(
    start: tuple[float, float],
    along: np.ndarray,
    side: np.ndarray,
    radius: float,
    delta: np.ndarray,
) -> np.ndarray:
    """Points of a turn from ``start`` (moving along ``along``) towards ``side``."""
    center = np.asarray(start) + radius * side
    return center + radius * (-np.outer(np.cos(delta), side) + np.outer(np.sin(delta), along))
