"""The ModelStructure of the XML is sound: every dependency the FMU actually has is
declared. Found by perturbing each known and watching which unknowns move (through fmpy's
low-level ME interface), for both architectures and with the voltage clip inactive (so the
voltages do act)."""

from __future__ import annotations

import math
from collections.abc import Iterator
from pathlib import Path

import numpy as np
import pytest
import sbw_reference as ref
from fmpy.model_description import ModelDescription

from sbw4ws_sim.fmu.importer import Importer, Instance


@pytest.fixture
def importer(sbw_unzipped: Path, sbw_md: ModelDescription) -> Iterator[Importer]:
    imp = Importer(sbw_unzipped, sbw_md)
    yield imp
    imp.close()


def declared(unknowns: list) -> dict[str, set[str]]:
    return {u.variable.name: {d.name for d in u.dependencies} for u in unknowns}


def observed(inst: Instance, unknowns: list[str], knowns: list[str], base: dict[str, float]) -> dict[str, set[str]]:
    """For each unknown, the knowns whose perturbation changes it (everything set through
    fmi2SetReal / fmi2SetContinuousStates, read back through fmi2GetReal)."""
    states = list(ref.STATES)

    def apply(values: dict[str, float]) -> None:
        x = [values[s] for s in states]
        inst.set_states(x)
        inst.set(**{k: v for k, v in values.items() if k not in states})

    apply(base)
    y0 = np.array(inst.get(*unknowns))
    found: dict[str, set[str]] = {u: set() for u in unknowns}
    for k in knowns:
        perturbed = dict(base)
        perturbed[k] = base[k] * 1.3 + 0.1
        apply(perturbed)
        y = np.array(inst.get(*unknowns))
        for u, a, b in zip(unknowns, y0, y):
            if a != b:
                found[u].add(k)
    apply(base)
    return found


@pytest.mark.parametrize("architecture", [ref.MECHANICAL, ref.STEER_BY_WIRE], ids=["Mechanical", "SteerByWire"])
def test_derivative_and_output_dependencies_declared(
    importer: Importer, sbw_md: ModelDescription, architecture: int
) -> None:
    inst = importer.open("ModelExchange", parameters={"architecture": architecture, "K1": 2.0, "B1": 0.1})
    base = dict(zip(ref.STATES, [0.1, -0.2, 0.3, 0.4, -0.5, 0.6]))
    base.update(T_hum=0.7, u1=0.05, u2=-0.08, T_ext=1.1)  # |u| << u_max: the clip is inactive
    knowns = list(ref.STATES) + list(ref.INPUTS)
    for kind, unknowns in (("Derivatives", sbw_md.derivatives), ("Outputs", sbw_md.outputs)):
        decl = declared(unknowns)
        seen = observed(inst, list(decl), knowns, base)
        undeclared = {u: sorted(seen[u] - decl[u]) for u in decl if seen[u] - decl[u]}
        assert not undeclared, f"{kind}: dependencies the XML does not declare: {undeclared}"
        # and the probe is not vacuous: every unknown moved with something
        constant = {"T_m1", "T_m2"} if architecture == ref.MECHANICAL else set()  # motors idle
        still = [u for u in decl if not seen[u] and u not in constant]
        assert not still, f"{kind}: unknowns that never moved: {still}"


def test_initial_unknown_dependencies_declared(importer: Importer, sbw_md: ModelDescription) -> None:
    """In initialization mode the calculated unknowns may also depend on parameters."""
    decl = declared(sbw_md.initialUnknowns)
    unknowns = list(decl)
    params = ref.parameters(sbw_md)
    knowns_real = [n for n in params if n not in ("architecture", "solver_step", "max_substeps")]
    x0 = dict(zip(ref.STATES, [0.1, -0.2, 0.3, 0.4, -0.5, 0.6]))
    inputs = {"T_hum": 0.7, "u1": 0.05, "u2": -0.08, "T_ext": 1.1}
    maxima = {v.name: float(v.max) for v in sbw_md.modelVariables if v.max is not None}
    failures: dict[str, list[str]] = {}
    for architecture in (ref.MECHANICAL, ref.STEER_BY_WIRE):
        for perturb in [None, *knowns_real, *ref.STATES, *ref.INPUTS, "architecture"]:
            inst = importer.instantiate("ModelExchange")
            values = {**{k: params[k] for k in knowns_real}, "K1": 2.0, "B1": 0.1, **x0, **inputs}
            arch = architecture
            if perturb == "architecture":
                arch = ref.STEER_BY_WIRE if architecture == ref.MECHANICAL else ref.MECHANICAL
            elif perturb is not None:
                up = values[perturb] * 1.3 + 0.1
                values[perturb] = up if up <= maxima.get(perturb, math.inf) else 0.7 * values[perturb]
            inst.set_integer(architecture=arch)
            inst.fmu.setupExperiment(startTime=0.0)
            inst.fmu.enterInitializationMode()
            inst.set(**values)
            y = np.array(inst.get(*unknowns))
            importer.free(inst)
            if perturb is None:
                y0 = y
                continue
            for u, a, b in zip(unknowns, y0, y):
                if a != b and perturb not in decl[u]:
                    failures.setdefault(u, []).append(perturb)
    assert not failures, f"InitialUnknowns: undeclared dependencies {failures}"
