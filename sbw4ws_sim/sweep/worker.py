"""What runs on a worker: :func:`run_case` turns one case into one result row. Each worker
thread builds its case runner once (extracting the FMU once) and keeps it for every further
case of the same FMU; an uploaded FMU is written once into the worker's temporary folder.
An FMU that refuses the case, a non-finite output or a timeout gives a ``failed`` row, never
an exception; only a fault of the worker itself raises (and Dask retries the case)."""

from __future__ import annotations

import tempfile
import threading
import time
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from .cases import Case
from .metrics import METRICS, NonFinite, reduce
from .runners import CaseFailed, CaseRunner, RunnerSpec, build


@dataclass(frozen=True)
class CaseOptions:
    """``timeout``: the wall time of one case [s]; ``trajectory_every``: keep every n-th
    record (of 10 ms) as the case's trajectory, 0 for none."""

    timeout: float = 300.0
    trajectory_every: int = 0


_LOCAL = threading.local()
#: Every runner of this process, of any thread, for :func:`close_all_runners`.
_ALL: list[CaseRunner] = []
_ALL_LOCK = threading.Lock()
#: Bumped by :func:`close_all_runners`: a thread's runners of an older generation are closed.
_GENERATION = [0]


def _runner(spec: RunnerSpec, payload: bytes | None) -> CaseRunner:
    if getattr(_LOCAL, "generation", None) != _GENERATION[0]:
        _LOCAL.runners, _LOCAL.generation = {}, _GENERATION[0]
    runners: dict[RunnerSpec, CaseRunner] = _LOCAL.runners
    if spec not in runners:
        local = None
        if payload is not None:
            local = Path(tempfile.gettempdir()) / f"sbw4ws-sweep-{spec.sha256[:16]}" / Path(spec.path).name
            if not local.is_file():
                local.parent.mkdir(parents=True, exist_ok=True)
                partial = local.with_suffix(f".part{threading.get_ident()}")
                partial.write_bytes(payload)
                partial.replace(local)
        runners[spec] = build(spec, local)
        with _ALL_LOCK:
            _ALL.append(runners[spec])
    return runners[spec]


def _close(runner: CaseRunner) -> None:
    with _ALL_LOCK:
        if runner in _ALL:
            _ALL.remove(runner)
    runner.close()


def close_runners() -> None:
    """Frees this thread's runners (the serial sweep calls it when it ends)."""
    for runner in getattr(_LOCAL, "runners", {}).values():
        _close(runner)
    _LOCAL.runners = {}


def close_all_runners() -> None:
    """Frees every runner of this process, whichever thread built it, and removes the FMU
    folders they unpacked: run on each worker when a sweep ends (and when a local
    cluster's worker closes), so that no extracted FMU stays in the temporary folder. A
    thread's next case builds a new runner."""
    with _ALL_LOCK:
        runners = list(_ALL)
        _ALL.clear()
    for runner in runners:
        runner.close()
    _GENERATION[0] += 1


def empty_metrics() -> dict[str, float | int | None]:
    return {name: None for name in METRICS}


def run_case(spec: RunnerSpec, case: Case, key: str, options: CaseOptions,
             payload: bytes | None = None) -> dict[str, object]:
    """The row of ``case``: its key and inputs, status, reason, metrics, run time and, for a
    failure, the FMU's log lines; with ``options.trajectory_every`` also the records."""
    runner = _runner(spec, payload)
    started = time.monotonic()
    row: dict[str, object] = {"key": key, **case.inputs()}
    try:
        data = runner.simulate(case, started + options.timeout)
        status, metrics = reduce(case, data)
        row.update(status=status, reason="", **metrics, log="")
    except CaseFailed as failure:
        row.update(status="failed", reason=failure.reason, **empty_metrics(), log="\n".join(failure.log))
        data = None
    except NonFinite as error:
        row.update(status="failed", reason=str(error), **empty_metrics(), log="")
        data = None
    row["run_time_s"] = time.monotonic() - started
    if options.trajectory_every and data is not None:
        every = options.trajectory_every
        row["trajectory"] = {name: np.ascontiguousarray(data[name][::every]) for name in data.dtype.names or ()}
    return row
