"""Separation monitor: hand-computed pairs, episodes, time-based separation, properties."""

from __future__ import annotations

import itertools
import json
import math
from typing import Any

import numpy as np
import pandas as pd
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from arsim.atc import (
    CONFLICT_COLUMNS,
    SeparationMinima,
    check_separation,
    check_separation_arrays,
    pairwise_distances,
)
from arsim.atc.separation import ROUNDING_M, first_conflict
from arsim.errors import InputRangeError
from arsim.units import FT, NM

TBS = SeparationMinima(time_s=90.0, time_tolerance_s=10.0)
TBS_FOLLOWER = SeparationMinima(time_s=90.0, time_tolerance_s=10.0, spacing="follower")


def two_aircraft(h_nm: float, v_ft: float, times: tuple[float, ...] = (0.0,)) -> pd.DataFrame:
    """Aircraft 1 at the origin, 3000 ft; aircraft 2 h_nm east and v_ft above it."""
    rows = []
    for t in times:
        rows.append({"aircraft": 1, "t_s": t, "x_m": 0.0, "y_m": 0.0, "alt_m": 3000 * FT})
        rows.append(
            {"aircraft": 2, "t_s": t, "x_m": h_nm * NM, "y_m": 0.0, "alt_m": (3000 + v_ft) * FT}
        )
    return pd.DataFrame(rows)


def in_trail(spacing_s: float, speed_mps: float = 70.0, t_s: float = 0.0) -> pd.DataFrame:
    """Two aircraft on a final along -x to a threshold at the origin, spacing_s apart."""
    d_lead = 5 * NM
    d_follow = d_lead + spacing_s * speed_mps
    return pd.DataFrame(
        {
            "aircraft": ["LEAD", "FOLLOW"],
            "t_s": [t_s, t_s],
            "x_m": [d_lead, d_follow],
            "y_m": [0.0, 0.0],
            "alt_m": [d_lead * 0.0524, d_follow * 0.0524],  # a 3 degree glide path
            "on_final": [True, True],
            "dist_to_threshold_m": [d_lead, d_follow],
            "gs_mps": [speed_mps, speed_mps],
        }
    )


# --- the distance rule, hand-computed --------------------------------------------------


@pytest.mark.parametrize(
    ("h_nm", "v_ft", "conflict"),
    [
        (2.0, 500.0, True),
        (2.0, 1200.0, False),
        (4.0, 0.0, False),
        (2.99, 999.0, True),
        (3.0, 0.0, False),  # at the minimum is separated
        (0.0, 1000.0, False),
    ],
)
def test_distance_rule_hand_computed(h_nm: float, v_ft: float, conflict: bool) -> None:
    report = check_separation(two_aircraft(h_nm, v_ft))
    assert len(report.conflicts) == int(conflict)
    if conflict:
        row = report.conflicts.iloc[0]
        assert (row["aircraft_a"], row["aircraft_b"], row["rule"]) == (1, 2, "distance")
        assert row["min_horizontal_nm"] == pytest.approx(h_nm)
        assert row["min_vertical_ft"] == pytest.approx(v_ft)
        assert math.isnan(row["min_time_spacing_s"])


def test_minima_are_those_a_controller_reads() -> None:
    # 1-2: 2 NM / 1500 ft (vertically separated); 1-3: 5 NM / 0 ft; 2-3: hypot.
    records = pd.DataFrame(
        {
            "aircraft": [1, 2, 3],
            "t_s": [0.0, 0.0, 0.0],
            "x_m": [0.0, 2 * NM, 0.0],
            "y_m": [0.0, 0.0, 5 * NM],
            "alt_m": [3000 * FT, 4500 * FT, 3000 * FT],
        }
    )
    report = check_separation(records)
    assert report.conflicts.empty
    # min horizontal among pairs within 1000 ft vertically: only 1-3 qualifies.
    assert report.min_horizontal_nm == pytest.approx(5.0)
    # min vertical among pairs within 3 NM horizontally: only 1-2 qualifies.
    assert report.min_vertical_ft == pytest.approx(1500.0)
    assert math.isnan(report.min_time_spacing_s)
    assert report.pair_records == 3


