#!/usr/bin/env python3
"""Steering reaction torque of Vehicle4WS.fmu: the thesis's figures 3.10 and 3.11.

``T_kingpin_f`` is the total moment of the road on the two front wheels about their
kingpins (docs/vehicle.md section 8). Sign convention: positive turns the wheels to the
left, so in a steady left turn (``delta > 0``) it is negative, self-centring. The figures
plot its magnitude ``-T_kingpin_f`` (the torque the steering must hold against).

- Figure 3.10: front wheel angle ramped slowly (default 1 deg/s) from 0 to 30 deg at
  20 km/h on roads of mu 0.2, 0.4, 0.6, 0.8. Markers: true steady states (constant angle,
  settled for ``--settle`` s) at a few angles, which show how far the ramp is from
  quasi-static.
- Figure 3.11: the same ramp at 10, 20, 40, 60 km/h on mu 0.8 (left), and steady-state
  torque versus speed at fixed wheel angles (right).

Speed is held by a proportional controller on the drive torques, with a feed-forward of
the straight-line resistances: ``T_j = (Rw (F_aero + f_r m g) + kp (v - vx)) / n``, the same
torque on each driven wheel, clamped to +-``--torque-limit``. By default all four wheels
are driven: with rear drive only the car spins out (power oversteer) once the front tyres
saturate at 40 and 60 km/h, because holding the speed against the scrubbing front tyres
takes more drive than the rear tyres can give beside their side force. ``--drive rear``
runs that variant.

Each figure has a second torque axis: what the steer-by-wire driver feels of it, ``T / Q``
with Table 4.1's feel ratio ``Q``; the pinion of the Mechanical column gets ``eta T / n``
(the values of ``modelDescription/SteerByWire.xml``, docs/steer_by_wire.md).

CSV files (docs/data/): ``reaction_torque_mu.csv`` and ``reaction_torque_speed.csv`` (the
ramps, one row per 10 ms step) and ``reaction_torque_steady.csv`` (the steady states).
Figures (docs/figures/): ``reaction_torque_mu.png``, ``reaction_torque_speed.png``.

Usage: ``python examples/reaction_torque.py [--rate 1.0] [--drive all|rear] ...``
"""

from __future__ import annotations

import argparse
import csv
import math
import shutil
import time
from collections.abc import Callable, Iterator, Sequence
from dataclasses import dataclass
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from fmpy import extract, read_model_description  # noqa: E402
from fmpy.fmi2 import FMU2Slave  # noqa: E402
from fmpy.model_description import ModelDescription  # noqa: E402

from sbw4ws_sim.paths import add_output_options, output_folders  # noqa: E402

REPO = Path(__file__).resolve().parents[1]
WHEELS = ("fl", "fr", "rl", "rr")
DEG = math.pi / 180.0
GRAVITY = 9.81
RECORDED = ("vx", "yaw_rate", "beta", "ay", "roll", "T_kingpin_f", "Fy_fl", "Fy_fr", "Mz_fl", "Mz_fr",
            "alpha_fl", "alpha_fr", "Fz_fl", "Fz_fr")  # fmt: skip


@dataclass(frozen=True)
class Settings:
    fmu: Path
    h: float  # communication step [s]
    rate_deg_s: float  # steer ramp rate
    max_angle_deg: float
    lead_in: float  # straight running before the ramp [s]
    settle: float  # duration of each steady-state run [s]
    kp: float  # N m per m/s, whole car
    torque_limit: float  # N m per wheel
    drive: tuple[str, ...]


