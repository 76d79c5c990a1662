"""The Dubins legs and their speed schedule compiled: numba ports of the Python reference.

Each function below mirrors one Python function, the same operations in the same order
(no fastmath), so that it gives the same bits (``tests/test_dubins_kernel.py``):

==================  ============================================================
``py_hypot``        ``math.hypot`` of two numbers (CPython's own vector_norm, not
                    the C library's hypot: 3.11's, or 3.12's from Python 3.12)
``py_sum``          ``sum`` of floats (plain before Python 3.12, Neumaier after)
``csc_same``        :func:`arsim.paths.dubins._csc_same`
``csc_opposite``    :func:`arsim.paths.dubins._csc_opposite`
``ccc``             :func:`arsim.paths.dubins._ccc`
``shortest``        :func:`arsim.paths.dubins.shortest_path` (validated poses)
``turn_straight``   :func:`arsim.paths.dubins._turn_straight`
``turn_turn``       :func:`arsim.paths.dubins._turn_turn`
``to_point``        :func:`arsim.paths.dubins.path_to_point` (validated pose)
``end_heading``     ``DubinsPath.end[2]`` of a two-letter path (``chain_end``)
``legs``            :func:`arsim.paths.schedule.plan_legs`
``duration``        :func:`arsim.paths.schedule.schedule_duration` (``speed_pieces``)
``route_duration``  ``schedule_duration`` of ``plan_legs``' legs, in one call
==================  ============================================================

The trigonometric functions are the C library's in both (CPython's math module and
numba call it; numpy is not involved). Words are numbered as in ``WORDS`` (0-5) and
``POINT_WORDS`` (0-3) of :mod:`arsim.paths.dubins`, -1 for none; an infeasible word's
lengths are NaN. The tolerances are those of :mod:`arsim.paths.dubins` (tested equal):
numba compiles module constants in, and its cache keys on this file only.

Compiled on first use and cached on disk (``cache=True``, in ``__pycache__`` beside this
file or numba's user cache). Imported only when :mod:`arsim.paths.schedule` first plans
with it: importing numba costs some tenths of a second.
"""

from __future__ import annotations

import math
import sys

import numpy as np
from numba import njit

from arsim.arrays import FloatArray, IntArray

TWO_PI = 2.0 * math.pi
FULL_TURN_EPS = 1e-12
TANGENT_EPS = 1e-12
COINCIDENT_EPS = 1e-9
LOOP_EPS = 1e-6
INSIDE_EPS = 1e-9
SAME_POINT_M = 1e-7
T27 = 134217729.0  # 2**27 + 1: Veltkamp's splitter
DBL_MIN = sys.float_info.min
PY312 = sys.version_info >= (3, 12)
NAN = math.nan

# -- Python's arithmetic --------------------------------------------------------------------


@njit(cache=True)
def _norm311(ax: float, ay: float, scale: float) -> float:
    """CPython 3.11 vector_norm of (ax, ay) >= 0 scaled by the power of two ``scale``."""
    csum, frac1, frac2, frac3 = 1.0, 0.0, 0.0, 0.0
    for v in (ax, ay):
        x = v * scale
        t = x * T27
        hi = t - (t - x)
        lo = x - hi
        x = hi * hi
        old = csum
        csum += x
        frac1 += (old - csum) + x
        x = 2.0 * hi * lo
        old = csum
        csum += x
        frac2 += (old - csum) + x
        frac3 += lo * lo
    h = math.sqrt(csum - 1.0 + (frac1 + frac2 + frac3))
    t = h * T27
    hi = t - (t - h)
    lo = h - hi
    x = -hi * hi
    old = csum
    csum += x
    frac1 += (old - csum) + x
    x = -2.0 * hi * lo
    old = csum
    csum += x
    frac2 += (old - csum) + x
    x = -lo * lo
    old = csum
    csum += x
    frac3 += (old - csum) + x
    x = csum - 1.0 + (frac1 + frac2 + frac3)
    return (h + x / (2.0 * h)) / scale


