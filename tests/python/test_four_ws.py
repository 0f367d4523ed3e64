"""FourWsController: Horiuchi's law read back from the FMU, and the controller in closed
loop with Vehicle4WS.fmu (Co-Simulation, 1 ms macro steps, ``cosim.py``; the car first,
then the controller, so the controller's sample at ``t_k+1`` sees the car at ``t_k+1`` and
its angles are held over the next step).

Speed is held by ``vehicle_helpers.SpeedHold`` (feed-forward of the straight-line
resistances plus 1000 N m per m/s on the drive torques of all four wheels), evaluated at
every macro step from the car's current ``vx``.

Tolerances and why:

* Gains: the FMU's ``k_delta``, ``k_Omega`` equal the formula of docs/four_ws.md on the
  XML's parameters to 1e-12 relative (the same arithmetic), and the values worked out by
  hand to four decimals (``HAND_K_OMEGA``) to 5e-5.
* Linear range (20 m/s, 0.01 and 0.02 rad front step on mu 0.85, mean over 4-5 s):
  Horiuchi's steady sideslip below 10 % of FrontOnly's (measured ~1 %, the law makes it
  zero only for the linear single-track model); yaw-rate peak at most 1.01 x its steady
  value (the law makes the yaw answer a first-order lag; measured 1.0002). Steady yaw gain
  against the law's prediction for the linear single-track model,
  ``r/delta_f = 2 Cf L / (2 Cf lf^2 / V + 2 Cr lr (k_Omega + lr / V))`` = 5.00 1/s at
  20 m/s: within 5 % (measured -2.2 %), because the model has two linear effects the
  single-track model leaves out, the pneumatic trails (which shorten the front and lengthen
  the rear lever arm by ~27 mm) and the yaw moment of the rolling resistance of the
  laterally loaded outer wheels (docs/vehicle.md section 10). With both added (trails
  measured in the run as ``-sum Mz / sum Fy`` per axle),
  ``r/delta_f = (2 Cf (lf - tf) - 2 Cr (lr + tr) k_delta) /
  (2 Cf (lf - tf) lf / V + 2 Cr (lr + tr) (k_Omega + lr / V) + f_r m h V)``:
  within 1 % (measured 0.09 % and 0.38 %; the rest grows with ay^2).
* Limit manoeuvre: a fixed manoeuvre (FMVSS 126-style sine with dwell, 0.7 Hz, 500 ms
  dwell at the second peak, front amplitude 0.06 rad, 20 m/s, mu 0.5): the guard must act
  in HoriuchiGuard and never in the other modes. Over the amplitudes 0.04, 0.06, 0.08 rad
  (0.08: Horiuchi's car spins, peak sideslip 14 deg) the guard's peak sideslip is at most
  1 % (+ 1e-4 rad) above Horiuchi's (measured +0.20 %, -0.02 %, +0.6 %): the guard moves
  side force between the two wheels of an axle and leaves the axle's force, and withdraws
  while the car slides, so it neither buys nor costs stability (docs/results.md §5 has the
  sweep 0.03-0.10 rad at 20 and 25 m/s).
"""

from __future__ import annotations

import math
import zipfile
from collections.abc import Callable, Iterator
from pathlib import Path

import numpy as np
import pytest
from fmpy import read_model_description
from fmpy.fmi1 import FMICallException
from fmpy.fmi2 import fmi2Error
from fmpy.validation import validate_fmu
from vehicle_helpers import WHEELS, Vehicle, speed_hold, start_values, unzip_fmu

from sbw4ws_sim.fmu.cosim import CoSim, Trace, open_stage, set_value, sine_with_dwell
from sbw4ws_sim.fmu.importer import Importer, Instance

REPO_ROOT = Path(__file__).resolve().parents[2]
FOUR_WS_FMU = REPO_ROOT / "dist" / "FourWsController.fmu"
VEHICLE_FMU = REPO_ROOT / "dist" / "Vehicle4WS.fmu"
H = 1e-3  # s, macro step = the controller's Ts = the car's solver_step
MODES = {"FrontOnly": 1, "Horiuchi": 2, "HoriuchiGuard": 3}
#: docs/four_ws.md section 1
HAND_K_DELTA = -0.9234
HAND_K_OMEGA = {10.0: 0.0914, 20.0: 0.2335, 30.0: 0.3644}

