"""The car linearized from Vehicle4WS.fmu's own directional derivatives through fmpy
(``sbw4ws_sim.analysis.linearize_vehicle``): the trims, the 2WS car against the bicycle model of
``sbw4ws_sim.analysis.bicycle``, Horiuchi's law as a state feedback against the FourWsController FMU
itself, the CLI, and one-line errors for points that do not exist.

Tolerances and why:

* Bicycle model: eigenvalues from trace and determinant against numpy's to 1e-12; its
  steady yaw gain against the independent formula ``V / (L + K_us V^2)`` to 1e-12; with
  Horiuchi's law its steady sideslip is zero (to 1e-12 of the yaw rate's contribution).
* The law against the FMU: the same arithmetic, so the FMU's ``delta_r_cmd`` equals
  ``HoriuchiLaw.rear_steer`` to 1e-12 relative; the gains ``K`` (and ``k_delta``) against
  central differences of the FMU's outputs (steps 1e-5 of the input) to 1e-6 relative, the
  error of the differences being of order step^2 times the curvature of ``k_Omega``.
* Trims, read back through a fresh instance's outputs and derivatives: every derivative but
  those of x, y, psi below 1e-8 in SI units (the trim's own stop is 1e-10 of the states'
  nominals); the turn's lateral acceleration equals the target to 1e-9; the torques balance
  drag, rolling resistance and the tyres' Fx to 1e-9.
* The delivered A, B against central differences at a 5 m/s2 turn: 1e-5 of each row's
  largest entry (the differences' own error).
* Linear range: the 2WS car's yaw/sideslip eigenvalues within 1 % (``|lambda_car -
  lambda_bicycle| / |lambda_bicycle|``) of the bicycle model's at 10, 20, 30 m/s with the
  aligning moments (``trail0 = 0``, carcass ``tyre_lat_stiffness`` 1e12), rolling
  resistance and drag switched off; docs/results.md §10 says what remains (the coupling of
  yaw and wheel spin through the left/right difference of the longitudinal slips). The
  bicycle model with the wheels' spin inertia added to Iz (``with_spin_inertia``) within
  0.1 %, or 1.5 times its first-order error ``(J_spin / Iz) |lambda| tau`` where that is
  larger (Horiuchi's yaw eigenvalue at 20 and 30 m/s). Horiuchi's closed loop within 1.5 %
  of the bicycle's (measured up to 1.28 %), its yaw-rate gain equal to the
  FourWsController FMU's central difference to 1e-6.
"""

from __future__ import annotations

import csv
import importlib.util
import subprocess
import sys
import zipfile
from collections.abc import Iterator
from pathlib import Path

import numpy as np
import pytest
from fmpy import read_model_description
from vehicle_helpers import bicycle_yaw_gain

from sbw4ws_sim.analysis import linearize
from sbw4ws_sim.analysis.bicycle import Bicycle, eigenvalues, spin_inertia, with_spin_inertia, with_wheel_spin
from sbw4ws_sim.analysis.horiuchi import HoriuchiLaw
from sbw4ws_sim.analysis.linearize_vehicle import (
    POSE,
    WHEELS,
    YAW_SIDESLIP,
    CarLinearization,
    OperatingPoint,
    horiuchi_of_car,
    linearize_car,
)
from sbw4ws_sim.analysis.vehicle import CarGeometry, start_values
from sbw4ws_sim.car.runner import car_ties
from sbw4ws_sim.errors import InputError
from sbw4ws_sim.fmu.importer import Importer, Instance

#: the linear range of the bicycle model: no aligning moment, no rolling resistance, no drag
LINEAR_CAR = {"trail0": 0.0, "tyre_lat_stiffness": 1e12, "f_roll": 0.0, "Cd": 0.0}
HORIUCHI = 2  # FourWsController's enumeration FourWsMode
H = 1e-3  # the controller's sample time


@pytest.fixture(scope="module")
def car_fmu(dist_dir: Path) -> Path:
    path = dist_dir / "Vehicle4WS.fmu"
    if not path.is_file():
        pytest.fail(f"{path} is missing: build it with `make fmus`", pytrace=False)
    return path


