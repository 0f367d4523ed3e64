"""The figure of a command's runs (matplotlib, Agg backend), one for the set of steering
systems that ran:

- the path of the centre of gravity on the course (ISO 3888-1 or ISO 3888-2: cones and lane
  edges), its lateral axis stretched by a stated factor so the paths can be told apart;
- one panel per gate (the three coned sections 1, 3 and 5 or 5–6 of
  :func:`sbw4ws_sim.car.course.lanes`) at true scale: each run's body outline at its closest
  approach to a cone line and the clearance in cm (:mod:`sbw4ws_sim.car.gates`); a gate the
  Driver reports missed (``driver.gate_missed``, when recorded) is marked;
- the body's response (lateral acceleration, sideslip, yaw rate, speed) and the steering
  chain (hand-wheel angle and the driver's torque, front and rear road-wheel angles, the
  4WS guard's activity) over time.

One legend for the figure, above the panels. A run whose every recorded signal equals an
earlier run's (:func:`sbw4ws_sim.car.results.twins`, as the command's table says) is named so
in the legend, e.g. "HoriuchiGuard (= Horiuchi)", and drawn dashed over it so both show;
curves that coincide in one panel only (within :data:`COINCIDE`) are dashed too and named
in that panel's title. The title names the road and the friction that ran.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.axes import Axes  # noqa: E402
from matplotlib.figure import Figure  # noqa: E402
from matplotlib.gridspec import SubplotSpec  # noqa: E402
from matplotlib.lines import Line2D  # noqa: E402
from matplotlib.typing import LineStyleType  # noqa: E402

from .course import CONE_SPACING, Lane, gates_of, lanes  # noqa: E402
from .gates import Approach, approaches, missed_gate, outline  # noqa: E402
from .results import Result, twins  # noqa: E402
from .scenarios import WHEELS  # noqa: E402

#: Relative distance (to the signal's range) below which two curves of a panel coincide.
COINCIDE = 1e-6
#: Figure size [in] and the share of its height each row of panels takes.
FIGSIZE = (15.0, 18.0)
ROWS = (1.15, 1.0, 1.0, 1.0, 1.0)
#: Space around the grid of panels [in]: left, right, top (title and legend), bottom. A
#: fixed layout: the panels are the same for every run, and a layout engine would double
#: the time the figure takes.
MARGINS = (0.95, 0.2, 0.85, 0.5)
DASHED: LineStyleType = (0.0, (4.0, 3.0))
#: Line width of the last run's curves and how much wider each run before it draws [pt].
THINNEST, WIDTH_STEP = 1.2, 0.6
CONE_COLOUR, EDGE_COLOUR, MISSED_COLOUR = "tab:orange", "0.6", "red"
#: A gate's stretches: approaches within GROUP body lengths share one, which reaches MARGIN
#: body lengths beyond them; a line of its text takes TEXT_LINE [in].
GROUP, MARGIN, TEXT_LINE = 1.2, 0.8, 0.16
#: How far beyond a lane's edges a gate panel shows the bodies at most [m].
REACH = 2.5


@dataclass(frozen=True)
class Panel:
    """One time plot: a title, the y label and the signal of a run to draw."""

    title: str
    ylabel: str
    signal: str
    scale: float = 1.0


@dataclass(frozen=True)
class Style:
    """How one run is drawn: its colour, line style, line width and legend label. Each run
    is drawn thinner than the one before, so curves that lie on each other all show."""

    colour: str
    dashed: bool
    label: str
    linewidth: float

    @property
    def linestyle(self) -> LineStyleType:
        return DASHED if self.dashed else "-"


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


def styles(results: list[Result]) -> list[Style]:
    """A colour per run; a run equal to an earlier one is dashed and says so."""
    same = twins(results)
    out = []
    for i, r in enumerate(results):
        twin = same.get(i)
        label = r.scenario.mode if twin is None else f"{r.scenario.mode} (= {results[twin].scenario.mode})"
        out.append(Style(f"C{i % 10}", twin is not None, label, THINNEST + WIDTH_STEP * max(len(results) - 1 - i, 0)))
    return out


def _number(value: float) -> str:
    return f"{value:.3g}"


def friction(result: Result) -> str:
    """The road and the friction the run used: the four wheels' start values (from the
    run's parameters, else its values) and the change of the scenario, e.g.
    ``dry_asphalt (mu 0.675), mu 0.2 from 2 s``."""
    given = result.parameters.get("vehicle", {})
    mu = [float(given.get(f"mu_{w}", result.values.get(f"vehicle.mu_{w}", math.nan))) for w in WHEELS]
    if all(m == mu[0] for m in mu):
        start = f"mu {_number(mu[0])}"
    else:
        start = "mu " + ", ".join(f"{w} {_number(m)}" for w, m in zip(WHEELS, mu))
    text = f"{result.scenario.road} ({start})"
    if result.scenario.mu_change is not None:
        at, new = result.scenario.mu_change
        text += f", mu {_number(new)} from {at:g} s"
    return text


def title(results: list[Result]) -> str:
    """The figure's title: manoeuvre, speed, road and friction, steering architecture."""
    r = results[0]
    s = r.scenario
    speed = 3.6 * float(r.values.get("driver.v_target", s.speed_kmh / 3.6))
    return f"{s.maneuver} at {speed:.3g} km/h on {friction(r)}, {s.architecture} ({r.backend})"