class Car:
    """One unzipped Vehicle4WS.fmu; ``run`` opens a Co-Simulation instance per call."""

    def __init__(self, fmu: Path) -> None:
        self.md: ModelDescription = read_model_description(str(fmu))
        self.dir = Path(extract(str(fmu)))
        self.vr = {v.name: v.valueReference for v in self.md.modelVariables}
        self.start = {v.name: float(v.start) for v in self.md.modelVariables if v.start is not None}

    def close(self) -> None:
        shutil.rmtree(self.dir, ignore_errors=True)

    def run(
        self,
        v0: float,
        t_end: float,
        settings: Settings,
        steer: Callable[[float], float],
        mu: float,
    ) -> dict[str, np.ndarray]:
        """Drives at ``v0`` with front wheel angle ``steer(t)`` [rad] on friction ``mu``;
        returns the recorded outputs at every communication point and the inputs."""
        fmu = FMU2Slave(
            guid=self.md.guid,
            unzipDirectory=str(self.dir),
            modelIdentifier=self.md.coSimulation.modelIdentifier,
            instanceName="car",
        )
        fmu.instantiate()
        try:
            fmu.setReal([self.vr["vx0"]], [v0])
            fmu.setupExperiment(startTime=0.0)
            fmu.enterInitializationMode()
            fmu.setReal([self.vr[f"mu_{w}"] for w in WHEELS], [mu] * 4)
            fmu.exitInitializationMode()
            p = self.start
            resist = p["Rw"] * (0.5 * p["rho_air"] * p["Cd"] * p["frontal_area"] * v0 * v0 + p["f_roll"] * p["m"] * GRAVITY)
            out_vr = [self.vr[n] for n in RECORDED]
            steer_vr = [self.vr["delta_fl"], self.vr["delta_fr"]]
            drive_vr = [self.vr[f"T_{w}"] for w in settings.drive]
            n = int(round(t_end / settings.h))
            rows = np.empty((n + 1, len(RECORDED) + 3))
            applied = (0.0, 0.0)  # the inputs the outputs at t were computed with
            for k in range(n + 1):
                t = k * settings.h
                y = fmu.getReal(out_vr)
                rows[k, :-3] = y
                rows[k, -3:] = (t, *applied)
                if k == n:
                    break
                delta = steer(t)
                vx = y[0]
                torque = (resist + settings.kp * (v0 - vx)) / len(settings.drive)
                torque = min(max(torque, -settings.torque_limit), settings.torque_limit)
                applied = (delta, torque)
                fmu.setReal(steer_vr, [delta, delta])
                fmu.setReal(drive_vr, [torque] * len(drive_vr))
                fmu.doStep(t, settings.h)
            fmu.terminate()
        finally:
            fmu.freeInstance()
        data = {name: rows[:, j] for j, name in enumerate(RECORDED)}
        data.update(time=rows[:, -3], delta=rows[:, -2], drive_torque=rows[:, -1])
        return data


def ramp(settings: Settings) -> Callable[[float], float]:
    """0 for ``lead_in`` s, then ``rate`` deg/s up to ``max_angle``."""

    def steer(t: float) -> float:
        return min(max(t - settings.lead_in, 0.0) * settings.rate_deg_s, settings.max_angle_deg) * DEG

    return steer


def ramp_duration(settings: Settings) -> float:
    return settings.lead_in + settings.max_angle_deg / settings.rate_deg_s


def ramp_rows(data: dict[str, np.ndarray], label: dict[str, float], every: int) -> Iterator[dict[str, float]]:
    """CSV rows of one ramp once the wheels are steered, every ``every``-th step."""
    for k in range(0, len(data["time"]), every):
        if data["delta"][k] <= 0.0:
            continue
        yield {**label, "time_s": data["time"][k], "delta_deg": data["delta"][k] / DEG,
               "T_kingpin_f_Nm": data["T_kingpin_f"][k], "vx_mps": data["vx"][k],
               "yaw_rate": data["yaw_rate"][k], "ay": data["ay"][k],
               "alpha_fl_deg": data["alpha_fl"][k] / DEG, "Fy_front_N": data["Fy_fl"][k] + data["Fy_fr"][k],
               "Mz_front_Nm": data["Mz_fl"][k] + data["Mz_fr"][k], "drive_torque_Nm": data["drive_torque"][k]}  # fmt: skip


