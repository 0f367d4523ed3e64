"""ISO 3888-1 double lane change on a road of Table 4.3 at increasing speeds, for the three
steering systems: which stay in the lane. Writes docs/data/lane_change_<road>.csv and prints
the table.

    .venv/bin/python examples/lane_change_limits.py [--road wet_asphalt] [--speeds 50 60 70 80]
"""

from __future__ import annotations

import argparse
import csv
import sys
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(REPO))

from sbw4ws_sim import Scenario, run  # noqa: E402
from sbw4ws_sim.paths import add_output_options, output_folders  # noqa: E402
from sbw4ws_sim.roads import ROADS, road  # noqa: E402
from sbw4ws_sim.scenarios import MODES  # noqa: E402


def sweep(road_name: str, speeds: list[float]) -> list[dict[str, float | str]]:
    """One row per (speed, mode) with the run's summary."""
    rows: list[dict[str, float | str]] = []
    for speed in speeds:
        for mode in MODES:
            summary = run(Scenario(speed_kmh=speed, road=road_name, mode=mode, )).summary()
            rows.append({"speed [km/h]": speed, "mode": mode, **summary})
            print(f"{speed:6.0f} km/h  {mode:<14} cones hit {summary['cones hit']:.0f}  "
                  f"path error {summary['path error [m]']:.2f} m  peak sideslip {summary['peak sideslip [deg]']:.2f} deg",
                  flush=True)
    return rows


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--road", choices=ROADS, default="wet_asphalt")
    p.add_argument("--speeds", type=float, nargs="+", default=[50, 60, 70, 80])
    add_output_options(p, "lane_change_limits")
    a = p.parse_args()
    print(f"ISO 3888-1 lane change on {a.road} (mu {road(a.road).mu:.3f})")
    rows = sweep(a.road, a.speeds)
    _, data = output_folders(a, "lane_change_limits")
    path = data / f"lane_change_{a.road}.csv"
    with path.open("w", newline="") as f:
        writer = csv.DictWriter(f, fieldnames=list(rows[0]))
        writer.writeheader()
        writer.writerows(rows)
    print(f"wrote {path}")


if __name__ == "__main__":
    main()
