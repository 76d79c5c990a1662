"""Fuel accumulated over a time series (the paper's Algorithm 3) and the CO2 it emits."""

from __future__ import annotations

from typing import Literal

import numpy as np
import numpy.typing as npt

CO2_PER_FUEL = 3.16
"""Kilograms of CO2 emitted per kilogram of jet fuel burnt (ICAO carbon emissions calculator)."""


def integrate_fuel(
    fuel_flow: npt.ArrayLike,
    t: npt.ArrayLike | None = None,
    *,
    dt: float = 1.0,
    method: Literal["hold", "trapezoid"] = "hold",
) -> npt.NDArray[np.float64]:
    """Cumulative fuel burnt, kg, at each sample of a fuel flow series (kg/s).

    ``t`` gives the sample times in s (any, increasing); without it the samples are ``dt``
    apart. ``method="hold"`` is Algorithm 3: each sample's flow lasts until the next one
    (F_a <- F_a + F dt), so ``result[k] = sum_{j<k} F_j (t_{j+1} - t_j)`` is the fuel burnt
    from ``t[0]`` to ``t[k]``; ``"trapezoid"`` averages each pair of samples instead.
    The last axis is time, so a (n_aircraft, n_samples) array integrates every row.
    """
    flow = np.asarray(fuel_flow, dtype=float)
    n = flow.shape[-1]
    if t is None:
        if not dt > 0:
            raise ValueError("dt must be positive")
        steps = np.full(max(n - 1, 0), float(dt))
    else:
        times = np.asarray(t, dtype=float)
        if times.shape[-1] != n:
            raise ValueError("t and fuel_flow must have the same number of samples")
        steps = np.diff(times, axis=-1)
        if np.any(steps <= 0):
            raise ValueError("t must be strictly increasing")
    if method == "hold":
        pieces = flow[..., :-1] * steps
    elif method == "trapezoid":
        pieces = 0.5 * (flow[..., :-1] + flow[..., 1:]) * steps
    else:
        raise ValueError(f"unknown method {method!r}: use 'hold' or 'trapezoid'")
    zero = np.zeros((*flow.shape[:-1], 1))
    return np.concatenate([zero, np.cumsum(pieces, axis=-1)], axis=-1)


def co2_from_fuel(fuel_kg: npt.ArrayLike) -> npt.NDArray[np.float64]:
    """CO2 emitted, kg, by burning ``fuel_kg`` kilograms of jet fuel (3.16 kg/kg)."""
    return CO2_PER_FUEL * np.asarray(fuel_kg, dtype=float)