def steady_state(car: Car, kmh: float, mu: float, angle_deg: float, settings: Settings) -> dict[str, float]:
    """Constant front angle from t = 0, means over the last second of ``settle`` s."""
    data = car.run(kmh / 3.6, settings.settle, settings, lambda t: angle_deg * DEG, mu)
    last = data["time"] >= settings.settle - 1.0
    spread = float(np.ptp(data["T_kingpin_f"][last]))
    return {"speed_kmh": kmh, "mu": mu, "delta_deg": angle_deg,
            "T_kingpin_f_Nm": float(np.mean(data["T_kingpin_f"][last])), "spread_Nm": spread,
            "vx_mps": float(np.mean(data["vx"][last])), "ay": float(np.mean(data["ay"][last])),
            "alpha_fl_deg": float(np.mean(data["alpha_fl"][last])) / DEG}  # fmt: skip


def write_csv(path: Path, rows: list[dict[str, float]]) -> None:
    with path.open("w", newline="") as f:
        writer = csv.DictWriter(f, fieldnames=list(rows[0]))
        writer.writeheader()
        for row in rows:
            writer.writerow({k: (f"{v:.6g}" if isinstance(v, float) else v) for k, v in row.items()})
    print(f"wrote {path} ({len(rows)} rows)")


def column(rows: list[dict[str, float]], key: str, **where: float) -> np.ndarray:
    return np.array([r[key] for r in rows if all(r[k] == v for k, v in where.items())])


def steering_ratios() -> dict[str, float]:
    """``Q``, ``n`` and ``eta`` from SteerByWire.xml's start values."""
    md = read_model_description(str(REPO / "modelDescription" / "SteerByWire.xml"))
    return {v.name: float(v.start) for v in md.modelVariables if v.name in ("Q", "n", "eta")}


def add_feel_axis(ax: plt.Axes) -> None:
    """A right-hand axis: the torque felt at the hand wheel of the steer-by-wire, ``T / Q``."""
    r = steering_ratios()
    q = r["Q"]
    right = ax.secondary_yaxis("right", functions=(lambda t: t / q, lambda t: t * q))
    right.set_ylabel(
        f"felt through the SBW, T / Q [N m] (Q = {q:g}; Mechanical pinion: eta T / n = T / {r['n'] / r['eta']:.1f})",
        fontsize=8,
    )


def plot_mu(ramps: list[dict[str, float]], steady: list[dict[str, float]], mus: Sequence[float], kmh: float, settings: Settings, path: Path) -> None:
    fig, ax = plt.subplots(figsize=(7.5, 5.0))
    colors = plt.cm.viridis(np.linspace(0.0, 0.85, len(mus)))
    for mu, c in zip(mus, colors):
        ax.plot(column(ramps, "delta_deg", mu=mu), -column(ramps, "T_kingpin_f_Nm", mu=mu), color=c, label=f"mu = {mu}")
        ax.plot(column(steady, "delta_deg", mu=mu, speed_kmh=kmh), -column(steady, "T_kingpin_f_Nm", mu=mu, speed_kmh=kmh),
                "o", color=c, mfc="none", ms=6)  # fmt: skip
    ax.plot([], [], "ko", mfc="none", label="steady state")
    ax.set_xlabel("front wheel angle delta [deg]")
    ax.set_ylabel("reaction torque -T_kingpin_f [N m]  (self-centring)")
    ax.set_title(f"Steering reaction torque at {kmh:g} km/h (ramp {settings.rate_deg_s:g} deg/s; cf. thesis fig. 3.10)", fontsize=10)
    ax.set_xlim(0, settings.max_angle_deg)
    ax.set_ylim(bottom=0)
    add_feel_axis(ax)
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=9)
    fig.tight_layout()
    fig.savefig(path, dpi=130)
    plt.close(fig)
    print(f"wrote {path}")


