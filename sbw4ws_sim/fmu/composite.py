"""Running the whole car through ``SbwVehicle.fmu``, the composite FMU that steps the five
models in-process with the wiring of ``SbwVehicle.ssd`` (its parameters and outputs are
``component.name``, its road-friction inputs ``mu_fl`` .. ``mu_rr``).

The run records the same ``component.variable`` names as the five-FMU master at the same
communication points, so both give the same :class:`~sbw4ws_sim.car.results.Result`.
"""

from __future__ import annotations

import shutil
from collections.abc import Callable, Mapping
from pathlib import Path

import numpy as np
from fmpy import extract
from fmpy.fmi1 import FMICallException

from ..errors import InputError, SimulationError
from ..ssp.ssv import Parameters, Value
from .importer import Importer, Instance, initialize, set_parameter, set_value
from .master import Part, Progress, Recorder
from .model import Model

#: ``(time, {name: value})``: inputs set when the run reaches ``time``.
Event = tuple[float, Mapping[str, Value]]


def composite_name(path: str, variables: Mapping[str, object]) -> str:
    """The composite's name of the system's ``component.variable``: the same name, or for
    an input the composite takes at its top level (the road friction), the bare name."""
    if path in variables:
        return path
    bare = path.split(".", 1)[1]
    if bare in variables:
        return bare
    raise InputError(f"SbwVehicle.fmu has no variable {path!r}")


def _step_times(stop: float, interval: float, events: list[Event]) -> list[tuple[float, bool]]:
    """The communication points: every ``interval``, the stop time, and each event time
    (``True`` marks the points that are recorded)."""
    n = int(round(stop / interval))
    points = {round(k * interval, 12): True for k in range(1, n + 1) if k * interval < stop - 1e-12}
    points[round(stop, 12)] = True
    for at, _ in events:
        if 0.0 < at < stop:
            points.setdefault(round(at, 12), False)
    return sorted(points.items())


class CompositeSession:
    """``SbwVehicle.fmu`` extracted once and one instance of it, reused run after run: each
    further run starts with ``fmi2Reset`` (FMI 2.0 section 2.1.6), or with a new instance
    when the reset is refused. :meth:`close` frees it and removes the extracted folder."""

    def __init__(self, model: Model) -> None:
        self.model = model
        self.folder = extract(str(model.path))
        self.importer = Importer(Path(self.folder), model.md, model.path)
        self.instance: Instance | None = None
        self.used = False

    def _fresh(self) -> Instance:
        if self.instance is not None and self.used:
            try:
                self.instance.fmu.reset()
            except FMICallException:
                self.importer.free(self.instance)
                self.instance = None
        if self.instance is None:
            self.instance = self.importer.instantiate("CoSimulation", "SbwVehicle")
        self.used = True
        self.instance.log.clear()
        return self.instance

    def run(
        self,
        parameters: Parameters,
        stop: float,
        record: list[str],
        interval: float,
        events: list[Event],
        progress: bool = False,
        tick: Callable[[float], None] | None = None,
    ) -> np.ndarray:
        """Runs to ``stop`` and records ``record`` every ``interval``; ``tick(time)`` is
        called after every communication step (a deadline's check)."""
        variables = self.model.variables
        instance = self._fresh()
        part = Part("SbwVehicle", instance)
        try:
            for component, values in parameters.items():
                for name, value in values.items():
                    variable = composite_name(f"{component}.{name}", variables)
                    shown = f"{value:g}" if isinstance(value, float) else str(value)
                    set_parameter(instance, variable, value, f"{component}.{name} = {shown}", "SbwVehicle")
            initialize(instance, 0.0, stop)
            reader = Recorder([(part, composite_name(p, variables)) for p in record])
            rows = [reader.read(0.0)]
            pending = sorted(events, key=lambda e: e[0])
            time = 0.0
            points = _step_times(stop, interval, pending)
            bar = Progress(len(points)) if progress else None
            for k, (point, recorded) in enumerate(points, start=1):
                while pending and pending[0][0] <= time + 1e-12:
                    for name, value in pending.pop(0)[1].items():
                        set_value(instance, composite_name(name, variables), value, "SbwVehicle")
                part.do_step(time, point - time)
                time = point
                if recorded:
                    rows.append(reader.read(time))
                if bar is not None:
                    bar.update(k)
                if tick is not None:
                    tick(time)
            if bar is not None:
                bar.done()
            instance.fmu.terminate()
        except FMICallException as error:
            lines = "".join(f"\nSbwVehicle: [{r.category}] {r.message}" for r in instance.log[-5:])
            raise SimulationError(f"SbwVehicle.fmu: {error}{lines}") from error
        dtype = [("time", float)] + [(p, float) for p in record]
        return np.array(rows, dtype=dtype)

    def close(self) -> None:
        self.importer.close()
        self.instance = None
        shutil.rmtree(self.folder, ignore_errors=True)