def test_minima_are_minima_over_time() -> None:
    frames = [two_aircraft(h, 200.0, (float(t),)) for t, h in enumerate([5.0, 2.5, 1.5, 2.8])]
    report = check_separation(pd.concat(frames))
    assert report.min_horizontal_nm == pytest.approx(1.5)
    assert report.min_vertical_ft == pytest.approx(200.0)
    (episode,) = report.conflicts.itertuples()
    assert (episode.t_start_s, episode.t_end_s, episode.n_records) == (1.0, 3.0, 3)
    assert episode.min_horizontal_nm == pytest.approx(1.5)


def test_configurable_minima() -> None:
    records = two_aircraft(4.0, 800.0)
    assert check_separation(records).conflicts.empty
    wide = check_separation(records, SeparationMinima(horizontal_nm=5.0))
    assert len(wide.conflicts) == 1
    narrow = SeparationMinima(horizontal_nm=5.0, vertical_ft=500.0)
    assert check_separation(records, narrow).conflicts.empty


# --- episodes --------------------------------------------------------------------------


def test_episode_merged_across_consecutive_records() -> None:
    report = check_separation(two_aircraft(2.0, 0.0, tuple(float(t) for t in range(10))))
    assert len(report.conflicts) == 1
    row = report.conflicts.iloc[0]
    assert (row["t_start_s"], row["t_end_s"], row["n_records"]) == (0.0, 9.0, 10)


def test_episode_split_across_a_separated_record() -> None:
    frames = [two_aircraft(2.0, 0.0, (0.0, 1.0, 2.0)), two_aircraft(4.0, 0.0, (3.0,))]
    frames.append(two_aircraft(2.0, 0.0, (4.0, 5.0)))
    report = check_separation(pd.concat(frames))
    assert report.conflicts[["t_start_s", "t_end_s"]].to_numpy().tolist() == [
        [0.0, 2.0],
        [4.0, 5.0],
    ]


def test_episode_split_when_one_aircraft_is_missing_from_a_record() -> None:
    records = two_aircraft(2.0, 0.0, (0.0, 1.0, 2.0, 3.0))
    records = records[~((records["aircraft"] == 2) & (records["t_s"] == 2.0))]
    other = pd.DataFrame(
        {"aircraft": [9], "t_s": [2.0], "x_m": [50 * NM], "y_m": [0.0], "alt_m": [0.0]}
    )
    report = check_separation(pd.concat([records, other]))
    assert report.conflicts[["t_start_s", "t_end_s"]].to_numpy().tolist() == [
        [0.0, 1.0],
        [3.0, 3.0],
    ]


def test_episodes_merge_over_consecutive_records() -> None:
    report = check_separation(two_aircraft(2.0, 0.0, tuple(float(t) for t in range(5))))
    assert report.conflicts[["t_start_s", "t_end_s", "n_records"]].to_numpy().tolist() == [
        [0.0, 4.0, 5]
    ]


# --- time-based separation in trail on final -------------------------------------------


def test_time_conflict_in_trail() -> None:
    report = check_separation(in_trail(60.0), TBS)
    (row,) = report.conflicts.itertuples()
    assert (row.aircraft_a, row.aircraft_b, row.rule) == ("FOLLOW", "LEAD", "time")
    assert row.min_time_spacing_s == pytest.approx(60.0)
    assert report.min_time_spacing_s == pytest.approx(60.0)
    # judged by time, so not counted in the distance minima
    assert math.isnan(report.min_horizontal_nm)
    assert math.isnan(report.min_vertical_ft)


@pytest.mark.parametrize(("spacing", "conflict"), [(88.0, False), (80.0, False), (79.0, True)])
def test_time_tolerance(spacing: float, conflict: bool) -> None:
    report = check_separation(in_trail(spacing), TBS)
    assert len(report.conflicts) == int(conflict)
    assert report.min_time_spacing_s == pytest.approx(spacing)


def test_in_trail_pair_is_not_judged_by_distance() -> None:
    # 90 s at 51.44 m/s (100 kt) is 2.5 NM: a distance conflict, but fine in trail.
    records = in_trail(90.0, speed_mps=2.5 * NM / 90.0)
    assert check_separation(records, TBS).conflicts.empty
    # without the time rule (or off final) the same geometry is a distance conflict
    assert len(check_separation(records).conflicts) == 1
    off_final = records.assign(on_final=[True, False])
    assert check_separation(off_final, TBS).conflicts.iloc[0]["rule"] == "distance"


