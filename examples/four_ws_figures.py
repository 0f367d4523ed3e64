#!/usr/bin/env python3
"""Wideberg's figures 4-7 for FourWsController.fmu + Vehicle4WS.fmu: FrontOnly, Horiuchi and
HoriuchiGuard on one limit manoeuvre, and the table of the guard's change.

The manoeuvre (the same as ``tests/python/test_four_ws.py``): an FMVSS 126-style sine with
dwell on the front wheels — 0.7 Hz from 0.5 s, held for 500 ms at its second (negative)
peak, then the last quarter period — of amplitude 0.06 rad (3.4 deg at the road wheels),
at 20 m/s on mu = 0.5, speed held by a proportional controller with a feed-forward of the
straight-line resistances on all four wheels (``sbw4ws_sim.analysis.vehicle.SpeedHold``). Co-Simulation
at 1 ms through ``sbw4ws_sim/fmu/cosim.py`` (the car stepped first, then the controller).

Figures (docs/figures/):

- ``four_ws_lateral_acceleration.png`` — figure 4, lateral acceleration ``ay`` vs time;
- ``four_ws_trajectories.png`` — figure 5, the paths ``y(x)``;
- ``four_ws_lateral_velocity.png`` — figure 6, lateral velocity ``vy`` vs time;
- ``four_ws_yaw_vs_sideslip.png`` — figure 7, yaw rate vs sideslip ``beta``;
- ``four_ws_guard.png`` — what the guard does: the front command, the four angles of
  HoriuchiGuard and where each wheel's guard acts;
- ``four_ws_sweep.png`` — the guard's change of the peaks against Horiuchi over the
  amplitude (0.03-0.10 rad) at 20 and 25 m/s (``--no-sweep`` skips it, ~25 s).

CSV (docs/data/): ``four_ws_limit.csv`` (the three runs every 5 ms), ``four_ws_table.csv``
(peak sideslip, lateral velocity, yaw rate, lateral acceleration, the change against
Horiuchi, and FMVSS 126's yaw-rate ratios 1 s and 1.75 s after the steer ends),
``four_ws_sweep.csv``.

Needs ``make fmus``. Usage: ``.venv/bin/python examples/four_ws_figures.py [--no-sweep]``
"""

from __future__ import annotations

import argparse
import csv
import sys
import tempfile
from collections.abc import Sequence
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from fmpy import read_model_description  # noqa: E402

REPO = Path(__file__).resolve().parents[1]
from sbw4ws_sim.analysis.vehicle import WHEELS, Vehicle, speed_hold, unzip_fmu  # noqa: E402
from sbw4ws_sim.fmu.cosim import CoSim, Trace, open_stage, sine_with_dwell  # noqa: E402
from sbw4ws_sim.fmu.importer import Importer  # noqa: E402
from sbw4ws_sim.paths import add_output_options, output_folders  # noqa: E402

H = 1e-3
MODES = {"FrontOnly": 1, "Horiuchi": 2, "HoriuchiGuard": 3}
COLORS = {"FrontOnly": "C3", "Horiuchi": "C0", "HoriuchiGuard": "C2"}
V, MU, AMPLITUDE, T_END = 20.0, 0.5, 0.06, 5.0
SWEEP_SPEEDS = (20.0, 25.0)
SWEEP_AMPLITUDES = (0.03, 0.04, 0.05, 0.06, 0.07, 0.08, 0.10)
PEAKS = ("beta", "vy", "yaw_rate", "ay")

CONNECTIONS = {
    **{f"Fz_{w}": ("car", f"Fz_{w}") for w in WHEELS},
    **{f"Fy_{w}": ("car", f"Fy_{w}") for w in WHEELS},
    "vx": ("car", "vx"),
    "yaw_rate": ("car", "yaw_rate"),
}
RECORD = {
    "car": ["x", "y", "psi", "vx", "vy", "yaw_rate", "beta", "ay"],
    "ctl": [*[f"delta_{w}" for w in WHEELS], "delta_r_cmd", *[f"guard_{w}" for w in WHEELS]],
}


