"""A BlueSky scenario (``.scn``) that replays the run's traffic and maneuver.

Each line is ``HH:MM:SS.ss>COMMAND args`` (simulation time from the run's t = 0);
lines starting with ``#`` are comments. What is written, in BlueSky's units:

- ``PAN lat,lon`` on the runway threshold;
- ``DEFWPT name,lat,lon`` for every procedure fix and the MAPt at t = 0, and, at the
  missed-approach time, for the points of the clearance (the ARS waypoints, or the
  climb-out end and holding corners of the conventional missed approach);
- ``CRE acid,type,lat,lon,hdg,alt,spd`` for each aircraft at its first 1 Hz record (its
  entry time rounded up to the record grid): callsign ``ARS000`` for aircraft 0, the
  run's aircraft type, lat/lon in degrees, heading in degrees true, altitude in ft,
  speed in kt CAS;
- ``ADDWPT acid,wpname,alt,spd`` for its route: the approach after its entry fix
  (LOJAS for the bundled procedure) to the threshold, alt in ft, spd in kt CAS;
  then ``LNAV acid ON`` and ``VNAV acid ON``;
- at the missed-approach time, for the aborting aircraft, ``DELRTE acid`` and
  ``ADDWPT`` of each clearance waypoint (ARS1, ARS2, ARS3, MAPt, threshold for ARS);
- ``DEL acid`` at the time arsim landed it.

Speeds: arsim's waypoint speeds and records are true airspeeds (no wind); BlueSky reads
CAS, so each is converted with the ISA at its altitude (pyBADA's ``tas2Cas``): 123.47 m/s
TAS at 7000 ft is about 217 kt CAS.

Names: BlueSky waypoint names are alphanumeric and a name starting with ``RW`` is taken
as a runway of the destination, so names are upper-cased, stripped of other characters
(``XILVI.H1.ABEAM`` becomes ``XILVIH1ABEAM``) and prefixed ``WP`` when they start with
``RW`` (``RWY13`` becomes ``WPRWY13``).

Limitations: BlueSky flies its own performance model (OpenAP or BADA), its own turn and
descent logic and its own route following (fly-by turns, VNAV descent points), so
positions and times drift from arsim's; the ARS ghost is not created (it is arsim's
prediction, not an aircraft); the maneuver is given as the route arsim cleared, not as
the ARS's timing to the gap, so the reinjected aircraft may arrive off its slot.
"""

from __future__ import annotations

import re

import numpy as np

from arsim.airspace import Waypoint
from arsim.atmosphere import P0, RHO0, density, pressure
from arsim.exports.run import GHOST_ID, SimulationRun
from arsim.units import FT, KT


def callsign(aircraft: int) -> str:
    """The BlueSky callsign of an arsim aircraft id: ``ARS000`` for 0."""
    return f"ARS{aircraft:03d}"


def waypoint_name(name: str) -> str:
    """The BlueSky name of an arsim waypoint (see the module docstring)."""
    clean = re.sub(r"[^A-Z0-9]", "", name.upper())
    return f"WP{clean}" if clean.startswith("RW") or not clean else clean


def cas_kt(tas_mps: float, alt_m: float) -> float:
    """Calibrated airspeed, kt, of a true airspeed (m/s) at an altitude (m) in the ISA."""
    from pyBADA.atmosphere import tas2Cas  # pulls in xarray: only when a scenario is written

    delta = float(pressure(alt_m)) / P0
    sigma = float(density(alt_m)) / RHO0
    return float(np.asarray(tas2Cas(tas_mps, delta, sigma))) / KT


def timestamp(t_s: float) -> str:
    """``HH:MM:SS.ss`` of a simulation time in seconds."""
    cs = round(t_s * 100)
    h, rem = divmod(cs, 360_000)
    m, rem = divmod(rem, 6_000)
    return f"{h:02d}:{m:02d}:{rem // 100:02d}.{rem % 100:02d}"


def to_scn(run: SimulationRun) -> str:
    """The scenario text of one simulate run."""
    p = run.procedure
    events: list[tuple[float, int, str]] = []

    def at(t_s: float, command: str) -> None:
        events.append((t_s, len(events), command))

    at(0.0, f"PAN {p.threshold.lat:.6f},{p.threshold.lon:.6f}")
    for w, _kind in run.procedure_fixes():
        at(0.0, _defwpt(w))
    entry = p.entry.name
    route = p.approach_from(entry)[1:]
    aircraft_type = str(run.summary.get("aircraft_type", "A320"))
    for aircraft in run.aircraft_ids():
        if aircraft == GHOST_ID:
            continue
        first = run.track(aircraft).iloc[0]
        acid = callsign(aircraft)
        t0 = float(first["t_s"])
        at(
            t0,
            f"CRE {acid},{aircraft_type},{first['lat']:.6f},{first['lon']:.6f},"
            f"{first['heading_deg'] % 360:.1f},{first['alt_m'] / FT:.0f},"
            f"{cas_kt(float(first['tas_mps']), float(first['alt_m'])):.1f}",
        )
        for w in route:
            at(t0, _addwpt(acid, w))
        at(t0, f"LNAV {acid} ON")
        at(t0, f"VNAV {acid} ON")
        landed = run.summary.get("landed", {}).get(str(aircraft))
        if landed is not None:
            at(float(landed), f"DEL {acid}")
    missed_at = run.summary.get("missed_approach_at_s")
    clearance = run.clearance()
    if missed_at is not None and clearance and run.missed_aircraft is not None:
        acid = callsign(run.missed_aircraft)
        defined = {waypoint_name(w.name) for w, _ in run.procedure_fixes()}
        for w in clearance:
            if waypoint_name(w.name) not in defined:
                defined.add(waypoint_name(w.name))
                at(float(missed_at), _defwpt(w))
        at(float(missed_at), f"DELRTE {acid}")
        for w in clearance:
            at(float(missed_at), _addwpt(acid, w))
        at(float(missed_at), f"LNAV {acid} ON")
        at(float(missed_at), f"VNAV {acid} ON")
    header = [
        f"# arsim {p.name}: {run.missed_approach} missed approach of aircraft "
        f"{run.missed_aircraft}, spacing {run.summary.get('spacing_s')} s",
        "# CRE acid,type,lat,lon,hdg deg,alt ft,spd kt CAS; ADDWPT acid,wpt,alt ft,spd kt CAS",
        "# BlueSky flies its own performance model: positions and times will differ.",
    ]
    body = [f"{timestamp(t)}>{cmd}" for t, _, cmd in sorted(events)]
    return "\n".join([*header, *body]) + "\n"


def _defwpt(w: Waypoint) -> str:
    return f"DEFWPT {waypoint_name(w.name)},{w.lat:.6f},{w.lon:.6f}"


def _addwpt(acid: str, w: Waypoint) -> str:
    return f"ADDWPT {acid},{waypoint_name(w.name)},{w.z / FT:.0f},{cas_kt(w.speed, w.z):.1f}"
