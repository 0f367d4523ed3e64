"""``sbw4ws_sim.analysis.sensitivities`` and ``sbw4ws-sim sensitivities`` on SteerByWire.fmu: the
matrix ``d(InitialUnknowns)/d(knowns)`` of Initialization Mode equals the plant's equations
differentiated by hand, the defaults are every InitialUnknown and every Real parameter, and
a name that is not an InitialUnknown or a known is one line."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pytest
from fmpy.model_description import ModelDescription

from sbw4ws_sim.analysis.sensitivities import sensitivities
from sbw4ws_sim.errors import InputError

#: exact starts and a parameter moved, and a road-wheel voltage beyond the supply limit
POINT = {"theta2": 0.3, "omega2": 0.5, "i2": 2.0, "K2": 2.0}
INPUTS = {"u2": 60.0, "T_ext": -40.0}


def test_entries_are_the_equations_differentiated(sbw_fmu: Path) -> None:
    of = ["der(omega2)", "der(i2)", "delta_f"]
    wrt = ["J2", "eta", "n", "u_max", "u2", "theta2"]
    s = sensitivities(sbw_fmu, of=of, wrt=wrt, parameters=POINT, inputs=INPUTS)
    assert (s.of, s.wrt) == (tuple(of), tuple(wrt))
    j2, b2, kt2, n, eta, l2 = 0.002048, 0.25, 0.0345, 20.0, 0.9, 9.06e-5
    domega2 = (-b2 * 0.5 - 2.0 * 0.3 + kt2 * 2.0 + eta * -40.0 / n) / j2
    assert s.values[0] == pytest.approx(domega2, rel=1e-14)
    expected = {
        ("der(omega2)", "J2"): -domega2 / j2,
        ("der(omega2)", "eta"): -40.0 / n / j2,
        ("der(omega2)", "n"): -eta * -40.0 / n**2 / j2,
        ("der(omega2)", "theta2"): -2.0 / j2,
        ("der(i2)", "u_max"): 1.0 / l2,  # the 60 V are clipped to u_max
        ("der(i2)", "u2"): 0.0,
        ("delta_f", "n"): -0.3 / n**2,
        ("delta_f", "theta2"): 1.0 / n,
        ("delta_f", "J2"): 0.0,
    }
    for (unknown, known), value in expected.items():
        assert s.entry(unknown, known) == pytest.approx(value, rel=1e-13, abs=0.0), (unknown, known)


def test_the_default_is_every_initial_unknown_and_every_real_parameter(sbw_fmu: Path, sbw_md: ModelDescription) -> None:
    s = sensitivities(sbw_fmu, parameters=POINT)
    assert s.of == tuple(u.variable.name for u in sbw_md.initialUnknowns)
    assert s.wrt == tuple(v.name for v in sbw_md.modelVariables if v.causality == "parameter" and v.type == "Real")
    assert s.matrix.shape == (9, 21)
    assert s.entry("der(omega1)", "Q") == 0.0 and s.entry("der(omega2)", "K2") == pytest.approx(-0.3 / 0.002048, rel=1e-15)


@pytest.mark.parametrize(
    "of, wrt, message",
    [
        (["theta1"], None, "theta1 is not an InitialUnknown of SteerByWire"),
        (["oops"], None, "SteerByWire has no variable 'oops'"),
        (None, ["delta_f"], "delta_f is not a known of Initialization Mode"),
        (None, ["architecture"], "architecture is not a known"),
        (None, [], "an empty list of names; name a known of Initialization Mode"),
    ],
)
def test_a_name_that_is_not_one_is_an_input_error(sbw_fmu: Path, of: list[str] | None, wrt: list[str] | None, message: str) -> None:
    with pytest.raises(InputError, match=message.replace("(", r"\(")):
        sensitivities(sbw_fmu, of=of, wrt=wrt)


def test_a_tyre_file_is_refused_since_it_is_read_after_the_derivatives(dist_dir: Path) -> None:
    with pytest.raises(InputError, match="tyre_file_front = 'tyres/paper_front.tir': String parameters"):
        sensitivities(dist_dir / "Vehicle4WS.fmu", of=["ay"], wrt=["m"], parameters={"tyre_file_front": "tyres/paper_front.tir"})  # type: ignore[dict-item]


def test_an_fmu_without_directional_derivatives_is_an_input_error(dist_dir: Path) -> None:
    with pytest.raises(InputError, match="does not provide directional derivatives"):
        sensitivities(dist_dir / "Driver.fmu")


def test_cli_prints_a_row_per_known_and_refuses_a_mistake(dist_dir: Path) -> None:
    run = [sys.executable, "-m", "sbw4ws_sim", "sensitivities", "--dist", str(dist_dir), "SteerByWire"]
    ok = subprocess.run([*run, "--of", "der(i2)", "delta_f", "--wrt", "u_max", "n", "--set", "theta2=0.3", "--input", "u2=60"],
                        capture_output=True, text=True, check=False)  # fmt: skip
    assert ok.returncode == 0, ok.stderr
    header, values, u_max, n = ok.stdout.splitlines()
    assert header.split()[1:] == ["der(i2)", "delta_f"]
    assert float(values.split()[-1]) == pytest.approx(0.3 / 20.0, rel=1e-4)
    assert float(u_max.split()[1]) == pytest.approx(1 / 9.06e-5, rel=1e-4) and n.split()[0] == "n"
    for bad in (["--of", "theta1"], ["--wrt", "Jx"], ["--set", "J1=oops"]):
        done = subprocess.run([*run, *bad], capture_output=True, text=True, check=False)
        assert done.returncode == 2 and len(done.stderr.strip().splitlines()) == 1, done.stderr
