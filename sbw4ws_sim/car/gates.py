"""How close a recorded run's body came to the cones of each gate of its course (ISO 3888-1
or ISO 3888-2): the body is a rectangle of ``driver.vehicle_length`` x ``driver.vehicle_width``
centred on the recorded centre of gravity, at the recorded heading ``vehicle.psi`` (else the
path's tangent); each gate is one bounded lane of :func:`sbw4ws_sim.car.course.lanes`
(sections 1, 3 and 5, or 5–6 in ISO 3888-1; :func:`sbw4ws_sim.car.course.gates_of`), its cone
lines the lane's two edges, taken as continuous rows of cones over the lane's length
as the Driver's cone check takes them.

The clearance at a sample is the lateral gap between the part of the body outline inside
the gate's X range and the nearer cone line, negative when the outline reaches over it;
samples whose body has no part inside the gate do not count. The closest approach is the
sample of smallest clearance. Used by the figure (:mod:`sbw4ws_sim.car.plots`).
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass

import numpy as np

from .course import Lane, lanes


@dataclass(frozen=True)
class Approach:
    """A body's closest approach to a gate's cone lines: the sample ``index``, the body's
    centre and heading there, the clearance [m] (negative: over the line), the cone line's
    side (``"left"`` or ``"right"``, as seen driving in +X) and the outline point nearest
    to it."""

    index: int
    x: float
    y: float
    psi: float
    clearance: float
    side: str
    point: tuple[float, float]


def heading(data: np.ndarray) -> np.ndarray:
    """The recorded heading ``vehicle.psi`` [rad], else the path's tangent direction."""
    if "vehicle.psi" in (data.dtype.names or ()):
        return np.asarray(data["vehicle.psi"], dtype=float)
    x, y = np.asarray(data["vehicle.x"], dtype=float), np.asarray(data["vehicle.y"], dtype=float)
    if x.size < 2:
        return np.zeros_like(x)
    return np.unwrap(np.arctan2(np.gradient(y), np.gradient(x)))


def outline(x: np.ndarray, y: np.ndarray, psi: np.ndarray, length: float, width: float) -> tuple[np.ndarray, np.ndarray]:
    """The corners (front left, rear left, rear right, front right) of the body at each
    sample, as X and Y arrays of shape ``(samples, 4)``."""
    along = 0.5 * length * np.array([1.0, -1.0, -1.0, 1.0])
    across = 0.5 * width * np.array([1.0, 1.0, -1.0, -1.0])
    cos, sin = np.cos(psi)[:, None], np.sin(psi)[:, None]
    return x[:, None] + along * cos - across * sin, y[:, None] + along * sin + across * cos


def _in_slab(cx: np.ndarray, cy: np.ndarray, x0: float, x1: float) -> tuple[np.ndarray, np.ndarray]:
    """The points of each polygon clipped to ``x0 <= X <= x1`` that can be extreme in Y:
    its corners inside and its edges' crossings of the two bounds (NaN where none)."""
    inside = (cx >= x0) & (cx <= x1)
    xs, ys = [np.where(inside, cx, np.nan)], [np.where(inside, cy, np.nan)]
    nx, ny = np.roll(cx, -1, axis=1), np.roll(cy, -1, axis=1)
    dx = nx - cx
    for bound in (x0, x1):
        with np.errstate(divide="ignore", invalid="ignore"):
            t = (bound - cx) / dx
        crosses = (dx != 0.0) & (t >= 0.0) & (t <= 1.0)
        xs.append(np.where(crosses, bound, np.nan))
        ys.append(np.where(crosses, cy + t * (ny - cy), np.nan))
    return np.concatenate(xs, axis=1), np.concatenate(ys, axis=1)


def approach(lane: Lane, x: np.ndarray, y: np.ndarray, psi: np.ndarray, length: float, width: float) -> Approach | None:
    """The body's closest approach to ``lane``'s cone lines, None if no part of the body
    was ever inside the lane's X range."""
    px, py = _in_slab(*outline(x, y, psi, length, width), lane.x_start, lane.x_end)
    seen = np.any(np.isfinite(py), axis=1)
    if not np.any(seen):
        return None
    rows = np.flatnonzero(seen)
    top = np.nanargmax(py[rows], axis=1)
    bottom = np.nanargmin(py[rows], axis=1)
    left = lane.y_left - py[rows, top]
    right = py[rows, bottom] - lane.y_right
    gap = np.minimum(left, right)
    k = int(np.argmin(gap))
    i = int(rows[k])
    side, column = ("left", top[k]) if left[k] <= right[k] else ("right", bottom[k])
    return Approach(i, float(x[i]), float(y[i]), float(psi[i]), float(gap[k]), side, (float(px[i, column]), float(py[i, column])))


def approaches(data: np.ndarray, parameter: Mapping[str, float], maneuver: str) -> list[Approach | None]:
    """The closest approach of a run's body to each gate of its course (that of the course
    manoeuvre ``maneuver``), in course order."""
    x, y = np.asarray(data["vehicle.x"], dtype=float), np.asarray(data["vehicle.y"], dtype=float)
    psi = heading(data)
    length, width = float(parameter["driver.vehicle_length"]), float(parameter["driver.vehicle_width"])
    return [approach(lane, x, y, psi, length, width) for lane in lanes(parameter, maneuver)]


def missed_gate(data: np.ndarray) -> int:
    """The section of the first gate the Driver reports missed (``driver.gate_missed``,
    recorded by a Driver that has it), 0 for none or when it is not recorded."""
    if "driver.gate_missed" not in (data.dtype.names or ()):
        return 0
    flags = np.asarray(data["driver.gate_missed"], dtype=float)
    missed = flags[np.isfinite(flags) & (flags != 0.0)]
    return int(missed[0]) if missed.size else 0
