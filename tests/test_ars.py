"""The Aircraft Reinjection System: gap search, the three waypoints, and the flown result."""

import math

import numpy as np
import pytest

from arsim.airspace import load_procedure
from arsim.atc.ars import AircraftReinjectionSystem, ArsSettings
from arsim.atc.missed_approach import MissedApproachContext
from arsim.paths import ReferenceTrajectory
from arsim.sim import Scenario, Simulation, SimulationResult, summarize, trajectories
from arsim.sim.summary import GHOST_ID
from arsim.units import NM

PROCEDURE = load_procedure("lemg-rwy13")
APPROACH = ReferenceTrajectory(PROCEDURE.approach_from("LOJAS", include_mapt=True))


def context(entries: list[float], aborting: int, spacing: float) -> MissedApproachContext:
    """ATC's view when aircraft ``aborting`` of a flow entering at ``entries`` is at the MAPt."""
    flow = [APPROACH.shifted(t) for t in entries]
    t = flow[aborting].eta("MAPT")
    st = flow[aborting].state_at(t)
    pose = (float(st.x), float(st.y), float(st.heading))
    return MissedApproachContext(
        PROCEDURE, t, aborting, pose, float(st.alt), float(st.ground_speed), flow, spacing
    )


def flow_with_gap(spacing: float, n: int, gap_after: int) -> list[float]:
    steps = [0.0] + [2.0 * spacing if i == gap_after + 1 else spacing for i in range(1, n)]
    return list(np.cumsum(steps))


def test_gap_search_finds_2ts_gaps_behind_in_eta_order() -> None:
    ctx = context(flow_with_gap(90.0, 10, 6), aborting=2, spacing=90.0)
    ars = AircraftReinjectionSystem(ArsSettings(use_flow_end=False))
    gaps = ars.find_gaps(ctx)
    assert [(g.leader, g.follower) for g in gaps] == [(6, 7)]
    assert gaps[0].time_difference_s == pytest.approx(180.0)
    assert gaps[0].aircraft_between == 4
    # The ghost is the leader's trajectory Ts later.
    assert gaps[0].ghost.eta_threshold == pytest.approx(ctx.flow[6].eta_threshold + 90.0)


def test_a_gap_under_2ts_is_no_gap() -> None:
    entries = [0.0, 90.0, 180.0, 270.0, 360.0, 495.0, 585.0]  # 135 s = 1.5 Ts
    ctx = context(entries, aborting=1, spacing=90.0)
    ars = AircraftReinjectionSystem(ArsSettings(use_flow_end=False))
    assert ars.find_gaps(ctx) == []
    clearance = ars.clearance(ctx)
    assert clearance.procedure == "conventional"
    assert "no gap" in clearance.details["fallback_reason"]


def test_t1_and_the_search_limit_are_honoured() -> None:
    ars = AircraftReinjectionSystem(ArsSettings(use_flow_end=False))
    near = context(flow_with_gap(90.0, 8, 3), aborting=2, spacing=90.0)  # ghost 180 s behind
    reason = ars.clearance(near).details["fallback_reason"]
    assert "T1 is 240 s" in reason and "180 s behind" in reason
    far = context(flow_with_gap(180.0, 12, 8), aborting=2, spacing=180.0)  # ghost 1260 s
    reason = ars.clearance(far).details["fallback_reason"]
    assert "not yet past the search limit TOLSU" in reason