def test_follower_is_the_aircraft_farther_from_threshold() -> None:
    records = in_trail(60.0, speed_mps=70.0)
    # leader slower: spacing uses the follower's 70 m/s, not the leader's
    records.loc[records["aircraft"] == "LEAD", "gs_mps"] = 35.0
    assert check_separation(records, TBS).min_time_spacing_s == pytest.approx(60.0)
    mean = SeparationMinima(time_s=90.0, spacing="mean")
    assert check_separation(records, mean).min_time_spacing_s == pytest.approx(60.0 * 70 / 52.5)


def test_tas_used_without_ground_speed() -> None:
    records = in_trail(60.0).rename(columns={"gs_mps": "tas_mps"})
    assert check_separation(records, TBS).min_time_spacing_s == pytest.approx(60.0)


def test_rule_change_splits_episodes() -> None:
    a = in_trail(20.0, speed_mps=70.0, t_s=0.0).assign(on_final=[False, False])
    b = in_trail(20.0, speed_mps=70.0, t_s=1.0)
    report = check_separation(pd.concat([a, b]), TBS)
    assert report.conflicts["rule"].tolist() == ["distance", "time"]


# --- history spacing: the time between passing the same point -------------------------


def decelerating_distance(t: np.ndarray, d0: float = 10 * NM) -> np.ndarray:
    """Distance to threshold (m) of an aircraft entering final at d0 at t = 0.

    82 m/s for 60 s, then a constant deceleration to 72 m/s over 60 s, then 72 m/s (the
    Málaga reference decelerates from 82.31 to 72.02 m/s just after the FAP).
    """
    t = np.clip(t, 0.0, None)
    a = 10.0 / 60.0
    t1 = np.clip(t - 60.0, 0.0, 60.0)
    flown = 82.0 * np.minimum(t, 60.0) + 82.0 * t1 - 0.5 * a * t1**2
    return d0 - flown - 72.0 * np.clip(t - 120.0, 0.0, None)


def decelerating_speed(t: np.ndarray) -> np.ndarray:
    """Speed (m/s) of :func:`decelerating_distance`."""
    return 82.0 - 10.0 / 60.0 * np.clip(t - 60.0, 0.0, 60.0)


def decelerating_pair(behind_s: float, ghost_behind_s: float | None = None) -> pd.DataFrame:
    """LEAD enters final at t = 0, FOLLOW behind_s later on the same profile; 1 Hz records
    from FOLLOW's entry until LEAD reaches the threshold. A ghost may fly it too."""
    t_land = float(np.interp(0.0, -decelerating_distance(np.arange(600.0)), np.arange(600.0)))
    t = np.arange(math.ceil(behind_s), math.floor(t_land) + 1, dtype=float)
    flights = [("LEAD", 0.0, False), ("FOLLOW", behind_s, False)]
    if ghost_behind_s is not None:
        flights.append(("GHOST", ghost_behind_s, True))
    frames = []
    for name, delay, ghost in flights:
        # each aircraft's own records begin when it enters final (the leader's history)
        own = np.arange(math.ceil(delay), t[-1] + 1)
        d = decelerating_distance(own - delay)
        frames.append(
            pd.DataFrame(
                {
                    "aircraft": name,
                    "t_s": own,
                    "x_m": d,
                    "y_m": 0.0,
                    "alt_m": d * 0.0524,
                    "on_final": True,
                    "dist_to_threshold_m": d,
                    "gs_mps": decelerating_speed(own - delay),
                    "ghost": ghost,
                }
            )
        )
    return pd.concat(frames, ignore_index=True)


def spacing_per_record(records: pd.DataFrame, minima: SeparationMinima) -> list[float]:
    """The smallest time spacing up to each record time: the records so far judged at once
    (what a run stopped at that time reports; the running minimum of the spacings)."""
    return [
        check_separation(records[records["t_s"] <= t], minima).min_time_spacing_s
        for t in np.unique(records["t_s"])
    ]


