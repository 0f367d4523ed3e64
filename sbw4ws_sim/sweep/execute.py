"""Where the cases run: in this process (``serial``), on a Dask ``LocalCluster`` of worker
processes that starts and stops with the sweep, or on a running Dask scheduler reached at an
address. Each case is one Dask task of :func:`~.worker.run_case`; what comes back is its
row. A worker process that dies has its cases rerun elsewhere by the scheduler (up to
``retries`` times: Dask's ``allowed-failures``); a task that still cannot finish becomes a
``failed`` row, never a missing one.

The FMU reaches the workers either by path (``upload=False``: the same file is visible to
every worker, as on this machine or on a shared file system) or as bytes, broadcast once to
every worker (``upload=True``, the default with a scheduler address: ``SbwVehicle.fmu``
and its SSP), which each worker writes once into its temporary folder."""

from __future__ import annotations

import logging
import os
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING

from ..car.scenarios import Scenario
from ..errors import InputError
from .runners import RunnerSpec
from .worker import CaseOptions, close_all_runners, close_runners, empty_metrics, run_case

if TYPE_CHECKING:
    from distributed import Client

Row = dict[str, object]
#: Seconds a sweep waits for the scheduler at ``--scheduler`` to answer.
CONNECT_TIMEOUT = 5.0


@dataclass(frozen=True)
class Execution:
    """``serial``: in this process; otherwise a LocalCluster of ``workers`` processes
    (default: one per core), or the scheduler at ``scheduler`` (e.g. ``tcp://host:8786``)."""

    serial: bool = False
    workers: int | None = None
    scheduler: str | None = None
    upload: bool | None = None
    retries: int = 3

    def describe(self) -> str:
        if self.serial:
            return "in this process (--serial)"
        if self.scheduler:
            return f"on the Dask scheduler at {self.scheduler}"
        return f"on a local Dask cluster of {self.workers or os.cpu_count()} worker processes"


def lost_row(key: str, case: Scenario, error: BaseException) -> Row:
    """The row of a case whose task could not finish (its workers died, or it raised)."""
    return {"key": key, **case.inputs(), "status": "failed", "reason": f"worker error: {type(error).__name__}: {str(error).splitlines()[0] if str(error) else ''}",
            **empty_metrics(), "run_time_s": None, "log": ""}


def _importable() -> str:
    import sbw4ws_sim.sweep.worker  # noqa: F401

    return "ok"


def check_environment(client: Client, address: str) -> None:
    """The scheduler and every worker can import this package (the scheduler unpickles the
    tasks, the workers run them): a clear error now rather than a failed row per case."""
    problems = []
    for where, call in (("the scheduler", client.run_on_scheduler), ("the workers", client.run)):
        try:
            call(_importable)
        except Exception as error:  # whatever the remote side raised
            problems.append(f"{where}: {type(error).__name__}: {error}")
    if problems:
        raise RuntimeError(f"the Dask cluster at {address} cannot import sbw4ws_sim ({'; '.join(problems)}); "
                           "install this package and requirements.txt on the scheduler and every worker")


def connect(cluster: object | None, scheduler: str | None) -> Client:
    """A client of the local ``cluster``, or of the scheduler at ``scheduler``; a scheduler
    that does not answer within :data:`CONNECT_TIMEOUT` seconds is an OSError naming it."""
    from distributed import Client

    if cluster is not None:
        return Client(cluster)
    try:
        return Client(scheduler, timeout=CONNECT_TIMEOUT)
    except (OSError, TimeoutError) as error:
        reason = str(error).splitlines()[0] if str(error) else type(error).__name__
        raise OSError(f"--scheduler {scheduler}: no Dask scheduler answered within {CONNECT_TIMEOUT:g} s ({reason})") from None


def close_on_workers(client: Client) -> None:
    """Frees every worker's case runners and removes the FMU folders they unpacked (the
    workers of a remote cluster outlive the sweep); a worker that cannot be reached is
    left alone."""
    try:
        client.run(close_all_runners)
    except Exception:  # noqa: BLE001 - a worker gone or the connection lost: nothing left to free there
        pass


def _nothing() -> None:
    pass


def run_serial(tasks: list[tuple[str, Scenario]], spec: RunnerSpec, options: CaseOptions,
               on_row: Callable[[Row], None], started: Callable[[], None] = _nothing) -> None:
    started()
    try:
        for key, case in tasks:
            on_row(run_case(spec, case, key, options))
    finally:
        close_runners()


def run_dask(tasks: list[tuple[str, Scenario]], spec: RunnerSpec, options: CaseOptions,
             on_row: Callable[[Row], None], how: Execution, started: Callable[[], None] = _nothing) -> None:
    import dask
    from distributed import LocalCluster, as_completed

    upload = how.upload if how.upload is not None else how.scheduler is not None
    if upload and spec.kind != "composite":
        raise InputError("only SbwVehicle.fmu can be uploaded; the five-FMU runner needs the FMUs on a shared path")
    with dask.config.set({"distributed.scheduler.allowed-failures": how.retries}):
        cluster = None
        if how.scheduler is None:
            cluster = LocalCluster(n_workers=how.workers or os.cpu_count(), threads_per_worker=1, processes=True,
                                   dashboard_address=":0", silence_logs=logging.ERROR,
                                   preload=["sbw4ws_sim.sweep.quiet_worker"])
        try:
            with connect(cluster, how.scheduler) as client:
                if cluster is None:
                    check_environment(client, how.scheduler)  # type: ignore[arg-type]
                files = {name: (Path(spec.dist) / name).read_bytes() for name in spec.files}
                payload = client.scatter([files], broadcast=True)[0] if upload else None
                started()
                futures = {
                    client.submit(run_case, spec, case, key, options, payload,
                                  key=f"sbw4ws-case-{key}", pure=False, retries=how.retries): (key, case)
                    for key, case in tasks
                }
                try:
                    for future in as_completed(futures):
                        key, case = futures[future]
                        try:
                            row = future.result()
                        except Exception as error:  # a task that its retries did not save
                            row = lost_row(key, case, error)
                        future.release()
                        on_row(row)
                finally:
                    close_on_workers(client)
        finally:
            if cluster is not None:
                cluster.close()


def execute(tasks: list[tuple[str, Scenario]], spec: RunnerSpec, options: CaseOptions,
            on_row: Callable[[Row], None], how: Execution, started: Callable[[], None] = _nothing) -> None:
    """Runs every task and calls ``on_row`` with each row as it comes back; ``started``
    once the workers are there, before the first task."""
    if how.serial:
        run_serial(tasks, spec, options, on_row, started)
    else:
        run_dask(tasks, spec, options, on_row, how, started)
