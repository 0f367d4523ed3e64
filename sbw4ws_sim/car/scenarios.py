"""The one scenario type of the whole car, for a single run and for a sweep's case alike: a
manoeuvre, a speed, a road of Table 4.3 or a friction, a steering architecture, a 4WS
mode and any further parameter, checked and turned into FMU parameters by component
(:meth:`Scenario.parameters`, the one parameter mapping), with the one stop time
(:meth:`Scenario.stop_time`).

The names of manoeuvres, architectures and modes are the items of the FMUs' own
enumerations (:mod:`sbw4ws_sim.fmu.enumerations`); a scenario keeps the name and the FMUs give the
number. A course manoeuvre (the ISO 3888-1 double lane change, the ISO 3888-2 obstacle
avoidance) runs until the car's body has left its course: without an explicit duration, the
run lasts the time to that course's end at the target speed plus :data:`RUN_OUT` (the
obstacle avoidance coasts after its section 1, a little slower than the target speed: its
run-out covers that).

What ran is what the parameters say: a parameter given as an override (``--set``,
``--params``, a sweep's ``component.parameter`` axis) wins over the scenario's own value,
and :func:`as_run` gives the scenario that names what actually ran, which labels the table,
the files, the figure and the sweep's rows.
"""

from __future__ import annotations

import hashlib
import json
import math
from collections.abc import Mapping
from dataclasses import dataclass, fields, replace

from ..errors import InputError
from ..fmu.enumerations import ARCHITECTURE, MANEUVER, MODE, Enumerations
from ..ssp.ssv import Parameters, Value
from .course import COURSES, course_end_x
from .roads import MU_RANGE, ROADS, check_mu, road

WHEELS = ("fl", "fr", "rl", "rr")
#: The friction inputs of the road, per wheel.
FRICTION = tuple(f"vehicle.mu_{w}" for w in WHEELS)
#: Manoeuvres on a course of finite length, run until the course is done.
COURSE_MANEUVERS = frozenset(COURSES)
#: Manoeuvres whose driver follows a path, so that a path error means something: the lane
#: centre of the course, the circle, and the entry line ``y = course_y0`` that ``Straight``
#: holds (docs/driver.md, ``lateral_error``).
CLOSED_LOOP_MANEUVERS = frozenset({"DoubleLaneChange", "ObstacleAvoidance", "ConstantRadius", "Straight"})

#: Speeds a scenario accepts [km/h].
SPEED_RANGE = (0.0, 300.0)
#: Shortest and longest run [s]: at least one recording interval (10 macro steps).
MIN_DURATION = 0.01
MAX_DURATION = 3600.0
#: Time after the course end at the target speed that a course run goes on [s].
RUN_OUT = 1.0
#: Length of a run that is not on a course, when no duration is given [s].
DEFAULT_DURATION = 10.0

Override = tuple[str, str, Value]


def _finite(value: float, what: str) -> float:
    if not math.isfinite(value):
        raise InputError(f"{what} must be a finite number, got {value}")
    return value


def _override(entry: tuple[object, ...]) -> Override:
    """``(component, parameter, value)`` or ``("component.parameter", value)``."""
    if len(entry) == 2 and isinstance(entry[0], str) and "." in entry[0]:
        component, parameter = entry[0].split(".", 1)
        return component, parameter, entry[1]  # type: ignore[return-value]
    if len(entry) == 3 and isinstance(entry[0], str) and isinstance(entry[1], str) and entry[0] and entry[1]:
        return entry[0], entry[1], entry[2]  # type: ignore[return-value]
    raise InputError(f"an override is (component, parameter, value) or (component.parameter, value), got {entry!r}")


