#!/usr/bin/env python3
"""The thesis's LQG figures for the steer-by-wire system, from the Rust design and the FMUs.

- Figures 4.1-4.6, pole/zero maps in the z-plane (Ts = 1 ms) with the unit circle, each
  with its "red frame" (a zoom on the slow poles near z = 1, framed in red on the full map):
  ``lqg_pz_mechanical.png`` (the mechanical column, ``Ad`` of the Mechanical architecture;
  zeros of T_hum -> theta2), ``lqg_pz_sbw.png`` (the steer-by-wire plant without
  controller; zeros of u1 -> theta1 and u2 -> theta2), ``lqg_pz_sbw_lqg.png`` (the sampled
  loop plant + Kalman filter + LQR + integral, 15 poles; zeros of T_hum -> theta2 and
  T_ext -> theta2). The matrices come from ``target/release/examples/lqg_design`` (the
  Rust ``design_report``); poles and transmission zeros are computed here with SciPy (the
  zeros as the finite generalized eigenvalues of the Rosenbrock pencil).
- Figures 4.9-4.10, "simulation with LQG", noisy sensors (sigma_theta = 1e-3 rad):
  ``lqg_noise_T_hum.png`` (a 1 N m hand-wheel torque step) and ``lqg_noise_T_ext.png``
  (a -10 N m kingpin torque step), LqgController.fmu + SteerByWire.fmu in Co-Simulation
  at 1 ms (``sbw4ws_sim/fmu/cosim.py``: the plant stepped first, then the controller), the
  driver's arm as ``K1 = 10 N m/rad`` on the hand wheel. Each shows the angle measured in
  the loop without LQG (``theta + v(n)``, the raw loop's own state), the Kalman estimate of
  the loop with LQG and the true angle, for theta1 and theta2, and the road-wheel motor
  voltage of both loops.
- ``lqg_pole_radius.png``: the largest closed-loop |z| over the documented range (J1, J2
  x0.5..x2, sigma_theta 1e-4..1e-2, Ts 0.5..2 ms), with and without the Kalman filter.

CSV (docs/data/): ``lqg_poles_zeros.csv``, ``lqg_noise_T_hum.csv``, ``lqg_noise_T_ext.csv``,
``lqg_noise_summary.csv``, ``lqg_pole_radius.csv``.

Needs ``make fmus`` and ``cargo build --release --example lqg_design``. Usage:
``.venv/bin/python examples/lqg_figures.py [--figures DIR] [--data DIR]``
"""

from __future__ import annotations

import argparse
import csv
import itertools
import json
import math
import subprocess
import sys
import tempfile
import zipfile
from collections.abc import Sequence
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import scipy.linalg as sl  # noqa: E402
from fmpy import read_model_description  # noqa: E402
from matplotlib.patches import Rectangle  # noqa: E402

REPO = Path(__file__).resolve().parents[1]
from sbw4ws_sim.fmu.cosim import CoSim, Trace, open_stage  # noqa: E402
from sbw4ws_sim.fmu.importer import Importer  # noqa: E402
from sbw4ws_sim.paths import add_output_options, output_folders  # noqa: E402

DESIGN = REPO / "target" / "release" / "examples" / "lqg_design"
H = 1e-3
K_ARM = 10.0
SIGMA = 1e-3
T_ON = 0.05
ZOOM = (1.0, 1.1)  # s, the insets of the noise figures
THETA1, THETA2 = 0, 2
INPUT_NAMES = ("T_hum", "u1", "u2", "T_ext")


def report(*args: str) -> dict[str, object]:
    done = subprocess.run([str(DESIGN), *args], capture_output=True, text=True, check=True)
    raw = json.loads(done.stdout)
    return {k: np.array(v, dtype=float) if isinstance(v, list) else v for k, v in raw.items()}


# ---------------------------------------------------------------------------------------
# Pole/zero maps


