"""A waypoint w = [x, y, z, s] of the paper, in the local frame.

Local frame (the paper's): x east, y north, z altitude above mean sea level, metres,
origin at the runway touchdown point; headings in radians clockwise from north.
"""

from __future__ import annotations

import math
from dataclasses import dataclass


@dataclass(frozen=True)
class Waypoint:
    """Named 3D point with the horizontal speed to fly to it.

    x, y, z in m (east, north, altitude MSL); speed in m/s (horizontal, > 0);
    lat/lon in degrees (WGS-84) when the waypoint belongs to a procedure tied to the
    Earth, NaN otherwise; course (rad, clockwise from north) the heading the aircraft
    must have when it reaches the waypoint (an ARS reinjection point joins the approach
    on its course), NaN when free.
    """

    name: str
    x: float
    y: float
    z: float
    speed: float
    lat: float = math.nan
    lon: float = math.nan
    course: float = math.nan
