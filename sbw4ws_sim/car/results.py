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

from ..ssp.ssv import Parameters
from ..ssp.ties import TiedValue
from .metrics import Metrics, finished_note, measure
from .scenarios import Scenario


@dataclass
class Result:
    """One run. ``scenario`` names what ran (:func:`sbw4ws_sim.car.scenarios.as_run`: the
    parameters given win over the scenario's fields, and the labels follow them);
    ``finished`` is False when a course manoeuvre ended before the car's body was past the
    course (``note`` says where it was); such a run is never a pass, nor is one that missed
    a gate (:attr:`metrics`)."""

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
        self.finished, self.note = finished_note(self.data, self.values, self.scenario.maneuver, self.scenario.is_course)

    @property
    def metrics(self) -> Metrics:
        """The run's metrics (:mod:`sbw4ws_sim.car.metrics`, the same as a sweep's row)."""
        s = self.scenario
        return measure(self.data, self.values, s.maneuver, s.is_course, s.is_closed_loop)

    def summary(self) -> dict[str, float | int | bool | None]:
        """Finished (True/False), the missed gate (0: none; 1, 3 or 5: the section; None
        off a course or with an FMU without gates), cone hit (True/False; None off a
        course), peak sideslip [deg], peak yaw rate [deg/s], peak lateral acceleration
        [m/s2], largest path error [m] (None for open-loop manoeuvres), and for the sine
        with dwell the FMVSS 126 yaw-rate ratios."""
        m = self.metrics
        return {
            "finished": m.finished,
            "gate missed": m.gate_missed,
            "cone hit": m.cone_hit,
            "peak sideslip [deg]": m.peak_sideslip_deg,
            "peak yaw rate [deg/s]": m.peak_yaw_rate_degps,
            "peak ay [m/s2]": m.peak_ay,
            "path error [m]": m.path_error_m,
            "yaw ratio 1.00 s": m.yaw_ratio_1s,
            "yaw ratio 1.75 s": m.yaw_ratio_1_75s,
        }

    def header(self) -> list[str]:
        """CSV column names with units: ``time [s]``, ``vehicle.x [m]``, ``vehicle.mu_fl [1]``
        (dimensionless), ``fourws.guard_fl [bool]`` (a flag, 0 or 1); the runner gives every
        recorded column a unit (:meth:`sbw4ws_sim.fmu.model.Model.column_unit`)."""
        names = self.data.dtype.names or ()
        return [f"{n} [{self.units[n]}]" if self.units.get(n) else n for n in names]

    def write_csv(self, path: Path) -> None:
        path.parent.mkdir(parents=True, exist_ok=True)
        with path.open("w", newline="") as f:
            writer = csv.writer(f)
            writer.writerow(self.header())
            writer.writerows(self.data.tolist())


def _same_signals(a: np.ndarray, b: np.ndarray) -> bool:
    """Whether two recordings hold the same signals with the same values."""
    return a.dtype.names == b.dtype.names and np.array_equal(a, b)


def twins(results: list[Result]) -> dict[int, int]:
    """Runs that coincide with an earlier one (every recorded signal equal): the index of
    each such run -> the index of the first run it equals. The command prints them under
    its table, the figure says them in its legend."""
    out: dict[int, int] = {}
    for i, r in enumerate(results):
        twin = next((j for j, o in enumerate(results[:i]) if j not in out and _same_signals(o.data, r.data)), None)
        if twin is not None:
            out[i] = twin
    return out


#: The table's columns: heading, unit line, width.
_COLUMNS = [("mode", "", 13), ("done", "", 4), ("gate", "miss", 4), ("cone", "hit", 4), ("sideslip", "[deg]", 8),
            ("yaw rate", "[deg/s]", 8), ("ay", "[m/s2]", 6), ("path err", "[m]", 8), ("v end", "[km/h]", 6)]


def _cell(value: float | None, digits: int) -> str:
    if value is None or not math.isfinite(value):
        return "-"
    return f"{value:.{digits}f}"


def _yes_no(value: bool | None) -> str:
    return "-" if value is None else ("yes" if value else "no")


def _gate(missed: int | None) -> str:
    """``-`` (no gates: off a course, or an FMU without them), ``no``, or the section."""
    return "-" if missed is None else ("no" if missed == 0 else str(missed))


def table(results: list[Result]) -> str:
    """The summary of each run, one line each, at most 79 characters wide: finished, the
    gate missed (its section), cone hit, then absolute peaks; ``-`` where a figure does
    not apply (no path for an open-loop manoeuvre, no gates off a course)."""
    def line(cells: list[str]) -> str:
        return "  ".join(f"{c:<{w}}" if i == 0 else f"{c:>{w}}" for i, (c, (_, _, w)) in enumerate(zip(cells, _COLUMNS)))

    head = line([h for h, _, _ in _COLUMNS])
    lines = [head, line([u for _, u, _ in _COLUMNS]), "-" * len(head)]
    for r in results:
        m = r.metrics
        lines.append(line([
            r.scenario.mode,
            "yes" if m.finished else "NO",
            _gate(m.gate_missed),
            _yes_no(m.cone_hit),
            _cell(m.peak_sideslip_deg, 2),
            _cell(m.peak_yaw_rate_degps, 2),
            _cell(m.peak_ay, 2),
            _cell(m.path_error_m, 3),
            _cell(m.v_end_kmh, 1),
        ]))
    return "\n".join(lines)
