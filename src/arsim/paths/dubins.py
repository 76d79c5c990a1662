"""Dubins paths: shortest curves of bounded curvature between poses, and from a pose to a point.

Frame: x east, y north (m); heading in radians clockwise from north, so a right turn
(R) increases the heading and a left turn (L) decreases it; S is a straight. Curvature
is the heading rate dpsi/ds: +1/R on a right arc, -1/R on a left arc (1/m).

Every word is built from the circle centres in absolute coordinates (not from the
normalised textbook formulas): tangent headings come from atan2 of centre-to-centre
vectors and the straight length and tangent angle come from the same (possibly rounded)
number, so paths end on their target to rounding even when two circles are nearly
tangent. Arc angles within 1e-12 rad of a full turn are taken as zero (rounding, not a loop).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from functools import cached_property

import numpy as np
import numpy.typing as npt

from arsim.arrays import FloatArray
from arsim.errors import InputRangeError
from arsim.paths.segments import Pose, SegmentTable, chain, chain_end
from arsim.units import G0

ArrayLike = npt.ArrayLike

NOMINAL_BANK = math.radians(25.0)
"""Nominal bank angle of a transport aircraft in a turn, rad (25 deg)."""

WORDS = ("LSL", "RSR", "LSR", "RSL", "RLR", "LRL")
"""The six Dubins words between two poses."""

POINT_WORDS = ("LS", "RS", "LR", "RL")
"""The words of a shortest path from a pose to a point (final heading free)."""

_TWO_PI = 2.0 * math.pi
_FULL_TURN_EPS = 1e-12
_TANGENT_EPS = 1e-12
_COINCIDENT_EPS = 1e-9
_LOOP_EPS = 1e-6
"""A turn this close to a full circle (rad) towards a point ahead is that point read
through rounding (a point micrometres ahead), not a loop."""
_INSIDE_EPS = 1e-9
"""A point this close to a turn circle (relative to its radius) counts as inside it: the
two-turn words are tried only there (outside both circles a turn then a straight is the
shortest, and a two-turn word can only tie it through rounding)."""
_SIGN = {"L": -1.0, "R": 1.0}


def turn_radius(speed: ArrayLike, bank: ArrayLike = NOMINAL_BANK) -> FloatArray:
    """Turn radius R = V^2 / (g0 tan(phi)), m, at horizontal speed V (m/s) and bank phi (rad)."""
    v = np.asarray(speed, dtype=float)
    phi = np.asarray(bank, dtype=float)
    if np.any(~(phi > 0.0) | ~(phi < 0.5 * math.pi)):
        raise InputRangeError("bank angle must be in (0, 90) degrees", field="bank")
    if np.any(~(v >= 0.0)):
        raise InputRangeError("speed must be >= 0", field="speed")
    return v * v / (G0 * np.tan(phi))


def _mod2pi(angle: float) -> float:
    """Angle in [0, 2 pi), rad, with values a rounding below 2 pi taken as 0."""
    r = angle % _TWO_PI
    return 0.0 if r > _TWO_PI - _FULL_TURN_EPS else r


def _bearing(dx: float, dy: float) -> float:
    """Heading of the vector (dx east, dy north), rad clockwise from north."""
    return math.atan2(dx, dy)


def _centre(pose: Pose, sign: float, radius: float) -> tuple[float, float]:
    """Centre of the turn circle of a pose, m; sign +1 right turn, -1 left turn."""
    x, y, h = pose
    return x + sign * radius * math.cos(h), y - sign * radius * math.sin(h)


def _on_circle_heading(dx: float, dy: float, sign: float) -> float:
    """Heading, rad, at the point (dx, dy) from the centre of a circle flown in turn ``sign``."""
    return _bearing(dx, dy) + sign * 0.5 * math.pi


def _root(square: float, scale: float) -> float | None:
    """sqrt of a difference of squares; None when it is negative beyond rounding of scale^2."""
    if square >= 0.0:
        return math.sqrt(square)
    return 0.0 if square > -_TANGENT_EPS * scale * scale else None


Segments = tuple[float, float, float]
"""Lengths of the three letters of a word between two poses, m."""


# The words below take the headings h0, h1 (rad) of the start and end poses and the
# centres (cx0, cy0), (cx1, cy1) (m) of the start's and the end's circle of the word's
# first and last letter, so that the centres are computed once for all six words.


def _csc_same(
    h0: float, h1: float, r: float, sign: float, cx0: float, cy0: float, cx1: float, cy1: float
) -> Segments:
    """Segment lengths (m) of LSL (sign -1) or RSR (sign +1)."""
    dx, dy = cx1 - cx0, cy1 - cy0
    p = math.hypot(dx, dy)
    psi = h0 if p < _COINCIDENT_EPS else _bearing(dx, dy)
    t = _mod2pi(sign * (psi - h0))
    q = _mod2pi(sign * (h1 - psi))
    return (r * t, p, r * q)


def _csc_opposite(
    h0: float, h1: float, r: float, sign: float, cx0: float, cy0: float, cx1: float, cy1: float
) -> Segments | None:
    """Segment lengths (m) of LSR (sign -1) or RSL (sign +1); None when the circles overlap."""
    dx, dy = cx1 - cx0, cy1 - cy0
    p = _root(dx * dx + dy * dy - 4.0 * r * r, 2.0 * r)
    if p is None:
        return None
    # The centre-to-centre vector is p along the straight and 2r across it, towards -sign.
    psi = _bearing(dx, dy) + sign * math.atan2(2.0 * r, p)
    t = _mod2pi(sign * (psi - h0))
    q = _mod2pi(-sign * (h1 - psi))
    return (r * t, p, r * q)


def _ccc(
    h0: float, h1: float, r: float, sign: float, cx0: float, cy0: float, cx1: float, cy1: float
) -> Segments | None:
    """Segment lengths (m) of RLR (sign +1) or LRL (sign -1), shorter middle-circle placement.

    The middle circle's centre is 2r from both, h = sqrt(4 r^2 - d^2 / 4) off the
    centre-to-centre line of length d, on either side."""
    dx, dy = cx1 - cx0, cy1 - cy0
    d = math.hypot(dx, dy)
    h = _root(4.0 * r * r - 0.25 * d * d, 2.0 * r)
    if h is None:
        return None
    ux, uy = (dx / d, dy / d) if d > 0.0 else (math.sin(h0), math.cos(h0))
    best: Segments | None = None
    for side in (1.0, -1.0):
        mx = cx0 + 0.5 * dx + side * h * uy
        my = cy0 + 0.5 * dy - side * h * ux
        psi_a = _on_circle_heading(mx - cx0, my - cy0, sign)
        psi_b = _on_circle_heading(cx1 - mx, cy1 - my, -sign)
        t = _mod2pi(sign * (psi_a - h0))
        p = _mod2pi(-sign * (psi_b - psi_a))
        q = _mod2pi(sign * (h1 - psi_b))
        lengths = (r * t, r * p, r * q)
        if best is None or sum(lengths) < sum(best):
            best = lengths
    return best


def _pose(pose: Sequence[float], name: str) -> Pose:
    """A pose as three finite floats (x m, y m, heading rad)."""
    if len(pose) != 3:
        raise InputRangeError("a pose is (x, y, heading)", field=name)
    x, y, h = float(pose[0]), float(pose[1]), float(pose[2])
    if not (math.isfinite(x) and math.isfinite(y) and math.isfinite(h)):
        raise InputRangeError("pose must be finite", field=name)
    return (x, y, h)


def _radius(radius: float) -> float:
    """A turn radius as a positive finite float, m."""
    r = float(radius)
    if not (r > 0.0 and math.isfinite(r)):
        raise InputRangeError("turn radius must be positive and finite", field="radius")
    return r


@dataclass(frozen=True)
class DubinsPath:
    """Arcs of one radius and straights from ``start``, spelled by ``word`` (L, R, S).

    ``segments`` are the lengths (m) of the letters of ``word``, possibly zero; the path
    is sampled by arc length s in [0, length] (values outside are clipped).
    """

    start: Pose
    word: str
    segments: tuple[float, ...]
    radius: float

    @property
    def length(self) -> float:
        """Total path length, m."""
        return float(sum(self.segments))

    @property
    def curvatures(self) -> tuple[float, ...]:
        """Heading rate of each segment, 1/m (+1/R right, -1/R left, 0 straight)."""
        return tuple(_SIGN.get(c, 0.0) / self.radius for c in self.word)

    @cached_property
    def table(self) -> SegmentTable:
        """The segments as flat arrays (start distance, start pose, curvature)."""
        return chain(self.start, self.segments, self.curvatures)

    @property
    def end(self) -> Pose:
        """Final pose (x m, y m, heading rad in [0, 2 pi)): ``sample(length)`` in closed
        form, one scalar step per segment."""
        x, y, h = chain_end(self.start, self.segments, self.curvatures)
        return (x, y, h % _TWO_PI)

    def sample(self, s: ArrayLike) -> tuple[FloatArray, FloatArray, FloatArray]:
        """Position x, y (m) and heading (rad in [0, 2 pi)) at arc lengths s (m)."""
        x, y, h, _ = self.table.pose_at(np.clip(np.asarray(s, dtype=float), 0.0, self.length))
        return x, y, np.mod(h, _TWO_PI)

    def curvature(self, s: ArrayLike) -> FloatArray:
        """Heading rate dpsi/ds, 1/m, at arc lengths s (m); the later segment at a junction."""
        return self.table.pose_at(np.clip(np.asarray(s, dtype=float), 0.0, self.length))[3]


def word_segments(
    start: Sequence[float], end: Sequence[float], radius: float, word: str
) -> tuple[float, ...] | None:
    """Segment lengths (m) of one of the six Dubins words, or None when it is infeasible."""
    a, b, r = _pose(start, "start"), _pose(end, "end"), _radius(radius)
    if word not in WORDS:
        raise InputRangeError(f"unknown Dubins word {word!r}, expected one of {WORDS}")
    return _segments(a, b, r, word)


def _segments(a: Pose, b: Pose, r: float, word: str) -> Segments | None:
    """Segment lengths of ``word`` between validated poses a and b at radius r, m."""
    first, last = _SIGN[word[0]], _SIGN[word[2]]
    c0, c1 = _centre(a, first, r), _centre(b, last, r)
    if word[1] == "S":
        csc = _csc_same if first == last else _csc_opposite
        return csc(a[2], b[2], r, first, *c0, *c1)
    return _ccc(a[2], b[2], r, first, *c0, *c1)


def word_path(
    start: Sequence[float], end: Sequence[float], radius: float, word: str
) -> DubinsPath | None:
    """The Dubins path of one given word between two poses, or None when it is infeasible."""
    segments = word_segments(start, end, radius, word)
    if segments is None:
        return None
    return DubinsPath(_pose(start, "start"), word, segments, _radius(radius))


def word_length(start: Sequence[float], end: Sequence[float], radius: float, word: str) -> float:
    """Length (m) of one of the six Dubins words between two poses; inf when infeasible."""
    segments = word_segments(start, end, radius, word)
    return math.inf if segments is None else float(sum(segments))


def shortest_path(start: Sequence[float], end: Sequence[float], radius: float) -> DubinsPath:
    """Shortest path of turn radius ``radius`` (m) from pose ``start`` to pose ``end``."""
    a, b, r = _pose(start, "start"), _pose(end, "end"), _radius(radius)
    if _same_point(a, b[0], b[1], r) and _mod2pi(b[2] - a[2]) == 0.0:
        return DubinsPath(a, "LSL", (0.0, 0.0, 0.0), r)
    word, segments = _shortest(a, b, r)
    return DubinsPath(a, word, segments, r)


def _shortest(a: Pose, b: Pose, r: float) -> tuple[str, Segments]:
    """The shortest of the six words between validated poses (the first of equals in
    ``WORDS``' order), from the four turn circle centres computed once."""
    h0, h1 = a[2], b[2]
    lx0, ly0 = _centre(a, -1.0, r)
    rx0, ry0 = _centre(a, 1.0, r)
    lx1, ly1 = _centre(b, -1.0, r)
    rx1, ry1 = _centre(b, 1.0, r)
    candidates = (
        ("LSL", _csc_same(h0, h1, r, -1.0, lx0, ly0, lx1, ly1)),
        ("RSR", _csc_same(h0, h1, r, 1.0, rx0, ry0, rx1, ry1)),
        ("LSR", _csc_opposite(h0, h1, r, -1.0, lx0, ly0, rx1, ry1)),
        ("RSL", _csc_opposite(h0, h1, r, 1.0, rx0, ry0, lx1, ly1)),
        ("RLR", _ccc(h0, h1, r, 1.0, rx0, ry0, rx1, ry1)),
        ("LRL", _ccc(h0, h1, r, -1.0, lx0, ly0, lx1, ly1)),
    )
    best: tuple[str, Segments] | None = None
    best_length = math.inf
    for word, segments in candidates:
        if segments is not None and (best is None or float(sum(segments)) < best_length):
            best, best_length = (word, segments), float(sum(segments))
    assert best is not None  # LSL and RSR always exist
    return best


def _same_point(start: Pose, px: float, py: float, r: float) -> bool:
    """Whether (px, py) is the start position, to 0.1 micrometre (or 1e-9 of the radius).

    Then the path has length zero: the tangent constructions would read a point on the
    start circle, a rounding away, as a full turn away (and a pose-to-pose path as a loop).
    """
    return math.hypot(px - start[0], py - start[1]) <= min(1e-7, _COINCIDENT_EPS * r)


def _turn_straight(start: Pose, px: float, py: float, r: float, sign: float) -> DubinsPath | None:
    """Turn ``sign`` then straight to (px, py); None when the point is inside that circle."""
    cx, cy = _centre(start, sign, r)
    dx, dy = px - cx, py - cy
    p = _root(dx * dx + dy * dy - r * r, r)
    if p is None:
        return None
    # The centre-to-point vector is p along the straight and r across it, towards -sign.
    psi = _bearing(dx, dy) + sign * math.atan2(r, p)
    t = _mod2pi(sign * (psi - start[2]))
    ahead = (px - start[0]) * math.sin(start[2]) + (py - start[1]) * math.cos(start[2])
    if t > _TWO_PI - _LOOP_EPS and ahead > 0.0:  # a point micrometres ahead: no loop
        t = 0.0
    return DubinsPath(start, ("R" if sign > 0 else "L") + "S", (r * t, p), r)


def _inside_a_turn_circle(start: Pose, px: float, py: float, r: float) -> bool:
    """Whether (px, py) is within r (1 + ``_INSIDE_EPS``) of either turn circle's centre."""
    return any(
        math.hypot(px - cx, py - cy) < r * (1.0 + _INSIDE_EPS)
        for cx, cy in (_centre(start, sign, r) for sign in (-1.0, 1.0))
    )


def _turn_turn(start: Pose, px: float, py: float, r: float, sign: float) -> DubinsPath | None:
    """Turn ``sign`` then the other way to end on (px, py); None when no such pair exists."""
    cx0, cy0 = _centre(start, sign, r)
    dx, dy = px - cx0, py - cy0
    d = math.hypot(dx, dy)
    if d < r * (1.0 - _TANGENT_EPS) or d > 3.0 * r * (1.0 + _TANGENT_EPS):
        return None
    # Second centre: 2r from the first and r from the point (intersection of two circles).
    a = (3.0 * r * r + d * d) / (2.0 * d)
    h = math.sqrt(max(4.0 * r * r - a * a, 0.0))
    ux, uy = dx / d, dy / d
    word = ("R" if sign > 0 else "L") + ("L" if sign > 0 else "R")
    best: DubinsPath | None = None
    for side in (1.0, -1.0):
        mx, my = cx0 + a * ux + side * h * uy, cy0 + a * uy - side * h * ux
        psi_a = _on_circle_heading(mx - cx0, my - cy0, sign)
        psi_p = _on_circle_heading(px - mx, py - my, -sign)
        t = _mod2pi(sign * (psi_a - start[2]))
        q = _mod2pi(-sign * (psi_p - psi_a))
        path = DubinsPath(start, word, (r * t, r * q), r)
        if best is None or path.length < best.length:
            best = path
    return best


def path_to_point(
    start: Sequence[float], point: Sequence[float], radius: float, *, transit_only: bool = False
) -> DubinsPath:
    """Shortest path of turn radius ``radius`` (m) from a pose to a point (x, y), heading free.

    The candidates are a turn then a straight (LS, RS: the paper's transit towards a
    waypoint) and two opposite turns (LR, RL) (Bui, Soueres, Boissonnat and Laumond 1994);
    the latter win only for a point inside one of the two turn circles, where they beat
    turning the long way round. ``transit_only=True`` keeps the paper's turn then
    straight everywhere: a point inside one turn circle is reached by turning the other way.
    """
    a, r = _pose(start, "start"), _radius(radius)
    if len(point) != 2 or not all(math.isfinite(float(v)) for v in point):
        raise InputRangeError("a point is two finite numbers (x, y)", field="point")
    px, py = float(point[0]), float(point[1])
    if _same_point(a, px, py, r):
        return DubinsPath(a, "LS", (0.0, 0.0), r)
    candidates = [_turn_straight(a, px, py, r, s) for s in (-1.0, 1.0)]
    if not transit_only and _inside_a_turn_circle(a, px, py, r):
        candidates += [_turn_turn(a, px, py, r, s) for s in (-1.0, 1.0)]
    paths = [c for c in candidates if c is not None]
    return min(paths, key=lambda c: c.length)