@pytest.fixture(scope="module")
def car_defaults(car_fmu: Path) -> dict[str, float]:
    return start_values(read_model_description(str(car_fmu)))


@pytest.fixture(scope="module")
def controller(dist_dir: Path, tmp_path_factory: pytest.TempPathFactory) -> Iterator[Importer]:
    path = dist_dir / "FourWsController.fmu"
    if not path.is_file():
        pytest.fail(f"{path} is missing: build it with `make fmus`", pytrace=False)
    target = tmp_path_factory.mktemp("FourWsController")
    with zipfile.ZipFile(path) as archive:
        archive.extractall(target)
    importer = Importer(target, read_model_description(str(target)))
    yield importer
    importer.close()


# ---------------------------------------------------------------------------------------
# The bicycle model


@pytest.mark.parametrize("v", [5.0, 10.0, 20.0, 30.0, 50.0])
def test_bicycle_eigenvalues_and_steady_gain(car_defaults: dict[str, float], v: float) -> None:
    bike = Bicycle.of_car(car_defaults)
    assert (bike.c_f, bike.c_r) == (2 * car_defaults["C_alpha_f"], 2 * car_defaults["C_alpha_r"])
    mine = eigenvalues(bike.a(v))
    numpy = np.linalg.eigvals(bike.a(v))
    assert np.allclose(np.sort_complex(mine), np.sort_complex(numpy), rtol=1e-12, atol=0.0)
    assert all(z.real < 0 for z in mine), "the understeering bicycle is stable at every speed"
    delta_f, _ = bike.steady_turn(v, ay=1.0)
    gain = (1.0 / v) / delta_f
    assert gain == pytest.approx(bicycle_yaw_gain(CarGeometry.of(car_defaults), v), rel=1e-12)


@pytest.mark.parametrize("v", [10.0, 20.0, 30.0])
def test_bicycle_with_horiuchis_law_has_zero_sideslip(car_defaults: dict[str, float], v: float) -> None:
    law = HoriuchiLaw.of({**car_defaults, "v_min": 5.0, "delta_r_max": 0.1})
    bike = Bicycle.of_car(car_defaults)
    k_omega = law.k_omega_used(v)[0]
    delta_f, vy = bike.steady_turn(v, 2.0, law.k_delta, k_omega)
    assert abs(vy) < 1e-12 * v * (2.0 / v) * bike.lr, vy
    closed = eigenvalues(bike.closed_loop(v, k_omega))
    # the sideslip answers on its own: one eigenvalue is -(Cf + Cr) / (m V)
    assert min(abs(closed - -(bike.c_f + bike.c_r) / (bike.m * v))) < 1e-9 * abs(closed).max()
    assert all(z.imag == 0.0 and z.real < 0 for z in closed)


# ---------------------------------------------------------------------------------------
# Horiuchi's law against the FourWsController FMU


def open_horiuchi(controller: Importer, parameters: dict[str, float]) -> Instance:
    inst = controller.instantiate("CoSimulation", "horiuchi")
    inst.set_integer(mode=HORIUCHI)
    inst.set(**parameters)
    inst.fmu.setupExperiment(startTime=0.0)
    inst.fmu.enterInitializationMode()
    inst.fmu.exitInitializationMode()
    return inst


def rear_angle(inst: Instance, delta_f: float, vx: float, yaw_rate: float) -> float:
    inst.set(delta_f=delta_f, vx=vx, yaw_rate=yaw_rate)
    inst.step(H)
    rl, rr, cmd = inst.get("delta_rl", "delta_rr", "delta_r_cmd")
    assert rl == rr == cmd
    return cmd


#: a car other than the default, so that the ties' part shows
HEAVY_CAR = {"m": 1850.0, "lf": 1.05, "lr": 1.30, "C_alpha_f": 61000.0, "C_alpha_r": 70000.0}