V_LINEAR = 20.0  # m/s
STEP_ON = 0.5  # s
LINEAR_END = 5.0  # s
STEADY_FROM = 4.0  # s

#: the limit manoeuvre (module docstring)
LIMIT_V = 20.0  # m/s
LIMIT_MU = 0.5
LIMIT_AMPLITUDE = 0.06  # rad at the front wheels
LIMIT_END = 5.0  # s


# ---------------------------------------------------------------------------------------
# Fixtures


@pytest.fixture(scope="module")
def fws(tmp_path_factory: pytest.TempPathFactory) -> Iterator[Importer]:
    if not FOUR_WS_FMU.is_file():
        pytest.fail(f"{FOUR_WS_FMU} is missing: build it with `make fmus`", pytrace=False)
    target = tmp_path_factory.mktemp("FourWsController")
    with zipfile.ZipFile(FOUR_WS_FMU) as archive:
        archive.extractall(target)
    importer = Importer(target, read_model_description(str(target)))
    yield importer
    importer.close()


@pytest.fixture(scope="module")
def vehicle(tmp_path_factory: pytest.TempPathFactory) -> Iterator[Vehicle]:
    if not VEHICLE_FMU.is_file():
        pytest.fail(f"{VEHICLE_FMU} is missing: build it with `make fmus`", pytrace=False)
    v = Vehicle(unzip_fmu(VEHICLE_FMU, tmp_path_factory.mktemp("Vehicle4WS")))
    yield v
    v.close()


def controller_defaults(fws: Importer) -> dict[str, float]:
    return start_values(fws.md)


# ---------------------------------------------------------------------------------------
# The law, read back from the FMU


def test_validate_fmu() -> None:
    problems = validate_fmu(str(FOUR_WS_FMU))
    assert problems == [], "\n".join(problems)


def horiuchi_gains(p: dict[str, float], v: float) -> tuple[float, float]:
    """``(k_delta, k_Omega)`` of docs/four_ws.md section 1 (``v >= v_min``)."""
    cf, cr, m, lf, lr = p["C_alpha_f"], p["C_alpha_r"], p["m"], p["lf"], p["lr"]
    return -cf / cr, (m * v * v + 2.0 * (lf * cf - lr * cr)) / (2.0 * cr * v)


def open_controller(fws: Importer, mode: str, **inputs: float) -> Instance:
    """A controller instance in ``mode``, initialized with ``inputs``, at t = 0."""
    inst = fws.instantiate("CoSimulation", mode)
    set_value(inst, "mode", MODES[mode])
    inst.fmu.setupExperiment(startTime=0.0)
    inst.fmu.enterInitializationMode()
    inst.set(**inputs)
    inst.fmu.exitInitializationMode()
    return inst


def sample(inst: Instance, **inputs: float) -> dict[str, float]:
    """Sets inputs, takes one sample (one ``Ts`` step) and reads the angles."""
    inst.set(**inputs)
    inst.step(H)
    names = ("delta_fl", "delta_fr", "delta_rl", "delta_rr", "delta_r_cmd")
    return dict(zip(names, inst.get(*names)))


