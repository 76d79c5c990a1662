"""Where and when aircraft fly: Dubins paths and the 4D reference trajectory.

Frame: x east, y north (m), altitude above MSL (m); headings in radians clockwise from north.
"""

from __future__ import annotations

from arsim.paths.dubins import (
    NOMINAL_BANK,
    DubinsPath,
    path_to_point,
    shortest_path,
    turn_radius,
    word_length,
)
from arsim.paths.reference import ReferenceTrajectory, TrajectoryState

__all__ = [
    "NOMINAL_BANK",
    "DubinsPath",
    "ReferenceTrajectory",
    "TrajectoryState",
    "path_to_point",
    "shortest_path",
    "turn_radius",
    "word_length",
]
