"""Vehicle4WS.fmu through fmpy: the physics checks of docs/design.md ("Checks the physics
must pass") and the FMI behaviour a vehicle-dynamics user relies on.

Most runs are Co-Simulation loops in Python over fmpy's ``FMU2Slave``
(``vehicle_helpers.run``): the inputs of each communication step come from a Python
callback (speed controller, steer ramp or sine), held constant over the step. The FMU
integrates with RK4 at ``solver_step`` = 1 ms inside each step.

Tolerances and why (each is stated again at its test):

* ME vs CS, step steer: 1e-6 of each signal's peak from 0.3 s on (the step is at 1 s),
  1e-5 before. CVode at ``rtol = 1e-10`` is exact to ~1e-9; what remains is RK4's error at
  1 ms. The fastest excited mode, a wheel spinning against its tyre at 20 m/s, is 183 1/s
  (``h lambda = 0.18``, RK4 per-step error ``(h lambda)^5/120 ~ 2e-6`` of that mode's
  amplitude); it is excited hardest by the start-up (wheels start slip-free). Measured:
  5.3e-7 after 0.3 s, 3.6e-6 in the first steps (``Fx_rl``, ``kappa_fl``).
* Yaw-rate gain: below the plain bicycle model and within 10 % of it (the plain model
  leaves out the pneumatic trails and the rolling-resistance yaw moment, which together make
  the car 1.8-9 % more understeering); within 2 % of the corrected formula that
  docs/vehicle.md section 10 gives (what is left is non-linear, ``~ ay^2``: 0.02/0.37/1.54 %
  at 10/20/30 m/s); Dugoff within 2 % of the Magic Formula (measured <= 0.6 %).
* Mirror and coasting: every function of the model is exactly odd or even under a mirror
  and the sums are evaluated in mirror-symmetric order (docs/vehicle.md section 3), so 1e-9
  relative and 1e-12 absolute are bounds on rounding that is in fact exactly 0.
* Sum of wheel loads: every transfer moves load from one wheel to another, so ``m g`` to
  1e-9 relative (rounding, measured 2e-16).
* Lateral load transfer in a steady turn: the total transferred moment is
  ``m ay h_cg + ms g h_r sin(phi)`` (rigid body plus the sideways shift of the rolled sprung
  CG) minus ``ms h_r ay (1 - cos phi)``; against that to 0.1 %, against the rigid-body
  ``m ay h_cg`` alone it is 3-8 % higher (measured 5.6 %: the roll gradient is 4.1 deg/g, so
  ``ms g h_r phi / (m ay h) = 0.056``).
* Chatter: sign changes per second of the step-to-step increments (docs/vehicle.md section
  7), bound 2 per second; a smooth response has a few, a numerical chatter hundreds.
"""

from __future__ import annotations

import math
from collections.abc import Iterator, Mapping
from pathlib import Path

import numpy as np
import pytest
from fmpy import simulate_fmu
from fmpy.fmi1 import FMICallException
from fmpy.fmi2 import fmi2Discard, fmi2Error, fmi2LastSuccessfulTime
from fmpy.validation import validate_fmu
from vehicle_helpers import (
    DUGOFF,
    GRAVITY,
    MAGIC_FORMULA,
    VEHICLE_FMU,
    WHEELS,
    CarGeometry,
    Control,
    Trace,
    Vehicle,
    bicycle_yaw_gain,
    chatter_rate,
    combine,
    corrected_yaw_gain,
    front_steer,
    per_wheel,
    run,
    speed_hold,
    unzip_fmu,
)

H = 0.01  # s, communication step of the Python loops (10 RK4 sub-steps of 1 ms)
SPEEDS = (10.0, 20.0, 30.0)
#: docs/vehicle.md section 10: measured r/delta (Magic Formula) at 10, 20, 30 m/s
DOCUMENTED_MF_GAINS = {10.0: 4.1004, 20.0: 6.2510, 30.0: 6.6784}
DELTA_LINEAR = 0.01  # rad, front steer of the linear-range test


# ---------------------------------------------------------------------------------------
# Fixtures


@pytest.fixture(scope="module")
def vehicle_fmu() -> Path:
    if not VEHICLE_FMU.is_file():
        pytest.fail(f"{VEHICLE_FMU} is missing: build it with `make fmus`", pytrace=False)
    return VEHICLE_FMU


@pytest.fixture(scope="module")
def vehicle(vehicle_fmu: Path, tmp_path_factory: pytest.TempPathFactory) -> Iterator[Vehicle]:
    """Vehicle4WS.fmu unzipped once; every instance opened through it is freed at the end."""
    v = Vehicle(unzip_fmu(vehicle_fmu, tmp_path_factory.mktemp("Vehicle4WS")))
    yield v
    v.close()


@pytest.fixture(scope="module")
def geometry(vehicle: Vehicle) -> CarGeometry:
    return vehicle.geometry()


def all_finite(trace: Trace) -> bool:
    return all(bool(np.all(np.isfinite(v))) for v in trace.data.values())


