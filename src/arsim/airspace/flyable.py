"""What a procedure needs to be flyable, beyond the range of each field: one rule a function.

Each rule raises one :class:`ProcedureFileError` naming the field, the waypoint or leg,
the numbers and the bound; ``arsim procedure check`` and every command that loads a
procedure stop at the first rule that fails.

Notation: local frame, x east, y north, z altitude MSL (m); courses in degrees clockwise
from north; a leg A -> B has horizontal length L = |B - A| (m) and course psi(A, B); the
turn at a waypoint is dpsi = psi_out - psi_in wrapped to [-180, 180) deg. T is the
runway threshold, u the unit vector of the runway (threshold -> end) and
s(P) = (P - T) . u (m) the along-runway coordinate of P (negative before the threshold).
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Sequence
from typing import TYPE_CHECKING

from pyproj import Geod

from arsim.airspace.procedure_file import MAX_OFFSET_M, ProcedureFileError, ProcedureSpec
from arsim.airspace.waypoint import Waypoint
from arsim.units import G0

if TYPE_CHECKING:
    from arsim.airspace.procedure import Procedure

MAX_TURN_DEG = 120.0
"""Largest turn at an approach waypoint, deg: PANS-OPS's limit at a fly-by waypoint. More
is a reversal, which a procedure flies as a procedure turn or racetrack, not at a fix."""

MAX_FINAL_OFFSET_DEG = 30.0
"""Largest angle between the final segment (FAP -> threshold) and the runway track, deg:
PANS-OPS's limit for a straight-in approach (5 deg for a precision approach)."""

MAX_DESCENT_GRADIENT = 0.10
"""Steepest descent on an approach leg, dz/L (10 %, 5.7 deg): steeper than the steepest
approved approaches (London City, 5.5 deg, 9.6 %); the standard final is 3 deg, 5.2 %."""

MAX_MISSED_GRADIENT = 0.10
"""Steepest climb or descent on a missed approach leg, dz/L (10 %): twice the steepest
missed approach climb gradient PANS-OPS publishes (2.5 %, up to 5 % where needed)."""

TURN_BANK_DEG = 25.0
"""Bank of the turns the leg-length rule assumes, deg: the path follower's nominal bank."""

MAX_APPROACH_S = 7200.0
"""Longest approach at its waypoint speeds, first fix to threshold, s (2 h; Malaga: 20 min)."""

MAX_MISSED_APPROACH_S = 7200.0
"""Longest conventional missed approach, MAPt to the rejoin fix with its holding, s (2 h;
Malaga: 22 min): beyond, the aircraft diverts; a simulation allows three approaches and
2 h for every aircraft to land."""

MIN_LEG_M = 1.0
"""Shortest leg, m: two waypoints closer than that give the leg no course."""

MAX_GEODESIC_M = 2.0 * MAX_OFFSET_M
"""Farthest lat/lon waypoint from the origin tried in the projection, m (beyond, the
topocentric projection is undefined on the far side of the Earth)."""


def turn_radius(speed: float, bank_deg: float = TURN_BANK_DEG) -> float:
    """Turn radius R = V^2 / (g tan phi), m, at speed V (m/s) and bank phi (deg)."""
    return speed * speed / (G0 * math.tan(math.radians(bank_deg)))


def course_deg(a: Waypoint, b: Waypoint) -> float:
    """Course psi(A, B) = atan2(xB - xA, yB - yA) in [0, 360) deg, clockwise from north."""
    return math.degrees(math.atan2(b.x - a.x, b.y - a.y)) % 360.0


def turn_deg(course_in: float, course_out: float) -> float:
    """Turn dpsi = psi_out - psi_in wrapped to [-180, 180) deg (> 0 right)."""
    return (course_out - course_in + 180.0) % 360.0 - 180.0


def along_runway(p: Procedure, w: Waypoint) -> float:
    """s(P) = (P - T) . u, m: along-runway coordinate, negative before the threshold."""
    thr, track = p.runway.threshold, p.runway.track
    return (w.x - thr.x) * math.sin(track) + (w.y - thr.y) * math.cos(track)


def _leg(a: Waypoint, b: Waypoint) -> str:
    return f"{a.name} -> {b.name}"


# --- position ----------------------------------------------------------------------------