@njit(cache=True)
def _two_product(x: float, y: float) -> tuple[float, float]:
    """x * y and its rounding error, exactly (Dekker's product, as CPython's fma)."""
    z = x * y
    t = x * T27
    xh = t - (t - x)
    xl = x - xh
    t = y * T27
    yh = t - (t - y)
    yl = y - yh
    return z, ((xh * yh - z) + xh * yl + xl * yh) + xl * yl


@njit(cache=True)
def _norm312(ax: float, ay: float, scale: float) -> float:
    """CPython 3.12 vector_norm of (ax, ay) >= 0 scaled by the power of two ``scale``."""
    csum, frac1, frac2 = 1.0, 0.0, 0.0
    for v in (ax, ay):
        x = v * scale
        hi, lo = _two_product(x, x)
        s = csum + hi
        frac2 += hi - (s - csum)
        csum = s
        frac1 += lo
    h = math.sqrt(csum - 1.0 + (frac1 + frac2))
    hi, lo = _two_product(-h, h)
    s = csum + hi
    frac2 += hi - (s - csum)
    csum = s
    frac1 += lo
    x = csum - 1.0 + (frac1 + frac2)
    h += x / (2.0 * h)
    return h / scale


@njit(cache=True)
def py_hypot(x: float, y: float) -> float:
    """math.hypot(x, y) to the bit: sqrt(x^2 + y^2) correctly rounded the way CPython does."""
    ax, ay = abs(x), abs(y)
    big = 0.0
    if ax > big:
        big = ax
    if ay > big:
        big = ay
    if math.isinf(big):
        return big
    if math.isnan(ax) or math.isnan(ay):
        return NAN
    if big == 0.0:
        return big
    max_e = math.frexp(big)[1]
    if PY312:
        if max_e < -1023:  # subnormal: scaled to normals first
            ax, ay, big = ax / DBL_MIN, ay / DBL_MIN, big / DBL_MIN
            max_e = math.frexp(big)[1]
            return DBL_MIN * _norm312(ax, ay, math.ldexp(1.0, -max_e))
        return _norm312(ax, ay, math.ldexp(1.0, -max_e))
    if max_e < -1023:
        csum, frac1 = 1.0, 0.0
        for v in (ax, ay):
            q = v / big
            q = q * q
            old = csum
            csum += q
            frac1 += (old - csum) + q
        return big * math.sqrt(csum - 1.0 + frac1)
    return _norm311(ax, ay, math.ldexp(1.0, -max_e))


@njit(cache=True)
def _add(total: float, comp: float, x: float) -> tuple[float, float]:
    """One step of sum(): total + x, and the Neumaier compensation from Python 3.12."""
    if not PY312:
        return total + x, comp
    t = total + x
    if abs(total) >= abs(x):
        comp += (total - t) + x
    else:
        comp += (x - t) + total
    return t, comp


@njit(cache=True)
def _compensated(total: float, comp: float) -> float:
    """The end of sum(): the compensation added when nonzero and finite."""
    return total + comp if comp != 0.0 and math.isfinite(comp) else total


@njit(cache=True)
def py_sum(values: FloatArray, n: int) -> float:
    """sum(values[:n]) of floats to the bit (0 + the first, then plain or Neumaier)."""
    if n == 0:
        return 0.0
    total, comp = 0.0 + values[0], 0.0
    for i in range(1, n):
        total, comp = _add(total, comp, values[i])
    return _compensated(total, comp)


@njit(cache=True)
def _sum3(a: float, b: float, c: float) -> float:
    """sum((a, b, c)) to the bit."""
    total, comp = _add(0.0 + a, 0.0, b)
    total, comp = _add(total, comp, c)
    return _compensated(total, comp)


