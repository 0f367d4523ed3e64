"""The saturation guard in the whole car (five-FMU master, steer-by-wire with LQG, the
Driver in closed loop): no limit cycle in a steady turn, and never worse than Horiuchi.

* Steady turn: ISO 4138 constant radius 40 m, 12 s, on dry asphalt at 50 km/h (ay 4.8 m/s²,
  0.73 of mu g, the most loaded wheel over its eq. 1.22 allowance) and wet asphalt at
  45 km/h (ay 3.9 m/s², 0.76 of mu g). Over the last 5 s: peak-to-peak of ``beta`` below
  0.01 deg and of ``ay`` below 0.02 m/s² (measured 0.001 deg and 0.003 m/s²; the old cut,
  hold, restore guard cycled with 0.157 m/s² and spikes), no guard switching on in that
  window, the guard acting (at least one wheel offset at the end), and the steady sideslip
  no worse than Horiuchi's by more than 0.02 deg (measured 0.005 and 0.004 deg). The speeds
  up to the limit are in docs/data/four_ws_steady_turn.csv (examples/guard_steady_turn.py).
* Lane change: ISO 3888-1 at 60 km/h on wet asphalt (the limit of docs/results.md §8): the
  guard's peak sideslip at most 2 % + 0.05 deg above Horiuchi's, on the same course.
"""

from __future__ import annotations

import sys

import numpy as np
import pytest
from conftest import REPO_ROOT

sys.path.insert(0, str(REPO_ROOT))

from sbw4ws_sim import Scenario, run  # noqa: E402
from sbw4ws_sim.car.scenarios import WHEELS  # noqa: E402

WINDOW = 5.0  # s
STEADY = {"dry_asphalt": 50.0, "wet_asphalt": 45.0}  # km/h on the 40 m circle


def steady_turn(road: str, mode: str) -> dict[str, float]:
    data = run(Scenario(maneuver="ConstantRadius", speed_kmh=STEADY[road], road=road, mode=mode, duration=12.0)).data
    last = data["time"] >= data["time"][-1] - WINDOW
    return {
        "beta": float(np.degrees(np.mean(data["vehicle.beta"][last]))),
        "beta_pp": float(np.degrees(np.ptp(data["vehicle.beta"][last]))),
        "ay_pp": float(np.ptp(data["vehicle.ay"][last])),
        "onsets": float(sum(np.count_nonzero(np.diff(data[f"fourws.guard_{w}"][last].astype(int)) > 0) for w in WHEELS)),
        "guarded": float(sum(bool(data[f"fourws.guard_{w}"][-1]) for w in WHEELS)),
    }


@pytest.mark.parametrize("road", sorted(STEADY))
def test_no_limit_cycle_in_a_steady_turn_and_sideslip_as_horiuchi(road: str) -> None:
    hor, guard = steady_turn(road, "Horiuchi"), steady_turn(road, "HoriuchiGuard")
    print(f"\n{road} {STEADY[road]} km/h: Horiuchi {hor}\n  HoriuchiGuard {guard}")
    assert guard["guarded"] >= 1
    assert guard["onsets"] == 0
    assert guard["beta_pp"] < 0.01 and guard["ay_pp"] < 0.02
    assert abs(guard["beta"]) <= abs(hor["beta"]) + 0.02


def test_lane_change_guard_never_worse_than_horiuchi() -> None:
    peaks = {
        mode: run(Scenario(speed_kmh=60.0, road="wet_asphalt", mode=mode, duration=9.0)).summary()["peak sideslip [deg]"]
        for mode in ("Horiuchi", "HoriuchiGuard")
    }
    print(f"\nlane change 60 km/h wet asphalt, peak sideslip [deg]: {peaks}")
    assert peaks["HoriuchiGuard"] <= 1.02 * peaks["Horiuchi"] + 0.05