def steady_mean(trace: Trace, t0: float) -> dict[str, float]:
    """Mean of every signal over ``t >= t0``."""
    mask = trace.after(t0)
    return {k: float(np.mean(v[mask])) for k, v in trace.data.items()}


# ---------------------------------------------------------------------------------------
# Validation


def test_validate_fmu(vehicle_fmu: Path) -> None:
    problems = validate_fmu(str(vehicle_fmu))
    assert problems == [], "\n".join(problems)


# ---------------------------------------------------------------------------------------
# ME (fmpy CVode) vs CS (the FMU's RK4)

STEP_T = 1.0
STEP_DELTA = 0.02
STEP_STOP = 5.0
ME_CS_RTOL = 1e-6
ME_CS_RTOL_STARTUP = 1e-5
ME_CS_SETTLED = 0.3  # s
ME_CS_OUTPUTS = [
    "vx", "vy", "yaw_rate", "beta", "ax", "ay", "x", "y", "psi", "roll", "pitch",
    "Fy_fl", "Fy_rr", "Fx_rl", "Fz_fl", "Fz_rr", "alpha_fl", "kappa_fl", "Mz_fl",
    "omega_fl", "omega_rr", "T_kingpin_f",
]  # fmt: skip


def step_steer_signal() -> np.ndarray:
    """fmpy input table: both front wheels step from 0 to ``STEP_DELTA`` at ``STEP_T``.

    The repeated time row makes it a discontinuity that fmpy does not ramp: ME stops
    CVode at ``STEP_T`` as an input event and restarts with the new value; CS applies
    the post-event value from the communication point ``STEP_T`` on (fmpy's
    ``after_event=True``). Both runs therefore see the same piecewise-constant input."""
    names = [f"delta_{w}" for w in WHEELS] + per_wheel("T") + per_wheel("mu")
    dtype = [("time", np.float64)] + [(n, np.float64) for n in names]

    def row(t: float, d: float) -> tuple[float, ...]:
        return (t, d, d, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.85, 0.85, 0.85, 0.85)

    return np.array(
        [row(0.0, 0.0), row(STEP_T, 0.0), row(STEP_T, STEP_DELTA), row(STEP_STOP, STEP_DELTA)],
        dtype=dtype,
    )


def simulate_step_steer(fmu: Path, fmi_type: str) -> np.ndarray:
    extra = {"solver": "CVode", "relative_tolerance": 1e-10} if fmi_type == "ModelExchange" else {}
    return simulate_fmu(
        str(fmu),
        fmi_type=fmi_type,
        start_values={"vx0": 20.0},
        input=step_steer_signal(),
        stop_time=STEP_STOP,
        output_interval=H,
        output=ME_CS_OUTPUTS,
        **extra,
    )


def first_row_per_time(result: np.ndarray) -> np.ndarray:
    """ME records the input event at ``STEP_T`` twice (before, after). CS samples its
    outputs at ``STEP_T`` at the end of the step that still had the old input, so the row
    to compare is the one *before* the event."""
    keep = np.insert(np.diff(result["time"]) > 0.0, 0, True)
    return result[keep]


def test_me_and_cs_step_steer_agree(vehicle_fmu: Path) -> None:
    """Same step steer (0.02 rad front at 1 s, 20 m/s, 5 s) in ME (CVode, rtol 1e-10) and
    CS (RK4 at 1 ms). Every compared output, the algebraic ones (forces, slips,
    accelerations) included, agrees to 1e-6 of its peak at every output point from 0.3 s
    on, so through the whole step response. Before 0.3 s the start-up transient of the
    wheel-spin mode (the wheels start at ``vx0 / Rw`` with no slip, rolling resistance
    then asks for some; 183 1/s, ``h lambda = 0.18``) carries RK4's largest error into the
    small longitudinal signals ``Fx``, ``kappa``, ``ax`` (peaks 41 N, 1.2e-3, 0.25 m/s2):
    measured 3.6e-6 of peak, bound 1e-5 there."""
    me = first_row_per_time(simulate_step_steer(vehicle_fmu, "ModelExchange"))
    cs = simulate_step_steer(vehicle_fmu, "CoSimulation")
    assert len(me) == len(cs)
    np.testing.assert_allclose(me["time"], cs["time"], rtol=0, atol=1e-9)
    late = cs["time"] >= ME_CS_SETTLED
    worst_late, worst_all = [], []
    for name in ME_CS_OUTPUTS:
        peak = float(np.max(np.abs(cs[name])))
        assert peak > 0.0, f"{name} is identically zero: the comparison is void"
        err = np.abs(me[name] - cs[name])
        worst_late.append((float(np.max(err[late])) / peak, name))
        worst_all.append((float(np.max(err)) / peak, name))
    worst_late.sort(reverse=True)
    worst_all.sort(reverse=True)
    assert worst_late[0][0] <= ME_CS_RTOL, f"after {ME_CS_SETTLED} s (fraction of peak): {worst_late[:4]}"
    assert worst_all[0][0] <= ME_CS_RTOL_STARTUP, f"whole run (fraction of peak): {worst_all[:4]}"
    # The step did something: a clear yaw response.
    assert cs["yaw_rate"][-1] > 0.1