@pytest.mark.parametrize("v", sorted(HAND_K_OMEGA))
def test_horiuchi_gains_from_the_fmu_outputs(fws: Importer, v: float) -> None:
    """Horiuchi mode at ``vx = v``: ``delta_f = 0.01`` with ``yaw_rate = 0`` gives
    ``k_delta``, ``yaw_rate = 0.1`` with ``delta_f = 0`` gives ``k_Omega`` (both inside
    the 5 deg rear limit), read from ``delta_r_cmd``; both rear wheels get it and both
    front wheels ``delta_f``."""
    inst = open_controller(fws, "Horiuchi", vx=v)
    out = sample(inst, delta_f=0.01, yaw_rate=0.0)
    k_delta = out["delta_r_cmd"] / 0.01
    assert out["delta_rl"] == out["delta_rr"] == out["delta_r_cmd"]
    assert out["delta_fl"] == out["delta_fr"] == 0.01
    out = sample(inst, delta_f=0.0, yaw_rate=0.1)
    k_omega = out["delta_r_cmd"] / 0.1
    assert out["delta_rl"] == out["delta_rr"] == out["delta_r_cmd"]
    assert out["delta_fl"] == out["delta_fr"] == 0.0
    fws.free(inst)
    expected = horiuchi_gains(controller_defaults(fws), v)
    print(f"V = {v:.0f} m/s: k_delta {k_delta:.6f}, k_Omega {k_omega:.6f} s")
    assert k_delta == pytest.approx(expected[0], rel=1e-12)
    assert k_omega == pytest.approx(expected[1], rel=1e-12)
    assert abs(k_delta - HAND_K_DELTA) <= 5e-5
    assert abs(k_omega - HAND_K_OMEGA[v]) <= 5e-5


# ---------------------------------------------------------------------------------------
# Closed loop FourWsController + Vehicle4WS

Steer = Callable[[float], float]

CONNECTIONS = {
    **{f"Fz_{w}": ("car", f"Fz_{w}") for w in WHEELS},
    **{f"Fy_{w}": ("car", f"Fy_{w}") for w in WHEELS},
    "vx": ("car", "vx"),
    "yaw_rate": ("car", "yaw_rate"),
}
RECORD = {
    "car": ["vx", "vy", "yaw_rate", "beta", "ay", "x", "y", *[f"Fy_{w}" for w in WHEELS], *[f"Mz_{w}" for w in WHEELS]],
    "ctl": [*[f"delta_{w}" for w in WHEELS], "delta_r_cmd", *[f"guard_{w}" for w in WHEELS]],
}


def four_ws_loop(vehicle: Vehicle, fws: Importer, mode: str, v: float, steer: Steer, t_end: float, mu: float) -> Trace:
    """The car (``vx0 = v``, friction ``mu`` under every wheel) and the controller in
    ``mode`` (``mu`` as its friction input); ``steer(t)`` is the front command."""
    car = open_stage(vehicle.importer, "car", {"vx0": v}, {f"delta_{w}": ("ctl", f"delta_{w}") for w in WHEELS})
    ctl = open_stage(fws, "ctl", {"mode": MODES[mode]}, CONNECTIONS)
    loop = CoSim([car, ctl], H)
    loop.initialize({"car": {f"mu_{w}": mu for w in WHEELS}, "ctl": {"mu": mu}})
    hold = speed_hold(vehicle, v)

    def external(t: float) -> dict[str, dict[str, float]]:
        torque = hold.torque(car.inst.get("vx")[0])
        return {"car": {f"T_{w}": torque for w in WHEELS}, "ctl": {"delta_f": steer(t)}}

    trace = loop.run(t_end, RECORD, external)
    for s in (car, ctl):
        assert s.inst.errors() == [], s.inst.errors()
    vehicle.free(car.inst)
    fws.free(ctl.inst)
    assert all(np.all(np.isfinite(x)) for x in trace.data.values())
    return trace


def step(delta: float) -> Steer:
    return lambda t: delta if t >= STEP_ON - 1e-12 else 0.0


@pytest.fixture(scope="module", params=[0.01, 0.02], ids=lambda d: f"delta{d}")
def linear_runs(request: pytest.FixtureRequest, vehicle: Vehicle, fws: Importer) -> tuple[float, dict[str, Trace]]:
    delta = request.param
    runs = {mode: four_ws_loop(vehicle, fws, mode, V_LINEAR, step(delta), LINEAR_END, 0.85) for mode in MODES}
    return delta, runs


def steady(trace: Trace, key: str) -> float:
    return float(np.mean(trace[key][trace.t >= STEADY_FROM - 1e-12]))


