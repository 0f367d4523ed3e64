"""Throughput of the sweep machinery (sbw4ws_sim.sweep) on a grid of ISO 3888-1 lane changes
(default 100: speeds 30-120 km/h x friction 0.3-1.2, HoriuchiGuard, SteerByWire), side by side
in one run:

- a bare loop of ``fmpy.simulate_fmu`` over the same cases (same parameters, stop times and
  10 ms output interval), the floor any sweep over this FMU pays per case;
- the case runner alone (the instance reset per case, the same records; no metrics, no
  storage, no Dask);
- the sweep ``--serial`` (in this process: the FMU extracted once, its instance reset per
  case, metrics reduced, rows journalled to disk);
- the sweep on a LocalCluster of ``--workers`` processes (default 2), wall time including the
  cluster's start and stop, and the steady rate between the first and the last result.

Scaling efficiency = (cases/s on N workers) / (N x cases/s serial). Per-case overhead =
(serial sweep wall - bare loop wall) / cases. The machine should be otherwise idle.

    .venv/bin/python examples/benchmark_sweep.py [--workers 2] [--runner composite]
"""

from __future__ import annotations

import argparse
import sys
import tempfile
import time
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(REPO))

from fmpy import extract, simulate_fmu  # noqa: E402

from sbw4ws_sim import Scenario, sweep  # noqa: E402
from sbw4ws_sim.car.runner import Car, Resolved, setup  # noqa: E402
from sbw4ws_sim.fmu.composite import composite_name  # noqa: E402

OUTPUT_STEP = 0.01

GRID = {"speed_kmh": "30:120:10", "mu": "0.3:1.2:0.1", "mode": "HoriuchiGuard"}


def bare_loop(runs: list[Resolved], car: Car) -> float:
    """Wall time of simulate_fmu over the resolved ``runs`` (the FMU extracted once)."""
    unzipdir = extract(str(car.where.dist / "SbwVehicle.fmu"))
    variables = car.composite.variables
    start = time.perf_counter()
    for run in runs:
        values = {composite_name(f"{c}.{p}", variables): v for c, group in run.explicit.items() for p, v in group.items()
                  if f"{c}.{p}" not in car.always}
        simulate_fmu(unzipdir, start_values=values, stop_time=run.stop, output_interval=OUTPUT_STEP,
                     output=[composite_name(n, variables) for n in car.record])
    return time.perf_counter() - start


def runner_loop(cases: list[Scenario], car: Car) -> float:
    """Wall time of the car alone over ``cases``: one instance, reset per case, the same
    records, no metrics, no storage, no Dask."""
    start = time.perf_counter()
    for case in cases:
        car.run(case)
    return time.perf_counter() - start


def timed_sweep(cases: list[Scenario], runner: str, **how: object) -> tuple[float, float]:
    """(wall time, steady seconds per case between the first and the last result)."""
    stamps: list[float] = []
    with tempfile.TemporaryDirectory() as out:
        start = time.perf_counter()
        result = sweep.run(cases, out, runner=runner, on_row=lambda row: stamps.append(time.perf_counter()), **how)
        wall = time.perf_counter() - start
    failed = [r for r in result.rows if r["status"] == "failed"]
    if failed:
        raise SystemExit(f"{len(failed)} cases failed, e.g. {failed[0]['reason']}")
    steady = (stamps[-1] - stamps[0]) / max(1, len(stamps) - 1)
    return wall, steady


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--workers", type=int, default=2)
    p.add_argument("--runner", choices=("composite", "five"), default="composite")
    p.add_argument("--cases", type=int, default=100, help="use the first N cases of the grid")
    a = p.parse_args()
    with Car(setup(backend="composite" if a.runner == "composite" else "fmus")) as car:
        cases = sweep.Grid.of(GRID, car.enums).cases()[: a.cases]
        runs = [car.resolve(c) for c in cases]
        n = len(cases)
        print(f"{n} lane changes ({a.runner} runner), {sum(r.stop for r in runs):.0f} s simulated in all")
        print(f"{'how':<28}{'wall [s]':>10}{'cases/s':>10}{'ms/case':>10}")
        rows = []
        if a.runner == "composite":
            bare = bare_loop(runs, car)
            rows.append(("bare simulate_fmu loop", bare, n / bare))
            alone = runner_loop(cases, car)
            rows.append(("case runner alone", alone, n / alone))
    serial, _ = timed_sweep(cases, a.runner, serial=True)
    rows.append(("sweep --serial", serial, n / serial))
    parallel, steady = timed_sweep(cases, a.runner, workers=a.workers)
    rows.append((f"sweep, {a.workers} workers (wall)", parallel, n / parallel))
    rows.append((f"sweep, {a.workers} workers (steady)", steady * n, 1 / steady))
    for name, wall, rate in rows:
        print(f"{name:<28}{wall:>10.2f}{rate:>10.1f}{1000 * wall / n:>10.1f}")
    print(f"scaling efficiency on {a.workers} workers: {(n / parallel) / (a.workers * n / serial):.0%} (wall), "
          f"{(1 / steady) / (a.workers * n / serial):.0%} (steady)")
    if a.runner == "composite":
        print(f"per-case overhead of the sweep against the bare loop: {1000 * (serial - bare) / n:+.1f} ms "
              f"({serial / bare:.2f}x the bare loop's time); against the case runner alone (metrics, journal, "
              f"bookkeeping): {1000 * (serial - alone) / n:+.1f} ms")


if __name__ == "__main__":
    main()
