"""Linearization of a Model Exchange FMU from its own exact directional derivatives
(``fmi2GetDirectionalDerivative``, FMI 2.0 section 2.1.9) through fmpy.

:func:`linearize` trims the FMU to a steady state (Newton's method on the state
derivatives, with the FMU's Jacobian) for the given parameters and inputs, then returns
``dx/dt = A dx + B du``, ``dy = C dx + D du`` about it, column by column (one call per
state and input), and the modes of ``A``: eigenvalue, natural frequency, damping ratio and
the states that take part most.
"""

from __future__ import annotations

import shutil
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from functools import partial
from pathlib import Path
from typing import TypeVar

import numpy as np
from fmpy import extract, read_model_description
from fmpy.fmi1 import FMICallException
from fmpy.model_description import ModelDescription

from .errors import InputError, SimulationError
from .importer import Importer, set_value

T = TypeVar("T")

#: Newton iterations of the trim and the size of ``|dx/dt|`` (scaled by the states'
#: nominals) it must reach.
TRIM_ITERATIONS, TRIM_TOLERANCE = 50, 1e-10


@dataclass(frozen=True)
class Mode:
    """One eigenvalue of ``A`` (of a complex pair, the one with ``Im >= 0``)."""

    eigenvalue: complex
    #: ``|lambda|`` [rad/s]
    natural_frequency: float
    #: ``-Re(lambda) / |lambda|`` (1 for a real negative eigenvalue, NaN for zero)
    damping: float
    #: the states of the largest share of the eigenvector, largest first
    states: tuple[str, ...]


@dataclass(frozen=True)
class Linearization:
    """The Jacobians at an operating point, with the names of their rows and columns."""

    A: np.ndarray
    B: np.ndarray
    C: np.ndarray
    D: np.ndarray
    states: tuple[str, ...]
    inputs: tuple[str, ...]
    outputs: tuple[str, ...]
    #: the operating point: states and inputs
    x0: np.ndarray
    u0: np.ndarray

    def eigenvalues(self) -> np.ndarray:
        """The eigenvalues of ``A``, sorted by real part then imaginary part."""
        values = np.linalg.eigvals(self.A)
        return values[np.lexsort((values.imag, values.real))]

    def modes(self, involving: Sequence[str] = ()) -> list[Mode]:
        """The modes of ``A``; with ``involving``, only those whose eigenvector has its
        largest share (by ``|v_i|``) in one of those states."""
        values, vectors = np.linalg.eig(self.A)
        found = []
        for k in np.lexsort((values.imag, values.real)):
            lam = complex(values[k])
            if lam.imag < 0:
                continue
            share = np.abs(vectors[:, k])
            order = [self.states[i] for i in np.argsort(-share) if share[i] > 0.1 * share.max()]
            if involving and order[0] not in involving:
                continue
            size = abs(lam)
            damping = -lam.real / size if size > 0 else float("nan")
            found.append(Mode(lam, size, damping, tuple(order)))
        return found


def _names(md: ModelDescription) -> tuple[list, list, list]:
    """States (in Derivatives order), continuous Real inputs and outputs of ``md``."""
    states = [d.variable.derivative for d in md.derivatives]
    inputs = [
        v
        for v in md.modelVariables
        if v.causality == "input" and v.type == "Real" and v.variability == "continuous"
    ]
    outputs = [o.variable for o in md.outputs]
    return states, inputs, outputs


class _Session:
    """One Model Exchange instance in continuous-time mode (through :mod:`.importer`, whose
    log names what a refused call was refused for), freed on :meth:`close`."""

    def __init__(self, fmu: Path, parameters: Mapping[str, float]) -> None:
        self.md = read_model_description(str(fmu))
        me = self.md.modelExchange
        if me is None or not me.providesDirectionalDerivative:
            raise InputError(f"{fmu.name} does not provide directional derivatives for Model Exchange")
        self.unzipped = Path(extract(str(fmu)))
        self.importer = Importer(self.unzipped, self.md)
        self.inst = self.importer.instantiate("ModelExchange", "linearize")
        fmu2 = self.inst.fmu
        self.call("fmi2SetupExperiment", lambda: fmu2.setupExperiment(startTime=0.0))
        for name, value in parameters.items():
            self.call(f"setting {name}", partial(set_value, self.inst, name, value))
        self.call("fmi2EnterInitializationMode", fmu2.enterInitializationMode)
        self.call("fmi2ExitInitializationMode", fmu2.exitInitializationMode)
        self.call("fmi2EnterContinuousTimeMode", fmu2.enterContinuousTimeMode)

    def call(self, what: str, body: Callable[[], T]) -> T:
        """Runs ``body``; a refused call becomes a SimulationError with the FMU's last error."""
        try:
            return body()
        except FMICallException as e:
            errors = self.inst.errors()
            last = errors[-1] if errors else "(no log line)"
            raise SimulationError(f"{self.md.modelName}: {what} failed ({e}): {last}") from None

    def set_point(self, inputs: list, x: np.ndarray, u: np.ndarray) -> None:
        if inputs:
            self.call("fmi2SetReal(inputs)", lambda: self.inst.fmu.setReal([v.valueReference for v in inputs], list(u)))
        self.call("fmi2SetContinuousStates", lambda: self.inst.set_states(list(x)))

    def derivatives(self) -> np.ndarray:
        return self.call("fmi2GetDerivatives", self.inst.derivatives)

    def close(self) -> None:
        self.importer.close()
        shutil.rmtree(self.unzipped, ignore_errors=True)


