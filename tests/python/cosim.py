"""A small fixed-step Co-Simulation coupling for the tests (not the project's master).

Each *stage* is one Co-Simulation instance (``fmi_importer.Instance`` on fmpy's
``FMU2Slave``) with connections ``input <- (source stage, source output)``. One macro step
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
from dataclasses import dataclass, field
from typing import Callable, Mapping, Sequence

import numpy as np
from fmpy.model_description import ModelDescription

from fmi_importer import Importer, Instance

#: ``external(t) -> {stage: {input: value}}``, applied at communication point ``t``
External = Callable[[float], Mapping[str, Mapping[str, float]]]


_TYPES: dict[str, dict[str, str]] = {}


def variable_types(md: ModelDescription) -> dict[str, str]:
    """Variable name -> ``"Real"``, ``"Integer"``, ``"Boolean"`` or ``"Enumeration"``
    (computed once per model, keyed by its GUID: an ``id()`` of a freed description can be
    reused by another model's)."""
    if md.guid not in _TYPES:
        _TYPES[md.guid] = {v.name: v.type for v in md.modelVariables}
    return _TYPES[md.guid]


def set_value(inst: Instance, name: str, value: float | int | bool) -> None:
    """Sets one variable with the setter of its type (enumerations are Integer)."""
    kind = variable_types(inst.md)[name]
    vr = [inst.vr[name]]
    if kind == "Real":
        inst.fmu.setReal(vr, [float(value)])
    elif kind in ("Integer", "Enumeration"):
        inst.fmu.setInteger(vr, [int(value)])
    elif kind == "Boolean":
        inst.fmu.setBoolean(vr, [bool(value)])
    else:
        raise TypeError(f"{name}: type {kind} not supported")


def open_stage(
    importer: Importer,
    name: str,
    parameters: Mapping[str, float | int | bool] | None = None,
    inputs: Mapping[str, tuple[str, str]] | None = None,
) -> "Stage":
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
        # per stage: (source name, source instance, source vrs, target vrs), one
        # fmi2GetReal and one fmi2SetReal per source
        self._links: dict[str, list[tuple[str, Instance, list[int], list[int]]]] = {}
        for s in self.stages:
            groups: dict[str, tuple[list[int], list[int]]] = {}
            for target, (source, output) in s.inputs.items():
                assert source in self.by_name, f"{s.name}.{target}: no stage {source}"
                src = self.by_name[source].inst
                assert output in src.vr, f"{source} has no variable {output}"
                assert target in s.inst.vr, f"{s.name} has no variable {target}"
                outs, ins = groups.setdefault(source, ([], []))
                outs.append(src.vr[output])
                ins.append(s.inst.vr[target])
            self._links[s.name] = [(src, self.by_name[src].inst, o, i) for src, (o, i) in groups.items()]

    @property
    def time(self) -> float:
        return self.k * self.h

    def _pull(self, stage: Stage, ready: set[str] | None = None) -> None:
        """Sets ``stage``'s connected inputs from the sources' current outputs (only from
        the sources in ``ready`` when it is given)."""
        for source, src, outs, ins in self._links[stage.name]:
            if ready is None or source in ready:
                stage.inst.fmu.setReal(ins, src.fmu.getReal(outs))

    def initialize(self, start_inputs: Mapping[str, Mapping[str, float]] | None = None) -> None:
        """Initializes every stage in order at ``t = 0`` (see the module docstring);
        ``start_inputs`` are external inputs set in initialization mode."""
        ready: set[str] = set()
        for s in self.stages:
            fmu = s.inst.fmu
            fmu.setupExperiment(startTime=0.0)
            fmu.enterInitializationMode()
            self._pull(s, ready)
            for key, value in (start_inputs or {}).get(s.name, {}).items():
                set_value(s.inst, key, value)
            fmu.exitInitializationMode()
            s.inst.time = 0.0
            ready.add(s.name)
        self.k = 0

    def step(self, external: Mapping[str, Mapping[str, float]] | None = None) -> None:
        """One macro step from ``t_k`` to ``t_k + h``; an external input set for the same
        variable as a connection wins."""
        t = self.time
        for s in self.stages:
            self._pull(s)
            for key, value in (external or {}).get(s.name, {}).items():
                set_value(s.inst, key, value)
            s.inst.fmu.doStep(t, self.h)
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
        plan = []
        for stage_name, names in record.items():
            inst = self.by_name[stage_name].inst
            types = variable_types(inst.md)
            assert all(types[v] in ("Real", "Boolean") for v in names), f"{stage_name}: record Real or Boolean only"
            reals = [v for v in names if types[v] == "Real"]
            bools = [v for v in names if types[v] == "Boolean"]
            plan.append((stage_name, inst, reals, [inst.vr[v] for v in reals], bools, [inst.vr[v] for v in bools]))
        width = sum(len(p[2]) + len(p[4]) for p in plan)
        rows = np.empty((n + 1, width))
        times = np.empty(n + 1)
        for i in range(n + 1):
            col = 0
            for _, inst, _reals, rvr, _bools, bvr in plan:
                if rvr:
                    rows[i, col : col + len(rvr)] = inst.fmu.getReal(rvr)
                    col += len(rvr)
                if bvr:
                    rows[i, col : col + len(bvr)] = inst.fmu.getBoolean(bvr)
                    col += len(bvr)
            times[i] = self.time
            if i < n:
                self.step(external(self.time) if external else None)
        data: dict[str, np.ndarray] = {}
        col = 0
        for stage_name, _, reals, _, bools, _ in plan:
            for v in [*reals, *bools]:
                data[f"{stage_name}.{v}"] = rows[:, col]
                col += 1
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
