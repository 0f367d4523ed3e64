"""The courses as the Driver FMU lays them out (``docs/driver.md`` sections 3.4 and 3.4b,
``src/models/driver/course.rs``): three coned lanes with free stretches between them, for a
vehicle of width ``b``, one definition per course manoeuvre (:data:`COURSES`).

- ISO 3888-1 double lane change (``DoubleLaneChange``): section 1 (15 m) is the entry lane
  ``1.1 b + 0.25`` wide centred on the entry line, section 3 (25 m, after 30 m of lane
  change) the side lane ``1.2 b + 0.25`` wide, ``lane_offset`` (3.5 m) to the left as
  ``lane_offset_reading`` measures it (1: from section 1's centre line to section 3's near
  edge, 2: between the centre lines, 3: between the right-hand edges), sections 5–6 (30 m,
  after 25 m back) the exit lane ``1.3 b + 0.25`` wide with its right edge on section 1's.
- ISO 3888-2 obstacle avoidance (``ObstacleAvoidance``): section 1 (12 m) ``1.1 b + 0.25``
  wide centred on the entry line, section 3 (11 m, after 13.5 m) ``b + 1`` wide with its
  right edge 1 m to the left of section 1's left edge, section 5 (12 m, after 12.5 m) 3 m
  wide with its right edge on section 1's: 61 m in all.

The course starts at ``X = course_x0`` and lies at ``Y = course_y0``; ``mirror`` reflects it
to the right. ``parameter`` maps ``driver.<name>`` to the run's values (start values
included). Used to end a course run (the body past the last cones), for its stop time, and
to draw cones and lane edges.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass

#: Start of each section of ISO 3888-1 along the course and the course end [m].
SECTION_STARTS = (0.0, 15.0, 45.0, 70.0, 95.0, 110.0, 125.0)
#: Section lengths of ISO 3888-2 [m].
ISO_3888_2_SECTIONS = (12.0, 13.5, 11.0, 12.5, 12.0)
#: Spacing of the cones along a lane edge in the drawings [m].
CONE_SPACING = 5.0


@dataclass(frozen=True)
class Lane:
    """One bounded lane in global coordinates [m]."""

    x_start: float
    x_end: float
    y_right: float
    y_left: float


@dataclass(frozen=True)
class LaneRule:
    """One coned lane of a course definition: its section number (as ``driver.gate_missed``
    numbers it) and the figure's name of its gate, the free stretch before it [m], its
    length [m], its width ``per_b b + plus`` [m], and where it lies across: ``"centred"`` on
    the entry line, ``"offset"`` (ISO 3888-1's section 3: ``lane_offset`` as
    ``lane_offset_reading`` says), ``"gap"`` (its right edge ``gap`` m to the left of the
    previous lane's left edge) or ``"first_right"`` (its right edge on the first lane's)."""

    section: int
    name: str
    gap_before: float
    length: float
    per_b: float
    plus: float
    placement: str
    gap: float = 0.0


_A, _B = SECTION_STARTS, ISO_3888_2_SECTIONS
#: The coned lanes of each course manoeuvre, in course order.
COURSES: dict[str, tuple[LaneRule, ...]] = {
    "DoubleLaneChange": (
        LaneRule(1, "1", 0.0, _A[1] - _A[0], 1.1, 0.25, "centred"),
        LaneRule(3, "3", _A[2] - _A[1], _A[3] - _A[2], 1.2, 0.25, "offset"),
        LaneRule(5, "5–6", _A[4] - _A[3], _A[6] - _A[4], 1.3, 0.25, "first_right"),
    ),
    "ObstacleAvoidance": (
        LaneRule(1, "1", 0.0, _B[0], 1.1, 0.25, "centred"),
        LaneRule(3, "3", _B[1], _B[2], 1.0, 1.0, "gap", gap=1.0),
        LaneRule(5, "5", _B[3], _B[4], 0.0, 3.0, "first_right"),
    ),
}

#: The standard each course manoeuvre's course is from.
STANDARDS = {"DoubleLaneChange": "ISO 3888-1", "ObstacleAvoidance": "ISO 3888-2"}


def rules(maneuver: str) -> tuple[LaneRule, ...]:
    """The coned lanes of a course manoeuvre's definition."""
    try:
        return COURSES[maneuver]
    except KeyError:
        raise ValueError(f"{maneuver!r} is not a course manoeuvre (one of {', '.join(COURSES)})") from None


def length(maneuver: str) -> float:
    """The course's length from its start to the end of its last cones [m]."""
    return sum(r.gap_before + r.length for r in rules(maneuver))


def _value(parameter: Mapping[str, float], name: str) -> float:
    """``parameter[name]``: the run's values hold every parameter's start value."""
    return float(parameter[name])


def _section_3_right(w1: float, w3: float, offset: float, reading: int) -> float:
    """ISO 3888-1's section 3 right-hand edge for the Driver's ``lane_offset_reading`` code."""
    if reading == 2:
        return offset - 0.5 * w3
    if reading == 3:
        return offset - 0.5 * w1
    return offset


def lanes(parameter: Mapping[str, float], maneuver: str) -> list[Lane]:
    """The three bounded lanes of the course of ``maneuver`` for the run's parameters."""
    b = _value(parameter, "driver.vehicle_width")
    x0 = _value(parameter, "driver.course_x0")
    y0 = _value(parameter, "driver.course_y0")
    sign = -1.0 if _value(parameter, "driver.mirror") else 1.0
    course: list[tuple[float, float, float, float]] = []  # s_start, s_end, right, left
    s = 0.0
    for rule in rules(maneuver):
        w = rule.per_b * b + rule.plus
        if rule.placement == "centred":
            right = -0.5 * w
        elif rule.placement == "offset":
            w1 = course[0][3] - course[0][2]
            right = _section_3_right(w1, w, _value(parameter, "driver.lane_offset"), int(_value(parameter, "driver.lane_offset_reading")))
        elif rule.placement == "gap":
            right = course[-1][3] + rule.gap
        else:
            right = course[0][2]
        start = s + rule.gap_before
        s = start + rule.length
        course.append((start, s, right, right + w))
    out = []
    for a, e, right, left in course:
        r, left_y = sorted((y0 + sign * right, y0 + sign * left))
        out.append(Lane(x0 + a, x0 + e, r, left_y))
    return out


def gates_of(maneuver: str) -> tuple[tuple[int, str], ...]:
    """Each gate's section (as ``driver.gate_missed`` numbers it) and its name in the
    figure, in the order of :func:`lanes`."""
    return tuple((r.section, r.name) for r in rules(maneuver))


def course_end_x(parameter: Mapping[str, float], maneuver: str) -> float:
    """Global X the car's centre must pass for its body to be past the last cones of the
    course of ``maneuver``."""
    return _value(parameter, "driver.course_x0") + length(maneuver) + 0.5 * _value(parameter, "driver.vehicle_length")