@njit(cache=True)
def _mod2pi(angle: float) -> float:
    """Angle in [0, 2 pi), rad, a rounding below 2 pi taken as 0 (dubins._mod2pi)."""
    r = angle % TWO_PI
    return 0.0 if r > TWO_PI - FULL_TURN_EPS else r


@njit(cache=True)
def _root(square: float, scale: float) -> float:
    """sqrt of a difference of squares, NaN when negative beyond rounding (dubins._root)."""
    if square >= 0.0:
        return math.sqrt(square)
    return 0.0 if square > -TANGENT_EPS * scale * scale else NAN


@njit(cache=True)
def _centre(x: float, y: float, h: float, sign: float, r: float) -> tuple[float, float]:
    """Centre (m) of the turn circle ``sign`` (+1 right) of the pose (x, y, h) (dubins._centre)."""
    return x + sign * r * math.cos(h), y - sign * r * math.sin(h)


@njit(cache=True)
def _on_circle(dx: float, dy: float, sign: float) -> float:
    """Heading (rad) at (dx, dy) from a circle's centre flown in turn ``sign``."""
    return math.atan2(dx, dy) + sign * 0.5 * math.pi


# -- pose to pose ---------------------------------------------------------------------------


@njit(cache=True)
def csc_same(h0: float, h1: float, r: float, sign: float, cx0: float, cy0: float,
             cx1: float, cy1: float) -> tuple[float, float, float]:  # fmt: skip
    """Segment lengths (m) of LSL (sign -1) or RSR (+1) from the circle centres (m)."""
    dx, dy = cx1 - cx0, cy1 - cy0
    p = py_hypot(dx, dy)
    psi = h0 if p < COINCIDENT_EPS else math.atan2(dx, dy)
    return r * _mod2pi(sign * (psi - h0)), p, r * _mod2pi(sign * (h1 - psi))


@njit(cache=True)
def csc_opposite(h0: float, h1: float, r: float, sign: float, cx0: float, cy0: float,
                 cx1: float, cy1: float) -> tuple[float, float, float]:  # fmt: skip
    """Segment lengths (m) of LSR (sign -1) or RSL (+1); NaN when the circles overlap."""
    dx, dy = cx1 - cx0, cy1 - cy0
    p = _root(dx * dx + dy * dy - 4.0 * r * r, 2.0 * r)
    if math.isnan(p):
        return NAN, NAN, NAN
    psi = math.atan2(dx, dy) + sign * math.atan2(2.0 * r, p)
    return r * _mod2pi(sign * (psi - h0)), p, r * _mod2pi(-sign * (h1 - psi))


@njit(cache=True)
def ccc(h0: float, h1: float, r: float, sign: float, cx0: float, cy0: float,
        cx1: float, cy1: float) -> tuple[float, float, float]:  # fmt: skip
    """Segment lengths (m) of RLR (sign +1) or LRL (-1), the shorter middle circle; NaN
    when the circles are more than 4 r apart."""
    dx, dy = cx1 - cx0, cy1 - cy0
    d = py_hypot(dx, dy)
    h = _root(4.0 * r * r - 0.25 * d * d, 2.0 * r)
    if math.isnan(h):
        return NAN, NAN, NAN
    if d > 0.0:
        ux, uy = dx / d, dy / d
    else:
        ux, uy = math.sin(h0), math.cos(h0)
    best = (NAN, NAN, NAN)
    best_length = NAN
    for side in (1.0, -1.0):
        mx = cx0 + 0.5 * dx + side * h * uy
        my = cy0 + 0.5 * dy - side * h * ux
        psi_a = _on_circle(mx - cx0, my - cy0, sign)
        psi_b = _on_circle(cx1 - mx, cy1 - my, -sign)
        t = _mod2pi(sign * (psi_a - h0))
        p = _mod2pi(-sign * (psi_b - psi_a))
        q = _mod2pi(sign * (h1 - psi_b))
        length = _sum3(r * t, r * p, r * q)
        if side == 1.0 or length < best_length:
            best, best_length = (r * t, r * p, r * q), length
    return best


