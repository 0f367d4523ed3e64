"""Running the whole car through ``SbwVehicle.fmu``, the composite FMU that steps the five
models in-process with the wiring of ``SbwVehicle.ssd`` (its parameters and outputs are
``component.name``, its road-friction inputs ``mu_fl`` .. ``mu_rr``).

The run records the same ``component.variable`` names as the five-FMU master at the same
communication points, so both give the same :class:`~sbw4ws_sim.results.Result`.
"""

from __future__ import annotations

import shutil
from collections.abc import Mapping
from pathlib import Path

import numpy as np
from fmpy import extract
from fmpy.fmi1 import FMICallException

from .errors import InputError, SimulationError
from .fmus import Model
from .importer import Importer, initialize, set_parameter, set_value
from .master import Part, Progress, Recorder
from .ssv import Parameters, Value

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


def run_composite(
    model: Model,
    parameters: Parameters,
    stop: float,
    record: list[str],
    interval: float,
    events: list[Event],
    progress: bool = False,
) -> np.ndarray:
    """Runs ``SbwVehicle.fmu`` to ``stop`` and records ``record`` every ``interval``."""
    variables = model.variables
    folder = extract(str(model.path))
    importer = Importer(Path(folder), model.md, model.path)
    try:
        instance = importer.instantiate("CoSimulation", "SbwVehicle")
        part = Part("SbwVehicle", instance)
        try:
            for component, values in parameters.items():
                for name, value in values.items():
                    variable = composite_name(f"{component}.{name}", variables)
                    shown = f"{value:g}" if isinstance(value, float) else str(value)
                    set_parameter(instance, variable, value, f"{component}.{name} = {shown}", "SbwVehicle")
            initialize(instance, 0.0, stop)
            columns = [(part, composite_name(p, variables)) for p in record]
            reader = Recorder(columns)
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
            if bar is not None:
                bar.done()
        except FMICallException as error:
            lines = "".join(f"\nSbwVehicle: [{r.category}] {r.message}" for r in instance.log[-5:])
            raise SimulationError(f"SbwVehicle.fmu: {error}{lines}") from error
        finally:
            try:
                instance.fmu.terminate()
            except FMICallException:
                pass
    finally:
        importer.close()
        shutil.rmtree(folder, ignore_errors=True)
    dtype = [("time", float)] + [(p, float) for p in record]
    return np.array(rows, dtype=dtype)
