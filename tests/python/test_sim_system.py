"""The whole car through sbw4ws_sim: one car definition (the ties of SbwVehicle.ties feed
every component that needs the car), the composite FMU and the five-FMU master give the
same result, the stepping order follows from the signal flow, and the SSP carries the
default lane change for fmpy's SSP runner."""

from __future__ import annotations

import math
import zipfile

import numpy as np
import pytest
from conftest import REPO_ROOT
from fmpy.ssp.simulation import simulate_ssp
from fmpy.ssp.ssd import read_ssd as fmpy_read_ssd

from sbw4ws_sim import InputError, Scenario, run, setup
from sbw4ws_sim.car.parameter_set import default_ssv
from sbw4ws_sim.car.runner import car_ties, models_of
from sbw4ws_sim.fmu.model import open_model
from sbw4ws_sim.fmu.order import signal_flow_order
from sbw4ws_sim.ssp.ssd import read_ssd
from sbw4ws_sim.ssp.ssv import parse_ssv
from sbw4ws_sim.ssp.ties import apply_ties, parse_ties

DIST = REPO_ROOT / "dist"
SSP = DIST / "SbwVehicle.ssp"
SHORT = Scenario(maneuver="StepSteer", mode="HoriuchiGuard", duration=2.0)


def test_a_heavier_car_reaches_the_4ws_controller_and_the_driver() -> None:
    heavy = run(Scenario(maneuver="StepSteer", duration=0.1, overrides=(("vehicle", "m", 2000.0),)), setup(backend="fmus"))
    assert heavy.parameters["fourws"]["m"] == 2000.0
    light = run(Scenario(maneuver="StepSteer", duration=0.1), setup(backend="fmus"))
    gradient = heavy.parameters["driver"]["understeer_gradient"]
    assert gradient == pytest.approx(light.parameters["driver"]["understeer_gradient"] * 2000.0 / 1573.0, rel=1e-12)
    assert heavy.parameters["driver"]["wheelbase"] == 0.96 + 1.225
    tied = {t.tie.target: t for t in heavy.ties}
    assert not tied["fourws.m"].overridden and tied["fourws.m"].value == 2000.0


def test_the_horiuchi_gains_follow_the_car_and_an_explicit_override_wins() -> None:
    """The rear steer of Horiuchi's law depends on the controller's mass: a heavier car
    steers its rear wheels differently, unless the controller's own mass is set back."""

    def rear(*overrides: tuple[str, str, float]) -> np.ndarray:
        s = Scenario(maneuver="StepSteer", mode="Horiuchi", duration=2.0, overrides=overrides)
        return run(s, setup(backend="fmus")).data["fourws.delta_rl"]

    base = rear()
    heavy = rear(("vehicle", "m", 2000.0))
    assert np.max(np.abs(heavy - base)) > 1e-4
    pinned = run(Scenario(maneuver="StepSteer", mode="Horiuchi", duration=0.1,
                          overrides=(("vehicle", "m", 2000.0), ("fourws", "m", 1573.0))), setup(backend="fmus"))
    assert pinned.parameters["fourws"]["m"] == 1573.0
    assert {t.tie.target: t.overridden for t in pinned.ties}["fourws.m"]


@pytest.mark.parametrize("architecture", ["SteerByWire", "Mechanical"])
def test_the_composite_and_the_five_fmu_master_give_the_same_result(architecture: str) -> None:
    s = Scenario(maneuver="DoubleLaneChange", architecture=architecture, duration=4.0, mu_change=(3.0, 0.4))
    five = run(s, setup(backend="fmus"))
    one = run(s, setup(backend="composite"))
    assert five.data.dtype.names == one.data.dtype.names
    assert five.units == one.units
    assert five.parameters == one.parameters
    for name in five.data.dtype.names:
        assert np.array_equal(five.data[name], one.data[name]), name
    assert five.backend != one.backend


