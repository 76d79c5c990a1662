"""A reference trajectory's tables joined into its pieces: one trajectory's or many at once.

The geometry (straights and arcs), altitude and speed tables of a
:class:`~arsim.paths.reference.ReferenceTrajectory` each start their pieces at their own
distances; its pieces start at the union of these breakpoints, each with a constant
curvature, gradient and acceleration. :func:`join` does that arithmetic for many
trajectories in one pass over their tables laid end to end ("rows"), as a planner
building a few dozen candidates needs (one trajectory alone is a single row): numpy's
elementwise operations give each element the same bits whatever array it is in, the
running sums are taken row by row (``np.cumsum`` along a row of a 2D array is that of
the row alone) and the lookups stay within a row, so each trajectory is the same to the
bit as joined alone (tested).
"""

from __future__ import annotations

from collections.abc import Sequence
from itertools import chain
from typing import NamedTuple

import numpy as np

from arsim.arrays import FloatArray, IntArray
from arsim.paths.dubins import DubinsPath
from arsim.paths.pieces import TrajectoryPieces
from arsim.paths.schedule import leg_geometries
from arsim.paths.segments import SegmentTable, advance, locate


class Tables(NamedTuple):
    """One trajectory's tables before they are joined (m, m/s, m/s^2)."""

    legs: Sequence[DubinsPath]
    leg_s0: Sequence[float]
    """Distance at the start of each leg, then the length."""
    geometry: SegmentTable | None
    """The legs' segments end to end (None: from ``legs``)."""
    altitude: tuple[FloatArray, FloatArray, FloatArray]
    """Start distance, altitude and gradient of each altitude piece."""
    speed: tuple[Sequence[float], Sequence[float], Sequence[float]]
    """Start distance, speed and acceleration of each speed piece."""
    waypoint_s: Sequence[float]
    """Distances at which the waypoints are reached."""


class Joined(NamedTuple):
    """One trajectory joined: its geometry table, its still-air pieces, its duration (s),
    its waypoint distances (m) and the time (s after t0) at each."""

    geometry: SegmentTable
    pieces: TrajectoryPieces
    duration: float
    waypoint_s: FloatArray
    waypoint_tau: FloatArray


class Rows(NamedTuple):
    """Ragged rows laid end to end: their values, the row of each value, and the index of
    each row's first and last value in ``values``."""

    values: FloatArray
    row: IntArray
    first: IntArray
    last: IntArray

    @classmethod
    def of(cls, rows: Sequence[Sequence[float] | FloatArray]) -> Rows:
        """The rows (each of one or more values) laid end to end."""
        values = np.concatenate(rows) if isinstance(rows[0], np.ndarray) else _floats(rows)
        sizes = np.array([len(r) for r in rows])
        return cls.grouped(values, np.repeat(np.arange(sizes.size), sizes), sizes.size)

    @classmethod
    def grouped(cls, values: FloatArray, row: IntArray, n: int) -> Rows:
        """``values`` of rows 0 to n - 1 (each one or more), ``row`` nondecreasing."""
        last = np.cumsum(np.bincount(row, minlength=n)) - 1
        return cls(values, row, np.concatenate(([0], last[:-1] + 1)), last)


def _floats(rows: Sequence[Sequence[float] | FloatArray]) -> FloatArray:
    """The values of sequences of floats, end to end, as one array."""
    return np.array(list(chain.from_iterable(rows)), dtype=float)


def row_keys(values: FloatArray, row: IntArray) -> IntArray:
    """Integer keys in the order of the pairs (row, value): by row, then by value, equal
    values of a row with equal keys (a value's key is its rank among all values)."""
    order = np.argsort(values)
    ranked = values[order]
    rank = np.empty(values.size, dtype=np.intp)
    rank[order] = np.concatenate(([0], np.cumsum(ranked[1:] != ranked[:-1])))
    return row * values.size + rank


def locate_rows(starts: Rows, values: FloatArray, value_row: IntArray) -> IntArray:
    """:func:`~arsim.paths.segments.locate` of each value among the starts of its row, as
    an index into ``starts.values``."""
    n = starts.values.size
    rows = np.concatenate((starts.row, value_row))
    keys = row_keys(np.concatenate((starts.values, values)), rows)
    return _locate_keys(starts, keys[:n], values, value_row, keys[n:])


def _locate_keys(
    starts: Rows, start_keys: IntArray, values: FloatArray, value_row: IntArray, keys: IntArray
) -> IntArray:
    """:func:`locate_rows` with the :func:`row_keys` of the starts and the values."""
    if np.any(start_keys[1:] < start_keys[:-1]):  # a row's starts not sorted: not so by design
        index = np.empty(values.size, dtype=np.intp)
        for r, (first, last) in enumerate(zip(starts.first, starts.last, strict=True)):
            mine = value_row == r
            index[mine] = first + locate(starts.values[first : last + 1], values[mine])
        return index
    # The keys of all rows sorted: those <= a value's key are the rows before its own and
    # its row's starts <= it (a value before all of its row's starts: the first).
    index = np.searchsorted(start_keys, keys, side="right") - 1
    return np.maximum(index, starts.first[value_row])


