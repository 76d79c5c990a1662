"""Dubins paths: hand-checked cases, then properties (hypothesis) over random poses."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from arsim.errors import InputRangeError
from arsim.paths.dubins import (
    WORDS,
    DubinsPath,
    path_to_point,
    shortest_path,
    turn_radius,
    word_length,
    word_path,
)
from arsim.units import G0, KT

TWO_PI = 2.0 * math.pi


def heading_gap(a: float | np.ndarray, b: float | np.ndarray) -> np.ndarray:
    """Smallest absolute difference between headings, rad (modulo 2 pi)."""
    d = np.mod(np.asarray(a) - np.asarray(b), TWO_PI)
    return np.minimum(d, TWO_PI - d)


def tol(r: float, start: tuple[float, ...] = (0.0, 0.0)) -> float:
    """Position and length tolerance (m) of a path of turn radius r (m) from ``start``.

    Where a tangent degenerates (a straight of zero length between circles 2r apart, a
    point on a turn circle) the tangent length sqrt(d^2 - 4 r^2) takes the rounding of
    d^2, about 4 r eps (|x| + r) from centres at coordinates x: it is then good to
    2 sqrt(eps r (|x| + r)), micrometres at aircraft radii and airport distances.
    """
    scale = max(abs(start[0]), abs(start[1])) + r
    return 1e-6 + 2.0 * math.sqrt(np.finfo(float).eps * r * scale)


def assert_ends_at(path: DubinsPath, pose: tuple[float, ...]) -> None:
    x, y, h = path.end
    assert math.hypot(x - pose[0], y - pose[1]) < tol(path.radius, path.start)
    if len(pose) == 3:
        assert heading_gap(h, pose[2]) < 1e-9


def assert_continuous(path: DubinsPath, n: int = 4001) -> None:
    """Dense samples move at most ds in position and ds / R in heading."""
    s = np.linspace(0.0, path.length, n)
    ds = s[1] - s[0] if n > 1 else 0.0
    x, y, h = path.sample(s)
    steps = np.hypot(np.diff(x), np.diff(y))
    assert np.all(steps <= ds * (1 + 1e-9) + 1e-9)
    assert np.all(heading_gap(h[1:], h[:-1]) <= ds / path.radius * (1 + 1e-9) + 1e-12)
    assert x[0] == pytest.approx(path.start[0]) and y[0] == pytest.approx(path.start[1])
    assert heading_gap(h[0], path.start[2]) < 1e-12


# -- turn radius ---------------------------------------------------------------------------


def test_turn_radius_at_250_kt_and_25_degrees() -> None:
    # 250 kt = 250 * 1852 / 3600 = 128.6111 m/s; tan(25 deg) = 0.4663077;
    # R = 128.6111^2 / (9.80665 * 0.4663077) = 16540.82 / 4.572918 = 3617.1 m.
    assert turn_radius(250 * KT) == pytest.approx(3617.1, abs=0.1)


def test_turn_radius_broadcasts_and_checks_bank() -> None:
    r = turn_radius(np.array([100.0, 200.0]), np.radians([[30.0], [45.0]]))
    assert r.shape == (2, 2)
    assert r[1, 0] == pytest.approx(100.0**2 / G0)
    assert r[0, 1] == pytest.approx(4 * r[0, 0])
    with pytest.raises(InputRangeError):
        turn_radius(100.0, 0.0)
    with pytest.raises(InputRangeError):
        turn_radius(100.0, math.pi / 2)


# -- hand-checkable paths --------------------------------------------------------------------

R = 1000.0


def test_straight_ahead_north() -> None:
    path = shortest_path((0, 0, 0), (0, 5000, 0), R)
    assert path.length == pytest.approx(5000.0)
    assert path.word[1] == "S"
    assert path.segments[0] == 0.0 and path.segments[2] == 0.0
    x, y, _ = path.sample([0.0, 2500.0, 5000.0])
    np.testing.assert_allclose(x, 0.0, atol=1e-9)
    np.testing.assert_allclose(y, [0.0, 2500.0, 5000.0])


def test_straight_ahead_east_uses_x_as_east() -> None:
    path = shortest_path((0, 0, math.pi / 2), (3000, 0, math.pi / 2), R)
    assert path.length == pytest.approx(3000.0)
    x, y, _ = path.sample(1000.0)
    assert (float(x), float(y)) == pytest.approx((1000.0, 0.0))


@pytest.mark.parametrize(
    ("end", "turn"),
    [((R, R, math.pi / 2), "R"), ((-R, R, -math.pi / 2), "L")],
)
def test_quarter_turns(end: tuple[float, float, float], turn: str) -> None:
    # Heading north, a right turn ends heading east at (R, R) (centre (R, 0)); a left
    # turn ends heading west at (-R, R). Length pi R / 2 either way.
    path = shortest_path((0, 0, 0), end, R)
    assert path.length == pytest.approx(math.pi * R / 2)
    assert turn in path.word
    assert path.curvature(1.0) == pytest.approx(1 / R if turn == "R" else -1 / R)
    x, y, h = path.sample(math.pi * R / 4)  # half way: 45 degrees round the circle
    c = R * (1 - math.cos(math.pi / 4))
    assert float(x) == pytest.approx(c if turn == "R" else -c)
    assert float(y) == pytest.approx(R * math.sin(math.pi / 4))
    assert heading_gap(h, math.pi / 4 if turn == "R" else -math.pi / 4) < 1e-12


@pytest.mark.parametrize("side", [1.0, -1.0])
def test_u_turn(side: float) -> None:
    path = shortest_path((0, 0, 0), (side * 2 * R, 0, math.pi), R)
    assert path.length == pytest.approx(math.pi * R)
    assert ("R" if side > 0 else "L") in path.word
    assert_ends_at(path, (side * 2 * R, 0, math.pi))


def test_coincident_poses_give_a_zero_length_path() -> None:
    path = shortest_path((10.0, -20.0, 1.0), (10.0, -20.0, 1.0 + TWO_PI), R)
    assert path.length == 0.0
    x, y, _ = path.sample(np.array([0.0, 1.0]))
    np.testing.assert_allclose(x, 10.0)
    np.testing.assert_allclose(y, -20.0)


def test_turn_on_the_spot_is_a_ccc_word() -> None:
    # Same point, opposite heading: the shortest path is RLR or LRL of length 7 pi R / 3.
    path = shortest_path((0, 0, 0), (0, 0, math.pi), R)
    assert path.word in ("RLR", "LRL")
    assert path.length == pytest.approx(7 * math.pi * R / 3)
    assert_ends_at(path, (0, 0, math.pi))


def test_close_poses_need_ccc_and_far_ones_cannot_use_it() -> None:
    assert word_length((0, 0, 0), (0, 100 * R, 0), R, "RLR") == math.inf
    assert word_path((0, 0, 0), (0, 100 * R, 0), R, "LRL") is None
    assert word_length((0, 0, 0), (3 * R, 0, 0), R, "LSR") < math.inf
    assert word_length((0, 0, 0), (-R, 0, math.pi), R, "LSR") == math.inf  # circles overlap


def test_sample_is_vectorised_and_clipped() -> None:
    path = shortest_path((0, 0, 0), (4 * R, 3 * R, 2.0), R)
    s = np.linspace(-10.0, path.length + 10.0, 12).reshape(3, 4)
    x, y, h = path.sample(s)
    assert x.shape == y.shape == h.shape == (3, 4)
    assert (x[0, 0], y[0, 0]) == (0.0, 0.0)
    assert math.hypot(x[-1, -1] - 4 * R, y[-1, -1] - 3 * R) < 1e-6
    assert np.all((h >= 0) & (h < TWO_PI))


def test_bad_inputs_raise() -> None:
    with pytest.raises(InputRangeError):
        shortest_path((0, 0, 0), (1, 1, 0), 0.0)
    with pytest.raises(InputRangeError):
        shortest_path((0, 0, math.nan), (1, 1, 0), R)
    with pytest.raises(InputRangeError):
        word_length((0, 0, 0), (1, 1, 0), R, "SSS")


# -- path to a point -------------------------------------------------------------------------


def test_point_after_a_quarter_turn() -> None:
    # Tangent from (R + 500, R) to the right circle centred (R, 0) touches it at (R, R).
    path = path_to_point((0, 0, 0), (R + 500, R), R)
    assert path.word == "RS"
    assert path.segments == pytest.approx((math.pi * R / 2, 500.0))
    assert heading_gap(path.end[2], math.pi / 2) < 1e-12


def test_point_straight_ahead_and_on_the_start() -> None:
    path = path_to_point((5, 5, 0.3), (5 + 1000 * math.sin(0.3), 5 + 1000 * math.cos(0.3)), R)
    assert path.length == pytest.approx(1000.0)
    assert path.segments[0] == pytest.approx(0.0, abs=1e-9)
    assert path_to_point((5, 5, 0.3), (5, 5), R).length == 0.0


@pytest.mark.parametrize("transit_only", [False, True])
@pytest.mark.parametrize("point", [(0.5 * R, 0.0), (R, -0.5 * R), (1.9 * R, 0.1 * R)])
def test_point_inside_the_right_circle_turns_left_first(
    point: tuple[float, float], transit_only: bool
) -> None:
    path = path_to_point((0, 0, 0), point, R, transit_only=transit_only)
    assert path.word[0] == "L"
    assert np.isfinite(path.length)
    assert_ends_at(path, point)
    assert_continuous(path)
    if transit_only:
        assert path.word == "LS"


def test_double_turn_beats_the_long_transit_inside_the_circle() -> None:
    turn_turn = path_to_point((0, 0, 0), (R, -0.5 * R), R)
    transit = path_to_point((0, 0, 0), (R, -0.5 * R), R, transit_only=True)
    assert turn_turn.word == "LR"
    assert turn_turn.length < transit.length


# -- properties ------------------------------------------------------------------------------

coord = st.floats(-20_000.0, 20_000.0, allow_nan=False)
heading = st.floats(-2 * TWO_PI, 2 * TWO_PI, allow_nan=False)
radius = st.floats(50.0, 5_000.0, allow_nan=False)
pose = st.tuples(coord, coord, heading)


@st.composite
def pose_pairs(draw: st.DrawFn) -> tuple[tuple[float, ...], tuple[float, ...], float]:
    """Random pairs, plus near-degenerate ones: close, collinear, on the start circle."""
    r = draw(radius)
    start = draw(pose)
    kind = draw(st.sampled_from(["free", "near", "collinear", "on-circle", "same-point"]))
    if kind == "free":
        end = draw(pose)
    elif kind == "near":
        scale = draw(st.sampled_from([0.01, 1.0, 4.0]))
        dx, dy = draw(st.tuples(*[st.floats(-scale * r, scale * r)] * 2))
        end = (start[0] + dx, start[1] + dy, draw(heading))
    elif kind == "collinear":
        d = draw(st.floats(0.0, 30_000.0))
        end = (start[0] + d * math.sin(start[2]), start[1] + d * math.cos(start[2]), start[2])
    elif kind == "on-circle":
        sign, angle = draw(st.sampled_from([-1.0, 1.0])), draw(st.floats(0.0, TWO_PI))
        cx = start[0] + sign * r * math.cos(start[2])
        cy = start[1] - sign * r * math.sin(start[2])
        h = start[2] + sign * angle
        end = (cx - sign * r * math.cos(h), cy + sign * r * math.sin(h), h)
    else:
        end = (start[0], start[1], draw(heading))
    return start, end, r


@settings(max_examples=300, deadline=None)
@given(pose_pairs())
def test_shortest_path_properties(case: tuple[tuple[float, ...], tuple[float, ...], float]) -> None:
    start, end, r = case
    path = shortest_path(start, end, r)
    assert_ends_at(path, end)
    assert path.length >= math.hypot(end[0] - start[0], end[1] - start[1]) - 1e-6
    assert_continuous(path, n=1001)
    for word in WORDS:
        assert path.length <= word_length(start, end, r, word) + 1e-9
        other = word_path(start, end, r, word)
        if other is not None:
            assert_ends_at(other, end)


@st.composite
def pose_points(draw: st.DrawFn) -> tuple[tuple[float, ...], tuple[float, float], float]:
    """Random pose and point, the point often within a few turn radii."""
    r = draw(radius)
    start = draw(pose)
    scale = draw(st.sampled_from([0.5, 1.0, 3.0, 20.0]))
    dx, dy = draw(st.tuples(*[st.floats(-scale * r, scale * r)] * 2))
    return start, (start[0] + dx, start[1] + dy), r


@settings(max_examples=300, deadline=None)
@given(pose_points(), st.booleans())
def test_path_to_point_properties(
    case: tuple[tuple[float, ...], tuple[float, float], float], transit_only: bool
) -> None:
    start, point, r = case
    path = path_to_point(start, point, r, transit_only=transit_only)
    assert_ends_at(path, point)
    assert path.word[0] in "LR" and path.radius == r
    assert path.curvatures[0] == (1 if path.word[0] == "R" else -1) / r
    if path.segments[0] > 0:
        assert path.curvature(0.0) == path.curvatures[0]
    assert path.length >= math.hypot(point[0] - start[0], point[1] - start[1]) - 1e-6
    assert_continuous(path, n=1001)
    h = start[2]
    gaps = [
        math.hypot(
            point[0] - start[0] - k * r * math.cos(h), point[1] - start[1] + k * r * math.sin(h)
        )
        for k in (-1.0, 1.0)
    ]
    if transit_only or min(gaps) > r * (1 + 1e-9):
        assert path.word[1] == "S"  # outside both turn circles: the paper's turn then straight


@settings(max_examples=40, deadline=None)
@given(pose_points())
def test_path_to_point_is_the_best_final_heading(
    case: tuple[tuple[float, ...], tuple[float, float], float],
) -> None:
    # Free final heading is never longer than any fixed one (a 1-degree grid), and the
    # shortest Dubins path with the free path's own final heading is exactly as long.
    start, point, r = case
    free = path_to_point(start, point, r)
    step = TWO_PI / 360
    fixed = min(shortest_path(start, (*point, k * step), r).length for k in range(360))
    assert free.length <= fixed + tol(r, start)
    same = shortest_path(start, (*point, free.end[2]), r)
    assert same.length == pytest.approx(free.length, abs=tol(r, start))


coord = st.floats(-2e4, 2e4, allow_nan=False)
angle = st.floats(-10.0, 10.0, allow_nan=False)


@settings(max_examples=300, deadline=None)
@given(coord, coord, angle, st.one_of(st.just(0.0), st.floats(-1e-2, 1e-2)),
       st.one_of(st.just(0.0), st.floats(0.0, 3e4)))  # fmt: skip
def test_scalar_advance_is_the_array_advance_to_the_bit(
    x: float, y: float, h: float, kappa: float, ds: float
) -> None:
    """The planner's scalar step and the tables' array step give the same bits, so a
    pose found in scalar arithmetic is the pose the reference's tables hold."""
    from arsim.paths.segments import advance, advance_scalar

    array = tuple(float(v) for v in advance(x, y, h, kappa, ds))
    assert advance_scalar(x, y, h, kappa, ds) == array