def check_geodetic_distances(spec: ProcedureSpec, source: str) -> None:
    """Geodesic distance of each lat/lon waypoint from the origin d <= 2 MAX_OFFSET_M (m).

    Checked before any projection: a point far round the Earth has no local position.
    """
    geod = Geod(ellps="WGS84")
    o = spec.origin
    for i, w in enumerate(spec.waypoints):
        if w.lat_deg is None or w.lon_deg is None:
            continue
        _, _, d = geod.inv(o.lon_deg, o.lat_deg, w.lon_deg, w.lat_deg)
        if d > MAX_GEODESIC_M:
            raise ProcedureFileError(
                f"{w.lat_deg:g}, {w.lon_deg:g} is {d / 1e3:.0f} km from the origin "
                f"({o.lat_deg:g}, {o.lon_deg:g}); waypoints must lie within "
                f"{MAX_OFFSET_M / 1e3:.0f} km east and north of it (waypoint {w.name})",
                source=source,
                field=f"waypoints[{i}].lat_deg",
            )


def check_local_offsets(spec: ProcedureSpec, points: Sequence[Waypoint], source: str) -> None:
    """Each waypoint given by lat/lon maps to |x|, |y| <= MAX_OFFSET_M, m (as x_m, y_m must)."""
    for i, (w, p) in enumerate(zip(spec.waypoints, points, strict=True)):
        if w.lat_deg is not None and max(abs(p.x), abs(p.y)) > MAX_OFFSET_M:
            raise ProcedureFileError(
                f"{w.lat_deg:g}, {w.lon_deg:g} is at x = {p.x / 1e3:.1f} km, "
                f"y = {p.y / 1e3:.1f} km from the origin; at most {MAX_OFFSET_M / 1e3:.0f} km "
                f"each way (waypoint {w.name})",
                source=source,
                field=f"waypoints[{i}].lat_deg",
            )


# --- the approach ------------------------------------------------------------------------


def check_entry(p: Procedure) -> None:
    """Entry index i_entry <= n - 2 of the n approach fixes: at least the final is flown."""
    names = [w.name for w in p.approach]
    i_entry = names.index(p.entry.name)
    if i_entry > len(names) - 2:
        raise ProcedureFileError(
            f"{p.entry.name} is the runway threshold: nothing would be flown; the entry must "
            f"be an approach fix before it ({', '.join(names[:-1])})",
            source=p.source,
            field="entry",
        )


def check_in_trail_fix(p: Procedure, spec: ProcedureSpec) -> None:
    """In-trail fix index i_trail >= i_entry: arrivals reach it after they appear."""
    names = [w.name for w in p.approach]
    i_entry, i_trail = names.index(p.entry.name), names.index(p.in_trail_from.name)
    if i_trail < i_entry:
        raise ProcedureFileError(
            f"{p.in_trail_from.name} comes before the entry {p.entry.name}: arrivals would "
            "never fly in trail; give a fix from the entry to the FAP",
            source=p.source,
            field="in_trail_from" if spec.in_trail_from is not None else "entry",
        )


def check_leg_lengths(p: Procedure) -> None:
    """Every approach leg L >= MIN_LEG_M, m (else it has no course)."""
    route = p.approach
    for i in range(len(route) - 1):
        a, b = route[i], route[i + 1]
        length = math.hypot(b.x - a.x, b.y - a.y)
        if length < MIN_LEG_M:
            raise ProcedureFileError(
                f"leg {_leg(a, b)} is {length:.2g} m long: two waypoints at one place "
                f"(at least {MIN_LEG_M:g} m apart)",
                source=p.source,
                field=f"approach[{i + 1}]",
            )


def check_final(p: Procedure) -> None:
    """The final approach fix is before the threshold: s(FAP) < 0 m."""
    route, rwy = p.approach, p.runway
    fap, thr, i = route[-2], rwy.threshold, len(route) - 2
    s = along_runway(p, fap)
    if s >= 0.0:
        where = (
            f"beyond the runway end ({rwy.length:.0f} m)" if s > rwy.length else "over the runway"
        )
        raise ProcedureFileError(
            f"the final approach fix {fap.name} is {s:.0f} m past the threshold {thr.name} "
            f"along the runway, {where}; it must be before the threshold: "
            "s = (P - T) . u < 0",
            source=p.source,
            field=f"approach[{i}]",
        )