def open_vehicle_and_controller(folder: Path) -> tuple[Vehicle, Importer]:
    """Vehicle4WS and FourWsController of dist/, unzipped into ``folder``."""
    vehicle = Vehicle(unzip_fmu(REPO / "dist" / "Vehicle4WS.fmu", folder / "Vehicle4WS"))
    target = unzip_fmu(REPO / "dist" / "FourWsController.fmu", folder / "FourWsController")
    return vehicle, Importer(target, read_model_description(str(target)))


def run(vehicle: Vehicle, fws: Importer, mode: str, v: float, amplitude: float) -> Trace:
    car = open_stage(vehicle.importer, "car", {"vx0": v}, {f"delta_{w}": ("ctl", f"delta_{w}") for w in WHEELS})
    ctl = open_stage(fws, "ctl", {"mode": MODES[mode]}, CONNECTIONS)
    loop = CoSim([car, ctl], H)
    loop.initialize({"car": {f"mu_{w}": MU for w in WHEELS}, "ctl": {"mu": MU}})
    hold = speed_hold(vehicle, v)
    steer = sine_with_dwell(amplitude)

    def external(t: float) -> dict[str, dict[str, float]]:
        torque = hold.torque(car.inst.get("vx")[0])
        return {"car": {f"T_{w}": torque for w in WHEELS}, "ctl": {"delta_f": steer(t)}}

    trace = loop.run(T_END, RECORD, external)
    trace.data["delta_f"] = np.array([steer(t) for t in trace.t])
    vehicle.free(car.inst)
    fws.free(ctl.inst)
    return trace


#: FMVSS 126 timing of the manoeuvre: the steer changes sign at T_SIGN and completes at T_COS
T_SIGN = 0.5 + 0.5 / 0.7
T_COS = 0.5 + 1.0 / 0.7 + 0.5


def peaks(trace: Trace) -> dict[str, float]:
    return {k: float(np.max(np.abs(trace[f"car.{k}"]))) for k in PEAKS}


def yaw_ratios(trace: Trace) -> tuple[float, float]:
    """FMVSS 126's lateral-stability ratios: |yaw rate| 1.0 s and 1.75 s after the
    completion of the steer, over the yaw-rate peak after the steer changes sign
    (the standard's limits: 35 % and 20 %)."""
    r, t = trace["car.yaw_rate"], trace.t
    peak = float(np.max(np.abs(r[(t >= T_SIGN) & (t <= T_COS)])))
    at = lambda s: float(abs(np.interp(T_COS + s, t, r)))  # noqa: E731
    return at(1.0) / peak, at(1.75) / peak


def write_rows(path: Path, header: Sequence[str], rows: Sequence[Sequence[object]]) -> None:
    with path.open("w", newline="") as f:
        w = csv.writer(f)
        w.writerow(header)
        w.writerows(rows)


def time_plot(runs: dict[str, Trace], key: str, ylabel: str, title: str, out: Path) -> None:
    fig, ax = plt.subplots(figsize=(9, 4.8))
    for mode, tr in runs.items():
        ax.plot(tr.t, tr[key], color=COLORS[mode], lw=1.3, label=mode)
    ax.set_xlabel("time [s]")
    ax.set_ylabel(ylabel)
    ax.set_title(title)
    ax.grid(alpha=0.3)
    ax.legend()
    fig.tight_layout()
    fig.savefig(out, dpi=110)
    plt.close(fig)


SUBTITLE = f"sine with dwell 0.7 Hz, {AMPLITUDE} rad front, {V:.0f} m/s, mu = {MU}"


