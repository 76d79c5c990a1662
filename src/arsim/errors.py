"""Errors a user can cause (bad files, impossible options), reported in one line.

The CLI catches :class:`ArsimUserError`, prints ``str(error)`` and exits with status 2;
anything else is a bug and keeps its traceback.
"""

from __future__ import annotations


class ArsimUserError(Exception):
    """A mistake in the user's input: names where (file, field) and why (reason)."""

    def __init__(self, reason: str, *, source: str | None = None, field: str | None = None):
        self.reason = reason
        self.source = source
        self.field = field
        where = ": ".join(part for part in (source, field) if part)
        super().__init__(f"{where}: {reason}" if where else reason)


class BadaDataError(ArsimUserError):
    """BADA 3 data that cannot be used: unknown aircraft, missing or malformed files."""


class InputRangeError(ArsimUserError):
    """A numerical input outside the range where the model means anything."""
