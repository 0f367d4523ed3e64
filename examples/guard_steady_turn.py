#!/usr/bin/env python3
"""The saturation guard in a steady turn: ISO 4138 constant radius (40 m) for Horiuchi and
HoriuchiGuard on dry and wet asphalt (Table 4.3 mid values, mu 0.675 and 0.525), at speeds
up to the limit, through the five-FMU master (``sbw4ws_sim``, steer-by-wire with LQG, the
Driver's closed-loop circle).

Measured over the last 5 s of each 15 s run: the mean sideslip, the peak-to-peak of ``beta``
and ``ay`` (a limit cycle shows as a peak-to-peak far above the solver's noise), and the
number of times a wheel's guard switched on. Writes ``docs/data/four_ws_steady_turn.csv``
and ``docs/figures/four_ws_steady_turn.png``.

Needs ``make fmus``. Usage: ``.venv/bin/python examples/guard_steady_turn.py``
"""

from __future__ import annotations

import csv
import sys
from multiprocessing import Pool
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

REPO = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(REPO))
from sbw4ws_sim.car.runner import run  # noqa: E402
from sbw4ws_sim.car.scenarios import WHEELS, Scenario  # noqa: E402

SPEEDS = {"dry_asphalt": (30.0, 40.0, 50.0, 55.0, 58.0), "wet_asphalt": (30.0, 40.0, 45.0, 50.0)}
MODES = ("Horiuchi", "HoriuchiGuard")
DURATION = 15.0  # s
WINDOW = 5.0  # s: the steady window at the end


def steady_turn(road: str, speed_kmh: float, mode: str, duration: float = DURATION) -> dict[str, float | str]:
    """One constant-radius run and its steady-window measures."""
    data = run(Scenario(maneuver="ConstantRadius", speed_kmh=speed_kmh, road=road, mode=mode, duration=duration)).data
    last = data["time"] >= data["time"][-1] - WINDOW
    onsets = sum(int(np.count_nonzero(np.diff(data[f"fourws.guard_{w}"][last].astype(int)) > 0)) for w in WHEELS)
    return {
        "road": road,
        "speed [km/h]": speed_kmh,
        "mode": mode,
        "beta [deg]": float(np.degrees(np.mean(data["vehicle.beta"][last]))),
        "beta p-p [deg]": float(np.degrees(np.ptp(data["vehicle.beta"][last]))),
        "ay [m/s2]": float(np.mean(data["vehicle.ay"][last])),
        "ay p-p [m/s2]": float(np.ptp(data["vehicle.ay"][last])),
        "guard onsets": float(onsets),
        "guarded wheels": float(sum(bool(data[f"fourws.guard_{w}"][-1]) for w in WHEELS)),
        "path error [m]": float(np.max(np.abs(data["driver.lateral_error"][last]))),
    }


def _job(args: tuple[str, float, str]) -> dict[str, float | str]:
    return steady_turn(*args)


def main() -> None:
    jobs = [(road, v, mode) for road, speeds in SPEEDS.items() for v in speeds for mode in MODES]
    with Pool(2) as pool:
        rows = pool.map(_job, jobs)
    out = REPO / "docs" / "data" / "four_ws_steady_turn.csv"
    with out.open("w", newline="") as f:
        writer = csv.DictWriter(f, fieldnames=list(rows[0]))
        writer.writeheader()
        for row in rows:
            writer.writerow({k: (f"{v:.4f}" if isinstance(v, float) else v) for k, v in row.items()})
    fig, axes = plt.subplots(1, 2, figsize=(10, 4))
    for road, style in (("dry_asphalt", "-"), ("wet_asphalt", "--")):
        for mode, color in (("Horiuchi", "C0"), ("HoriuchiGuard", "C2")):
            sel = [r for r in rows if r["road"] == road and r["mode"] == mode]
            v = [r["speed [km/h]"] for r in sel]
            axes[0].plot(v, [r["beta [deg]"] for r in sel], style, color=color, marker="o", label=f"{mode}, {road}")
            axes[1].plot(v, [r["ay p-p [m/s2]"] for r in sel], style, color=color, marker="o", label=f"{mode}, {road}")
    axes[0].set(xlabel="speed [km/h]", ylabel="steady sideslip [deg]", title="40 m circle: mean beta, last 5 s")
    axes[1].set(xlabel="speed [km/h]", ylabel="ay peak-to-peak [m/s²]", title="limit cycle measure: p-p of ay, last 5 s")
    for ax in axes:
        ax.grid(True)
        ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(REPO / "docs" / "figures" / "four_ws_steady_turn.png", dpi=120)
    for row in rows:
        print(", ".join(f"{k} {v:.3f}" if isinstance(v, float) else f"{v}" for k, v in row.items()))


if __name__ == "__main__":
    main()
