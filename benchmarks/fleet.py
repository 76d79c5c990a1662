"""Aircraft-steps per second of a mixed flow (issue 16) against the one-type flow.

The flow of benchmarks/engine.py (about 40 aircraft over one hour, Ts = 90 s, one missed
approach), once with every aircraft an A320 (one performance model: one call per step)
and once drawn from A320:0.6,B738:0.3,A333:0.1 with RECAT-EU spacing (three models, each
called once per step on its aircraft), warm (see :func:`warm_up`). Run: python
benchmarks/fleet.py
"""

from __future__ import annotations

import time

from arsim.sim import Scenario, Simulation


def measure(label: str, scenario: Scenario) -> None:
    sim = Simulation(scenario)
    start = time.perf_counter()
    result = sim.run()
    wall = time.perf_counter() - start
    steps = len(result.records)
    print(f"{label:<44} {steps:9,d} aircraft-steps {wall:6.2f} s  {steps / wall:10,.0f} /s")


def warm_up() -> None:
    """Fly a short flow first: a process loads the compiled step kernel once (about 0.3 s
    from numba's cache, some seconds to compile it into an empty one), not per run."""
    Simulation(Scenario(missed_approach="none", aircraft_to_gap=0, after_gap=1)).run()


def main() -> None:
    warm_up()
    base = {"spacing_s": 90.0, "aircraft_to_gap": 4, "after_gap": 33}
    measure("40 A320, one model", Scenario(**base))  # type: ignore[arg-type]
    mix = (("A320", 0.6), ("B738", 0.3), ("A333", 0.1))
    measure("40 of A320/B738/A333, three models", Scenario(**base, fleet=mix))  # type: ignore[arg-type]


if __name__ == "__main__":
    main()
