"""The go-around climb, flown by performance: the vertical reference of a missed approach.

From the MAPt the aircraft climbs at maximum climb thrust along its reference's speed
schedule (the TEM climb rate of :func:`arsim.performance.climb.max_climb_rate`, at the
reference's speed, acceleration and bank, bounded by ``max_vs``) until it reaches the
target altitude (the missed approach altitude, or the ARS circuit's), then flies on to
its waypoints' altitudes. Integrated on a 1 s grid (trapezoidal, the rate re-evaluated
at the climbed altitude twice), so ATC predicts with the profile the aircraft flies.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np

from arsim.paths.pieces import TrajectoryState
from arsim.paths.reference import ReferenceTrajectory
from arsim.performance.climb import max_climb_rate
from arsim.performance.model import PerformanceModel
from arsim.units import FPM, G0

MAX_VS = 4000.0 * FPM
"""Fastest climb asked of the reference, m/s (the flyable aircraft's bound)."""

STEP_S = 1.0
"""Integration step of the climb, s."""


def go_around_climb(
    reference: ReferenceTrajectory,
    performance: PerformanceModel,
    mass_kg: float,
    delta_temp_k: float,
    start_alt: float,
    target_alt: float,
    max_vs: float = MAX_VS,
) -> tuple[np.ndarray, np.ndarray] | None:
    """Distances (m) and altitudes (m) of the climb to ``target_alt``; None when already there."""
    return go_around_climbs(
        [reference], performance, mass_kg, delta_temp_k, [start_alt], [target_alt], max_vs
    )[0]


def go_around_climbs(
    references: Sequence[ReferenceTrajectory],
    performance: PerformanceModel,
    mass_kg: float,
    delta_temp_k: float,
    start_alts: Sequence[float],
    target_alts: Sequence[float],
    max_vs: float = MAX_VS,
) -> list[tuple[np.ndarray, np.ndarray] | None]:
    """:func:`go_around_climb` of many references of one aircraft, the climb rate of all
    evaluated in one call of the performance model per pass (it is elementwise, so each
    climb is the same to the bit as alone)."""
    samples = [
        _sampled(ref, z0, z1) if z1 > z0 else None
        for ref, z0, z1 in zip(references, start_alts, target_alts, strict=True)
    ]
    flown = [s for s in samples if s is not None]
    if not flown:
        return [None] * len(samples)
    v, v_dot, bank = (np.concatenate(col) for col in zip(*(s[1:4] for s in flown), strict=True))
    bounds = np.cumsum([0, *(s[1].size for s in flown)])
    z0 = np.array([z for z, s in zip(start_alts, samples, strict=True) if s is not None])
    z1 = np.array([z for z, s in zip(target_alts, samples, strict=True) if s is not None])
    parts = range(len(flown))
    alt = np.repeat(z0, np.diff(bounds))
    climbed: list[np.ndarray] = []
    for _ in range(3):  # the rate depends weakly on altitude: a few fixed-point passes
        rate = np.clip(
            max_climb_rate(performance, v, v_dot, alt, mass_kg, bank, delta_temp_k), 0.0, max_vs
        )
        climbed = [_integrated(rate[bounds[n] : bounds[n + 1]]) for n in parts]
        alt = np.concatenate([np.minimum(z0[n] + climbed[n], z1[n]) for n in parts])
    tops = iter(
        _top(flown[n][0], alt[bounds[n] : bounds[n + 1]], climbed[n], z0[n], z1[n]) for n in parts
    )
    return [None if s is None else next(tops) for s in samples]


Sample = tuple[TrajectoryState, np.ndarray, np.ndarray, np.ndarray]


def _sampled(reference: ReferenceTrajectory, start_alt: float, target_alt: float) -> Sample:
    """The reference every ``STEP_S`` over the longest the climb can take: its state, TAS
    (m/s), TAS rate (m/s^2) and bank atan(V psi_dot / g0) (rad)."""
    # No go-around climbs for longer than the climb at 1 m/s would take.
    horizon = min(reference.duration, (target_alt - start_alt) / 1.0) + STEP_S
    t = reference.t0 + np.arange(0.0, horizon, STEP_S)
    st = reference.state_at(t)
    v = np.maximum(st.airspeed, 1.0)  # TAS (the ground speed in still air)
    v_dot = np.gradient(v, STEP_S) if v.size > 1 else np.zeros_like(v)
    turn = np.gradient(np.unwrap(st.heading), STEP_S) if v.size > 1 else np.zeros_like(v)
    return st, v, v_dot, np.arctan(v * np.abs(turn) / G0)


def _integrated(rate: np.ndarray) -> np.ndarray:
    """Height climbed at each sample, m: the trapezoidal integral of ``rate`` (m/s)."""
    return np.concatenate(([0.0], np.cumsum(0.5 * (rate[1:] + rate[:-1]) * STEP_S)))


def _top(
    st: TrajectoryState, alt: np.ndarray, climbed: np.ndarray, start_alt: float, target_alt: float
) -> tuple[np.ndarray, np.ndarray]:
    """The climb's (distances, altitudes), cut where it crosses ``target_alt``."""
    reached = np.flatnonzero(alt >= target_alt)
    if reached.size == 0:
        return np.asarray(st.distance), alt
    k = int(reached[0])
    # The distance where the target is crossed, between the last two samples.
    below = alt[k - 1] if k > 0 else start_alt
    frac = (target_alt - below) / max(start_alt + climbed[k] - below, 1e-9)
    s_top = float(st.distance[k - 1] + frac * (st.distance[k] - st.distance[k - 1])) if k else 0.0
    s = np.append(st.distance[:k], s_top)
    z = np.append(alt[:k], target_alt)
    keep = np.concatenate(([True], np.diff(s) > 1e-6))
    return s[keep], z[keep]


def with_go_around(
    reference: ReferenceTrajectory,
    performance: PerformanceModel,
    mass_kg: float,
    delta_temp_k: float,
    target_alt: float,
) -> ReferenceTrajectory:
    """The reference with its first stretch climbing by performance to ``target_alt``."""
    return with_go_arounds([reference], performance, mass_kg, delta_temp_k, [target_alt])[0]


def with_go_arounds(
    references: Sequence[ReferenceTrajectory],
    performance: PerformanceModel,
    mass_kg: float,
    delta_temp_k: float,
    target_alts: Sequence[float],
) -> list[ReferenceTrajectory]:
    """:func:`with_go_around` of many references of one aircraft (their climbs computed
    together by :func:`go_around_climbs`)."""
    start_alts = [float(ref.state_at(ref.t0).alt) for ref in references]
    climbs = go_around_climbs(
        references, performance, mass_kg, delta_temp_k, start_alts, target_alts
    )
    return [
        ref
        if climb is None or climb[0].size < 2 or not math.isfinite(float(climb[0][-1]))
        else ref.with_vertical(climb)
        for ref, climb in zip(references, climbs, strict=True)
    ]
