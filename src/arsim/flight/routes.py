"""The routes the flyable aircraft follow: every reference trajectory's pieces in one table.

A reference trajectory (:class:`arsim.paths.ReferenceTrajectory`) is a chain of pieces of
constant curvature, climb gradient and acceleration. The flyable aircraft follow its
geometry and its altitude and speed profiles as functions of along-path distance (not of
time), so one route serves every aircraft of a flow whatever its time offset. All the
routes in use are concatenated here; an aircraft holds the global index of its current
piece and the end of its route, so the engine advances every aircraft with array
indexing, without a Python loop over aircraft.

The piece columns are the rows of one 2-D array (:attr:`RouteTable.table`, row j the
column ``PIECE_COLUMNS[j]``), so the compiled step kernel reads them all as one argument.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from arsim.arrays import FloatArray
from arsim.paths import ReferenceTrajectory

_COLUMNS = ("s0", "x0", "y0", "heading0", "curvature", "z0", "slope", "v0", "accel",
            "air_v0", "air_accel")  # fmt: skip

PIECE_COLUMNS = (*_COLUMNS, "s_end", "capture_z")
"""The rows of :attr:`RouteTable.table`, in order."""


@dataclass
class RouteTable:
    """Pieces of all routes end to end; ``route_start[r]``..``route_end[r]`` are route r's.

    Per piece: start distance s0 (m, along its own route), start pose x0, y0 (m), heading0
    (rad), curvature (1/m, > 0 right turn), altitude z0 (m) and gradient slope (dz/ds) at
    its start, ground speed v0 (m/s) at its start and acceleration accel (m/s^2),
    ``s_end`` (m) where it ends and ``capture_z`` (m) the altitude it levels off at.
    """

    s0: FloatArray = field(default_factory=lambda: np.empty(0))
    x0: FloatArray = field(default_factory=lambda: np.empty(0))
    y0: FloatArray = field(default_factory=lambda: np.empty(0))
    heading0: FloatArray = field(default_factory=lambda: np.empty(0))
    curvature: FloatArray = field(default_factory=lambda: np.empty(0))
    z0: FloatArray = field(default_factory=lambda: np.empty(0))
    slope: FloatArray = field(default_factory=lambda: np.empty(0))
    v0: FloatArray = field(default_factory=lambda: np.empty(0))
    accel: FloatArray = field(default_factory=lambda: np.empty(0))
    air_v0: FloatArray = field(default_factory=lambda: np.empty(0))
    """Horizontal TAS at the piece start, m/s (v0 in still air)."""
    air_accel: FloatArray = field(default_factory=lambda: np.empty(0))
    """TAS rule along the piece, V^2 = air_v0^2 + 2 air_accel ds, m/s^2 (accel in still air)."""
    s_end: FloatArray = field(default_factory=lambda: np.empty(0))
    capture_z: FloatArray = field(default_factory=lambda: np.empty(0))
    """Altitude at which the piece's climb or descent levels off, m (:func:`capture_altitudes`)."""
    route_start: list[int] = field(default_factory=list)
    route_end: list[int] = field(default_factory=list)
    wp_s: FloatArray = field(default_factory=lambda: np.empty(0))
    """Along-route distance of every waypoint of every route, m (routes end to end)."""
    wp_name: list[str] = field(default_factory=list)
    wp_start: list[int] = field(default_factory=list)
    """Index in ``wp_s`` of each route's first waypoint; its last is ``wp_start[r+1] - 1``."""

    table: FloatArray = field(
        default_factory=lambda: np.zeros((len(PIECE_COLUMNS), 64)), repr=False
    )
    """Storage of the piece columns with room to grow: row j's first entries are the
    column ``PIECE_COLUMNS[j]`` (each column attribute is a view of them)."""
    _wp_buffer: FloatArray = field(default_factory=lambda: np.empty(64), repr=False)

    def add(self, trajectory: ReferenceTrajectory) -> int:
        """Append the pieces of ``trajectory``; returns its route id.

        Columns grow by doubling their storage, so adding N routes costs O(N) copies in
        all, not O(N^2) as re-concatenating at each call did.
        """
        pieces = trajectory.route_pieces  # in wind: not cut for the ground-speed timing
        start, m = len(self.s0), len(pieces.s0)
        if start + m > self.table.shape[1]:
            grown = np.zeros((len(PIECE_COLUMNS), max(2 * (start + m), 64)))
            grown[:, :start] = self.table[:, :start]
            self.table = grown
        rows = self.table[:, start : start + m]
        for j, name in enumerate(_COLUMNS):
            rows[j] = getattr(pieces, name)
        rows[len(_COLUMNS)] = np.append(pieces.s0[1:], trajectory.length)  # s_end
        for j, name in enumerate(PIECE_COLUMNS[:-1]):
            setattr(self, name, self.table[j, : start + m])
        rows[-1] = capture_altitudes(self.s0[start:], self.z0[start:], self.slope[start:],
                                     self.s_end[start:])  # fmt: skip
        self.capture_z = self.table[-1, : start + m]
        self.route_start.append(start)
        self.route_end.append(start + m)
        self.wp_start.append(len(self.wp_s))
        self._append_waypoints(trajectory.waypoint_distances)
        self.wp_name.extend(wp.name for wp in trajectory.waypoints)
        return len(self.route_start) - 1

    def _append_waypoints(self, values: FloatArray) -> None:
        used = len(self.wp_s)
        if used + len(values) > len(self._wp_buffer):
            grown = np.empty(max(2 * (used + len(values)), 64))
            grown[:used] = self.wp_s
            self._wp_buffer = grown
        self._wp_buffer[used : used + len(values)] = values
        self.wp_s = self._wp_buffer[: used + len(values)]

    def waypoint_range(self, route: int) -> tuple[int, int]:
        """Indices [first, end) of route's waypoints in ``wp_s`` and ``wp_name``."""
        end = self.wp_start[route + 1] if route + 1 < len(self.wp_start) else len(self.wp_s)
        return self.wp_start[route], end

    def first_piece(self, route: int) -> int:
        return self.route_start[route]

    def last_piece(self, route: int) -> int:
        return self.route_end[route] - 1


def capture_altitudes(
    s0: FloatArray, z0: FloatArray, slope: FloatArray, s_end: FloatArray
) -> FloatArray:
    """Per piece of one route, the altitude at which its climb or descent levels off, m.

    The end of the run of pieces of the same climb sign it belongs to: the next level
    piece's altitude z0, the top or bottom before a reversal, or the route's end
    z0 + slope (s_end - s0) of its last piece; a level piece's own altitude.
    """
    m = len(s0)
    sign = np.sign(slope)
    ends = np.append(np.flatnonzero(sign[1:] != sign[:-1]) + 1, m)
    end = ends[np.searchsorted(ends, np.arange(m), side="right")]  # run end, exclusive
    last = end - 1
    z = z0[last] + slope[last] * (s_end[last] - s0[last])
    follows = end < m  # the run ends at a piece of the route: its exact z0
    z[follows] = z0[end[follows]]
    return z
