"""Separation monitor: every pair of aircraft at every record, in conflict or not.

Frame: x east, y north, alt above MSL (m), as everywhere in arsim; distances are
computed in metres and converted to NM and ft only in the report (its edge).

Two rules, as in the paper's "Aircraft Reinjection System" section:

- distance (ICAO radar separation): a pair is in conflict when its horizontal distance is
  below ``horizontal_nm`` (3 NM) AND its vertical distance below ``vertical_ft``
  (1000 ft); a distance exactly at the minimum is separated.
- time (the paper's Time-Based Separation, for pairs in trail on the final approach):
  when both aircraft are ``on_final`` and ``SeparationMinima.time_s`` (the flow's Ts) is
  given, the pair is judged only by its time spacing, the follower being the aircraft
  farther from the threshold; a conflict when the spacing is below
  ``time_s - time_tolerance_s``. The spacing is, by default (``spacing="history"``), the
  paper's meaning of Time-Based Separation: the time between the two aircraft passing
  the same point, ``t - tau`` with ``tau`` the time at which the leader was at the
  follower's current distance to threshold, interpolated in the leader's own records on
  final. The spec's instantaneous formula ``(d_follower - d_leader) / v_follower`` (s),
  d the along-track distance to the threshold, reads a flow decelerating on final as
  squeezed (at Málaga, 82 to 72 m/s after the FAP: 159 s for a true Ts = 180 s); it is
  kept as ``spacing="follower"``, and is the fallback when the leader's history does not
  reach back to the follower (see :class:`SeparationMinima`).

Conflicts are reported per episode: consecutive records at which the same pair is in
conflict under the same rule make one row. Records are grouped by exact equality of
``t_s`` (the engine writes one time per record), and pair work is vectorized over all
record times at once, in chunks of at most ``PAIR_CHUNK`` pairs to bound memory.

Entry points: :func:`check_separation` (a DataFrame of records),
:func:`check_separation_arrays` (plain arrays, for the engine),
:class:`SeparationMonitor` (the same fed record by record during a run) and
:func:`pairwise_distances` (every pair of every record, for analysis).
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Iterator
from dataclasses import dataclass, field
from typing import Any, Literal

import numpy as np
import numpy.typing as npt
import pandas as pd

from arsim.errors import InputRangeError
from arsim.units import FT, NM

FloatArray = npt.NDArray[np.float64]
IntArray = npt.NDArray[np.intp]
BoolArray = npt.NDArray[np.bool_]

PAIR_CHUNK = 2_000_000
"""Most pairs judged in one vectorized block (about 100 MB of temporaries); a record with
more pairs than this (over 2000 aircraft at once) is still judged as one block."""

DEFAULT_TIME_TOLERANCE_S = 10.0
"""Default tolerance on Ts for the time rule, s: about 0.4 NM at a 75 m/s final approach
speed, above the few seconds by which flown aircraft lag their 4D reference (issue 4
accepts threshold spacing within a few seconds of Ts) plus the 1 s record quantization,
and a third of the 30 s step between the paper's Ts values, so a pair squeezed by one
step of the flow is still flagged."""

CONFLICT_COLUMNS = [
    "aircraft_a",
    "aircraft_b",
    "rule",
    "t_start_s",
    "t_end_s",
    "n_records",
    "min_horizontal_nm",
    "min_vertical_ft",
    "min_time_spacing_s",
]
"""Columns of :attr:`SeparationReport.conflicts`, one row per conflict episode."""

ROUNDING_M = 1e-3
"""A distance within this of a minimum (m) counts as at the minimum, i.e. separated, so
that levels 1000 ft apart stored in metres (304.79999... m) are not flagged by rounding."""

_DISTANCE, _TIME = 0, 1
_RULE_NAMES = np.array(["distance", "time"], dtype=object)


@dataclass(frozen=True)
class SeparationMinima:
    """The separation rule.

    ``horizontal_nm`` (NM) and ``vertical_ft`` (ft) are the distance minima; ``time_s``
    (s) the flow's spacing Ts for pairs in trail on final, ``None`` to judge those pairs
    by distance too; ``time_tolerance_s`` (s) how far below Ts a spacing may fall before
    it is a conflict. ``spacing`` is how a pair in trail is turned into a time:

    - ``"history"`` (default, the paper's Time-Based Separation): ``t - tau``, ``tau`` the
      time at which the leader was at the follower's current distance to threshold,
      interpolated linearly in the leader's records of its current stint on final (its
      run of consecutive records on final; a record off final ends a stint, a missing
      record does not). The leader's time at a distance is the FIRST time it was at or
      inside it (a running minimum of its distance), so a distance that wobbles back by
      noise does not move it. Where the leader's stint starts closer to the threshold
      than the follower now is (a leader that joined the final ahead of the follower's
      position, e.g. a reinjected aircraft, records that begin mid-final, or a follower
      a few metres before its leader's first record on final), the spacing is the time
      since the leader's first record plus the follower's remaining way to that point at
      the follower's speed.
    - ``"follower"`` (the spec): ``(d_follower - d_leader) / v_follower``, the gap at the
      follower's current speed; it underestimates the spacing when the flow decelerates
      on final.
    - ``"mean"``: the same gap at the mean of both aircraft's current speeds.
    """

    horizontal_nm: float = 3.0
    vertical_ft: float = 1000.0
    time_s: float | None = None
    time_tolerance_s: float = DEFAULT_TIME_TOLERANCE_S
    spacing: Literal["history", "follower", "mean"] = "history"

    def __post_init__(self) -> None:
        for name in ("horizontal_nm", "vertical_ft"):
            value = getattr(self, name)
            if not (math.isfinite(value) and value > 0.0):
                raise InputRangeError(f"must be positive, got {value}", field=name)
        if self.time_s is not None and not (math.isfinite(self.time_s) and self.time_s > 0.0):
            raise InputRangeError(f"must be positive, got {self.time_s}", field="time_s")
        tol = self.time_tolerance_s
        if not (math.isfinite(tol) and tol >= 0.0):
            raise InputRangeError(f"must be >= 0, got {tol}", field="time_tolerance_s")
        if self.time_s is not None and tol >= self.time_s:
            raise InputRangeError(
                f"must be below time_s ({self.time_s}), got {tol}", field="time_tolerance_s"
            )
        if self.spacing not in ("history", "follower", "mean"):
            raise InputRangeError(
                f"must be 'history', 'follower' or 'mean', got {self.spacing!r}", field="spacing"
            )

    def to_dict(self) -> dict[str, Any]:
        """The rule as JSON-ready values (``time_s`` None when the time rule is off)."""
        return {
            "horizontal_nm": float(self.horizontal_nm),
            "vertical_ft": float(self.vertical_ft),
            "time_s": None if self.time_s is None else float(self.time_s),
            "time_tolerance_s": float(self.time_tolerance_s),
            "spacing": self.spacing,
        }


@dataclass(frozen=True)
class PairDistances:
    """Every pair of aircraft present at the same record time.

    ``i``, ``j`` index the input arrays (aircraft ``ids[i] < ids[j]``); ``t_s`` the
    record time (s); ``horizontal_m`` and ``vertical_m`` (>= 0) the distances (m).
    """

    t_s: FloatArray
    i: IntArray
    j: IntArray
    horizontal_m: FloatArray
    vertical_m: FloatArray


@dataclass(frozen=True, eq=False)
class SeparationReport:
    """What the monitor found, in the units a controller reads (NM, ft, s).

    ``min_horizontal_nm`` is the smallest horizontal distance among distance-judged pairs
    that were NOT vertically separated (vertical < ``vertical_ft``), and
    ``min_vertical_ft`` the smallest vertical distance among distance-judged pairs that
    were NOT horizontally separated (horizontal < ``horizontal_nm``): each is how close
    the other minimum came to being lost (two aircraft stacked 2000 ft apart are not a
    near miss), so either is below its minimum exactly when there is a distance conflict.
    ``min_time_spacing_s`` is the smallest time spacing among pairs judged by the time
    rule. A minimum with no qualifying pair (empty input, one aircraft, everyone well
    apart) is NaN here and ``None`` in :meth:`to_dict`. ``pair_records`` counts the
    pair-records judged; ``conflicts`` has one row per episode (:data:`CONFLICT_COLUMNS`),
    sorted by start time then aircraft.
    """

    minima: SeparationMinima
    min_horizontal_nm: float
    min_vertical_ft: float
    min_time_spacing_s: float
    conflicts: pd.DataFrame
    pair_records: int

    def involving(self, aircraft_id: object) -> pd.DataFrame:
        """Conflict episodes in which ``aircraft_id`` is one of the two aircraft."""
        c = self.conflicts
        mask = (c["aircraft_a"] == aircraft_id) | (c["aircraft_b"] == aircraft_id)
        return c.loc[mask].reset_index(drop=True)

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready summary (summary.json's ``separation``): minima, conflicts, the rule."""
        conflicts = [
            {key: _json_scalar(value) for key, value in row.items()}
            for row in self.conflicts.to_dict(orient="records")
        ]
        return {
            "min_horizontal_nm": _json_scalar(self.min_horizontal_nm),
            "min_vertical_ft": _json_scalar(self.min_vertical_ft),
            "min_time_spacing_s": _json_scalar(self.min_time_spacing_s),
            "conflicts": conflicts,
            "minima": self.minima.to_dict(),
        }


def _json_scalar(value: Any) -> Any:
    """A Python int, float, str or None (for NaN) from a numpy or pandas scalar."""
    if isinstance(value, np.generic):
        value = value.item()
    if isinstance(value, float) and not math.isfinite(value):
        return None
    return value


def _empty_conflicts() -> pd.DataFrame:
    """A conflicts table with no rows and the right columns."""
    frame = pd.DataFrame({name: pd.Series(dtype=float) for name in CONFLICT_COLUMNS})
    frame["aircraft_a"] = frame["aircraft_a"].astype(object)
    frame["aircraft_b"] = frame["aircraft_b"].astype(object)
    frame["rule"] = frame["rule"].astype(object)
    frame["n_records"] = frame["n_records"].astype(np.int64)
    return frame


def _pair_indices(counts: IntArray, lo: int, hi: int, starts: IntArray) -> tuple[IntArray, ...]:
    """Positions (i, j, group) of all pairs i < j within groups lo..hi-1 of sorted rows.

    Groups are consecutive runs of rows (``starts``, ``counts``); row k of a group of n
    rows starting at s pairs with the n - 1 - (k - s) rows after it, so repeating k that
    many times and adding 1, 2, ... gives every pair with no Python loop.
    """
    n = counts[lo:hi]
    group = np.repeat(np.arange(lo, hi), n)
    rows = np.arange(starts[lo], starts[hi - 1] + counts[hi - 1]) if hi > lo else np.arange(0)
    after = (starts[group] + counts[group] - 1 - rows).astype(np.intp)
    i = np.repeat(rows, after)
    first = np.cumsum(after) - after
    j = i + 1 + (np.arange(i.size) - np.repeat(first, after))
    return i, j, np.repeat(group, after)


def _chunks(pairs_per_group: IntArray) -> Iterator[tuple[int, int]]:
    """Ranges [lo, hi) of groups holding at most PAIR_CHUNK pairs (at least one group)."""
    cum = np.cumsum(pairs_per_group)
    lo = 0
    n_groups = pairs_per_group.size
    while lo < n_groups:
        base = cum[lo - 1] if lo else 0
        hi = int(np.searchsorted(cum, base + PAIR_CHUNK, side="right"))
        hi = max(hi, lo + 1)
        yield lo, hi
        lo = hi


@dataclass(frozen=True)
class _Sorted:
    """Records of one update, cleaned and sorted by (t, aircraft); groups are record times."""

    rows: IntArray
    ids: npt.NDArray[Any]
    t: FloatArray
    x: FloatArray
    y: FloatArray
    alt: FloatArray
    final: BoolArray | None
    dist: FloatArray | None
    speed: FloatArray | None
    starts: IntArray
    counts: IntArray


def _as_float(name: str, value: npt.ArrayLike, size: int) -> FloatArray:
    """A 1-D float array of ``size`` values, or ValueError naming the argument."""
    arr = np.asarray(value, dtype=float).reshape(-1)
    if arr.size != size:
        raise ValueError(f"{name}: expected {size} values, got {arr.size}")
    return arr


def _first_bad(ids: npt.NDArray[Any], t: FloatArray, bad: BoolArray, what: str) -> None:
    """Raise ValueError naming the first (aircraft, time) where ``bad`` holds."""
    if bad.any():
        k = int(np.flatnonzero(bad)[0])
        raise ValueError(f"aircraft {ids[k]!r} at t={t[k]} s: {what}")


def _prepare(
    t_s: npt.ArrayLike,
    aircraft: npt.ArrayLike,
    x_m: npt.ArrayLike,
    y_m: npt.ArrayLike,
    alt_m: npt.ArrayLike,
    on_final: npt.ArrayLike | None,
    dist_to_threshold_m: npt.ArrayLike | None,
    speed_mps: npt.ArrayLike | None,
    ghost: npt.ArrayLike | None,
    exclude: npt.NDArray[Any],
    time_rule: bool,
) -> _Sorted:
    """Validate, drop ghosts and excluded aircraft, sort by (t, aircraft)."""
    ids = np.asarray(aircraft).reshape(-1)
    size = ids.size
    t = _as_float("t_s", t_s, size)
    x = _as_float("x_m", x_m, size)
    y = _as_float("y_m", y_m, size)
    alt = _as_float("alt_m", alt_m, size)
    keep = np.ones(size, dtype=bool)
    if ghost is not None:
        keep &= ~_as_bool("ghost", ghost, size)
    if exclude.size:
        keep &= ~np.isin(ids, exclude)
    # The time rule needs on_final; without it every pair is judged by distance.
    final = _as_bool("on_final", on_final, size) if (time_rule and on_final is not None) else None
    dist = speed = None
    if final is not None:
        if dist_to_threshold_m is None or speed_mps is None:
            raise ValueError("the time rule needs dist_to_threshold_m and speed_mps with on_final")
        dist = _as_float("dist_to_threshold_m", dist_to_threshold_m, size)
        speed = _as_float("speed_mps", speed_mps, size)
    rows = np.flatnonzero(keep)
    ids, t, x, y, alt = ids[keep], t[keep], x[keep], y[keep], alt[keep]
    _first_bad(ids, t, ~np.isfinite(t), "t_s is not finite")
    _first_bad(ids, t, ~(np.isfinite(x) & np.isfinite(y) & np.isfinite(alt)), "position not finite")
    if final is not None and dist is not None and speed is not None:
        final, dist, speed = final[keep], dist[keep], speed[keep]
        _first_bad(ids, t, final & ~np.isfinite(dist), "on final without dist_to_threshold_m")
        _first_bad(ids, t, final & ~(speed > 0.0), "on final with a speed that is not > 0")
    try:
        _, code = np.unique(ids, return_inverse=True)
    except TypeError as error:
        raise ValueError("aircraft ids must be mutually orderable (all int or all str)") from error
    order = np.lexsort((code.reshape(-1), t))
    rows, ids, t, code = rows[order], ids[order], t[order], code[order]
    x, y, alt = x[order], y[order], alt[order]
    if final is not None and dist is not None and speed is not None:
        final, dist, speed = final[order], dist[order], speed[order]
    same_time = t[1:] == t[:-1]
    _first_bad(ids[1:], t[1:], same_time & (code[1:] == code[:-1]), "two records at one time")
    starts = np.flatnonzero(np.concatenate(([True], ~same_time))) if t.size else np.arange(0)
    counts = np.diff(np.append(starts, t.size))
    return _Sorted(rows, ids, t, x, y, alt, final, dist, speed, starts, counts)


def _as_bool(name: str, value: npt.ArrayLike, size: int) -> BoolArray:
    """A 1-D bool array of ``size`` values, or ValueError naming the argument."""
    arr = np.asarray(value, dtype=bool).reshape(-1)
    if arr.size != size:
        raise ValueError(f"{name}: expected {size} values, got {arr.size}")
    return arr


def pairwise_distances(
    t_s: npt.ArrayLike,
    aircraft: npt.ArrayLike,
    x_m: npt.ArrayLike,
    y_m: npt.ArrayLike,
    alt_m: npt.ArrayLike,
) -> PairDistances:
    """Horizontal and vertical distance (m) of every pair of aircraft at each record time.

    Arrays of one row per aircraft per record: time (s), aircraft id, x east, y north and
    altitude (m). Holds every pair in memory (n (n - 1) / 2 per record); to judge
    separation over long runs use :func:`check_separation_arrays`, which works in chunks.
    """
    recs = _prepare(
        t_s, aircraft, x_m, y_m, alt_m, None, None, None, None, np.array([]), time_rule=False
    )
    counts = recs.counts
    i, j, _ = _pair_indices(counts, 0, counts.size, recs.starts)
    return PairDistances(
        t_s=recs.t[i],
        i=recs.rows[i],
        j=recs.rows[j],
        horizontal_m=np.hypot(recs.x[j] - recs.x[i], recs.y[j] - recs.y[i]),
        vertical_m=np.abs(recs.alt[j] - recs.alt[i]),
    )


@dataclass(eq=False)
class _FinalHistory:
    """Every aircraft's records on final, kept across monitor updates for ``"history"``.

    A stint is a run of consecutive records of one aircraft on final. Of its records only
    those that set a new minimum of the distance to threshold are kept: they are strictly
    decreasing in distance (increasing in time), so "when was the leader at distance d"
    is one interpolation. Samples sit in flat arrays sorted by (stint, time), so all
    pair-records of an update are resolved with one ``np.interp`` over all stints (each
    stint mapped to its own disjoint interval of the interpolation axis); the stints
    that have ended are dropped after each update, so the arrays hold only open stints.
    """

    ids: npt.NDArray[Any] = field(default_factory=lambda: np.array([]))
    open_stint: IntArray = field(default_factory=lambda: np.zeros(0, dtype=np.intp))
    run_min: FloatArray = field(default_factory=lambda: np.zeros(0))
    n_stints: int = 0
    stint: IntArray = field(default_factory=lambda: np.zeros(0, dtype=np.intp))
    t: FloatArray = field(default_factory=lambda: np.zeros(0))
    d: FloatArray = field(default_factory=lambda: np.zeros(0))
    closed: bool = False
    _axis: tuple[IntArray, FloatArray, float, float] | None = None

    def _know(self, ids: npt.NDArray[Any]) -> IntArray:
        """Codes of ``ids`` in :attr:`ids`, registering the aircraft not seen before."""
        seen = np.unique(ids)
        try:
            merged = seen if self.ids.size == 0 else np.union1d(self.ids, seen)
        except TypeError as error:
            raise ValueError(
                "aircraft ids must be mutually orderable (all int or all str)"
            ) from error
        if merged.size != self.ids.size:
            open_stint = np.full(merged.size, -1, dtype=np.intp)
            run_min = np.full(merged.size, np.inf)
            if self.ids.size:
                at = np.searchsorted(merged, self.ids)
                open_stint[at], run_min[at] = self.open_stint, self.run_min
            self.ids, self.open_stint, self.run_min = merged, open_stint, run_min
        codes: IntArray = np.searchsorted(self.ids, ids)
        return codes

    def record(
        self, ids: npt.NDArray[Any], t: FloatArray, final: BoolArray, dist: FloatArray
    ) -> IntArray:
        """Add one update's records (later than all before); the stint of each row (-1 off)."""
        code = self._know(ids)
        order = np.lexsort((t, code))
        g, f, tt, dd = code[order], final[order], t[order], dist[order]
        first = np.ones(g.size, dtype=bool)
        first[1:] = g[1:] != g[:-1]
        last = np.ones(g.size, dtype=bool)
        last[:-1] = first[1:]
        was_open = self.open_stint[g] >= 0
        prev_final = np.where(first, was_open, np.roll(f, 1))
        new = f & ~prev_final  # a stint starts here
        cont = f & first & was_open  # a stint open at the previous update goes on
        fi = np.flatnonzero(f)
        starts = (new | cont)[fi]  # over rows on final, the first row of each segment
        seg = np.cumsum(starts) - 1
        heads = fi[starts]
        seg_stint = np.where(new[heads], self.n_stints + np.cumsum(new)[heads] - 1, -1)
        seg_stint = np.where(cont[heads], self.open_stint[g[heads]], seg_stint)
        init = np.where(cont[heads], self.run_min[g[heads]], np.inf)
        stint_f, d_f, t_f = seg_stint[seg], dd[fi], tt[fi]
        # Running minimum of the distance within each segment, exact: on integer ranks,
        # each segment shifted below the previous ones so the accumulation restarts.
        levels, rank = np.unique(d_f, return_inverse=True)
        shift = seg * levels.size
        run_min = (
            levels[np.minimum.accumulate(rank.reshape(-1) - shift) + shift] if fi.size else d_f
        )
        run_min = np.minimum(run_min, init[seg])
        before = np.empty_like(run_min)
        before[1:] = run_min[:-1]
        before[starts] = init
        keep = d_f < before  # a new minimum: the first time the aircraft is this close
        stint_row = np.full(g.size, -1, dtype=np.intp)
        stint_row[fi] = stint_f
        min_row = np.full(g.size, np.inf)
        min_row[fi] = run_min
        old = self.open_stint[g[last]]
        now = stint_row[last]
        n_new = int(new.sum())
        ended = ((old >= 0) & (old != now)).any() or int((now >= self.n_stints).sum()) < n_new
        self.closed = self.closed or bool(ended)
        self.open_stint[g[last]], self.run_min[g[last]] = now, min_row[last]
        self.n_stints += n_new
        if keep.any():
            s_new, t_new, d_new = stint_f[keep], t_f[keep], d_f[keep]
            by = np.lexsort((t_new, s_new))
            s_new, t_new, d_new = s_new[by], t_new[by], d_new[by]
            at = np.searchsorted(self.stint, s_new, side="right")
            self.stint = np.insert(self.stint, at, s_new)
            self.t = np.insert(self.t, at, t_new)
            self.d = np.insert(self.d, at, d_new)
            self._axis = None
        out = np.empty(g.size, dtype=np.intp)
        out[order] = stint_row
        return out

    def time_at(
        self,
        stint: IntArray,
        dist: FloatArray,
        speed: FloatArray,
        follower: IntArray | None = None,
        now: FloatArray | None = None,
    ) -> FloatArray:
        """Time (s) at which ``stint`` was first at ``dist`` (m).

        Beyond the stint's first record (farther from the threshold than it has been
        seen on final) the time is extrapolated back from that record at ``speed`` (m/s,
        the follower's): t_first - (dist - d_first) / speed. So a follower entering the
        final a few metres before its leader's first record is not judged by a distance
        ratio, and a leader that joined the final late (a reinjected aircraft) gives the
        follower's formula from its joining point. Given the ``follower``'s stints and the
        times ``now`` of the samples, where the follower's own records already reach the
        leader's first point (all records judged at once), the spacing is instead the
        difference of the two aircraft's passage times at that point.

        Every ``stint`` must be open at some row of the last :meth:`record` and ``dist``
        not below that stint's distance at such a row (the follower is behind its leader).
        """
        if dist.size == 0:
            return np.zeros(0)
        if self._axis is None:
            head = np.ones(self.stint.size, dtype=bool)
            head[1:] = self.stint[1:] != self.stint[:-1]
            d_max, d_min = float(self.d.max()), float(self.d.min())
            span = d_max - d_min + 1.0  # each stint gets [k span, k span + span - 1]
            block = np.cumsum(head) - 1
            self._axis = (np.flatnonzero(head), block * span + (d_max - self.d), span, d_max)
        heads, axis, span, d_max = self._axis
        k = np.searchsorted(self.stint[heads], stint)
        first = heads[k]
        covered = dist <= self.d[first]
        tau = self.t[first] - (dist - self.d[first]) / speed
        tau[covered] = np.interp(k[covered] * span + (d_max - dist[covered]), axis, self.t)
        if follower is not None and now is not None and not covered.all():
            # Where the follower's own records reach the leader's first point on final
            # (judging all records at once), the spacing is the difference of the two
            # passage times there: tau = t_now - (t_follower_there - t_leader_there).
            ahead = np.flatnonzero(~covered)
            kf = np.searchsorted(self.stint[heads], follower[ahead])
            reached = self._reaches(kf, self.d[first[ahead]])
            at = ahead[reached]
            t_f = np.interp(kf[reached] * span + (d_max - self.d[first[at]]), axis, self.t)
            tau[at] = now[at] - (t_f - self.t[first[at]])
        return tau

    def _reaches(self, k: IntArray, dist: FloatArray) -> npt.NDArray[np.bool_]:
        """Whether the stints of block index k have records at or inside ``dist`` (m)."""
        heads = self._axis[0] if self._axis is not None else np.zeros(0, dtype=np.intp)
        return (self.d[heads[k]] >= dist) & (np.minimum.reduceat(self.d, heads)[k] <= dist)

    def prune(self) -> None:
        """Drop the samples of stints no longer open (they can lead no one any more)."""
        if not self.closed:
            return
        keep = np.isin(self.stint, self.open_stint[self.open_stint >= 0])
        self.stint, self.t, self.d = self.stint[keep], self.t[keep], self.d[keep]
        self.closed, self._axis = False, None


@dataclass(eq=False)
class SeparationMonitor:
    """Separation judged record by record during a run; :meth:`report` at any time.

    Each :meth:`update` takes one or more records (all later than those already given);
    episodes merge across updates. ``exclude`` lists aircraft ids never judged (e.g. the
    ARS ghost, which is virtual and cannot be in conflict). With the ``"history"`` spacing
    the monitor keeps each aircraft's records of its current stint on final (only those
    that bring it closer to the threshold) across updates, so judging record by record
    gives the same spacings as judging all records at once.
    """

    minima: SeparationMinima = field(default_factory=SeparationMinima)
    exclude: Iterable[object] = ()
    only: object | None = None
    """Judge only the pairs that include this aircraft (all aircraft still make the
    history the time rule reads): a planner checking one aircraft's new route."""
    _exclude: npt.NDArray[Any] = field(init=False, repr=False)
    _last_t: float = field(default=-math.inf, init=False, repr=False)
    _n_records: int = field(default=0, init=False, repr=False)
    _pair_records: int = field(default=0, init=False, repr=False)
    _min_h2: float = field(default=math.inf, init=False, repr=False)
    _min_dv: float = field(default=math.inf, init=False, repr=False)
    _min_spacing: float = field(default=math.inf, init=False, repr=False)
    _samples: list[dict[str, npt.NDArray[Any]]] = field(
        default_factory=list, init=False, repr=False
    )
    _history: _FinalHistory = field(default_factory=_FinalHistory, init=False, repr=False)

    def __post_init__(self) -> None:
        self._exclude = np.asarray(list(self.exclude))

    def update(
        self,
        t_s: npt.ArrayLike,
        aircraft: npt.ArrayLike,
        x_m: npt.ArrayLike,
        y_m: npt.ArrayLike,
        alt_m: npt.ArrayLike,
        *,
        on_final: npt.ArrayLike | None = None,
        dist_to_threshold_m: npt.ArrayLike | None = None,
        speed_mps: npt.ArrayLike | None = None,
        ghost: npt.ArrayLike | None = None,
    ) -> None:
        """Judge records given as arrays of one row per aircraft per record time.

        t_s (s), x_m, y_m, alt_m (m) and aircraft ids (all int or all str); for the time
        rule ``on_final`` (bool), ``dist_to_threshold_m`` (m along track) and
        ``speed_mps`` (m/s along track, ground speed) where on final; ``ghost`` (bool)
        rows are ignored. Raises ValueError on non-finite data, two rows of one aircraft
        at one time, or a time not later than the previous update's.
        """
        m = self.minima
        time_rule = m.time_s is not None
        recs = _prepare(
            t_s, aircraft, x_m, y_m, alt_m, on_final, dist_to_threshold_m, speed_mps, ghost,
            self._exclude, time_rule,
        )  # fmt: skip
        if recs.t.size == 0:
            return
        if recs.t[0] <= self._last_t:
            raise ValueError(
                f"record time {recs.t[0]} s is not after the previous update's {self._last_t} s"
            )
        h_min2 = (m.horizontal_nm * NM - ROUNDING_M) ** 2
        v_min = m.vertical_ft * FT - ROUNDING_M
        t_limit = (m.time_s - m.time_tolerance_s) if m.time_s is not None else -math.inf
        counts = recs.counts
        stint_of = None
        if recs.final is not None and recs.dist is not None and m.spacing == "history":
            stint_of = self._history.record(recs.ids, recs.t, recs.final, recs.dist)
        pairs_per_group = counts * (counts - 1) // 2
        for lo, hi in _chunks(pairs_per_group):
            i, j, group = _pair_indices(counts, lo, hi, recs.starts)
            if self.only is not None:
                mine = (recs.ids[i] == self.only) | (recs.ids[j] == self.only)
                i, j, group = i[mine], j[mine], group[mine]
            self._pair_records += i.size
            if i.size == 0:
                continue
            dv = np.abs(recs.alt[j] - recs.alt[i])
            h2 = np.square(recs.x[j] - recs.x[i]) + np.square(recs.y[j] - recs.y[i])
            spacing = np.full(i.size, np.nan)
            if recs.final is not None and recs.dist is not None and recs.speed is not None:
                timed = recs.final[i] & recs.final[j]
                ti, tj = i[timed], j[timed]
                di, dj = recs.dist[ti], recs.dist[tj]
                # The follower is the aircraft farther from the threshold (ties: either,
                # the spacing is then 0 whatever the speed).
                follower = np.where(di >= dj, ti, tj)
                v = recs.speed[follower]
                if m.spacing == "mean":
                    v = 0.5 * (recs.speed[ti] + recs.speed[tj])
                gap_s = np.abs(di - dj) / v
                if stint_of is not None:
                    leader = np.where(di >= dj, tj, ti)
                    tau = self._history.time_at(
                        stint_of[leader],
                        recs.dist[follower],
                        v,
                        stint_of[follower],
                        recs.t[follower],
                    )
                    gap_s = recs.t[follower] - tau
                spacing[timed] = gap_s
                if timed.any():
                    self._min_spacing = min(self._min_spacing, float(spacing[timed].min()))
                by_distance = ~timed
            else:
                timed = np.zeros(i.size, dtype=bool)
                by_distance = np.ones(i.size, dtype=bool)
            close_v = by_distance & (dv < v_min)
            close_h = by_distance & (h2 < h_min2)
            if close_v.any():
                self._min_h2 = min(self._min_h2, float(h2[close_v].min()))
            if close_h.any():
                self._min_dv = min(self._min_dv, float(dv[close_h].min()))
            conflict = (close_v & close_h) | (timed & (spacing < t_limit))
            if conflict.any():
                k = np.flatnonzero(conflict)
                self._samples.append(
                    {
                        "a": recs.ids[i[k]],
                        "b": recs.ids[j[k]],
                        "rule": np.where(timed[k], _TIME, _DISTANCE),
                        "record": self._n_records + group[k],
                        "t": recs.t[i[k]],
                        "h": np.sqrt(h2[k]),
                        "v": dv[k],
                        "spacing": spacing[k],
                    }
                )
        self._history.prune()
        self._n_records += counts.size
        self._last_t = float(recs.t[-1])

    def report(self) -> SeparationReport:
        """The minima and the conflict episodes of everything given so far."""
        return SeparationReport(
            minima=self.minima,
            min_horizontal_nm=math.sqrt(self._min_h2) / NM if self._min_h2 < math.inf else math.nan,
            min_vertical_ft=self._min_dv / FT if self._min_dv < math.inf else math.nan,
            min_time_spacing_s=self._min_spacing if self._min_spacing < math.inf else math.nan,
            conflicts=_episodes(self._samples),
            pair_records=self._pair_records,
        )


def _episodes(samples: list[dict[str, npt.NDArray[Any]]]) -> pd.DataFrame:
    """Merge conflict samples into episodes: same pair, same rule, consecutive records.

    "Consecutive" counts distinct record times of the input, so a record at which the pair
    is separated, or at which one of the two is absent, ends an episode; a stretch of time
    with no record at all does not (there is nothing to say the conflict stopped).
    Sorted and reduced with numpy (a planner judges many candidate routes).
    """
    if not samples:
        return _empty_conflicts()
    col = {key: np.concatenate([part[key] for part in samples]) for key in samples[0]}
    a_code, a_ids = pd.factorize(col["a"], sort=True)
    b_code, b_ids = pd.factorize(col["b"], sort=True)
    order = np.lexsort((col["record"], col["rule"], b_code, a_code))
    a_code, b_code = a_code[order], b_code[order]
    rule, record = col["rule"][order], col["record"][order]
    new = np.ones(order.size, dtype=bool)
    new[1:] = (
        (a_code[1:] != a_code[:-1])
        | (b_code[1:] != b_code[:-1])
        | (rule[1:] != rule[:-1])
        | (record[1:] != record[:-1] + 1)
    )
    starts = np.flatnonzero(new)
    t, h, v, spacing = (col[k][order] for k in ("t", "h", "v", "spacing"))
    with np.errstate(invalid="ignore"):  # an all-NaN spacing stays NaN
        min_spacing = np.fmin.reduceat(spacing, starts)
    out = pd.DataFrame(
        {
            "aircraft_a": np.asarray(a_ids, dtype=object)[a_code[starts]],
            "aircraft_b": np.asarray(b_ids, dtype=object)[b_code[starts]],
            "rule": _RULE_NAMES[rule[starts]],
            "t_start_s": np.minimum.reduceat(t, starts).astype(float),
            "t_end_s": np.maximum.reduceat(t, starts).astype(float),
            "n_records": np.diff(np.append(starts, order.size)).astype(np.int64),
            "min_horizontal_nm": np.minimum.reduceat(h, starts) / NM,
            "min_vertical_ft": np.minimum.reduceat(v, starts) / FT,
            "min_time_spacing_s": min_spacing.astype(float),
        }
    )
    out = out.sort_values(["t_start_s", "aircraft_a", "aircraft_b", "rule"], kind="stable")
    return out.reset_index(drop=True)


def check_separation_arrays(
    t_s: npt.ArrayLike,
    aircraft: npt.ArrayLike,
    x_m: npt.ArrayLike,
    y_m: npt.ArrayLike,
    alt_m: npt.ArrayLike,
    *,
    on_final: npt.ArrayLike | None = None,
    dist_to_threshold_m: npt.ArrayLike | None = None,
    speed_mps: npt.ArrayLike | None = None,
    ghost: npt.ArrayLike | None = None,
    minima: SeparationMinima | None = None,
    exclude: Iterable[object] = (),
    only: object | None = None,
) -> SeparationReport:
    """Judge all records at once from plain arrays (see :meth:`SeparationMonitor.update`).

    Rows may come in any order; ``minima`` defaults to 3 NM / 1000 ft with no time rule;
    ``only``: judge only the pairs that include that aircraft.
    """
    monitor = SeparationMonitor(minima or SeparationMinima(), exclude=exclude, only=only)
    monitor.update(
        t_s, aircraft, x_m, y_m, alt_m,
        on_final=on_final, dist_to_threshold_m=dist_to_threshold_m, speed_mps=speed_mps,
        ghost=ghost,
    )  # fmt: skip
    return monitor.report()


def _flag(records: pd.DataFrame, column: str) -> BoolArray | None:
    """A bool column as an array, missing values (rows from a table without it) False."""
    if column not in records:
        return None
    values: BoolArray = records[column].astype("boolean").fillna(False).to_numpy(dtype=bool)
    return values


def check_separation(
    records: pd.DataFrame,
    minima: SeparationMinima | None = None,
    *,
    exclude: Iterable[object] = (),
) -> SeparationReport:
    """Judge a table of records: one row per aircraft per record time, any row order.

    Required columns: ``aircraft``, ``t_s`` (s), ``x_m``, ``y_m``, ``alt_m`` (m). The time
    rule (``minima.time_s`` set) uses ``on_final`` (bool), ``dist_to_threshold_m`` (m)
    and ``gs_mps`` (m/s), or ``tas_mps`` when there is no ground speed (equal without
    wind); records without ``on_final`` are all judged by distance. Rows with a true
    ``ghost`` column, and aircraft in ``exclude``, are ignored. A missing value in
    ``on_final`` or ``ghost`` (a row from a table without the column) counts as False.
    """
    missing = [c for c in ("aircraft", "t_s", "x_m", "y_m", "alt_m") if c not in records]
    m = minima or SeparationMinima()
    on_final = _flag(records, "on_final")
    dist = speed = None
    if m.time_s is not None and on_final is not None:
        speed_col = "gs_mps" if "gs_mps" in records else "tas_mps"
        missing += [c for c in ("dist_to_threshold_m", speed_col) if c not in records]
        if not missing:
            dist = records["dist_to_threshold_m"].to_numpy(dtype=float)
            speed = records[speed_col].to_numpy(dtype=float)
    if missing:
        raise ValueError(f"records lack column(s): {', '.join(missing)}")
    ghost = _flag(records, "ghost")
    return check_separation_arrays(
        records["t_s"].to_numpy(dtype=float),
        records["aircraft"].to_numpy(),
        records["x_m"].to_numpy(dtype=float),
        records["y_m"].to_numpy(dtype=float),
        records["alt_m"].to_numpy(dtype=float),
        on_final=on_final, dist_to_threshold_m=dist, speed_mps=speed, ghost=ghost,
        minima=m, exclude=exclude,
    )  # fmt: skip
