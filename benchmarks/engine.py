"""Aircraft-steps per second of the engine (flyable aircraft + BADA 3 + events + records).

Two flows on Málaga RWY 13 at dt = 1 s: about 40 aircraft entering over one hour (the
paper's scale, about 12 airborne at a time), and 1000 aircraft entering 1 s apart
(about 1000 airborne at once: the cost per aircraft when numpy's per-call overhead is
spread). Warm (see :func:`warm_up`). Run: python benchmarks/engine.py
"""

from __future__ import annotations

import time

from arsim.sim import Scenario, Simulation


def measure(label: str, scenario: Scenario) -> None:
    sim = Simulation(scenario)
    start = time.perf_counter()
    result = sim.run()
    wall = time.perf_counter() - start
    steps = len(result.records)  # one record per airborne aircraft per 1 s step
    print(
        f"{label:<44} {scenario.n_aircraft:5d} aircraft {steps:9,d} aircraft-steps "
        f"{wall:6.2f} s  {steps / wall:10,.0f} aircraft-steps/s"
    )


def warm_up() -> None:
    """Fly a short flow first: a process loads the compiled step kernel once (about 0.3 s
    from numba's cache, some seconds to compile it into an empty one), not per run."""
    Simulation(Scenario(missed_approach="none", aircraft_to_gap=0, after_gap=1)).run()


def main() -> None:
    warm_up()
    measure(
        "40 aircraft over 1 h, Ts = 90 s, one missed approach",
        Scenario(spacing_s=90.0, aircraft_to_gap=4, after_gap=33),
    )
    measure(
        "1000 aircraft, 1 s apart, nominal flow",
        Scenario(spacing_s=1.0, missed_approach="none", aircraft_to_gap=0, after_gap=997),
    )


if __name__ == "__main__":
    main()