# ---------------------------------------------------------------------------------------
# Linear range: yaw-rate gain against the bicycle model


def yaw_gain_run(vehicle: Vehicle, v: float, tire_model: int) -> dict[str, float]:
    """Front steer ``DELTA_LINEAR`` from t = 0 at ``v``, speed held by ``SpeedHold``
    (feed-forward on drag and rolling resistance plus 1000 N m per m/s, equal torque on all
    four wheels; with the 1573 kg car that is a 0.5 s speed loop). Steady means over
    4-5 s: the slowest mode (roll, 1.7 Hz at damping 0.4) has decayed by e^-17 by then."""
    p = {"vx0": v, "tire_model": tire_model}
    inst = vehicle.open(p)
    try:
        trace = run(inst, 5.0, H, combine(lambda t, y: front_steer(DELTA_LINEAR), speed_hold(vehicle, v, p)))
    finally:
        vehicle.free(inst)
    mean = steady_mean(trace, 4.0)
    mask = trace.after(4.0)
    mean["yaw_rate_spread"] = float(np.ptp(trace["yaw_rate"][mask]))
    mean["gain"] = mean["yaw_rate"] / DELTA_LINEAR
    mean["trail_f"] = -(mean["Mz_fl"] + mean["Mz_fr"]) / (mean["Fy_fl"] + mean["Fy_fr"])
    mean["trail_r"] = -(mean["Mz_rl"] + mean["Mz_rr"]) / (mean["Fy_rl"] + mean["Fy_rr"])
    return mean


@pytest.fixture(scope="module")
def yaw_gains(vehicle: Vehicle) -> dict[tuple[int, float], dict[str, float]]:
    return {(model, v): yaw_gain_run(vehicle, v, model) for model in (MAGIC_FORMULA, DUGOFF) for v in SPEEDS}


@pytest.mark.parametrize("model", [MAGIC_FORMULA, DUGOFF], ids=["MF", "Dugoff"])
@pytest.mark.parametrize("v", SPEEDS)
def test_yaw_gain_below_and_within_10pct_of_bicycle(
    yaw_gains: dict[tuple[int, float], dict[str, float]], geometry: CarGeometry, model: int, v: float
) -> None:
    run_ = yaw_gains[(model, v)]
    assert run_["yaw_rate_spread"] < 1e-6 * run_["yaw_rate"], "not steady over 4-5 s"
    assert abs(run_["vx"] - v) < 0.02, f"speed hold: {run_['vx']:.4f} m/s"
    bicycle = bicycle_yaw_gain(geometry, run_["vx"])
    ratio = run_["gain"] / bicycle
    assert 0.90 < ratio < 1.0, f"r/delta = {run_['gain']:.4f}, bicycle {bicycle:.4f} ({ratio - 1:+.2%})"


@pytest.mark.parametrize("model", [MAGIC_FORMULA, DUGOFF], ids=["MF", "Dugoff"])
@pytest.mark.parametrize("v", SPEEDS)
def test_yaw_gain_within_2pct_of_corrected_bicycle(
    yaw_gains: dict[tuple[int, float], dict[str, float]], geometry: CarGeometry, model: int, v: float
) -> None:
    """docs/vehicle.md section 10's correction: axle forces a pneumatic trail behind the
    axles (trails measured as -sum Mz / sum Fy per axle) and the rolling-resistance yaw
    moment -f_r m h ay. The trails must be the brush model's, near trail0 = 30 mm."""
    run_ = yaw_gains[(model, v)]
    assert 0.02 < run_["trail_f"] < 0.031 and 0.02 < run_["trail_r"] < 0.031, (run_["trail_f"], run_["trail_r"])
    corrected = corrected_yaw_gain(geometry, run_["vx"], run_["trail_f"], run_["trail_r"])
    ratio = run_["gain"] / corrected
    assert abs(ratio - 1.0) < 0.02, f"r/delta = {run_['gain']:.4f}, corrected {corrected:.4f} ({ratio - 1:+.2%})"


@pytest.mark.parametrize("v", SPEEDS)
def test_yaw_gain_reproduces_documented_table(yaw_gains: dict[tuple[int, float], dict[str, float]], v: float) -> None:
    """The FMU gives the numbers docs/vehicle.md publishes (measured there with the Rust
    model at 1 ms and a slightly different speed loop): 0.2 %."""
    gain = yaw_gains[(MAGIC_FORMULA, v)]["gain"]
    assert gain == pytest.approx(DOCUMENTED_MF_GAINS[v], rel=2e-3)