def union_and_locate(tables: Sequence[Rows]) -> tuple[FloatArray, IntArray, list[IntArray]]:
    """The sorted distinct values of each row of all ``tables`` together (``np.unique`` of
    each row's values) end to end, the row of each, and its :func:`locate_rows` in each table."""
    values = np.concatenate([t.values for t in tables])
    row = np.concatenate([t.row for t in tables])
    keys = row_keys(values, row)
    union_keys, first = np.unique(keys, return_index=True)
    bounds = np.cumsum([0, *(t.values.size for t in tables)])
    union, union_row = values[first], row[first]
    located = [
        _locate_keys(t, keys[lo:hi], union, union_row, union_keys)
        for t, lo, hi in zip(tables, bounds[:-1], bounds[1:], strict=True)
    ]
    return union, union_row, located


def cumsum_before(values: FloatArray, rows: Rows) -> FloatArray:
    """Per row, the running sum of the values before each: ``concatenate(([0.0],
    np.cumsum(row)))[:-1]`` of each row."""
    col = np.arange(values.size) - rows.first[rows.row]
    grid = np.zeros((rows.first.size, int(col.max()) + 2))
    grid[rows.row, col + 1] = values
    grid[:, 1:] = np.cumsum(grid[:, 1:], axis=1)
    return grid[rows.row, col]


def tau_in(
    k: IntArray, s: FloatArray, s0: FloatArray, v0: FloatArray, a: FloatArray, tau0: FloatArray
) -> FloatArray:
    """Time since t0, s, at along-path distances s (m) in pieces k of (s0, v0, a, tau0)."""
    ds = s - s0[k]
    v = np.sqrt(np.maximum(v0[k] ** 2 + 2.0 * a[k] * ds, 0.0))
    return tau0[k] + 2.0 * ds / (v0[k] + v)


def join(tables: Sequence[Tables]) -> list[Joined]:
    """Each trajectory's tables joined into its pieces (in still air), in one pass."""
    given = [t.geometry for t in tables]
    missing = [n for n, g in enumerate(given) if g is None]
    built = leg_geometries([tables[n].legs for n in missing], [tables[n].leg_s0 for n in missing])
    for n, table in zip(missing, built, strict=True):
        given[n] = table
    geometries = [g for g in given if g is not None]
    length = np.array([float(t.leg_s0[-1]) for t in tables])

    g = Rows.of([geometry.s0 for geometry in geometries])
    g_x0, g_y0, g_h0, g_k = (np.concatenate([t[i] for t in geometries]) for i in range(1, 5))
    a = Rows.of([t.altitude[0] for t in tables])
    a_z0, a_slope = (np.concatenate([t.altitude[i] for t in tables]) for i in (1, 2))

    # Speed table: constant-acceleration pieces and the time at each piece start.
    p = Rows.of([t.speed[0] for t in tables])
    p_v0, p_a = (_floats([t.speed[i] for t in tables]) for i in (1, 2))
    p_end = np.append(p.values[1:], 0.0)
    p_end[p.last] = length
    p_ds = p_end - p.values
    p_v1 = np.sqrt(np.maximum(p_v0**2 + 2.0 * p_a * p_ds, 0.0))
    p_t0 = cumsum_before(2.0 * p_ds / (p_v0 + p_v1), p)

    # One table over the union of breakpoints: each piece has constant a, kappa, slope.
    s0, row, (gi, ai, pi) = union_and_locate([g, a, p])
    keep = (s0 < length[row]) | (s0 == 0.0)
    s0, row, gi, ai, pi = s0[keep], row[keep], gi[keep], ai[keep], pi[keep]
    x0, y0, h0 = advance(g_x0[gi], g_y0[gi], g_h0[gi], g_k[gi], s0 - g.values[gi])
    dsp = s0 - p.values[pi]
    v0 = np.sqrt(np.maximum(p_v0[pi] ** 2 + 2.0 * p_a[pi] * dsp, 0.0))
    tau0 = p_t0[pi] + 2.0 * dsp / (p_v0[pi] + v0)
    slope = a_slope[ai]
    z0 = a_z0[ai] + slope * (s0 - a.values[ai])
    columns = (s0, x0, y0, h0, g_k[gi], z0, slope, v0, p_a[pi], tau0)

    # The time at each waypoint, then at the end.
    q = Rows.of([[*t.waypoint_s, float(end)] for t, end in zip(tables, length, strict=True)])
    pieces = Rows.grouped(s0, row, len(tables))
    tau = tau_in(locate_rows(pieces, q.values, q.row), q.values, s0, v0, columns[8], tau0)

    several = len(tables) > 1

    def own(array: FloatArray) -> FloatArray:
        """A trajectory's slice, read-only: a copy when several are joined (so that a
        trajectory kept keeps no memory of the others')."""
        if several:
            array = array.copy()
        array.flags.writeable = False
        return array

    made = {id(table) for table in built}
    out = []
    for n, geometry in enumerate(geometries):
        if id(geometry) in made:  # (a given one is another trajectory's: its own already)
            geometry = SegmentTable(*(own(col) for col in geometry))
        cut = slice(pieces.first[n], pieces.last[n] + 1)
        s, x, y, h, k, z, gradient, v, accel, t = (own(col[cut]) for col in columns)
        at_waypoints = slice(q.first[n], q.last[n])
        out.append(
            Joined(
                geometry,
                TrajectoryPieces(s, x, y, h, k, z, gradient, v, accel, t, v, accel),
                float(tau[q.last[n]]),
                own(q.values[at_waypoints]),
                own(tau[at_waypoints]),
            )
        )
    return out


__all__ = ["Joined", "Rows", "Tables", "join", "locate_rows", "row_keys", "tau_in"]