def check_final_alignment(p: Procedure) -> None:
    """Final course within 30 deg of the runway track: |psi(FAP, T) - track| <= 30 deg."""
    route, rwy = p.approach, p.runway
    fap, thr, i = route[-2], rwy.threshold, len(route) - 2
    final = course_deg(fap, thr)
    offset = turn_deg(math.degrees(rwy.track), final)
    if abs(offset) > MAX_FINAL_OFFSET_DEG:
        raise ProcedureFileError(
            f"the final {_leg(fap, thr)} (course {final:.1f} deg) is {abs(offset):.1f} deg "
            f"off the runway track {math.degrees(rwy.track):.1f} deg; at most "
            f"{MAX_FINAL_OFFSET_DEG:g} deg for a straight-in approach",
            source=p.source,
            field=f"approach[{i}]",
        )


def check_order_along_final(p: Procedure) -> None:
    """From the in-trail fix on, s(P) (m) increases strictly up to s(T) = 0 at the threshold.

    Arrivals in trail fly one after the other towards the runway.
    """
    route = p.approach
    first = [w.name for w in route].index(p.in_trail_from.name)
    for i in range(first, len(route) - 1):
        a, b = route[i], route[i + 1]
        sa, sb = along_runway(p, a), along_runway(p, b)
        if sb <= sa:
            raise ProcedureFileError(
                f"{b.name} is not nearer the threshold than {a.name} along the runway axis "
                f"(s = {sb:.0f} m after {sa:.0f} m); from the in-trail fix "
                f"{p.in_trail_from.name} on, s = (P - T) . u must increase to 0 at the threshold",
                source=p.source,
                field=f"approach[{i + 1}]",
            )


def check_turns(p: Procedure) -> None:
    """Every turn at an approach waypoint |dpsi| <= MAX_TURN_DEG (120 deg)."""
    route = p.approach
    for i in range(1, len(route) - 1):
        a, b, c = route[i - 1], route[i], route[i + 1]
        c_in, c_out = course_deg(a, b), course_deg(b, c)
        turn = turn_deg(c_in, c_out)
        if abs(turn) > MAX_TURN_DEG:
            raise ProcedureFileError(
                f"turn of {abs(turn):.1f} deg at {b.name} (course {c_in:.1f} -> {c_out:.1f} "
                f"deg); at most {MAX_TURN_DEG:g} deg at a waypoint (PANS-OPS): a reversal "
                "needs a procedure turn, not a fix",
                source=p.source,
                field=f"approach[{i}]",
            )


def _cross(o: Waypoint, a: Waypoint, b: Waypoint) -> float:
    return (a.x - o.x) * (b.y - o.y) - (a.y - o.y) * (b.x - o.x)


def crossing(a: Waypoint, b: Waypoint, c: Waypoint, d: Waypoint) -> tuple[float, float] | None:
    """Where AB and CD meet (x, y, m) or None: (B-A)x(C-A), (B-A)x(D-A) differ in sign, so CD's.

    Collinear segments meet where they overlap.
    """
    d1, d2 = _cross(a, b, c), _cross(a, b, d)
    d3, d4 = _cross(c, d, a), _cross(c, d, b)
    if d1 * d2 > 0.0 or d3 * d4 > 0.0:
        return None
    if d1 == d2 == 0.0:  # collinear: meet only if they overlap
        ux, uy = b.x - a.x, b.y - a.y
        n2 = ux * ux + uy * uy
        tc = ((c.x - a.x) * ux + (c.y - a.y) * uy) / n2
        td = ((d.x - a.x) * ux + (d.y - a.y) * uy) / n2
        if max(tc, td) < 0.0 or min(tc, td) > 1.0:
            return None
        t = min(max(min(tc, td), 0.0), 1.0)
    else:
        t = d3 / (d3 - d4)
    return a.x + t * (b.x - a.x), a.y + t * (b.y - a.y)


def check_self_crossing(p: Procedure) -> None:
    """No two non-adjacent approach legs meet (segment intersection in the horizontal plane)."""
    route = p.approach
    for i in range(len(route) - 1):
        for j in range(i + 2, len(route) - 1):
            at = crossing(route[i], route[i + 1], route[j], route[j + 1])
            if at is not None:
                raise ProcedureFileError(
                    f"the approach crosses itself: legs {_leg(route[i], route[i + 1])} and "
                    f"{_leg(route[j], route[j + 1])} meet at x = {at[0]:.0f} m, "
                    f"y = {at[1]:.0f} m",
                    source=p.source,
                    field=f"approach[{j}]",
                )


