"""Real-time factor of the whole car (five FMUs, 1 ms macro steps) for a 10 s ISO 3888-1
lane change at 60 km/h: as one FMU (dist/SbwVehicle.fmu under fmpy's simulate_fmu, outputs
every 10 ms; the best of three runs), under the project's master (sbw4ws_sim) and under
fmpy's simulate_ssp on dist/SbwVehicle.ssp.

    .venv/bin/python examples/benchmark_system.py [--seconds 10]
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path
from types import SimpleNamespace

REPO = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(REPO))

from fmpy import simulate_fmu  # noqa: E402
from fmpy.ssp.simulation import simulate_ssp  # noqa: E402

from sbw4ws_sim.scenarios import Scenario, run  # noqa: E402


def time_one_fmu(seconds: float) -> float:
    walls = []
    for _ in range(3):
        start = time.perf_counter()
        simulate_fmu(str(REPO / "dist" / "SbwVehicle.fmu"), stop_time=seconds, output_interval=0.01)
        walls.append(time.perf_counter() - start)
    return min(walls)


def time_master(seconds: float) -> float:
    start = time.perf_counter()
    run(Scenario(duration=seconds))
    return time.perf_counter() - start


def time_simulate_ssp(seconds: float) -> float:
    parameters = [SimpleNamespace(name=f"{c}.{n}", value=v) for c, values in Scenario().parameters().items() for n, v in values.items()]
    start = time.perf_counter()
    simulate_ssp(str(REPO / "dist" / "SbwVehicle.ssp"), stop_time=seconds, step_size=1e-3,
                 parameter_set=SimpleNamespace(parameters=parameters))
    return time.perf_counter() - start


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--seconds", type=float, default=10.0, help="simulated time [s]")
    a = parser.parse_args()
    print(f"whole car, {a.seconds:g} s lane change at 60 km/h, 1 ms macro steps")
    print(f"{'driver':<14}{'wall [s]':>10}{'real-time x':>14}")
    for name, measure in [("SbwVehicle.fmu", time_one_fmu), ("sbw4ws_sim", time_master),
                          ("simulate_ssp", time_simulate_ssp)]:
        wall = measure(a.seconds)
        print(f"{name:<14}{wall:>10.2f}{a.seconds / wall:>14.2f}")


if __name__ == "__main__":
    main()
