"""Chains of straight and circular segments as flat arrays, evaluated without Python loops.

Frame: x east, y north (m), heading psi in radians clockwise from north, so the unit
direction of travel is (sin psi, cos psi). Curvature is signed as the heading rate
kappa = dpsi/ds (1/m): positive for a right turn, negative for a left turn, 0 on a straight.
One closed form covers all three: after ds along a segment the chord has length
ds sinc(kappa ds / 2) and points along psi0 + kappa ds / 2.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import NamedTuple

import numpy as np
import numpy.typing as npt

from arsim.arrays import FloatArray, IntArray

ArrayLike = npt.ArrayLike

_EPS = float(np.finfo(float).eps)

Pose = tuple[float, float, float]
"""A horizontal pose (x, y, heading): metres east, metres north, radians clockwise from north."""


def advance(
    x0: ArrayLike, y0: ArrayLike, heading0: ArrayLike, curvature: ArrayLike, ds: ArrayLike
) -> tuple[FloatArray, FloatArray, FloatArray]:
    """Pose (x, y, heading) after ds (m) from (x0, y0, heading0) at curvature dpsi/ds (1/m)."""
    half = 0.5 * np.asarray(curvature, dtype=float) * np.asarray(ds, dtype=float)
    chord = np.asarray(ds, dtype=float) * np.sinc(half / np.pi)
    direction = np.asarray(heading0, dtype=float) + half
    return (
        np.asarray(x0, dtype=float) + chord * np.sin(direction),
        np.asarray(y0, dtype=float) + chord * np.cos(direction),
        np.asarray(heading0, dtype=float) + 2.0 * half,
    )


def advance_scalar(
    x0: float, y0: float, heading0: float, curvature: float, ds: float
) -> tuple[float, float, float]:
    """:func:`advance` of one pose in scalar arithmetic, the same operations in the same
    order (numpy's sinc: y = pi x, sin(y) / y, y = 0 read as machine epsilon), so the same
    bits where math's sin and cos are numpy's (tested)."""
    half = 0.5 * curvature * ds
    u = math.pi * (half / math.pi)
    if u == 0.0:
        u = _EPS
    chord = ds * (math.sin(u) / u)
    direction = heading0 + half
    return x0 + chord * math.sin(direction), y0 + chord * math.cos(direction), heading0 + 2.0 * half


def chain_end(start: Pose, lengths: Sequence[float], curvatures: Sequence[float]) -> Pose:
    """Pose (x, y, heading unwrapped) at the end of :func:`chain`'s segments, as
    ``chain(...).pose_at(sum(lengths))`` gives it, in scalar arithmetic."""
    x, y, h = (float(v) for v in start)
    total = float(sum(lengths))
    s, last = 0.0, (x, y, h, float(curvatures[0]) if len(curvatures) else 0.0, 0.0)
    for length, kappa in zip(lengths, curvatures, strict=True):
        if s <= total:  # the last segment starting at or before the end holds it
            last = (x, y, h, float(kappa), s)
        x, y, h = advance_scalar(x, y, h, float(kappa), float(length))
        s += float(length)
    x0, y0, h0, kappa, s0 = last
    return advance_scalar(x0, y0, h0, kappa, total - s0)


def locate(starts: FloatArray, values: ArrayLike) -> IntArray:
    """Index of the piece holding each value: the last start <= value (first piece below it)."""
    index = np.searchsorted(starts, values, side="right") - 1
    return np.minimum(np.maximum(index, 0), len(starts) - 1)  # np.clip: the same, slower


class SegmentTable(NamedTuple):
    """Consecutive segments: start distance s0 (m), start pose and curvature (1/m) of each."""

    s0: FloatArray
    x0: FloatArray
    y0: FloatArray
    heading0: FloatArray
    curvature: FloatArray

    def pose_at(self, s: ArrayLike) -> tuple[FloatArray, FloatArray, FloatArray, FloatArray]:
        """Pose (x, y, heading unwrapped) and curvature at distances s (m) along the chain."""
        s = np.asarray(s, dtype=float)
        j = locate(self.s0, s)
        x, y, heading = advance(
            self.x0[j], self.y0[j], self.heading0[j], self.curvature[j], s - self.s0[j]
        )
        return x, y, heading, self.curvature[j]


def chain(start: Pose, lengths: Sequence[float], curvatures: Sequence[float]) -> SegmentTable:
    """Segment table of segments of the given lengths (m) and curvatures laid end to end."""
    n = len(lengths)
    s0 = np.zeros(n)
    x0 = np.empty(n)
    y0 = np.empty(n)
    h0 = np.empty(n)
    x, y, h = (float(v) for v in start)
    s = 0.0
    for i, (length, kappa) in enumerate(zip(lengths, curvatures, strict=True)):
        s0[i], x0[i], y0[i], h0[i] = s, x, y, h
        x, y, h = advance_scalar(x, y, h, float(kappa), float(length))
        s += float(length)
    return SegmentTable(s0, x0, y0, h0, np.asarray(curvatures, dtype=float).reshape(n))
