#!/usr/bin/env python3
"""The thesis's case studies (its figures 4.11-4.28) in the whole car: Driver, SteerByWire,
LqgController, FourWsController and Vehicle4WS wired by modelDescription/SbwVehicle.ssd and
run by the project's master (sbw4ws_sim, 1 ms macro step).

The steering input is a step steer (Driver ``StepSteer``: a 0.15 s ramp from t = 1 s to a
road-wheel target, held; the driver's arm holds the hand wheel at ``n`` times it against
the feedback motor). Steer-by-wire architecture with the LQG, front steer only (FrontOnly:
the thesis's car has no rear steer). The "reaction torque" is ``vehicle.T_kingpin_f``, the
moment of the road about the two front kingpins (SteerByWire.T_ext; negative = self-centring
in a left turn); the figures plot ``-T_kingpin_f`` and, beside it, the torque the driver
feels at the hand wheel, ``driver.T_hum``.

The thesis runs each of its cases 1-3 (three steering inputs the excerpt does not describe)
over roads, speeds and with/without LQG; here one step steer stands for them, and the runs
are grouped by topic ("case" 1 = roads, 2 = speeds, 3 = LQG in the summary CSV).

- Roads (``thesis_roads``): 20 km/h, step of ``--case1-steer`` deg (default 10) on roads of
  mu 0.2, 0.4, 0.6, 0.8 (every wheel; Table 4.3 spans them from ice to dry asphalt).
- Speeds (``thesis_speeds``): mu 0.8, step of ``--case2-steer`` deg (default 3) at 20,
  40 and 60 km/h.
- LQG (``thesis_lqg``): 40 km/h, mu 0.8, step of ``--case2-steer`` deg, with the LQG
  (``use_kalman = true``: LQR on the Kalman estimate) and without (``use_kalman = false``:
  the same LQR on the raw measurements), sensor noise ``sigma_theta`` = 1e-3 rad on both
  angles.

The runs are one sweep (sbw4ws_sim.sweep, on a local Dask cluster, or ``--serial``), whose
results and 10 ms trajectories stay in ``--out`` (a rerun with the same ``--out`` reuses them).
Writes thesis_{roads,speeds,lqg}.png, thesis_{roads,speeds,lqg}.csv (time series every 50 ms)
and thesis_summary.csv (one row per run) to out/thesis_cases/ (``--docs``: docs/figures and
docs/data), and prints the tables of docs/results.md section 6.

Usage: ``python examples/thesis_cases.py [--duration 10] [--docs] [--serial]``
"""

from __future__ import annotations

import argparse
import csv
import math
import sys
import time
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

REPO = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(REPO))

from sbw4ws_sim import Scenario, sweep  # noqa: E402
from sbw4ws_sim.paths import add_output_options, output_folders  # noqa: E402

COLUMNS = ["time", "vehicle.x", "vehicle.y", "vehicle.vx", "vehicle.yaw_rate", "vehicle.beta",
           "vehicle.ay", "vehicle.T_kingpin_f", "driver.T_hum", "sbw.theta1", "sbw.theta2",
           "sbw.delta_f", "sbw.T_m1", "lqg.u1", "lqg.u2"]


def _case(speed_kmh: float, mu: float, steer_deg: float, duration: float,
          kalman: bool = True, sigma: float = 1e-3) -> Scenario:
    return Scenario(maneuver="StepSteer", speed_kmh=speed_kmh, mu=mu, architecture="SteerByWire",
                mode="FrontOnly", amplitude_deg=steer_deg, duration=duration,
                    overrides=(("lqg.use_kalman", float(kalman)), ("lqg.sigma_theta", sigma)))


def _records(trajectory: dict[str, np.ndarray]) -> np.ndarray:
    """A sweep case's trajectory as the structured array the plots index by name."""
    return np.rec.fromarrays([trajectory[n] for n in trajectory], names=list(trajectory)).view(np.ndarray)


def _late(d: np.ndarray, name: str) -> float:
    return float(np.mean(d[name][d["time"] >= d["time"][-1] - 1.0]))


def _summary(case: str, label: str, s: Scenario, d: np.ndarray) -> dict[str, object]:
    settled = d["time"] >= 3.0
    return {
        "case": case, "run": label, "speed_kmh": s.speed_kmh,
        "mu": s.mu,
        "steer_deg": s.amplitude_deg,
        "use_kalman": bool(s.given["lqg.use_kalman"]),
        "delta_f_end_deg": math.degrees(_late(d, "sbw.delta_f")),
        "yaw_rate_end_degps": math.degrees(_late(d, "vehicle.yaw_rate")),
        "ay_end": _late(d, "vehicle.ay"),
        "radius_end_m": _late(d, "vehicle.vx") / max(abs(_late(d, "vehicle.yaw_rate")), 1e-9),
        "peak_beta_deg": math.degrees(float(np.max(np.abs(d["vehicle.beta"])))),
        "T_reaction_peak": float(np.max(-d["vehicle.T_kingpin_f"])),
        "T_reaction_end": -_late(d, "vehicle.T_kingpin_f"),
        "T_hum_end": _late(d, "driver.T_hum"),
        "T_hum_std_settled": float(np.std(d["driver.T_hum"][settled])),
        "delta_f_std_settled_deg": math.degrees(float(np.std(d["sbw.delta_f"][settled]))),
        "u1_std_settled": float(np.std(d["lqg.u1"][settled])),
        "u2_std_settled": float(np.std(d["lqg.u2"][settled])),
        "y_end": float(d["vehicle.y"][-1]),
    }


