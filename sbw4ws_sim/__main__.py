"""Command line of the master: ``python -m sbw4ws_sim --help``."""

from __future__ import annotations

import argparse
import sys
from dataclasses import replace
from pathlib import Path

from .master import SimulationError
from .roads import ROADS
from .scenarios import ARCHITECTURES, MANEUVERS, MODES, Result, Scenario, default_set, run


def _arguments(argv: list[str] | None) -> argparse.Namespace:
    p = argparse.ArgumentParser(
        prog="python -m sbw4ws_sim",
        description="Runs the steer-by-wire, four-wheel-steered car (dist/*.fmu wired by "
        "modelDescription/SbwVehicle.ssd). Without options: the ISO 3888-1 lane change at "
        "60 km/h on dry asphalt for FrontOnly, Horiuchi and HoriuchiGuard.",
    )
    p.add_argument("--maneuver", choices=MANEUVERS, help="run one scenario with this manoeuvre")
    p.add_argument("--speed", type=float, default=60.0, help="speed [km/h] (default 60)")
    p.add_argument("--road", choices=ROADS, default="dry_asphalt", help="road of Table 4.3")
    p.add_argument("--architecture", choices=ARCHITECTURES, default="SteerByWire")
    p.add_argument("--mode", choices=list(MODES) + ["all"], default="all", help="4WS mode, or all three")
    p.add_argument("--amplitude", type=float, help="road-wheel amplitude [deg] of open-loop manoeuvres")
    p.add_argument("--duration", type=float, default=10.0, help="simulated time [s]")
    p.add_argument("--out", type=Path, default=Path("out"), help="folder for CSV and PNG files")
    p.add_argument("--no-plots", action="store_true", help="write CSV only")
    p.add_argument("--list-roads", action="store_true", help="print the road presets and exit")
    return p.parse_args(argv)


def _scenarios(a: argparse.Namespace) -> list[Scenario]:
    if a.maneuver is None and a.mode == "all" and a.speed == 60.0 and a.road == "dry_asphalt":
        return default_set()
    base = Scenario(maneuver=a.maneuver or "DoubleLaneChange", speed_kmh=a.speed, road=a.road,
                    architecture=a.architecture, amplitude_deg=a.amplitude, duration=a.duration)
    modes = list(MODES) if a.mode == "all" else [a.mode]
    return [replace(base, mode=m) for m in modes]


def _table(results: list[Result]) -> str:
    keys = list(results[0].summary())
    header = f"{'mode':<15}" + "".join(f"{k:>22}" for k in keys)
    rows = [header, "-" * len(header)]
    for r in results:
        rows.append(f"{r.scenario.mode:<15}" + "".join(f"{v:>22.3f}" for v in r.summary().values()))
    return "\n".join(rows)


def main(argv: list[str] | None = None) -> int:
    if (argv := sys.argv[1:] if argv is None else argv)[:1] == ["sweep"]:  # sbw4ws-sim sweep: sbw4ws_sim/sweep/cli.py
        return __import__("sbw4ws_sim.sweep.cli", fromlist=["main"]).main(argv[1:])
    a = _arguments(argv)
    if a.list_roads:
        for r in ROADS.values():
            print(f"{r.name:<24} mu {r.mu_low:.2f}-{r.mu_high:.2f} (uses {r.mu:.3f})  {r.description}")
        return 0
    results = []
    for scenario in _scenarios(a):
        print(f"running {scenario.label}", file=sys.stderr)
        try:
            result = run(scenario, progress=True)
        except (SimulationError, FileNotFoundError, ValueError) as error:
            print(f"error: {error}", file=sys.stderr)
            return 1
        result.write_csv(a.out / f"{scenario.label}.csv")
        results.append(result)
    if not a.no_plots:
        from .plots import plot_comparison

        plot_comparison(results, a.out / "comparison.png")
    print(_table(results))
    print(f"\nCSV and plots in {a.out}/")
    return 0


if __name__ == "__main__":
    sys.exit(main())
