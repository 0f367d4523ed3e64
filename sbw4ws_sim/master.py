"""The fixed-step Co-Simulation master: instantiates every component of the system
description with fmpy, applies parameters, and steps the FMUs at one macro step.

Coupling scheme (Gauss–Seidel in signal-flow order): at each macro step from ``t`` to
``t + h`` the components are stepped one after another in :data:`ORDER`; before its step
each component's inputs are set from the latest outputs of the components it is connected
to — the outputs at ``t + h`` of those already stepped in this macro step, the outputs at
``t`` of the others. The order follows the signal flow of the steering chain: the driver
acts on the vehicle state at ``t``; the LQG controller reads the steering angles at ``t``;
the steering then moves under the new driver torque and motor voltages; the 4WS controller
reads the new road-wheel angle; the vehicle moves last under the new steer angles and
torques. fmpy's ``simulate_ssp`` instead steps every component with the outputs at ``t``
(Jacobi), which delays each signal by one more macro step.

An FMU call that fails stops the run with :class:`SimulationError`, whose message carries the
FMU's own log lines.
"""

from __future__ import annotations

import itertools
import shutil
import sys
from ctypes import byref
from dataclasses import dataclass, field
from pathlib import Path
from typing import Callable, Iterable

import numpy as np
from fmpy import extract, read_model_description
from fmpy.fmi1 import FMICallException
from fmpy.fmi2 import FMU2Slave, fmi2CallbackFunctions, fmi2CallbackLoggerTYPE
from fmpy.logging import addLoggerProxy

from .ssd import SystemDescription

#: The stepping order of the components (see the module documentation).
ORDER = ["driver", "lqg", "sbw", "fourws", "vehicle"]

Value = float | int | bool


class SimulationError(RuntimeError):
    """An FMU refused a call; the message holds the component, the call and its log."""


@dataclass
class _Log:
    lines: list[str] = field(default_factory=list)


_LOGS: dict[int, _Log] = {}
_ENVIRONMENTS = itertools.count(1)


def _log_message(environment: int | None, name: bytes, status: int, category: bytes, message: bytes) -> None:
    text = f"[{(category or b'').decode()}] {(message or b'').decode('utf-8', 'replace')}"
    _LOGS.setdefault(environment or 0, _Log()).lines.append(text)


_LOGGER = fmi2CallbackLoggerTYPE(_log_message)


@dataclass
class Component:
    """One instantiated FMU of the system."""

    name: str
    fmu: FMU2Slave
    variables: dict[str, tuple[int, str]]
    unzipdir: str
    log: _Log
    callbacks: fmi2CallbackFunctions

    def set(self, name: str, value: Value) -> None:
        vr, kind = self._variable(name)
        if kind == "Real":
            self.fmu.setReal([vr], [float(value)])
        elif kind == "Boolean":
            self.fmu.setBoolean([vr], [bool(value)])
        else:
            self.fmu.setInteger([vr], [int(value)])

    def get(self, name: str) -> float:
        vr, kind = self._variable(name)
        if kind == "Real":
            return float(self.fmu.getReal([vr])[0])
        if kind == "Boolean":
            return float(bool(self.fmu.getBoolean([vr])[0]))
        return float(self.fmu.getInteger([vr])[0])

    def _variable(self, name: str) -> tuple[int, str]:
        try:
            return self.variables[name]
        except KeyError:
            raise SimulationError(f"{self.name} has no variable {name!r}") from None


def _instantiate(name: str, fmu_path: Path) -> Component:
    md = read_model_description(str(fmu_path))
    unzipdir = extract(str(fmu_path))
    environment = next(_ENVIRONMENTS)
    log = _LOGS.setdefault(environment, _Log())
    callbacks = fmi2CallbackFunctions()
    callbacks.logger = _LOGGER
    callbacks.componentEnvironment = environment
    addLoggerProxy(byref(callbacks))
    fmu = FMU2Slave(
        guid=md.guid,
        unzipDirectory=unzipdir,
        modelIdentifier=md.coSimulation.modelIdentifier,
        instanceName=name,
    )
    fmu.instantiate(callbacks=callbacks)
    variables = {v.name: (v.valueReference, v.type) for v in md.modelVariables}
    return Component(name, fmu, variables, unzipdir, log, callbacks)