def figures(runs: dict[str, Trace], out: Path) -> None:
    time_plot(
        runs,
        "car.ay",
        "lateral acceleration ay [m/s²]",
        f"Figure 4: lateral acceleration ({SUBTITLE})",
        out / "four_ws_lateral_acceleration.png",
    )
    time_plot(
        runs,
        "car.vy",
        "lateral velocity vy [m/s]",
        f"Figure 6: lateral velocity ({SUBTITLE})",
        out / "four_ws_lateral_velocity.png",
    )

    fig, ax = plt.subplots(figsize=(10, 4.8))
    for mode, tr in runs.items():
        ax.plot(tr["car.x"], tr["car.y"], color=COLORS[mode], lw=1.3, label=mode)
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.set_title(f"Figure 5: trajectories of the control laws ({SUBTITLE})")
    ax.grid(alpha=0.3)
    ax.legend()
    fig.tight_layout()
    fig.savefig(out / "four_ws_trajectories.png", dpi=110)
    plt.close(fig)

    fig, ax = plt.subplots(figsize=(7.5, 6))
    for mode, tr in runs.items():
        ax.plot(tr["car.beta"], tr["car.yaw_rate"], color=COLORS[mode], lw=1.3, label=mode)
    ax.set_xlabel("sideslip beta [rad]")
    ax.set_ylabel("yaw rate r [rad/s]")
    ax.set_title(f"Figure 7: yaw rate vs sideslip\n({SUBTITLE})")
    ax.grid(alpha=0.3)
    ax.legend()
    fig.tight_layout()
    fig.savefig(out / "four_ws_yaw_vs_sideslip.png", dpi=110)
    plt.close(fig)

    tr = runs["HoriuchiGuard"]
    fig, axes = plt.subplots(2, 1, figsize=(10, 7), sharex=True)
    ax = axes[0]
    ax.plot(tr.t, tr["delta_f"], "k--", lw=1.0, label="front command delta_f")
    ax.plot(tr.t, tr["ctl.delta_r_cmd"], "k:", lw=1.0, label="rear command of the law delta_r_cmd")
    for w, c in zip(WHEELS, ("C0", "C1", "C2", "C3")):
        ax.plot(tr.t, tr[f"ctl.delta_{w}"], color=c, lw=1.0, label=f"delta_{w}")
    ax.set_ylabel("steer angle [rad]")
    ax.set_title(f"HoriuchiGuard: commands and wheel angles ({SUBTITLE})")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8, ncol=3)
    ax = axes[1]
    for k, (w, c) in enumerate(zip(WHEELS, ("C0", "C1", "C2", "C3"))):
        ax.fill_between(tr.t, k, k + 0.8 * tr[f"ctl.guard_{w}"], color=c, step="post", label=f"guard_{w}")
    ax.set_yticks([0.4, 1.4, 2.4, 3.4], [f"guard_{w}" for w in WHEELS])
    ax.set_xlabel("time [s]")
    ax.set_title("guard active (filled)")
    ax.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(out / "four_ws_guard.png", dpi=110)
    plt.close(fig)