def _write_series(path: Path, runs: list[tuple[str, np.ndarray]], every: int = 5) -> None:
    path.parent.mkdir(parents=True, exist_ok=True)
    with path.open("w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["run"] + COLUMNS)
        for label, d in runs:
            for row in d[COLUMNS][::every].tolist():
                w.writerow([label] + [f"{v:.6g}" for v in row])


def _plot_torque_and_loci(path: Path, title: str, runs: list[tuple[str, np.ndarray]]) -> None:
    fig, ax = plt.subplots(2, 2, figsize=(12, 8))
    for label, d in runs:
        t = d["time"]
        ax[0, 0].plot(t, -d["vehicle.T_kingpin_f"], label=label)
        ax[0, 1].plot(t, d["driver.T_hum"], label=label)
        ax[1, 0].plot(d["vehicle.x"], d["vehicle.y"], label=label)
        ax[1, 1].plot(t, np.degrees(d["vehicle.yaw_rate"]), label=label)
    ax[1, 0].set_aspect("equal", adjustable="datalim")
    labels = [("time [s]", "-T_kingpin_f [N m]", "steering reaction torque at the kingpins"),
              ("time [s]", "T_hum [N m]", "torque the driver feels (hand wheel)"),
              ("X [m]", "Y [m]", "vehicle locus (CG)"),
              ("time [s]", "yaw rate [deg/s]", "yaw rate")]
    for a, (xl, yl, tl) in zip(ax.flat, labels):
        a.set_xlabel(xl)
        a.set_ylabel(yl)
        a.set_title(tl)
        a.grid(True, alpha=0.3)
        a.legend(fontsize=8)
    fig.suptitle(title)
    fig.tight_layout()
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=100)
    plt.close(fig)


def _plot_lqg(path: Path, title: str, runs: list[tuple[str, np.ndarray]]) -> None:
    fig, ax = plt.subplots(2, 2, figsize=(12, 8))
    for label, d in runs:
        t = d["time"]
        ax[0, 0].plot(t, np.degrees(d["sbw.delta_f"]), label=label, lw=0.8)
        ax[0, 1].plot(t, d["driver.T_hum"], label=label, lw=0.8)
        ax[1, 0].plot(d["vehicle.x"], d["vehicle.y"], label=label)
        ax[1, 1].plot(t, d["lqg.u2"], label=label, lw=0.6)
    ax[1, 0].set_aspect("equal", adjustable="datalim")
    labels = [("time [s]", "delta_f [deg]", "road-wheel angle"),
              ("time [s]", "T_hum [N m]", "torque the driver feels (hand wheel)"),
              ("X [m]", "Y [m]", "vehicle locus (CG)"),
              ("time [s]", "u2 [V]", "road-wheel motor voltage")]
    for a, (xl, yl, tl) in zip(ax.flat, labels):
        a.set_xlabel(xl)
        a.set_ylabel(yl)
        a.set_title(tl)
        a.grid(True, alpha=0.3)
        a.legend(fontsize=8)
    fig.suptitle(title)
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    plt.close(fig)


