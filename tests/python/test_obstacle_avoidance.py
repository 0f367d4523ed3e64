"""The ISO 3888-2 obstacle avoidance (``--maneuver ObstacleAvoidance``) through the packaged
whole car: the course the Python side lays out is the Driver's (widths, positions, length),
the stop time follows that course's length, and a FrontOnly car at 50 km/h drives through
all three gates, coasting (no drive torque) from the end of section 1 on."""

from __future__ import annotations

import csv
from pathlib import Path

import numpy as np
import pytest

from sbw4ws_sim.car import course
from sbw4ws_sim.car.scenarios import Scenario
from sbw4ws_sim.cli import run as cli

#: The Driver's defaults that place the course.
VALUES = {
    "driver.vehicle_width": 1.8,
    "driver.vehicle_length": 4.6,
    "driver.course_x0": 30.0,
    "driver.course_y0": 0.0,
    "driver.mirror": 0.0,
    "driver.lane_offset": 3.5,
    "driver.lane_offset_reading": 1.0,
    "driver.v_target": 50 / 3.6,
}


def test_the_course_is_the_drivers_iso_3888_2_layout() -> None:
    l1, l3, l5 = course.lanes(VALUES, "ObstacleAvoidance")
    assert [round(lane.y_left - lane.y_right, 12) for lane in (l1, l3, l5)] == [2.23, 2.8, 3.0]
    assert (l1.x_start, l1.x_end, l3.x_start, l3.x_end, l5.x_start, l5.x_end) == (30.0, 42.0, 55.5, 66.5, 79.0, 91.0)
    assert l1.y_right == pytest.approx(-1.115) and l1.y_left == pytest.approx(1.115)
    assert l3.y_right - l1.y_left == pytest.approx(1.0)
    assert l5.y_right == l1.y_right
    assert course.length("ObstacleAvoidance") == 61.0 and course.length("DoubleLaneChange") == 125.0
    assert course.course_end_x(VALUES, "ObstacleAvoidance") == pytest.approx(30.0 + 61.0 + 2.3)
    assert course.gates_of("ObstacleAvoidance") == ((1, "1"), (3, "3"), (5, "5"))
    mirrored = course.lanes({**VALUES, "driver.mirror": 1.0}, "ObstacleAvoidance")
    assert mirrored[1].y_left == pytest.approx(-l3.y_right)


def test_the_stop_time_follows_the_course_length() -> None:
    oa = Scenario(maneuver="ObstacleAvoidance", speed_kmh=50)
    dlc = Scenario(maneuver="DoubleLaneChange", speed_kmh=50)
    assert oa.is_course and oa.is_closed_loop
    # (30 + 61 + 2.3) m at 50 km/h, plus the 1 s run-out, up to a tenth of a second.
    assert oa.stop_time(VALUES) == pytest.approx(7.8)
    assert dlc.stop_time(VALUES) > oa.stop_time(VALUES) + 4.0


def test_frontonly_at_50_kmh_drives_through_every_gate_coasting(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    out = tmp_path / "out"
    status = cli.main(["--maneuver", "ObstacleAvoidance", "--mode", "FrontOnly", "--speed", "50", "--no-plots", "--out", str(out)])
    printed = capsys.readouterr().out
    (path,) = sorted(out.glob("*.csv"))
    assert path.name.startswith("ObstacleAvoidance_50kmh_")
    with path.open() as f:
        rows = list(csv.reader(f))
    data = {name.split(" [")[0]: np.array([float(r[i]) for r in rows[1:]]) for i, name in enumerate(rows[0])}
    assert status in (0,), printed
    assert data["driver.gates_passed"][-1] == 3 and data["driver.gate_missed"][-1] == 0
    assert data["vehicle.x"][-1] > course.course_end_x(VALUES, "ObstacleAvoidance")  # finished
    # Entered at the test speed; no drive torque once the CG is past section 1 (X = 42 m).
    entry = np.argmax(data["vehicle.x"] >= 30.0)
    assert data["vehicle.vx"][entry] == pytest.approx(50 / 3.6, rel=0.01)
    past = data["vehicle.x"] >= 42.0 + 0.5  # a recording interval later
    drive = sum(data[f"driver.T_{w}"] for w in ("fl", "fr", "rl", "rr"))
    assert np.all(drive[past] == 0.0)
    assert data["vehicle.vx"][-1] < data["vehicle.vx"][entry]


def test_a_sweep_gives_the_obstacle_avoidance_its_own_limit_map(tmp_path: Path) -> None:
    from sbw4ws_sim.__main__ import main

    out = tmp_path / "sweep"
    args = ["sweep", "--maneuvers", "ObstacleAvoidance", "--speeds", "30,40", "--roads", "dry_asphalt", "--modes", "FrontOnly", "--serial", "--out", str(out)]
    assert main(args) == 0
    assert (out / "limit_map_ObstacleAvoidance_SteerByWire.png").is_file()
    assert not (out / "limit_map_SteerByWire.png").exists()  # the ISO 3888-1 map's name
    with (out / "results.csv").open() as f:
        rows = {float(r["speed_kmh"]): r for r in csv.DictReader(f)}
    assert all(r["gates_passed"] in ("3", "3.0") and r["status"] == "ok" for r in rows.values())
    assert rows[30.0]["cone_hit"] == "False"  # clean at 30 km/h; the lane-centre driver touches a cone at 40
