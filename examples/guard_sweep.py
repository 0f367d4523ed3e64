"""The 4WS guard's effect over the steering amplitude, in the whole car, as a sweep
(sbw4ws_sim.sweep on a local Dask cluster, or ``--serial``): an FMVSS 126 sine with dwell
(Driver ``SineWithDwell``, 0.7 Hz from 1 s, 0.5 s dwell) of road-wheel amplitude 0.03-0.10 rad
at 72 and 90 km/h (20 and 25 m/s) on mu 0.5, FrontOnly, Horiuchi and HoriuchiGuard, the
driver holding the speed. This is the amplitude sweep of examples/four_ws_figures.py
(Vehicle4WS + FourWsController alone, the front angle imposed) with the steering chain in
the loop: the driver's arm, the steer-by-wire with LQG and the 4WS controller between the
command and the road wheels.

Writes guard_sweep.csv (one row per case) and guard_sweep.png (the guard's change of the
peaks against Horiuchi) to out/guard_sweep/ (``--docs``: docs/data and docs/figures) and
prints the table.

    .venv/bin/python examples/guard_sweep.py [--serial] [--docs]
"""

from __future__ import annotations

import argparse
import csv
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

REPO = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(REPO))

from sbw4ws_sim import sweep  # noqa: E402
from sbw4ws_sim.paths import add_output_options, output_folders  # noqa: E402

AMPLITUDES = (0.03, 0.04, 0.05, 0.06, 0.07, 0.08, 0.10)
GRID = {"maneuver": "SineWithDwell", "mu": [0.5], "mode": "all", "duration": [6.0]}
PEAKS = (("peak_sideslip_deg", "sideslip"), ("peak_yaw_rate_degps", "yaw rate"), ("peak_ay", "ay"))
COLUMNS = ("speed_kmh", "driver.amplitude", "mode", "status", "peak_sideslip_deg", "peak_yaw_rate_degps", "peak_ay",
           "yaw_ratio_1s", "yaw_ratio_1_75s", "guard_samples")

Row = dict[str, object]


def change(guard: Row, plain: Row, metric: str) -> float:
    """HoriuchiGuard against Horiuchi [%]."""
    return 100.0 * (float(guard[metric]) / float(plain[metric]) - 1.0)  # type: ignore[arg-type]


def table(rows: list[Row]) -> tuple[str, list[tuple[float, float, dict[str, float]]]]:
    by = {(r["speed_kmh"], r["driver.amplitude"], r["mode"]): r for r in rows}
    keys = sorted({(float(r["speed_kmh"]), float(r["driver.amplitude"])) for r in rows})  # type: ignore[arg-type]
    lines = ["| speed | amplitude [rad] | guard samples | sideslip | yaw rate | ay | FMVSS 126 yaw ratio +1 s "
             "(FrontOnly / Horiuchi / HoriuchiGuard) |", "|---|---|---|---|---|---|---|"]
    changes = []
    for v, amplitude in keys:
        guard, plain = by[(v, amplitude, "HoriuchiGuard")], by[(v, amplitude, "Horiuchi")]
        c = {name: change(guard, plain, metric) for metric, name in PEAKS}
        changes.append((v, amplitude, c))
        ratios = " / ".join(_percent(by[(v, amplitude, m)]["yaw_ratio_1s"]) for m in ("FrontOnly", "Horiuchi", "HoriuchiGuard"))
        lines.append(f"| {v:g} km/h | {amplitude:.2f} | {guard['guard_samples']} | "
                     + " | ".join(f"{c[n]:+.1f} %" for _, n in PEAKS) + f" | {ratios} |")
    return "\n".join(lines), changes


def _percent(value: object) -> str:
    return "–" if value is None else f"{100 * float(value):.0f} %"  # type: ignore[arg-type]


def figure(changes: list[tuple[float, float, dict[str, float]]], path: Path) -> None:
    speeds = sorted({v for v, _, _ in changes})
    fig, axes = plt.subplots(1, len(speeds), figsize=(6 * len(speeds), 4.5), sharey=True, squeeze=False)
    for ax, v in zip(axes[0], speeds):
        sel = [(a, c) for s, a, c in changes if s == v]
        for _, name in PEAKS:
            ax.plot([a for a, _ in sel], [c[name] for _, c in sel], "o-", label=f"peak {name}")
        ax.axhspan(-25, -10, color="0.85", label='Wideberg: "10 to 25 percent"')
        ax.axhline(0, color="k", lw=0.8)
        ax.set_xlabel("road-wheel amplitude [rad]")
        ax.set_title(f"{v:g} km/h, mu 0.5")
        ax.grid(alpha=0.3)
    axes[0][0].set_ylabel("HoriuchiGuard against Horiuchi [%]")
    axes[0][0].legend(fontsize=8)
    fig.suptitle("The guard's change of the peaks in the whole car, sine with dwell 0.7 Hz")
    fig.tight_layout()
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=110)
    plt.close(fig)


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--out", type=Path, default=REPO / "out" / "guard_sweep" / "sweep", help="the sweep's results folder")
    add_output_options(p, "guard_sweep")
    p.add_argument("--speeds", default="72,90", help="km/h (default 72,90)")
    p.add_argument("--amplitudes", default=",".join(f"{x:g}" for x in AMPLITUDES),
                   help="road-wheel amplitudes [rad] (default 0.03-0.10)")
    p.add_argument("--serial", action="store_true", help="run in this process instead of a local cluster")
    a = p.parse_args(argv)
    figures, data = output_folders(a, "guard_sweep")
    try:
        grid = {**GRID, "speed_kmh": a.speeds, "driver.amplitude": a.amplitudes}
        result = sweep.run(grid, a.out, serial=a.serial, progress=True)
    except ValueError as error:
        print(f"error: {error}", file=sys.stderr)
        return 2
    if result.failed:
        raise SystemExit(f"{len(result.failed)} cases failed, e.g. {result.failed[0]['reason']}")
    with (data / "guard_sweep.csv").open("w", newline="") as f:
        writer = csv.writer(f)
        writer.writerow(COLUMNS)
        for r in result.rows:
            writer.writerow(["" if r[c] is None else f"{r[c]:.6g}" if isinstance(r[c], float) else r[c] for c in COLUMNS])
    text, changes = table(result.rows)
    figure(changes, figures / "guard_sweep.png")
    print(f"HoriuchiGuard against Horiuchi, whole car ({result.runner} runner):\n{text}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