def test_history_spacing_of_a_decelerating_flow_is_ts() -> None:
    records = decelerating_pair(180.0)
    ts180 = SeparationMinima(time_s=180.0)
    spacings = np.array(spacing_per_record(records, ts180))
    joint = spacings[np.isfinite(spacings)]
    assert joint.size > 50  # the pair is in trail on final for over a minute
    np.testing.assert_allclose(joint, 180.0, atol=0.5)
    report = check_separation(records, ts180)
    assert report.conflicts.empty
    assert report.min_time_spacing_s == pytest.approx(180.0, abs=0.5)
    # every joint record's spacing, not only the smallest, is Ts within 0.5 s: none below
    # 179.5 s, and each below 180.5 s (one time-rule episode over all joint records)
    tight = SeparationMinima(time_s=180.0, time_tolerance_s=0.5)
    assert check_separation(records, tight).conflicts.empty
    (above,) = check_separation(
        records, SeparationMinima(time_s=180.5, time_tolerance_s=0.0)
    ).conflicts.itertuples()
    assert (above.rule, above.n_records) == ("time", joint.size)
    # the spec's formula reads the same flow as squeezed below Ts - tolerance
    spec = SeparationMinima(time_s=180.0, spacing="follower")
    old = check_separation(records, spec)
    assert old.min_time_spacing_s < 165.0  # 161.7 s
    assert old.conflicts["rule"].tolist() == ["time"]
    follower = np.array(spacing_per_record(records, spec))
    assert (follower[np.isfinite(follower)] < joint - 5.0).all()
    # each joint record's, not only the running minimum: below 175 s at every record
    squeezed = SeparationMinima(time_s=175.0, time_tolerance_s=0.0, spacing="follower")
    (row,) = check_separation(records, squeezed).conflicts.itertuples()
    assert (row.rule, row.n_records) == ("time", joint.size)


def test_history_spacing_flags_a_true_squeeze() -> None:
    report = check_separation(decelerating_pair(60.0), SeparationMinima(time_s=90.0))
    (row,) = report.conflicts.itertuples()
    assert (row.aircraft_a, row.aircraft_b, row.rule) == ("FOLLOW", "LEAD", "time")
    assert row.min_time_spacing_s == pytest.approx(60.0, abs=0.5)


def test_ghost_on_final_is_not_a_leader() -> None:
    # a ghost 100 s behind LEAD and 80 s ahead of FOLLOW: squeezes both pairs if counted
    records = decelerating_pair(180.0, ghost_behind_s=100.0)
    report = check_separation(records, SeparationMinima(time_s=180.0))
    assert report.conflicts.empty
    assert report.min_time_spacing_s == pytest.approx(180.0, abs=0.5)
    real = records.assign(ghost=False)
    assert len(check_separation(real, SeparationMinima(time_s=180.0)).conflicts) == 2


def test_history_falls_back_when_the_leader_joined_final_ahead() -> None:
    # LEAD flew a first approach (on final from 10 NM down to 2 NM at 70 m/s), went around
    # (off final), and is reinjected at 4 NM at t = 0, 60 m/s; FOLLOW is 2000 m behind at
    # 70 m/s. Until FOLLOW reaches 4 NM the leader's stint does not reach back: the time
    # since LEAD joined at 4 NM plus FOLLOW's remaining way to 4 NM at its own speed;
    # after, the time since LEAD was at FOLLOW's distance. The first approach is another
    # stint and is never used.
    first = np.arange(-600.0, -400.0)
    d_first = 2 * NM + 70.0 * (-400.0 - first)
    t = np.arange(0.0, 61.0)
    d_lead, d_follow = 4 * NM - 60.0 * t, 4 * NM + 2000.0 - 70.0 * t
    records = pd.DataFrame(
        {
            "aircraft": ["LEAD"] * (first.size + 1 + t.size) + ["FOLLOW"] * t.size,
            "t_s": np.concatenate((first, [-200.0], t, t)),
            "dist_to_threshold_m": np.concatenate((d_first, [5 * NM], d_lead, d_follow)),
            "on_final": [True] * first.size + [False] + [True] * (2 * t.size),
            "gs_mps": [70.0] * (first.size + 1) + [60.0] * t.size + [70.0] * t.size,
        }
    )
    records = records.assign(x_m=records["dist_to_threshold_m"] + 5 * NM, y_m=0.0, alt_m=0.0)
    records["ghost"] = False
    spacings = np.array(spacing_per_record(records, TBS))[-t.size :]
    reached = d_follow <= 4 * NM
    extrapolated = t + (d_follow - 4 * NM) / 70.0
    np.testing.assert_allclose(spacings[~reached], extrapolated[~reached])
    tau = (4 * NM - d_follow) / 60.0  # when LEAD was where FOLLOW is
    np.testing.assert_allclose(spacings[reached], (t - tau)[reached])
    assert reached.any() and (~reached).any()