def plot_speed(ramps: list[dict[str, float]], steady: list[dict[str, float]], speeds: Sequence[float], mu: float,
               angles: Sequence[float], steady_speeds: Sequence[float], settings: Settings, path: Path) -> None:  # fmt: skip
    fig, (left, right) = plt.subplots(1, 2, figsize=(11.5, 4.8))
    colors = plt.cm.plasma(np.linspace(0.0, 0.8, len(speeds)))
    for kmh, c in zip(speeds, colors):
        left.plot(column(ramps, "delta_deg", speed_kmh=kmh), -column(ramps, "T_kingpin_f_Nm", speed_kmh=kmh), color=c, label=f"{kmh:g} km/h")
    left.set_xlabel("front wheel angle delta [deg]")
    left.set_ylabel("reaction torque -T_kingpin_f [N m]")
    left.set_title(f"Ramp {settings.rate_deg_s:g} deg/s, mu = {mu} (cf. thesis fig. 3.11)", fontsize=10)
    left.set_xlim(0, settings.max_angle_deg)
    left.set_ylim(bottom=0)
    for angle, marker in zip(angles, "osd^v"):
        v = column(steady, "speed_kmh", mu=mu, delta_deg=angle)
        tq = -column(steady, "T_kingpin_f_Nm", mu=mu, delta_deg=angle)
        keep = np.isin(np.round(v, 6), np.round(steady_speeds, 6))
        order = np.argsort(v[keep])
        right.plot(v[keep][order], tq[keep][order], marker + "-", label=f"delta = {angle:g} deg")
    right.set_xlabel("speed [km/h]")
    right.set_ylabel("steady reaction torque -T_kingpin_f [N m]")
    right.set_title(f"Steady state versus speed, mu = {mu}", fontsize=10)
    right.set_ylim(bottom=0)
    add_feel_axis(left)
    add_feel_axis(right)
    for ax in (left, right):
        ax.grid(True, alpha=0.3)
        ax.legend(fontsize=9)
    fig.tight_layout()
    fig.savefig(path, dpi=130)
    plt.close(fig)
    print(f"wrote {path}")