@pytest.mark.parametrize("vx", [3.0, 10.0, 20.0, 35.0])
def test_horiuchi_feedback_equals_the_controller_fmu(
    controller: Importer, car_defaults: dict[str, float], dist_dir: Path, vx: float
) -> None:
    """The law of ``horiuchi_of_car`` (the controller's start values, its car parameters
    following the car's through the ties) against the FMU with those parameters: the rear
    angle itself, and ``K`` against the FMU's outputs for small changes of ``vx``,
    ``yaw_rate`` and ``delta_f`` (3 m/s lies in the low-speed fade)."""
    car = {**car_defaults, **HEAVY_CAR}
    law = horiuchi_of_car(car, dist_dir / "FourWsController.fmu", car_ties(dist_dir))
    assert (law.m, law.lf, law.lr, law.c_alpha_f, law.c_alpha_r) == tuple(HEAVY_CAR.values())
    inst = open_horiuchi(controller, {name: float(getattr(law, field)) for name, field in (
        ("m", "m"), ("lf", "lf"), ("lr", "lr"), ("C_alpha_f", "c_alpha_f"), ("C_alpha_r", "c_alpha_r"))})  # fmt: skip
    delta_f, yaw_rate = 0.01, 0.05
    assert rear_angle(inst, delta_f, vx, yaw_rate) == pytest.approx(law.rear_steer(delta_f, vx, yaw_rate), rel=1e-12)
    states = ("vx", "vy", "yaw_rate")
    k = law.feedback(states, vx, yaw_rate, delta_f)
    assert k[1] == 0.0
    for name, index, step in (("vx", 0, 1e-5 * vx), ("yaw_rate", 2, 1e-5)):
        point = {"delta_f": delta_f, "vx": vx, "yaw_rate": yaw_rate}
        up = rear_angle(inst, **{**point, name: point[name] + step})
        down = rear_angle(inst, **{**point, name: point[name] - step})
        assert (up - down) / (2 * step) == pytest.approx(k[index], rel=1e-6), name
    up = rear_angle(inst, delta_f + 1e-5, vx, yaw_rate)
    down = rear_angle(inst, delta_f - 1e-5, vx, yaw_rate)
    assert (up - down) / 2e-5 == pytest.approx(law.k_delta, rel=1e-6)
    controller.free(inst)


def test_horiuchi_feedback_refuses_the_rear_limit(car_defaults: dict[str, float]) -> None:
    law = HoriuchiLaw.of({**car_defaults, "v_min": 5.0, "delta_r_max": 0.0873})
    with pytest.raises(InputError, match="at its limit"):
        law.feedback(("vx", "yaw_rate"), 30.0, 0.5)


# ---------------------------------------------------------------------------------------
# Trims: checked through the FMU's own outputs and derivatives, in a fresh instance


def evaluate_at(car_fmu: Path, unzipped: Path, lin: CarLinearization, parameters: dict[str, float]) -> tuple[dict[str, float], dict[str, float]]:
    """The outputs and the state derivatives of a new Model Exchange instance at the trim."""
    md = read_model_description(str(car_fmu))
    importer = Importer(unzipped, md)
    try:
        inst = importer.open("ModelExchange", parameters=parameters)
        inst.set(**dict(zip(lin.plant.inputs, lin.plant.u0.tolist(), strict=True)))
        inst.set_states(list(lin.plant.x0))
        derivatives = dict(zip(lin.plant.states, inst.derivatives().tolist(), strict=True))
        outputs = dict(zip(lin.plant.outputs, inst.get(*lin.plant.outputs), strict=True))
    finally:
        importer.close()
    return outputs, derivatives


@pytest.fixture(scope="module")
def car_unzipped(car_fmu: Path, tmp_path_factory: pytest.TempPathFactory) -> Path:
    target = tmp_path_factory.mktemp("Vehicle4WS")
    with zipfile.ZipFile(car_fmu) as archive:
        archive.extractall(target)
    return target


