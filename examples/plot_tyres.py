#!/usr/bin/env python3
"""Plots the tyre curves that ``cargo run --release --example tyre_curves`` writes to
docs/data/ into docs/figures/tyre_*.png.

Figures (front tyre of the default car, solid: Magic Formula, dashed: Dugoff):

- ``tyre_fy_alpha_load.png``: side force versus slip angle at 0.5, 1 and 1.5 times the
  static wheel load (mu 0.85), with the Magic Formula peaks marked and Wideberg's
  "peak at about 4 to 6 degrees" band shaded;
- ``tyre_fx_kappa_load.png``: longitudinal force versus slip ratio, braking and driving;
- ``tyre_mz_alpha_load.png``: aligning moment (plotted as ``-Mz``, the self-aligning
  sense) versus slip angle;
- ``tyre_fy_alpha_mu.png``: side force versus slip angle for mu 0.2, 0.4, 0.6, 0.8 at the
  static load.

Usage: ``python examples/plot_tyres.py [--data docs/data] [--out docs/figures]``
"""

from __future__ import annotations

import argparse
import csv
from collections import defaultdict
from collections.abc import Sequence
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from sbw4ws_sim.paths import add_output_options, output_folders  # noqa: E402

REPO = Path(__file__).resolve().parents[1]
MODELS = ("MagicFormula", "Dugoff")
STYLE = {"MagicFormula": "-", "Dugoff": "--"}
LABEL = {"MagicFormula": "Magic Formula", "Dugoff": "Dugoff"}

Table = dict[str, np.ndarray]


def read_csv(path: Path) -> list[dict[str, str]]:
    with path.open(newline="") as f:
        return list(csv.DictReader(f))


def group(rows: list[dict[str, str]], keys: Sequence[str], columns: Sequence[str]) -> dict[tuple[str, ...], Table]:
    """Rows grouped by ``keys``; each group's ``columns`` as float arrays."""
    acc: dict[tuple[str, ...], dict[str, list[float]]] = defaultdict(lambda: defaultdict(list))
    for row in rows:
        k = tuple(row[key] for key in keys)
        for c in columns:
            acc[k][c].append(float(row[c]))
    return {k: {c: np.array(v) for c, v in cols.items()} for k, cols in acc.items()}


def finish(fig: plt.Figure, ax: plt.Axes, path: Path) -> None:
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=8, ncol=2)
    fig.tight_layout()
    fig.savefig(path, dpi=130)
    plt.close(fig)
    print(f"wrote {path}")


def plot_fy_load(data: Path, out: Path) -> None:
    curves = group(read_csv(data / "tyre_fy_alpha_load.csv"), ("model", "load_factor", "fz_N"), ("alpha_deg", "fy_N"))
    fig, ax = plt.subplots(figsize=(7.5, 4.8))
    ax.axvspan(4.0, 6.0, color="0.85", label="Wideberg: peak at 4-6 deg")
    colors = {"0.5": "tab:blue", "1": "tab:green", "1.5": "tab:red"}
    for (model, lf, fz), c in sorted(curves.items()):
        keep = c["alpha_deg"] >= 0.0
        a, fy = c["alpha_deg"][keep], c["fy_N"][keep]
        ax.plot(a, fy, STYLE[model], color=colors[lf], label=f"{LABEL[model]}, Fz = {float(fz):.0f} N ({lf} x static)")
        if model == "MagicFormula":
            i = int(np.argmax(fy))
            ax.plot(a[i], fy[i], "o", color=colors[lf], ms=5)
            ax.annotate(f"{a[i]:.1f} deg", (a[i], fy[i]), textcoords="offset points", xytext=(4, 6), fontsize=8)
    ax.set_xlabel("slip angle alpha [deg]")
    ax.set_ylabel("side force Fy [N]")
    ax.set_title("Front tyre, pure side slip, mu = 0.85 (dots: Magic Formula peaks)")
    ax.set_xlim(0, 20)
    finish(fig, ax, out / "tyre_fy_alpha_load.png")