@pytest.mark.parametrize("v", SPEEDS)
def test_dugoff_yaw_gain_close_to_magic_formula(yaw_gains: dict[tuple[int, float], dict[str, float]], v: float) -> None:
    """Both tyres have the same load-dependent stiffness, so in the linear range they differ
    only by the curvature of their force curves: within 2 %."""
    mf = yaw_gains[(MAGIC_FORMULA, v)]["gain"]
    du = yaw_gains[(DUGOFF, v)]["gain"]
    assert abs(du / mf - 1.0) < 0.02, f"Dugoff {du:.4f} vs MF {mf:.4f}"


# ---------------------------------------------------------------------------------------
# Symmetry, coasting, wheel loads

MIRRORED = ("y", "yaw_rate", "vy", "roll", "psi", "beta", "ay", "T_kingpin_f")
EVEN = ("x", "vx", "pitch", "ax")


def step_steer_with_drive(sign: float) -> Control:
    return lambda t, y: {**front_steer(sign * 0.04 if t >= 0.5 else 0.0), "T_rl": 200.0, "T_rr": 200.0}


def test_left_and_right_step_steer_are_mirror_images(vehicle: Vehicle) -> None:
    """0.04 rad left and right at 0.5 s, 20 m/s, 200 N m on each rear wheel, 5 s:
    ``y, r, vy, roll`` (and ``psi, beta, ay``) opposite, ``x, vx, pitch`` equal, to 1e-9 of
    the peak; the left and right wheels' forces swap (Fy_fl(left) = -Fy_fr(right))."""
    left = run(vehicle.open({"vx0": 20.0}), 5.0, 0.005, step_steer_with_drive(+1.0))
    right = run(vehicle.open({"vx0": 20.0}), 5.0, 0.005, step_steer_with_drive(-1.0))
    for name in MIRRORED:
        peak = np.max(np.abs(left[name]))
        assert peak > 0.0, name
        assert np.max(np.abs(left[name] + right[name])) <= 1e-9 * peak, name
    for name in EVEN:
        peak = np.max(np.abs(left[name]))
        assert np.max(np.abs(left[name] - right[name])) <= 1e-9 * peak, name
    for a, b in (("Fy_fl", "Fy_fr"), ("Fz_fl", "Fz_fr"), ("Fx_rl", "Fx_rr")):
        sign = -1.0 if a.startswith("Fy") else 1.0
        peak = np.max(np.abs(left[a]))
        assert np.max(np.abs(left[a] - sign * right[b])) <= 1e-9 * peak, (a, b)
    assert left["y"][-1] > 10.0 and left["roll"][-1] > 0.0, "left turn: y > 0, rolls right side down"


def test_straight_coasting_stays_straight(vehicle: Vehicle) -> None:
    """25 m/s, no steer, no torque, 5 s: the lateral motion stays exactly zero (< 1e-12)
    while the car slows down monotonically from drag and rolling resistance."""
    trace = run(vehicle.open({"vx0": 25.0}), 5.0, H)
    for name in ("y", "yaw_rate", "vy", "roll", "psi", "beta", "ay"):
        assert np.max(np.abs(trace[name])) < 1e-12, name
    vx = trace["vx"]
    assert np.all(np.diff(vx) < 0.0) and 23.0 < vx[-1] < 25.0


def lane_change(amplitude: float, mu: float) -> Control:
    """One period of a 0.5 Hz steer sine from 0.5 s: a lane change."""

    def control(t: float, y: Mapping[str, float]) -> dict[str, float]:
        s = amplitude * math.sin(math.pi * (t - 0.5)) if 0.5 <= t <= 2.5 else 0.0
        return {**front_steer(s), **{f"mu_{w}": mu for w in WHEELS}}

    return control


@pytest.mark.parametrize(
    "parameters, amplitude, mu, lifts",
    [({"vx0": 25.0}, 0.08, 0.85, False), ({"vx0": 25.0, "h_cg": 0.9}, 0.08, 1.4, True)],
    ids=["default-car", "tall-car-lifts-wheels"],
)
def test_wheel_loads_sum_to_weight_and_stay_non_negative(
    vehicle: Vehicle, parameters: dict[str, float], amplitude: float, mu: float, lifts: bool
) -> None:
    """At every output point (5 ms) of a sinusoidal lane change: ``sum Fz = m g`` to 1e-9
    relative and ``Fz >= 0``. The tall car (h_cg 0.9 m) on a grippy road lifts its inner
    wheels (Fz exactly 0), which exercises the capped transfer; the default car on a dry
    road keeps all four on the ground."""
    trace = run(vehicle.open(parameters), 5.0, 0.005, lane_change(amplitude, mu))
    fz = np.column_stack([trace[n] for n in per_wheel("Fz")])
    weight = vehicle.geometry(parameters).weight
    assert np.max(np.abs(fz.sum(axis=1) - weight)) <= 1e-9 * weight
    assert np.all(fz >= 0.0), f"negative wheel load {fz.min()}"
    lifted = fz == 0.0
    assert bool(np.any(lifted)) == lifts, f"lifted samples per wheel {np.sum(lifted, axis=0)}"
    assert np.max(np.abs(trace["ay"])) > 6.0, "manoeuvre too gentle to test anything"
    # A lifted wheel carries no force and no moment; grip stays in [0, 1]; no tyre exceeds
    # its friction peak D = mu Fz (1 + p_D dfz) <= mu Fz (1 + |p_D|) (p_D = -0.1).
    force = np.column_stack([np.hypot(trace[f"Fx_{w}"], trace[f"Fy_{w}"]) for w in WHEELS])
    moment = np.column_stack([trace[f"Mz_{w}"] for w in WHEELS])
    assert np.all(force[lifted] == 0.0) and np.all(moment[lifted] == 0.0)
    grip = np.column_stack([trace[n] for n in per_wheel("grip")])
    assert np.all((grip >= 0.0) & (grip <= 1.0))
    assert np.all(force <= mu * fz * (1.0 + 0.1) + 1e-9)


