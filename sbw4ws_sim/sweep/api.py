"""``sbw4ws_sim.sweep.run``: a grid of cases, run where :class:`~.execute.Execution` says,
with each case's row kept in ``--out`` as it comes back, resumed on a rerun."""

from __future__ import annotations

import sys
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import pyarrow as pa

from ..car.scenarios import Scenario
from ..errors import InputError
from ..fmu.enumerations import Enumerations
from ..fmu.model import check_degrees, open_model
from ..paths import dist_dir
from .axes import Grid
from .execute import Execution, Row, execute
from .progress import Progress
from .runners import COMPOSITE, RunnerSpec, composite_spec, five_fmu_spec, open_car
from .store import Store, table
from .worker import CaseOptions


class SweepInterrupted(KeyboardInterrupt):
    """The sweep was interrupted; the cases done so far are in ``--out``."""

    def __init__(self, done: int, total: int, out: Path | None) -> None:
        super().__init__(f"interrupted after {done} of {total} cases")
        self.done, self.total, self.out = done, total, out


@dataclass
class SweepResult:
    """The rows of the grid's cases (in grid order), and which of them this call ran."""

    rows: list[Row]
    ran: list[str] = field(default_factory=list)
    skipped: list[str] = field(default_factory=list)
    out: Path | None = None
    runner: str = ""

    def table(self) -> pa.Table:
        return table(self.rows)

    def trajectory(self, row: Row) -> dict[str, np.ndarray]:
        """The records kept of ``row``'s case (a sweep run with ``trajectories``)."""
        if "trajectory" in row:
            return row["trajectory"]  # type: ignore[return-value]
        if self.out is None:
            raise ValueError("this sweep kept no trajectories (run it with trajectories=n)")
        return Store(self.out).read_trajectory(str(row["key"]))

    @property
    def failed(self) -> list[Row]:
        return [r for r in self.rows if r["status"] == "failed"]


def runner_spec(runner: str, dist: Path) -> RunnerSpec:
    """``composite`` (SbwVehicle.fmu), ``five`` (the five FMUs and the Python master) or
    ``auto``: the composite when ``dist`` has it."""
    if runner == "auto":
        runner = "composite" if (dist / COMPOSITE).is_file() else "five"
    if runner == "composite":
        return composite_spec(dist)
    if runner == "five":
        return five_fmu_spec(dist)
    raise InputError(f"unknown runner {runner!r}; choose composite, five or auto")


def check_amplitudes(spec: RunnerSpec, amplitudes_deg: set[float]) -> None:
    """Every ``--amplitudes`` value [deg] inside the Driver's declared range, else an
    InputError stating the range in degrees, before any case runs."""
    if not amplitudes_deg:
        return
    if spec.kind == "composite":
        model, name = open_model(Path(spec.dist) / COMPOSITE, "SbwVehicle"), "driver.amplitude"
    else:
        model, name = open_model(Path(spec.dist) / "Driver.fmu", "Driver"), "amplitude"
    for value in sorted(amplitudes_deg):
        check_degrees(value, model, name, "--amplitudes")


def cases_of(grid: Grid | Mapping[str, object] | Sequence[Scenario], enums: Enumerations) -> list[Scenario]:
    if isinstance(grid, Grid):
        return grid.cases()
    if isinstance(grid, Mapping):
        return Grid.of(grid, enums).cases()
    return list(grid)


