"""Scenarios of the whole car: a manoeuvre, a speed, a road of Table 4.3, a steering
architecture and a 4WS mode, checked and turned into FMU parameters by component.

A course manoeuvre (the ISO 3888-1 double lane change) runs until the car's body has left
the course: without an explicit duration, the run lasts the time to the course end at the
target speed plus :data:`RUN_OUT`; a run that ends before the body is past the last cones
is reported as not finished (:mod:`sbw4ws_sim.results`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace
from typing import TYPE_CHECKING

from .course import course_end_x
from .errors import InputError
from .paths import CHECKOUT
from .roads import MU_RANGE, road
from .ssv import Parameters

if TYPE_CHECKING:
    from .results import Result

WHEELS = ["fl", "fr", "rl", "rr"]
#: The checkout's system description and FMU folder (an installed package finds them through
#: :func:`sbw4ws_sim.paths.dist_dir` instead).
SSD = CHECKOUT / "modelDescription" / "SbwVehicle.ssd"
DIST = CHECKOUT / "dist"

#: Enumeration values of the FMUs' parameters (their XML TypeDefinitions).
MANEUVERS = {"StepSteer": 1, "Sine": 2, "SineWithDwell": 3, "DoubleLaneChange": 4, "ConstantRadius": 5, "Straight": 6}
ARCHITECTURES = {"Mechanical": 1, "SteerByWire": 2}
MODES = {"FrontOnly": 1, "Horiuchi": 2, "HoriuchiGuard": 3}
#: Manoeuvres on a course of finite length, run until the course is done.
COURSE_MANEUVERS = frozenset({"DoubleLaneChange"})
#: Manoeuvres whose steering follows a path (a path error means something for them).
CLOSED_LOOP_MANEUVERS = frozenset({"DoubleLaneChange", "ConstantRadius"})

#: Speeds a scenario accepts [km/h].
SPEED_RANGE = (0.0, 300.0)
#: Shortest and longest run [s]: at least one recording interval (10 macro steps).
MIN_DURATION = 0.01
MAX_DURATION = 3600.0
#: Time after the course end at the target speed that a course run goes on [s].
RUN_OUT = 1.0
#: Length of a run that is not on a course, when no duration is given [s].
DEFAULT_DURATION = 10.0


def _finite(value: float, what: str) -> float:
    if not math.isfinite(value):
        raise InputError(f"{what} must be a finite number, got {value}")
    return value


@dataclass(frozen=True)
class Scenario:
    """One run of the whole car.

    ``amplitude_deg`` is the road-wheel amplitude of the open-loop manoeuvres (the Driver's
    default when None); ``duration`` is the simulated time [s] (None: the course's time for
    a course manoeuvre, else :data:`DEFAULT_DURATION`); ``mu_change`` switches every
    wheel's friction to a new value at a time, e.g. ``(2.0, 0.2)``. ``preview_time`` is the
    driver's preview: 0.7 s rather than the Driver FMU's 0.6 s (tuned on an ideal
    steering), because the steering chain (LQG and steer-by-wire between the hand wheel
    and the road wheels) adds lag; with 0.6 s the 2WS car touches a cone at 60 km/h.

    ``overrides`` are further FMU parameters as ``(component, parameter, value)``
    triples, e.g. ``overrides=(("vehicle", "m", 2000.0), ("driver", "preview_time", 0.8))``;
    they win over the scenario's own values and over the car's ties."""

    maneuver: str = "DoubleLaneChange"
    speed_kmh: float = 60.0
    road: str = "dry_asphalt"
    architecture: str = "SteerByWire"
    mode: str = "HoriuchiGuard"
    amplitude_deg: float | None = None
    duration: float | None = None
    mu_change: tuple[float, float] | None = None
    preview_time: float = 0.7
    overrides: tuple[tuple[str, str, float | int | bool | str], ...] = ()

    @property
    def label(self) -> str:
        """A file-name-safe name of the run."""
        return f"{self.maneuver}_{self.speed_kmh:g}kmh_{self.road}_{self.architecture}_{self.mode}"

    @property
    def is_course(self) -> bool:
        return self.maneuver in COURSE_MANEUVERS

    @property
    def starts_from_rest(self) -> bool:
        """Speed 0 with a rising speed ramp of the driver (``driver.v_ramp`` > 0)."""
        ramps = [float(v) for c, n, v in self.overrides if (c, n) == ("driver", "v_ramp")]
        return self.speed_kmh == 0.0 and bool(ramps) and ramps[-1] > 0.0

    @property
    def is_closed_loop(self) -> bool:
        return self.maneuver in CLOSED_LOOP_MANEUVERS

    def check(self) -> None:
        """An InputError for the first value a run cannot use."""
        for what, table, key in (("maneuver", MANEUVERS, self.maneuver), ("architecture", ARCHITECTURES, self.architecture), ("mode", MODES, self.mode)):
            if key not in table:
                raise InputError(f"unknown {what} {key!r}; choose one of {', '.join(table)}")
        road(self.road)
        low, high = SPEED_RANGE
        if not low < _finite(self.speed_kmh, "the speed") <= high and not self.starts_from_rest:
            raise InputError(
                f"the speed must be above {low:g} and at most {high:g} km/h, got {self.speed_kmh:g} km/h "
                "(to start from rest, give the driver a speed ramp: --set driver.v_ramp=2)"
            )
        if self.starts_from_rest and self.is_course and self.duration is None:
            raise InputError("a course started from rest needs an explicit duration")
        if self.duration is not None and not MIN_DURATION <= _finite(self.duration, "the duration") <= MAX_DURATION:
            raise InputError(f"the duration must be at least {MIN_DURATION:g} s and at most {MAX_DURATION:g} s, got {self.duration:g} s")
        if self.amplitude_deg is not None:
            _finite(self.amplitude_deg, "the amplitude")
        if self.mu_change is not None:
            at, mu = self.mu_change
            low, high = MU_RANGE
            if not 0.0 <= _finite(at, "the friction change time") or not low <= _finite(mu, "the new friction") <= high:
                raise InputError(f"the friction change needs a time >= 0 and a friction in [{low:g}, {high:g}], got {at:g} s, {mu:g}")
        _finite(self.preview_time, "the preview time")
        for override in self.overrides:
            if len(override) != 3 or not all(isinstance(part, str) for part in override[:2]):
                raise InputError(f"an override is (component, parameter, value), got {override!r}")

    def parameters(self) -> Parameters:
        """The FMU parameters of this scenario by component, overrides included. The car's
        ties (applied by the runner) carry them on: ``lqg.architecture`` follows
        ``sbw.architecture``, ``fourws.mu`` the lowest of the wheels' friction."""
        self.check()
        mu = road(self.road).mu
        speed = self.speed_kmh / 3.6
        driver: dict[str, float | int | bool | str] = {
            "maneuver": MANEUVERS[self.maneuver],
            "v_target": speed,
            "preview_time": self.preview_time,
        }
        if self.amplitude_deg is not None:
            driver["amplitude"] = math.radians(self.amplitude_deg)
        architecture = ARCHITECTURES[self.architecture]
        parameters: Parameters = {
            "driver": driver,
            "sbw": {"architecture": architecture},
            "fourws": {"mode": MODES[self.mode]},
            "vehicle": {"vx0": speed, **{f"mu_{w}": mu for w in WHEELS}},
        }
        for component, name, value in self.overrides:
            parameters.setdefault(component, {})[name] = value
        return parameters

    def stop_time(self, parameter: dict[str, float]) -> float:
        """The simulated time of this run; ``parameter`` maps ``component.parameter`` to
        the value the run uses (for the course's position and the car's length)."""
        if self.duration is not None:
            return self.duration
        if not self.is_course:
            return DEFAULT_DURATION
        distance = course_end_x(parameter) - parameter.get("vehicle.x0", 0.0)
        time = math.ceil(10.0 * (distance / (self.speed_kmh / 3.6) + RUN_OUT)) / 10.0
        if time > MAX_DURATION:
            raise InputError(f"the course takes {time:g} s at {self.speed_kmh:g} km/h, more than the {MAX_DURATION:g} s a run may last")
        return time


def default_set() -> list[Scenario]:
    """The main job: the ISO 3888-1 lane change at 60 km/h on dry asphalt for the three
    steering systems."""
    base = Scenario()
    return [replace(base, mode=m) for m in MODES]


def run(scenario: Scenario, progress: bool = False) -> Result:
    """:func:`sbw4ws_sim.runner.run` with the default setup (kept for callers of this module)."""
    from .runner import run as run_scenario

    return run_scenario(scenario, progress=progress)