def main(argv: Sequence[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    add_output_options(parser, "four_ws_figures")
    parser.add_argument("--no-sweep", action="store_true", help="skip the amplitude sweep")
    args = parser.parse_args(argv)
    args.figures, args.data = output_folders(args, "four_ws_figures")
    with tempfile.TemporaryDirectory() as tmp:
        vehicle, fws = open_vehicle_and_controller(Path(tmp))

        runs = {mode: run(vehicle, fws, mode, V, AMPLITUDE) for mode in MODES}
        figures(runs, args.figures)
        keys = [
            "car.x",
            "car.y",
            "car.psi",
            "car.vx",
            "car.vy",
            "car.yaw_rate",
            "car.beta",
            "car.ay",
            "delta_f",
            *[f"ctl.delta_{w}" for w in WHEELS],
            "ctl.delta_r_cmd",
            *[f"ctl.guard_{w}" for w in WHEELS],
        ]
        rows = []
        for mode, tr in runs.items():
            for i in range(0, len(tr.t), 5):
                rows.append([mode, f"{tr.t[i]:.3f}", *(f"{tr[k][i]:.9g}" for k in keys)])
        write_rows(args.data / "four_ws_limit.csv", ["mode", "time", *(k.split(".")[-1] for k in keys)], rows)

        table = {mode: peaks(tr) for mode, tr in runs.items()}
        ref = table["Horiuchi"]
        table_rows = []
        print(f"{SUBTITLE}\n{'mode':14s} " + " ".join(f"{k:>10s}" for k in PEAKS) + "   guard vs Horiuchi")
        for mode, row in table.items():
            change = {k: 100.0 * (row[k] / ref[k] - 1.0) for k in PEAKS}
            guard_samples = sum(int(np.count_nonzero(runs[mode][f"ctl.guard_{w}"])) for w in WHEELS)
            ratio1, ratio175 = yaw_ratios(runs[mode])
            table_rows.append(
                [
                    mode,
                    *(f"{row[k]:.5g}" for k in PEAKS),
                    *(f"{change[k]:.1f}" for k in PEAKS),
                    guard_samples,
                    f"{100 * ratio1:.1f}",
                    f"{100 * ratio175:.1f}",
                ]
            )
            print(
                f"{mode:14s} "
                + " ".join(f"{row[k]:10.4f}" for k in PEAKS)
                + "   "
                + " ".join(f"{change[k]:+6.1f}%" for k in PEAKS)
                + f"   FMVSS yaw ratio {100 * ratio1:.1f} % / {100 * ratio175:.1f} %"
            )
        write_rows(
            args.data / "four_ws_table.csv",
            [
                "mode",
                *(f"peak_{k}" for k in PEAKS),
                *(f"change_vs_Horiuchi_{k}_pct" for k in PEAKS),
                "guard_wheel_samples",
                "yaw_ratio_COS_plus_1s_pct",
                "yaw_ratio_COS_plus_1.75s_pct",
            ],
            table_rows,
        )

        if not args.no_sweep:
            sweep_rows = []
            for v in SWEEP_SPEEDS:
                for amplitude in SWEEP_AMPLITUDES:
                    p = {mode: peaks(run(vehicle, fws, mode, v, amplitude)) for mode in MODES}
                    change = {k: 100.0 * (p["HoriuchiGuard"][k] / p["Horiuchi"][k] - 1.0) for k in PEAKS}
                    sweep_rows.append(
                        [
                            v,
                            amplitude,
                            *(f"{p[m][k]:.5g}" for m in MODES for k in PEAKS),
                            *(f"{change[k]:.1f}" for k in PEAKS),
                        ]
                    )
                    print(
                        f"sweep {v:.0f} m/s {amplitude:.2f} rad: guard vs Horiuchi "
                        + ", ".join(f"{k} {change[k]:+.1f}%" for k in PEAKS)
                    )
            header = [
                "speed",
                "amplitude",
                *(f"{m}_peak_{k}" for m in MODES for k in PEAKS),
                *(f"change_{k}_pct" for k in PEAKS),
            ]
            write_rows(args.data / "four_ws_sweep.csv", header, sweep_rows)
            fig, axes = plt.subplots(1, 2, figsize=(12, 4.8), sharey=True)
            for ax, v in zip(axes, SWEEP_SPEEDS):
                sel = [r for r in sweep_rows if r[0] == v]
                amps = [r[1] for r in sel]
                for j, (k, c) in enumerate(zip(PEAKS, ("C0", "C1", "C2", "C4"))):
                    ax.plot(amps, [float(r[-len(PEAKS) + j]) for r in sel], "o-", color=c, label=f"peak {k}")
                ax.axhspan(-25, -10, color="0.85", label='paper: "10 to 25 percent"')
                ax.axhline(0, color="k", lw=0.8)
                ax.set_xlabel("front amplitude [rad]")
                ax.set_title(f"{v:.0f} m/s, mu = {MU}")
                ax.grid(alpha=0.3)
            axes[0].set_ylabel("HoriuchiGuard vs Horiuchi [%]")
            axes[0].legend(fontsize=8)
            fig.suptitle("The guard's change of the peaks, sine with dwell 0.7 Hz")
            fig.tight_layout()
            fig.savefig(args.figures / "four_ws_sweep.png", dpi=110)
            plt.close(fig)
        vehicle.close()
        fws.close()
    return 0


if __name__ == "__main__":
    sys.exit(main())
