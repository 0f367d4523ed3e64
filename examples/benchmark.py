#!/usr/bin/env python3
"""Benchmark: Co-Simulation of SteerByWire.fmu with fmpy, 10 s of simulated time at 1 ms
macro steps (10 000 fmi2DoStep calls, one RK4 sub-step each at the default solver_step).

Two measurements per architecture, each repeated and reported as best / median wall time:

* ``simulate_fmu``: fmpy's high-level driver (input table, output recording every step);
  what a user scripting with fmpy sees.
* ``doStep loop``: a bare master loop on fmpy's FMU2Slave (set one input, doStep, get the
  outputs); closer to the cost of the FMU itself plus the ctypes call overhead.

The real-time factor is simulated time / wall time (> 1: faster than real time).
The whole script runs in a few seconds (well under 30 s).
"""

from __future__ import annotations

import argparse
import shutil
import statistics
import sys
import time
from collections.abc import Callable
from pathlib import Path

import numpy as np

REPO_ROOT = Path(__file__).resolve().parents[1]
DEFAULT_FMU = REPO_ROOT / "dist" / "SteerByWire.fmu"
ARCHITECTURES = {"Mechanical": 1, "SteerByWire": 2}
OUTPUTS = ["theta1", "omega1", "theta2", "omega2", "i1", "i2", "delta_f", "T_m1", "T_m2"]


def time_it(run: Callable[[], None], repeat: int) -> list[float]:
    """Wall times of ``repeat`` calls of ``run`` (after one untimed warm-up call)."""
    run()
    times = []
    for _ in range(repeat):
        start = time.perf_counter()
        run()
        times.append(time.perf_counter() - start)
    return times


def bench_simulate_fmu(fmu: Path, unzipped: str, architecture: int, stop: float, h: float) -> Callable[[], None]:
    from fmpy import simulate_fmu

    signal = np.array(
        [(0.0, 2.0, 0.0, 0.0, 0.0), (stop, 2.0, 0.0, 0.0, 0.0)],
        dtype=[("time", float), ("T_hum", float), ("u1", float), ("u2", float), ("T_ext", float)],
    )

    def run() -> None:
        result = simulate_fmu(
            unzipped,
            fmi_type="CoSimulation",
            start_values={"architecture": architecture},
            input=signal,
            stop_time=stop,
            output_interval=h,
            output=OUTPUTS,
        )
        assert len(result) == round(stop / h) + 1 and np.all(np.isfinite(result["theta1"]))

    return run


def bench_do_step(fmu: Path, unzipped: str, architecture: int, stop: float, h: float) -> Callable[[], None]:
    from fmpy import instantiate_fmu, read_model_description

    md = read_model_description(unzipped)
    vr = {v.name: v.valueReference for v in md.modelVariables}
    out_vrs = [vr[n] for n in OUTPUTS]
    n = int(round(stop / h))

    def run() -> None:
        slave = instantiate_fmu(unzipped, md, fmi_type="CoSimulation")
        try:
            slave.setInteger([vr["architecture"]], [architecture])
            slave.setupExperiment(startTime=0.0)
            slave.enterInitializationMode()
            slave.exitInitializationMode()
            t_hum = [vr["T_hum"]]
            for k in range(n):
                slave.setReal(t_hum, [2.0])
                slave.doStep(k * h, h)
                values = slave.getReal(out_vrs)
            assert np.all(np.isfinite(values))
            slave.terminate()
        finally:
            slave.freeInstance()

    return run


def main(argv: list[str] | None = None) -> int:
    summary, details = __doc__.split("\n\n", 1)
    parser = argparse.ArgumentParser(
        description=summary, epilog=details, formatter_class=argparse.RawDescriptionHelpFormatter
    )
    parser.add_argument("--fmu", type=Path, default=DEFAULT_FMU, help="the FMU (default: dist/SteerByWire.fmu)")
    parser.add_argument("--stop-time", type=float, default=10.0, help="simulated time [s] (default: 10)")
    parser.add_argument("--step", type=float, default=1e-3, help="macro step [s] (default: 0.001)")
    parser.add_argument("--repeat", type=int, default=3, help="timed repetitions (default: 3)")
    args = parser.parse_args(argv)
    if not args.fmu.is_file():
        print(f"error: {args.fmu} not found; build it with `make fmus`", file=sys.stderr)
        return 1

    from fmpy import extract

    unzipped = extract(str(args.fmu))
    steps = int(round(args.stop_time / args.step))
    try:
        print(
            f"SteerByWire.fmu, Co-Simulation, {args.stop_time:g} s at {args.step * 1e3:g} ms macro steps "
            f"({steps} doStep calls), best / median of {args.repeat}"
        )
        header = f"{'architecture':<13}{'driver':<15}{'best [s]':>10}{'median [s]':>12}{'us/step':>10}{'real-time x':>13}"
        print(header)
        print("-" * len(header))
        for name, code in ARCHITECTURES.items():
            for driver, factory in (("simulate_fmu", bench_simulate_fmu), ("doStep loop", bench_do_step)):
                times = time_it(factory(args.fmu, unzipped, code, args.stop_time, args.step), args.repeat)
                best, median = min(times), statistics.median(times)
                print(
                    f"{name:<13}{driver:<15}{best:>10.3f}{median:>12.3f}"
                    f"{best / steps * 1e6:>10.1f}{args.stop_time / best:>13.1f}"
                )
    finally:
        shutil.rmtree(unzipped, ignore_errors=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