def test_horiuchi_linear_range_zero_sideslip_no_overshoot_predicted_gain(
    vehicle: Vehicle, linear_runs: tuple[float, dict[str, Trace]]
) -> None:
    """Module docstring, "Linear range"."""
    delta, runs = linear_runs
    front, hor = runs["FrontOnly"], runs["Horiuchi"]
    beta_f, beta_h = steady(front, "car.beta"), steady(hor, "car.beta")
    r_h = steady(hor, "car.yaw_rate")
    peak = float(np.max(hor["car.yaw_rate"]))
    v = steady(hor, "car.vx")
    p = vehicle.defaults
    cf, cr, m, lf, lr = p["C_alpha_f"], p["C_alpha_r"], p["m"], p["lf"], p["lr"]
    k_delta, k_omega = horiuchi_gains(p, v)
    plain = 2 * cf * (lf + lr) / (2 * cf * lf * lf / v + 2 * cr * lr * (k_omega + lr / v))
    trail = {
        axle: -sum(steady(hor, f"car.Mz_{w}") for w in wheels) / sum(steady(hor, f"car.Fy_{w}") for w in wheels)
        for axle, wheels in (("f", ("fl", "fr")), ("r", ("rl", "rr")))
    }
    tf, tr = trail["f"], trail["r"]
    corrected = (2 * cf * (lf - tf) - 2 * cr * (lr + tr) * k_delta) / (
        2 * cf * (lf - tf) * lf / v + 2 * cr * (lr + tr) * (k_omega + lr / v) + p["f_roll"] * m * p["h_cg"] * v
    )
    gain = r_h / delta
    print(
        f"delta {delta}: beta Horiuchi {beta_h:.2e} vs FrontOnly {beta_f:.2e} ({beta_h / beta_f:.1%}); "
        f"yaw peak/steady {peak / r_h:.5f}; gain {gain:.4f} 1/s, single-track {plain:.4f} "
        f"({gain / plain - 1:+.2%}), with trails {tf * 1e3:.1f}/{tr * 1e3:.1f} mm and rolling moment "
        f"{corrected:.4f} ({gain / corrected - 1:+.2%}); FrontOnly gain {steady(front, 'car.yaw_rate') / delta:.4f}"
    )
    assert abs(beta_h) < 0.1 * abs(beta_f)
    assert peak <= 1.01 * r_h
    assert plain == pytest.approx(5.0, abs=0.01)
    assert gain == pytest.approx(plain, rel=0.05)
    assert gain == pytest.approx(corrected, rel=0.01)


def test_guard_stays_off_in_the_linear_range(linear_runs: tuple[float, dict[str, Trace]]) -> None:
    """Far from saturation the guard never acts, so HoriuchiGuard is Horiuchi bit for bit."""
    _, runs = linear_runs
    guard, hor = runs["HoriuchiGuard"], runs["Horiuchi"]
    for w in WHEELS:
        assert not np.any(guard[f"ctl.guard_{w}"])
    for key in hor.data:
        assert guard[key].tobytes() == hor[key].tobytes(), key


@pytest.fixture(scope="module")
def limit_runs(vehicle: Vehicle, fws: Importer) -> dict[str, Trace]:
    steer = sine_with_dwell(LIMIT_AMPLITUDE)
    return {mode: four_ws_loop(vehicle, fws, mode, LIMIT_V, steer, LIMIT_END, LIMIT_MU) for mode in MODES}


def peaks(trace: Trace) -> dict[str, float]:
    return {
        "beta": float(np.max(np.abs(trace["car.beta"]))),
        "vy": float(np.max(np.abs(trace["car.vy"]))),
        "yaw_rate": float(np.max(np.abs(trace["car.yaw_rate"]))),
    }