@pytest.mark.parametrize("v, delta", [(20.0, 0.015), (20.0, 0.03), (15.0, 0.06)])
def test_steady_turn_lateral_load_transfer(vehicle: Vehicle, geometry: CarGeometry, v: float, delta: float) -> None:
    """Steady turn (speed held, means over 5-6 s). The moment the wheel loads carry,
    ``M = (Fz_fr - Fz_fl) t_f/2 + (Fz_rr - Fz_rl) t_r/2``, against:

    - rigid body ``m ay h_cg``: M is 3-8 % larger, because the rolled sprung CG moves
      sideways (``+ms g h_r sin phi``, 5.6 % at this car's 4.1 deg/g roll gradient);
    - ``m ay h_cg + ms g h_r sin phi``: within 0.1 % (the residual is the model's
      ``ay cos phi`` in the roll equation, ``ms h_r ay (1 - cos phi)``, 0.03 % at 0.37 g);
    - per axle, docs/vehicle.md section 4: suspension part ``K_axle phi`` (the roll-stiffness
      split), roll-centre part ``ms (share) h_rc ay``, unsprung part ``m_us Rw ay``: 1e-4."""
    g = geometry
    p = {"vx0": v}
    trace = run(vehicle.open(p), 6.0, H, combine(lambda t, y: front_steer(delta), speed_hold(vehicle, v, p)))
    s = steady_mean(trace, 5.0)
    ay, phi = s["ay"], s["roll"]
    assert ay > 1.5 and phi > 0.0
    m_front = (s["Fz_fr"] - s["Fz_fl"]) * g.track_f / 2.0
    m_rear = (s["Fz_rr"] - s["Fz_rl"]) * g.track_r / 2.0
    total = m_front + m_rear
    rigid = g.m * ay * g.h_cg
    shifted = rigid + g.ms * GRAVITY * g.h_r * math.sin(phi)
    assert 1.03 < total / rigid < 1.08, f"M / (m ay h) = {total / rigid:.4f}"
    assert abs(total / shifted - 1.0) < 1e-3, f"M / (m ay h + ms g h_r sin phi) = {total / shifted:.6f}"
    front = g.k_roll_f * phi + (g.ms * (g.L - g.a_s) / g.L * g.h_rc_f + g.m_us_f * g.rw) * ay
    rear = g.k_roll_r * phi + (g.ms * g.a_s / g.L * g.h_rc_r + g.m_us_r * g.rw) * ay
    assert m_front == pytest.approx(front, rel=1e-4)
    assert m_rear == pytest.approx(rear, rel=1e-4)
    # The steady roll angle balances the springs: K phi = ms h_r (ay cos phi + g sin phi).
    k = g.k_roll_f + g.k_roll_r
    assert k * phi == pytest.approx(g.ms * g.h_r * (ay * math.cos(phi) + GRAVITY * math.sin(phi)), rel=1e-4)


# ---------------------------------------------------------------------------------------
# Low speed, stand-still, ice

CHATTER_BOUND = 2.0  # sign changes per second


def test_chatter_metric_detects_chatter() -> None:
    """The metric on synthetic signals sampled at 1 ms: a smooth response (exponential rise
    plus a 0.2 Hz wobble) scores below the bound; the same signal with a +-1e-4
    alternation at the sampling frequency (what an unstable fast mode looks like) scores
    hundreds; a signal that has settled to a constant scores 0."""
    dt = 1e-3
    t = np.arange(0.0, 9.0, dt)
    smooth = 0.3 * (1.0 - np.exp(-t)) + 0.01 * np.sin(2 * np.pi * 0.2 * t)
    chatter = smooth + 1e-4 * (-1.0) ** np.arange(t.size)
    slow_chatter = smooth + 1e-4 * np.sign(np.sin(2 * np.pi * 50.0 * t))
    assert chatter_rate(smooth, dt) < CHATTER_BOUND
    assert chatter_rate(chatter, dt) > 500.0
    assert chatter_rate(slow_chatter, dt) > 50.0
    assert chatter_rate(np.full(t.size, 0.3), dt) == 0.0