def main(argv: Sequence[str] | None = None) -> int:
    parser = argparse.ArgumentParser(
        description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter
    )
    add = parser.add_argument
    add("--fmu", type=Path, default=REPO / "dist" / "Vehicle4WS.fmu")
    add_output_options(parser, "reaction_torque")
    add("--rate", type=float, default=1.0, help="steer ramp rate [deg/s] (default 1)")
    add("--max-angle", type=float, default=30.0, help="end of the ramp [deg] (default 30)")
    add("--speed", type=float, default=20.0, help="speed of figure 3.10 [km/h] (default 20)")
    add("--mus", type=float, nargs="+", default=[0.2, 0.4, 0.6, 0.8],
        help="road friction of figure 3.10")
    add("--speeds", type=float, nargs="+", default=[10.0, 20.0, 40.0, 60.0],
        help="speeds of figure 3.11 [km/h]")
    add("--mu-speed", type=float, default=0.8, help="road friction of figure 3.11 (default 0.8)")
    add("--steady-angles", type=float, nargs="*", default=[1, 2, 5, 10, 15, 20, 25, 30],
        help="angles of the steady-state markers [deg]")
    add("--steady-speeds", type=float, nargs="*", default=[10, 20, 30, 40, 50, 60],
        help="speeds of the steady torque-versus-speed curves [km/h]")
    add("--speed-angles", type=float, nargs="*", default=[1, 2, 5],
        help="wheel angles of the torque-versus-speed curves [deg]")
    add("--settle", type=float, default=6.0, help="duration of each steady-state run [s]")
    add("--drive", choices=["all", "rear"], default="all",
        help="driven wheels of the speed controller (default all)")
    add("--kp", type=float, default=5000.0,
        help="speed controller gain, N m per m/s for the whole car")
    add("--step", type=float, default=0.01, help="communication step [s]")
    add("--csv-every", type=int, default=5,
        help="write every n-th step of the ramps to the CSVs (default 5)")
    args = parser.parse_args(argv)
    if not args.fmu.is_file():
        parser.error(f"{args.fmu} is missing: build it with `make fmus`")
    settings = Settings(
        fmu=args.fmu, h=args.step, rate_deg_s=args.rate, max_angle_deg=args.max_angle, lead_in=1.0,
        settle=args.settle, kp=args.kp, torque_limit=2000.0, drive=WHEELS if args.drive == "all" else ("rl", "rr"),
    )  # fmt: skip
    args.figures, args.data = output_folders(args, "reaction_torque")
    started = time.perf_counter()
    car = Car(args.fmu)
    try:
        mu_ramps: list[dict[str, float]] = []
        for mu in args.mus:
            data = car.run(args.speed / 3.6, ramp_duration(settings), settings, ramp(settings), mu)
            mu_ramps += ramp_rows(data, {"speed_kmh": args.speed, "mu": mu}, args.csv_every)
        speed_ramps: list[dict[str, float]] = []
        for kmh in args.speeds:
            data = car.run(kmh / 3.6, ramp_duration(settings), settings, ramp(settings), args.mu_speed)
            speed_ramps += ramp_rows(data, {"speed_kmh": kmh, "mu": args.mu_speed}, args.csv_every)
        steady: list[dict[str, float]] = []
        for mu in args.mus:
            for angle in args.steady_angles:
                steady.append(steady_state(car, args.speed, mu, float(angle), settings))
        for kmh in sorted(set(args.steady_speeds) | set(args.speeds)):
            for angle in args.speed_angles:
                if kmh == args.speed and args.mu_speed in args.mus and angle in args.steady_angles:
                    continue  # already done above
                steady.append(steady_state(car, kmh, args.mu_speed, float(angle), settings))
    finally:
        car.close()

    write_csv(args.data / "reaction_torque_mu.csv", mu_ramps)
    write_csv(args.data / "reaction_torque_speed.csv", speed_ramps)
    write_csv(args.data / "reaction_torque_steady.csv", steady)
    plot_mu(mu_ramps, steady, args.mus, args.speed, settings, args.figures / "reaction_torque_mu.png")
    plot_speed(speed_ramps, steady, args.speeds, args.mu_speed, args.speed_angles,
               sorted(set(args.steady_speeds) | set(args.speeds)), settings, args.figures / "reaction_torque_speed.png")  # fmt: skip

    print(f"\nsteady -T_kingpin_f [N m] at {args.speed:g} km/h (rows mu, columns delta [deg]):")
    print("mu    " + " ".join(f"{a:>7g}" for a in args.steady_angles))
    for mu in args.mus:
        values = [-r["T_kingpin_f_Nm"] for r in steady if r["mu"] == mu and r["speed_kmh"] == args.speed]
        print(f"{mu:<5g} " + " ".join(f"{v:7.1f}" for v in values))
    print(f"\nsteady -T_kingpin_f [N m] at mu {args.mu_speed:g} (rows speed [km/h], columns delta [deg]):")
    print("km/h  " + " ".join(f"{a:>7g}" for a in args.speed_angles))
    for kmh in sorted(set(args.steady_speeds) | set(args.speeds)):
        values = [-next(r["T_kingpin_f_Nm"] for r in steady if r["mu"] == args.mu_speed and r["speed_kmh"] == kmh and r["delta_deg"] == a)
                  for a in args.speed_angles]  # fmt: skip
        print(f"{kmh:<5g} " + " ".join(f"{v:7.1f}" for v in values))
    worst_v = max(abs(r["vx_mps"] * 3.6 - r["speed_kmh"]) for r in mu_ramps + speed_ramps)
    print(f"\nlargest speed error during the ramps: {worst_v:.2f} km/h; runtime {time.perf_counter() - started:.1f} s")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
