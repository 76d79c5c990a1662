"""Throughput of the paths layer: 4D reference queries and Dubins sampling (prints figures).

Run: ``python benchmarks/paths.py``. Figures depend on the machine; nothing is asserted.
"""

from __future__ import annotations

import numpy as np

from arsim.airspace import load_procedure
from arsim.paths import ReferenceTrajectory, path_to_point, shortest_path
from timing import best_of

# The bundled Málaga RWY 13 approach (the paper's table, LOJAS y corrected).
MALAGA = load_procedure("lemg-rwy13").approach

N = 1_000_000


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