@pytest.mark.parametrize("rear_torque", [150.0, 300.0], ids=["150Nm-per-wheel", "300Nm-per-wheel"])
def test_stand_still_start_at_full_lock_is_finite_and_smooth(vehicle: Vehicle, rear_torque: float) -> None:
    """``vx0 = 0``, both front wheels at 0.5 rad, ``rear_torque`` on each rear wheel, 10 s
    at 1 ms communication steps (so a chatter at the solver step would be sampled):
    every output finite, the car drives off in a left circle, and the chatter metric of
    ``yaw_rate``, ``Fy_fl``, ``kappa_rl`` and ``ax`` after 1 s stays below 2 per second
    (measured 0-0.33)."""
    dt = 1e-3
    control = lambda t, y: {**front_steer(0.5), "T_rl": rear_torque, "T_rr": rear_torque}  # noqa: E731
    trace = run(vehicle.open({"vx0": 0.0}), 10.0, dt, control)
    assert all_finite(trace)
    assert trace["vx"][-1] > 1.0 and trace["yaw_rate"][-1] > 0.2, "did not drive off to the left"
    late = trace.after(1.0)
    for name in ("yaw_rate", "Fy_fl", "kappa_rl", "ax"):
        rate = chatter_rate(trace[name][late], dt)
        assert rate < CHATTER_BOUND, f"{name}: {rate:.1f} sign changes per second"


def test_chatter_metric_sees_a_too_small_slip_floor(vehicle: Vehicle) -> None:
    """Negative control on the real FMU: with ``v_eps_kappa = 0.5 m/s`` (instead of 3) the
    wheel-spin mode at stand-still leaves RK4's stability region at 1 ms (docs/vehicle.md
    section 7) and the same start chatters: the metric of ``Fy_fl`` and ``ax`` exceeds 10
    per second (measured 36)."""
    dt = 1e-3
    control = lambda t, y: {**front_steer(0.5), "T_rl": 300.0, "T_rr": 300.0}  # noqa: E731
    trace = run(vehicle.open({"vx0": 0.0, "v_eps_kappa": 0.5}), 5.0, dt, control)
    late = trace.after(1.0)
    for name in ("Fy_fl", "ax"):
        assert chatter_rate(trace[name][late], dt) > 10.0, name


def test_spin_on_ice_stays_finite(vehicle: Vehicle) -> None:
    """mu = 0.1, 20 m/s, 0.1 rad front steer and 1500 N m of brake on each rear wheel
    (locks them on ice), 10 s: the car spins (heading beyond 180 deg, sideslip beyond
    1 rad), every output stays finite, and with brakes and no drive it never gains speed."""
    control = lambda t, y: {  # noqa: E731
        **front_steer(0.1), "T_rl": -1500.0, "T_rr": -1500.0, **{f"mu_{w}": 0.1 for w in WHEELS},
    }  # fmt: skip
    trace = run(vehicle.open({"vx0": 20.0}), 10.0, 0.005, control)
    assert all_finite(trace)
    assert np.max(np.abs(trace["psi"])) > math.pi and np.max(np.abs(trace["beta"])) > 1.0, "no spin"
    speed = np.hypot(trace["vx"], trace["vy"])
    assert np.max(speed) <= 20.0 * (1.0 + 1e-9)
    assert np.max(np.abs(trace["omega_rl"])) < 20.0 / 0.31 * 1.001


# ---------------------------------------------------------------------------------------
# Split-mu braking


@pytest.mark.parametrize("high_side", ["right", "left"])
def test_split_mu_braking_yaws_to_the_high_friction_side(vehicle: Vehicle, high_side: str) -> None:
    """mu 0.2 on one side, 0.9 on the other, 1200 N m of brake on every wheel at 25 m/s,
    wheels straight: the high-mu side brakes harder, so the car yaws towards it (high mu on
    the right: ``yaw_rate < 0`` from 0.1 s to 1 s and ``psi < 0``; mirrored on the left)."""
    low, high = 0.2, 0.9
    mu = {"fl": low, "rl": low, "fr": high, "rr": high} if high_side == "right" else {
        "fl": high, "rl": high, "fr": low, "rr": low}  # fmt: skip
    sign = -1.0 if high_side == "right" else 1.0
    control = lambda t, y: {  # noqa: E731
        **front_steer(0.0), **{f"T_{w}": -1200.0 for w in WHEELS}, **{f"mu_{w}": mu[w] for w in WHEELS},
    }  # fmt: skip
    trace = run(vehicle.open({"vx0": 25.0}), 1.0, 0.005, control)
    window = trace.after(0.1)
    assert np.all(sign * trace["yaw_rate"][window] > 0.0)
    assert sign * trace["psi"][-1] > 0.05, f"psi(1 s) = {trace['psi'][-1]:.4f}"
    assert sign * trace["y"][-1] > 0.0
    assert trace["vx"][-1] < 22.0, "not braking"