@settings(max_examples=40, deadline=None)
@given(
    st.lists(st.floats(50.0, 150.0), min_size=70, max_size=150),
    st.floats(1.0, 60.0),
)
def test_history_spacing_of_a_time_shifted_copy_is_the_shift(
    speeds: list[float], shift_s: float
) -> None:
    # LEAD flies any speed profile (constant over each second, so the distance is linear
    # between records); FOLLOW the same distance profile shift_s later.
    n = len(speeds)
    knots = np.arange(n + 1, dtype=float)
    flown = np.concatenate(([0.0], np.cumsum(speeds)))
    t = np.arange(0.0, n + 1)
    t_follow = t[t >= shift_s]
    d_lead = 20 * NM - np.interp(t, knots, flown)
    d_follow = 20 * NM - np.interp(t_follow - shift_s, knots, flown)
    records = pd.DataFrame(
        {
            "aircraft": ["LEAD"] * t.size + ["FOLLOW"] * t_follow.size,
            "t_s": np.concatenate((t, t_follow)),
            "dist_to_threshold_m": np.concatenate((d_lead, d_follow)),
            "on_final": True,
            "gs_mps": 100.0,
        }
    )
    records = records.assign(x_m=records["dist_to_threshold_m"], y_m=0.0, alt_m=0.0)
    # every joint record is a conflict just above the shift, none just below it
    above = check_separation(records, SeparationMinima(time_s=shift_s + 1e-6, time_tolerance_s=0))
    (episode,) = above.conflicts.itertuples()
    assert episode.n_records == t_follow.size
    below = check_separation(records, SeparationMinima(time_s=shift_s - 1e-6, time_tolerance_s=0))
    assert below.conflicts.empty
    assert below.min_time_spacing_s == pytest.approx(shift_s, abs=1e-6)


# --- exclusion, edge cases, validation -------------------------------------------------


def test_ghosts_excluded_by_column_and_argument() -> None:
    records = two_aircraft(1.0, 0.0)
    assert len(check_separation(records).conflicts) == 1
    assert check_separation(records.assign(ghost=[False, True])).conflicts.empty
    assert check_separation(records, exclude=[2]).conflicts.empty
    # a ghost column with missing values (concatenated tables) keeps those rows real
    partial = pd.concat([records.iloc[:1], records.iloc[1:].assign(ghost=False)])
    assert len(check_separation(partial).conflicts) == 1
    report = check_separation(records, exclude=[2])
    assert report.pair_records == 0


def test_involving_filters_episodes() -> None:
    records = pd.DataFrame(
        {
            "aircraft": [1, 2, 3, 4],
            "t_s": [0.0] * 4,
            "x_m": [0.0, 1 * NM, 40 * NM, 41 * NM],
            "y_m": [0.0] * 4,
            "alt_m": [1000.0] * 4,
        }
    )
    report = check_separation(records)
    assert len(report.conflicts) == 2
    assert report.involving(3)[["aircraft_a", "aircraft_b"]].to_numpy().tolist() == [[3, 4]]
    assert report.involving(7).empty


@pytest.mark.parametrize("n_aircraft", [0, 1])
def test_empty_and_single_aircraft(n_aircraft: int) -> None:
    records = two_aircraft(1.0, 0.0, (0.0, 1.0))
    records = records[records["aircraft"] <= n_aircraft]
    report = check_separation(records, TBS)
    assert report.conflicts.empty
    assert list(report.conflicts.columns) == CONFLICT_COLUMNS
    assert math.isnan(report.min_horizontal_nm)
    assert math.isnan(report.min_vertical_ft)
    assert math.isnan(report.min_time_spacing_s)
    summary = report.to_dict()
    assert summary["min_horizontal_nm"] is None
    assert summary["conflicts"] == []