@njit(cache=True)
def _same_point(x0: float, y0: float, px: float, py: float, r: float) -> bool:
    """Whether (px, py) is (x0, y0) to 0.1 micrometre or 1e-9 r (dubins._same_point)."""
    limit = COINCIDENT_EPS * r if COINCIDENT_EPS * r < SAME_POINT_M else SAME_POINT_M
    return py_hypot(px - x0, py - y0) <= limit


@njit(cache=True)
def shortest(x0: float, y0: float, h0: float, x1: float, y1: float, h1: float,
             r: float) -> tuple[int, float, float, float]:  # fmt: skip
    """Word (index in WORDS) and segment lengths (m) of the shortest path of radius r (m)
    from pose (x0, y0, h0) to pose (x1, y1, h1) (m, rad), the first of equals."""
    if _same_point(x0, y0, x1, y1, r) and _mod2pi(h1 - h0) == 0.0:
        return 0, 0.0, 0.0, 0.0
    lx0, ly0 = _centre(x0, y0, h0, -1.0, r)
    rx0, ry0 = _centre(x0, y0, h0, 1.0, r)
    lx1, ly1 = _centre(x1, y1, h1, -1.0, r)
    rx1, ry1 = _centre(x1, y1, h1, 1.0, r)
    best, a, b, c, best_length = -1, 0.0, 0.0, 0.0, math.inf
    for word in range(6):
        if word == 0:
            s = csc_same(h0, h1, r, -1.0, lx0, ly0, lx1, ly1)
        elif word == 1:
            s = csc_same(h0, h1, r, 1.0, rx0, ry0, rx1, ry1)
        elif word == 2:
            s = csc_opposite(h0, h1, r, -1.0, lx0, ly0, rx1, ry1)
        elif word == 3:
            s = csc_opposite(h0, h1, r, 1.0, rx0, ry0, lx1, ly1)
        elif word == 4:
            s = ccc(h0, h1, r, 1.0, rx0, ry0, rx1, ry1)
        else:
            s = ccc(h0, h1, r, -1.0, lx0, ly0, lx1, ly1)
        if math.isnan(s[0]):
            continue
        length = _sum3(s[0], s[1], s[2])
        if best < 0 or length < best_length:
            best, a, b, c, best_length = word, s[0], s[1], s[2], length
    return best, a, b, c


# -- pose to point --------------------------------------------------------------------------


@njit(cache=True)
def turn_straight(x0: float, y0: float, h0: float, px: float, py: float, r: float,
                  sign: float) -> tuple[float, float]:  # fmt: skip
    """Turn ``sign`` then straight to (px, py): the two lengths (m), NaN when the point is
    inside that circle."""
    cx, cy = _centre(x0, y0, h0, sign, r)
    dx, dy = px - cx, py - cy
    p = _root(dx * dx + dy * dy - r * r, r)
    if math.isnan(p):
        return NAN, NAN
    psi = math.atan2(dx, dy) + sign * math.atan2(r, p)
    t = _mod2pi(sign * (psi - h0))
    ahead = (px - x0) * math.sin(h0) + (py - y0) * math.cos(h0)
    if t > TWO_PI - LOOP_EPS and ahead > 0.0:
        t = 0.0
    return r * t, p