def zeros(A: np.ndarray, b: np.ndarray, c: np.ndarray) -> np.ndarray:
    """Transmission zeros of the SISO ``(A, b, c, 0)``: the finite generalized
    eigenvalues of ``[[A, b], [c, 0]] - z [[I, 0], [0, 0]]``."""
    n = A.shape[0]
    M = np.zeros((n + 1, n + 1))
    M[:n, :n], M[:n, n], M[n, :n] = A, b, c
    N = np.zeros_like(M)
    N[:n, :n] = np.eye(n)
    w = sl.eig(M, N, right=False)
    return w[np.isfinite(w) & (np.abs(w) < 1e8)]


def kalman_loop(r: dict[str, object]) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The sampled loop ``[x; prior; xi]`` and its input matrix for ``T_hum, T_ext``."""
    Ad, Bd, K, M = (np.asarray(r[k]) for k in ("Ad", "Bd", "K", "M"))
    Ae, Be, Ce, C = (np.asarray(r[k]) for k in ("A_kf", "B_kf", "C_kf", "C"))
    ts = float(r["Ts"])  # type: ignore[arg-type]
    post = np.zeros((8, 15))
    post[:, :6] = M @ C
    post[:, 6:14] = np.eye(8) - M @ Ce
    u = -K[:, :6] @ post[:6]
    u[:, 14] -= K[:, 6]
    Z = np.zeros((15, 15))
    Z[:6, :6] = Ad
    Z[:6] += Bd[:, 1:3] @ u
    Z[6:14] = Ae @ post + Be @ u
    Z[14] = ts * (post[2] - post[0])
    Z[14, 14] += 1.0
    Bw = np.zeros((15, 2))
    Bw[:6] = Bd[:, [0, 3]]
    c = np.zeros(15)
    c[THETA2] = 1.0
    return Z, Bw, c


def pole_zero_sets() -> dict[str, dict[str, np.ndarray]]:
    mech = report("architecture=Mechanical")
    sbw = report()
    e = np.eye(6)
    loop, bw, c = kalman_loop(sbw)
    return {
        "mechanical": {
            "poles": np.linalg.eigvals(mech["Ad"]),
            "zeros T_hum->theta2": zeros(mech["Ad"], mech["Bd"][:, 0], e[THETA2]),
        },
        "sbw": {
            "poles": np.linalg.eigvals(sbw["Ad"]),
            "zeros u1->theta1": zeros(sbw["Ad"], sbw["Bd"][:, 1], e[THETA1]),
            "zeros u2->theta2": zeros(sbw["Ad"], sbw["Bd"][:, 2], e[THETA2]),
        },
        "sbw_lqg": {
            "poles": np.linalg.eigvals(loop),
            "zeros T_hum->theta2": zeros(loop, bw[:, 0], c),
            "zeros T_ext->theta2": zeros(loop, bw[:, 1], c),
        },
    }


TITLES = {
    "mechanical": "Figures 4.1-4.2: mechanical model",
    "sbw": "Figures 4.3-4.4: steer-by-wire model (no controller)",
    "sbw_lqg": "Figures 4.5-4.6: steer-by-wire model with LQG control",
}
MARKERS = {"poles": ("x", "C0"), 0: ("o", "C1"), 1: ("s", "C2")}


def plot_pole_zero(name: str, sets: dict[str, np.ndarray], out: Path) -> None:
    fig, (ax, zoom) = plt.subplots(1, 2, figsize=(12, 6.4))
    phi = np.linspace(0, 2 * np.pi, 400)
    slow = np.concatenate([v[np.abs(v - 1.0) < 0.2] for v in sets.values()])
    half = max(0.012, 1.3 * float(np.max(np.abs(slow - 1.0)))) if slow.size else 0.05
    frame = (1.0 - 1.9 * half, -half, 2 * half, 2 * half)
    view = 1.25
    hidden: list[str] = []
    for a in (ax, zoom):
        a.plot(np.cos(phi), np.sin(phi), "k-", lw=0.8, label="unit circle" if a is ax else None)
        a.axhline(0, color="0.8", lw=0.5)
        a.axvline(0, color="0.8", lw=0.5)
        for k, (label, z) in enumerate(sets.items()):
            marker, color = MARKERS["poles"] if label == "poles" else MARKERS[k - 1]
            style = {"color": color} if marker == "x" else {"facecolors": "none", "edgecolors": color}
            a.scatter(
                z.real, z.imag, marker=marker, s=55, zorder=3, label=f"{label} ({len(z)})" if a is ax else None, **style
            )
            if a is ax:
                hidden += [
                    f"{label.split()[-1]}: {v.real:.3f}{v.imag:+.3f}j"
                    for v in z
                    if max(abs(v.real), abs(v.imag)) > view
                ]
        a.set_xlabel("Re z")
        a.set_ylabel("Im z")
        a.grid(alpha=0.3)
        a.set_aspect("equal")
    ax.set_xlim(-view, view)
    ax.set_ylim(-view, view)
    ax.add_patch(Rectangle(frame[:2], frame[2], frame[3], fill=False, edgecolor="red", lw=1.5))
    ax.set_title("z-plane, Ts = 1 ms")
    if hidden:
        ax.text(
            -view * 0.97,
            view * 0.97,
            "outside the view (sampling zeros):\n" + "\n".join(hidden),
            fontsize=7,
            va="top",
            bbox={"facecolor": "white", "edgecolor": "0.7"},
        )
    zoom.set_xlim(frame[0], frame[0] + frame[2])
    zoom.set_ylim(frame[1], frame[1] + frame[3])
    for spine in zoom.spines.values():
        spine.set_edgecolor("red")
        spine.set_linewidth(1.5)
    zoom.set_title("red frame: the slow poles near z = 1")
    rho = float(np.max(np.abs(sets["poles"])))
    fig.legend(loc="lower center", ncol=4, fontsize=9, title=f"largest |pole| = {rho:.5f}", title_fontsize=9)
    fig.suptitle(TITLES[name])
    fig.tight_layout(rect=(0, 0.1, 1, 0.96))
    fig.savefig(out, dpi=110)
    plt.close(fig)


# ---------------------------------------------------------------------------------------
# Noisy closed loops


def unzipped(name: str, tmp: Path) -> Importer:
    target = tmp / name
    with zipfile.ZipFile(REPO / "dist" / f"{name}.fmu") as archive:
        archive.extractall(target)
    return Importer(target, read_model_description(str(target)))


RECORD = {
    "sbw": ["theta1", "theta2", "T_m1", "T_m2"],
    "lqg": ["u1", "u2", "theta1_meas", "theta2_meas", "theta1_hat", "theta2_hat", "T_ext_hat"],
}


def noisy_loop(sbw: Importer, lqg: Importer, kalman: bool, T_hum: float, T_ext: float, t_end: float) -> Trace:
    plant = {"K1": K_ARM}
    a = open_stage(sbw, "sbw", plant, {"u1": ("lqg", "u1"), "u2": ("lqg", "u2")})
    b = open_stage(
        lqg,
        "lqg",
        {**plant, "sigma_theta": SIGMA, "use_kalman": kalman},
        {"theta1": ("sbw", "theta1"), "theta2": ("sbw", "theta2")},
    )
    loop = CoSim([a, b], H)
    loop.initialize()

    def external(t: float) -> dict[str, dict[str, float]]:
        on = t >= T_ON - 1e-12
        return {"sbw": {"T_hum": T_hum if on else 0.0, "T_ext": T_ext if on else 0.0}}

    trace = loop.run(t_end, RECORD, external)
    sbw.free(a.inst)
    lqg.free(b.inst)
    return trace


def plot_noise(case: str, runs: dict[bool, Trace], title: str, out: Path) -> None:
    fig, axes = plt.subplots(3, 1, figsize=(10, 9.5), sharex=True)
    kf, raw = runs[True], runs[False]
    for ax, k in zip(axes[:2], ("1", "2")):
        inset = ax.inset_axes((0.36, 0.1 if case == "T_hum" else 0.45, 0.28, 0.45))
        for a in (ax, inset):
            a.plot(
                raw.t,
                raw[f"lqg.theta{k}_meas"],
                color="0.6",
                lw=0.7,
                label=f"θ{k}+v(n): without LQG (what its LQR sees)",
            )
            a.plot(kf.t, kf[f"lqg.theta{k}_meas"], color="C1", lw=0.6, alpha=0.7, label=f"θ{k}+v(n): with LQG (sensor)")
            a.plot(kf.t, kf[f"lqg.theta{k}_hat"], color="C0", lw=1.3, label=f"θ{k} estimation (Kalman)")
            a.plot(kf.t, kf[f"sbw.theta{k}"], "k--", lw=1.0, label=f"θ{k} true, with LQG")
            a.grid(alpha=0.3)
        window = (kf.t >= ZOOM[0]) & (kf.t <= ZOOM[1])
        level = float(np.mean(kf[f"sbw.theta{k}"][window]))
        inset.set_xlim(*ZOOM)
        inset.set_ylim(level - 4 * SIGMA, level + 4 * SIGMA)
        inset.tick_params(labelsize=7)
        inset.set_title(f"zoom {ZOOM[0]:.2f}-{ZOOM[1]:.2f} s, ±4σ", fontsize=7)
        ax.indicate_inset_zoom(inset, edgecolor="red")
        ax.set_ylabel(f"θ{k} [rad]")
        ax.legend(fontsize=8, loc="lower right" if case == "T_hum" else "upper right")
    ax = axes[2]
    ax.plot(raw.t, raw["lqg.u2"], color="0.65", lw=0.6, label="u2 without LQG (raw measurements)")
    ax.plot(kf.t, kf["lqg.u2"], color="C0", lw=1.0, label="u2 with LQG (Kalman)")
    ax.set_ylabel("road-wheel motor voltage u2 [V]")
    ax.set_xlabel("time [s]")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    fig.suptitle(title)
    fig.tight_layout()
    fig.savefig(out, dpi=110)
    plt.close(fig)


def write_rows(path: Path, header: Sequence[str], rows: Sequence[Sequence[object]]) -> None:
    with path.open("w", newline="") as f:
        w = csv.writer(f)
        w.writerow(header)
        w.writerows(rows)


def fmt(x: float) -> str:
    return f"{x:.9g}"


def main(argv: Sequence[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    add_output_options(parser, "lqg_figures")
    parser.add_argument("--stop-time", type=float, default=2.0, help="noisy runs [s]")
    args = parser.parse_args(argv)
    args.figures, args.data = output_folders(args, "lqg_figures")

    rows: list[list[object]] = []
    for name, sets in pole_zero_sets().items():
        plot_pole_zero(name, sets, args.figures / f"lqg_pz_{name}.png")
        for label, z in sets.items():
            for v in sorted(z, key=lambda v: (-abs(v), v.real, v.imag)):
                rows.append([name, label, fmt(v.real), fmt(v.imag), fmt(abs(v))])
        print(f"{name}: {len(sets['poles'])} poles, largest |z| {np.max(np.abs(sets['poles'])):.6f}")
    write_rows(args.data / "lqg_poles_zeros.csv", ["model", "set", "re", "im", "abs"], rows)

    # the documented range (test_lqg.py asserts the same)
    base = report()
    radius_rows: list[list[object]] = []
    j1, j2 = 0.04, 0.002048
    for f1, f2, sigma, ts, kalman in itertools.product(
        (0.5, 1, 2), (0.5, 1, 2), (1e-4, 1e-3, 1e-2), (5e-4, 1e-3, 2e-3), (True, False)
    ):
        r = report(
            f"J1={j1 * f1}", f"J2={j2 * f2}", f"sigma_theta={sigma}", f"Ts={ts}", f"use_kalman={str(kalman).lower()}"
        )
        rho = float(np.max(np.hypot(r["poles"][:, 0], r["poles"][:, 1])))
        radius_rows.append([f1, f2, sigma, ts, kalman, fmt(rho), fmt(-ts / math.log(rho))])
    write_rows(
        args.data / "lqg_pole_radius.csv",
        ["J1_factor", "J2_factor", "sigma_theta", "Ts", "use_kalman", "largest_abs_z", "slowest_tau_s"],
        radius_rows,
    )
    fig, (ax, ax_tau) = plt.subplots(2, 1, figsize=(9, 7), sharex=True)
    for kalman, style in (
        (True, {"marker": "o", "facecolors": "none", "edgecolors": "C0", "s": 40}),
        (False, {"marker": "x", "color": "C3", "s": 20}),
    ):
        sel = [r for r in radius_rows if r[4] is kalman]
        label = f"use_kalman = {str(kalman).lower()}"
        ax.scatter(range(len(sel)), [float(r[5]) for r in sel], label=label, **style)
        ax_tau.scatter(range(len(sel)), [1e3 * float(r[6]) for r in sel], label=label, **style)
    ax.axhline(1.0, color="k", lw=0.8)
    ax.set_ylabel("largest closed-loop |z|")
    rho_max = max(float(r[5]) for r in radius_rows)
    tau_max = max(float(r[6]) for r in radius_rows)
    ax.set_title(
        f"81 designs x 2 loops: all inside the unit circle; largest |z| = {rho_max:.5f}, "
        f"slowest tau = {tau_max * 1e3:.0f} ms"
    )
    ax_tau.set_ylabel("slowest time constant -Ts/ln|z| [ms]")
    ax_tau.set_xlabel("design: J1 x0.5/1/2 (slowest), J2 x0.5/1/2, sigma 1e-4/1e-3/1e-2, Ts 0.5/1/2 ms (fastest)")
    for a in (ax, ax_tau):
        a.grid(alpha=0.3)
        a.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(args.figures / "lqg_pole_radius.png", dpi=110)
    plt.close(fig)
    print(f"documented range: largest |z| {rho_max:.6f} (defaults {np.max(np.hypot(*base['poles'].T)):.6f})")

    summary: list[list[object]] = []
    with tempfile.TemporaryDirectory() as tmp:
        sbw = unzipped("SteerByWire", Path(tmp))
        lqg = unzipped("LqgController", Path(tmp))
        cases = {
            "T_hum": (1.0, 0.0, "Figure 4.9: simulation with LQG, input is the driver's torque (1 N m step at 0.05 s)"),
            "T_ext": (
                0.0,
                -10.0,
                "Figure 4.10: simulation with LQG, input is the external torque (-10 N m step at 0.05 s)",
            ),
        }
        for case, (t_hum, t_ext, title) in cases.items():
            runs = {kalman: noisy_loop(sbw, lqg, kalman, t_hum, t_ext, args.stop_time) for kalman in (True, False)}
            plot_noise(case, runs, title, args.figures / f"lqg_noise_{case}.png")
            header = [
                "use_kalman",
                "time",
                "theta1",
                "theta2",
                "theta1_meas",
                "theta2_meas",
                "theta1_hat",
                "theta2_hat",
                "u1",
                "u2",
                "T_m1",
            ]
            data_rows = []
            for kalman, tr in runs.items():
                cols = [
                    tr[k]
                    for k in (
                        "sbw.theta1",
                        "sbw.theta2",
                        "lqg.theta1_meas",
                        "lqg.theta2_meas",
                        "lqg.theta1_hat",
                        "lqg.theta2_hat",
                        "lqg.u1",
                        "lqg.u2",
                        "sbw.T_m1",
                    )
                ]
                for i, t in enumerate(tr.t):
                    data_rows.append([str(kalman).lower(), f"{t:.3f}", *(fmt(c[i]) for c in cols)])
                w = tr.t >= 1.0
                stats = [
                    float(np.var(tr[f"lqg.theta{k}_hat"][w] - tr[f"sbw.theta{k}"][w])) / SIGMA**2 for k in ("1", "2")
                ]
                stds = [float(np.std(tr[f"lqg.u{k}"][w])) for k in ("1", "2")]
                summary.append([case, str(kalman).lower(), *(fmt(s) for s in stats), *(fmt(s) for s in stds)])
                print(
                    f"{case} use_kalman={kalman}: var(err)/sigma^2 {stats[0]:.3f} {stats[1]:.3f}, "
                    f"voltage std {stds[0]:.3f} {stds[1]:.3f} V"
                )
            write_rows(args.data / f"lqg_noise_{case}.csv", header, data_rows)
        sbw.close()
        lqg.close()
    write_rows(
        args.data / "lqg_noise_summary.csv",
        ["case", "use_kalman", "var_err_theta1_over_sigma2", "var_err_theta2_over_sigma2", "std_u1_V", "std_u2_V"],
        summary,
    )
    return 0


if __name__ == "__main__":
    sys.exit(main())
