"""Helpers for driving Vehicle4WS.fmu from Python: open an instance with parameters, run a
Co-Simulation loop whose inputs come from a Python callback (speed controllers, ramps,
sines).

Used by the examples and the tests (whose own references, such as the bicycle model's gains
and the chatter metric, live with them in ``tests/python/vehicle_helpers.py``). Built on fmpy's
low-level ``FMU2Slave`` through ``importer.Importer`` (own logger, every call checked).
"""

from __future__ import annotations

import math
import zipfile
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path

import numpy as np
from fmpy import read_model_description
from fmpy.model_description import ModelDescription

from ..fmu.importer import Importer, Instance
from ..paths import CHECKOUT

#: The checkout the package sits in.
REPO_ROOT: Path = CHECKOUT
#: the model's constant (src/models/vehicle/params.rs, GRAVITY)
GRAVITY = 9.81
WHEELS: tuple[str, ...] = ("fl", "fr", "rl", "rr")
#: integer-typed parameters (Enumerations are set with fmi2SetInteger)
INTEGER_PARAMETERS = frozenset({"tire_model"})


def _per_wheel(prefix: str) -> list[str]:
    return [f"{prefix}_{w}" for w in WHEELS]


#: the outputs recorded by default
DEFAULT_OUTPUTS: tuple[str, ...] = (
    "vx", "vy", "yaw_rate", "beta", "ax", "ay", "x", "y", "psi", "roll", "pitch",
    *_per_wheel("Fx"), *_per_wheel("Fy"), *_per_wheel("Fz"), *_per_wheel("alpha"),
    *_per_wheel("kappa"), *_per_wheel("Mz"), *_per_wheel("omega"), *_per_wheel("grip"),
    "T_kingpin_f",
)  # fmt: skip


def unzip_fmu(fmu: Path, target: Path) -> Path:
    """Extracts ``fmu`` into ``target`` and returns ``target``."""
    with zipfile.ZipFile(fmu) as archive:
        archive.extractall(target)
    return target


def start_values(md: ModelDescription) -> dict[str, float]:
    """Start value of every variable that has one, as float (enumerations too; Strings,
    the tyre file names, are left out)."""
    out: dict[str, float] = {}
    for v in md.modelVariables:
        if v.start is not None and v.type != "String":
            out[v.name] = float(v.start)
    return out


@dataclass(frozen=True)
class CarGeometry:
    """Derived quantities of the car, computed here from the parameters exactly as
    ``VehicleParams::geometry`` documents them (docs/vehicle.md section 3), so a test can
    build its own reference instead of reading the model's internals."""

    m: float
    lf: float
    lr: float
    L: float
    h_cg: float
    track_f: float
    track_r: float
    ms: float
    a_s: float
    h_s: float
    h_r: float
    c_alpha_f: float
    c_alpha_r: float
    f_roll: float
    k_roll_f: float
    k_roll_r: float
    h_rc_f: float
    h_rc_r: float
    m_us_f: float
    m_us_r: float
    rw: float

    @staticmethod
    def of(p: Mapping[str, float]) -> CarGeometry:
        L = p["lf"] + p["lr"]
        m_us = p["m_us_f"] + p["m_us_r"]
        ms = p["m"] - m_us
        a_s = (p["m"] * p["lf"] - p["m_us_r"] * L) / ms
        h_s = (p["m"] * p["h_cg"] - m_us * p["Rw"]) / ms
        h_ra = p["h_rc_f"] + (p["h_rc_r"] - p["h_rc_f"]) * a_s / L
        return CarGeometry(
            m=p["m"], lf=p["lf"], lr=p["lr"], L=L, h_cg=p["h_cg"],
            track_f=p["track_f"], track_r=p["track_r"], ms=ms, a_s=a_s, h_s=h_s,
            h_r=h_s - h_ra, c_alpha_f=p["C_alpha_f"], c_alpha_r=p["C_alpha_r"],
            f_roll=p["f_roll"], k_roll_f=p["K_roll_f"], k_roll_r=p["K_roll_r"],
            h_rc_f=p["h_rc_f"], h_rc_r=p["h_rc_r"], m_us_f=p["m_us_f"],
            m_us_r=p["m_us_r"], rw=p["Rw"],
        )  # fmt: skip

    @property
    def weight(self) -> float:
        return self.m * GRAVITY


Control = Callable[[float, Mapping[str, float]], Mapping[str, float]]


@dataclass
class Trace:
    """Outputs at every communication point ``t_k = k h`` (row 0 is ``t = 0``) and the
    inputs applied on ``[t_k, t_k + h)`` (the last row repeats the previous inputs)."""

    t: np.ndarray
    data: dict[str, np.ndarray]

    def __getitem__(self, name: str) -> np.ndarray:
        return self.data[name]

    def after(self, t0: float) -> np.ndarray:
        """Boolean mask ``t >= t0``."""
        return self.t >= t0 - 1e-12