def run(
    grid: Grid | Mapping[str, object] | Sequence[Scenario],
    out: Path | str | None = None,
    *,
    serial: bool = False,
    workers: int | None = None,
    scheduler: str | None = None,
    upload: bool | None = None,
    runner: str = "auto",
    dist: Path | str | None = None,
    timeout: float = 300.0,
    retries: int = 3,
    trajectories: int = 0,
    retry_failed: bool = False,
    progress: bool = False,
    on_row: Callable[[Row], None] | None = None,
) -> SweepResult:
    """Runs every case of ``grid`` (a :class:`Grid`, a mapping of axes as
    :meth:`Grid.of` takes, or a list of :class:`~sbw4ws_sim.car.scenarios.Scenario`, the one
    scenario type of single runs and sweeps) and returns their rows. Every case is
    resolved on the car first (its names, enumerations, ties and stop time), so a mistake
    in one is an :class:`~sbw4ws_sim.errors.InputError` before anything runs.

    With ``out``, each finished case is journalled there at once and the results are
    written to ``out/results.parquet`` and ``out/results.csv`` at the end (or when
    interrupted); cases whose key is already there are not run again (``retry_failed``
    reruns the failed ones). ``dist`` is the folder of the FMUs (default: ``SBW4WS_DIST``,
    then the checkout's ``dist/``, :func:`sbw4ws_sim.paths.dist_dir`). ``timeout`` bounds each case's wall time [s]. ``trajectories``
    = n keeps every n-th record (10 ms) of each case in ``out/trajectories/<key>.parquet``
    (with ``out``) or in the rows' ``trajectory`` entry (without)."""
    spec = runner_spec(runner, dist_dir(Path(dist) if dist is not None else None))
    how = Execution(serial=serial, workers=workers, scheduler=scheduler, upload=upload, retries=retries)
    with open_car(spec) as car:
        keyed = list(dict.fromkeys((case.key(spec.guid), case) for case in cases_of(grid, car.enums)))
        for _, case in keyed:
            car.resolve(case)
    check_amplitudes(spec, {case.amplitude_deg for _, case in keyed if case.amplitude_deg is not None})
    store = Store(Path(out)) if out is not None else None
    recorded = store.load() if store is not None else {}
    if retry_failed:
        recorded = {k: r for k, r in recorded.items() if r["status"] != "failed"}
    todo = [(key, case) for key, case in keyed if key not in recorded]

    def started() -> None:  # every check passed and the workers are there
        if progress:
            print(f"{len(keyed)} cases -> {store.out if store else 'memory'}/", file=sys.stderr)

    order = {key: n for n, (key, _) in enumerate(keyed)}
    bar = Progress(len(todo), skipped=len(keyed) - len(todo), enabled=progress)
    ran: list[str] = []

    def manifest(complete: bool) -> dict[str, object]:
        rows = [recorded[k] for k, _ in keyed if k in recorded]
        return {"cases": len(keyed), "done": len(rows), "failed": sum(r["status"] == "failed" for r in rows),
                "complete": complete, "runner": spec.kind, "fmu_guid": spec.guid, "where": how.describe()}

    def finished(row: Row) -> None:
        if store is not None and not ran:  # the first case back: the sweep is under way
            store.write(sorted(recorded.values(), key=lambda r: str(r["key"])), manifest(False))
        if store is not None:
            trajectory = row.pop("trajectory", None)
            if trajectory is not None:
                store.write_trajectory(str(row["key"]), trajectory)  # type: ignore[arg-type]
            store.append(row)
        recorded[str(row["key"])] = row
        ran.append(str(row["key"]))
        bar.update(row["status"] == "failed")
        if on_row is not None:
            on_row(row)

    def save(complete: bool) -> None:
        if store is None:
            return
        rows = sorted(recorded.values(), key=lambda r: (order.get(str(r["key"]), len(order)), str(r["key"])))
        store.write(rows, manifest(complete))

    try:
        if todo:
            execute(todo, spec, CaseOptions(timeout, int(trajectories)), finished, how, started)
    except KeyboardInterrupt:
        bar.finish()
        if ran:
            save(False)
        kept = store.out if store is not None and store.out.is_dir() else None
        raise SweepInterrupted(len(keyed) - len(todo) + len(ran), len(keyed), kept) from None
    bar.finish()
    if ran or not todo:
        save(True)
    rows = [recorded[key] for key, _ in keyed]
    return SweepResult(rows, ran, [k for k, _ in keyed if k not in ran], store.out if store else None, spec.kind)