def test_straight_running_holds_the_speed_against_rolling_resistance_and_drag(
    car_fmu: Path, car_unzipped: Path, car_defaults: dict[str, float]
) -> None:
    v = 25.0
    lin = linearize_car(car_fmu, OperatingPoint(v))
    out, dx = evaluate_at(car_fmu, car_unzipped, lin, {})
    assert max(abs(dx[s]) for s in dx if s not in POSE) < 1e-8, dx
    assert out["vx"] == v
    assert max(abs(out["vy"]), abs(out["yaw_rate"]), abs(lin.delta_f), abs(lin.delta_r)) < 1e-12
    p = car_defaults
    drag = 0.5 * p["rho_air"] * p["Cd"] * p["frontal_area"] * v * v
    wheels = ("fl", "fr", "rl", "rr")
    assert sum(out[f"Fx_{w}"] for w in wheels) == pytest.approx(drag, rel=1e-9)
    for w, torque in zip(wheels, lin.torques, strict=True):
        rolling = p["f_roll"] * out[f"Fz_{w}"] * p["Rw"] * np.tanh(out[f"omega_{w}"] / p["omega_eps"])
        assert torque == pytest.approx(p["Rw"] * out[f"Fx_{w}"] + rolling, rel=1e-9), w
        # the wheel speed is the one its slip needs: Rw omega = V (1 + kappa)
        assert p["Rw"] * out[f"omega_{w}"] == pytest.approx(v * (1.0 + out[f"kappa_{w}"]), rel=1e-12), w
        assert 0.0 < out[f"kappa_{w}"] < 1e-2
    assert len(set(lin.torques)) == 1, "drive 'all' shares the torque equally"


@pytest.mark.parametrize("steering", ["2WS", "Horiuchi"])
def test_steady_cornering_zeroes_every_derivative_but_the_pose(
    car_fmu: Path, car_unzipped: Path, dist_dir: Path, car_defaults: dict[str, float], steering: str
) -> None:
    v, ay = 20.0, 4.0
    lin = linearize_car(car_fmu, OperatingPoint(v, ay, steering, "rear"))
    out, dx = evaluate_at(car_fmu, car_unzipped, lin, {})
    assert max(abs(dx[s]) for s in dx if s not in POSE) < 1e-8, dx
    assert dx["psi"] == pytest.approx(ay / v, rel=1e-12)
    assert out["ay"] == pytest.approx(ay, rel=1e-9)
    assert (out["vx"], out["yaw_rate"]) == (v, ay / v)
    assert lin.torques[0] == lin.torques[1] == 0.0 and lin.torques[2] == lin.torques[3] > 0.0
    assert out["roll"] > 0.0 and out["Fz_fr"] > out["Fz_fl"], "left turn: the body rolls onto the right wheels"
    bike = Bicycle.of_car(car_defaults)
    if steering == "2WS":
        assert lin.delta_r == 0.0
        # understeer: more steer than the bicycle's (aligning moments, load transfer)
        assert lin.delta_f > bike.steady_turn(v, ay)[0] > 0.0
    else:
        law = horiuchi_of_car(car_defaults, dist_dir / "FourWsController.fmu", car_ties(dist_dir))
        assert lin.delta_r == pytest.approx(law.rear_steer(lin.delta_f, v, ay / v), rel=1e-12)
        # zero for the bicycle model; the car's aligning moments and load transfer leave
        # about a quarter of 2WS's sideslip (measured 0.24)
        assert abs(out["beta"]) < 0.3 * abs(linearize_car(car_fmu, OperatingPoint(v, ay)).state("vy") / v)


