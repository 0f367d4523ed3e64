"""Mechanical column versus steer-by-wire with LQG, in the whole car (sbw4ws_sim master,
dist/*.fmu), and starting from rest and stopping.

Manoeuvres: a 1.5 deg road-wheel step steer (Driver ``StepSteer``, ramp 0.15 s from
t = 1 s) and a 1.5 deg, 0.5 Hz sine, at 72 km/h on dry asphalt, FrontOnly (2WS) so the
4WS law plays no part. The driver's arm is the same impedance in both architectures: it
holds the hand wheel at ``n * amplitude`` against the column (Mechanical) or against the
feedback motor M1 driven by the LQG (SteerByWire); ``driver.T_hum`` is what the driver
feels.

Measured on the current build of dist/ (1 ms macro step, output every 10 ms):

step steer 1.5 deg, 72 km/h           Mechanical   SteerByWire (Q = n / eta)
  delta_f steady [deg]                    1.413        1.500     (target 1.500)
  T_hum steady [N m]                      5.24         5.40
  T_hum / delta_f                          213          206      [N m/rad]
  delta_f RMS difference / peak              0.047
  delta_f max difference / peak              0.083
sine 1.5 deg, 0.5 Hz
  delta_f RMS difference / peak              0.056
  T_hum peak [N m]                        4.35         4.29
  T_hum correlation                          0.9994

Why the road-wheel angles differ by about 5 % RMS: the mechanical column is a spring,
K_col = 172 N m/rad. Holding 5.2 N m twists it by 5.24 / 172 = 0.030 rad at the hand wheel,
0.087 deg at the road wheel (n = 20), so the mechanical car steers 1.41 deg for a 1.5 deg
hand-wheel angle. The LQG has an integral on theta2 - theta1 and holds the road wheel
at theta1 / n exactly, whatever the load. That difference is physics, not an error, so the
tests bound it at 15 % of the peak (measured 5 %) and check separately
that the mechanical deficit *is* the column's twist.

The torque the driver feels: the column passes the road's torque to the pinion as
``eta T_ext / n`` (docs/steer_by_wire.md); the steer-by-wire feels it at the designer's
feel ratio, ``T_ext / Q``. These tests set ``Q = n / eta`` (22.2) so that the SBW is meant
to feel like the column and check that it does; with the default ``Q = 10`` it feels the
road 2.2 times as heavily, by choice (docs/results.md §7).
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from sbw4ws_sim import Scenario, run

SPEED_KMH = 72.0
AMPLITUDE_DEG = 1.5
N = 20.0  # steering ratio (SteerByWire and Driver default)
K_COL = 172.0  # column stiffness, Table 4.1 (SteerByWire default)
ETA = 0.9  # linkage efficiency (SteerByWire default)
#: the feel ratio that gives the steer-by-wire the column's feel of the road, n / eta
Q_COLUMN = N / ETA


def _scenario(architecture: str, maneuver: str) -> Scenario:
    feel = tuple((c, "Q", Q_COLUMN) for c in ("sbw", "lqg"))
    overrides = ((("driver", "frequency", 0.5),) if maneuver == "Sine" else ()) + feel
    return Scenario(maneuver=maneuver, speed_kmh=SPEED_KMH, road="dry_asphalt",
                    architecture=architecture, mode="FrontOnly", amplitude_deg=AMPLITUDE_DEG,
                    duration=5.0, overrides=overrides)


@pytest.fixture(scope="module")
def step() -> dict[str, np.ndarray]:
    return {a: run(_scenario(a, "StepSteer")).data for a in ("Mechanical", "SteerByWire")}


@pytest.fixture(scope="module")
def sine() -> dict[str, np.ndarray]:
    return {a: run(_scenario(a, "Sine")).data for a in ("Mechanical", "SteerByWire")}


def _late(d: np.ndarray, name: str) -> float:
    """Mean over the last second (the step is settled: the slowest mode, yaw, has a time
    constant of about 0.2 s at 72 km/h)."""
    return float(np.mean(d[name][d["time"] >= d["time"][-1] - 1.0]))


def _rms_difference_over_peak(a: np.ndarray, b: np.ndarray) -> float:
    return float(np.sqrt(np.mean((a - b) ** 2)) / max(np.max(np.abs(a)), np.max(np.abs(b))))


def test_every_signal_is_finite(step, sine) -> None:
    for runs in (step, sine):
        for d in runs.values():
            for name in d.dtype.names:
                assert np.all(np.isfinite(d[name].astype(float))), name


def test_step_road_wheel_angle_nearly_the_same(step) -> None:
    m, s = step["Mechanical"]["sbw.delta_f"], step["SteerByWire"]["sbw.delta_f"]
    # measured 0.047 (RMS) and 0.083 (max): the column's twist, see the module docstring
    assert _rms_difference_over_peak(m, s) < 0.15
    assert np.max(np.abs(m - s)) / np.max(np.abs(s)) < 0.20


def test_step_steer_by_wire_holds_the_commanded_angle(step) -> None:
    s = step["SteerByWire"]
    # LQG with an integral on theta2 - theta1: measured 1.4985 deg for 1.5 deg (0.1 %)
    assert math.degrees(_late(s, "sbw.delta_f")) == pytest.approx(AMPLITUDE_DEG, rel=0.01)
    assert _late(s, "sbw.delta_f") == pytest.approx(_late(s, "sbw.theta1") / N, rel=0.01)


def test_step_mechanical_deficit_is_the_column_twist(step) -> None:
    m = step["Mechanical"]
    # steady state: T_hum = K_col (theta1 - theta2), so delta_f = (theta1 - T_hum / K_col) / n;
    # the deficit is measured 0.087 deg and predicted to 0.1 %
    deficit = _late(m, "sbw.theta1") / N - _late(m, "sbw.delta_f")
    assert deficit == pytest.approx(_late(m, "driver.T_hum") / (K_COL * N), rel=0.02)
    assert math.degrees(deficit) == pytest.approx(0.087, abs=0.02)


def test_step_driver_feels_a_torque_of_the_same_sign_and_size(step) -> None:
    tm, ts = _late(step["Mechanical"], "driver.T_hum"), _late(step["SteerByWire"], "driver.T_hum")
    # a left steer is held with a leftward (positive) torque in both: measured 5.24 and 5.40 N m
    assert tm > 2.0 and ts > 2.0
    # measured ratio 1.03 (the SBW's road wheel is steered 6 % further); band 0.8-1.4
    assert 0.8 < ts / tm < 1.4
    # steering stiffness felt, per radian of road-wheel angle: measured 213 and 206 N m/rad
    km = tm / _late(step["Mechanical"], "sbw.delta_f")
    ks = ts / _late(step["SteerByWire"], "sbw.delta_f")
    assert ks / km == pytest.approx(1.0, abs=0.15)
    # and the torque comes from the road: the kingpin torque opposes the steer in both
    for d in step.values():
        assert _late(d, "vehicle.T_kingpin_f") < -50.0


def test_step_feedback_motor_carries_the_reaction_in_steer_by_wire_only(step) -> None:
    m, s = step["Mechanical"], step["SteerByWire"]
    assert np.max(np.abs(m["sbw.T_m1"])) == 0.0  # motors idle with the column
    # the driver's arm and the feedback motor balance at rest: T_hum + T_m1 = 0 within 2 %
    assert _late(s, "sbw.T_m1") == pytest.approx(-_late(s, "driver.T_hum"), rel=0.02)


def test_sine_road_wheel_angle_and_torque_agree(sine) -> None:
    m, s = sine["Mechanical"], sine["SteerByWire"]
    # measured 0.056 RMS / peak; same column-twist reason as for the step
    assert _rms_difference_over_peak(m["sbw.delta_f"], s["sbw.delta_f"]) < 0.15
    tm, ts = m["driver.T_hum"], s["driver.T_hum"]
    # measured correlation 0.9994, peaks 4.35 and 4.29 N m
    assert np.corrcoef(tm, ts)[0, 1] > 0.95
    assert 0.8 < np.max(np.abs(ts)) / np.max(np.abs(tm)) < 1.25
    # same sign wherever the torque is more than 20 % of its peak (measured: everywhere)
    big = np.abs(tm) > 0.2 * np.max(np.abs(tm))
    assert np.mean(np.sign(tm[big]) == np.sign(ts[big])) > 0.95


# --- starting and stopping -------------------------------------------------------------
#
# The Scenario sets vehicle vx0 = driver v_target = speed; the driver's speed reference is
# v_ref = max(0, v_target + v_ramp (t - t_start)) from t_start = 1 s on. Starting: vx0 = 0,
# v_target = 0, v_ramp = +2 m/s2 (0 -> 14 m/s in 7 s). Stopping: 36 km/h, v_ramp = -2.5 m/s2
# (at rest from t = 5 s on). Both with a 3 deg step steer, SteerByWire + LQG, HoriuchiGuard
# (the 4WS law's k_Omega diverges as V -> 0: this exercises its low-speed blend).
#
# Measured: starting, vx = 1.22 / 5.67 / 13.94 m/s at t = 2 / 4 / 8 s (v_ref 2, 6, 14: the
# PI lags by about 0.4 s of ramp); stopping, vx < 0.01 m/s from t = 6 s, x frozen at 30.41 m,
# the hand wheel still held at 3 deg road-wheel angle (against the feel spring g K2 at rest).


def _start_stop(v_kmh: float, v_ramp: float) -> np.ndarray:
    return run(Scenario(maneuver="StepSteer", speed_kmh=v_kmh, architecture="SteerByWire",
                        mode="HoriuchiGuard", amplitude_deg=3.0, duration=8.0,
                        overrides=(("driver", "v_ramp", v_ramp),))).data


@pytest.fixture(scope="module")
def start() -> np.ndarray:
    return _start_stop(0.0, 2.0)


@pytest.fixture(scope="module")
def stop() -> np.ndarray:
    return _start_stop(36.0, -2.5)


def test_starting_from_rest(start) -> None:
    d = start
    for name in d.dtype.names:
        assert np.all(np.isfinite(d[name].astype(float))), name
    t, vx = d["time"], d["vehicle.vx"]
    before = t < 1.0
    assert np.max(np.abs(vx[before])) < 1e-6  # at rest until the ramp starts
    assert np.max(np.abs(d["vehicle.x"][before])) < 1e-6
    assert np.min(vx) > -1e-3  # never rolls back
    v_ref = np.maximum(0.0, 2.0 * (t - 1.0))
    late = t > 3.0
    # measured lag: v_ref - vx = 0.33 m/s at 4 s, 0.06 m/s at 8 s
    assert np.max(np.abs(vx[late] - v_ref[late])) < 0.8
    assert vx[-1] == pytest.approx(14.0, abs=0.3)
    # the car turns left once it moves (3 deg step from 1 s): y grows, no wild yaw
    assert d["vehicle.y"][-1] > 10.0
    assert np.max(np.abs(np.degrees(d["vehicle.beta"]))) < 3.0
    assert math.degrees(_late(d, "sbw.delta_f")) == pytest.approx(3.0, rel=0.05)


def test_stopping(stop) -> None:
    d = stop
    for name in d.dtype.names:
        assert np.all(np.isfinite(d[name].astype(float))), name
    t, vx = d["time"], d["vehicle.vx"]
    rest = t >= 6.0
    assert np.max(np.abs(vx[rest])) < 0.02
    assert np.min(vx) > -1e-3  # stops, does not reverse
    assert np.ptp(d["vehicle.x"][t >= 7.0]) < 0.01  # stays put
    assert np.max(np.abs(d["vehicle.yaw_rate"][t >= 7.0])) < 1e-3
    # the driver still holds the wheel at rest, and nothing chatters: T_hum is steady
    assert np.ptp(d["driver.T_hum"][t >= 7.0]) < 0.5
    assert math.degrees(_late(d, "sbw.delta_f")) == pytest.approx(3.0, rel=0.05)
