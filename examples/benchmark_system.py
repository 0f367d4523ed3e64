"""Real-time factor of the whole car for a 10 s ISO 3888-1 lane change at 60 km/h, 1 ms
macro steps, measured side by side in one run: the five FMUs under the project's master
(sbw4ws_sim, one fmi2SetReal / fmi2DoStep / fmi2GetReal per component and step),
SbwVehicle.fmu under sbw4ws_sim and under fmpy's simulate_fmu, and the five FMUs under
fmpy's simulate_ssp (the SSP's bound parameter set). Each figure is the best of
``--repeat`` runs, from the call to the result (unpacking the FMUs included).

    .venv/bin/python examples/benchmark_system.py [--seconds 10] [--repeat 3]
"""

from __future__ import annotations

import argparse
import time
from collections.abc import Callable
from pathlib import Path

from fmpy import simulate_fmu
from fmpy.ssp.simulation import simulate_ssp
from fmpy.ssp.ssd import read_ssd

from sbw4ws_sim import Scenario, run, setup
from sbw4ws_sim.paths import dist_dir


def measures(seconds: float, dist: Path) -> dict[str, Callable[[], object]]:
    scenario = Scenario(duration=seconds)
    ssp = str(dist / "SbwVehicle.ssp")
    bound = read_ssd(ssp).system.parameterBindings[0].parameterValues[0]
    starts = {f"driver.{n}": v for n, v in scenario.parameters()["driver"].items()}
    return {
        "sbw4ws_sim, five FMUs": lambda: run(scenario, setup(dist, "fmus")),
        "sbw4ws_sim, SbwVehicle.fmu": lambda: run(scenario, setup(dist, "composite")),
        "simulate_fmu, SbwVehicle.fmu": lambda: simulate_fmu(str(dist / "SbwVehicle.fmu"), start_values=starts,
                                                             stop_time=seconds, output_interval=0.01),
        "simulate_ssp, five FMUs": lambda: simulate_ssp(ssp, stop_time=seconds, step_size=1e-3, parameter_set=bound),
    }  # fmt: skip


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--seconds", type=float, default=10.0, help="simulated time [s] (default 10)")
    parser.add_argument("--repeat", type=int, default=3, help="runs of each, the best counts (default 3)")
    parser.add_argument("--dist", type=Path, default=None, help="folder of the FMUs (default: $SBW4WS_DIST or dist/)")
    a = parser.parse_args(argv)
    print(f"whole car, {a.seconds:g} s lane change at 60 km/h, 1 ms macro steps, best of {a.repeat}")
    print(f"{'runner':<30}{'wall [s]':>10}{'real-time x':>14}")
    for name, measure in measures(a.seconds, dist_dir(a.dist)).items():
        walls = []
        for _ in range(a.repeat):
            start = time.perf_counter()
            measure()
            walls.append(time.perf_counter() - start)
        wall = min(walls)
        print(f"{name:<30}{wall:>10.3f}{a.seconds / wall:>14.1f}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
