"""What the paper's studies share: the spacings flown, the aircraft and its model, the
procedure and how the go-around climbs (:class:`~arsim.experiments.paper.PaperStudy`,
:class:`~arsim.experiments.continuing.ContinuingFlow`)."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

from arsim.performance import PerformanceModel, load_performance, performance_options
from arsim.performance.options import Bada3Options, PerformanceOptions

PAPER_SPACINGS = (60.0, 90.0, 120.0, 150.0, 180.0)
"""The paper's spacings Ts, s."""


@dataclass(frozen=True)
class Study:
    """A study's common settings; ``performance`` a model name or its options."""

    spacings: tuple[float, ...] = PAPER_SPACINGS
    aircraft: str = "A320"
    performance: PerformanceOptions = field(default_factory=Bada3Options)
    procedure: str = "lemg-rwy13"
    go_around: str = "performance"
    """``performance`` (the go-around climbs at maximum climb thrust) or ``linear``."""

    def __post_init__(self) -> None:
        given: Any = self.performance
        object.__setattr__(self, "performance", performance_options(given))

    def model(self) -> PerformanceModel:
        """The performance model every run of the study shares."""
        return load_performance(self.performance, self.aircraft)