def _markdown(summary: list[dict[str, object]]) -> str:
    """The tables of docs/results.md section 6 (steady values: means over the last second)."""
    head = "| -T_kingpin_f [N m] | T_hum [N m] | yaw rate [deg/s] | ay [m/s²] | radius [m] |"
    keys = ("T_reaction_end", "T_hum_end", "yaw_rate_end_degps", "ay_end", "radius_end_m")
    formats = (".1f", ".2f", ".3g", ".2f", ".1f")
    lines: list[str] = []
    for case, first in (("1", "mu"), ("2", "speed"), ("3", "run")):
        rows = [r for r in summary if r["case"] == case]
        if not rows:
            continue
        extra = " peak β [deg] |" if case == "1" else " std u1 / u2 after 3 s [V] |" if case == "3" else ""
        lines += ["", f"| {first} {head}{extra}", "|---" * (6 + bool(extra)) + "|"]
        for r in rows:
            first_cell = f"{r['mu']:g}" if case == "1" else str(r["run"])
            cells = [first_cell] + [format(float(r[k]), f) for k, f in zip(keys, formats)]  # type: ignore[arg-type]
            if case == "1":
                cells.append(f"{float(r['peak_beta_deg']):.3g}")  # type: ignore[arg-type]
            if case == "3":
                cells.append(f"{float(r['u1_std_settled']):.3g} / {float(r['u2_std_settled']):.3g}")  # type: ignore[arg-type]
            lines.append("| " + " | ".join(cells) + " |")
    return "\n".join(lines)


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0],
                                epilog="Cases: 1 = roads of mu 0.2-0.8 at 20 km/h; 2 = 20/40/60 km/h on "
                                "mu 0.8; 3 = with and without LQG (Kalman) at 40 km/h, mu 0.8.")
    p.add_argument("--duration", type=float, default=10.0, help="simulated time of each run [s] (default 10)")
    p.add_argument("--case1-steer", type=float, default=10.0, help="road-wheel step of case 1 [deg] (default 10)")
    p.add_argument("--case2-steer", type=float, default=3.0, help="road-wheel step of cases 2 and 3 [deg] (default 3)")
    p.add_argument("--sigma", type=float, default=1e-3, help="sensor noise sigma_theta [rad] (default 1e-3)")
    add_output_options(p, "thesis_cases")
    p.add_argument("--cases", default="123", help="which cases to run, e.g. 13 (default 123)")
    p.add_argument("--out", type=Path, default=REPO / "out" / "thesis_cases" / "sweep", help="the sweep's results folder")
    p.add_argument("--serial", action="store_true", help="run in this process instead of a local cluster")
    a = p.parse_args(argv)
    a.figures, a.data = output_folders(a, "thesis_cases")
    started = time.time()
    groups: dict[str, list[tuple[str, Scenario]]] = {}
    if "1" in a.cases:
        groups["1"] = [(f"mu {mu:g}", _case(20.0, mu, a.case1_steer, a.duration, sigma=a.sigma))
                       for mu in (0.2, 0.4, 0.6, 0.8)]
    if "2" in a.cases:
        groups["2"] = [(f"{v:g} km/h", _case(v, 0.8, a.case2_steer, a.duration, sigma=a.sigma))
                       for v in (20.0, 40.0, 60.0)]
    if "3" in a.cases:
        groups["3"] = [(label, _case(40.0, 0.8, a.case2_steer, a.duration, kalman=k, sigma=a.sigma))
                       for label, k in (("with LQG (Kalman)", True), ("without LQG (raw measurements)", False))]
    cases = list(dict.fromkeys(c for group in groups.values() for _, c in group))  # 40 km/h with LQG is in 2 and 3
    result = sweep.run(cases, a.out, serial=a.serial, trajectories=1, progress=True)
    failed = [r for r in result.rows if r["status"] != "ok"]
    if failed:
        raise SystemExit(f"{len(failed)} runs did not complete, e.g. {failed[0]['reason']}")
    data = {c: _records(result.trajectory(row)) for c, row in zip(cases, result.rows)}
    summary: list[dict[str, object]] = []
    runs: dict[str, list[tuple[str, np.ndarray]]] = {}
    for case, group in groups.items():
        runs[case] = [(label, data[c]) for label, c in group]
        summary.extend(_summary(case, label, c, data[c]) for label, c in group)

    if "1" in runs:
        _write_series(a.data / "thesis_roads.csv", runs["1"])
        _plot_torque_and_loci(a.figures / "thesis_roads.png",
                              f"Roads: {a.case1_steer:g} deg road-wheel step steer at 20 km/h on roads of "
                              "different friction (SteerByWire + LQG, FrontOnly)", runs["1"])
    if "2" in runs:
        _write_series(a.data / "thesis_speeds.csv", runs["2"])
        _plot_torque_and_loci(a.figures / "thesis_speeds.png",
                              f"Speeds: {a.case2_steer:g} deg road-wheel step steer on mu 0.8 at different "
                              "speeds (SteerByWire + LQG, FrontOnly)", runs["2"])
    if "3" in runs:
        _write_series(a.data / "thesis_lqg.csv", runs["3"])
        _plot_lqg(a.figures / "thesis_lqg.png",
                  f"LQG: {a.case2_steer:g} deg step steer at 40 km/h on mu 0.8, sensor noise "
                  f"sigma_theta = {a.sigma:g} rad, with and without the Kalman filter", runs["3"])

    if summary:
        path = a.data / "thesis_summary.csv"
        with path.open("w", newline="") as f:
            w = csv.DictWriter(f, fieldnames=list(summary[0]))
            w.writeheader()
            for row in summary:
                w.writerow({k: (f"{v:.5g}" if isinstance(v, float) else v) for k, v in row.items()})
        print(_markdown(summary))
    print(f"done in {time.time() - started:.1f} s", file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main())
