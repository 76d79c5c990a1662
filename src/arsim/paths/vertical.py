"""The vertical profile of the reference trajectory: its altitude table.

Altitude is linear in along-path (horizontal) distance between waypoint altitudes; a
``vertical`` profile (s, z), a climb flown by performance, replaces it from the start to
the profile's last point, from where it runs linearly to the next waypoint's altitude.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import TYPE_CHECKING

import numpy as np
import numpy.typing as npt

from arsim.arrays import FloatArray
from arsim.errors import InputRangeError

if TYPE_CHECKING:
    from arsim.airspace.waypoint import Waypoint

ArrayLike = npt.ArrayLike


def altitude_table(
    targets: Sequence[Waypoint],
    lengths: Sequence[float],
    leg_s0: Sequence[float],
    z_start: float,
    vertical: tuple[ArrayLike, ArrayLike] | None,
    length: float,
) -> tuple[FloatArray, FloatArray, FloatArray]:
    """Start distance (m), altitude (m) and gradient of each altitude piece.

    Linear in distance over each positive-length leg, from ``z_start`` through the
    ``targets``' altitudes, with ``vertical`` in place of the first stretch.
    """
    z = [z_start] + [wp.z for wp in targets]
    for i, wp in enumerate(targets):
        if lengths[i] == 0.0 and z[i + 1] != z[i]:
            raise InputRangeError(
                "changes altitude without moving from the previous point", field=wp.name
            )
    alt_rows = [
        (leg_s0[i], z[i], (z[i + 1] - z[i]) / lengths[i])
        for i in range(len(lengths))
        if lengths[i] > 0.0
    ] or [(0.0, z[-1], 0.0)]
    a_s0, a_z0, a_slope = (np.array(col, dtype=float) for col in zip(*alt_rows, strict=True))
    if vertical is not None:
        return _with_vertical((a_s0, a_z0, a_slope), vertical, leg_s0, z, length)
    return a_s0, a_z0, a_slope


Table = tuple[FloatArray, FloatArray, FloatArray]


def _with_vertical(
    rows: Table,
    vertical: tuple[ArrayLike, ArrayLike],
    leg_s0: Sequence[float],
    z: Sequence[float],
    length: float,
) -> Table:
    """Altitude rows (start s, z, slope) with ``vertical`` in place of the first stretch."""
    vs, vz = np.asarray(vertical[0], dtype=float), np.asarray(vertical[1], dtype=float)
    if vs.size < 2 or vs[0] != 0.0 or np.any(np.diff(vs) <= 0.0):
        raise InputRangeError("needs increasing distances from 0", field="vertical")
    end = min(float(vs[-1]), length)
    slopes = np.diff(vz) / np.diff(vs)
    climb = vs[:-1] < end
    out = [vs[:-1][climb], vz[:-1][climb], slopes[climb]]
    z_end = float(np.interp(end, vs, vz))
    leg = int(np.searchsorted(leg_s0, end, side="right")) - 1
    if end < length and leg < len(leg_s0) - 1:
        leg_end = float(leg_s0[leg + 1])
        if leg_end > end:  # on from the climb's top to the next waypoint's altitude
            top = (end, z_end, (z[leg + 1] - z_end) / (leg_end - end))
            out = [np.append(col, value) for col, value in zip(out, top, strict=True)]
        after = rows[0] >= leg_end
        out = [np.concatenate((col, row[after])) for col, row in zip(out, rows, strict=True)]
    return out[0], out[1], out[2]
