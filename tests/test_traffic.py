"""The arrival flow generator: spacing Ts, gaps of 2 Ts where asked."""

import numpy as np
import pytest

from arsim.errors import InputRangeError
from arsim.sim import Scenario, arrival_flow


def test_constant_spacing_without_gaps() -> None:
    flow = arrival_flow(4, 90.0)
    np.testing.assert_allclose(flow.entry_times, [0, 90, 180, 270])
    assert flow.gap_leaders == ()


def test_gap_after_a_chosen_aircraft_leaves_exactly_k_between() -> None:
    # aircraft 2 aborts, k = 3 fly between it and the gap: the gap's leader is aircraft 5.
    flow = arrival_flow(8, 60.0, gap_after=5)
    np.testing.assert_allclose(np.diff(flow.entry_times), [60, 60, 60, 60, 60, 120, 60])
    assert flow.gap_leaders == (5,)


def test_gap_every_g_aircraft() -> None:
    flow = arrival_flow(7, 100.0, gap_every=3, start_s=10.0)
    np.testing.assert_allclose(flow.entry_times, [10, 110, 210, 410, 510, 610, 810])
    assert flow.gap_leaders == (2, 5)


@pytest.mark.parametrize(
    ("kwargs", "field"),
    [
        ({"n_aircraft": 0, "spacing_s": 90.0}, "aircraft"),
        ({"n_aircraft": 3, "spacing_s": 0.0}, "spacing_s"),
        ({"n_aircraft": 3, "spacing_s": -5.0}, "spacing_s"),
        ({"n_aircraft": 3, "spacing_s": 90.0, "gap_after": 2}, "gap_after"),
        ({"n_aircraft": 3, "spacing_s": 90.0, "gap_every": 0}, "gap_every"),
    ],
)
def test_impossible_flows_are_refused(kwargs: dict, field: str) -> None:
    with pytest.raises(InputRangeError) as err:
        arrival_flow(**kwargs)
    assert err.value.field == field


def test_scenario_places_the_gap_k_aircraft_behind_the_aborting_one() -> None:
    sc = Scenario(spacing_s=90.0, aircraft_to_gap=4, missed_index=2, after_gap=3)
    assert sc.gap_leader == 6
    assert sc.n_aircraft == 10
    with pytest.raises(InputRangeError, match="must divide 1 s"):
        Scenario(dt_s=0.3)
