"""``sbw4ws_sim.analysis.linearize`` and ``sbw4ws-sim linearize`` on SteerByWire.fmu: the matrices
from the FMU's directional derivatives equal the independent reference model's and the
model the LqgController designs with (``lqg_design``'s report), the trim
finds the static deflection, a stiff Model Exchange run with scipy's BDF and the FMU's
Jacobian follows the run without it in fewer right-hand sides, and mistakes are one line."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
import sbw_reference as ref
from fmpy.model_description import ModelDescription
from scipy.integrate import solve_ivp

from sbw4ws_sim.analysis.linearize import linearize
from sbw4ws_sim.errors import InputError
from sbw4ws_sim.fmu.importer import Importer

HELD = {"K1": 3.0, "B1": 0.2, "K2": 2.0}


@pytest.mark.parametrize("architecture", [1, 2], ids=["Mechanical", "SteerByWire"])
def test_matrices_equal_the_reference_model(sbw_fmu: Path, sbw_md: ModelDescription, architecture: int) -> None:
    lin = linearize(sbw_fmu, {**HELD, "architecture": architecture}, trim=False)
    a, b = ref.linear_system(ref.parameters(sbw_md, **HELD, architecture=architecture))
    assert np.allclose(lin.A, a, rtol=1e-12, atol=0.0)
    assert np.allclose(lin.B, b, rtol=1e-12, atol=0.0)
    assert lin.C.shape == (len(lin.outputs), 6) and lin.D.shape == (len(lin.outputs), 4)
    assert lin.C[lin.outputs.index("delta_f"), lin.states.index("theta2")] == 1.0 / 20.0


@pytest.mark.parametrize(
    "design", [{}, {"architecture": 1}, {"J1": 0.08, "K2": 3.0}, {"architecture": 1, "n": 16.0, "B_col": 0.5}], ids=str
)
def test_plant_is_the_model_the_lqg_controller_designs_with(sbw_fmu: Path, repo_root: Path, design: dict[str, float]) -> None:
    """``A, B`` and the measured rows of ``C`` (theta1, theta2) from the FMU's directional
    derivatives equal those of the LqgController's design (``design_report`` of
    ``LqgDesign::new`` through ``examples/lqg_design.rs``) for the same plant parameters."""
    example = repo_root / "target" / "release" / "examples" / "lqg_design"
    if not example.is_file():
        pytest.fail(f"{example} is missing: build it with `make fmus`", pytrace=False)
    args = [f"{name}={value:g}" for name, value in design.items()]
    done = subprocess.run([str(example), *args], capture_output=True, text=True, timeout=30, check=False)
    assert done.returncode == 0, done.stderr
    report = {k: np.array(v, dtype=float) for k, v in json.loads(done.stdout).items() if k in ("A", "B", "C")}
    lin = linearize(sbw_fmu, design, trim=False)
    assert lin.inputs == ("T_hum", "u1", "u2", "T_ext")
    assert np.allclose(lin.A, report["A"], rtol=1e-12, atol=0.0)
    assert np.allclose(lin.B, report["B"], rtol=1e-12, atol=0.0)
    measured = lin.C[[lin.outputs.index("theta1"), lin.outputs.index("theta2")]]
    assert np.array_equal(measured, report["C"])


def test_trim_finds_the_static_deflection(sbw_fmu: Path) -> None:
    lin = linearize(sbw_fmu, HELD, inputs={"T_hum": 1.5, "T_ext": -20.0})
    x = dict(zip(lin.states, lin.x0, strict=True))
    assert x["theta1"] == pytest.approx(1.5 / 3.0, rel=1e-12)
    assert x["theta2"] == pytest.approx(0.9 * -20.0 / 20.0 / 2.0, rel=1e-12)
    hand_wheel = [m for m in lin.modes(involving=("i1", "theta1", "omega1")) if m.eigenvalue.imag > 0]
    assert len(hand_wheel) == 1 and 0 < hand_wheel[0].damping < 1, hand_wheel
    assert {"theta1", "omega1"} <= set(hand_wheel[0].states)
    assert all(e.real < 0 for e in lin.eigenvalues())


def test_no_steady_state_and_no_derivatives_are_one_line_errors(sbw_fmu: Path, dist_dir: Path) -> None:
    with pytest.raises(InputError, match="no steady state"):
        linearize(sbw_fmu, inputs={"T_hum": 1.0})
    with pytest.raises(InputError, match="does not provide directional derivatives"):
        linearize(dist_dir / "Driver.fmu")
    with pytest.raises(InputError, match="no variable 'Jx'"):
        linearize(sbw_fmu, {"Jx": 1.0})


def test_cli_prints_the_modes_and_refuses_a_mistake(dist_dir: Path) -> None:
    run = [sys.executable, "-m", "sbw4ws_sim", "linearize", "--dist", str(dist_dir), "SteerByWire"]
    ok = subprocess.run([*run, "--set", "K1=3", "--input", "T_hum=1"], capture_output=True, text=True, check=False)
    assert ok.returncode == 0, ok.stderr
    assert "damping" in ok.stdout and len(ok.stdout.splitlines()) == 6
    bad = subprocess.run([*run, "--input", "T_hum=oops"], capture_output=True, text=True, check=False)
    assert bad.returncode == 2 and len(bad.stderr.strip().splitlines()) == 1, bad.stderr


def test_bdf_with_the_fmus_jacobian_follows_the_run_without_in_fewer_evaluations(
    sbw_unzipped: Path, sbw_md: ModelDescription
) -> None:
    """The SteerByWire plant is stiff (motor time constants L/R of 2.6 ms against a
    hand-wheel mode of 1 s): BDF over 2 s of a driver torque and motor voltages."""
    imp = Importer(sbw_unzipped, sbw_md)
    inst = imp.open("ModelExchange", parameters=HELD, inputs={"T_hum": 1.5, "u1": 0.4, "u2": -0.2, "T_ext": -20.0})
    derivative_vrs = [d.variable.valueReference for d in sbw_md.derivatives]
    state_vrs = [d.variable.derivative.valueReference for d in sbw_md.derivatives]

    def rhs(t: float, x: np.ndarray) -> np.ndarray:
        inst.fmu.setTime(t)
        inst.set_states(list(x))
        return inst.derivatives()

    def jac(t: float, x: np.ndarray) -> np.ndarray:
        rhs(t, x)
        return np.array([inst.fmu.getDirectionalDerivative(derivative_vrs, [k], [1.0]) for k in state_vrs]).T

    t_eval = np.linspace(0.0, 2.0, 41)
    x0 = np.zeros(6)
    try:
        plain = solve_ivp(rhs, (0.0, 2.0), x0, method="BDF", t_eval=t_eval, rtol=1e-8, atol=1e-10)
        exact = solve_ivp(rhs, (0.0, 2.0), x0, method="BDF", t_eval=t_eval, rtol=1e-8, atol=1e-10, jac=jac)
    finally:
        imp.close()
    assert plain.success and exact.success
    scale = np.max(np.abs(plain.y), axis=1, keepdims=True)
    assert np.max(np.abs(exact.y - plain.y) / scale) < 1e-5
    print(f"BDF right-hand sides: {plain.nfev} without the Jacobian ({plain.njev} by differences), {exact.nfev} with it ({exact.njev} from the FMU)")
    assert exact.nfev < plain.nfev