def test_to_dict_is_json() -> None:
    records = pd.concat([two_aircraft(2.0, 100.0, (0.0, 1.0)), in_trail(30.0, t_s=5.0)])
    records["aircraft"] = records["aircraft"].astype(str)  # on_final NaN off final: False
    summary = check_separation(records, TBS).to_dict()
    text = json.dumps(summary, allow_nan=False)
    back = json.loads(text)
    assert [c["rule"] for c in back["conflicts"]] == ["distance", "time"]
    assert back["conflicts"][0]["aircraft_a"] == "1"
    assert back["conflicts"][0]["min_time_spacing_s"] is None
    assert back["min_horizontal_nm"] == pytest.approx(2.0)
    assert back["min_time_spacing_s"] == pytest.approx(30.0)
    assert back["minima"]["time_s"] == 90.0


def test_bad_records_raise() -> None:
    records = two_aircraft(2.0, 0.0)
    with pytest.raises(ValueError, match="two records at one time"):
        check_separation(pd.concat([records, records]))
    with pytest.raises(ValueError, match="position not finite"):
        check_separation(records.assign(x_m=[0.0, np.nan]))
    with pytest.raises(ValueError, match="lack column"):
        check_separation(records.drop(columns="alt_m"))
    with pytest.raises(ValueError, match="lack column"):
        check_separation(in_trail(60.0).drop(columns="gs_mps"), TBS)
    with pytest.raises(ValueError, match="speed"):
        check_separation(in_trail(60.0).assign(gs_mps=[70.0, 0.0]), TBS)


@pytest.mark.parametrize(
    "kwargs",
    [
        {"horizontal_nm": 0.0},
        {"vertical_ft": -1.0},
        {"time_s": 0.0},
        {"time_s": 60.0, "time_tolerance_s": 60.0},
        {"time_tolerance_s": -1.0},
    ],
)
def test_impossible_minima(kwargs: dict[str, Any]) -> None:
    with pytest.raises(InputRangeError):
        SeparationMinima(**kwargs)


def test_pairwise_distances_indexes_the_input() -> None:
    t = np.array([1.0, 0.0, 0.0, 1.0, 0.0])
    ids = np.array([7, 7, 3, 3, 5])
    x = np.array([0.0, 0.0, 3.0, 0.0, 0.0])
    y = np.array([4.0, 0.0, 4.0, 0.0, 1.0])
    alt = np.array([10.0, 0.0, 0.0, 0.0, 2.0])
    pairs = pairwise_distances(t, ids, x, y, alt)
    got = sorted(
        zip(
            pairs.t_s.tolist(),
            ids[pairs.i].tolist(),
            ids[pairs.j].tolist(),
            pairs.horizontal_m.tolist(),
            pairs.vertical_m.tolist(),
            strict=True,
        )
    )
    assert got == [
        (0.0, 3, 5, pytest.approx(math.hypot(3, 3)), 2.0),
        (0.0, 3, 7, 5.0, 0.0),
        (0.0, 5, 7, 1.0, 2.0),
        (1.0, 3, 7, 4.0, 10.0),
    ]


# --- properties: a brute-force reference, row order ------------------------------------


def brute_force(records: pd.DataFrame, minima: SeparationMinima) -> tuple[set[tuple], dict]:
    """Conflict samples (a, b, t, rule) and minima by a double loop, straight from the spec."""
    h_min = minima.horizontal_nm - ROUNDING_M / NM
    v_min = minima.vertical_ft - ROUNDING_M / FT
    samples: set[tuple] = set()
    mins = {"h": math.inf, "v": math.inf, "s": math.inf}
    for t, block in records.groupby("t_s"):
        for (_, p), (_, q) in itertools.combinations(block.iterrows(), 2):
            a, b = sorted([p, q], key=lambda r: r["aircraft"])
            h = math.hypot(a["x_m"] - b["x_m"], a["y_m"] - b["y_m"]) / NM
            v = abs(a["alt_m"] - b["alt_m"]) / FT
            if minima.time_s is not None and a["on_final"] and b["on_final"]:
                # the follower is the one farther out; on a tie, the lower id (as the monitor)
                far = a["dist_to_threshold_m"] >= b["dist_to_threshold_m"]
                lead, follow = (b, a) if far else (a, b)
                gap = follow["dist_to_threshold_m"] - lead["dist_to_threshold_m"]
                spacing = gap / follow["gs_mps"]
                if minima.spacing == "history":
                    d_f = follow["dist_to_threshold_m"]
                    spacing = history_spacing(
                        records, lead["aircraft"], follow["aircraft"], t, d_f, follow["gs_mps"]
                    )
                mins["s"] = min(mins["s"], spacing)
                if spacing < minima.time_s - minima.time_tolerance_s:
                    samples.add((a["aircraft"], b["aircraft"], t, "time"))
                continue
            if v < v_min:
                mins["h"] = min(mins["h"], h)
            if h < h_min:
                mins["v"] = min(mins["v"], v)
            if h < h_min and v < v_min:
                samples.add((a["aircraft"], b["aircraft"], t, "distance"))
    return samples, mins