# ---------------------------------------------------------------------------------------
# Steering reaction torque (the quantity of the thesis's figures 3.10 and 3.11)


def steady_kingpin_torque(vehicle: Vehicle, kmh: float, mu: float, delta_deg: float) -> float:
    """Mean T_kingpin_f over 5-6 s of a steady turn, speed held (all four wheels driven)."""
    v = kmh / 3.6
    p = {"vx0": v}
    steer = lambda t, y: {**front_steer(math.radians(delta_deg)), **{f"mu_{w}": mu for w in WHEELS}}  # noqa: E731
    trace = run(vehicle.open(p), 6.0, H, combine(steer, speed_hold(vehicle, v, p, kp_total=5000.0)))
    return steady_mean(trace, 5.0)["T_kingpin_f"]


def test_kingpin_torque_opposes_steer_and_saturates_with_friction(vehicle: Vehicle) -> None:
    """At 20 km/h: the reaction torque is self-centring (``T_kingpin_f delta < 0``, both
    directions, mirror-equal); on mu 0.2 it has saturated by 10 deg (15 deg within 5 % of
    10 deg) at well under half the dry-road value, while on mu 0.8 it still grows
    (15 deg > 1.2 x 10 deg): the shape of the thesis's figure 3.10."""
    left = steady_kingpin_torque(vehicle, 20.0, 0.8, 5.0)
    right = steady_kingpin_torque(vehicle, 20.0, 0.8, -5.0)
    assert left < 0.0 < right
    assert right == pytest.approx(-left, rel=1e-9)
    ice10, ice15 = (steady_kingpin_torque(vehicle, 20.0, 0.2, a) for a in (10.0, 15.0))
    dry10, dry15 = (steady_kingpin_torque(vehicle, 20.0, 0.8, a) for a in (10.0, 15.0))
    assert max(ice10, ice15, dry10, dry15) < 0.0
    assert abs(ice15 / ice10 - 1.0) < 0.05, (ice10, ice15)
    assert abs(ice10) < 0.5 * abs(dry10), (ice10, dry10)
    assert abs(dry15) > 1.2 * abs(dry10), (dry10, dry15)


# ---------------------------------------------------------------------------------------
# Bad input: refused, logged, instance still usable


def reference_run(vehicle: Vehicle, parameters: Mapping[str, float] | None = None) -> Trace:
    """A clean run to compare the instances that had a value refused with: 20 m/s,
    0.02 rad front steer from 0.5 s, 2 s."""
    return run(vehicle.open(dict(parameters or {"vx0": 20.0})), 2.0, H, step_steer_with_drive(0.5))


def assert_same_run(a: Trace, b: Trace) -> None:
    for name in a.data:
        assert np.array_equal(a[name], b[name]), name


@pytest.mark.parametrize(
    "name, value, reason",
    [
        ("delta_fl", math.nan, "not a finite number"),
        ("delta_fl", 2.0, "above its maximum 1"),
        ("mu_fl", -0.1, "below its minimum 0"),
        ("T_rl", math.inf, "not a finite number"),
    ],
)
def test_bad_input_is_refused_and_the_instance_stays_usable(
    vehicle: Vehicle, name: str, value: float, reason: str
) -> None:
    """Setting a bad input after 1 s of a run: fmi2SetReal returns fmi2Error (fmpy raises
    FMICallException), the log names the variable, the value and the reason, the input
    keeps its previous value, and the rest of the run is bit-identical to a clean one."""
    clean = reference_run(vehicle)
    inst = vehicle.open({"vx0": 20.0})
    first = run(inst, 1.0, H, step_steer_with_drive(0.5))
    before = inst.get(name)[0]
    with pytest.raises(FMICallException) as caught:
        inst.set(**{name: value})
    assert caught.value.status == fmi2Error
    errors = inst.errors()
    assert errors and name in errors[-1] and reason in errors[-1], errors[-1:]
    assert inst.get(name)[0] == before
    second = run(inst, 2.0, H, step_steer_with_drive(0.5))
    joined = Trace(
        np.concatenate([first.t, second.t[1:]]),
        {k: np.concatenate([first[k], second[k][1:]]) for k in first.data},
    )
    assert_same_run(joined, clean)


@pytest.mark.parametrize("value", [0.0, -1.0])
def test_bad_mass_is_refused_and_the_instance_stays_usable(vehicle: Vehicle, value: float) -> None:
    """``m = 0`` and ``m = -1`` before initialization: fmi2Error, a log line naming ``m``;
    the instance keeps the default mass, initializes and runs exactly like a clean one."""
    clean = reference_run(vehicle)
    inst = vehicle.instantiate()
    vehicle.set_parameters(inst, {"vx0": 20.0})
    with pytest.raises(FMICallException) as caught:
        inst.set(m=value)
    assert caught.value.status == fmi2Error
    assert inst.errors() and "m = " in inst.errors()[-1] and "refused" in inst.errors()[-1], inst.errors()
    vehicle.initialize(inst)
    assert inst.get("m")[0] == 1573.0
    assert_same_run(run(inst, 2.0, H, step_steer_with_drive(0.5)), clean)