@settings(max_examples=300, deadline=None)
@given(coord, coord, angle, coord, coord, angle, st.floats(300.0, 5000.0))
def test_end_pose_in_closed_form_is_the_sampled_end(
    x0: float, y0: float, h0: float, x1: float, y1: float, h1: float, r: float
) -> None:
    start = (x0, y0, h0)
    for path in (shortest_path(start, (x1, y1, h1), r), path_to_point(start, (x1, y1), r)):
        x, y, h = path.sample(path.length)
        assert path.end == (float(x), float(y), float(h))


def test_the_shortest_path_is_the_first_shortest_word_to_the_bit() -> None:
    """shortest_path builds the four circle centres once for all six words; each word's
    segments are then what word_segments gives of that word alone (the same bits), and
    the path is the first of the shortest in WORDS' order."""
    from arsim.paths.dubins import word_segments

    rng = np.random.default_rng(14)
    for n in range(3000):
        r = float(rng.uniform(100.0, 3000.0))
        a = (*rng.uniform(-2e4, 2e4, 2), float(rng.uniform(-7.0, 7.0)))
        if n % 3 == 0:  # near: the CCC words compete
            b = (a[0] + rng.uniform(-3 * r, 3 * r), a[1] + rng.uniform(-3 * r, 3 * r), 1.0)
        elif n % 3 == 1:  # ahead on the same heading: a straight
            d = float(rng.uniform(0.0, 2e4))
            b = (a[0] + d * math.sin(a[2]), a[1] + d * math.cos(a[2]), a[2])
        else:
            b = (*rng.uniform(-2e4, 2e4, 2), float(rng.uniform(-7.0, 7.0)))
        path = shortest_path(a, b, r)
        lengths = {}
        for w in WORDS:
            seg = word_segments(a, b, r, w)
            if seg is not None:
                lengths[w] = float(sum(seg))
        assert path.segments == word_segments(a, b, r, path.word)
        assert path.length == min(lengths.values())
        assert next(w for w in WORDS if lengths.get(w) == path.length) == path.word


def test_a_point_micrometres_dead_ahead_is_not_a_loop_away() -> None:
    """Rounding once read a point 10 um ahead as a full turn then 10 um (found by hypothesis)."""
    for ahead in (1e-6, 1e-5, 1e-4, 1e-3):
        path = path_to_point((0.0, 0.0, 0.0), (0.0, ahead), 721.2258187604817)
        assert path.length == pytest.approx(ahead, abs=tol(path.radius))


def test_a_point_ahead_outside_both_circles_is_reached_turn_then_straight() -> None:
    # 1 cm dead ahead of a 50 m turn: the two-turn word LR (two arcs of 2.9 and 7.1 mm)
    # is 2e-12 m shorter than the straight through rounding alone (hypothesis found it).
    path = path_to_point((0.0, 0.0, 0.0), (0.0, 0.01), 50.0)
    assert path.word[1] == "S" and path.length == pytest.approx(0.01, abs=1e-9)