def test_guard_acts_only_in_its_mode_on_the_limit_manoeuvre(limit_runs: dict[str, Trace]) -> None:
    """Module docstring, "Limit manoeuvre"; prints the table of peaks and the guard's
    change against Horiuchi."""
    table = {mode: peaks(tr) for mode, tr in limit_runs.items()}
    active = {mode: {w: int(np.count_nonzero(tr[f"ctl.guard_{w}"])) for w in WHEELS} for mode, tr in limit_runs.items()}
    print(f"\nsine with dwell {LIMIT_AMPLITUDE} rad, {LIMIT_V} m/s, mu {LIMIT_MU}")
    print(f"{'mode':14s} {'beta [rad]':>11s} {'vy [m/s]':>9s} {'r [rad/s]':>10s}  guard samples fl/fr/rl/rr")
    for mode, row in table.items():
        counts = "/".join(str(active[mode][w]) for w in WHEELS)
        print(f"{mode:14s} {row['beta']:11.4f} {row['vy']:9.4f} {row['yaw_rate']:10.4f}  {counts}")
    assert sum(active["HoriuchiGuard"].values()) > 0
    assert sum(active["FrontOnly"].values()) == 0 and sum(active["Horiuchi"].values()) == 0
    assert table["Horiuchi"]["beta"] < table["FrontOnly"]["beta"]


@pytest.mark.parametrize("amplitude", [0.04, 0.08])
def test_guard_never_makes_peak_sideslip_worse_than_horiuchi(
    vehicle: Vehicle, fws: Importer, limit_runs: dict[str, Trace], amplitude: float
) -> None:
    """Module docstring, "Limit manoeuvre": the amplitude sweep (0.06 rad from the fixture)."""
    steer = sine_with_dwell(amplitude)
    runs = {mode: four_ws_loop(vehicle, fws, mode, LIMIT_V, steer, LIMIT_END, LIMIT_MU) for mode in ("Horiuchi", "HoriuchiGuard")}
    for a, r in ((amplitude, runs), (LIMIT_AMPLITUDE, limit_runs)):
        hor, guard = peaks(r["Horiuchi"])["beta"], peaks(r["HoriuchiGuard"])["beta"]
        print(f"amplitude {a}: peak beta Horiuchi {hor:.5f}, guard {guard:.5f} rad ({guard / hor - 1:+.2%})")
        assert guard <= 1.01 * hor + 1e-4


# ---------------------------------------------------------------------------------------
# Bad inputs


def drive(inst: Instance, n: int) -> np.ndarray:
    """``n`` samples with fixed inputs: 20 m/s, a left turn, the front-left tyre saturated
    (so the guard acts too)."""
    inst.set(delta_f=0.05, vx=20.0, yaw_rate=0.2, Fz_fl=5000.0, Fy_fl=4500.0, mu=0.85)
    return inst.run(n, H, ["delta_fl", "delta_fr", "delta_rl", "delta_rr", "delta_r_cmd"])


@pytest.mark.parametrize(
    "name, value, when, reason",
    [
        ("vx", math.nan, "step", "not a finite number"),
        ("mu", -1.0, "step", "below its minimum 0"),
        ("guard_release", 2.0, "instantiated", "above its maximum 1"),
    ],
)
def test_bad_input_is_refused_and_the_instance_stays_usable(
    fws: Importer, name: str, value: float, when: str, reason: str
) -> None:
    """fmi2Error, a log line naming the variable, the value and the reason; the variable
    keeps its value and the instance runs bit-identically to a clean one."""
    clean = open_controller(fws, "HoriuchiGuard")
    expected = drive(clean, 100)
    fws.free(clean)
    default = controller_defaults(fws)[name]
    if when == "instantiated":
        inst = fws.instantiate("CoSimulation", "bad")
    else:
        inst = open_controller(fws, "HoriuchiGuard")
    first = np.empty((0, 5))
    if when == "step":
        first = drive(inst, 40)
        before = inst.get(name)[0]
    with pytest.raises(FMICallException) as caught:
        set_value(inst, name, value)
    assert caught.value.status == fmi2Error
    errors = inst.errors()
    assert len(errors) == 1 and f"{name} = " in errors[0] and reason in errors[0], errors
    if when == "instantiated":  # fmi2GetReal is not allowed before initialization
        inst.fmu.setupExperiment(startTime=0.0)
        inst.fmu.enterInitializationMode()
        inst.fmu.exitInitializationMode()
        before = default
    assert inst.get(name)[0] == before
    rest = drive(inst, 100 - len(first))
    fws.free(inst)
    assert np.concatenate([first, rest]).tobytes() == expected.tobytes()
