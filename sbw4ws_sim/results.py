"""The outcome of one run, the same whichever way the car was run (the whole-car FMU or the
five-FMU master): the recorded signals under ``component.variable`` names with their SI
units, the parameters used, the car's ties, and whether the manoeuvre was finished.

Also the table the command line prints and the CSV it writes (``name [unit]`` headers).
"""

from __future__ import annotations

import csv
import math
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from .course import course_end_x
from .scenarios import Scenario
from .ssv import Parameters
from .ties import TiedValue


@dataclass
class Result:
    """One run. ``finished`` is False when a course manoeuvre ended before the car's body
    was past the course (``note`` says where it was); such a run is never a pass."""

    scenario: Scenario
    data: np.ndarray
    units: dict[str, str] = field(default_factory=dict)
    parameters: Parameters = field(default_factory=dict)
    ties: list[TiedValue] = field(default_factory=list)
    values: dict[str, float] = field(default_factory=dict)
    backend: str = ""
    finished: bool = True
    note: str = ""

    def judge(self) -> None:
        """Sets ``finished`` and ``note`` from the recorded trajectory."""
        x = self.data["vehicle.x"]
        if not np.all(np.isfinite(x)):
            self.finished, self.note = False, "the trajectory is not finite"
        elif self.scenario.is_course:
            end = course_end_x(self.values)
            if x[-1] < end:
                self.finished = False
                self.note = (
                    f"not finished: at t = {self.data['time'][-1]:g} s the car is at X = {x[-1]:.1f} m, "
                    f"the course ends at X = {end:.1f} m"
                )

    def summary(self) -> dict[str, float | None]:
        """Peak sideslip [deg], peak yaw rate [deg/s], peak lateral acceleration [m/s2],
        cones hit (1 if the body touched a lane edge, else 0), largest path error [m] (None
        for open-loop manoeuvres), finished (1 or 0)."""
        d = self.data
        closed_loop = self.scenario.is_closed_loop
        return {
            "peak sideslip [deg]": float(np.degrees(np.max(np.abs(d["vehicle.beta"])))),
            "peak yaw rate [deg/s]": float(np.degrees(np.max(np.abs(d["vehicle.yaw_rate"])))),
            "peak ay [m/s2]": float(np.max(np.abs(d["vehicle.ay"]))),
            "cones hit": float(np.max(d["driver.cone_hit"])) if self.scenario.is_course else None,
            "path error [m]": float(np.max(np.abs(d["driver.lateral_error"]))) if closed_loop else None,
            "finished": 1.0 if self.finished else 0.0,
        }

    def header(self) -> list[str]:
        """CSV column names with units: ``time [s]``, ``vehicle.x [m]``, ``vehicle.mu_fl [1]``
        (dimensionless), ``fourws.guard_fl [bool]`` (a flag, 0 or 1); the runner gives every
        recorded column a unit (:meth:`sbw4ws_sim.fmus.Model.column_unit`)."""
        names = self.data.dtype.names or ()
        return [f"{n} [{self.units[n]}]" if self.units.get(n) else n for n in names]

    def write_csv(self, path: Path) -> None:
        path.parent.mkdir(parents=True, exist_ok=True)
        with path.open("w", newline="") as f:
            writer = csv.writer(f)
            writer.writerow(self.header())
            writer.writerows(self.data.tolist())


def twins(results: list[Result]) -> dict[int, int]:
    """Runs that coincide with an earlier one (every recorded signal equal): the index of
    each such run -> the index of the first run it equals. The command prints them under
    its table, the figure says them in its legend."""
    out: dict[int, int] = {}
    for i, r in enumerate(results):
        twin = next((j for j, o in enumerate(results[:i]) if j not in out and np.array_equal(o.data, r.data)), None)
        if twin is not None:
            out[i] = twin
    return out


#: The table's columns: heading, unit line, width.
_COLUMNS = [("mode", "", 13), ("finished", "", 8), ("sideslip", "[deg]", 8), ("yaw rate", "[deg/s]", 8),
            ("ay", "[m/s2]", 6), ("cone hit", "", 8), ("path err", "[m]", 8), ("v end", "[km/h]", 6)]


def _cell(value: float | None, digits: int) -> str:
    if value is None or not math.isfinite(value):
        return "-"
    return f"{value:.{digits}f}"


def table(results: list[Result]) -> str:
    """The summary of each run, one line each, at most 79 characters wide; peaks are absolute
    values; ``-`` where a figure does not apply (no path for an open-loop manoeuvre)."""
    head = "  ".join(f"{h:<{w}}" if i == 0 else f"{h:>{w}}" for i, (h, _, w) in enumerate(_COLUMNS))
    units = "  ".join(f"{u:<{w}}" if i == 0 else f"{u:>{w}}" for i, (_, u, w) in enumerate(_COLUMNS))
    lines = [head, units, "-" * len(head)]
    for r in results:
        s = r.summary()
        cone = s["cones hit"]
        cells = [
            r.scenario.mode,
            "yes" if r.finished else "NO",
            _cell(s["peak sideslip [deg]"], 2),
            _cell(s["peak yaw rate [deg/s]"], 2),
            _cell(s["peak ay [m/s2]"], 2),
            "-" if cone is None else ("yes" if cone else "no"),
            _cell(s["path error [m]"], 3),
            _cell(3.6 * float(r.data["vehicle.vx"][-1]), 1),
        ]
        lines.append("  ".join(f"{c:<{w}}" if i == 0 else f"{c:>{w}}" for i, (c, (_, _, w)) in enumerate(zip(cells, _COLUMNS))))
    return "\n".join(lines)