@njit(cache=True)
def turn_turn(x0: float, y0: float, h0: float, px: float, py: float, r: float,
              sign: float) -> tuple[float, float]:  # fmt: skip
    """Turn ``sign`` then the other way to end on (px, py): the two arc lengths (m), NaN
    when no such pair exists."""
    cx0, cy0 = _centre(x0, y0, h0, sign, r)
    dx, dy = px - cx0, py - cy0
    d = py_hypot(dx, dy)
    if d < r * (1.0 - TANGENT_EPS) or d > 3.0 * r * (1.0 + TANGENT_EPS):
        return NAN, NAN
    a = (3.0 * r * r + d * d) / (2.0 * d)
    square = 4.0 * r * r - a * a
    h = math.sqrt(0.0 if square < 0.0 else square)
    ux, uy = dx / d, dy / d
    best = (NAN, NAN)
    for side in (1.0, -1.0):
        mx, my = cx0 + a * ux + side * h * uy, cy0 + a * uy - side * h * ux
        psi_a = _on_circle(mx - cx0, my - cy0, sign)
        psi_p = _on_circle(px - mx, py - my, -sign)
        t = _mod2pi(sign * (psi_a - h0))
        q = _mod2pi(-sign * (psi_p - psi_a))
        if side == 1.0 or r * t + r * q < best[0] + best[1]:
            best = (r * t, r * q)
    return best


@njit(cache=True)
def _inside_a_turn_circle(x0: float, y0: float, h0: float, px: float, py: float,
                          r: float) -> bool:  # fmt: skip
    """dubins._inside_a_turn_circle: (px, py) within r (1 + INSIDE_EPS) of a centre."""
    for sign in (-1.0, 1.0):
        cx, cy = _centre(x0, y0, h0, sign, r)
        if py_hypot(px - cx, py - cy) < r * (1.0 + INSIDE_EPS):
            return True
    return False


@njit(cache=True)
def to_point(x0: float, y0: float, h0: float, px: float, py: float, r: float,
             transit_only: bool) -> tuple[int, float, float]:  # fmt: skip
    """Word (index in POINT_WORDS, -1 none) and the two lengths (m) of the shortest path of
    radius r (m) from pose (x0, y0, h0) to the point (px, py), heading free."""
    if _same_point(x0, y0, px, py, r):
        return 0, 0.0, 0.0
    best, a, b = -1, NAN, NAN
    words = 2 if transit_only or not _inside_a_turn_circle(x0, y0, h0, px, py, r) else 4
    for word in range(words):
        sign = -1.0 if word % 2 == 0 else 1.0
        if word < 2:
            s = turn_straight(x0, y0, h0, px, py, r, sign)
        else:
            s = turn_turn(x0, y0, h0, px, py, r, sign)
        if not math.isnan(s[0]) and (best < 0 or s[0] + s[1] < a + b):
            best, a, b = word, s[0], s[1]
    return best, a, b


@njit(cache=True)
def end_heading(h0: float, kappa0: float, kappa1: float, a: float, b: float) -> float:
    """Final heading (rad in [0, 2 pi)) after arcs or straights of a and b (m) at heading
    rates kappa0, kappa1 (1/m) from h0: chain_end's heading, as DubinsPath.end gives it."""
    total = 0.0 + a + b
    h1 = h0 + 2.0 * (0.5 * kappa0 * a)
    return (h1 + 2.0 * (0.5 * kappa1 * (total - a))) % TWO_PI


# -- leg sequences and their time -----------------------------------------------------------


