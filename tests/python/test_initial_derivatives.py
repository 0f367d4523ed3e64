"""``fmi2GetDirectionalDerivative`` in Initialization Mode (FMI 2.0 section 2.1.9) through
fmpy's ``FMU2Model``, on every packaged Model Exchange FMU that provides directional
derivatives: the derivatives of the InitialUnknowns with respect to the Real parameters
equal central differences of the FMU re-initialized (``fmi2Reset``, the values set again,
``fmi2EnterInitializationMode``) with the parameter moved; a parameter as a known after
``fmi2ExitInitializationMode``, and a variable that is not an InitialUnknown as an unknown
in Initialization Mode, are refused with fmi2Error and a log line, the instance going on
unchanged."""

from __future__ import annotations

import re
import zipfile
from collections.abc import Callable, Iterator

import numpy as np
import pytest
from conftest import REPO_ROOT
from fmpy import read_model_description
from fmpy.fmi1 import FMICallException
from fmpy.model_description import ModelDescription, ScalarVariable

from sbw4ws_sim.analysis.sensitivities import initial_knowns, initial_unknowns, real_parameters
from sbw4ws_sim.fmu.importer import Importer, Instance

#: The FMUs whose Model Exchange interface provides directional derivatives, from the
#: model descriptions the registry packages.
PROVIDERS = sorted(
    p.stem
    for p in (REPO_ROOT / "modelDescription").glob("*.xml")
    if re.search(r'<ModelExchange[^>]*providesDirectionalDerivative="true"', p.read_text())
)
#: The step of a difference, relative to the parameter's magnitude (its nominal at zero).
STEP = 1e-6
#: Agreement of the exact and the differenced sensitivities scaled by the parameters'
#: magnitudes, relative to the largest of the unknown's row.
RTOL = 1e-6
#: The rounding of a difference of step STEP, relative to the unknown's value.
NOISE = 4 * np.finfo(float).eps / STEP
FMI2_ERROR = 3


def test_both_model_exchange_fmus_provide_directional_derivatives() -> None:
    assert PROVIDERS == ["SteerByWire", "Vehicle4WS"]


@pytest.fixture(scope="module", params=PROVIDERS)
def importer(request: pytest.FixtureRequest, tmp_path_factory: pytest.TempPathFactory) -> Iterator[Importer]:
    fmu = REPO_ROOT / "dist" / f"{request.param}.fmu"
    if not fmu.is_file():
        pytest.fail(f"{fmu} is missing: run `make fmus`", pytrace=False)
    target = tmp_path_factory.mktemp(request.param)
    with zipfile.ZipFile(fmu) as archive:
        archive.extractall(target)
    imp = Importer(target, read_model_description(str(fmu)))
    yield imp
    imp.close()


def magnitude(v: ScalarVariable, value: float) -> float:
    return abs(value) if value != 0.0 else float(v.nominal or 1.0)


def moved_point(md: ModelDescription, seed: int) -> dict[str, float]:
    """Every known of Initialization Mode moved from its start: a parameter by a factor
    ``1 + U(-1, 1) / 10`` (a zero start stays), a state or an input by
    ``nominal * U(-1, 1) / 10``; inside each variable's range."""
    rng = np.random.default_rng(seed)
    point = {}
    for v in initial_knowns(md):
        start = float(v.start or 0.0)
        u = rng.uniform(-0.1, 0.1)
        value = start * (1 + u) if v.causality == "parameter" else start + u * float(v.nominal or 1.0)
        lo = float(v.min) if v.min is not None else -np.inf
        hi = float(v.max) if v.max is not None else np.inf
        point[v.name] = float(np.clip(value, lo, hi))
    return point


def initialize(inst: Instance, point: dict[str, float]) -> None:
    """From Instantiated: the values of ``point`` set, in Initialization Mode."""
    causality = {v.name: v.causality for v in inst.md.modelVariables}
    inputs = {n: x for n, x in point.items() if causality[n] == "input"}
    inst.set(**{n: x for n, x in point.items() if n not in inputs})
    inst.fmu.setupExperiment(startTime=0.0)
    inst.fmu.enterInitializationMode()
    inst.set(**inputs)


def reinitialized(inst: Instance, point: dict[str, float], unknowns: list[int]) -> np.ndarray:
    """The unknowns after ``fmi2Reset`` and initialization at ``point``."""
    inst.fmu.reset()
    initialize(inst, point)
    return np.array(inst.fmu.getReal(unknowns))


