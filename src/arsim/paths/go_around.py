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

from arsim.paths.reference import ReferenceTrajectory
from arsim.paths.sampled import groups, sample
from arsim.performance.climb import max_climb_rate
from arsim.performance.model import PerformanceModel
from arsim.units import FPM, G0

MAX_VS = 4000.0 * FPM
"""Fastest climb asked of the reference, m/s (the flyable aircraft's bound)."""

STEP_S = 1.0
"""Integration step of the climb, s."""

EARLY_RATE_MPS = 6.0
"""Climb rate, m/s, up to whose top a climb is first integrated (most climb faster): one
still below its target there is integrated again over its whole horizon."""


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
    climbing = [n for n, (a, b) in enumerate(zip(start_alts, target_alts, strict=True)) if b > a]
    out: list[tuple[np.ndarray, np.ndarray] | None] = [None] * len(references)
    full = {n: _times(references[n], start_alts[n], target_alts[n]) for n in climbing}
    # First the samples up to where a climb at EARLY_RATE_MPS would top out, then all of
    # them for the climbs not at their top by then (the samples agree where both are).
    early = {
        n: full[n][: max(3, math.ceil((target_alts[n] - start_alts[n]) / EARLY_RATE_MPS))]
        for n in climbing
    }
    for times in (early, full):
        todo = [n for n in climbing if out[n] is None]
        for group in groups([times[n].size for n in todo]):
            rows = todo[group]
            tops = _climbs(
                [references[n] for n in rows], [times[n] for n in rows], performance, mass_kg,
                delta_temp_k, np.array([start_alts[n] for n in rows]),
                np.array([target_alts[n] for n in rows]), max_vs,
                [times[n].size == full[n].size for n in rows],
            )  # fmt: skip
            for n, top in zip(rows, tops, strict=True):
                out[n] = top
    return out


def _times(reference: ReferenceTrajectory, start_alt: float, target_alt: float) -> np.ndarray:
    """The climb's sample times, s: every ``STEP_S`` from the reference's start for as long
    as the climb can take (no go-around climbs longer than a climb at 1 m/s would)."""
    horizon = min(reference.duration, (target_alt - start_alt) / 1.0) + STEP_S
    return reference.t0 + np.arange(0.0, horizon, STEP_S)


def _climbs(
    refs: list[ReferenceTrajectory],
    times: list[np.ndarray],
    performance: PerformanceModel,
    mass_kg: float,
    delta_temp_k: float,
    z0: np.ndarray,
    z1: np.ndarray,
    max_vs: float,
    whole: list[bool],
) -> list[tuple[np.ndarray, np.ndarray] | None]:
    """The climbs of ``refs`` sampled at ``times``, from ``z0`` to ``z1`` (m), one row each;
    None for a row not ``whole`` (its times cut short) that is not at its top before its
    last sample (whose one-sided derivatives a longer row would not have)."""
    st = sample(refs, times)
    v = np.maximum(st.airspeed, 1.0)  # TAS (the ground speed in still air)
    v_dot = st.gradient(v, STEP_S)
    turn = st.gradient(np.unwrap(st.heading, axis=1), STEP_S)
    bank = np.arctan(v * np.abs(turn) / G0)
    alt = np.repeat(z0[:, None], v.shape[1], axis=1)
    climbed = alt
    for _ in range(3):  # the rate depends weakly on altitude: a few fixed-point passes
        rate = np.clip(
            max_climb_rate(performance, v, v_dot, alt, mass_kg, bank, delta_temp_k), 0.0, max_vs
        )
        # trapezoidal, summed along each row in turn (as np.cumsum of the row alone)
        steps = 0.5 * (rate[:, 1:] + rate[:, :-1]) * STEP_S
        climbed = np.cumsum(np.concatenate((np.zeros((v.shape[0], 1)), steps), axis=1), axis=1)
        alt = np.minimum(z0[:, None] + climbed, z1[:, None])
    hit = alt >= z1[:, None]
    first = np.argmax(hit, axis=1)  # the first sample at the target (0: none)
    topped = hit[np.arange(len(refs)), first] & (first < st.size - 1)
    return [
        _top(st.row(st.distance, n), st.row(alt, n), st.row(climbed, n), z0[n], z1[n])
        if whole[n] or topped[n]
        else None
        for n in range(len(refs))
    ]


def _top(
    distance: np.ndarray, alt: np.ndarray, climbed: np.ndarray, start_alt: float, target_alt: float
) -> tuple[np.ndarray, np.ndarray]:
    """The climb's (distances, altitudes), cut where it crosses ``target_alt``."""
    reached = np.flatnonzero(alt >= target_alt)
    if reached.size == 0:
        return distance.copy(), alt.copy()
    k = int(reached[0])
    # The distance where the target is crossed, between the last two samples.
    below = alt[k - 1] if k > 0 else start_alt
    frac = (target_alt - below) / max(start_alt + climbed[k] - below, 1e-9)
    s_top = float(distance[k - 1] + frac * (distance[k] - distance[k - 1])) if k else 0.0
    s = np.append(distance[:k], s_top)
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
    together by :func:`go_around_climbs`, the references rebuilt together by
    :meth:`~arsim.paths.ReferenceTrajectory.with_verticals`)."""
    if not references:
        return []
    at_start = sample(references, [np.array([ref.t0]) for ref in references])
    start_alts = [float(z) for z in at_start.alt[:, 0]]
    climbs = go_around_climbs(
        references, performance, mass_kg, delta_temp_k, start_alts, target_alts
    )
    climbing = [
        n
        for n, climb in enumerate(climbs)
        if climb is not None and climb[0].size >= 2 and math.isfinite(float(climb[0][-1]))
    ]
    out = list(references)
    redone = ReferenceTrajectory.with_verticals(
        [references[n] for n in climbing], [climbs[n] for n in climbing]
    )
    for n, ref in zip(climbing, redone, strict=True):
        out[n] = ref
    return out
