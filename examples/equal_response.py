#!/usr/bin/env python3
"""The guard against Horiuchi at equal response, beside the equal-amplitude comparison
(Wideberg's "10 to 25 percent more lateral stability than a conventional system with 4WS").

1. Sine with dwell (the manoeuvre of ``four_ws_figures.py``: 0.7 Hz, 500 ms dwell, 20 m/s,
   mu 0.5, Vehicle4WS + FourWsController) over the front amplitude. Response as FMVSS 126
   defines it: the lateral displacement of the CG 1.07 s after the beginning of steer. For
   each amplitude of HoriuchiGuard the Horiuchi amplitude that gives the same displacement is
   found by linear interpolation on the Horiuchi curve, and the peaks are compared there.
2. ISO 3888-1 lane change, five-FMU master (Driver closed loop on the course, steer-by-wire
   with LQG), wet asphalt: both systems follow the same course, so the path is matched by
   the driver; the table gives the largest distance between the two paths, the peaks and
   the path errors.

Writes ``docs/data/four_ws_equal_response.csv`` (sine with dwell),
``docs/data/four_ws_lane_change_matched.csv`` and ``docs/figures/four_ws_equal_response.png``.

Needs ``make fmus``. Usage: ``.venv/bin/python examples/equal_response.py``
"""

from __future__ import annotations

import csv
import sys
import tempfile
from multiprocessing import Pool
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

REPO = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(REPO))
sys.path.insert(0, str(REPO / "examples"))
import four_ws_figures as swd  # noqa: E402

from sbw4ws_sim import Scenario, run  # noqa: E402

AMPLITUDES = tuple(np.round(np.arange(0.03, 0.1001, 0.005), 3))
MODES = ("Horiuchi", "HoriuchiGuard")
T_DISPLACEMENT = 0.5 + 1.07  # s: beginning of steer + 1.07 s (FMVSS 126)
LANE_SPEEDS = (50.0, 60.0, 65.0)  # km/h
LANE_ROAD = "wet_asphalt"


def sine_with_dwell_sweep() -> list[dict[str, float]]:
    """Per (mode, amplitude): displacement at 1.07 s, peak |beta|, |r|, |vy|."""
    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        vehicle, fws = swd.open_vehicle_and_controller(Path(tmp))
        for mode in MODES:
            for a in AMPLITUDES:
                tr = swd.run(vehicle, fws, mode, swd.V, float(a))
                rows.append(
                    {
                        "mode": mode,
                        "amplitude [rad]": float(a),
                        "displacement [m]": float(np.interp(T_DISPLACEMENT, tr.t, tr["car.y"])),
                        **{f"peak {k}": float(np.max(np.abs(tr[f"car.{k}"]))) for k in ("beta", "yaw_rate", "vy")},
                    }
                )
        fws.close()
        vehicle.close()
    return rows


def matched(rows: list[dict[str, float]]) -> list[dict[str, float]]:
    """For each guard amplitude: Horiuchi interpolated at the guard's displacement."""
    hor = [r for r in rows if r["mode"] == "Horiuchi"]
    d_h = np.array([r["displacement [m]"] for r in hor])
    out = []
    for g in (r for r in rows if r["mode"] == "HoriuchiGuard"):
        same = next(r for r in hor if r["amplitude [rad]"] == g["amplitude [rad]"])
        d = g["displacement [m]"]
        inside = d_h.min() <= d <= d_h.max() and bool(np.all(np.diff(d_h) > 0))
        row = {"amplitude [rad]": g["amplitude [rad]"], "displacement [m]": d, "Horiuchi displacement [m]": same["displacement [m]"]}
        for k in ("beta", "yaw_rate", "vy"):
            at_equal = float(np.interp(d, d_h, [r[f"peak {k}"] for r in hor])) if inside else float("nan")
            row[f"guard peak {k}"] = g[f"peak {k}"]
            row[f"change {k} equal amplitude [%]"] = 100.0 * (g[f"peak {k}"] / same[f"peak {k}"] - 1.0)
            row[f"change {k} equal displacement [%]"] = 100.0 * (g[f"peak {k}"] / at_equal - 1.0)
        row["Horiuchi amplitude at equal displacement [rad]"] = (
            float(np.interp(d, d_h, [r["amplitude [rad]"] for r in hor])) if inside else float("nan")
        )
        out.append(row)
    return out


def lane_change(job: tuple[float, str]) -> dict[str, object]:
    speed, mode = job
    result = run(Scenario(speed_kmh=speed, road=LANE_ROAD, mode=mode, duration=9.0))
    return {"speed": speed, "mode": mode, "x": result.data["vehicle.x"], "y": result.data["vehicle.y"], **result.summary()}


def lane_change_table() -> list[dict[str, float | str]]:
    with Pool(2) as pool:
        runs = pool.map(lane_change, [(v, m) for v in LANE_SPEEDS for m in MODES])
    rows: list[dict[str, float | str]] = []
    for v in LANE_SPEEDS:
        h, g = (next(r for r in runs if r["speed"] == v and r["mode"] == m) for m in MODES)
        gap = float(np.max(np.abs(np.interp(h["x"], g["x"], g["y"]) - h["y"])))
        for r in (h, g):
            rows.append({"speed [km/h]": v, "mode": r["mode"], "largest path gap [m]": gap,
                         **{k: r[k] for k in ("peak sideslip [deg]", "peak yaw rate [deg/s]", "peak ay [m/s2]", "path error [m]", "cone hit")}})  # fmt: skip
    return rows


def write(path: Path, rows: list[dict]) -> None:
    with path.open("w", newline="") as f:
        writer = csv.DictWriter(f, fieldnames=list(rows[0]))
        writer.writeheader()
        for row in rows:
            writer.writerow({k: (f"{v:.5g}" if isinstance(v, float) else v) for k, v in row.items()})


def main() -> None:
    rows = sine_with_dwell_sweep()
    table = matched(rows)
    write(REPO / "docs" / "data" / "four_ws_equal_response.csv", table)
    lanes = lane_change_table()
    write(REPO / "docs" / "data" / "four_ws_lane_change_matched.csv", lanes)
    fig, ax = plt.subplots(figsize=(7.5, 4.8))
    for mode, color in (("Horiuchi", "C0"), ("HoriuchiGuard", "C2")):
        sel = [r for r in rows if r["mode"] == mode]
        ax.plot([r["displacement [m]"] for r in sel], np.degrees([r["peak beta"] for r in sel]), "o-", color=color, label=mode)
    ax.set(xlabel="lateral displacement 1.07 s after the beginning of steer [m] (FMVSS 126)", ylabel="peak |beta| [deg]",
           title=f"Sine with dwell, {swd.V:.0f} m/s, mu {swd.MU}: peak sideslip at equal response")  # fmt: skip
    ax.grid(True)
    ax.legend()
    fig.tight_layout()
    fig.savefig(REPO / "docs" / "figures" / "four_ws_equal_response.png", dpi=120)
    for r in table:
        print(", ".join(f"{k} {v:.4g}" for k, v in r.items()))
    for r in lanes:
        print(", ".join(f"{k} {v:.4g}" if isinstance(v, float) else f"{k} {v}" for k, v in r.items()))


if __name__ == "__main__":
    main()