def check_turn_room(
    source: str, field: str, course_in: float, a: Waypoint, b: Waypoint, speed: float
) -> None:
    """Leg A -> B after a turn dpsi at A: L >= 2 R |sin dpsi| with R = V^2 / (g tan 25 deg), m.

    Turning from the incoming course at A, B must lie outside the turn circle for a turn
    then a straight to reach it.
    """
    length = math.hypot(b.x - a.x, b.y - a.y)
    turn = turn_deg(course_in, course_deg(a, b))
    radius = turn_radius(speed)
    need = 2.0 * radius * abs(math.sin(math.radians(turn)))
    if length < need:
        raise ProcedureFileError(
            f"leg {_leg(a, b)} is {length:.0f} m, too short for the {abs(turn):.1f} deg turn "
            f"at {a.name}: at {speed:.2f} m/s and {TURN_BANK_DEG:g} deg bank the turn radius "
            f"is R = V^2/(g tan {TURN_BANK_DEG:g}) = {radius:.0f} m and the leg must be at "
            f"least 2 R |sin {abs(turn):.1f}| = {need:.0f} m",
            source=source,
            field=field,
        )


def check_approach_turn_room(p: Procedure) -> None:
    """Each approach leg L >= 2 R |sin dpsi| (m), V = max of the speeds to and from its start."""
    route = p.approach
    for i in range(1, len(route) - 1):
        a, b, c = route[i - 1], route[i], route[i + 1]
        speed = max(b.speed, c.speed)
        check_turn_room(p.source, f"approach[{i + 1}]", course_deg(a, b), b, c, speed)


def check_descent(p: Procedure) -> None:
    """Every approach leg descends or stays level, 0 <= (zA - zB) / L <= 10 %."""
    route = p.approach
    for i in range(len(route) - 1):
        a, b = route[i], route[i + 1]
        length = math.hypot(b.x - a.x, b.y - a.y)
        drop = a.z - b.z
        if drop < 0.0:
            raise ProcedureFileError(
                f"leg {_leg(a, b)} climbs {-drop:.1f} m (from {a.z:.1f} to {b.z:.1f} m): "
                "an approach descends or stays level",
                source=p.source,
                field=f"approach[{i + 1}]",
            )
        if drop > MAX_DESCENT_GRADIENT * length:
            raise ProcedureFileError(
                f"leg {_leg(a, b)} descends {drop:.1f} m over {length:.0f} m "
                f"({100.0 * drop / length:.1f} %); at most {100.0 * MAX_DESCENT_GRADIENT:g} % "
                f"({math.degrees(math.atan(MAX_DESCENT_GRADIENT)):.1f} deg)",
                source=p.source,
                field=f"approach[{i + 1}]",
            )


def check_duration(p: Procedure) -> None:
    """Approach time sum(L_i / V_i) <= MAX_APPROACH_S, s, V_i the speed flown to waypoint i."""
    route = p.approach
    seconds = sum(math.hypot(b.x - a.x, b.y - a.y) / b.speed for a, b in itertools.pairwise(route))
    if seconds > MAX_APPROACH_S:
        length = sum(math.hypot(b.x - a.x, b.y - a.y) for a, b in itertools.pairwise(route))
        raise ProcedureFileError(
            f"{_leg(route[0], route[-1])} takes {seconds / 3600:.1f} h at the waypoint speeds "
            f"({length / 1e3:.0f} km); an approach takes at most {MAX_APPROACH_S / 3600:g} h",
            source=p.source,
            field="approach",
        )


# --- the missed approach -----------------------------------------------------------------


def _check_gradient(
    source: str,
    field: str,
    a: Waypoint,
    b: Waypoint,
    za: float,
    zb: float,
    *,
    climb: bool = False,
    hint: str = "",
) -> None:
    """|zB - zA| / L <= MAX_MISSED_GRADIENT, and zB > zA when the leg must climb."""
    length = math.hypot(b.x - a.x, b.y - a.y)
    rise = zb - za
    if climb and rise <= 0.0:
        raise ProcedureFileError(
            f"the climb-out {_leg(a, b)} does not climb ({za:.1f} m to {zb:.1f} m): a missed "
            "approach climbs from the MAPt",
            source=source,
            field=field,
        )
    if abs(rise) > MAX_MISSED_GRADIENT * length:
        verb = "climbs" if rise > 0 else "descends"
        raise ProcedureFileError(
            f"leg {_leg(a, b)} {verb} {abs(rise):.1f} m over {length:.0f} m "
            f"({100.0 * abs(rise) / length:.1f} %); a missed approach leg at most "
            f"{100.0 * MAX_MISSED_GRADIENT:g} %{hint}",
            source=source,
            field=field,
        )


