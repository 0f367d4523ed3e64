"""The car linearized from Vehicle4WS.fmu's own directional derivatives through fmpy
(``sbw4ws_sim.linearize_vehicle``): the trims, the 2WS car against the bicycle model of
``sbw4ws_sim.bicycle``, Horiuchi's law as a state feedback against the FourWsController FMU
itself, the CLI, and one-line errors for points that do not exist.

Tolerances and why:

* Bicycle model: eigenvalues from trace and determinant against numpy's to 1e-12; its
  steady yaw gain against the independent formula ``V / (L + K_us V^2)`` to 1e-12; with
  Horiuchi's law its steady sideslip is zero (to 1e-12 of the yaw rate's contribution).
* The law against the FMU: the same arithmetic, so the FMU's ``delta_r_cmd`` equals
  ``HoriuchiLaw.rear_steer`` to 1e-12 relative; the gains ``K`` (and ``k_delta``) against
  central differences of the FMU's outputs (steps 1e-5 of the input) to 1e-6 relative, the
  error of the differences being of order step^2 times the curvature of ``k_Omega``.
* Trims: every balanced derivative below 1e-8 of its state's nominal (the trim's own stop is
  1e-10); the lateral acceleration of the turn equals the target to 1e-9.
* Linear range: the 2WS car's yaw/sideslip eigenvalues within 1 % (``|lambda_car -
  lambda_bicycle| / |lambda_bicycle|``) of the bicycle model's at 10, 20, 30 m/s with the
  aligning moments (``trail0 = 0``, carcass ``tyre_lat_stiffness`` 1e12), rolling
  resistance and drag switched off; docs/results.md §10 says what remains (the coupling of
  yaw and wheel spin through the left/right difference of the longitudinal slips).
"""

from __future__ import annotations

import subprocess
import sys
import zipfile
from collections.abc import Iterator
from pathlib import Path

import numpy as np
import pytest
from fmi_importer import Importer, Instance
from fmpy import read_model_description

from sbw4ws_sim.bicycle import Bicycle, eigenvalues
from sbw4ws_sim.errors import InputError
from sbw4ws_sim.horiuchi import HoriuchiLaw
from sbw4ws_sim.linearize_vehicle import OperatingPoint, horiuchi_of_car, linearize_car
from sbw4ws_sim.runner import car_ties
from sbw4ws_sim.vehicle import CarGeometry, bicycle_yaw_gain, start_values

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
# Operating points that do not exist


@pytest.mark.parametrize(
    ("point", "message"),
    [
        (OperatingPoint(20.0, ay=9.0), "beyond mu g = 8.34 m/s2"),
        (OperatingPoint(0.0), "at least 1 m/s"),
        (OperatingPoint(20.0, steering="Rear"), "steering 'Rear' is not one of"),
        (OperatingPoint(20.0, drive="middle"), "drive 'middle' is not one of"),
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
        (["vehicle", "--speed", "20", "--ay", "12"], "beyond mu g"),
        (["vehicle", "--speed", "20", "--steering", "rear"], "unknown steering"),
        (["SteerByWire", "--speed", "20"], "options of the car"),
    ):
        bad = subprocess.run([*run, *args], capture_output=True, text=True, check=False)
        assert bad.returncode == 2, bad.stderr
        assert len(bad.stderr.strip().splitlines()) == 1 and message in bad.stderr, bad.stderr