def test_the_jacobian_at_a_turn_agrees_with_central_differences(car_fmu: Path, car_unzipped: Path) -> None:
    """The delivered A, B come from the FMU's directional derivatives; central differences
    of its derivatives (steps 1e-6 of each state's and input's scale) cross-check them."""
    lin = linearize_car(car_fmu, OperatingPoint(20.0, 5.0))
    md = read_model_description(str(car_fmu))
    importer = Importer(car_unzipped, md)
    try:
        inst = importer.open("ModelExchange")
        x0, u0 = lin.plant.x0, lin.plant.u0
        inputs = list(lin.plant.inputs)

        def f(x: np.ndarray, u: np.ndarray) -> np.ndarray:
            inst.set(**dict(zip(inputs, u.tolist(), strict=True)))
            inst.set_states(list(x))
            return inst.derivatives()

        def central(k: int, of_state: bool) -> np.ndarray:
            base = x0 if of_state else u0
            h = 1e-6 * max(1.0, abs(base[k]))
            up, down = base.copy(), base.copy()
            up[k] += h
            down[k] -= h
            if of_state:
                return (f(up, u0) - f(down, u0)) / (2 * h)
            return (f(x0, up) - f(x0, down)) / (2 * h)

        a = np.column_stack([central(k, True) for k in range(len(x0))])
        b = np.column_stack([central(k, False) for k in range(len(u0))])
    finally:
        importer.close()
    for exact, differences in ((lin.plant.A, a), (lin.plant.B, b)):
        scale = np.maximum(np.abs(exact).max(axis=1, keepdims=True), 1e-12)
        assert np.max(np.abs(exact - differences) / scale) < 1e-5


# ---------------------------------------------------------------------------------------
# Modes


def pair(values: np.ndarray | list[complex]) -> complex:
    """Of two eigenvalues, the one with ``Im >= 0`` (the slower if both are real)."""
    return max((complex(z) for z in values), key=lambda z: (z.imag, z.real))


@pytest.mark.parametrize("v", [10.0, 20.0, 30.0])
def test_linear_range_eigenvalues_within_1_percent_of_the_bicycle_model(
    car_fmu: Path, car_defaults: dict[str, float], v: float
) -> None:
    """2WS, straight running, aligning moments, rolling resistance and drag off. What is
    left (0.86 % at 10 m/s, 0.57 % at 20, 0.55 % at 30) is the yaw/wheel-spin coupling of
    the two-track car; the bicycle model extended by it (``with_wheel_spin``) gives the
    car's eigenvalues to 1e-6: roll, pitch and the lagged accelerations do not enter in
    straight running (the tyres' side force does not depend on the load at zero slip)."""
    lin = linearize_car(car_fmu, OperatingPoint(v), parameters=LINEAR_CAR)
    car, bike = pair([m.eigenvalue for m in lin.yaw_sideslip]), pair(lin.bicycle_eigenvalues())
    error = abs(car - bike) / abs(bike)
    print(f"V = {v:g} m/s: car {car:.5f}, bicycle {bike:.5f}, |difference| {100 * error:.3f} %")
    assert error < 0.01
    assert len(lin.yaw_sideslip) == 1 and car.imag > 0
    params = {**car_defaults, **LINEAR_CAR}
    extended = np.linalg.eigvals(with_wheel_spin(lin.bicycle, v, lin.bicycle.a(v), params))
    nearest = extended[np.argmin(abs(extended - car))]
    assert abs(nearest - car) < 1e-6 * abs(car)


def test_yaw_sideslip_modes_are_the_ones_of_vy_and_the_yaw_rate(car_fmu: Path) -> None:
    lin = linearize_car(car_fmu, OperatingPoint(20.0, 3.0))
    chosen = lin.yaw_sideslip
    share = [m.participation_in(YAW_SIDESLIP) for m in chosen]
    others = [m.participation_in(YAW_SIDESLIP) for m in lin.modes if m not in chosen]
    assert min(share) > 0.5 and max(others) < min(share), (share, others)
    assert all(set(m.participation) == set(lin.plant.states) - set(POSE) for m in lin.modes)
    assert all(sum(m.participation.values()) == pytest.approx(1.0, rel=1e-12) for m in lin.modes)
    # every eigenvalue of the full A is one of these modes' or an integrator's zero
    full = list(np.linalg.eigvals(lin.plant.A))
    kept = [m.eigenvalue for m in lin.modes] + [m.eigenvalue.conjugate() for m in lin.modes if m.eigenvalue.imag > 0]
    assert np.sum(np.abs(full) < 1e-9) == len(POSE)
    assert len(kept) == len(full) - len(POSE)
    tolerance = 1e-9 * max(abs(z) for z in full)
    for z in sorted(kept, key=lambda z: (z.real, z.imag)):
        nearest = min(range(len(full)), key=lambda k: abs(full[k] - z))
        assert abs(full.pop(nearest) - z) < tolerance, z
    assert np.all(np.abs(full) < 1e-9), "what is left is the integrators' zeros"


