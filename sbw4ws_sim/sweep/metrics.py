"""The reduced metrics of one run, computed on the worker from the recorded signals: peak
sideslip, yaw rate and lateral acceleration; for the ISO 3888-1 lane change the cones hit,
the largest path error and whether the course was finished; for the FMVSS 126 sine with
dwell the yaw-rate ratios 1.00 s and 1.75 s after the completion of steer (the standard's
limits: 35 % and 20 %; timing as in docs/driver.md section 3.3)."""

from __future__ import annotations

import math

import numpy as np

from .cases import COURSE_LENGTH, COURSE_X0, Case

#: The signals every case records (structured names of the whole-car FMU's outputs).
RECORD = (
    "vehicle.x", "vehicle.y", "vehicle.vx", "vehicle.beta", "vehicle.yaw_rate", "vehicle.ay",
    "vehicle.T_kingpin_f", "driver.cone_hit", "driver.lateral_error", "driver.T_hum",
    "sbw.theta1", "sbw.theta2", "sbw.delta_f", "sbw.T_m1", "lqg.u1", "lqg.u2",
    "fourws.guard_fl", "fourws.guard_fr", "fourws.guard_rl", "fourws.guard_rr",
)
#: Manoeuvres whose driver follows a path (the path error means something).
CLOSED_LOOP = ("DoubleLaneChange", "ConstantRadius", "Straight")
#: Driver defaults of the sine with dwell (Driver.xml): start, frequency, dwell.
SINE_WITH_DWELL = {"driver.t_start": 1.0, "driver.frequency": 0.7, "driver.dwell": 0.5}

METRICS = ("peak_sideslip_deg", "peak_yaw_rate_degps", "peak_ay", "cones_hit", "path_error_m",
           "yaw_ratio_1s", "yaw_ratio_1_75s", "x_end", "guard_samples")


class NonFinite(ValueError):
    """A recorded signal is NaN or infinite."""


def _rising_edges(flag: np.ndarray) -> int:
    on = flag > 0.5
    return int(np.count_nonzero(on[1:] & ~on[:-1]) + int(on[0]))


def _yaw_ratios(case: Case, t: np.ndarray, r: np.ndarray) -> tuple[float | None, float | None]:
    p = {**SINE_WITH_DWELL, **dict(case.params)}
    period = 1.0 / p["driver.frequency"]
    sign_change = p["driver.t_start"] + 0.5 * period
    completion = p["driver.t_start"] + period + p["driver.dwell"]
    window = (t >= sign_change) & (t <= completion)
    peak = float(np.max(np.abs(r[window]))) if np.any(window) else 0.0
    if peak == 0.0:
        return None, None
    ratio = [float(abs(np.interp(completion + s, t, r))) / peak if completion + s <= t[-1] else None
             for s in (1.0, 1.75)]
    return ratio[0], ratio[1]


def course_end(case: Case) -> float:
    """The x of the lane change's end, where the car's CG must be when the run stops."""
    return dict(case.params).get("driver.course_x0", COURSE_X0) + COURSE_LENGTH


def reduce(case: Case, data: np.ndarray) -> tuple[str, dict[str, float | int | None]]:
    """The status (``ok``, or ``not_finished`` for a lane change that stopped before the
    course's end) and the metrics of a run's records."""
    for name in data.dtype.names or ():
        bad = ~np.isfinite(data[name])
        if np.any(bad):
            raise NonFinite(f"{name} is not finite at t = {data['time'][bad][0]:.6g} s")
    t = data["time"]
    lane_change = case.maneuver == "DoubleLaneChange"
    ratios = _yaw_ratios(case, t, data["vehicle.yaw_rate"]) if case.maneuver == "SineWithDwell" else (None, None)
    metrics: dict[str, float | int | None] = {
        "peak_sideslip_deg": math.degrees(float(np.max(np.abs(data["vehicle.beta"])))),
        "peak_yaw_rate_degps": math.degrees(float(np.max(np.abs(data["vehicle.yaw_rate"])))),
        "peak_ay": float(np.max(np.abs(data["vehicle.ay"]))),
        "cones_hit": _rising_edges(data["driver.cone_hit"]) if lane_change else None,
        "path_error_m": float(np.max(np.abs(data["driver.lateral_error"]))) if case.maneuver in CLOSED_LOOP else None,
        "yaw_ratio_1s": ratios[0],
        "yaw_ratio_1_75s": ratios[1],
        "x_end": float(data["vehicle.x"][-1]),
        "guard_samples": int(sum(np.count_nonzero(data[f"fourws.guard_{w}"]) for w in ("fl", "fr", "rl", "rr"))),
    }
    finished = not lane_change or metrics["x_end"] >= course_end(case)  # type: ignore[operator]
    return ("ok" if finished else "not_finished"), metrics