def history_spacing(
    records: pd.DataFrame, leader: object, follower: object, t: float, d_f: float, v_f: float
) -> float:
    """The history spacing by hand: walk back the leader's stint on final, interpolate."""
    ts, d = stint(records, leader, t, future=False)
    if d[0] >= d_f:
        return t - first_time_at(ts, d, d_f)
    # The leader joined the final ahead of the follower: compare passage times at the
    # leader's first point when the follower's whole stint (all records) reaches it,
    # else extrapolate at the follower's speed.
    tf, df = stint(records, follower, t, future=True)
    if df[0] >= d[0] >= df.min():
        return first_time_at(tf, df, d[0]) - ts[0]
    return t - ts[0] + (d_f - d[0]) / v_f


def stint(
    records: pd.DataFrame, aircraft: object, t: float, *, future: bool
) -> tuple[np.ndarray, np.ndarray]:
    """Times and distances of the aircraft's run of records on final holding time t."""
    own = records[records["aircraft"] == aircraft].sort_values("t_s")
    times = own["t_s"].to_numpy()
    final = own["on_final"].to_numpy(dtype=bool)
    now = int(np.flatnonzero(times == t)[0])
    start = now
    while start > 0 and final[start - 1]:
        start -= 1
    end = now + 1
    while future and end < len(own) and final[end]:
        end += 1
    return times[start:end], own["dist_to_threshold_m"].to_numpy()[start:end]


def first_time_at(ts: np.ndarray, d: np.ndarray, dist: float) -> float:
    """First time the records (ts, d) were at or inside dist, interpolated."""
    j = int(np.flatnonzero(d <= dist)[0])  # the first record at or inside dist
    if j == 0:
        return float(ts[0])
    i = int(np.argmin(d[:j]))  # the first record at the closest distance before it
    return float(ts[i] + (ts[j] - ts[i]) * (d[i] - dist) / (d[i] - d[j]))


@st.composite
def traffic(draw: st.DrawFn) -> pd.DataFrame:
    """A few aircraft over a few records in a small box, some on final."""
    n_ac = draw(st.integers(0, 6))
    n_t = draw(st.integers(1, 5))
    coord = st.floats(-6 * NM, 6 * NM, allow_nan=False)
    rows = []
    for ac in range(n_ac):
        for t in range(n_t):
            if draw(st.booleans()) and n_t > 1 and t % 2:  # some aircraft miss some records
                continue
            rows.append(
                {
                    "aircraft": 10 + ac,
                    "t_s": float(t),
                    "x_m": draw(coord),
                    "y_m": draw(coord),
                    "alt_m": draw(st.floats(0.0, 3000 * FT)),
                    "on_final": draw(st.booleans()),
                    "dist_to_threshold_m": draw(st.floats(0.0, 20 * NM)),
                    "gs_mps": draw(st.floats(50.0, 150.0)),
                }
            )
    columns = ["aircraft", "t_s", "x_m", "y_m", "alt_m", "on_final", "dist_to_threshold_m"]
    return pd.DataFrame(rows, columns=[*columns, "gs_mps"])


def approx_min(got: float, want: float) -> bool:
    return (math.isnan(got) and want == math.inf) or got == pytest.approx(want)


