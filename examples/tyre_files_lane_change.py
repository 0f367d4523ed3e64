"""The whole car (SbwVehicle.fmu) through the default ISO 3888-1 lane change at 60 km/h on dry
asphalt, once with the paper's tyre and once with each shipped tyre property file pair in
``vehicle.tyre_file_front``/``vehicle.tyre_file_rear``: prints the summary table of each run
and writes ``docs/figures/tyre_files_lane_change.png`` (path and lateral acceleration).

Run from the repository root after ``make fmus``: ``.venv/bin/python examples/tyre_files_lane_change.py``.
"""

from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt

from sbw4ws_sim.car.results import Result, table
from sbw4ws_sim.car.runner import run, setup
from sbw4ws_sim.car.scenarios import Scenario

#: label -> (front file, rear file), relative to the FMU's resources folder; "" keeps the paper tyre
TYRES: dict[str, tuple[str, str]] = {
    "paper tyre (tire_model)": ("", ""),
    "tyres/paper_front.tir + paper_rear.tir": ("tyres/paper_front.tir", "tyres/paper_rear.tir"),
}
MODES = ("FrontOnly", "HoriuchiGuard")
FIGURE = Path("docs/figures/tyre_files_lane_change.png")


def lane_change(mode: str, files: tuple[str, str]) -> Result:
    overrides = tuple(("vehicle", key, name) for key, name in zip(("tyre_file_front", "tyre_file_rear"), files) if name)
    return run(Scenario(mode=mode, overrides=overrides), setup())


def main() -> None:
    fig, (path_ax, ay_ax) = plt.subplots(2, 1, figsize=(8, 6.5))
    for mode in MODES:
        results = []
        for label, files in TYRES.items():
            result = lane_change(mode, files)
            results.append(result)
            d = result.data
            style = "-" if files[0] == "" else "--"
            path_ax.plot(d["vehicle.x"], d["vehicle.y"], style, label=f"{mode}, {label}")
            ay_ax.plot(d["time"], d["vehicle.ay"], style, label=f"{mode}, {label}")
        print(f"{mode}, tyres in row order: {'; '.join(TYRES)}")
        print(table(results))
    path_ax.set(xlabel="X [m]", ylabel="Y [m]", title="ISO 3888-1 lane change, 60 km/h, dry asphalt: tyre files")
    ay_ax.set(xlabel="time [s]", ylabel="ay [m/s2]")
    for ax in (path_ax, ay_ax):
        ax.grid(True)
        ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(FIGURE, dpi=120)
    print(f"figure: {FIGURE}")


if __name__ == "__main__":
    main()
