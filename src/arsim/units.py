"""Unit conversions between SI (used everywhere inside arsim) and aviation units.

Only the edges of arsim (CLI, files, plots) speak feet, knots, nautical miles, feet per
minute or kilograms per minute; they convert here, once. Every factor is exact by
definition (international foot and nautical mile).
"""

from __future__ import annotations

FT = 0.3048
"""One foot in metres."""

NM = 1852.0
"""One nautical mile in metres."""

KT = NM / 3600.0
"""One knot in metres per second."""

FPM = FT / 60.0
"""One foot per minute in metres per second."""

MIN = 60.0
"""One minute in seconds."""

LB = 0.45359237
"""One pound (avoirdupois) in kilograms."""

G0 = 9.80665
"""Standard gravitational acceleration, m/s^2 (ISO 2533, also BADA's g0)."""
