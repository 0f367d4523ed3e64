#!/usr/bin/env python3
"""First example: a hand-wheel torque step on SteerByWire.fmu, both architectures.

The driver applies a 2 N.m torque step to the hand wheel at t = 0.1 s; the road side is
held by its centring stiffness K2 (no vehicle attached, T_ext = 0). The FMU is run as a
Co-Simulation slave with fmpy, stepped by a small master loop at 1 ms:

* ``Mechanical``: the steering column joins the hand wheel and the road-wheel actuator;
  the motors are idle (u1 = u2 = 0). Steady state: theta2 = T / K2,
  theta1 - theta2 = T / K_col.
* ``SteerByWire``: no column. Left alone (``--controller open-loop``) the hand wheel just
  spins up against the feedback motor's back-EMF and the road wheels never move. With the
  default ``--controller virtual-column`` the master computes the torque a column of
  stiffness K_col and damping B_col would transmit, T_col = K_col (theta1 - theta2) +
  B_col (omega1 - omega2), and commands the two DC motors with it (voltage
  u = R T / Kt + Ke omega, so the motor torque is ~T once the current has settled):
  u1 makes the feedback motor pull the hand wheel back by T_col, u2 makes the road-wheel
  motor push the actuator by T_col. It reproduces the mechanical reference, delayed by the
  1 ms sample and the motors' electrical time constant L / R. This stands in for the
  project's LqgController FMU, which does the job properly.

Writes ``<out>/steer_by_wire_step.csv`` (long format: one row per architecture and time)
and ``<out>/steer_by_wire_step.png``, and prints the final values.
"""

from __future__ import annotations

import argparse
import csv
import shutil
import sys
from dataclasses import dataclass
from pathlib import Path

import numpy as np

REPO_ROOT = Path(__file__).resolve().parents[1]
DEFAULT_FMU = REPO_ROOT / "dist" / "SteerByWire.fmu"

ARCHITECTURES: dict[str, int] = {"Mechanical": 1, "SteerByWire": 2}
COLUMNS = ("theta1", "omega1", "theta2", "omega2", "delta_f", "T_m1", "T_m2")
STEP_TIME = 0.1  # s
MACRO_STEP = 1e-3  # s


@dataclass
class Run:
    """One simulated architecture: time, the FMU outputs and the applied voltages."""

    architecture: str
    time: np.ndarray
    outputs: dict[str, np.ndarray]
    u1: np.ndarray
    u2: np.ndarray


def simulate(
    fmu_path: Path,
    architecture: str,
    torque: float,
    stop_time: float,
    controller: str,
) -> Run:
    """Runs SteerByWire.fmu as a Co-Simulation slave through fmpy."""
    from fmpy import extract, instantiate_fmu, read_model_description

    md = read_model_description(str(fmu_path))
    vr = {v.name: v.valueReference for v in md.modelVariables}
    p = {v.name: float(v.start) for v in md.modelVariables if v.causality == "parameter"}
    unzipped = extract(str(fmu_path))
    fmu = instantiate_fmu(unzipped, md, fmi_type="CoSimulation")
    try:
        fmu.setInteger([vr["architecture"]], [ARCHITECTURES[architecture]])
        fmu.setupExperiment(startTime=0.0)
        fmu.enterInitializationMode()
        fmu.exitInitializationMode()

        n = int(round(stop_time / MACRO_STEP))
        time = np.arange(n + 1) * MACRO_STEP
        out = np.zeros((n + 1, len(COLUMNS)))
        u = np.zeros((n + 1, 2))
        out_vrs = [vr[c] for c in COLUMNS]
        in_vrs = [vr["T_hum"], vr["u1"], vr["u2"]]
        out[0] = fmu.getReal(out_vrs)
        virtual_column = architecture == "SteerByWire" and controller == "virtual-column"
        for k in range(n):
            theta1, omega1, theta2, omega2 = out[k, :4]
            t_hum = torque if time[k] >= STEP_TIME - 1e-12 else 0.0
            u1 = u2 = 0.0
            if virtual_column:
                t_col = p["K_col"] * (theta1 - theta2) + p["B_col"] * (omega1 - omega2)
                u1 = -t_col * p["R1"] / p["Kt1"] + p["Ke1"] * omega1
                u2 = t_col * p["R2"] / p["Kt2"] + p["Ke2"] * omega2
            u[k] = (u1, u2)
            fmu.setReal(in_vrs, [t_hum, u1, u2])
            fmu.doStep(time[k], MACRO_STEP)
            out[k + 1] = fmu.getReal(out_vrs)
        u[n] = u[n - 1]
        fmu.terminate()
    finally:
        fmu.freeInstance()
        shutil.rmtree(unzipped, ignore_errors=True)
    return Run(architecture, time, {c: out[:, i] for i, c in enumerate(COLUMNS)}, u[:, 0], u[:, 1])


def write_csv(runs: list[Run], path: Path) -> None:
    with path.open("w", newline="") as f:
        writer = csv.writer(f)
        writer.writerow(["architecture", "time", *COLUMNS, "u1", "u2"])
        for run in runs:
            for k, t in enumerate(run.time):
                values = [run.outputs[c][k] for c in COLUMNS] + [run.u1[k], run.u2[k]]
                writer.writerow([run.architecture, f"{t:.6g}", *(f"{v:.10g}" for v in values)])