def _jacobian(s: _Session, unknowns: list[int], knowns: list[int]) -> np.ndarray:
    """``d unknowns / d knowns``, one directional derivative per column."""
    columns = [
        s.call(f"fmi2GetDirectionalDerivative(column {k})", partial(s.inst.fmu.getDirectionalDerivative, unknowns, [k], [1.0]))
        for k in knowns
    ]
    return np.array(columns, dtype=float).reshape(len(knowns), len(unknowns)).T


def _trim(s: _Session, states: list, inputs: list, x: np.ndarray, u: np.ndarray, free: Sequence[int]) -> np.ndarray:
    """Newton's method on ``dx/dt = 0`` over the ``free`` states (least squares where ``A`` is
    singular); an InputError if no steady state is reached."""
    derivative_vrs = [d.variable.valueReference for d in s.md.derivatives]
    state_vrs = [v.valueReference for v in states]
    nominal = np.array([float(v.nominal or 1.0) for v in states])
    x = x.copy()
    residual = np.inf
    for _ in range(TRIM_ITERATIONS):
        s.set_point(inputs, x, u)
        f = s.derivatives()
        residual = float(np.max(np.abs(f / nominal))) if len(f) else 0.0
        if residual <= TRIM_TOLERANCE:
            return x
        a = _jacobian(s, derivative_vrs, [state_vrs[i] for i in free])
        step = np.linalg.lstsq(a, -f, rcond=None)[0]
        x[list(free)] += step
    raise InputError(
        f"{s.md.modelName}: no steady state for these inputs (|dx/dt| = {residual:.3g} after {TRIM_ITERATIONS} Newton steps)"
    )


def linearize(
    fmu: str | Path,
    parameters: Mapping[str, float] | None = None,
    inputs: Mapping[str, float] | None = None,
    states: Mapping[str, float] | None = None,
    trim: bool | Sequence[str] = True,
) -> Linearization:
    """A, B, C, D of ``fmu`` at the operating point given by ``parameters``, ``inputs``
    (others at their start values) and ``states`` (a starting guess when trimming).

    ``trim``: True moves every state to a steady state, a list of state names only those
    (the others held), False linearizes where the states are."""
    s = _Session(Path(fmu), parameters or {})
    try:
        state_vars, input_vars, output_vars = _names(s.md)
        state_names = [v.name for v in state_vars]
        known = {v.name for v in s.md.modelVariables}
        for name in list(inputs or {}) + list(states or {}):
            if name not in known:
                raise InputError(f"{s.md.modelName} has no variable {name!r}")
        x = np.array([float((states or {}).get(v.name, v.start or 0.0)) for v in state_vars])
        u = np.array([float((inputs or {}).get(v.name, v.start or 0.0)) for v in input_vars])
        if trim:
            chosen = state_names if trim is True else list(trim)
            for name in chosen:
                if name not in state_names:
                    raise InputError(f"{s.md.modelName}: {name!r} is not a state")
            x = _trim(s, state_vars, input_vars, x, u, [state_names.index(n) for n in chosen])
        s.set_point(input_vars, x, u)
        derivative_vrs = [d.variable.valueReference for d in s.md.derivatives]
        output_vrs = [v.valueReference for v in output_vars]
        known_states = [v.valueReference for v in state_vars]
        known_inputs = [v.valueReference for v in input_vars]
        unknowns = derivative_vrs + output_vrs
        jx = _jacobian(s, unknowns, known_states)
        ju = _jacobian(s, unknowns, known_inputs) if known_inputs else np.zeros((len(unknowns), 0))
        n = len(derivative_vrs)
        return Linearization(
            A=jx[:n],
            B=ju[:n],
            C=jx[n:],
            D=ju[n:],
            states=tuple(state_names),
            inputs=tuple(v.name for v in input_vars),
            outputs=tuple(v.name for v in output_vars),
            x0=x,
            u0=u,
        )
    finally:
        s.close()
