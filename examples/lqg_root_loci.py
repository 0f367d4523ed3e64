"""Root loci of the steer-by-wire system (the thesis's figures 4.7 and 4.8), in the z-plane
at Ts = 1 ms, from the design the LqgController computes (``lqg_design`` example):

- figure 4.7, the SBW model under a proportional road-wheel position loop
  ``u2 = -k theta2`` (the plant's own poles moving with the loop gain k);
- figure 4.8, the SBW model with LQG: the closed loop with the LQR gain scaled by s, from
  s = 0.05 to 1.5 (s = 1 is the design).

    cargo build --release --example lqg_design
    .venv/bin/python examples/lqg_root_loci.py
"""

from __future__ import annotations

import argparse
import csv
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

REPO = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(REPO / "examples"))

from lqg_figures import THETA2, kalman_loop, report  # noqa: E402

from sbw4ws_sim.paths import add_output_options, output_folders  # noqa: E402


def sbw_locus(gains: np.ndarray) -> np.ndarray:
    """Poles of Ad - k Bd[:, u2] e_theta2' for each gain k (rows)."""
    r = report()
    ad, bd = np.asarray(r["Ad"]), np.asarray(r["Bd"])
    e = np.zeros(6)
    e[THETA2] = 1.0
    return np.array([np.linalg.eigvals(ad - k * np.outer(bd[:, 2], e)) for k in gains])


def lqg_locus(scales: np.ndarray) -> np.ndarray:
    """Poles of the LQG loop with the LQR gain K scaled by s (rows)."""
    r = report()
    k = np.asarray(r["K"])
    rows = []
    for s in scales:
        scaled = dict(r)
        scaled["K"] = s * k
        rows.append(np.linalg.eigvals(kalman_loop(scaled)[0]))
    return np.array(rows)


def plot(locus: np.ndarray, parameter: np.ndarray, mark: int, title: str, label: str, out: Path) -> None:
    fig, (ax, zoom) = plt.subplots(1, 2, figsize=(12, 6))
    phi = np.linspace(0, 2 * np.pi, 400)
    for a in (ax, zoom):
        a.plot(np.cos(phi), np.sin(phi), "k-", lw=0.8)
        sc = a.scatter(locus.real.ravel(), locus.imag.ravel(), c=np.repeat(parameter, locus.shape[1]),
                       s=6, cmap="viridis")
        a.scatter(locus[0].real, locus[0].imag, marker="x", color="k", s=40, label=f"{label} = {parameter[0]:g}")
        a.scatter(locus[mark].real, locus[mark].imag, marker="o", facecolors="none", edgecolors="r", s=60,
                  label=f"{label} = {parameter[mark]:g}")
        a.set_aspect("equal")
        a.grid(alpha=0.3)
        a.set_xlabel("Re z")
        a.set_ylabel("Im z")
    ax.set_xlim(-1.2, 1.2)
    ax.set_ylim(-1.2, 1.2)
    slow = locus[np.abs(locus - 1) < 0.3]
    half = max(0.02, 1.2 * float(np.max(np.abs(slow - 1)))) if slow.size else 0.1
    zoom.set_xlim(1 - 1.8 * half, 1 + 0.2 * half)
    zoom.set_ylim(-half, half)
    zoom.set_title("near z = 1")
    ax.set_title("z-plane, Ts = 1 ms")
    ax.legend(loc="lower left", fontsize=8)
    fig.colorbar(sc, ax=[ax, zoom], label=label, shrink=0.8)
    fig.suptitle(title)
    fig.savefig(out, dpi=110)
    plt.close(fig)


def main() -> int:
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    add_output_options(p, "lqg_root_loci")
    a = p.parse_args()
    a.figures, a.data = output_folders(a, "lqg_root_loci")
    gains = np.linspace(0.0, 20.0, 201)
    scales = np.linspace(0.05, 1.5, 146)
    sbw, lqg = sbw_locus(gains), lqg_locus(scales)
    plot(sbw, gains, 50, "Figure 4.7: SBW model root locus, u2 = -k theta2", "k [V/rad]",
         a.figures / "lqg_root_locus_sbw.png")
    design = int(np.argmin(np.abs(scales - 1.0)))
    plot(lqg, scales, design, "Figure 4.8: SBW model with LQG, LQR gain scaled by s", "s",
         a.figures / "lqg_root_locus_lqg.png")
    a.data.mkdir(parents=True, exist_ok=True)
    with (a.data / "lqg_root_loci.csv").open("w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["locus", "parameter", "largest_abs_z"])
        w.writerows(["sbw", k, float(np.max(np.abs(z)))] for k, z in zip(gains, sbw))
        w.writerows(["lqg", s, float(np.max(np.abs(z)))] for s, z in zip(scales, lqg))
    unstable = scales[np.max(np.abs(lqg), axis=1) >= 1.0]
    print(f"LQG loop: largest |z| at s = 1: {np.max(np.abs(lqg[design])):.6f}; "
          f"unstable for s in {unstable.min():.2f}..{unstable.max():.2f}" if unstable.size else
          f"LQG loop: stable for every s in {scales[0]:g}..{scales[-1]:g} (largest |z| at s = 1: {np.max(np.abs(lqg[design])):.6f})")
    return 0


if __name__ == "__main__":
    sys.exit(main())