@settings(max_examples=60, deadline=None)
@given(traffic(), st.sampled_from([SeparationMinima(), TBS, TBS_FOLLOWER]))
def test_matches_brute_force(records: pd.DataFrame, minima: SeparationMinima) -> None:
    report = check_separation(records, minima)
    want, mins = brute_force(records, minima)
    # an episode covers every record time of the input from its start to its end
    record_times = np.unique(records["t_s"])
    got: set[tuple] = set()
    for row in report.conflicts.itertuples():
        covered = record_times[(record_times >= row.t_start_s) & (record_times <= row.t_end_s)]
        assert len(covered) == row.n_records
        got.update((row.aircraft_a, row.aircraft_b, float(t), row.rule) for t in covered)
    assert got == want
    assert approx_min(report.min_horizontal_nm, mins["h"])
    assert approx_min(report.min_vertical_ft, mins["v"])
    assert approx_min(report.min_time_spacing_s, mins["s"])


@settings(max_examples=40, deadline=None)
@given(traffic(), st.data())
def test_row_order_does_not_matter(records: pd.DataFrame, data: st.DataObject) -> None:
    order = data.draw(st.permutations(range(len(records))))
    shuffled = records.iloc[list(order)]
    reversed_ = records.iloc[::-1]
    base = check_separation(records, TBS)
    for other in (shuffled, reversed_):
        report = check_separation(other, TBS)
        pd.testing.assert_frame_equal(report.conflicts, base.conflicts)
        assert report.to_dict() == base.to_dict()


@settings(max_examples=60, deadline=None)
@given(traffic(), st.sampled_from([SeparationMinima(), TBS]), st.floats(0.0, 5.0))
def test_first_conflict_is_the_tables_first_row(
    records: pd.DataFrame, minima: SeparationMinima, ending_from: float
) -> None:
    cols = [records[c].to_numpy() for c in ("t_s", "aircraft", "x_m", "y_m", "alt_m")]
    final = {
        "on_final": records["on_final"].to_numpy(dtype=bool),
        "dist_to_threshold_m": records["dist_to_threshold_m"].to_numpy(dtype=float),
        "speed_mps": records["gs_mps"].to_numpy(dtype=float),
    }
    table = check_separation_arrays(*cols, minima=minima, **final).conflicts
    key = ["t_start_s", "aircraft_a", "aircraft_b", "rule"]
    pd.testing.assert_frame_equal(  # sorted by start, aircraft, rule
        table, table.sort_values(key, kind="stable").reset_index(drop=True)
    )
    for aircraft in records["aircraft"].unique():
        mine = check_separation_arrays(*cols, minima=minima, only=aircraft, **final)
        rows = mine.involving(aircraft)
        rows = rows[rows.t_end_s >= ending_from]
        got = first_conflict(
            *cols, minima=minima, only=aircraft, ending_from_s=ending_from, **final
        )
        if rows.empty:
            assert got is None
        else:  # the same values (NaN where the table has NaN)
            assert got is not None and list(got) == list(rows.columns)
            want = rows.iloc[0].to_dict()
            assert all(got[k] == want[k] or (got[k] != got[k] and want[k] != want[k]) for k in got)


def test_arrays_entry_point_matches_dataframe() -> None:
    records = pd.concat([two_aircraft(2.0, 100.0, (0.0, 1.0, 2.0)), two_aircraft(5, 0, (3.0,))])
    by_frame = check_separation(records)
    by_arrays = check_separation_arrays(
        records["t_s"], records["aircraft"], records["x_m"], records["y_m"], records["alt_m"]
    )
    pd.testing.assert_frame_equal(by_frame.conflicts, by_arrays.conflicts)


def test_many_aircraft_at_one_time() -> None:
    # 1000 aircraft on a 2 NM grid at one altitude: the pairs closer than 3 NM are the
    # grid neighbours (2 NM) and diagonals (2.83 NM), counted here by brute force.
    side = 32
    gx, gy = np.meshgrid(np.arange(side), np.arange(side))
    x, y = gx.ravel()[:1000] * 2.0 * NM, gy.ravel()[:1000] * 2.0 * NM
    report = check_separation_arrays(np.zeros(1000), np.arange(1000), x, y, np.zeros(1000))
    d = np.hypot(x[:, None] - x[None, :], y[:, None] - y[None, :])
    want = int(np.triu(d < 3 * NM, k=1).sum())
    assert len(report.conflicts) == want
    assert report.pair_records == 1000 * 999 // 2
    assert report.min_horizontal_nm == pytest.approx(2.0)
