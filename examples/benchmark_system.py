"""Real-time factor of the whole car for a 10 s ISO 3888-1 lane change at 60 km/h, 1 ms
macro steps, measured side by side in one run: SbwVehicle.fmu natively (a Rust loop over
the exported functions, ``examples/whole_car_native.rs``), under fmpy's ``simulate_fmu``
with its defaults and under the project's master (sbw4ws_sim); the five FMUs under
sbw4ws_sim (one fmi2SetReal / fmi2DoStep / fmi2GetReal per component and step) and under
fmpy's ``simulate_ssp`` (the SSP's bound parameter set). Each figure is the median of
``--repeat`` runs, from the call to the result (unpacking the FMUs included), in wall time
and in the process's CPU time (on a shared machine the CPU time is what an idle machine's
wall time would be; when the two differ much, other processes were running).

Then where ``simulate_fmu("dist/SbwVehicle.fmu", output_interval=0.01)`` spends its time:
unpacking ``binaries/``, reading and validating the model description, the run from an
unpacked folder, and the same run with an FMU whose every function returns at once
(``NullSlave``): what fmpy itself costs for this interface, the floor no FMU can go below.

    .venv/bin/python examples/benchmark_system.py [--seconds 10] [--repeat 5]
"""

from __future__ import annotations

import argparse
import resource
import shutil
import statistics
import subprocess
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any

from fmpy import extract, simulate_fmu
from fmpy.fmi2 import FMU2Slave
from fmpy.model_description import ModelDescription, read_model_description
from fmpy.ssp.simulation import simulate_ssp
from fmpy.ssp.ssd import read_ssd

from sbw4ws_sim import Scenario, run, setup
from sbw4ws_sim.paths import CHECKOUT, dist_dir

#: The Rust loop over the exported functions, built like the shipped binaries (``make fmus``).
NATIVE = CHECKOUT / "target" / "fmu" / "examples" / "whole_car_native"
#: What simulate_fmu unpacks of an FMU (it reads modelDescription.xml from the archive).
UNPACKED = ("resources", "binaries/")


class NullSlave(FMU2Slave):
    """An FMU2Slave whose every FMI call returns fmi2OK at once without entering the
    library: fmpy's own work around the calls (argument arrays, the loop, the recorder)."""

    def _call(self, fname: str, *args: Any) -> int:
        return 0


def median_ms(measure: Callable[[], object], repeat: int) -> tuple[float, float]:
    """Median wall time and median CPU time of ``repeat`` calls [ms]."""
    walls, cpus = [], []
    for _ in range(repeat):
        start, cpu = time.perf_counter(), time.process_time()
        measure()
        walls.append(time.perf_counter() - start)
        cpus.append(time.process_time() - cpu)
    return statistics.median(walls) * 1e3, statistics.median(cpus) * 1e3


def native_ms(repeat: int) -> tuple[float, float] | None:
    """The Rust loop's own median wall time and its mean CPU time per run [ms] (the
    example runs once more to warm up), or None when the example is not built."""
    if not NATIVE.is_file():
        return None
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    out = subprocess.run([str(NATIVE), "--repeat", str(repeat)], capture_output=True, text=True, check=True).stdout
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    cpu = (after.ru_utime + after.ru_stime - before.ru_utime - before.ru_stime) / (repeat + 1)
    return float(out.split("median of")[1].split()[1]), cpu * 1e3


def row(name: str, seconds: float, wall: float, cpu: float) -> str:
    return f"{name:<44}{wall:>10.1f}{seconds * 1e3 / wall:>9.1f}{cpu:>10.1f}{seconds * 1e3 / cpu:>9.1f}"


def runners(seconds: float, dist: Path) -> dict[str, Callable[[], object]]:
    scenario = Scenario(duration=seconds)
    ssp = str(dist / "SbwVehicle.ssp")
    bound = read_ssd(ssp).system.parameterBindings[0].parameterValues[0]
    fmu = str(dist / "SbwVehicle.fmu")
    return {
        "simulate_fmu, SbwVehicle.fmu": lambda: simulate_fmu(fmu, stop_time=seconds, output_interval=0.01),
        "sbw4ws_sim, SbwVehicle.fmu": lambda: run(scenario, setup(dist, "composite")),
        "sbw4ws_sim, five FMUs": lambda: run(scenario, setup(dist, "fmus")),
        "simulate_ssp, five FMUs": lambda: simulate_ssp(ssp, stop_time=seconds, step_size=1e-3, parameter_set=bound),
    }  # fmt: skip


def null_run(folder: str, md: ModelDescription, seconds: float, output: list[str] | None) -> object:
    null = NullSlave(guid=md.guid, unzipDirectory=folder, modelIdentifier="SbwVehicle", instanceName="null")
    null.instantiate()
    return simulate_fmu(folder, model_description=md, fmu_instance=null, fmi_type="CoSimulation",
                        stop_time=seconds, output_interval=0.01, output=output)  # fmt: skip


def parts(seconds: float, dist: Path, folder: str) -> dict[str, Callable[[], object]]:
    """simulate_fmu's defaults taken apart, on the same file (``folder``: it unpacked)."""
    fmu = str(dist / "SbwVehicle.fmu")
    md = read_model_description(fmu)
    outputs = [v.name for v in md.modelVariables if v.causality == "output"]

    def unpack() -> None:
        shutil.rmtree(extract(fmu, include=lambda n: n.startswith(UNPACKED)))

    return {
        "unpack binaries/ (and remove them)": unpack,
        "read + validate modelDescription.xml": lambda: read_model_description(fmu, validate=True),
        "run from the unpacked folder": lambda: simulate_fmu(folder, model_description=md, stop_time=seconds,
                                                             output_interval=0.01),
        f"  fmpy alone (NullSlave), {len(outputs)} outputs": lambda: null_run(folder, md, seconds, None),
        "  fmpy alone (NullSlave), 1 output": lambda: null_run(folder, md, seconds, outputs[:1]),
    }  # fmt: skip


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--seconds", type=float, default=10.0, help="simulated time [s] (default 10)")
    parser.add_argument("--repeat", type=int, default=5, help="runs of each, the median counts (default 5)")
    parser.add_argument("--dist", type=Path, default=None, help="folder of the FMUs (default: $SBW4WS_DIST or dist/)")
    a = parser.parse_args(argv)
    dist = dist_dir(a.dist)
    print(f"whole car, {a.seconds:g} s lane change at 60 km/h, 1 ms macro steps, median of {a.repeat}")
    print(f"{'runner':<44}{'wall [ms]':>10}{'x real':>9}{'CPU [ms]':>10}{'x real':>9}")
    native = native_ms(a.repeat) if a.seconds == 10.0 else None
    if native is not None:
        print(row("natively (whole_car_native), SbwVehicle", a.seconds, *native))
    else:
        print(f"natively: not measured (needs --seconds 10 and {NATIVE.relative_to(CHECKOUT)}: make fmus)")
    for name, measure in runners(a.seconds, dist).items():
        print(row(name, a.seconds, *median_ms(measure, a.repeat)))
    print("simulate_fmu(SbwVehicle.fmu, output_interval=0.01), its parts:")
    folder = extract(str(dist / "SbwVehicle.fmu"))
    try:
        for name, measure in parts(a.seconds, dist, folder).items():
            wall, cpu = median_ms(measure, a.repeat)
            print(f"  {name:<42}{wall:>10.1f}{'':>9}{cpu:>10.1f}")
    finally:
        shutil.rmtree(folder, ignore_errors=True)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
