#!/usr/bin/env python3
"""The car's yaw/sideslip eigenvalues versus speed, from Vehicle4WS.fmu's own directional
derivatives (``sbw4ws_sim.analysis.linearize_vehicle``): 2WS against Horiuchi's 4WS (the
FourWsController's law closed as a state feedback), beside the bicycle model's analytic
eigenvalues (``sbw4ws_sim.analysis.bicycle``), straight running at 10-50 m/s.

The car is linearized twice: with its XML parameters (aligning moments, rolling resistance
and drag on) and in the bicycle model's linear range (those three off), so the figure shows
what the bicycle model leaves out.

Writes ``eigenvalues_vs_speed.png`` (real and imaginary parts, damping ratio and natural
frequency against speed) and ``eigenvalues_vs_speed.csv`` (one row per speed,
model and eigenvalue) and prints the table of docs/results.md §10.

Needs ``make fmus``. Usage: ``.venv/bin/python examples/linearize_car.py [--docs]``
"""

from __future__ import annotations

import argparse
import csv
import sys
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from sbw4ws_sim.analysis.linearize_vehicle import OperatingPoint, linearize_car  # noqa: E402
from sbw4ws_sim.errors import InputError, SimulationError  # noqa: E402
from sbw4ws_sim.paths import add_output_options, dist_dir, output_folders  # noqa: E402

NAME = "eigenvalues_vs_speed"
SPEEDS = tuple(float(v) for v in np.arange(10.0, 50.01, 2.5))
TABLE_SPEEDS = (10.0, 20.0, 30.0, 40.0, 50.0)
#: the bicycle model's linear range: no aligning moment, no rolling resistance, no drag
LINEAR_CAR = {"trail0": 0.0, "tyre_lat_stiffness": 1e12, "f_roll": 0.0, "Cd": 0.0}
#: (label, steering, parameters, source) of each curve; source "car" or "bicycle"
MODELS: tuple[tuple[str, str, dict[str, float], str], ...] = (
    ("car 2WS", "2WS", {}, "car"),
    ("car Horiuchi", "Horiuchi", {}, "car"),
    ("car 2WS, linear range", "2WS", LINEAR_CAR, "car"),
    ("bicycle 2WS", "2WS", {}, "bicycle"),
    ("bicycle Horiuchi", "Horiuchi", {}, "bicycle"),
)
STYLE = {
    "car 2WS": dict(color="C3", marker="o", linestyle="-"),
    "car Horiuchi": dict(color="C0", marker="o", linestyle="-"),
    "car 2WS, linear range": dict(color="C1", marker=".", linestyle=":"),
    "bicycle 2WS": dict(color="C3", marker="x", linestyle="--"),
    "bicycle Horiuchi": dict(color="C0", marker="x", linestyle="--"),
}


@dataclass(frozen=True)
class Row:
    speed: float
    model: str
    eigenvalues: tuple[complex, complex]


def eigen_pair(values: Sequence[complex]) -> tuple[complex, complex]:
    """The two yaw/sideslip eigenvalues, ``Im >= 0`` (or the slower) first."""
    a, b = sorted((complex(z) for z in values), key=lambda z: (-z.imag, -z.real))
    return a, b


def compute(fmu: Path, speeds: Sequence[float]) -> list[Row]:
    rows = []
    for v in speeds:
        for label, steering, parameters, source in MODELS:
            if source != "car":
                continue
            car = linearize_car(fmu, OperatingPoint(v, 0.0, steering), parameters=parameters)
            values = [m.eigenvalue for m in car.yaw_sideslip]
            if len(values) == 1:
                values.append(values[0].conjugate())
            rows.append(Row(v, label, eigen_pair(values)))
            if not parameters:
                rows.append(Row(v, f"bicycle {steering}", eigen_pair(car.bicycle_eigenvalues())))
    order = [label for label, *_ in MODELS]
    return sorted(rows, key=lambda r: (order.index(r.model), r.speed))


def damping(z: complex) -> float:
    return -z.real / abs(z)