def check_climb_out_end(p: Procedure) -> None:
    """The computed climb-out end at |x|, |y| <= MAX_OFFSET_M (m), like every waypoint."""
    co = p.missed_approach.climb_out_end
    if max(abs(co.x), abs(co.y)) > MAX_OFFSET_M:
        raise ProcedureFileError(
            f"the climb-out end {co.name} is at x = {co.x / 1e3:.1f} km, y = {co.y / 1e3:.1f} "
            f"km from the origin; at most {MAX_OFFSET_M / 1e3:.0f} km each way",
            source=p.source,
            field="missed_approach.climb_out.distance_m",
        )


def check_missed_approach(p: Procedure) -> None:
    """Legs MAPt -> climb-out end -> fix -> rejoin -> next: L >= 2 R |sin dpsi|, |dz|/L <= 10 %.

    The climb-out climbs (dz > 0); the heading after the holding is its inbound course.
    """
    ma, src = p.missed_approach, p.source
    mapt, co, hold, rejoin = ma.mapt, ma.climb_out_end, ma.holding, ma.rejoin
    final = course_deg(p.approach[-2], p.threshold)
    for a, b in ((mapt, co), (co, hold.fix), (hold.fix, rejoin)):
        length = math.hypot(b.x - a.x, b.y - a.y)
        if length < MIN_LEG_M:
            raise ProcedureFileError(
                f"leg {_leg(a, b)} is {length:.2g} m long: two points at one place",
                source=src,
                field="missed_approach.holding.fix" if a is co else "missed_approach.rejoin",
            )
    climb = "missed_approach.climb_out"
    check_turn_room(src, climb, final, mapt, co, max(mapt.speed, co.speed))
    hint = ": lengthen distance_m or lower z_m"
    _check_gradient(src, climb, mapt, co, mapt.z, co.z, climb=True, hint=hint)
    fix_field = "missed_approach.holding.fix"
    check_turn_room(src, fix_field, course_deg(mapt, co), co, hold.fix, max(co.speed, hold.speed))
    _check_gradient(src, fix_field, co, hold.fix, co.z, hold.altitude)
    after_hold = math.degrees(hold.inbound_course) if hold.turns else course_deg(co, hold.fix)
    rj_field = "missed_approach.rejoin"
    check_turn_room(src, rj_field, after_hold, hold.fix, rejoin, max(hold.speed, rejoin.speed))
    _check_gradient(src, rj_field, hold.fix, rejoin, hold.altitude, rejoin.z)
    names = [w.name for w in p.approach]
    nxt = p.approach[names.index(rejoin.name) + 1]
    speed = max(rejoin.speed, nxt.speed)
    check_turn_room(src, rj_field, course_deg(hold.fix, rejoin), rejoin, nxt, speed)


def check_missed_approach_duration(p: Procedure) -> None:
    """MAPt -> climb-out end -> fix, holding, -> rejoin: sum(L_i / V_i) + n C / V_h <= 2 h, s.

    C is the holding circuit length (m), n its circuits and V_h its speed (m/s).
    """
    ma = p.missed_approach
    hold = ma.holding
    legs = ((ma.mapt, ma.climb_out_end, ma.climb_out_end.speed), (ma.climb_out_end, hold.fix,
            hold.speed), (hold.fix, ma.rejoin, ma.rejoin.speed))  # fmt: skip
    seconds = sum(math.hypot(b.x - a.x, b.y - a.y) / v for a, b, v in legs)
    holding_s = hold.turns * hold.circuit_length / hold.speed
    if seconds + holding_s > MAX_MISSED_APPROACH_S:
        raise ProcedureFileError(
            f"the missed approach {ma.mapt.name} -> {ma.rejoin.name} takes "
            f"{(seconds + holding_s) / 3600:.1f} h ({holding_s / 3600:.1f} h of it in "
            f"{hold.turns} holding circuits); at most {MAX_MISSED_APPROACH_S / 3600:g} h",
            source=p.source,
            field="missed_approach.holding.turns" if holding_s > seconds else "missed_approach",
        )


def check_flyable(p: Procedure, spec: ProcedureSpec) -> None:
    """Every rule above, in the order a reader would fix them: the first that fails raises."""
    check_entry(p)
    check_in_trail_fix(p, spec)
    check_leg_lengths(p)
    check_final(p)
    check_final_alignment(p)
    check_turns(p)
    check_self_crossing(p)
    check_order_along_final(p)
    check_approach_turn_room(p)
    check_descent(p)
    check_duration(p)
    check_climb_out_end(p)
    check_missed_approach(p)
    check_missed_approach_duration(p)