def test_the_stepping_order_follows_the_signal_flow_and_the_ssd_lists_it() -> None:
    system = read_ssd(SSP)
    models = models_of(system, DIST)
    order = signal_flow_order(system, {n: m.discrete_outputs() for n, m in models.items()})
    assert order == ["driver", "lqg", "sbw", "fourws", "vehicle"]
    assert order == list(system.components)  # the whole-car FMU steps in the SSD's order

    reordered = type(system)(system.name, dict(reversed(list(system.components.items()))), system.connectors,
                             system.connections, system.stop_time)  # fmt: skip
    # listed the other way round, the commands still come before the plants they drive
    shuffled = signal_flow_order(reordered, {n: m.discrete_outputs() for n, m in models.items()})
    assert shuffled.index("driver") < shuffled.index("sbw") and shuffled.index("lqg") < shuffled.index("sbw")
    assert shuffled.index("fourws") < shuffled.index("vehicle") and shuffled.index("driver") < shuffled.index("vehicle")
    ring = type(system)("ring", {"a": "A", "b": "B"}, {"a": {"y": "output", "u": "input"}, "b": {"y": "output", "u": "input"}},
                        [type(system.connections[0])("a", "y", "b", "u"), type(system.connections[0])("b", "y", "a", "u")], 1.0)
    with pytest.raises(InputError, match="ring"):
        signal_flow_order(ring, {"a": {"y"}, "b": {"y"}})


def test_the_ssp_carries_the_default_lane_change_the_ties_and_the_ssd() -> None:
    with zipfile.ZipFile(SSP) as archive:
        assert archive.read("SystemStructure.ssd") == (REPO_ROOT / "modelDescription" / "SbwVehicle.ssd").read_bytes()
        assert archive.read("resources/SbwVehicle.ties") == (REPO_ROOT / "modelDescription" / "SbwVehicle.ties").read_bytes()
        shipped = archive.read("resources/SbwVehicle.ssv").decode()
    assert shipped == (REPO_ROOT / "modelDescription" / "SbwVehicle.ssv").read_text()
    assert shipped == default_ssv(DIST), "regenerate: python -m sbw4ws_sim.ssp > modelDescription/SbwVehicle.ssv"
    assert read_ssd(SSP).parameter_sources == ["resources/SbwVehicle.ssv"]


def test_simulate_ssp_with_the_bound_parameters_runs_the_documented_lane_change() -> None:
    """fmpy reads the binding; its runner takes the bound set as parameter_set. The lane
    change at 60 km/h: the car reaches the side lane (Y about 3.5 m) and comes back, within
    the Jacobi coupling's extra delay of the master's run."""
    bound = fmpy_read_ssd(str(SSP)).system.parameterBindings[0].parameterValues[0]
    result = simulate_ssp(str(SSP), stop_time=10.5, step_size=1e-3, parameter_set=bound)
    y, x = result["vehicle.y"], result["vehicle.x"]
    assert x[-1] > 157.3  # past the course end
    assert 4.0 < np.max(y) < 5.5 and abs(y[-1]) < 0.5
    assert result["vehicle.vx"][-1] == pytest.approx(60 / 3.6, rel=0.01)
    ours = run(Scenario()).data
    peak = np.max(np.abs(ours["vehicle.y"]))
    assert abs(np.max(y) - peak) < 0.05 * peak


def test_the_ssv_holds_the_scenario_and_the_ties() -> None:
    values = parse_ssv((REPO_ROOT / "modelDescription" / "SbwVehicle.ssv").read_bytes(), "SbwVehicle.ssv")
    assert values["driver"]["maneuver"] == 4 and values["fourws"]["mode"] == 3
    assert values["driver"]["v_target"] == values["vehicle"]["vx0"] == 60 / 3.6
    assert values["lqg"]["architecture"] == values["sbw"]["architecture"] == 2
    assert values["fourws"]["mu"] == values["vehicle"]["mu_fl"] == 0.675


def test_ties_parse_and_evaluate_like_the_build() -> None:
    ties = parse_ties("# comment\nb.x = a.p + a.q * 2  # trailing\nb.y = min(a.p, a.q, 3) / -a.q\n\nb.n = a.k\n", "t")
    out, outcomes = apply_ties(ties, {"a": {"p": 1.0}}, {"a.q": 4.0, "a.k": 2.0}, frozenset({"b.n"}))
    assert out["b"] == {"x": 9.0, "y": -0.25, "n": 2} and isinstance(out["b"]["n"], int)
    assert [o.overridden for o in outcomes] == [False, False, False]
    for bad in ["b.x = a.p ** 2", "b.x = __import__('os')", "x = a.p", "b.x = p", "b.x = max(a.p, 1)", "b.x ="]:
        with pytest.raises(InputError):
            parse_ties(bad, "t")
    assert math.isclose(out["b"]["x"], 9.0)
    assert len(car_ties(DIST)) >= 30


def test_a_wrong_model_in_the_composite_place_is_refused(tmp_path) -> None:  # noqa: ANN001
    with pytest.raises(InputError, match="not 'SbwVehicle'"):
        open_model(DIST / "Driver.fmu", "SbwVehicle")
