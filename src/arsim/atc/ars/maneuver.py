"""What a reinjection maneuver is, and the registry of maneuver shapes the ARS searches.

A maneuver is one member of a family: a shape (how the aircraft gets from the go-around
to the final course) with fixed parameters (side, speed, climb-out, offset, level). Given
where the aborting aircraft is and where on the approach it is to join, it returns the
auxiliary waypoints (the join last), or None when it does not fit there. The planner
moves the join along the approach until the aircraft arrives with the ghost.

A new shape is one file: a class with ``shape``, ``family(settings)``, ``waypoints`` and
``in_trail_from``, decorated with :func:`register`, and its import in ``ars/__init__``.
"""

from __future__ import annotations

import functools
from dataclasses import dataclass
from typing import ClassVar, Literal, Protocol

from arsim.airspace import Waypoint
from arsim.atc.ars.settings import ArsSettings
from arsim.paths import ReferenceTrajectory

Side = Literal["left", "right"]


@dataclass(frozen=True)
class Start:
    """The aborting aircraft when ATC plans: x, y (m), heading (rad), alt (m), speed (m/s)."""

    x: float
    y: float
    heading: float
    alt: float
    speed: float


@dataclass(frozen=True)
class JoinPoint:
    """A point of the approach: along-path distance s (m), position, altitude (m), the
    approach course there (rad) and the approach's speed there (m/s)."""

    s: float
    x: float
    y: float
    alt: float
    course: float
    speed: float


class Maneuver(Protocol):
    """One maneuver of the family (a shape with its parameters)."""

    shape: ClassVar[str]

    @property
    def name(self) -> str:
        """Shape and parameters in a few words, e.g. ``base right 180 kt climb 1 NM ...``."""
        ...

    def describe(self) -> dict[str, object]:
        """Shape and parameters as data (SI units, names with their units)."""
        ...

    def waypoints(
        self, start: Start, join: JoinPoint, runway_track: float
    ) -> tuple[Waypoint, ...] | None:
        """The auxiliary waypoints from the go-around to the join (last), or None."""
        ...

    def in_trail_from(self, reference: ReferenceTrajectory) -> float:
        """Distance along the reinjection reference from which the aircraft is in trail, m."""
        ...


class Shape(Protocol):
    """A registered shape: builds its members of the family from the settings."""

    shape: ClassVar[str]

    @classmethod
    def family(cls, settings: ArsSettings, speeds_mps: tuple[float, ...]) -> list[Maneuver]: ...


SHAPES: dict[str, type[Shape]] = {}
"""Every registered maneuver shape by name."""


def register(cls: type[Shape]) -> type[Shape]:
    """Class decorator: make a shape part of the family the ARS searches."""
    SHAPES[cls.shape] = cls
    return cls


def family(
    settings: ArsSettings, speeds_mps: tuple[float, ...], shapes: tuple[str, ...] | None = None
) -> list[Maneuver]:
    """Every maneuver of the registered shapes (or of ``shapes``) at the allowed speeds."""
    names = tuple(SHAPES) if shapes is None else shapes
    return [m for name in names for m in SHAPES[name].family(settings, speeds_mps)]


AUX_PREFIX = "ARS"


@functools.cache
def aux_names(n: int) -> tuple[str, ...]:
    """Names of n auxiliary waypoints: ARS1 ... ARSn (the join last)."""
    return tuple(f"{AUX_PREFIX}{i + 1}" for i in range(n))


def join_index(reference: ReferenceTrajectory) -> int:
    """Index of the join (the last auxiliary waypoint) in a reinjection reference."""
    return max(i for i, name in enumerate(reference.names) if name.startswith(AUX_PREFIX))