def plot(runs: list[Run], path: Path, torque: float) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    deg = 180.0 / np.pi
    fig, axes = plt.subplots(3, 1, figsize=(8, 9), sharex=True, constrained_layout=True)
    # Mechanical wide and pale underneath, SteerByWire thin on top: where they coincide
    # (the virtual column) both stay visible.
    style = {
        "Mechanical": {"color": "tab:blue", "lw": 4.0, "alpha": 0.45},
        "SteerByWire": {"color": "tab:orange", "lw": 1.4, "alpha": 1.0},
    }
    for run in runs:
        s = style[run.architecture]
        a = run.architecture
        axes[0].plot(run.time, run.outputs["theta1"] * deg, **s, label=f"{a}: theta1 (hand wheel)")
        axes[0].plot(run.time, run.outputs["theta2"] * deg, **s, ls="--", label=f"{a}: theta2 (pinion)")
        axes[1].plot(run.time, run.outputs["delta_f"] * deg, **s, label=a)
        axes[2].plot(run.time, run.outputs["T_m1"], **s, label=f"{a}: T_m1 (feedback motor)")
        axes[2].plot(run.time, run.outputs["T_m2"], **s, ls="--", label=f"{a}: T_m2 (road-wheel motor)")
    axes[0].set_ylabel("angle [deg]")
    axes[0].set_title(f"SteerByWire.fmu: {torque:g} N.m hand-wheel torque step at t = {STEP_TIME:g} s")
    axes[1].set_ylabel("delta_f = theta2 / n [deg]")
    axes[2].set_ylabel("motor torque [N.m]")
    axes[2].set_xlabel("time [s]")
    for ax, where in zip(axes, ["lower right", "lower right", "center right"]):
        ax.grid(True, alpha=0.3)
        ax.legend(fontsize=8, loc=where)
    fig.savefig(path, dpi=110)
    plt.close(fig)


def print_table(runs: list[Run], fmu_path: Path, torque: float) -> None:
    from fmpy import read_model_description

    md = read_model_description(str(fmu_path))
    p = {v.name: float(v.start) for v in md.modelVariables if v.causality == "parameter"}
    deg = 180.0 / np.pi
    print(f"final values at t = {runs[0].time[-1]:g} s")
    header = f"{'architecture':<14}{'theta1 [deg]':>14}{'theta2 [deg]':>14}{'delta_f [deg]':>15}{'T_m1 [N.m]':>12}{'T_m2 [N.m]':>12}"
    print(header)
    print("-" * len(header))
    for run in runs:
        o = {c: run.outputs[c][-1] for c in COLUMNS}
        print(
            f"{run.architecture:<14}{o['theta1'] * deg:>14.4f}{o['theta2'] * deg:>14.4f}"
            f"{o['delta_f'] * deg:>15.5f}{o['T_m1']:>12.4f}{o['T_m2']:>12.4f}"
        )
    theta2 = torque / p["K2"]
    theta1 = theta2 + torque / p["K_col"]
    print(
        f"{'(steady, mech)':<14}{theta1 * deg:>14.4f}{theta2 * deg:>14.4f}{theta2 / p['n'] * deg:>15.5f}"
        f"{0.0:>12.4f}{0.0:>12.4f}   <- T/K2 + T/K_col, T/K2, T/(K2 n)"
    )


def main(argv: list[str] | None = None) -> int:
    summary, details = __doc__.split("\n\n", 1)
    parser = argparse.ArgumentParser(
        description=summary, epilog=details, formatter_class=argparse.RawDescriptionHelpFormatter
    )
    parser.add_argument("--out", type=Path, default=Path("out"), help="output directory (default: out)")
    parser.add_argument("--fmu", type=Path, default=DEFAULT_FMU, help=f"the FMU (default: {DEFAULT_FMU.relative_to(REPO_ROOT)})")
    parser.add_argument("--stop-time", type=float, default=3.0, help="simulated time [s] (default: 3)")
    parser.add_argument("--torque", type=float, default=2.0, help="hand-wheel torque step [N.m] (default: 2)")
    parser.add_argument(
        "--controller",
        choices=["virtual-column", "open-loop"],
        default="virtual-column",
        help="how the master drives u1, u2 in the SteerByWire run (default: virtual-column)",
    )
    args = parser.parse_args(argv)
    if not args.fmu.is_file():
        print(f"error: {args.fmu} not found; build it with `make fmus`", file=sys.stderr)
        return 1
    if args.stop_time <= STEP_TIME:
        parser.error(f"--stop-time must exceed the step time {STEP_TIME} s")

    runs = [simulate(args.fmu, a, args.torque, args.stop_time, args.controller) for a in ARCHITECTURES]
    args.out.mkdir(parents=True, exist_ok=True)
    csv_path = args.out / "steer_by_wire_step.csv"
    png_path = args.out / "steer_by_wire_step.png"
    write_csv(runs, csv_path)
    plot(runs, png_path, args.torque)
    print_table(runs, args.fmu, args.torque)
    print(f"wrote {csv_path} and {png_path}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