@pytest.mark.parametrize("v", [10.0, 20.0, 30.0])
def test_horiuchi_closed_loop_in_the_linear_range(
    car_fmu: Path, car_defaults: dict[str, float], controller: Importer, v: float
) -> None:
    """Horiuchi's law as ``A + B_r K``: two real eigenvalues (no overshoot), as in the
    bicycle model with the law, within 1.5 % of it (measured: the sideslip eigenvalue to
    1e-14, the yaw eigenvalue 1.09 %, 1.16 %, 1.28 % slower, :func:`test_spin_inertia`),
    and equal to the bicycle model extended by wheel spin with the same feedback to 1e-6.
    The gain on the yaw rate is the FourWsController FMU's own response at its defaults."""
    lin = linearize_car(car_fmu, OperatingPoint(v, steering="Horiuchi"), parameters=LINEAR_CAR)
    assert lin.law is not None and lin.feedback is not None
    inst = open_horiuchi(controller, {})
    step = 1e-5
    fmu_gain = (rear_angle(inst, 0.0, v, step) - rear_angle(inst, 0.0, v, -step)) / (2 * step)
    controller.free(inst)
    gains = dict(zip(lin.plant.states, lin.feedback.tolist(), strict=True))
    assert gains.pop("yaw_rate") == pytest.approx(fmu_gain, rel=1e-6)
    assert all(k == 0.0 for k in gains.values()), "straight running: no gain on vx or any other state"
    car = [m.eigenvalue for m in lin.yaw_sideslip for _ in range(2 if m.eigenvalue.imag else 1)]
    bike = sorted(lin.bicycle_eigenvalues(), key=lambda z: z.real)
    print(f"V = {v:g} m/s: car {car}, bicycle {bike}")
    assert all(z.imag == 0.0 for z in car) and len(car) == 2
    assert np.allclose(sorted(z.real for z in car), sorted(z.real for z in bike), rtol=0.015, atol=0.0)
    closed = lin.bicycle.closed_loop(v, lin.law.k_omega_used(v)[0])
    extended = np.linalg.eigvals(with_wheel_spin(lin.bicycle, v, closed, {**car_defaults, **LINEAR_CAR}))
    for z in car:
        assert np.min(np.abs(extended - z)) < 1e-6 * abs(z)


@pytest.mark.parametrize("steering", ["2WS", "Horiuchi"])
@pytest.mark.parametrize("v", [10.0, 20.0, 30.0])
def test_spin_inertia(car_fmu: Path, car_defaults: dict[str, float], steering: str, v: float) -> None:
    """In its linear range the car is the bicycle model with the wheels' spin inertia
    ``sum Jw y_j^2 / Rw^2`` (30 kg m2, +1.05 % of Iz) added to Iz: within 0.1 %, or where the
    yaw eigenvalue is not slow against the wheels' spin time constant ``tau = Jw V /
    (Rw^2 C_s)``, within 1.5 times the first-order error ``(J_spin / Iz) |lambda| tau`` of
    that approximation (Horiuchi's yaw eigenvalue at 20 and 30 m/s: measured 0.11 % and
    0.24 %, bound 0.15 % and 0.29 %). The plain bicycle misses it by 0.55-1.3 %."""
    p = {**car_defaults, **LINEAR_CAR}
    j_spin = spin_inertia(p)
    assert j_spin == pytest.approx(4 * p["Jw"] * (p["track_f"] / 2) ** 2 / p["Rw"] ** 2, rel=1e-12)
    lin = linearize_car(car_fmu, OperatingPoint(v, steering=steering), parameters=LINEAR_CAR)
    k_omega = lin.law.k_omega_used(v)[0] if lin.law else 0.0
    heavier = with_spin_inertia(lin.bicycle, p)
    assert heavier.iz == lin.bicycle.iz + j_spin and heavier.m == lin.bicycle.m
    model = np.linalg.eigvals(heavier.closed_loop(v, k_omega))
    tau = p["Jw"] * v / (p["Rw"] ** 2 * p["C_s"])
    for mode in lin.yaw_sideslip:
        z = mode.eigenvalue
        error = float(np.min(np.abs(model - z))) / abs(z)
        allowed = max(1e-3, 1.5 * j_spin / lin.bicycle.iz * abs(z) * tau)
        print(f"V = {v:g} m/s {steering}: car {z:.5f}, bicycle + J_spin {100 * error:.4f} % (allowed {100 * allowed:.3f} %)")
        assert error < allowed


