"""Throughput of the paths layer: 4D reference queries and Dubins sampling (prints figures).

Run: ``python benchmarks/paths.py``. Figures depend on the machine; nothing is asserted.
"""

from __future__ import annotations

import time
from collections.abc import Callable

import numpy as np

from arsim.airspace.waypoint import Waypoint
from arsim.paths import ReferenceTrajectory, path_to_point, shortest_path

# The paper's Malaga RWY 13 approach, LOJAS y corrected to 57950.47 m (see the tests).
MALAGA = [
    Waypoint("LOJAS", 32115.94, 57950.47, 2133.60, 123.47),
    Waypoint("TOLSU", 3788.66, 49848.85, 2133.60, 123.47),
    Waypoint("MARTIN", -38123.21, 41103.20, 2133.60, 123.47),
    Waypoint("MG403", -29788.86, 28279.77, 1524.0, 123.47),
    Waypoint("MG402", -26759.25, 23616.67, 1524.0, 82.31),
    Waypoint("MG401", -16175.05, 14299.41, 1280.16, 82.31),
    Waypoint("RWY13", 55.74, -53.08, 15.85, 72.02),
]

N = 1_000_000


def best_of(fn: Callable[[], object], repeat: int = 5) -> float:
    """Shortest wall time of ``repeat`` calls, s."""
    times = []
    for _ in range(repeat):
        start = time.perf_counter()
        fn()
        times.append(time.perf_counter() - start)
    return min(times)


def main() -> None:
    """Print queries per second of each operation."""
    build = best_of(lambda: ReferenceTrajectory(MALAGA), repeat=20)
    ref = ReferenceTrajectory(MALAGA)
    rng = np.random.default_rng(0)
    t = rng.uniform(ref.t0, ref.t_end, N)
    s = rng.uniform(0.0, ref.length, N)
    rows = [
        ("ReferenceTrajectory(Malaga) build", 1 / build, "builds/s"),
        (
            "ReferenceTrajectory.state_at, 1e6 times",
            N / best_of(lambda: ref.state_at(t)),
            "states/s",
        ),
        (
            "ReferenceTrajectory.distance_at_time",
            N / best_of(lambda: ref.distance_at_time(t)),
            "/s",
        ),
        (
            "ReferenceTrajectory.time_at_distance",
            N / best_of(lambda: ref.time_at_distance(s)),
            "/s",
        ),
    ]
    path = shortest_path((0.0, 0.0, 0.0), (12_000.0, -5_000.0, 2.5), 3_000.0)
    arc = rng.uniform(0.0, path.length, N)
    rows.append(
        ("DubinsPath.sample, 1e6 arc lengths", N / best_of(lambda: path.sample(arc)), "poses/s")
    )
    poses = rng.uniform(-20_000.0, 20_000.0, (2000, 6))
    poses[:, 2] = poses[:, 5] = rng.uniform(0, 2 * np.pi, 2000)

    def many_shortest() -> None:
        for row in poses:
            shortest_path(row[:3], row[3:], 3_000.0)

    def many_to_point() -> None:
        for row in poses:
            path_to_point(row[:3], row[3:5], 3_000.0)

    rows.append(("shortest_path (six words)", len(poses) / best_of(many_shortest), "paths/s"))
    rows.append(("path_to_point", len(poses) / best_of(many_to_point), "paths/s"))
    width = max(len(name) for name, _, _ in rows)
    for name, rate, unit in rows:
        print(f"{name:<{width}}  {rate:>14,.0f} {unit}")


if __name__ == "__main__":
    main()