class Master:
    """The system of :class:`SystemDescription` at a fixed macro step."""

    def __init__(
        self,
        system: SystemDescription,
        dist: Path,
        parameters: dict[str, dict[str, Value]],
        step: float = 1e-3,
    ) -> None:
        unknown = set(parameters) - set(system.components)
        if unknown:
            raise ValueError(f"parameters for unknown components: {sorted(unknown)}")
        if set(ORDER) != set(system.components):
            raise ValueError(f"the system's components {sorted(system.components)} are not {ORDER}")
        self.system = system
        self.step_size = step
        self.components: dict[str, Component] = {}
        for name in ORDER:
            path = dist / f"{system.components[name]}.fmu"
            if not path.is_file():
                raise FileNotFoundError(f"{path} is missing: run `make fmus`")
            self.components[name] = _instantiate(name, path)
        self.inputs_of: dict[str, list[tuple[str, str, str]]] = {n: [] for n in ORDER}
        for c in system.connections:
            self.inputs_of[c.end_element].append((c.end_connector, c.start_element, c.start_connector))
        self.time = 0.0
        self._call("initialization", lambda: self._initialize(parameters))

    def _call(self, what: str, action: Callable[[], None], component: str | None = None) -> None:
        try:
            action()
        except FMICallException as error:
            names = [component] if component else ORDER
            lines = [f"{n}: {line}" for n in names for line in self.components[n].log.lines[-5:]]
            raise SimulationError(f"{what} failed at t = {self.time:.6g} s: {error}\n" + "\n".join(lines)) from error

    def _initialize(self, parameters: dict[str, dict[str, Value]]) -> None:
        for name in ORDER:
            component = self.components[name]
            component.fmu.setupExperiment(startTime=0.0)
            for variable, value in parameters.get(name, {}).items():
                component.set(variable, value)
            component.fmu.enterInitializationMode()
        for name in ORDER:
            self.components[name].fmu.exitInitializationMode()

    def value(self, path: str) -> float:
        """The current value of ``component.variable``."""
        name, variable = path.split(".", 1)
        return self.components[name].get(variable)

    def set(self, path: str, value: Value) -> None:
        """Sets an unconnected input, e.g. ``vehicle.mu_fl``, between steps."""
        name, variable = path.split(".", 1)
        self._call(f"setting {path}", lambda: self.components[name].set(variable, value), name)

    def advance(self) -> None:
        """One macro step of every component, in :data:`ORDER`."""
        for name in ORDER:
            component = self.components[name]

            def step() -> None:
                for input_name, source, output in self.inputs_of[name]:
                    component.set(input_name, self.components[source].get(output))
                component.fmu.doStep(currentCommunicationPoint=self.time, communicationStepSize=self.step_size)

            self._call(f"{name}.doStep", step, name)
        self.time = round(self.time + self.step_size, 12)

    def run(
        self,
        stop_time: float,
        record: Iterable[str],
        every: int = 10,
        events: Callable[["Master"], None] | None = None,
        progress: bool = False,
    ) -> np.ndarray:
        """Steps to ``stop_time``; records ``record`` (``component.variable``) every
        ``every`` macro steps. ``events`` is called before each step (e.g. to change the
        road's friction mid-manoeuvre)."""
        names = list(record)
        rows = [[0.0] + [self.value(p) for p in names]]
        steps = int(round(stop_time / self.step_size))
        for k in range(1, steps + 1):
            if events is not None:
                events(self)
            self.advance()
            if k % every == 0 or k == steps:
                rows.append([self.time] + [self.value(p) for p in names])
            if progress and sys.stderr.isatty() and k % max(1, steps // 50) == 0:
                done = k / steps
                sys.stderr.write(f"\r  [{'#' * int(40 * done):<40}] {100 * done:5.1f} %")
                sys.stderr.flush()
        if progress and sys.stderr.isatty():
            sys.stderr.write("\n")
        dtype = [("time", float)] + [(p, float) for p in names]
        return np.array([tuple(r) for r in rows], dtype=dtype)

    def close(self) -> None:
        """Terminates and frees every FMU and removes their unpacked folders."""
        for component in self.components.values():
            try:
                component.fmu.terminate()
            except FMICallException:
                pass
            component.fmu.freeInstance()
            shutil.rmtree(component.unzipdir, ignore_errors=True)

    def __enter__(self) -> "Master":
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()


def connected_signals(system: SystemDescription) -> list[str]:
    """Every connected output, once, as ``component.connector``."""
    seen: dict[str, None] = {}
    for c in system.connections:
        seen.setdefault(c.start, None)
    return list(seen)
