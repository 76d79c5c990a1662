"""ISA against an independent table (ICAO Doc 7488 / ISO 2533 values) and pyBADA."""

import numpy as np
import pytest
from pyBADA import atmosphere as pybada_atm

from arsim import atmosphere

# Geopotential altitude (m), temperature (K), pressure (Pa), density (kg/m^3), as printed
# in the ISA tables (ICAO Doc 7488/3, ISO 2533:1975).
ISA_TABLE = [
    (0.0, 288.15, 101325.0, 1.2250),
    (1000.0, 281.65, 89874.6, 1.1117),
    (3000.0, 268.65, 70108.5, 0.90925),
    (5000.0, 255.65, 54019.9, 0.73612),
    (11000.0, 216.65, 22632.1, 0.36392),
    (15000.0, 216.65, 12044.6, 0.19367),
    (20000.0, 216.65, 5474.89, 0.088035),
]


@pytest.mark.parametrize(("alt", "t", "p", "rho"), ISA_TABLE)
def test_isa_matches_the_published_table(alt: float, t: float, p: float, rho: float) -> None:
    state = atmosphere.isa(alt)
    assert state.temperature == pytest.approx(t, abs=0.005)
    assert state.pressure == pytest.approx(p, rel=2e-5)
    assert state.density == pytest.approx(rho, rel=2e-4)


def test_isa_is_vectorized_and_matches_pybada_with_a_temperature_offset() -> None:
    rng = np.random.default_rng(1)
    alt = rng.uniform(-500.0, 15000.0, size=(40, 3))
    dt = rng.uniform(-20.0, 25.0, size=(40, 3))
    theta, delta, sigma = pybada_atm.atmosphereProperties(alt, dt)
    state = atmosphere.isa(alt, dt)
    assert state.density.shape == alt.shape
    np.testing.assert_allclose(state.temperature, theta * atmosphere.T0, rtol=1e-12)
    np.testing.assert_allclose(state.pressure, delta * atmosphere.P0, rtol=1e-10)
    np.testing.assert_allclose(state.density, sigma * 1.225, rtol=1e-6)
    np.testing.assert_allclose(atmosphere.density(alt, dt), state.density, rtol=1e-15)


def test_temperature_offset_leaves_pressure_and_shifts_temperature() -> None:
    cold, warm = atmosphere.isa(2000.0, -15.0), atmosphere.isa(2000.0, 15.0)
    assert cold.pressure == warm.pressure
    assert warm.temperature - cold.temperature == pytest.approx(30.0)
    assert warm.density < cold.density


def test_geopotential_and_geometric_altitude_differ_by_little_in_the_approach() -> None:
    # ISO 2533: H = r h / (r + h); 11 km geometric is about 10 981 m geopotential.
    assert atmosphere.geopotential_altitude(11000.0) == pytest.approx(10981.0, abs=1.0)
    assert 3000.0 - atmosphere.geopotential_altitude(3000.0) < 1.5


def test_speed_of_sound_at_sea_level() -> None:
    assert atmosphere.speed_of_sound(0.0) == pytest.approx(340.294, abs=1e-3)