class Vehicle:
    """Opens Vehicle4WS instances of one unzipped FMU (a thin layer on ``Importer``)."""

    def __init__(self, unzipped: Path, md: ModelDescription | None = None) -> None:
        self.md = md or read_model_description(str(unzipped))
        self.importer = Importer(unzipped, self.md)
        self.defaults = start_values(self.md)

    def geometry(self, parameters: Mapping[str, float] | None = None) -> CarGeometry:
        return CarGeometry.of({**self.defaults, **(parameters or {})})

    def instantiate(self, interface: str = "CoSimulation", name: str = "car") -> Instance:
        return self.importer.instantiate(interface, name)

    def set_parameters(self, inst: Instance, parameters: Mapping[str, float]) -> None:
        for key, value in parameters.items():
            if key in INTEGER_PARAMETERS:
                inst.set_integer(**{key: int(value)})
            else:
                inst.set(**{key: float(value)})

    def initialize(self, inst: Instance, inputs: Mapping[str, float] | None = None) -> None:
        inst.fmu.setupExperiment(startTime=0.0)
        inst.fmu.enterInitializationMode()
        if inputs:
            inst.set(**{k: float(v) for k, v in inputs.items()})
        inst.fmu.exitInitializationMode()
        inst.time = 0.0

    def open(
        self,
        parameters: Mapping[str, float] | None = None,
        inputs: Mapping[str, float] | None = None,
        name: str = "car",
    ) -> Instance:
        """A Co-Simulation instance at ``t = 0`` in step mode."""
        inst = self.instantiate("CoSimulation", name)
        self.set_parameters(inst, parameters or {})
        self.initialize(inst, inputs)
        return inst

    def close(self) -> None:
        self.importer.close()

    def free(self, inst: Instance) -> None:
        self.importer.free(inst)


def run(
    inst: Instance,
    t_end: float,
    h: float,
    control: Control | None = None,
    outputs: Sequence[str] = DEFAULT_OUTPUTS,
) -> Trace:
    """Steps ``inst`` from its current time to ``t_end`` with communication step ``h``.

    Before each step, ``control(t, outputs at t)`` returns the inputs to set for the step
    (held constant over it, as Co-Simulation does); ``None`` leaves the inputs alone."""
    n = int(round((t_end - inst.time) / h))
    names = list(outputs)
    rows = np.empty((n + 1, len(names)))
    input_rows: list[Mapping[str, float]] = []
    t0 = inst.time
    # Communication points as k * h when the start is on the grid, so a run split in two
    # passes the FMU bit-identical times to a run in one piece.
    k0 = round(t0 / h)
    on_grid = abs(k0 * h - t0) <= 1e-12 * max(1.0, abs(t0))

    def time_at(k: int) -> float:
        return (k0 + k) * h if on_grid else t0 + k * h

    for k in range(n + 1):
        values = inst.get(*names)
        rows[k] = values
        if k == n:
            break
        t = time_at(k)
        if control is not None:
            u = control(t, dict(zip(names, values)))
            if u:
                inst.set(**{key: float(val) for key, val in u.items()})
            input_rows.append(u or {})
        inst.fmu.doStep(t, h)
        inst.time = time_at(k + 1)
    data = {name: rows[:, j] for j, name in enumerate(names)}
    keys = sorted({key for u in input_rows for key in u})
    for key in keys:
        col = [float(u.get(key, math.nan)) for u in input_rows]
        data[f"in:{key}"] = np.array(col + col[-1:])
    return Trace(np.array([time_at(k) for k in range(n + 1)]), data)


@dataclass
class SpeedHold:
    """Proportional speed controller with a drag feed-forward, on the drive torques.

    ``T_j = share_j (Rw (F_aero(V) + f_r m g) + kp_total (v_target - vx))``: the
    feed-forward balances the straight-line resistances at the target speed (aerodynamic
    drag and rolling resistance, docs/vehicle.md section 3), and the proportional term
    (``kp_total`` in N m per m/s for the whole car) corrects what a turn adds (the
    front-wheel force's backward component, tyre slip). The steady error is then
    ``extra drag Rw / kp_total``; the gains are measured at the actual speed, not the
    target. ``drive`` names the driven wheels (equal shares)."""

    v_target: float
    g: CarGeometry
    rho_cd_a: float  # rho_air * Cd * frontal_area
    kp_total: float = 1000.0
    drive: tuple[str, ...] = WHEELS

    def torque(self, vx: float) -> float:
        f_aero = 0.5 * self.rho_cd_a * self.v_target * abs(self.v_target)
        ff = self.g.rw * (f_aero + self.g.f_roll * self.g.weight)
        return (ff + self.kp_total * (self.v_target - vx)) / len(self.drive)

    def __call__(self, t: float, y: Mapping[str, float]) -> dict[str, float]:
        tq = self.torque(y["vx"])
        return {f"T_{w}": tq for w in self.drive}


def speed_hold(vehicle: Vehicle, v_target: float, parameters: Mapping[str, float] | None = None, **kw: object) -> SpeedHold:
    """A ``SpeedHold`` for the car with ``parameters`` (defaults from the XML)."""
    p = {**vehicle.defaults, **(parameters or {})}
    return SpeedHold(v_target, CarGeometry.of(p), p["rho_air"] * p["Cd"] * p["frontal_area"], **kw)  # type: ignore[arg-type]
