"""The 4D reference trajectory: the ideal ("simulated") aircraft flying a waypoint sequence.

Frame: x east, y north, alt above MSL (m); heading in radians clockwise from north.

Horizontal path: leg by leg, from the current pose, the shortest path to the next
waypoint with free final heading (:func:`arsim.paths.dubins.path_to_point`: a turn, then
a straight to the waypoint); the next leg starts at the waypoint with the arrival heading.
A waypoint with a finite ``course`` is reached on that heading: its leg is the shortest
Dubins path between poses (:func:`arsim.paths.dubins.shortest_path`) instead.
The turn radius of a leg is ``turn_radius(v, bank)`` with v the faster of the leg's
waypoint speed and the speed the leg starts at (the turn comes before the speed change).

Speed rule (the paper is silent): the waypoint speed s_i is the horizontal speed to fly
to waypoint i, so the change towards s_i starts at the beginning of the leg (at waypoint
i-1) at the constant rate ``max_accel`` (v^2 = v0^2 + 2 a (s - s0)), then holds s_i; a
change not finished on its leg goes on into the next leg towards that leg's speed.

Altitude is linear in along-path (horizontal) distance between waypoint altitudes.
``distance`` is the horizontal along-path distance; ``ground_speed`` its rate;
``airspeed`` the horizontal true airspeed (what the waypoints give: a procedure's speeds
are TAS); ``tas`` the speed along the 3D path through the air, ground_speed sqrt(1 +
slope^2) in still air. Times before ``t0`` or after the end give the start or end state
(clamped). In a ``wind`` (:class:`arsim.wind.Wind`) the path is the same on the ground
and is flown at the wind triangle's ground speed (:mod:`arsim.paths.wind_timing`).

Every piece of the trajectory has constant acceleration, curvature and climb gradient, so
position, time and distance are closed forms: s = s_k + v_k tau + a tau^2 / 2 and
tau = 2 (s - s_k) / (v_k + v(s)); queries are one ``searchsorted`` and array arithmetic.

This module holds :class:`ReferenceTrajectory`, which joins the tables into its pieces
and answers the queries; the legs and the speed schedule are planned in
:mod:`arsim.paths.schedule` (re-exported here), the altitude table in
:mod:`arsim.paths.vertical`, and the value types it returns are in
:mod:`arsim.paths.pieces`.
"""

from __future__ import annotations

import copy
import math
from bisect import bisect_right
from collections.abc import Collection, Mapping, Sequence
from itertools import accumulate
from typing import TYPE_CHECKING, Any

import numpy as np
import numpy.typing as npt

from arsim.arrays import FloatArray
from arsim.errors import InputRangeError
from arsim.paths.dubins import NOMINAL_BANK, DubinsPath
from arsim.paths.joined import Joined, Tables, join, tau_in
from arsim.paths.pieces import TrajectoryPieces, TrajectoryState
from arsim.paths.schedule import DEFAULT_MAX_ACCEL, plan_legs, schedule_duration, speed_pieces
from arsim.paths.segments import Pose, SegmentTable, advance, advance_scalar, locate
from arsim.paths.vertical import altitude_table
from arsim.paths.wind_timing import ground_pieces

if TYPE_CHECKING:
    from arsim.airspace.waypoint import Waypoint
    from arsim.wind import Wind

ArrayLike = npt.ArrayLike


