"""References built many at once (ReferenceTrajectory.many, with_verticals) are each the
one built alone, to the bit, and the one built alone is the tables' plain join."""

from __future__ import annotations

from typing import Any

import numpy as np
import pytest

from arsim.airspace import load_procedure
from arsim.airspace.waypoint import Waypoint
from arsim.paths import ReferenceTrajectory
from arsim.paths import go_around as ga
from arsim.paths.joined import Rows, Tables, locate_rows
from arsim.paths.segments import advance, locate
from arsim.performance import load_performance
from arsim.wind import Wind

PROCEDURE = load_procedure("lemg-rwy13")
APPROACH = PROCEDURE.approach_from(PROCEDURE.entry.name, include_mapt=True)
A = Waypoint("A", 0.0, 0.0, 1500.0, 120.0)
B = Waypoint("B", 0.0, 15_000.0, 1500.0, 120.0)
C = Waypoint("C", 12_000.0, 15_000.0, 1000.0, 100.0)
D = Waypoint("D", 14_000.0, 13_500.0, 900.0, 75.0)
CLIMB = (np.array([0.0, 500.0, 1500.0, 4000.0]), np.array([100.0, 160.0, 300.0, 700.0]))

ARGUMENTS: list[dict[str, Any]] = [
    {"waypoints": APPROACH, "t0": 12.5},
    {"waypoints": [A, B, C, D], "start": (500.0, -2000.0, 0.3), "start_alt": 1200.0,
     "start_speed": 90.0, "arrive_at_speed": ("C",), "t0": -3.0},
    {"waypoints": [B], "start": (0.0, 0.0, 0.0), "start_speed": 100.0},  # a single leg
    {"waypoints": [A, Waypoint("A2", 0.0, 0.0, 1500.0, 100.0)]},  # no distance at all
    {"waypoints": [A, B, Waypoint("B2", 0.0, 15_000.0, 1500.0, 90.0), C]},  # a zero leg
    {"waypoints": [A, B, C, A, D], "max_accel": 0.2, "transit_only": True},  # A twice
    {"waypoints": [A, Waypoint("K", 3000.0, 9000.0, 1500.0, 110.0, course=1.2), C]},
    {"waypoints": PROCEDURE.conventional_missed_approach(), "start": (0.0, 0.0, 2.3),
     "start_alt": 100.0, "start_speed": 70.0, "t0": 300.0, "vertical": CLIMB},
    {"waypoints": [B, C], "start": (0.0, 0.0, 0.0), "start_alt": 100.0,
     "vertical": (np.array([0.0, 9e5]), np.array([100.0, 9000.0]))},  # past the end
    {"waypoints": APPROACH, "t0": 40.0, "wind": Wind.uniform(12.9, 40.0)},
    {"waypoints": [A, B, C], "arrive_at_speed": ("B", "C"), "wind": Wind.uniform(0.0, 0.0)},
]  # fmt: skip


def _arrays(ref: ReferenceTrajectory) -> dict[str, np.ndarray]:
    """Every array of the reference, its pieces, route pieces and scalars."""
    out = {k: v for k, v in vars(ref).items() if isinstance(v, np.ndarray)}
    out.update({f"geometry{i}": a for i, a in enumerate(ref._geometry)})
    out.update({f"route{i}": a for i, a in enumerate(ref.route_pieces)})
    out["scalars"] = np.array([ref.length, ref.duration, ref.t0, ref.t_end])
    return out


def _assert_same(a: ReferenceTrajectory, b: ReferenceTrajectory) -> None:
    """The two references hold the same arrays, bit for bit, read-only."""
    want, got = _arrays(a), _arrays(b)
    assert want.keys() == got.keys()
    for name, array in want.items():
        assert got[name].shape == array.shape and got[name].tobytes() == array.tobytes(), name
        assert name == "scalars" or not got[name].flags.writeable, name
    assert a.legs == b.legs and a.waypoints == b.waypoints and a.etas.tobytes() == b.etas.tobytes()


def test_many_references_are_each_the_one_built_alone_to_the_bit() -> None:
    together = ReferenceTrajectory.many([*ARGUMENTS, *ARGUMENTS[::-1]])
    for ref, arguments in zip(together, [*ARGUMENTS, *ARGUMENTS[::-1]], strict=True):
        _assert_same(ReferenceTrajectory(**arguments), ref)
        if ref.wind is None:  # its own arrays: keeping it keeps none of the others'
            assert all(a.base is None for a in (*ref.pieces, *ref._geometry, ref._wp_tau))
    assert ReferenceTrajectory.many([]) == []


def test_with_verticals_are_each_with_vertical_to_the_bit() -> None:
    refs = ReferenceTrajectory.many(ARGUMENTS[:9])
    verticals = [CLIMB, None, CLIMB, None, CLIMB, (CLIMB[0] * 0.01, CLIMB[1]), CLIMB,
                 (CLIMB[0] * 100.0, CLIMB[1]), CLIMB]  # fmt: skip
    for ref, v, again in zip(refs, verticals, ReferenceTrajectory.with_verticals(refs, verticals),
                             strict=True):  # fmt: skip
        _assert_same(ref.with_vertical(v), again)