def test_steady_turns_past_the_peak_and_the_branch_the_trim_returns(car_fmu: Path) -> None:
    """At 20 m/s the steady turns, solved for the yaw rate at a held front steer, peak at
    7.559 m/s2 near 7.7 deg: above the 7.53 m/s2 the continuation reports for 7.56 (its
    last step), below 7.56. Past the peak a second branch turns at 7.50 m/s2 with 9.8 deg;
    at 7.5 m/s2 the trim returns the lower branch (6.16 deg)."""
    v = 20.0
    lower = linearize_car(car_fmu, OperatingPoint(v, 7.5))
    assert np.degrees(lower.delta_f) == pytest.approx(6.1637, abs=1e-3)
    with linearize.Session(car_fmu, {}) as session:
        balanced = tuple(s for s in session.states if s not in POSE)
        spec = linearize.TrimSpec(balanced, tuple(s for s in balanced if s != "vx"), {"torque": {f"T_{w}": 0.25 for w in WHEELS}})
        x, u = lower.plant.x0.copy(), lower.plant.u0.copy()
        ay = {}
        for degrees in (7.6, 7.7, 7.8, 9.8):
            u[[session.inputs.index("delta_fl"), session.inputs.index("delta_fr")]] = np.radians(degrees)
            x, u, _ = session.trim(spec, x, u)
            ay[degrees] = v * x[session.states.index("yaw_rate")]
    print(ay)
    assert ay[7.6] < ay[7.7] > ay[7.8], "the peak lies between 7.6 and 7.8 deg"
    assert 7.53 < ay[7.7] < 7.56 and ay[7.7] == pytest.approx(7.5594, abs=1e-4)
    assert ay[9.8] == pytest.approx(7.501, abs=1e-3)