def test_reinjection_geometry_and_timing_on_the_straight_final() -> None:
    ctx = context(flow_with_gap(90.0, 10, 6), aborting=2, spacing=90.0)
    ars = AircraftReinjectionSystem(ArsSettings(use_flow_end=False))
    clearance = ars.clearance(ctx)
    assert clearance.procedure == "ars"
    d = clearance.details
    w1, w2, w3 = clearance.waypoints[:3]
    ghost = clearance.ghost
    ref = clearance.reference
    assert ghost is not None and ref is not None
    # W3 lies on the approach path, on its course, where the ghost is when a1 gets there.
    s3 = ghost.length - d["reinjection_point"]["distance_to_threshold_m"]
    on_path = ghost.state_at_distance(s3)
    assert math.hypot(float(on_path.x) - w3.x, float(on_path.y) - w3.y) < 1e-6
    assert w3.course == pytest.approx(float(on_path.heading))
    assert ref.eta("ARS3") == pytest.approx(float(ghost.time_at_distance(s3)), abs=0.05)
    assert d["reinjection_point"]["distance_to_threshold_m"] >= 4 * NM
    # W1: 1.5 NM on the runway track from where a1 aborted; W2: 3.5 NM beside the
    # approach course abeam W1, heading back along it (the downwind).
    track = PROCEDURE.runway.track
    x0, y0, _ = ctx.pose
    assert (w1.x - x0, w1.y - y0) == pytest.approx(
        (1.5 * NM * math.sin(track), 1.5 * NM * math.cos(track))
    )
    h3 = w3.course
    lateral = (w2.x - w1.x) * math.cos(h3) - (w2.y - w1.y) * math.sin(h3)
    assert abs(lateral) == pytest.approx(3.5 * NM)
    assert (w2.course - h3) % (2 * math.pi) == pytest.approx(math.pi)
    # The rest of the approach after W3 is the ghost's own.
    assert [w.name for w in clearance.waypoints[3:]] == ["MAPT", "RWY13"]


@pytest.fixture(scope="module")
def ars_90_4() -> SimulationResult:
    return Simulation(Scenario(spacing_s=90.0, aircraft_to_gap=4, missed_approach="ars")).run()


def test_malaga_90_s_4_aircraft_lands_in_the_gap(ars_90_4: SimulationResult) -> None:
    res = ars_90_4
    df = trajectories(res)
    s = summarize(res, df)
    rein = s["reinjection"]
    assert rein is not None and rein["aircraft_between"] == 4
    assert rein["gap"] == {"leader": 6, "follower": 7, "time_difference_s": 180.0}
    # Lands between the gap's leader and follower, Ts after the leader.
    landed = res.landed
    assert landed[6] < landed[2] < landed[7]
    assert landed[2] - landed[6] == pytest.approx(90.0, abs=3.0)
    # MAPt to MAPt is the ghost's (k + 1) Ts behind, less the flown aircraft's lag.
    assert s["mapt_to_mapt_s"] == pytest.approx(5 * 90.0, abs=5.0)
    assert abs(rein["timing_error_s"]) < 3.0
    a1 = df[(df.aircraft == 2) & (df.t_s >= res.missed_at[0])]
    for w in rein["waypoints"]:
        miss = np.min(np.hypot(a1.x_m - w["x_m"], a1.y_m - w["y_m"]))
        assert miss < 0.5 * NM, w["name"]
    assert [
        c for c in s["separation"]["conflicts"] if 2 in (c["aircraft_a"], c["aircraft_b"])
    ] == []
    ghost = df[df.aircraft == GHOST_ID]
    assert ghost.ghost.all() and len(ghost) > 300
    assert s["mapt_to_mapt_fuel_kg"] < 500.0


GRID = [(ts, k) for ts in (60.0, 90.0, 120.0, 150.0, 180.0) for k in (2, 4, 6, 8)]


@pytest.mark.parametrize(("ts", "k"), GRID)
def test_every_spacing_either_reinjects_into_its_gap_or_says_why(ts: float, k: int) -> None:
    res = Simulation(Scenario(spacing_s=ts, aircraft_to_gap=k, missed_approach="ars")).run()
    s = summarize(res)
    assert s["all_landed"]
    rein = s["reinjection"]
    if rein is None:
        assert s["fallback_reason"]
        assert s["mapt_to_mapt_s"] > 1800.0  # the conventional procedure was flown
        return
    mine = [c for c in s["separation"]["conflicts"] if 2 in (c["aircraft_a"], c["aircraft_b"])]
    assert mine == []
    assert abs(rein["timing_error_s"]) < 3.0
    # a1 lands in the ghost's slot; with the designated gap that is (k + 1) Ts behind.
    assert s["landed"]["2"] == pytest.approx(rein["ghost_eta_s"], abs=3.0)
    if rein["aircraft_between"] == k:
        assert s["mapt_to_mapt_s"] == pytest.approx((k + 1) * ts, abs=5.0)