def differences(inst: Instance, point: dict[str, float], unknowns: list[int], parameter: ScalarVariable) -> np.ndarray:
    """``d unknowns / d parameter`` by a central difference of re-initialized instances, or
    a one-sided second-order one into the range at a bound."""
    x = point[parameter.name]
    h = STEP * magnitude(parameter, x)

    def at(value: float) -> np.ndarray:
        return reinitialized(inst, {**point, parameter.name: value}, unknowns)

    lo = float(parameter.min) if parameter.min is not None else -np.inf
    hi = float(parameter.max) if parameter.max is not None else np.inf
    if lo <= x - h and x + h <= hi:
        return (at(x + h) - at(x - h)) / ((x + h) - (x - h))
    h = h if x - h < lo else -h
    return (-3 * at(x) + 4 * at(x + h) - at(x + 2 * h)) / ((x + 2 * h) - x)


@pytest.mark.parametrize("seed", [13, 4711])
def test_parameter_derivatives_equal_differences_of_reinitialized_instances(importer: Importer, seed: int) -> None:
    md = importer.md
    point = moved_point(md, seed)
    unknowns = [v.valueReference for v in initial_unknowns(md)]
    parameters = real_parameters(md)
    inst = importer.instantiate("ModelExchange", "initial")
    initialize(inst, point)
    exact = np.array([inst.fmu.getDirectionalDerivative(unknowns, [p.valueReference], [1.0]) for p in parameters]).T
    values = np.array(inst.fmu.getReal(unknowns))
    differenced = np.array([differences(inst, point, unknowns, p) for p in parameters]).T
    scales = np.array([magnitude(p, float(inst.fmu.getReal([p.valueReference])[0])) for p in parameters])
    exact_scaled, differenced_scaled = exact * scales, differenced * scales
    row_scale = np.maximum(np.max(np.abs(exact_scaled), axis=1, initial=0.0), np.finfo(float).tiny)
    error = np.abs(exact_scaled - differenced_scaled)
    bad = (error > NOISE * np.abs(values)[:, None]) & (error > RTOL * row_scale[:, None])
    names = [v.name for v in initial_unknowns(md)]
    assert not bad.any(), [
        f"d {names[i]} / d {parameters[k].name}: {exact[i, k]:.12g} exact, {differenced[i, k]:.12g} by differences"
        for i, k in zip(*np.nonzero(bad))
    ]
    assert np.count_nonzero(exact) > len(parameters) // 2, "hardly any parameter moves an InitialUnknown"
    print(
        f"{md.modelName}: worst relative difference {np.max(error / row_scale[:, None]):.2e}, {exact.shape[0]} unknowns x {exact.shape[1]} parameters"
    )


def refused(call: Callable[[], object]) -> None:
    with pytest.raises(FMICallException) as info:
        call()
    assert info.value.status == FMI2_ERROR, f"expected fmi2Error, got {info.value}"


def declared_pair(md: ModelDescription) -> tuple[int, int]:
    """An InitialUnknown and a Real parameter it is declared to depend on."""
    for u in md.initialUnknowns:
        for d in u.dependencies:
            if d.causality == "parameter" and d.type == "Real":
                return u.variable.valueReference, d.valueReference
    raise AssertionError(f"{md.modelName}: no InitialUnknown depends on a Real parameter")


def test_a_parameter_as_known_after_initialization_is_refused(importer: Importer) -> None:
    md = importer.md
    unknown, parameter = declared_pair(md)
    derivative = md.derivatives[0].variable.valueReference
    state = md.derivatives[0].variable.derivative.valueReference
    inst = importer.open("ModelExchange", "after")
    before = inst.fmu.getDirectionalDerivative([derivative], [state], [1.0])
    refused(lambda: inst.fmu.getDirectionalDerivative([unknown], [parameter], [1.0]))
    line = inst.errors()[-1]
    name = md.modelVariables[parameter].name
    assert line.startswith("fmi2GetDirectionalDerivative") and name in line, line
    assert inst.fmu.getDirectionalDerivative([derivative], [state], [1.0]) == before
    assert np.all(np.isfinite(inst.derivatives()))


def test_a_variable_that_is_not_an_initial_unknown_is_refused_in_initialization_mode(importer: Importer) -> None:
    md = importer.md
    unknown, parameter = declared_pair(md)
    initial = {v.valueReference for v in initial_unknowns(md)}
    not_initial = [
        v
        for v in md.modelVariables
        if v.type == "Real" and v.causality in ("output", "parameter", "local") and v.valueReference not in initial
    ]
    exact_state = next(v for v in not_initial if v.initial == "exact" and v.causality == "output")
    inst = importer.instantiate("ModelExchange", "initial")
    initialize(inst, {})
    before = inst.fmu.getDirectionalDerivative([unknown], [parameter], [1.0])
    for v in (exact_state, next(v for v in not_initial if v.causality == "parameter")):
        refused(lambda: inst.fmu.getDirectionalDerivative([v.valueReference], [parameter], [1.0]))
        line = inst.errors()[-1]
        assert line.startswith("fmi2GetDirectionalDerivative") and v.name in line, line
    assert inst.fmu.getDirectionalDerivative([unknown], [parameter], [1.0]) == before
    inst.fmu.exitInitializationMode()
