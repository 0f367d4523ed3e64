"""Parameter sensitivities of an FMU at its start point: ``d(InitialUnknowns) / d(knowns)``
from the FMU's exact directional derivatives in Initialization Mode (FMI 2.0 section 2.1.9,
``fmi2GetDirectionalDerivative``; section 3.2.1 for Initialization Mode).

In Initialization Mode the unknowns are the ModelStructure's ``InitialUnknowns`` (the
outputs, the state derivatives, the states with ``initial="calculated"``) and the knowns
the Real inputs and the Real variables with ``initial="exact"``: the parameters and the
states with an exact start. :func:`sensitivities` opens the FMU, sets the parameters and
inputs it is given, enters Initialization Mode and asks for one column per known; nothing
is simulated.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from functools import partial
from pathlib import Path

import numpy as np
from fmpy.model_description import ModelDescription, ScalarVariable

from ..errors import InputError
from ..fmu.importer import set_value
from .linearize import Session


@dataclass(frozen=True)
class Sensitivities:
    """``matrix[i, j] = d of[i] / d wrt[j]`` at the point of ``values`` (of the ``of``)."""

    matrix: np.ndarray
    of: tuple[str, ...]
    wrt: tuple[str, ...]
    values: np.ndarray

    def entry(self, of: str, wrt: str) -> float:
        """``d of / d wrt``."""
        return float(self.matrix[self.of.index(of), self.wrt.index(wrt)])


def initial_unknowns(md: ModelDescription) -> list[ScalarVariable]:
    """The ``InitialUnknowns`` of ``md``, in the order of its ModelStructure."""
    return [u.variable for u in md.initialUnknowns]


def initial_knowns(md: ModelDescription) -> list[ScalarVariable]:
    """The knowns of Initialization Mode: Real inputs, and Real variables with
    ``initial="exact"`` (parameters, states with an exact start)."""
    return [v for v in md.modelVariables if v.type == "Real" and (v.causality == "input" or v.initial == "exact")]


def real_parameters(md: ModelDescription) -> list[ScalarVariable]:
    """The Real parameters of ``md``: the knowns chosen when none are named."""
    return [v for v in md.modelVariables if v.type == "Real" and v.causality == "parameter"]


#: what a known of Initialization Mode is, for the messages
KNOWN = "a known of Initialization Mode (a Real input, parameter or state with an exact start)"
#: how many of the admissible names a refusal lists
LISTED = 10


def _chosen(md: ModelDescription, names: Sequence[str] | None, allowed: list[ScalarVariable], role: str) -> list[ScalarVariable]:
    """The variables ``names`` of ``allowed`` (all of ``allowed`` for None); a name that is
    not one is an InputError saying what it is not, with the admissible names."""
    if names is None:
        return allowed
    by_name = {v.name: v for v in allowed}
    if not names:
        raise InputError(f"{md.modelName}: an empty list of names; name {role} at least")
    for name in names:
        if name in by_name:
            continue
        if all(v.name != name for v in md.modelVariables):
            raise InputError(f"{md.modelName} has no variable {name!r}")
        listed = ", ".join(list(by_name)[:LISTED]) + (f", ... ({len(by_name)} in all)" if len(by_name) > LISTED else "")
        raise InputError(f"{name} is not {role} of {md.modelName} (those are {listed})")
    return [by_name[name] for name in names]


def _numbers(parameters: Mapping[str, float]) -> Mapping[str, float]:
    """``parameters``, all numbers; text (a String parameter such as a tyre file) is an
    InputError: a file is read when initialization ends, after the derivatives."""
    for name, value in parameters.items():
        if isinstance(value, str):
            raise InputError(
                f"{name} = {value!r}: String parameters (tyre files) are read when initialization ends, "
                "so the sensitivities in Initialization Mode would be those without them"
            )
    return parameters


def sensitivities(
    fmu: str | Path,
    of: Sequence[str] | None = None,
    wrt: Sequence[str] | None = None,
    parameters: Mapping[str, float] | None = None,
    inputs: Mapping[str, float] | None = None,
) -> Sensitivities:
    """``d of / d wrt`` of ``fmu`` in Initialization Mode, after ``parameters`` (any
    variable with a start value, states included) and ``inputs`` are set.

    ``of``: InitialUnknowns (default: all of them); ``wrt``: knowns of Initialization
    Mode (default: every Real parameter). A name that is not one, or a String parameter
    (a tyre file is read only when initialization ends, so its tyres would not be in the
    numbers), is an InputError."""
    with Session(Path(fmu), _numbers(parameters or {}), initialization=True) as s:
        unknowns = _chosen(s.md, of, initial_unknowns(s.md), "an InitialUnknown")
        if wrt is None:
            wrt = [v.name for v in real_parameters(s.md)]
            if not wrt:
                raise InputError(f"{s.md.modelName} has no Real parameters; name the knowns (wrt)")
        knowns = _chosen(s.md, wrt, initial_knowns(s.md), KNOWN)
        for name, value in (inputs or {}).items():
            s.call(f"setting {name}", partial(set_value, s.inst, name, value), refused=InputError)
        unknown_vrs = [v.valueReference for v in unknowns]
        matrix = s.jacobian(unknown_vrs, [v.valueReference for v in knowns])
        values = s.call("fmi2GetReal", partial(s.inst.fmu.getReal, unknown_vrs))
    return Sensitivities(
        matrix=matrix,
        of=tuple(v.name for v in unknowns),
        wrt=tuple(v.name for v in knowns),
        values=np.array(values, dtype=float),
    )