@dataclass(frozen=True)
class Scenario:
    """One run of the whole car.

    ``road`` names a Table 4.3 preset whose mid-range friction is used on every wheel;
    ``mu`` gives the friction instead (``road`` is then None). ``amplitude_deg`` is the
    road-wheel amplitude of the open-loop manoeuvres (the Driver's default when None);
    ``seed`` the LQG's sensor-noise seed (the FMU's default when None); ``duration`` the
    simulated time [s] (None: the course's time for a course manoeuvre, else
    :data:`DEFAULT_DURATION`); ``mu_change`` switches every wheel's friction to a new
    value at a time, e.g. ``(2.0, 0.2)``. ``preview_time`` is the driver's preview: 0.7 s
    rather than the Driver FMU's 0.6 s (tuned on an ideal steering), because the steering
    chain (LQG and steer-by-wire between the hand wheel and the road wheels) adds lag; with
    0.6 s the 2WS car touches a cone at 60 km/h.

    ``overrides`` are further FMU parameters, as ``(component, parameter, value)`` or
    ``("component.parameter", value)``, e.g. ``overrides=(("vehicle.m", 2000.0),)``; they
    win over the scenario's own values; a tied parameter follows the rule of
    :mod:`sbw4ws_sim.ssp.ties`."""

    maneuver: str = "DoubleLaneChange"
    speed_kmh: float = 60.0
    road: str | None = "dry_asphalt"
    mu: float | None = None
    architecture: str = "SteerByWire"
    mode: str = "HoriuchiGuard"
    amplitude_deg: float | None = None
    seed: int | None = None
    duration: float | None = None
    mu_change: tuple[float, float] | None = None
    preview_time: float = 0.7
    overrides: tuple[Override, ...] = ()

    def __post_init__(self) -> None:
        """Numbers as floats (a seed as an int), so that 60 and 60.0 are the same scenario;
        a friction ``mu`` replaces the road preset; then :meth:`check`."""
        for name in ("speed_kmh", "mu", "amplitude_deg", "duration", "preview_time"):
            value = getattr(self, name)
            if value is not None:
                if isinstance(value, bool) or not isinstance(value, (int, float)):
                    raise InputError(f"{name} must be a number, got {value!r}")
                object.__setattr__(self, name, float(value))
        if self.seed is not None:
            object.__setattr__(self, "seed", int(self.seed))
        if self.mu_change is not None:
            object.__setattr__(self, "mu_change", (float(self.mu_change[0]), float(self.mu_change[1])))
        if self.mu is not None:
            object.__setattr__(self, "road", None)
        object.__setattr__(self, "overrides", tuple(_override(tuple(o)) for o in self.overrides))
        self.check()

    # -- what the scenario is -----------------------------------------------------------
    @property
    def is_course(self) -> bool:
        return self.maneuver in COURSE_MANEUVERS

    @property
    def is_closed_loop(self) -> bool:
        return self.maneuver in CLOSED_LOOP_MANEUVERS

    @property
    def given(self) -> dict[str, Value]:
        """The overrides as ``component.parameter`` -> value (the last one of a name wins)."""
        return {f"{c}.{p}": v for c, p, v in self.overrides}

    @property
    def starts_from_rest(self) -> bool:
        """Speed 0 with a rising speed ramp of the driver (``driver.v_ramp`` > 0)."""
        ramp = self.given.get("driver.v_ramp")
        return self.speed_kmh == 0.0 and isinstance(ramp, (int, float)) and float(ramp) > 0.0

    @property
    def friction(self) -> float | None:
        """The friction coefficient on every wheel; None when the overrides give each wheel
        its own."""
        if self.mu is not None:
            return self.mu
        return ROADS[self.road].mu if self.road is not None else None

    @property
    def road_label(self) -> str:
        """The road preset, or ``mu0.3``, or each wheel's friction (``mu0.3-0.3-0.675-0.675``)
        when the overrides give a wheel a friction of its own."""
        base = self.friction
        wheels = [self.given.get(n, base) for n in FRICTION]
        if any(isinstance(w, (int, float)) and w != base for w in wheels) or base is None:
            return "mu" + "-".join(f"{float(w):g}" for w in wheels)  # type: ignore[arg-type]
        if self.road is not None:
            return self.road
        return f"mu{self.mu:g}"

    @property
    def label(self) -> str:
        """A file-name-safe name of the run; a start speed other than the target is added."""
        start = self.given.get("vehicle.vx0")
        speed = f"{self.speed_kmh:g}kmh"
        if isinstance(start, (int, float)) and not math.isclose(3.6 * float(start), self.speed_kmh, rel_tol=1e-9):
            speed += f"_from_{3.6 * float(start):g}kmh"
        return f"{self.maneuver}_{speed}_{self.road_label}_{self.architecture}_{self.mode}"

    def check(self) -> None:
        """An InputError for the first value a run cannot use (the enumeration names are
        checked against the FMUs by :meth:`parameters`)."""
        if self.road is not None:
            try:
                road(self.road)
            except ValueError as error:
                raise InputError(str(error)) from None
        elif self.mu is None and any(n not in self.given for n in FRICTION):
            raise InputError("a scenario needs a road preset, a friction mu, or all four vehicle.mu_* overrides")
        if self.mu is not None:
            try:
                check_mu(self.mu, "mu")
            except ValueError as error:
                raise InputError(str(error)) from None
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

    # -- the one parameter mapping ------------------------------------------------------
    def parameters(self, enums: Enumerations) -> Parameters:
        """The FMU parameters of this scenario by component, overrides included (they win).
        The car's ties carry them on: ``lqg.architecture`` follows ``sbw.architecture``,
        ``fourws.mu`` the lowest of the wheels' friction."""
        speed = self.speed_kmh / 3.6
        driver: dict[str, Value] = {
            "maneuver": enums.value(MANEUVER, self.maneuver, "maneuver"),
            "v_target": speed,
            "preview_time": self.preview_time,
        }
        if self.amplitude_deg is not None:
            driver["amplitude"] = math.radians(self.amplitude_deg)
        vehicle: dict[str, Value] = {"vx0": speed}
        if self.friction is not None:
            vehicle.update({n.split(".", 1)[1]: self.friction for n in FRICTION})
        parameters: Parameters = {
            "driver": driver,
            "sbw": {"architecture": enums.value(ARCHITECTURE, self.architecture, "architecture")},
            "fourws": {"mode": enums.value(MODE, self.mode, "mode")},
            "vehicle": vehicle,
        }
        if self.seed is not None:
            parameters["lqg"] = {"seed": self.seed}
        for component, name, value in self.overrides:
            parameters.setdefault(component, {})[name] = enums.number(f"{component}.{name}", value)
        return parameters

    # -- the one stop time --------------------------------------------------------------
    def stop_time(self, values: Mapping[str, float]) -> float:
        """The simulated time of this run; ``values`` maps ``component.parameter`` to the
        value the run uses (the target speed, the course's position, the car's length)."""
        if self.duration is not None:
            return self.duration
        if not self.is_course:
            return DEFAULT_DURATION
        speed = float(values["driver.v_target"])
        if not speed > 0.0:
            raise InputError("a course run at a target speed of 0 needs an explicit duration")
        distance = course_end_x(values, self.maneuver) - float(values.get("vehicle.x0", 0.0))
        time = math.ceil(10.0 * (distance / speed + RUN_OUT)) / 10.0
        if time > MAX_DURATION:
            raise InputError(f"the course takes {time:g} s at {3.6 * speed:g} km/h, more than the {MAX_DURATION:g} s a run may last")
        return time

    # -- a sweep's record of it -----------------------------------------------------------
    def inputs(self) -> dict[str, object]:
        """The scenario as a flat record: the named inputs (``mu_change`` as ``TIME:MU``),
        then one entry per override under its ``component.parameter`` name."""
        record: dict[str, object] = {f.name: getattr(self, f.name) for f in fields(self) if f.name not in ("overrides", "mu_change")}
        record["mu_change"] = None if self.mu_change is None else f"{self.mu_change[0]:g}:{self.mu_change[1]:g}"
        record.update({k: (float(v) if isinstance(v, int) and not isinstance(v, bool) else v) for k, v in self.given.items()})
        return record

    def key(self, guid: str) -> str:
        """A hash of the inputs and the FMU's GUID: the same scenario of the same FMU has the
        same key on any machine."""
        text = json.dumps({"inputs": self.inputs(), "guid": guid}, sort_keys=True, separators=(",", ":"))
        return hashlib.sha256(text.encode()).hexdigest()[:20]


