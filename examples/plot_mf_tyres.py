#!/usr/bin/env python3
"""Plots ``docs/data/tyre_mf_curves.csv`` (from ``cargo run --release --example
mf_tyre_curves``) into ``docs/figures/tyre_mf_<file>.png``: for each shipped ``.tir`` file,
side force against slip angle, longitudinal force against slip, self-aligning moment against
slip angle (three loads each) and the combined-slip curves, solid: the file through the
Magic Formula 6.1 / 5.2, dashed: the paper's tyre of that axle.

Usage: ``python examples/plot_mf_tyres.py [--data docs/data] [--out docs/figures]``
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

REPO = Path(__file__).resolve().parents[1]
STYLE = {"mf": "-", "paper": "--"}
LABEL = {"mf": "file (MF)", "paper": "paper tyre"}
LOAD_COLOURS = {"0.5": "tab:blue", "1": "tab:green", "1.5": "tab:red"}
COMBINED_COLOURS = {"2.000": "tab:blue", "4.000": "tab:green", "8.000": "tab:red"}

Curves = dict[tuple[str, ...], dict[str, np.ndarray]]


def read_curves(path: Path) -> dict[str, Curves]:
    """Curves of each file, keyed by (model, curve, load_factor, fz_N, alpha group)."""
    acc: dict[str, dict[tuple[str, ...], dict[str, list[float]]]] = defaultdict(lambda: defaultdict(lambda: defaultdict(list)))
    with path.open(newline="") as f:
        for row in csv.DictReader(f):
            group = row["alpha_deg"] if row["curve"] == "combined" else ""
            key = (row["model"], row["curve"], row["load_factor"], row["fz_N"], group)
            for column in ("alpha_deg", "kappa", "fx_N", "fy_N", "mz_Nm"):
                acc[row["file"]][key][column].append(float(row[column]))
    return {name: {k: {c: np.array(v) for c, v in cols.items()} for k, cols in curves.items()} for name, curves in acc.items()}


def plot_file(name: str, curves: Curves, out: Path) -> Path:
    fig, axes = plt.subplots(2, 2, figsize=(11, 8))
    (ax_fy, ax_fx), (ax_mz, ax_comb) = axes
    for (model, curve, lf, fz, group), c in sorted(curves.items()):
        style = STYLE[model]
        if curve == "fy_alpha":
            label = f"{LABEL[model]}, {float(fz):.0f} N"
            ax_fy.plot(c["alpha_deg"], c["fy_N"], style, color=LOAD_COLOURS[lf], label=label)
            ax_mz.plot(c["alpha_deg"], -c["mz_Nm"], style, color=LOAD_COLOURS[lf], label=label)
        elif curve == "fx_kappa":
            ax_fx.plot(c["kappa"], c["fx_N"], style, color=LOAD_COLOURS[lf], label=f"{LABEL[model]}, {float(fz):.0f} N")
        else:
            ax_comb.plot(c["fx_N"], c["fy_N"], style, color=COMBINED_COLOURS[group], label=f"{LABEL[model]}, alpha = {float(group):g} deg")
    ax_fy.set(xlabel="slip angle alpha [deg]", ylabel="side force Fy [N]", title="pure side slip")
    ax_fx.set(xlabel="longitudinal slip kappa [1]", ylabel="longitudinal force Fx [N]", title="pure longitudinal slip")
    ax_mz.set(xlabel="slip angle alpha [deg]", ylabel="self-aligning moment -Mz [N m]", title="aligning moment")
    ax_comb.set(xlabel="Fx [N]", ylabel="Fy [N]", title="combined slip: kappa swept at fixed alpha, FNOMIN")
    for ax in axes.flat:
        ax.grid(True, alpha=0.3)
        ax.legend(fontsize=7)
    fig.suptitle(f"{name}: mu = 0.85 (solid: the file, dashed: the paper's tyre)")
    fig.tight_layout()
    path = out / f"tyre_mf_{Path(name).stem}.png"
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def main(argv: Sequence[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--data", type=Path, default=REPO / "docs" / "data", help="directory with tyre_mf_curves.csv")
    parser.add_argument("--out", type=Path, default=REPO / "docs" / "figures", help="directory for the PNGs")
    args = parser.parse_args(argv)
    source = args.data / "tyre_mf_curves.csv"
    if not source.is_file():
        parser.error(f"missing {source}: run `cargo run --release --example mf_tyre_curves` first")
    args.out.mkdir(parents=True, exist_ok=True)
    for name, curves in read_curves(source).items():
        print(f"wrote {plot_file(name, curves, args.out)}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