@njit(cache=True)
def legs(
    targets: FloatArray, x: float, y: float, h: float, v_start: float, g_tan: float,
    transit_only: bool,
) -> tuple[bool, IntArray, FloatArray, FloatArray, FloatArray]:  # fmt: skip
    """plan_legs to the rows of targets (x m, y m, course rad or NaN, speed m/s, ...) from the
    pose (x, y, h), g_tan = g0 tan(bank) (m/s^2): whether the inputs are valid, then each
    leg's word (WORDS, or 6 + POINT_WORDS), three segment lengths (m; the third 0 to a
    point), final heading (rad) and turn radius (m)."""
    n = targets.shape[0]
    words = -np.ones(n, dtype=np.int64)
    segments = np.zeros((n, 3))
    headings = np.zeros(n)
    radii = np.zeros(n)
    v_turn = v_start
    if not (math.isfinite(x) and math.isfinite(y) and math.isfinite(h)):
        return False, words, segments, headings, radii
    for i in range(n):
        px, py, course, speed = targets[i, 0], targets[i, 1], targets[i, 2], targets[i, 3]
        v = speed if speed > v_turn else v_turn
        r = v * v / g_tan
        if not (r > 0.0 and math.isfinite(r) and math.isfinite(px) and math.isfinite(py)):
            return False, words, segments, headings, radii
        if math.isfinite(course):
            word, a, b, c = shortest(x, y, h, px, py, course, r)
            heading = course
        else:
            word, a, b = to_point(x, y, h, px, py, r, transit_only)
            if word < 0:
                return False, words, segments, headings, radii
            c = 0.0
            kappa0 = (-1.0 if word % 2 == 0 else 1.0) / r
            kappa1 = 0.0 if word < 2 else (1.0 if word == 2 else -1.0) / r
            heading = end_heading(h, kappa0, kappa1, a, b)
            word += 6
        words[i], headings[i], radii[i] = word, heading, r
        segments[i, 0], segments[i, 1], segments[i, 2] = a, b, c
        x, y, h = px, py, heading
        v_turn = speed
    return True, words, segments, headings, radii


@njit(cache=True)
def duration(lengths: FloatArray, speeds: FloatArray, v_start: float, max_accel: float,
             late: FloatArray) -> float:  # fmt: skip
    """schedule_duration: time (s) to fly legs of ``lengths`` (m) towards ``speeds`` (m/s)
    from v_start at the reference's speed rule (speed_pieces' pieces, dt = 2 ds / (v0 + v1)),
    the legs with a nonzero ``late`` changing speed late."""
    n = lengths.shape[0]
    s0 = np.empty(3 * n + 1)
    v0 = np.empty(3 * n + 1)
    acc = np.empty(3 * n + 1)
    k = 0
    s_leg, v = 0.0, v_start
    for i in range(n):
        length, target = lengths[i], speeds[i]
        s, end = s_leg, s_leg + length
        if v != target and length > 0.0:
            a = math.copysign(max_accel, target - v)
            need = abs(target * target - v * v) / (2.0 * max_accel)
            if late[i] != 0.0 and need < length:
                s0[k], v0[k], acc[k] = s, v, 0.0
                k += 1
                s = end - need
            s0[k], v0[k], acc[k] = s, v, a
            k += 1
            if need < length:
                s, v = s + need, target
            else:
                square = v * v + 2.0 * a * length
                s, v = end, math.sqrt(0.0 if square < 0.0 else square)
        if s < end:
            s0[k], v0[k], acc[k] = s, v, 0.0
            k += 1
        s_leg = end
    if k == 0:
        s0[0], v0[0], acc[0] = 0.0, v_start, 0.0
        k = 1
    total_length = py_sum(lengths, n)
    total = 0.0
    for j in range(k):
        e = s0[j + 1] if j + 1 < k else total_length
        ds = e - s0[j]
        if ds > 0.0:
            square = v0[j] * v0[j] + 2.0 * acc[j] * ds
            v1 = math.sqrt(0.0 if square < 0.0 else square)
            total += 2.0 * ds / (v0[j] + v1)
    return total


@njit(cache=True)
def route_duration(targets: FloatArray, x: float, y: float, h: float, v_start: float,
                   g_tan: float, max_accel: float) -> float:  # fmt: skip
    """duration (s) of the legs ``legs`` plans to the rows of targets (x, y, course, speed,
    late: see there and duration); NaN when the inputs are invalid."""
    ok, words, segments, _, _ = legs(targets, x, y, h, v_start, g_tan, False)
    if not ok:
        return NAN
    n = targets.shape[0]
    lengths = np.empty(n)
    for i in range(n):
        if words[i] < 6:
            lengths[i] = _sum3(segments[i, 0], segments[i, 1], segments[i, 2])
        else:
            lengths[i] = 0.0 + segments[i, 0] + segments[i, 1]
    return duration(lengths, targets[:, 3].copy(), v_start, max_accel, targets[:, 4].copy())