#: The named inputs of a scenario (a sweep's columns before the parameters).
NAMED = tuple(f.name for f in fields(Scenario) if f.name != "overrides")


def as_run(scenario: Scenario, values: Mapping[str, float], enums: Enumerations) -> Scenario:
    """The scenario that names what ran: the manoeuvre, architecture and mode of the
    parameters the run used, its target speed and preview time, the friction of its
    wheels. ``values`` maps ``component.parameter`` to the values of the run."""
    mus = [float(values[n]) for n in FRICTION]
    friction: dict[str, object] = {"road": scenario.road, "mu": scenario.mu}
    if len(set(mus)) == 1 and scenario.friction != mus[0]:
        friction = {"road": None, "mu": mus[0]}
    given = scenario.given
    amplitude = scenario.amplitude_deg
    if isinstance(given.get("driver.amplitude"), (int, float)):
        amplitude = math.degrees(float(given["driver.amplitude"]))
    def named(parameter: str, fallback: str) -> str:
        """The item the run's value names; a value that is none is the FMU's to refuse."""
        try:
            return enums.name(parameter, values[parameter])
        except (InputError, KeyError):
            return fallback

    return replace(
        scenario,
        maneuver=named(MANEUVER, scenario.maneuver),
        architecture=named(ARCHITECTURE, scenario.architecture),
        mode=named(MODE, scenario.mode),
        speed_kmh=round(3.6 * float(values["driver.v_target"]), 9),
        preview_time=float(values["driver.preview_time"]),
        amplitude_deg=amplitude,
        **friction,  # type: ignore[arg-type]
    )