def _coincides(a: np.ndarray, b: np.ndarray) -> bool:
    if a.shape != b.shape:
        return False
    span = max(float(np.ptp(a)), float(np.ptp(b)), 1e-12)
    return bool(np.max(np.abs(a - b)) <= COINCIDE * span)


def _draw(ax: Axes, curves: list[tuple[np.ndarray, np.ndarray]], looks: list[Style], results: list[Result]) -> list[str]:
    """Draws a run's ``(x, y)`` curve each; a curve equal to an earlier one of this panel is
    dashed. Returns the coincidences of this panel that are not whole-run twins, as
    ``"B = A"``."""
    notes = []
    for i, ((x, y), look) in enumerate(zip(curves, looks)):
        same = [j for j, (_, other) in enumerate(curves[:i]) if _coincides(y, other)]
        ax.plot(x, y, color=look.colour, linestyle=DASHED if same else "-", linewidth=look.linewidth)
        if same and not look.dashed:
            notes.append(f"{results[i].scenario.mode} = {results[same[0]].scenario.mode}")
    return notes


def _cones(ax: Axes, lane: Lane) -> None:
    """A lane's two edges and their cones."""
    xs = np.arange(lane.x_start, lane.x_end + 1e-9, CONE_SPACING)
    for y in (lane.y_right, lane.y_left):
        ax.plot([lane.x_start, lane.x_end], [y, y], color=EDGE_COLOUR, linewidth=0.8)
        ax.plot(xs, np.full_like(xs, y), linestyle="none", marker="^", markersize=4, color=CONE_COLOUR)


def stretch_factor(x_span: float, y_span: float, box: tuple[float, float]) -> int:
    """The whole factor (at least 1) by which a ``box`` (width, height) [in] showing
    ``x_span`` by ``y_span`` [m] must stretch its lateral axis to be filled."""
    return max(1, math.floor((box[1] / y_span) / (box[0] / x_span)))


def _path(ax: Axes, results: list[Result], looks: list[Style], courses: list[Lane], names: list[str], box: tuple[float, float]) -> None:
    """The paths of the centre of gravity over the course, the lateral axis stretched."""
    for lane in courses:
        _cones(ax, lane)
    for r, look in zip(results, looks):
        ax.plot(r.data["vehicle.x"], r.data["vehicle.y"], color=look.colour, linestyle=look.linestyle, linewidth=look.linewidth)
    x = np.concatenate([r.data["vehicle.x"] for r in results] + [[lane.x_start, lane.x_end] for lane in courses])
    y = np.concatenate([r.data["vehicle.y"] for r in results] + [[lane.y_right, lane.y_left] for lane in courses])
    x, y = x[np.isfinite(x)], y[np.isfinite(y)]
    low, high = float(np.min(y)) - 0.6, float(np.max(y)) + 0.9
    for name, lane in zip(names, courses):
        ax.text(0.5 * (lane.x_start + lane.x_end), lane.y_left + 0.25, f"gate {name}", ha="center", va="bottom", fontsize=8)
    k = stretch_factor(float(np.ptp(x)) + 4.0, high - low, box)
    ax.set_xlim(float(np.min(x)) - 2.0, float(np.max(x)) + 2.0)
    ax.update_datalim([(float(np.min(x)), low), (float(np.max(x)), high)])
    ax.set_aspect(k, adjustable="datalim")  # the Y range grows to fill the box
    stretched = "true scale" if k == 1 else f"lateral scale ×{k}"
    ax.set(xlabel="X [m]", ylabel=f"Y of the centre of gravity [m]\n({stretched})")


@dataclass(frozen=True)
class Window:
    """A stretch of a gate drawn at true scale [m], and the runs (indices) whose closest
    approach lies in it."""

    x0: float
    x1: float
    runs: tuple[int, ...]


