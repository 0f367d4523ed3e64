"""Plots of a set of runs side by side (matplotlib, Agg backend)."""

from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from .scenarios import Result  # noqa: E402


def plot_comparison(results: list[Result], path: Path) -> None:
    """Trajectory, lateral acceleration, sideslip and yaw rate of each run."""
    fig, axes = plt.subplots(2, 2, figsize=(12, 8))
    for r in results:
        d = r.data
        label = r.scenario.mode
        axes[0, 0].plot(d["vehicle.x"], d["vehicle.y"], label=label)
        axes[0, 1].plot(d["time"], d["vehicle.ay"], label=label)
        axes[1, 0].plot(d["time"], np.degrees(d["vehicle.beta"]), label=label)
        axes[1, 1].plot(d["time"], np.degrees(d["vehicle.yaw_rate"]), label=label)
    titles = [("X [m]", "Y [m]", "trajectory"), ("time [s]", "ay [m/s2]", "lateral acceleration"),
              ("time [s]", "sideslip [deg]", "sideslip"), ("time [s]", "yaw rate [deg/s]", "yaw rate")]
    for ax, (xl, yl, title) in zip(axes.flat, titles):
        ax.set_xlabel(xl)
        ax.set_ylabel(yl)
        ax.set_title(title)
        ax.grid(True, alpha=0.3)
        ax.legend()
    s = results[0].scenario
    fig.suptitle(f"{s.maneuver} at {s.speed_kmh:g} km/h on {s.road}, {s.architecture}")
    fig.tight_layout()
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=110)
    plt.close(fig)