def write_csv(rows: Sequence[Row], path: Path) -> None:
    with path.open("w", newline="") as f:
        out = csv.writer(f)
        out.writerow(["speed_mps", "model", "eigenvalue", "re_per_s", "im_rad_per_s", "natural_frequency_hz", "damping"])
        for r in rows:
            for k, z in enumerate(r.eigenvalues, start=1):
                out.writerow([f"{r.speed:g}", r.model, k, f"{z.real:.6f}", f"{z.imag:.6f}", f"{abs(z) / (2 * np.pi):.6f}", f"{damping(z):.6f}"])


def plot(rows: Sequence[Row], path: Path) -> None:
    fig, axes = plt.subplots(2, 2, figsize=(12, 8), sharex=True)
    (real, imag), (zeta, freq) = axes
    for label, *_ in MODELS:
        mine = [r for r in rows if r.model == label]
        speeds = np.array([r.speed for r in mine])
        pairs = np.array([r.eigenvalues for r in mine])
        style = STYLE[label]
        for k in range(2):
            name = label if k == 0 else None
            real.plot(speeds, pairs[:, k].real, label=name, markersize=4, **style)
            imag.plot(speeds, np.abs(pairs[:, k].imag), label=name, markersize=4, **style)
            zeta.plot(speeds, [damping(z) for z in pairs[:, k]], label=name, markersize=4, **style)
            freq.plot(speeds, np.abs(pairs[:, k]) / (2 * np.pi), label=name, markersize=4, **style)
    real.set_ylabel("Re λ [1/s]")
    real.set_title("real parts (decay rates)")
    imag.set_ylabel("|Im λ| [rad/s]")
    imag.set_title("imaginary part (0: two real eigenvalues)")
    zeta.set_ylabel("damping ratio [1]")
    zeta.set_title("damping ratio (1: two real eigenvalues)")
    freq.set_ylabel("|λ| / 2π [Hz]")
    freq.set_title("natural frequency (both, when real)")
    for ax in axes.flat:
        ax.grid(True, alpha=0.3)
    for ax in axes[1]:
        ax.set_xlabel("forward speed [m/s]")
    real.legend(fontsize=8)
    fig.suptitle("Yaw/sideslip eigenvalues of Vehicle4WS in straight running, from its directional derivatives")
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)


def table(rows: Sequence[Row], speeds: Sequence[float]) -> str:
    """The markdown table of docs/results.md §10."""
    lines = ["| V [m/s] | model | eigenvalues [1/s] | damping | f_n [Hz] |", "|---|---|---|---|---|"]
    for v in speeds:
        for r in rows:
            if r.speed != v:
                continue
            a, b = r.eigenvalues
            if a.imag > 0:
                values, zetas, freqs = f"{a.real:.3f} ± {a.imag:.3f}j", f"{damping(a):.3f}", f"{abs(a) / (2 * np.pi):.3f}"
            else:
                values = f"{a.real:.3f}, {b.real:.3f}"
                zetas, freqs = "1, 1", f"{abs(a) / (2 * np.pi):.3f}, {abs(b) / (2 * np.pi):.3f}"
            lines.append(f"| {v:g} | {r.model} | {values} | {zetas} | {freqs} |")
    return "\n".join(lines)


def main(argv: Sequence[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--dist", type=Path, default=None, help="folder of the FMUs (default: $SBW4WS_DIST, else the checkout's dist/)")
    parser.add_argument("--speeds", type=float, nargs="+", default=list(SPEEDS), metavar="M/S", help="forward speeds (default: 10 to 50 by 2.5)")
    add_output_options(parser, "linearize_car")
    args = parser.parse_args(argv)
    try:
        rows = compute(dist_dir(args.dist) / "Vehicle4WS.fmu", args.speeds)
    except (InputError, SimulationError) as e:
        print(f"linearize_car: {e}", file=sys.stderr)
        return 2
    figures, data = output_folders(args, "linearize_car")
    write_csv(rows, data / f"{NAME}.csv")
    plot(rows, figures / f"{NAME}.png")
    print(table(rows, [v for v in TABLE_SPEEDS if v in args.speeds]))
    print(f"wrote {figures / f'{NAME}.png'} and {data / f'{NAME}.csv'}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