def _plain_join(t: Tables, length: float) -> tuple[np.ndarray, ...]:
    """The pieces of one reference as the single-reference arithmetic computes them:
    ``np.unique`` of the breakpoints and ``locate`` in each table."""
    assert t.geometry is not None
    g_s0, g_x0, g_y0, g_h0, g_k = t.geometry
    a_s0, a_z0, a_slope = t.altitude
    p_s0, p_v0, p_a = (np.array(col, dtype=float) for col in t.speed)
    p_ds = np.diff(np.append(p_s0, length))
    p_v1 = np.sqrt(np.maximum(p_v0**2 + 2.0 * p_a * p_ds, 0.0))
    p_t0 = np.concatenate(([0.0], np.cumsum(2.0 * p_ds / (p_v0 + p_v1))))
    s0 = np.unique(np.concatenate((g_s0, a_s0, p_s0)))
    s0 = s0[(s0 < length) | (s0 == 0.0)]
    g, al, p = locate(g_s0, s0), locate(a_s0, s0), locate(p_s0, s0)
    x0, y0, h0 = advance(g_x0[g], g_y0[g], g_h0[g], g_k[g], s0 - g_s0[g])
    dsp = s0 - p_s0[p]
    v0 = np.sqrt(np.maximum(p_v0[p] ** 2 + 2.0 * p_a[p] * dsp, 0.0))
    tau0 = p_t0[p] + 2.0 * dsp / (p_v0[p] + v0)
    z0 = a_z0[al] + a_slope[al] * (s0 - a_s0[al])
    return s0, x0, y0, h0, g_k[g], z0, a_slope[al], v0, p_a[p], tau0


def test_a_reference_built_alone_is_the_plain_join_of_its_tables() -> None:
    for arguments in ARGUMENTS:
        if arguments.get("wind") is not None:
            continue
        ref = ReferenceTrajectory(**arguments)
        tables = ReferenceTrajectory(**arguments, _defer=True)._pending
        plain = _plain_join(tables._replace(geometry=ref._geometry), ref.length)
        for name, want, got in zip(ref.pieces._fields, plain, ref.pieces, strict=False):
            assert want.tobytes() == got.tobytes(), name


def test_locate_rows_is_locate_in_each_row() -> None:
    """Ties, values before a row's first start and past its last, rows of one start, and
    a row whose starts are not sorted (one at a time, then)."""
    rng = np.random.default_rng(3)
    starts_from, values_from = [0.0, 1.0, 2.0, 2.5, 7.0], [-1.0, 0.0, 1.0, 2.0, 2.2, 7.0, 9.0]
    rows = [np.sort(rng.choice(starts_from, size=rng.integers(1, 6))) for _ in range(40)]
    values = [rng.choice(values_from, size=rng.integers(0, 8)) for _ in rows]
    for unsorted in (False, True):
        if unsorted:
            rows[5] = np.array([3.0, 1.0, 2.0])
        starts = Rows.of(rows)
        flat = np.concatenate(values)
        row = np.repeat(np.arange(len(rows)), [v.size for v in values])
        got = locate_rows(starts, flat, row)
        want = np.concatenate(
            [first + locate(r, v) for r, v, first in zip(rows, values, starts.first, strict=True)]
        )
        assert np.array_equal(got, want)


@pytest.mark.parametrize("early_rate", [0.1, 1000.0])
def test_climbs_cut_short_first_are_the_whole_climbs_to_the_bit(
    monkeypatch: pytest.MonkeyPatch, early_rate: float
) -> None:
    """The climbs first integrated to EARLY_RATE_MPS's top are those integrated over
    their whole horizon (a slow early rate: all at once; a fast one: all again)."""
    perf = load_performance("bada3", "A320")
    refs = ReferenceTrajectory.many(
        [{**ARGUMENTS[7], "vertical": None}, *({**ARGUMENTS[1], "start_alt": z} for z in
                                               (100.0, 900.0, 1499.0, 1600.0))]
    )  # fmt: skip
    z0 = [100.0, 100.0, 900.0, 1499.0, 1600.0]
    z1 = [700.0, 1500.0, 1500.0, 1500.0, 1500.0]
    default = ga.go_around_climbs(refs, perf, 60000.0, 0.0, z0, z1)
    monkeypatch.setattr(ga, "EARLY_RATE_MPS", early_rate)
    other = ga.go_around_climbs(refs, perf, 60000.0, 0.0, z0, z1)
    assert default[-1] is None and other[-1] is None
    for a, b in zip(default[:-1], other[:-1], strict=True):
        assert a is not None and b is not None
        assert a[0].tobytes() == b[0].tobytes() and a[1].tobytes() == b[1].tobytes()
