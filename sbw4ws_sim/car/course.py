"""The ISO 3888-1 double-lane-change course as the Driver FMU lays it out (``docs/driver.md``
section 3.4, ``src/models/driver/course.rs``): for a vehicle of width ``b``, section 1 (15 m)
is the entry lane ``1.1 b + 0.25`` wide centred on the entry line, section 3 (25 m, after
30 m of lane change) the side lane ``1.2 b + 0.25`` wide, ``lane_offset`` (3.5 m) to the left
as ``lane_offset_reading`` measures it (1: from section 1's centre line to section 3's near
edge, 2: between the centre lines, 3: between the right-hand edges), sections 5–6 (30 m,
after 25 m back) the exit lane ``1.3 b + 0.25`` wide with its right edge on section 1's. The
course starts at ``X = course_x0`` and lies at ``Y = course_y0``; ``mirror`` reflects it to
the right.

``parameter`` maps ``driver.<name>`` to the run's values (start values included).
Used to end a course run (the body past the last cones) and to draw cones and lane edges.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass

#: Start of each section along the course and the course end [m].
SECTION_STARTS = (0.0, 15.0, 45.0, 70.0, 95.0, 110.0, 125.0)
#: Spacing of the cones along a lane edge in the drawings [m].
CONE_SPACING = 5.0

@dataclass(frozen=True)
class Lane:
    """One bounded lane in global coordinates [m]."""

    x_start: float
    x_end: float
    y_right: float
    y_left: float


def _value(parameter: Mapping[str, float], name: str) -> float:
    """``parameter[name]``: the run's values hold every parameter's start value."""
    return float(parameter[name])


def _section_3_right(w1: float, w3: float, offset: float, reading: int) -> float:
    """Section 3's right-hand edge for the Driver's ``lane_offset_reading`` code."""
    if reading == 2:
        return offset - 0.5 * w3
    if reading == 3:
        return offset - 0.5 * w1
    return offset


def lanes(parameter: Mapping[str, float]) -> list[Lane]:
    """The three bounded lanes of the course for the run's parameters."""
    b = _value(parameter, "driver.vehicle_width")
    x0 = _value(parameter, "driver.course_x0")
    y0 = _value(parameter, "driver.course_y0")
    sign = -1.0 if _value(parameter, "driver.mirror") else 1.0
    w1, w3, w5 = 1.1 * b + 0.25, 1.2 * b + 0.25, 1.3 * b + 0.25
    right1 = -0.5 * w1
    right3 = _section_3_right(w1, w3, _value(parameter, "driver.lane_offset"), int(_value(parameter, "driver.lane_offset_reading")))
    s = SECTION_STARTS
    course = [(s[0], s[1], right1, right1 + w1), (s[2], s[3], right3, right3 + w3), (s[4], s[6], right1, right1 + w5)]
    out = []
    for a, e, right, left in course:
        r, left_y = sorted((y0 + sign * right, y0 + sign * left))
        out.append(Lane(x0 + a, x0 + e, r, left_y))
    return out


def course_end_x(parameter: Mapping[str, float]) -> float:
    """Global X the car's centre must pass for its body to be past the last cones."""
    return _value(parameter, "driver.course_x0") + SECTION_STARTS[-1] + 0.5 * _value(parameter, "driver.vehicle_length")
