"""Real-time factor of the whole car (five FMUs, 1 ms macro steps) for a 10 s ISO 3888-1
lane change at 60 km/h: as one FMU (dist/SbwVehicle.fmu under fmpy's simulate_fmu, outputs
every 10 ms; the best of three runs), from the .fmu file (unzipping and schema validation
included) and from its unzipped folder with the description read once; under the project's
master (sbw4ws_sim); and under fmpy's simulate_ssp on dist/SbwVehicle.ssp. Wall-clock and
process CPU time side by side: on a loaded machine the CPU time is the fairer figure.

    .venv/bin/python examples/benchmark_system.py [--seconds 10]
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path
from types import SimpleNamespace
from typing import Callable

REPO = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(REPO))

from fmpy import extract, read_model_description, simulate_fmu  # noqa: E402
from fmpy.ssp.simulation import simulate_ssp  # noqa: E402

from sbw4ws_sim.scenarios import Scenario, run  # noqa: E402


FMU = REPO / "dist" / "SbwVehicle.fmu"


def timed(action: Callable[[], object], repeat: int = 1) -> tuple[float, float]:
    """The best wall-clock and process CPU times [s] of `repeat` runs of `action`."""
    walls, cpus = [], []
    for _ in range(repeat):
        wall, cpu = time.perf_counter(), time.process_time()
        action()
        walls.append(time.perf_counter() - wall)
        cpus.append(time.process_time() - cpu)
    return min(walls), min(cpus)


def time_one_fmu(seconds: float) -> tuple[float, float]:
    return timed(lambda: simulate_fmu(str(FMU), stop_time=seconds, output_interval=0.01), repeat=3)


def time_one_fmu_unzipped(seconds: float) -> tuple[float, float]:
    folder = extract(str(FMU))
    md = read_model_description(str(FMU))
    return timed(lambda: simulate_fmu(folder, model_description=md, stop_time=seconds, output_interval=0.01), repeat=3)


def time_master(seconds: float) -> tuple[float, float]:
    return timed(lambda: run(Scenario(duration=seconds)))


def time_simulate_ssp(seconds: float) -> tuple[float, float]:
    parameters = [SimpleNamespace(name=f"{c}.{n}", value=v) for c, values in Scenario().parameters().items() for n, v in values.items()]
    return timed(lambda: simulate_ssp(str(REPO / "dist" / "SbwVehicle.ssp"), stop_time=seconds, step_size=1e-3,
                                      parameter_set=SimpleNamespace(parameters=parameters)))


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--seconds", type=float, default=10.0, help="simulated time [s]")
    a = parser.parse_args()
    print(f"whole car, {a.seconds:g} s lane change at 60 km/h, 1 ms macro steps")
    print(f"{'driver':<26}{'wall [s]':>10}{'real-time x':>13}{'cpu [s]':>10}{'real-time x':>13}")
    for name, measure in [("SbwVehicle.fmu", time_one_fmu), ("SbwVehicle.fmu, unzipped", time_one_fmu_unzipped),
                          ("sbw4ws_sim (five FMUs)", time_master), ("simulate_ssp (five FMUs)", time_simulate_ssp)]:
        wall, cpu = measure(a.seconds)
        print(f"{name:<26}{wall:>10.3f}{a.seconds / wall:>13.1f}{cpu:>10.3f}{a.seconds / cpu:>13.1f}")


if __name__ == "__main__":
    main()