def windows(found: list[tuple[int, float]], lane: Lane, length: float) -> list[Window]:
    """Groups the runs' closest approaches ``(run, X)`` into stretches of the gate drawn side
    by side: an approach within :data:`GROUP` body lengths of a stretch's first joins it.
    No approach: the whole gate."""
    if not found:
        return [Window(lane.x_start - 0.5 * length, lane.x_end + 0.5 * length, ())]
    groups: list[list[tuple[int, float]]] = []
    for run, x in sorted(found, key=lambda item: item[1]):
        if groups and x - groups[-1][0][1] <= GROUP * length:
            groups[-1].append((run, x))
        else:
            groups.append([(run, x)])
    return [Window(g[0][1] - MARGIN * length, g[-1][1] + MARGIN * length, tuple(sorted(run for run, _ in g))) for g in groups]


def _body(ax: Axes, result: Result, at: Approach, look: Style, lane: Lane) -> None:
    """The body outline at the closest approach, and its gap to the cone line."""
    length, width = float(result.values["driver.vehicle_length"]), float(result.values["driver.vehicle_width"])
    cx, cy = outline(np.array([at.x]), np.array([at.y]), np.array([at.psi]), length, width)
    ax.fill(cx[0], cy[0], facecolor=look.colour, alpha=0.12, edgecolor=look.colour, linestyle=look.linestyle, linewidth=0.6 * look.linewidth)
    line = lane.y_left if at.side == "left" else lane.y_right
    ax.plot([at.point[0]] * 2, [at.point[1], line], color=look.colour, linewidth=2.0, marker="_", markersize=5)


def gate_text(result: Result, at: Approach | None, section: int) -> tuple[str, bool]:
    """What a gate panel says of one run (its clearance in cm, or that the gate was missed
    or not reached), and whether that is a failure."""
    mode = result.scenario.mode
    if missed_gate(result.data) == section:
        return f"{mode}: gate missed", True
    if at is None:
        return f"{mode}: not reached", False
    cm = 100.0 * at.clearance
    if at.clearance < 0.0:
        return f"{mode}: {cm:.0f} cm ({at.side}, over)", True
    return f"{mode}: {cm:.0f} cm ({at.side})", False


def _gate_span(lane: Lane, results: list[Result], near: list[Approach | None]) -> tuple[float, float]:
    """The Y range a gate panel shows [m]: the lane and the bodies drawn in it, at most
    :data:`REACH` beyond the lane (a body farther off is out of view, its text says where)."""
    low, high = lane.y_right - 0.6, lane.y_left + 0.3
    for r, at in zip(results, near):
        if at is not None:
            _, cy = outline(np.array([at.x]), np.array([at.y]), np.array([at.psi]),
                            float(r.values["driver.vehicle_length"]), float(r.values["driver.vehicle_width"]))
            low = min(low, max(float(np.min(cy)) - 0.3, lane.y_right - REACH))
            high = max(high, min(float(np.max(cy)) + 0.3, lane.y_left + REACH))
    return low, high


def _gate(fig: Figure, cell: SubplotSpec, gate: tuple[int, str], lane: Lane, results: list[Result], looks: list[Style],
          near: list[Approach | None], box: tuple[float, float]) -> list[Axes]:
    """One gate (its section and name) at true scale: its cones, every run's body at its
    closest approach with the clearance, stretches of the gate side by side when the
    approaches lie apart."""
    section, name = gate
    length = max(float(r.values["driver.vehicle_length"]) for r in results)
    parts = windows([(i, at.x) for i, at in enumerate(near) if at is not None], lane, length)
    texts = [gate_text(r, at, section) for r, at in zip(results, near)]
    listed = [tuple(i for i, at in enumerate(near) if at is None) + w.runs if k == 0 else w.runs for k, w in enumerate(parts)]
    lines = max(len(runs) for runs in listed)
    low, high = _gate_span(lane, results, near)
    # in per m: the box fills the cell's width, or its height with the text's lines on top
    scale = min(box[0] / sum(w.x1 - w.x0 for w in parts), (box[1] - lines * TEXT_LINE) / (high - low))
    top = high + lines * TEXT_LINE / scale
    grid = cell.subgridspec(1, len(parts), width_ratios=[w.x1 - w.x0 for w in parts], wspace=0.05)
    axes: list[Axes] = []
    missed = any(missed_gate(r.data) == section for r in results)
    for k, (w, runs) in enumerate(zip(parts, listed)):
        ax = fig.add_subplot(grid[0, k], sharey=axes[0] if axes else None)
        ax.set_label(f"gate {name}")
        _cones(ax, lane)
        for r, look in zip(results, looks):
            x = r.data["vehicle.x"]
            keep = (x >= w.x0) & (x <= w.x1)
            ax.plot(x[keep], r.data["vehicle.y"][keep], color=look.colour, linestyle=look.linestyle, linewidth=0.5 * look.linewidth, alpha=0.8)
        for i in w.runs:
            at = near[i]
            if at is not None:
                _body(ax, results[i], at, looks[i], lane)
        for j, i in enumerate(runs):
            text, bad = texts[i]
            ax.annotate(text, xy=(0.0, 1.0), xycoords="axes fraction", xytext=(3, -3 - 11 * j), textcoords="offset points",
                        ha="left", va="top", fontsize=7.5, color=MISSED_COLOUR if bad else looks[i].colour,
                        fontweight="bold" if bad else "normal", annotation_clip=False)
        if missed:
            for spine in ax.spines.values():
                spine.set(color=MISSED_COLOUR, linewidth=2.0)
        ax.set_xlim(w.x0, w.x1)
        ax.set_aspect("equal", adjustable="box")
        ax.tick_params(labelsize=7)
        if k:
            ax.tick_params(labelleft=False)
        ax.grid(True, alpha=0.3)
        axes.append(ax)
    axes[0].set_ylim(low, top)
    axes[0].set_ylabel("Y [m]")
    gap = f" ({len(parts)} stretches)" if len(parts) > 1 else ""
    axes[0].set_title(f"gate {name}: {lane.y_left - lane.y_right:.2f} m wide, true scale{gap};\nbody at its closest approach, clearance to the cone line",
                      loc="left", fontsize=9.5)
    return axes