def plot_fx_load(data: Path, out: Path) -> None:
    curves = group(read_csv(data / "tyre_fx_kappa_load.csv"), ("model", "load_factor", "fz_N"), ("kappa", "fx_N"))
    fig, ax = plt.subplots(figsize=(7.5, 4.8))
    colors = {"0.5": "tab:blue", "1": "tab:green", "1.5": "tab:red"}
    for (model, lf, fz), c in sorted(curves.items()):
        ax.plot(c["kappa"], c["fx_N"], STYLE[model], color=colors[lf], label=f"{LABEL[model]}, {float(fz):.0f} N")
    ax.axhline(0.0, color="k", lw=0.6)
    ax.axvline(0.0, color="k", lw=0.6)
    ax.set_xlabel("longitudinal slip kappa [1]  (-1: locked wheel)")
    ax.set_ylabel("longitudinal force Fx [N]")
    ax.set_title("Front tyre, pure longitudinal slip, mu = 0.85")
    finish(fig, ax, out / "tyre_fx_kappa_load.png")


def plot_mz_load(data: Path, out: Path) -> None:
    curves = group(read_csv(data / "tyre_mz_alpha_load.csv"), ("model", "load_factor", "fz_N"), ("alpha_deg", "mz_Nm"))
    fig, ax = plt.subplots(figsize=(7.5, 4.8))
    colors = {"0.5": "tab:blue", "1": "tab:green", "1.5": "tab:red"}
    for (model, lf, fz), c in sorted(curves.items()):
        keep = c["alpha_deg"] >= 0.0
        ax.plot(c["alpha_deg"][keep], -c["mz_Nm"][keep], STYLE[model], color=colors[lf], label=f"{LABEL[model]}, {float(fz):.0f} N")
    ax.set_xlabel("slip angle alpha [deg]")
    ax.set_ylabel("self-aligning moment -Mz [N m]")
    ax.set_title("Front tyre, aligning moment (trail falls to 0 at the force peak), mu = 0.85")
    ax.set_xlim(0, 20)
    finish(fig, ax, out / "tyre_mz_alpha_load.png")


def plot_fy_mu(data: Path, out: Path) -> None:
    curves = group(read_csv(data / "tyre_fy_alpha_mu.csv"), ("model", "mu"), ("alpha_deg", "fy_N"))
    fig, ax = plt.subplots(figsize=(7.5, 4.8))
    colors = {"0.2": "tab:blue", "0.4": "tab:orange", "0.6": "tab:green", "0.8": "tab:red"}
    for (model, mu), c in sorted(curves.items()):
        keep = c["alpha_deg"] >= 0.0
        a, fy = c["alpha_deg"][keep], c["fy_N"][keep]
        ax.plot(a, fy, STYLE[model], color=colors[mu], label=f"{LABEL[model]}, mu = {mu}")
        if model == "MagicFormula":
            i = int(np.argmax(fy))
            ax.plot(a[i], fy[i], "o", color=colors[mu], ms=5)
    ax.set_xlabel("slip angle alpha [deg]")
    ax.set_ylabel("side force Fy [N]")
    ax.set_title("Front tyre at its static load: road friction (same stiffness, lower peak)")
    ax.set_xlim(0, 20)
    finish(fig, ax, out / "tyre_fy_alpha_mu.png")


def main(argv: Sequence[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--data", type=Path, default=REPO / "docs" / "data", help="directory with the tyre_*.csv files")
    add_output_options(parser, "plot_tyres", data=False)
    args = parser.parse_args(argv)
    args.out, _ = output_folders(args, "plot_tyres")
    missing = [n for n in ("tyre_fy_alpha_load.csv", "tyre_fx_kappa_load.csv", "tyre_mz_alpha_load.csv", "tyre_fy_alpha_mu.csv") if not (args.data / n).is_file()]
    if missing:
        parser.error(f"missing {missing} in {args.data}: run `cargo run --release --example tyre_curves` first")
    plot_fy_load(args.data, args.out)
    plot_fx_load(args.data, args.out)
    plot_mz_load(args.data, args.out)
    plot_fy_mu(args.data, args.out)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
