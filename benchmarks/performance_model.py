"""States per second of BADA 3 thrust + fuel flow (Algorithms 1-2) on 10^6 states.

Compares arsim's Bada3Performance with the same formulas written inline in plain numpy
(no branches for engine type, no floor, constants hoisted): the overhead of the API.
Run: python benchmarks/performance_model.py
"""

from __future__ import annotations

import numpy as np

from arsim.performance import Bada3Performance
from arsim.units import FT, G0, KT
from timing import best_of

N = 1_000_000
REPEAT = 5


def main() -> None:
    rng = np.random.default_rng(0)
    tas = rng.uniform(70.0, 130.0, N)
    tas_rate = rng.uniform(-0.5, 0.5, N)
    alt_rate = rng.uniform(-8.0, 8.0, N)
    gamma = np.arcsin(alt_rate / tas)
    alt = rng.uniform(0.0, 2500.0, N)
    mass = rng.uniform(50000.0, 65000.0, N)
    bank = np.radians(rng.uniform(-25.0, 25.0, N))
    perf = Bada3Performance.load("A320")
    c = perf.coefficients

    def arsim_model() -> np.ndarray:
        thrust = perf.thrust(tas, tas_rate, gamma, alt, alt_rate, mass, bank)
        return perf.fuel_flow(tas, alt, alt_rate, thrust)

    def plain_numpy() -> np.ndarray:
        t_isa = 288.15 - 0.0065 * alt
        rho = 101325.0 * (t_isa / 288.15) ** 5.25588 / (287.05287 * t_isa)
        q_s = 0.5 * rho * tas * tas * c.wing_area
        cl = mass * G0 * np.cos(gamma) / (np.cos(bank) * q_s)
        up, down = alt_rate >= 1.0, alt_rate <= -1.0
        cd0 = np.where(up, c.cd0["IC"], np.where(down, c.cd0["AP"], c.cd0["CR"]))
        cd2 = np.where(up, c.cd2["IC"], np.where(down, c.cd2["AP"], c.cd2["CR"]))
        thrust = (cd0 + cd2 * cl * cl) * q_s + mass * (G0 * alt_rate / tas + tas_rate)
        nominal = c.cf1 * (1.0 + tas / KT / c.cf2) * thrust / 60000.0
        idle = c.cf3 * (1.0 - alt / FT / c.cf4) / 60.0
        return np.where((alt_rate >= 0.0) | (alt < 2000 * FT), nominal, idle)

    t_arsim = best_of(arsim_model, REPEAT)
    t_plain = best_of(plain_numpy, REPEAT)
    print(f"states: {N:,}  (best of {REPEAT})")
    print(f"arsim Bada3Performance thrust + fuel_flow: {N / t_arsim / 1e6:6.1f} M states/s")
    print(f"plain numpy, same formulas inline:         {N / t_plain / 1e6:6.1f} M states/s")
    print(f"ratio arsim / plain time:                  {t_arsim / t_plain:6.2f}")


if __name__ == "__main__":
    main()