def _legend(ax: Axes, looks: list[Style], course: bool) -> None:
    """One legend for the figure, above the path's axes (off the path)."""
    handles = [Line2D([], [], color=s.colour, linestyle=s.linestyle, linewidth=s.linewidth, label=s.label) for s in looks]
    if course:
        handles += [
            Line2D([], [], color=EDGE_COLOUR, linewidth=0.8, label="lane edges"),
            Line2D([], [], color=CONE_COLOUR, linestyle="none", marker="^", markersize=4, label="cones"),
        ]
    ax.legend(handles=handles, loc="lower center", bbox_to_anchor=(0.5, 1.0), ncol=len(handles), fontsize=9, frameon=False)


def figure(results: list[Result]) -> Figure:
    """The figure of ``results`` (runs of one scenario in several modes)."""
    looks = styles(results)
    course = results[0].scenario.is_course
    rows = ROWS if course else ROWS[:1] + ROWS[2:]
    size = (FIGSIZE[0], FIGSIZE[1] * sum(rows) / sum(ROWS))
    fig = plt.figure(figsize=size)
    left, right, top, bottom = MARGINS
    grid = fig.add_gridspec(len(rows), 3, height_ratios=list(rows), left=left / size[0], right=1 - right / size[0],
                            top=1 - top / size[1], bottom=bottom / size[1], hspace=0.42, wspace=0.22)
    path = fig.add_subplot(grid[0, :])
    maneuver = results[0].scenario.maneuver
    courses = lanes(results[0].values, maneuver) if course else []
    named = gates_of(maneuver) if course else ()
    _path(path, results, looks, courses, [name for _, name in named], _inches(fig, grid[0, :]))
    path.grid(True, alpha=0.3)
    first = 1
    if course:
        near = [approaches(r.data, r.values, maneuver) for r in results]
        for n, (gate, lane) in enumerate(zip(named, courses)):
            _gate(fig, grid[1, n], gate, lane, results, looks, [runs[n] for runs in near], _inches(fig, grid[1, n]))
        first = 2
    axes = [fig.add_subplot(grid[first + i // 3, i % 3]) for i in range(3 * (len(rows) - first))]
    for ax, panel in zip(axes, _PANELS):
        notes = _draw(ax, [(r.data["time"], panel.scale * r.data[panel.signal]) for r in results], looks, results)
        ax.set(xlabel="time [s]", ylabel=panel.ylabel, title=_with_notes(panel.title, notes))
    guard = axes[len(_PANELS)]
    cut = [(r.data["time"], np.sum([r.data[g] for g in _GUARDS], axis=0)) for r in results]
    notes = _draw(guard, cut, looks, results)
    guard.set(xlabel="time [s]", ylabel="wheels cut", title=_with_notes("4WS saturation guard: wheels cut back", notes))
    for ax in axes[len(_PANELS) + 1 :]:
        ax.set_axis_off()
    for ax in axes:
        ax.grid(True, alpha=0.3)
    _legend(path, looks, course)
    fig.suptitle(title(results))
    return fig


def _inches(fig: Figure, cell: SubplotSpec) -> tuple[float, float]:
    """Width and height of a cell of the figure's grid [in]."""
    box = cell.get_position(fig)
    width, height = fig.get_size_inches()
    return float(box.width * width), float(box.height * height)


def _with_notes(text: str, notes: list[str]) -> str:
    return f"{text}\n(dashed: {', '.join(notes)})" if notes else text


def plot_runs(results: list[Result], path: Path) -> None:
    """Writes the figure of ``results`` (runs of one scenario in several modes) to
    ``path`` (PNG)."""
    fig = figure(results)
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=100, format="png")
    plt.close(fig)
