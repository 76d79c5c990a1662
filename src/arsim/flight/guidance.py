"""Path following: where each aircraft is on its route, and the commands that bring it back.

All functions work on arrays over aircraft, each aircraft on its own current piece ``k``
of a :class:`~arsim.flight.routes.RouteTable`. Frame: x east, y north (m), headings rad
clockwise from north; curvature kappa = dpsi/ds (> 0 right turn); cross-track error is
positive when the aircraft is to the right of its path.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from arsim.flight.routes import RouteTable
from arsim.units import G0

FloatArray = npt.NDArray[np.float64]
IntArray = npt.NDArray[np.intp]

TWO_PI = 2.0 * math.pi


def wrap(angle: FloatArray) -> FloatArray:
    """Angle wrapped to [-pi, pi), rad."""
    return (angle + math.pi) % TWO_PI - math.pi


@dataclass(frozen=True)
class Projection:
    """Where aircraft are relative to their current piece.

    ds: distance along the piece from its start (m); cross: cross-track error (m, > 0
    right of the path); heading: path heading at the projection (rad, unwrapped).
    """

    ds: FloatArray
    cross: FloatArray
    heading: FloatArray


def project(
    routes: RouteTable, k: IntArray, x: FloatArray, y: FloatArray, ds_hint: FloatArray
) -> Projection:
    """Project positions (x, y) on pieces k: straight lines or arcs of curvature kappa.

    On an arc of centre c = p0 + (cos h0, -sin h0)/kappa the distance flown is
    ds = -atan2(a x b, a . b)/kappa with a = p0 - c, b = p - c, taken on the turn nearest
    to ``ds_hint`` (arcs may exceed half a circle); cross = sign(kappa) (1/|kappa| - |b|).
    """
    x0, y0, h0, kap = routes.x0[k], routes.y0[k], routes.heading0[k], routes.curvature[k]
    dx, dy = x - x0, y - y0
    sin_h, cos_h = np.sin(h0), np.cos(h0)
    along = dx * sin_h + dy * cos_h
    right = dx * cos_h - dy * sin_h
    arc = kap != 0.0
    if not np.any(arc):
        return Projection(along, right, h0)
    kap_safe = np.where(arc, kap, 1.0)
    radius = 1.0 / np.abs(kap_safe)
    # a = p0 - c = -(cos h0, -sin h0)/kappa ; b = p - c = (dx, dy) + a
    ax, ay = -cos_h / kap_safe, sin_h / kap_safe
    bx, by = dx + ax, dy + ay
    swept = -np.arctan2(ax * by - ay * bx, ax * bx + ay * by) / kap_safe
    circle = TWO_PI * radius
    swept = swept + circle * np.round((ds_hint - swept) / circle)
    arc_cross = np.sign(kap_safe) * (radius - np.hypot(bx, by))
    ds = np.where(arc, swept, along)
    return Projection(ds, np.where(arc, arc_cross, right), h0 + kap * ds)


@dataclass(frozen=True)
class GuidanceGains:
    """Gains of the lateral and vertical laws (documented choices, not BADA data).

    Lateral: psi_dot = V kappa - 2 zeta omega (e_psi + clip(omega e / (2 zeta V), +-theta)),
    which makes the cross-track error e a second-order system of natural period
    ``lateral_period_s`` and damping ``damping`` for small errors, and flies large errors
    back at an intercept angle of at most ``max_intercept`` (rad).
    """

    lateral_period_s: float = 25.0
    damping: float = 0.7
    max_intercept: float = math.radians(30.0)
    anticipation_s: float = 2.5
    """Look this far ahead for the curvature, s: half the 5 s a 25 deg roll-in takes."""
    altitude_time_s: float = 8.0
    """Time constant of the altitude error correction, s."""
    speed_time_s: float = 10.0
    """Time constant of the speed error correction, s."""
    altitude_capture_m: float = 0.5
    """Within this of a level target altitude the aircraft holds it exactly, m."""


def heading_rate_command(
    gains: GuidanceGains,
    speed: FloatArray,
    heading: FloatArray,
    proj: Projection,
    kappa_ahead: FloatArray,
) -> FloatArray:
    """Commanded heading rate, rad/s, of the lateral law of :class:`GuidanceGains`."""
    omega = TWO_PI / gains.lateral_period_s
    two_zeta_omega = 2.0 * gains.damping * omega
    offset = np.clip(
        omega * proj.cross / (2.0 * gains.damping * speed),
        -gains.max_intercept,
        gains.max_intercept,
    )
    e_psi = wrap(heading - proj.heading)
    return speed * kappa_ahead - two_zeta_omega * (e_psi + offset)


def bank_for_heading_rate(speed: FloatArray, psi_dot: FloatArray) -> FloatArray:
    """Bank angle of a coordinated turn, phi = atan(V psi_dot / g), rad."""
    return np.arctan(speed * psi_dot / G0)