def test_a_newton_step_to_a_refused_input_is_halved(car_fmu: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    """Past the tyres' limit (20 m/s: 7.559 m/s2) the Newton steps ask for front steer angles
    the FMU refuses (beyond +-1 rad); the trim halves them like any step that does not
    lower ``|dx/dt|`` and ends with its own error, not the FMU's refusal."""
    refused = []
    residual_or_none = linearize.Session._residual_or_none

    def counting(*args: object) -> np.ndarray | None:
        found = residual_or_none(*args)  # type: ignore[arg-type]
        refused.append(found is None)
        return found

    monkeypatch.setattr(linearize.Session, "_residual_or_none", staticmethod(counting))
    with pytest.raises(InputError) as error:
        linearize_car(car_fmu, OperatingPoint(20.0, 7.56))
    message = str(error.value)
    assert any(refused), "some step was refused"
    assert "the car holds ay = 7.53 m/s2" in message and "no steady state for these inputs" in message
    assert "fmi2SetReal" not in message and "refused" not in message and "\n" not in message


def test_cli_prints_the_operating_point_and_the_modes(dist_dir: Path) -> None:
    run = [sys.executable, "-m", "sbw4ws_sim", "linearize", "--dist", str(dist_dir), "vehicle", "--speed", "72", "--ay", "3"]
    done = subprocess.run([*run, "--steering", "horiuchi"], capture_output=True, text=True, check=False)
    assert done.returncode == 0, done.stderr
    lines = done.stdout.splitlines()
    assert lines[0].startswith("Vehicle4WS, steady cornering at ay = 3 m/s2, 20 m/s (72 km/h), Horiuchi")
    marked = [line for line in lines if line.endswith("*")]
    assert len(marked) == 2 and {"vy", "yaw_rate"} <= {line.split()[-2] for line in marked}
    assert lines[-1].startswith("bicycle model (Horiuchi):")


# ---------------------------------------------------------------------------------------
# Operating points that do not exist


@pytest.mark.parametrize(
    ("point", "message"),
    [
        (OperatingPoint(20.0, ay=9.0), "beyond mu g = 8.34 m/s2"),
        (OperatingPoint(0.0), "at least 1 m/s"),
        (OperatingPoint(20.0, steering="Rear"), "steering 'Rear' is not one of"),
        (OperatingPoint(20.0, drive="middle"), "drive 'middle' is not one of"),
        (OperatingPoint(20.0, ay=8.2), "no steady state for steady cornering at ay = 8.2 m/s2, 20 m/s \\(72 km/h\\)"),
    ],
)
def test_impossible_points_are_one_line_errors(car_fmu: Path, point: OperatingPoint, message: str) -> None:
    with pytest.raises(InputError, match=message) as error:
        linearize_car(car_fmu, point)
    assert "\n" not in str(error.value)


def test_cli_refuses_a_mistake_in_one_line(dist_dir: Path) -> None:
    run = [sys.executable, "-m", "sbw4ws_sim", "linearize", "--dist", str(dist_dir)]
    for args, message in (
        (["vehicle"], "--speed"),
        (["vehicle", "--speed", "72", "--ay", "12"], "beyond mu g"),
        (["vehicle", "--speed", "72", "--steering", "rear"], "unknown steering"),
        (["SteerByWire", "--speed", "20"], "options of the car"),
        (["vehicle", "--speed", "72", "--set", "m=-5"], "m = -5 refused: below its minimum"),
        (["vehicle", "--speed", "72", "--input", "mu_fl=3"], "mu_fl = 3 refused: above its maximum"),
        (["vehicle", "--speed", "72", "--input", "T_fl=1"], "T_fl is solved by the trim"),
        (["SteerByWire", "--input", "T_hum=nan"], "T_hum = NaN refused"),
    ):
        bad = subprocess.run([*run, *args], capture_output=True, text=True, check=False)
        assert bad.returncode == 2, bad.stderr
        assert len(bad.stderr.strip().splitlines()) == 1 and message in bad.stderr, bad.stderr


def test_example_writes_the_figure_and_the_table(repo_root: Path, dist_dir: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    path = repo_root / "examples" / "linearize_car.py"
    spec = importlib.util.spec_from_file_location("example_linearize_car", path)
    assert spec is not None and spec.loader is not None
    example = importlib.util.module_from_spec(spec)
    sys.modules[spec.name] = example
    spec.loader.exec_module(example)
    assert example.main(["--dist", str(dist_dir), "--speeds", "10", "30", "--figures", str(tmp_path), "--data", str(tmp_path)]) == 0
    printed = capsys.readouterr().out
    assert "| 30 | car Horiuchi |" in printed and "| 10 | bicycle 2WS |" in printed
    png = tmp_path / "eigenvalues_vs_speed.png"
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n" and png.stat().st_size > 20_000
    with (tmp_path / "eigenvalues_vs_speed.csv").open() as f:
        rows = list(csv.DictReader(f))
    assert len(rows) == 2 * 2 * 5, "two speeds, five models, two eigenvalues each"
    by = {(r["speed_mps"], r["model"], r["eigenvalue"]): r for r in rows}
    horiuchi = by[("30", "car Horiuchi", "1")]
    assert float(horiuchi["im_rad_per_s"]) == 0.0 and float(horiuchi["damping"]) == 1.0
    two_ws = by[("30", "car 2WS", "1")]
    assert float(two_ws["im_rad_per_s"]) > 0.0 and 0.5 < float(two_ws["damping"]) < 1.0
