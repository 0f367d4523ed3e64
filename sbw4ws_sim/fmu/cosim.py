"""Gauss–Seidel coupling of instances wired by hand (a plant and its controller, the
vehicle and the 4WS law): the tests' and the figure examples' way to run a part of the car.
It steps through the same :class:`sbw4ws_sim.fmu.master.Coupling` as the whole car's
:class:`~sbw4ws_sim.fmu.master.Master` (one ``fmi2SetReal``, ``fmi2DoStep`` and ``fmi2GetReal``
per instance and step); only the wiring comes from the caller instead of an SSD.

Each *stage* is one Co-Simulation instance (``importer.Instance`` on fmpy's ``FMU2Slave``)
with connections ``input <- (source stage, source output)``. One macro step
``[t_k, t_k + h]`` runs the stages **in the order given** (Gauss-Seidel):

1. for the stage, set every connected input from its source's *current* output — a stage
   earlier in the order has already stepped to ``t_k + h``, a later one is still at
   ``t_k`` — and the external inputs that ``CoSim.run``'s callback gives for ``t_k``;
2. ``fmi2DoStep(t_k, h)`` on it; then the next stage.

With the order ``[plant, controller]`` and ``h`` equal to the controller's sample period
``Ts``, this is the sampled-data loop a discrete design assumes: the controller's sample at
``t_k+1`` (samples fall in ``(t_k, t_k + h]``) sees the plant output at ``t_k+1``, and its
voltage is held by the plant over ``[t_k+1, t_k+2)`` — no extra delay. The reverse order
adds one sample of delay.

Initialization goes in the same order: set the parameters (``fmi2Instantiate`` state),
``fmi2SetupExperiment``, ``fmi2EnterInitializationMode``, the connected inputs from the
sources that are already initialized (a sampled controller takes its first sample at the
end of initialization, so it should see the plant's initial outputs), then
``fmi2ExitInitializationMode``. Communication points are ``k h`` exactly (no accumulated
rounding). All values in connections are Real; recorded outputs may be Real or Boolean.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field

import numpy as np
from fmpy.model_description import ModelDescription

from .importer import Importer, Instance, set_value, variable_table
from .master import Coupling, Part, Recorder

#: ``external(t) -> {stage: {input: value}}``, applied at communication point ``t``
External = Callable[[float], Mapping[str, Mapping[str, float]]]


def variable_types(md: ModelDescription) -> dict[str, str]:
    """Variable name -> ``"Real"``, ``"Integer"`` (enumerations too), ``"Boolean"``."""
    return {name: kind for name, (_, kind) in variable_table(md).items()}


def open_stage(
    importer: Importer,
    name: str,
    parameters: Mapping[str, float | int | bool] | None = None,
    inputs: Mapping[str, tuple[str, str]] | None = None,
) -> Stage:
    """Instantiates a Co-Simulation instance of ``importer``'s FMU and sets ``parameters``
    (any type); initialization is left to ``CoSim.initialize``."""
    inst = importer.instantiate("CoSimulation", name)
    for key, value in (parameters or {}).items():
        set_value(inst, key, value)
    return Stage(name, inst, dict(inputs or {}))


@dataclass
class Stage:
    """One instance in the loop; ``inputs`` maps its input names to ``(stage, output)``."""

    name: str
    inst: Instance
    inputs: dict[str, tuple[str, str]] = field(default_factory=dict)


@dataclass
class Trace:
    """Recorded values: row ``k`` at ``t = k h`` (row 0 after initialization)."""

    t: np.ndarray
    data: dict[str, np.ndarray]

    def __getitem__(self, key: str) -> np.ndarray:
        """``trace["stage.variable"]``."""
        return self.data[key]


class CoSim:
    """Fixed-step Gauss-Seidel coupling of ``stages`` in their order, macro step ``h``."""

    def __init__(self, stages: Sequence[Stage], h: float) -> None:
        self.stages = list(stages)
        self.by_name = {s.name: s for s in self.stages}
        self.h = h
        self.k = 0
        self.parts = [Part(s.name, s.inst) for s in self.stages]
        links = [(source, output, s.name, target) for s in self.stages for target, (source, output) in s.inputs.items()]
        self.coupling = Coupling(self.parts, links)

    @property
    def time(self) -> float:
        return self.k * self.h

    def initialize(self, start_inputs: Mapping[str, Mapping[str, float]] | None = None) -> None:
        """Initializes every stage in order at ``t = 0`` (see the module docstring);
        ``start_inputs`` are external inputs set in initialization mode."""
        ready: set[str] = set()
        for s, part in zip(self.stages, self.parts):
            fmu = s.inst.fmu
            fmu.setupExperiment(startTime=0.0)
            fmu.enterInitializationMode()
            self.coupling.pull_ready(part, ready, 0.0)
            for key, value in (start_inputs or {}).get(s.name, {}).items():
                set_value(s.inst, key, value)
            fmu.exitInitializationMode()
            part.read_outputs(0.0)
            s.inst.time = 0.0
            ready.add(s.name)
        self.k = 0

    def step(self, external: Mapping[str, Mapping[str, float]] | None = None) -> None:
        """One macro step from ``t_k`` to ``t_k + h``; an external input set for the same
        variable as a connection wins."""

        def apply(part: Part) -> None:
            for key, value in external.get(part.name, {}).items():  # type: ignore[union-attr]
                set_value(part.instance, key, value)

        self.coupling.advance(self.time, self.h, apply if external else None)
        self.k += 1
        for s in self.stages:
            s.inst.time = self.time

    def run(
        self,
        t_end: float,
        record: Mapping[str, Sequence[str]],
        external: External | None = None,
    ) -> Trace:
        """Steps to ``t_end``; ``record = {stage: [variables]}`` are read at every
        communication point (Real with one ``fmi2GetReal`` per stage, Boolean with one
        ``fmi2GetBoolean``) and returned as ``"stage.variable"`` columns."""
        n = int(round(t_end / self.h)) - self.k
        parts = {p.name: p for p in self.parts}
        columns = [(parts[stage], v) for stage, names in record.items() for v in names]
        reader = Recorder(columns)
        rows = np.empty((n + 1, len(columns)))
        times = np.empty(n + 1)
        for i in range(n + 1):
            rows[i] = reader.read(self.time)[1:]
            times[i] = self.time
            if i < n:
                self.step(external(self.time) if external else None)
        data = {f"{part.name}.{v}": rows[:, col] for col, (part, v) in enumerate(columns)}
        return Trace(times, data)


def sine_with_dwell(amplitude: float, frequency: float = 0.7, t0: float = 0.5, dwell: float = 0.5) -> Callable[[float], float]:
    """FMVSS 126's shape on the front wheels: a 0.7 Hz sine from ``t0``, held for
    ``dwell`` at its second (negative) peak after 3/4 of a period, then the last quarter."""
    quarter3 = 0.75 / frequency

    def steer(t: float) -> float:
        u = t - t0
        if u < 0.0:
            return 0.0
        if u < quarter3:
            return amplitude * math.sin(2.0 * math.pi * frequency * u)
        if u < quarter3 + dwell:
            return -amplitude
        u -= dwell
        return amplitude * math.sin(2.0 * math.pi * frequency * u) if u < 1.0 / frequency else 0.0

    return steer