class ReferenceTrajectory:
    """Ideal 4D trajectory through ``waypoints`` from ``start`` (x, y, heading), at time t0.

    Without ``start`` the trajectory begins at the first waypoint, heading to the second.
    ``start_alt`` (m) and ``start_speed`` (m/s) default to the first waypoint's altitude
    and speed; ``bank`` (rad) sets the turn radius of each leg from its speed;
    ``max_accel`` (m/s^2) bounds speed changes; ``wind`` (None: still air) times the
    path at the wind triangle's ground speed. ``transit_only`` is passed to
    :func:`~arsim.paths.dubins.path_to_point`. The legs to the waypoints named in
    ``arrive_at_speed`` keep their entry speed and reach the waypoint's speed on arrival
    (a speed to be at, not to fly at: an ARS reinjection point). ``vertical`` = (s, z),
    distances (m, increasing from 0) and altitudes (m), replaces the altitude from the
    start to its last point (a climb flown by performance, linear between its points);
    from there the altitude runs linearly to the next waypoint's. A waypoint name that
    occurs twice is
    looked up at its first occurrence; a waypoint at the previous point's horizontal
    position but at another altitude is an error (no distance to climb or descend on).
    """

    def __init__(
        self,
        waypoints: Sequence[Waypoint],
        start: Sequence[float] | None = None,
        *,
        start_alt: float | None = None,
        start_speed: float | None = None,
        t0: float = 0.0,
        bank: float = NOMINAL_BANK,
        max_accel: float = DEFAULT_MAX_ACCEL,
        transit_only: bool = False,
        arrive_at_speed: Collection[str] = (),
        vertical: tuple[ArrayLike, ArrayLike] | None = None,
        wind: Wind | None = None,
        _legs: Sequence[DubinsPath] | None = None,
        _geometry_table: SegmentTable | None = None,
        _defer: bool = False,
    ):
        wps = tuple(waypoints)
        if len(wps) < (2 if start is None else 1):
            raise InputRangeError("needs at least one leg to fly", field="waypoints")
        for wp in wps:
            if not (wp.speed > 0.0 and math.isfinite(wp.speed)):
                raise InputRangeError(f"speed must be positive, got {wp.speed}", field=wp.name)
        if not max_accel > 0.0:
            raise InputRangeError("must be positive", field="max_accel")
        if start is None:
            first, second = wps[0], wps[1]
            pose: Pose = (first.x, first.y, math.atan2(second.x - first.x, second.y - first.y))
            targets = wps[1:]
        else:
            pose = (float(start[0]), float(start[1]), float(start[2]))
            targets = wps
        z_start = wps[0].z if start_alt is None else float(start_alt)
        v_start = wps[0].speed if start_speed is None else float(start_speed)
        if not v_start > 0.0:
            raise InputRangeError("must be positive", field="start_speed")

        self._args: dict[str, Any] = {
            "waypoints": wps, "start": start, "start_alt": start_alt,
            "start_speed": start_speed, "t0": t0, "bank": bank, "max_accel": max_accel,
            "transit_only": transit_only, "arrive_at_speed": tuple(arrive_at_speed),
            "wind": wind,
        }  # fmt: skip
        self.wind = None if wind is None or wind.is_calm else wind
        self.vertical = vertical
        self.waypoints = wps
        self.start: Pose = pose
        self.bank = float(bank)
        self.max_accel = float(max_accel)
        self._t0 = float(t0)

        legs = (
            list(_legs)  # the same path again (with_vertical): the legs are known
            if _legs is not None
            else plan_legs(targets, pose, v_start, bank, transit_only=transit_only)
        )
        self.legs: tuple[DubinsPath, ...] = tuple(legs)
        lengths = [leg.length for leg in legs]
        leg_s0 = [0.0, *accumulate(lengths)]  # as np.cumsum: the same additions in turn
        self.length: float = leg_s0[-1]
        self._pending = Tables(
            legs=legs,
            leg_s0=leg_s0,
            geometry=_geometry_table,  # with_vertical: the same path's again
            # Altitude table: linear in distance over each positive-length leg.
            altitude=altitude_table(targets, lengths, leg_s0, z_start, vertical, self.length),
            # Speed table: constant-acceleration pieces.
            speed=speed_pieces(
                lengths,
                [wp.speed for wp in targets],
                v_start,
                max_accel,
                [wp.name in arrive_at_speed for wp in targets],
            ),
            waypoint_s=leg_s0 if start is None else leg_s0[1:],
        )
        if not _defer:  # (many: joined with the others')
            self._adopt(join([self._pending])[0])

    @classmethod
    def many(cls, arguments: Sequence[Mapping[str, Any]]) -> list[ReferenceTrajectory]:
        """``[ReferenceTrajectory(**a) for a in arguments]``, their tables joined in one
        pass of array arithmetic (:func:`~arsim.paths.joined.join`: each the same to the
        bit as alone); a planner's few dozen candidates cost little more than one."""
        refs = [cls(**a, _defer=True) for a in arguments]
        for ref, joined in zip(refs, join([r._pending for r in refs]) if refs else [], strict=True):
            ref._adopt(joined)
        return refs

    def _adopt(self, joined: Joined) -> None:
        """Take the joined pieces (of the pending tables): timed in the wind if any, read-only."""
        del self._pending
        self._geometry = joined.geometry
        p = joined.pieces
        self._s0, self._tau0, self._v0, self._a = p.s0, p.tau0, p.v0, p.accel
        self._x0, self._y0, self._h0, self._k = p.x0, p.y0, p.heading0, p.curvature
        self._slope, self._z0 = p.slope, p.z0
        self._air_v0, self._air_a = self._v0, self._a
        self._route: TrajectoryPieces | None = None
        self.duration = joined.duration
        self._wp_s = joined.waypoint_s
        self._wp_tau = joined.waypoint_tau
        if self.wind is not None:  # the same path on the ground, timed in the wind
            self._route = p
            gp = ground_pieces(
                p.s0, self.length, p.x0, p.y0, p.heading0, p.curvature, p.z0, p.slope, p.v0,
                p.accel, self.wind,
            )  # fmt: skip
            self._s0, self._x0, self._y0, self._h0 = gp.s0, gp.x0, gp.y0, gp.h0
            self._k = gp.curvature
            self._z0, self._slope, self._air_v0, self._air_a = gp.z0, gp.slope, gp.air_v0, gp.air_a
            self._v0, self._a, self._tau0 = gp.v0, gp.a, gp.tau0
            self.duration = float(self._tau_at(np.array(self.length)))
            self._wp_tau = self._tau_at(self._wp_s)
            for array in (*gp, self._wp_tau):
                array.flags.writeable = False  # as the joined pieces are
        names = [wp.name for wp in self.waypoints]
        self._index = {name: names.index(name) for name in names}

    # -- time ---------------------------------------------------------------------------

    @property
    def t0(self) -> float:
        """Start time, s: the ideal aircraft is at ``start`` at t0."""
        return self._t0

    @property
    def t_end(self) -> float:
        """End time, s: arrival at the last waypoint."""
        return self._t0 + self.duration

    def with_vertical(self, vertical: tuple[ArrayLike, ArrayLike] | None) -> ReferenceTrajectory:
        """The same horizontal path and speeds with the altitude ``vertical`` at its start."""
        return ReferenceTrajectory(**self._vertical_arguments(vertical))

    @staticmethod
    def with_verticals(
        refs: Sequence[ReferenceTrajectory],
        verticals: Sequence[tuple[ArrayLike, ArrayLike] | None],
    ) -> list[ReferenceTrajectory]:
        """``[ref.with_vertical(v) for ...]`` of many, joined together (:meth:`many`)."""
        return ReferenceTrajectory.many(
            [ref._vertical_arguments(v) for ref, v in zip(refs, verticals, strict=True)]
        )

    def _vertical_arguments(self, vertical: tuple[ArrayLike, ArrayLike] | None) -> dict[str, Any]:
        """The constructor's arguments of :meth:`with_vertical` (the path's legs and table)."""
        return {
            **self._args, "t0": self._t0, "vertical": vertical, "_legs": self.legs,
            "_geometry_table": self._geometry,
        }  # fmt: skip

    def shifted(self, dt: float) -> ReferenceTrajectory:
        """The same trajectory flown dt seconds later (shares the arrays, no recomputation)."""
        other = copy.copy(self)
        other._t0 = self._t0 + float(dt)
        return other

    @property
    def waypoint_distances(self) -> FloatArray:
        """Along-path distance, m, at which each waypoint of the sequence is reached."""
        return self._wp_s.copy()

    @property
    def etas(self) -> FloatArray:
        """Time, s, at which each waypoint of the sequence is reached."""
        return self._t0 + self._wp_tau

    @property
    def names(self) -> tuple[str, ...]:
        """The names of the waypoints of the sequence, in order."""
        return tuple(wp.name for wp in self.waypoints)

    def eta(self, name: str) -> float:
        """Time, s, at which the waypoint named ``name`` is reached (first occurrence)."""
        try:
            i = self._index[name]
        except KeyError:
            raise KeyError(f"no waypoint {name!r} in this trajectory") from None
        return self._t0 + float(self._wp_tau[i])

    @property
    def eta_threshold(self) -> float:
        """Time, s, at the last waypoint of the sequence (the threshold of an approach)."""
        return self.t_end

    # -- queries ------------------------------------------------------------------------

    def _tau_at(self, s: FloatArray) -> FloatArray:
        """Time since t0, s, at along-path distances s (m, within [0, length])."""
        return tau_in(locate(self._s0, s), s, self._s0, self._v0, self._a, self._tau0)

    def time_at_distance(self, s: ArrayLike) -> FloatArray:
        """Time, s, at which the along-path distance s (m, clipped to [0, length]) is reached."""
        return self._t0 + self._tau_at(np.clip(np.asarray(s, dtype=float), 0.0, self.length))

    def _pieces_at_time(self, t: ArrayLike) -> tuple[npt.NDArray[np.intp], FloatArray]:
        """Piece index and time into the piece, s, at times t (clamped to the trajectory)."""
        tau = np.clip(np.asarray(t, dtype=float) - self._t0, 0.0, self.duration)
        k = locate(self._tau0, tau)
        return k, tau - self._tau0[k]

    def distance_at_time(self, t: ArrayLike) -> FloatArray:
        """Along-path distance, m, at times t (s, clamped to [t0, t_end])."""
        k, dt = self._pieces_at_time(t)
        ds = self._v0[k] * dt + 0.5 * self._a[k] * dt * dt
        return np.minimum(self._s0[k] + ds, self.length)

    def _state(self, k: npt.NDArray[np.intp], ds: FloatArray, v: FloatArray) -> TrajectoryState:
        """State ds (m) into piece k, flying at ground speed v (m/s)."""
        x, y, h = advance(self._x0[k], self._y0[k], self._h0[k], self._k[k], ds)
        slope = self._slope[k]
        if self.wind is None:
            air, tas = v, v * np.sqrt(1.0 + slope * slope)
        else:
            air = np.sqrt(np.maximum(self._air_v0[k] ** 2 + 2.0 * self._air_a[k] * ds, 0.0))
            tas = np.hypot(air, slope * v)
        return TrajectoryState(
            x=x,
            y=y,
            alt=self._z0[k] + slope * ds,
            heading=np.mod(h, 2.0 * math.pi),
            tas=tas,
            ground_speed=v,
            alt_rate=slope * v,
            distance=self._s0[k] + ds,
            airspeed=air,
        )

    def state_at(self, t: ArrayLike) -> TrajectoryState:
        """State at times t (s); before t0 the start state, after t_end the end state."""
        k, dt = self._pieces_at_time(t)
        ds = np.minimum(self._v0[k] * dt + 0.5 * self._a[k] * dt * dt, self.length - self._s0[k])
        return self._state(k, ds, self._v0[k] + self._a[k] * dt)

    def state_at_distance(self, s: ArrayLike) -> TrajectoryState:
        """State at along-path distances s (m, clipped to [0, length])."""
        at: FloatArray = np.clip(np.asarray(s, dtype=float), 0.0, self.length)
        k = locate(self._s0, at)
        ds = at - self._s0[k]
        v = np.sqrt(np.maximum(self._v0[k] ** 2 + 2.0 * self._a[k] * ds, 0.0))
        return self._state(k, ds, v)

    def point_at_distance(self, s: float) -> tuple[float, float, float, float, float]:
        """(x, y, alt, heading, airspeed) at one distance s (m, clipped): what
        :meth:`state_at_distance` gives, in scalar arithmetic for planners (tested equal).

        The airspeed is the horizontal airspeed; in still air, the ground speed."""
        s = min(max(float(s), 0.0), self.length)
        k = max(bisect_right(self._s0, s) - 1, 0)
        ds = s - float(self._s0[k])
        v0, a = float(self._air_v0[k]), float(self._air_a[k])
        v = math.sqrt(max(v0 * v0 + 2.0 * a * ds, 0.0))
        x, y, h = advance_scalar(
            float(self._x0[k]), float(self._y0[k]), float(self._h0[k]), float(self._k[k]), ds
        )
        alt = float(self._z0[k]) + float(self._slope[k]) * ds
        return x, y, alt, h % (2.0 * math.pi), v

    def time_of_distance(self, s: float) -> float:
        """:meth:`time_at_distance` of one distance s (m), in scalar arithmetic, s."""
        s = min(max(float(s), 0.0), self.length)
        k = max(bisect_right(self._s0, s) - 1, 0)
        ds = s - float(self._s0[k])
        v0, a = float(self._v0[k]), float(self._a[k])
        v = math.sqrt(max(v0 * v0 + 2.0 * a * ds, 0.0))
        return self._t0 + (float(self._tau0[k]) + 2.0 * ds / (v0 + v))

    @property
    def pieces(self) -> TrajectoryPieces:
        """The pieces of the trajectory (read-only arrays, see :class:`TrajectoryPieces`)."""
        return TrajectoryPieces(
            self._s0,
            self._x0,
            self._y0,
            self._h0,
            self._k,
            self._z0,
            self._slope,
            self._v0,
            self._a,
            self._tau0,
            self._air_v0,
            self._air_a,
        )

    @property
    def route_pieces(self) -> TrajectoryPieces:
        """What a path follower flies: the geometry, altitude and TAS rule, as :attr:`pieces`
        in still air; in wind the pieces before they were cut for the ground-speed timing
        (v0 and accel then the TAS rule too, tau0 still air's), fewer for the follower."""
        return self.pieces if self._route is None else self._route

    def __repr__(self) -> str:
        names = " ".join(wp.name for wp in self.waypoints)
        return (
            f"ReferenceTrajectory({names}; length {self.length:.1f} m, "
            f"t0 {self._t0:.1f} s, duration {self.duration:.1f} s)"
        )


__all__ = [
    "DEFAULT_MAX_ACCEL",
    "ReferenceTrajectory",
    "TrajectoryPieces",
    "TrajectoryState",
    "plan_legs",
    "schedule_duration",
]
