"""The figure of a command's runs (matplotlib, Agg backend): the trajectory on the ISO
3888-1 course (cones and lane edges, equal axis scales), the body's response (lateral
acceleration, sideslip, yaw rate, speed), and the steering chain (hand-wheel angle and the
driver's torque, front and rear road-wheel angles, the 4WS guard's activity).

Curves that coincide (within :data:`COINCIDE`) are drawn dashed over each other and said
to coincide in the legend, so a missing colour is never mistaken for a missing run.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.axes import Axes  # noqa: E402

from .course import CONE_SPACING, lanes  # noqa: E402
from .results import Result  # noqa: E402

#: Relative distance (to the signal's range) below which two curves coincide.
COINCIDE = 1e-6


@dataclass(frozen=True)
class Panel:
    """One time plot: a title, the y label and the signal of a run to draw."""

    title: str
    ylabel: str
    signal: str
    scale: float = 1.0


_PANELS = [
    Panel("lateral acceleration", "ay [m/s²]", "vehicle.ay"),
    Panel("sideslip angle", "β [deg]", "vehicle.beta", float(np.degrees(1.0))),
    Panel("yaw rate", "r [deg/s]", "vehicle.yaw_rate", float(np.degrees(1.0))),
    Panel("hand-wheel angle", "θ1 [deg]", "sbw.theta1", float(np.degrees(1.0))),
    Panel("driver's hand-wheel torque", "T_hum [N·m]", "driver.T_hum"),
    Panel("speed", "vx [km/h]", "vehicle.vx", 3.6),
    Panel("front road-wheel angle (left)", "δ_fl [deg]", "fourws.delta_fl", float(np.degrees(1.0))),
    Panel("rear road-wheel angle (left)", "δ_rl [deg]", "fourws.delta_rl", float(np.degrees(1.0))),
]
_GUARDS = ["fourws.guard_fl", "fourws.guard_fr", "fourws.guard_rl", "fourws.guard_rr"]


def _coincides(a: np.ndarray, b: np.ndarray) -> bool:
    if a.shape != b.shape:
        return False
    span = max(float(np.ptp(a)), float(np.ptp(b)), 1e-12)
    return bool(np.max(np.abs(a - b)) <= COINCIDE * span)


def _draw(ax: Axes, curves: list[tuple[str, np.ndarray, np.ndarray]]) -> None:
    """Draws ``(label, x, y)`` curves; a curve equal to an earlier one is dashed and its
    label says which one it coincides with."""
    for i, (label, x, y) in enumerate(curves):
        same = [other for other, _, oy in curves[:i] if _coincides(y, oy)]
        if same:
            ax.plot(x, y, linestyle=(0, (4, 3)), linewidth=1.6, label=f"{label} (coincides with {same[0]})")
        else:
            ax.plot(x, y, linewidth=1.2, label=label)


def _course(ax: Axes, result: Result) -> None:
    """Cones and lane edges of the ISO 3888-1 course the run's driver followed."""
    for n, lane in enumerate(lanes(result.values)):
        xs = np.arange(lane.x_start, lane.x_end + 1e-9, CONE_SPACING)
        for y in (lane.y_right, lane.y_left):
            ax.plot([lane.x_start, lane.x_end], [y, y], color="0.6", linewidth=0.8, label="lane edges" if n == 0 and y == lane.y_right else None)
            ax.plot(xs, np.full_like(xs, y), linestyle="none", marker="^", markersize=4, color="tab:orange", label="cones" if n == 0 and y == lane.y_right else None)


def plot_runs(results: list[Result], path: Path) -> None:
    """Writes the figure of ``results`` (runs of one scenario in several modes) to
    ``path`` (PNG)."""
    fig = plt.figure(figsize=(15, 13))
    grid = fig.add_gridspec(4, 3, height_ratios=[0.45, 1.0, 1.0, 1.0])
    trajectory = fig.add_subplot(grid[0, :])
    if results[0].scenario.is_course:
        _course(trajectory, results[0])
    _draw(trajectory, [(r.scenario.mode, r.data["vehicle.x"], r.data["vehicle.y"]) for r in results])
    y = np.concatenate([r.data["vehicle.y"] for r in results])
    centre = 0.5 * (float(np.min(y)) + float(np.max(y)))
    half = max(0.5 * float(np.ptp(y)) + 2.0, 6.0)
    trajectory.set_ylim(centre - half, centre + half)
    trajectory.set_aspect("equal", adjustable="box")
    trajectory.set(xlabel="X [m]", ylabel="Y [m]", title="trajectory of the centre of gravity (equal scales)")
    trajectory.legend(loc="upper left", fontsize=8)
    trajectory.grid(True, alpha=0.3)
    axes = [fig.add_subplot(grid[1 + i // 3, i % 3]) for i in range(9)]
    for ax, panel in zip(axes, _PANELS):
        _draw(ax, [(r.scenario.mode, r.data["time"], panel.scale * r.data[panel.signal]) for r in results])
        ax.set(xlabel="time [s]", ylabel=panel.ylabel, title=panel.title)
    guard = axes[len(_PANELS)]
    _draw(guard, [(r.scenario.mode, r.data["time"], np.sum([r.data[g] for g in _GUARDS], axis=0)) for r in results])
    guard.set(xlabel="time [s]", ylabel="wheels cut", title="4WS saturation guard: wheels cut back")
    for ax in axes:
        ax.grid(True, alpha=0.3)
        ax.legend(fontsize=7)
    s = results[0].scenario
    fig.suptitle(f"{s.maneuver} at {s.speed_kmh:g} km/h on {s.road}, {s.architecture} ({results[0].backend})")
    fig.tight_layout()
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=100, format="png")
    plt.close(fig)
