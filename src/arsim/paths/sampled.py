"""Several reference trajectories sampled at once: one row of 2D arrays per trajectory.

A planner samples each of its few dozen candidate references (its go-around climb, its
fuel) on a few hundred times; sampling them row by row costs some 20 numpy calls each.
:func:`sample` gives, for each reference n and its increasing times ``times[n]``, what
``references[n].state_at(times[n])`` gives (the same operations on the same values, so
the same bits: tested), with the rows padded to the longest by repeating their last
sample, and the numerical derivatives along the rows as ``np.gradient`` of each row.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from arsim.arrays import FloatArray, IntArray

if TYPE_CHECKING:
    from arsim.paths.reference import ReferenceTrajectory


MAX_ELEMENTS = 12_000
"""Most elements of one of :func:`sample`'s arrays that callers should ask for (use
:func:`groups`): 96 KiB, under glibc's threshold (128 KiB) above which an array is mapped
and unmapped at every allocation in a process that sets M_TRIM_THRESHOLD, as Dask's
workers do (the page faults cost more than the numpy calls saved)."""


def groups(sizes: Sequence[int], budget: int = MAX_ELEMENTS) -> list[slice]:
    """Consecutive runs of rows of ``sizes`` samples whose padded arrays (rows x the longest
    row, at least 2 wide) hold at most ``budget`` elements; one row alone when it has more."""
    out: list[slice] = []
    start, widest = 0, 2
    for n, size in enumerate(sizes):
        widest_with = max(widest, size)
        if n > start and (n + 1 - start) * widest_with > budget:
            out.append(slice(start, n))
            start, widest_with = n, max(2, size)
        widest = widest_with
    if start < len(sizes):
        out.append(slice(start, len(sizes)))
    return out


@dataclass(frozen=True)
class Samples:
    """States of many references, (references, samples) arrays; ``size[n]`` samples of row
    n are real, the rest repeat its last. Units as :class:`~arsim.paths.TrajectoryState`:
    m, rad, m/s."""

    t: FloatArray
    size: IntArray
    distance: FloatArray
    heading: FloatArray
    alt: FloatArray
    alt_rate: FloatArray
    ground_speed: FloatArray
    airspeed: FloatArray
    tas: FloatArray

    def row(self, values: FloatArray, n: int) -> FloatArray:
        """The real samples of row n of ``values``."""
        return values[n, : int(self.size[n])]

    def gradient(self, values: FloatArray, step: float) -> FloatArray:
        """d(values)/dt along each row, sampled every ``step`` s: ``np.gradient(row, step)``
        of each row's real samples (central differences, one-sided at both ends; 0 for a
        row of one sample)."""
        out = np.gradient(values, step, axis=1)
        rows = np.arange(values.shape[0])
        last = self.size - 1
        out[rows, last] = (values[rows, last] - values[rows, last - 1]) / step
        return out


def _rows(rows: Sequence[FloatArray], width: int) -> tuple[FloatArray, IntArray]:
    """The rows as one 2D array, each padded to ``width`` by repeating its last value, and
    the index of each element in the rows laid end to end."""
    size = np.array([r.size for r in rows])
    start = np.concatenate(([0], np.cumsum(size)[:-1]))
    index = start[:, None] + np.minimum(np.arange(width)[None, :], size[:, None] - 1)
    return np.concatenate(rows)[index], index


def sample(references: Sequence[ReferenceTrajectory], times: Sequence[FloatArray]) -> Samples:
    """The states of ``references[n]`` at its times ``times[n]`` (s, increasing, one or
    more), as ``state_at`` gives them, one row each (positions not computed)."""
    size = np.array([t.size for t in times])
    t, _ = _rows(times, max(int(size.max()), 2))
    pieces = [ref.pieces for ref in references]
    t0 = np.array([ref.t0 for ref in references])[:, None]
    duration = np.array([ref.duration for ref in references])[:, None]
    length = np.array([ref.length for ref in references])[:, None]
    # ReferenceTrajectory.state_at: the piece and the time into it, then the piece's state.
    tau = np.clip(t - t0, 0.0, duration)
    n_pieces = np.array([p.s0.size for p in pieces])
    k = np.stack(
        [np.searchsorted(p.tau0, row, side="right") - 1 for p, row in zip(pieces, tau, strict=True)]
    )
    first = np.concatenate(([0], np.cumsum(n_pieces)[:-1]))[:, None]  # of each table, end to end
    k = np.minimum(np.maximum(k, 0), n_pieces[:, None] - 1) + first

    def at(name: str) -> FloatArray:
        return np.concatenate([getattr(p, name) for p in pieces])[k]

    s0, v0, a, curvature, slope = at("s0"), at("v0"), at("accel"), at("curvature"), at("slope")
    dt = tau - at("tau0")
    ds = np.minimum(v0 * dt + 0.5 * a * dt * dt, length - s0)
    v = v0 + a * dt
    heading = at("heading0") + 2.0 * (0.5 * curvature * ds)  # as segments.advance turns
    if all(ref.wind is None for ref in references):
        air, tas = v, v * np.sqrt(1.0 + slope * slope)
    else:
        calm = np.array([ref.wind is None for ref in references])[:, None]
        wind_air = np.sqrt(np.maximum(at("air_v0") ** 2 + 2.0 * at("air_accel") * ds, 0.0))
        air = np.where(calm, v, wind_air)
        tas = np.where(calm, v * np.sqrt(1.0 + slope * slope), np.hypot(air, slope * v))
    return Samples(
        t=t,
        size=size,
        distance=s0 + ds,
        heading=np.mod(heading, 2.0 * math.pi),
        alt=at("z0") + slope * ds,
        alt_rate=slope * v,
        ground_speed=v,
        airspeed=air,
        tas=tas,
    )


__all__ = ["MAX_ELEMENTS", "Samples", "groups", "sample"]
