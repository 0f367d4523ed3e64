"""What runs on a worker: :func:`run_case` turns one case into one result row. Each worker
thread opens its car once (:func:`~.runners.open_car`: the FMU extracted once) and keeps it
for every further case of the same FMU; uploaded files are written once into the worker's
temporary folder. An FMU that refuses the case, a non-finite output or a timeout gives a
``failed`` row, never an exception; only a fault of the worker itself raises (and Dask
retries the case)."""

from __future__ import annotations

import tempfile
import threading
import time
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ..car.metrics import COLUMNS
from ..car.runner import Car
from ..car.scenarios import Scenario
from .runners import CaseFailed, RunnerSpec, open_car, simulate


@dataclass(frozen=True)
class CaseOptions:
    """``timeout``: the wall time of one case [s]; ``trajectory_every``: keep every n-th
    record (of 10 ms) as the case's trajectory, 0 for none."""

    timeout: float = 300.0
    trajectory_every: int = 0


_LOCAL = threading.local()
#: Every runner of this process, of any thread, for :func:`close_all_runners`.
_ALL: list[Car] = []
_ALL_LOCK = threading.Lock()
#: Bumped by :func:`close_all_runners`: a thread's runners of an older generation are closed.
_GENERATION = [0]


def _store(spec: RunnerSpec, payload: Mapping[str, bytes]) -> Path:
    """The folder holding the uploaded files of ``spec``, written once per machine."""
    folder = Path(tempfile.gettempdir()) / f"sbw4ws-sweep-{spec.sha256[:16]}"
    folder.mkdir(parents=True, exist_ok=True)
    for name, data in payload.items():
        local = folder / name
        if not local.is_file():
            partial = local.with_suffix(f".part{threading.get_ident()}")
            partial.write_bytes(data)
            partial.replace(local)
    return folder


def _car(spec: RunnerSpec, payload: Mapping[str, bytes] | None) -> Car:
    if getattr(_LOCAL, "generation", None) != _GENERATION[0]:
        _LOCAL.cars, _LOCAL.generation = {}, _GENERATION[0]
    cars: dict[RunnerSpec, Car] = _LOCAL.cars
    if spec not in cars:
        cars[spec] = open_car(spec, _store(spec, payload) if payload is not None else None)
        with _ALL_LOCK:
            _ALL.append(cars[spec])
    return cars[spec]


def _close(runner: Car) -> None:
    with _ALL_LOCK:
        if runner in _ALL:
            _ALL.remove(runner)
    runner.close()


def close_runners() -> None:
    """Frees this thread's cars (the serial sweep calls it when it ends)."""
    for car in getattr(_LOCAL, "cars", {}).values():
        _close(car)
    _LOCAL.cars = {}


def close_all_runners() -> None:
    """Frees every car of this process, whichever thread opened it, and removes the FMU
    folders they unpacked: run on each worker when a sweep ends (and when a local
    cluster's worker closes), so that no extracted FMU stays in the temporary folder. A
    thread's next case opens a new car."""
    with _ALL_LOCK:
        cars = list(_ALL)
        _ALL.clear()
    for car in cars:
        car.close()
    _GENERATION[0] += 1


def empty_metrics() -> dict[str, object]:
    return {name: None for name in COLUMNS}


def _first_non_finite(data: np.ndarray) -> str | None:
    for name in data.dtype.names or ():
        bad = ~np.isfinite(data[name])
        if np.any(bad):
            return f"{name} is not finite at t = {data['time'][bad][0]:.6g} s"
    return None


def run_case(spec: RunnerSpec, case: Scenario, key: str, options: CaseOptions,
             payload: Mapping[str, bytes] | None = None) -> dict[str, object]:
    """The row of ``case``: its key and inputs (what ran: the parameters win over the
    named inputs), status, reason, metrics, run time and, for a failure, the FMU's log
    lines; with ``options.trajectory_every`` also the records."""
    car = _car(spec, payload)
    started = time.monotonic()
    row: dict[str, object] = {"key": key, **case.inputs()}
    data = None
    try:
        result = simulate(car, case, started + options.timeout)
        data = result.data
        row.update(result.scenario.inputs())
        bad = _first_non_finite(data)
        if bad is not None:
            row.update(status="failed", reason=bad, **empty_metrics(), log="")
            data = None
        else:
            metrics = result.metrics
            row.update(status=metrics.status, reason="", **metrics.row(), log="")
    except CaseFailed as failure:
        row.update(status="failed", reason=failure.reason, **empty_metrics(), log="\n".join(failure.log))
    row["run_time_s"] = time.monotonic() - started
    if options.trajectory_every and data is not None:
        every = options.trajectory_every
        row["trajectory"] = {name: np.ascontiguousarray(data[name][::every]) for name in data.dtype.names or ()}
    return row
