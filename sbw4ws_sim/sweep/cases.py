"""One case of a sweep: the inputs of one whole-car run, how they become the structured FMU
parameters of the contract (``component.parameter``, e.g. ``driver.v_target``), and the
case's key, a hash of its inputs and of the FMU's GUID, by which a rerun with the same
``--out`` recognises the cases it has already done."""

from __future__ import annotations

import hashlib
import json
import math
from dataclasses import asdict, dataclass, field

from ..roads import ROADS, check_mu

#: Enumeration values of the FMUs' parameters (their XML TypeDefinitions).
MANEUVERS = {"StepSteer": 1, "Sine": 2, "SineWithDwell": 3, "DoubleLaneChange": 4, "ConstantRadius": 5, "Straight": 6}
ARCHITECTURES = {"Mechanical": 1, "SteerByWire": 2}
MODES = {"FrontOnly": 1, "Horiuchi": 2, "HoriuchiGuard": 3}
WHEELS = ("fl", "fr", "rl", "rr")

#: The ISO 3888-1 course of the Driver (docs/driver.md section 3.4): entry at x = 30 m,
#: 125 m long; a lane change is finished when the car's CG has passed its end.
COURSE_X0 = 30.0
COURSE_LENGTH = 125.0
#: The driver's preview of the sweeps, as the master's scenarios (sbw4ws_sim.scenarios).
PREVIEW_TIME = 0.7

Value = float | int | bool


@dataclass(frozen=True)
class Case:
    """The inputs of one run. ``road`` names a Table 4.3 preset whose mid-range friction is
    used on every wheel, unless ``mu`` is given (then ``road`` is ``None``). ``amplitude_deg``
    is the road-wheel amplitude of the open-loop manoeuvres (the Driver's default when None);
    ``seed`` the LQG's sensor-noise seed (the FMU's default when None); ``duration`` the
    simulated time (derived from the course for a lane change when None); ``params`` any
    further parameter by its structured name, e.g. ``(("vehicle.m", 1400.0),)``."""

    speed_kmh: float = 60.0
    road: str | None = "dry_asphalt"
    mu: float | None = None
    mode: str = "HoriuchiGuard"
    architecture: str = "SteerByWire"
    maneuver: str = "DoubleLaneChange"
    amplitude_deg: float | None = None
    seed: int | None = None
    duration: float | None = None
    params: tuple[tuple[str, float], ...] = field(default=())

    def __post_init__(self) -> None:
        self._normalize()
        for name, table, value in (("mode", MODES, self.mode), ("architecture", ARCHITECTURES, self.architecture),
                                   ("maneuver", MANEUVERS, self.maneuver)):
            if value not in table:
                raise ValueError(f"unknown {name} {value!r}; choose one of {', '.join(table)}")
        if self.road is not None and self.road not in ROADS:
            raise ValueError(f"unknown road {self.road!r}; presets: {', '.join(ROADS)}")
        if (self.road is None) == (self.mu is None):
            raise ValueError("a case needs either a road preset or a friction mu, not both")
        if self.mu is not None:
            check_mu(self.mu, "mu")
        if not (math.isfinite(self.speed_kmh) and self.speed_kmh > 0):
            raise ValueError(f"speed {self.speed_kmh!r} km/h: must be a positive number")
        if self.duration is not None and not (math.isfinite(self.duration) and self.duration > 0):
            raise ValueError(f"duration {self.duration!r} s: must be a positive number")
        for name, _ in self.params:
            if "." not in name:
                raise ValueError(f"parameter {name!r}: give it as component.parameter, e.g. vehicle.m")

    def _normalize(self) -> None:
        """Numbers as floats (seeds as ints), so that 60 and 60.0 are the same case."""
        for name in ("speed_kmh", "mu", "amplitude_deg", "duration"):
            value = getattr(self, name)
            if value is not None:
                object.__setattr__(self, name, float(value))
        if self.seed is not None:
            object.__setattr__(self, "seed", int(self.seed))
        object.__setattr__(self, "params", tuple((str(n), float(v)) for n, v in self.params))

    @property
    def friction(self) -> float:
        """The friction coefficient on every wheel."""
        return self.mu if self.mu is not None else ROADS[self.road].mu  # type: ignore[index]

    @property
    def stop_time(self) -> float:
        """``duration``, or for the lane change the time to pass the course's end with 2 s to
        spare (at the entry speed), for the other manoeuvres 10 s."""
        if self.duration is not None:
            return self.duration
        if self.maneuver == "DoubleLaneChange":
            return round((COURSE_X0 + COURSE_LENGTH) / (self.speed_kmh / 3.6) + 2.0, 3)
        return 10.0

    def inputs(self) -> dict[str, object]:
        """The case as a flat record: the named inputs, then one entry per parameter."""
        record = {k: v for k, v in asdict(self).items() if k != "params"}
        record.update(dict(self.params))
        return record

    def key(self, guid: str) -> str:
        """A hash of the inputs and the FMU's GUID: the same case of the same FMU has the
        same key on any machine."""
        text = json.dumps({"inputs": self.inputs(), "guid": guid}, sort_keys=True, separators=(",", ":"))
        return hashlib.sha256(text.encode()).hexdigest()[:20]

    def parameters(self) -> dict[str, Value]:
        """The case's structured FMU parameters (the friction is given separately, as the
        road's inputs). An explicit ``params`` entry wins over the named inputs; what the
        car's ties derive (the LQG's architecture, the 4WS controller's friction estimate,
        modelDescription/SbwVehicle.ties) is left to them."""
        speed = self.speed_kmh / 3.6
        values: dict[str, Value] = {
            "driver.maneuver": MANEUVERS[self.maneuver],
            "driver.v_target": speed,
            "driver.preview_time": PREVIEW_TIME,
            "vehicle.vx0": speed,
            "sbw.architecture": ARCHITECTURES[self.architecture],
            "fourws.mode": MODES[self.mode],
        }
        if self.amplitude_deg is not None:
            values["driver.amplitude"] = math.radians(self.amplitude_deg)
        if self.seed is not None:
            values["lqg.seed"] = self.seed
        values.update(dict(self.params))
        return values