def test_non_finite_state_returns_discard_with_last_successful_time(vehicle: Vehicle) -> None:
    """A wheel torque of 1e308 is refused (every input has its physical range). A pitch of
    1e308 (finite, so a valid start value) makes the first RK4 stage overflow
    (``K_pitch pitch / Iy > DBL_MAX``): fmi2DoStep returns fmi2Discard and
    fmi2LastSuccessfulTime is the communication point where the step began."""
    inst = vehicle.open({"vx0": 20.0})
    with pytest.raises(FMICallException) as refused_input:
        inst.set(T_rl=1e308)
    assert refused_input.value.status == 3
    assert any("T_rl" in r.message and "above its maximum" in r.message for r in inst.log)
    vehicle.free(inst)
    inst = vehicle.open({"vx0": 20.0, "pitch": 1e308})
    with pytest.raises(FMICallException) as caught:
        inst.fmu.doStep(0.0, H)
    assert caught.value.status == fmi2Discard
    assert inst.fmu.getRealStatus(fmi2LastSuccessfulTime) == pytest.approx(0.0, abs=1e-12)
    assert any("non-finite" in r.message for r in inst.log)


def test_diverging_solver_discards_mid_step_at_the_right_time(vehicle: Vehicle) -> None:
    """A divergence inside a long step: ``tau_acc = 1e-4`` puts the lag states outside
    RK4's stability region at the 1 ms sub-step (h/tau = 10, growth x291 per sub-step), so
    the state overflows after ~0.12 s. One 0.5 s doStep must stop at the last good
    sub-step: fmi2Discard with fmi2LastSuccessfulTime strictly inside the step, equal to
    the start of the first failing 1 ms step of a twin instance, and the outputs there
    equal to the twin's. After fmi2Reset the instance runs like a new one."""
    p = {"vx0": 20.0, "tau_acc": 1e-4}
    big = vehicle.open(p)
    with pytest.raises(FMICallException) as caught:
        big.fmu.doStep(0.0, 0.5)
    assert caught.value.status == fmi2Discard
    last = big.fmu.getRealStatus(fmi2LastSuccessfulTime)
    assert 0.0 < last < 0.5

    twin = vehicle.open(p)
    t_fail = None
    for k in range(500):
        try:
            twin.fmu.doStep(k * 1e-3, 1e-3)
        except FMICallException as e:
            assert e.status == fmi2Discard
            t_fail = k * 1e-3
            break
    assert t_fail is not None
    assert last == pytest.approx(t_fail, abs=1e-9)
    assert twin.fmu.getRealStatus(fmi2LastSuccessfulTime) == pytest.approx(t_fail, abs=1e-9)
    names = ["vx", "vy", "yaw_rate", "x", "omega_fl"]
    np.testing.assert_allclose(big.get(*names), twin.get(*names), rtol=1e-12, atol=0)

    big.fmu.reset()
    vehicle.set_parameters(big, {"vx0": 20.0})
    vehicle.initialize(big)
    assert_same_run(run(big, 2.0, H, step_steer_with_drive(0.5)), reference_run(vehicle))


# ---------------------------------------------------------------------------------------
# FMU state


def busy_control(t: float, y: Mapping[str, float]) -> dict[str, float]:
    """Sine steer, rear drive and a low-mu front-left wheel: every part of the state moves."""
    return {**front_steer(0.05 * math.sin(2 * math.pi * 0.7 * t)), "T_rl": 100.0, "T_rr": 100.0, "mu_fl": 0.5}


def test_fmu_state_round_trip_is_bit_identical(vehicle: Vehicle) -> None:
    """Get the state at 1 s, run to 2 s; set the state back and run again; deserialize the
    serialized state into a second instance opened with *other* parameters (Dugoff,
    vx0 = 5) and run: all three continuations are bit-identical (the state carries the
    parameters, the clock and the inputs)."""
    a = vehicle.open({"vx0": 20.0})
    run(a, 1.0, H, busy_control)
    state = a.fmu.getFMUstate()
    blob = a.fmu.serializeFMUstate(state)
    assert isinstance(blob, bytes) and blob[:8] == b"SBW4WSST"
    first = run(a, 2.0, H, busy_control)
    a.fmu.setFMUstate(state)
    a.time = 1.0
    again = run(a, 2.0, H, busy_control)
    assert_same_run(first, again)

    b = vehicle.open({"vx0": 5.0, "tire_model": DUGOFF})
    restored = b.fmu.deSerializeFMUstate(blob)
    b.fmu.setFMUstate(restored)
    b.time = 1.0
    assert b.get_integer("tire_model") == [MAGIC_FORMULA]
    third = run(b, 2.0, H, busy_control)
    assert_same_run(first, third)
    a.fmu.freeFMUstate(state)
    b.fmu.freeFMUstate(restored)
