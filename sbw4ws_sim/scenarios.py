"""Scenarios of the whole car: a manoeuvre, a speed, a road of Table 4.3, a steering
architecture and a 4WS mode, turned into FMU parameters and run by :class:`Master`."""

from __future__ import annotations

import csv
import math
from dataclasses import dataclass, replace
from pathlib import Path

import numpy as np

from .master import Master, connected_signals
from .roads import road
from .ssd import read_ssd

REPO = Path(__file__).resolve().parents[1]
SSD = REPO / "modelDescription" / "SbwVehicle.ssd"
DIST = REPO / "dist"
WHEELS = ["fl", "fr", "rl", "rr"]

#: Enumeration values of the FMUs' parameters (their XML TypeDefinitions).
MANEUVERS = {"StepSteer": 1, "Sine": 2, "SineWithDwell": 3, "DoubleLaneChange": 4, "ConstantRadius": 5, "Straight": 6}
ARCHITECTURES = {"Mechanical": 1, "SteerByWire": 2}
MODES = {"FrontOnly": 1, "Horiuchi": 2, "HoriuchiGuard": 3}

#: Signals recorded besides the connected ones.
EXTRA = [
    "vehicle.vy", "vehicle.beta", "vehicle.ay", "vehicle.roll",
    "driver.theta1_target", "driver.lateral_error", "driver.cone_hit",
    "sbw.T_m1", "sbw.T_m2",
] + [f"fourws.guard_{w}" for w in WHEELS]


@dataclass(frozen=True)
class Scenario:
    """One run of the whole car. ``amplitude_deg`` is the road-wheel amplitude of the
    open-loop manoeuvres (the Driver's default when None); ``mu_change`` switches every
    wheel's friction to a new value at a time, e.g. ``(2.0, 0.2)``. ``preview_time`` is the
    driver's preview: 0.7 s rather than the Driver FMU's 0.6 s (tuned on an ideal
    steering), because the steering chain (LQG and steer-by-wire between the hand wheel
    and the road wheels) adds lag; with 0.6 s the 2WS car touches a cone at 60 km/h."""

    maneuver: str = "DoubleLaneChange"
    speed_kmh: float = 60.0
    road: str = "dry_asphalt"
    architecture: str = "SteerByWire"
    mode: str = "HoriuchiGuard"
    amplitude_deg: float | None = None
    duration: float = 10.0
    mu_change: tuple[float, float] | None = None
    preview_time: float = 0.7
    #: Extra FMU parameters by component, e.g. ``{"driver": {"preview_time": 0.8}}``.
    overrides: tuple[tuple[str, str, float], ...] = ()

    @property
    def label(self) -> str:
        return f"{self.maneuver}_{self.speed_kmh:g}kmh_{self.road}_{self.architecture}_{self.mode}"

    def parameters(self) -> dict[str, dict[str, float | int | bool]]:
        """The FMU parameters of this scenario, by component."""
        for table, key in ((MANEUVERS, self.maneuver), (ARCHITECTURES, self.architecture), (MODES, self.mode)):
            if key not in table:
                raise ValueError(f"unknown {key!r}; choose one of {', '.join(table)}")
        mu = road(self.road).mu
        speed = self.speed_kmh / 3.6
        driver: dict[str, float | int | bool] = {
            "maneuver": MANEUVERS[self.maneuver],
            "v_target": speed,
            "preview_time": self.preview_time,
        }
        if self.amplitude_deg is not None:
            driver["amplitude"] = math.radians(self.amplitude_deg)
        architecture = ARCHITECTURES[self.architecture]
        parameters: dict[str, dict[str, float | int | bool]] = {
            "driver": driver,
            "sbw": {"architecture": architecture},
            "lqg": {"architecture": architecture},
            "fourws": {"mode": MODES[self.mode], "mu": mu},
            "vehicle": {"vx0": speed, **{f"mu_{w}": mu for w in WHEELS}},
        }
        for component, name, value in self.overrides:
            parameters.setdefault(component, {})[name] = value
        return parameters


@dataclass
class Result:
    scenario: Scenario
    data: np.ndarray

    def summary(self) -> dict[str, float]:
        """Peak sideslip [deg], peak yaw rate [deg/s], peak lateral acceleration [m/s2],
        cones hit (0/1), largest path error [m]."""
        d = self.data
        return {
            "peak sideslip [deg]": float(np.degrees(np.max(np.abs(d["vehicle.beta"])))),
            "peak yaw rate [deg/s]": float(np.degrees(np.max(np.abs(d["vehicle.yaw_rate"])))),
            "peak ay [m/s2]": float(np.max(np.abs(d["vehicle.ay"]))),
            "cones hit": float(np.max(d["driver.cone_hit"])),
            "path error [m]": float(np.max(np.abs(d["driver.lateral_error"]))),
        }

    def write_csv(self, path: Path) -> None:
        path.parent.mkdir(parents=True, exist_ok=True)
        with path.open("w", newline="") as f:
            writer = csv.writer(f)
            writer.writerow(self.data.dtype.names)
            writer.writerows(self.data.tolist())


def run(scenario: Scenario, dist: Path = DIST, step: float = 1e-3, every: int = 10, progress: bool = False) -> Result:
    """Runs ``scenario`` with the FMUs of ``dist`` and records every connected signal."""
    system = read_ssd(SSD)
    record = list(dict.fromkeys(connected_signals(system) + EXTRA))
    events = None
    if scenario.mu_change is not None:
        at, mu = scenario.mu_change

        def events(master: Master) -> None:
            if abs(master.time - at) < 0.5 * master.step_size:
                for w in WHEELS:
                    master.set(f"vehicle.mu_{w}", mu)
                master.set("fourws.mu", mu)

    with Master(system, dist, scenario.parameters(), step) as master:
        data = master.run(scenario.duration, record, every=every, events=events, progress=progress)
    return Result(scenario, data)


def default_set() -> list[Scenario]:
    """The main job: the ISO 3888-1 lane change at 60 km/h on dry asphalt for the three
    steering systems."""
    base = Scenario()
    return [replace(base, mode=m) for m in MODES]
