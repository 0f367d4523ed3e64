"""Linearization of a Model Exchange FMU from its own exact directional derivatives
(``fmi2GetDirectionalDerivative``, FMI 2.0 section 2.1.9) through fmpy.

:func:`linearize` trims the FMU to a steady state (Newton's method on the state
derivatives, with the FMU's Jacobian) for the given parameters and inputs, then returns
``dx/dt = A dx + B du``, ``dy = C dx + D du`` about it, column by column (one call per
state and input), and the modes of ``A``: eigenvalue, natural frequency, damping ratio and
the states that take part most.

The parts, for operating points of one's own (:mod:`sbw4ws_sim.analysis.linearize_vehicle` builds the
car's on them): :class:`Session` (one instance: trim, linearize), :class:`TrimSpec` (which
derivatives must vanish, over which states and input directions), :func:`modal_analysis`
(modes with participation factors ``|v_i w_i|`` of the right and left eigenvectors, without
the pure :func:`integrators`) and :func:`dominant_modes`.
"""

from __future__ import annotations

import shutil
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field
from functools import partial
from pathlib import Path
from typing import TypeVar

import numpy as np
from fmpy import extract
from fmpy.fmi1 import FMICallException
from fmpy.model_description import ModelDescription

from ..errors import InputError, SimulationError
from ..fmu.importer import Importer, set_value
from ..fmu.model import open_model

T = TypeVar("T")

#: Newton iterations of the trim and the size of ``|dx/dt|`` (scaled by the states'
#: nominals) it must reach; halvings of a Newton step that does not lower ``|dx/dt|``.
TRIM_ITERATIONS, TRIM_TOLERANCE, TRIM_HALVINGS = 50, 1e-10, 20


@dataclass(frozen=True)
class TrimSpec:
    """A steady state to solve for: the derivatives of the ``balanced`` states vanish, by
    moving the ``free_states`` and the ``free_inputs`` unknowns (each moves the inputs along
    its direction, ``{input name: weight}``, from where they start). A square system (as many
    balanced derivatives as free states and unknowns) has an isolated solution; otherwise the
    Newton steps are least-squares ones."""

    balanced: tuple[str, ...]
    free_states: tuple[str, ...]
    free_inputs: Mapping[str, Mapping[str, float]] = field(default_factory=dict)


@dataclass(frozen=True)
class Mode:
    """One eigenvalue of ``A`` (of a complex pair, the one with ``Im >= 0``)."""

    eigenvalue: complex
    #: ``|lambda|`` [rad/s]
    natural_frequency: float
    #: ``-Re(lambda) / |lambda|`` (1 for a real negative eigenvalue, NaN for zero)
    damping: float
    #: the states of the largest share of the eigenvector (by ``|v_i|``; by participation
    #: factor from :func:`modal_analysis`), largest first
    states: tuple[str, ...]
    #: participation factor of each state, ``|v_i w_i|`` (right and left eigenvectors,
    #: ``w v = 1``), normalised to sum 1: independent of the states' units
    participation: Mapping[str, float] = field(default_factory=dict)

    def participation_in(self, states: Sequence[str]) -> float:
        """The summed participation of ``states`` [0..1]."""
        return sum(self.participation.get(s, 0.0) for s in states)


def _mode(lam: complex, shares: np.ndarray, states: Sequence[str], participation: Mapping[str, float]) -> Mode:
    order = [states[i] for i in np.argsort(-shares) if shares[i] > 0.1 * shares.max()]
    size = abs(lam)
    damping = -lam.real / size if size > 0 else float("nan")
    return Mode(lam, size, damping, tuple(order), participation)


def integrators(a: np.ndarray, states: Sequence[str]) -> tuple[str, ...]:
    """The states no other state's derivative depends on, directly or through another such
    state (positions and headings of a vehicle): their eigenvalues are the zeros of a
    nilpotent block, and leaving them out leaves the other modes unchanged."""
    fed_back = set(range(len(states)))
    changed = True
    while changed:
        changed = False
        for j in sorted(fed_back):
            if not np.any(a[sorted(fed_back - {j}), j]) and a[j, j] == 0.0:
                fed_back.discard(j)
                changed = True
    return tuple(s for i, s in enumerate(states) if i not in fed_back)


def modal_analysis(a: np.ndarray, states: Sequence[str]) -> list[Mode]:
    """The modes of ``a`` (rows and columns named ``states``) without its
    :func:`integrators`, each with its participation factors (and its states ordered by
    them); sorted by real part."""
    pure = set(integrators(a, states))
    keep = [i for i, s in enumerate(states) if s not in pure]
    names = [states[i] for i in keep]
    values, right = np.linalg.eig(a[np.ix_(keep, keep)])
    left = np.linalg.inv(right)
    found = []
    for k in np.lexsort((values.imag, values.real)):
        lam = complex(values[k])
        if lam.imag < 0:
            continue
        factors = np.abs(right[:, k] * left[k, :])
        factors = factors / factors.sum()
        found.append(_mode(lam, factors, names, dict(zip(names, factors.tolist(), strict=True))))
    return found


def dominant_modes(modes: Sequence[Mode], states: Sequence[str], eigenvalues: int = 2) -> list[Mode]:
    """The modes with the largest participation of ``states`` (e.g. ``vy`` and
    ``yaw_rate``), enough of them for ``eigenvalues`` eigenvalues (a complex pair counts
    twice), slowest first."""
    chosen: list[Mode] = []
    for m in sorted(modes, key=lambda m: -m.participation_in(states)):
        if sum(2 if c.eigenvalue.imag > 0 else 1 for c in chosen) >= eigenvalues:
            break
        chosen.append(m)
    return sorted(chosen, key=lambda m: -m.eigenvalue.real)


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
            mode = _mode(lam, np.abs(vectors[:, k]), self.states, {})
            if involving and mode.states[0] not in involving:
                continue
            found.append(mode)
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


class Session:
    """One Model Exchange instance in continuous-time mode (through :mod:`.importer`, whose
    log names what a refused call was refused for), freed on :meth:`close` (or as a context
    manager): trim it, then linearize it, as often as needed. With ``initialization=True``
    it stays in Initialization Mode, where the directional derivatives are those of the
    InitialUnknowns with respect to parameters too (:mod:`sbw4ws_sim.analysis.sensitivities`)."""

    def __init__(self, fmu: Path, parameters: Mapping[str, float], initialization: bool = False) -> None:
        self.md = open_model(fmu, interface="ModelExchange").md
        me = self.md.modelExchange
        if me is None or not me.providesDirectionalDerivative:
            raise InputError(f"{fmu.name} does not provide directional derivatives for Model Exchange")
        state_vars, input_vars, output_vars = _names(self.md)
        self.state_vars, self.input_vars, self.output_vars = state_vars, input_vars, output_vars
        self.states = [v.name for v in state_vars]
        self.inputs = [v.name for v in input_vars]
        self.unzipped = Path(extract(str(fmu)))
        self.importer = Importer(self.unzipped, self.md, fmu)
        try:
            self.inst = self.importer.instantiate("ModelExchange", "linearize")
            fmu2 = self.inst.fmu
            self.call("fmi2SetupExperiment", lambda: fmu2.setupExperiment(startTime=0.0))
            for name, value in parameters.items():
                self.call(f"setting {name}", partial(set_value, self.inst, name, value), refused=InputError)
            self.call("fmi2EnterInitializationMode", fmu2.enterInitializationMode)
            if not initialization:  # the parameters are checked when initialization ends
                self.call("fmi2ExitInitializationMode", fmu2.exitInitializationMode, refused=InputError)
                self.call("fmi2EnterContinuousTimeMode", fmu2.enterContinuousTimeMode)
        except BaseException:
            self.close()
            raise

    def __enter__(self) -> Session:
        return self

    def __exit__(self, *_: object) -> None:
        self.close()

    def call(self, what: str, body: Callable[[], T], refused: type[Exception] = SimulationError) -> T:
        """Runs ``body``; a refused call becomes a ``refused`` (SimulationError, or
        InputError where the caller's values were refused) with the FMU's last error."""
        try:
            return body()
        except FMICallException as e:
            errors = self.inst.errors()
            last = errors[-1] if errors else "(no log line)"
            raise refused(f"{self.md.modelName}: {what} failed ({e}): {last}") from None

    def start_point(self, inputs: Mapping[str, float] | None = None, states: Mapping[str, float] | None = None) -> tuple[np.ndarray, np.ndarray]:
        """States and inputs at their start values, with ``states`` and ``inputs`` given by
        name in their place; an unknown name is an InputError."""
        known = {v.name for v in self.md.modelVariables}
        for name in list(inputs or {}) + list(states or {}):
            if name not in known:
                raise InputError(f"{self.md.modelName} has no variable {name!r}")
        x = np.array([float((states or {}).get(v.name, v.start or 0.0)) for v in self.state_vars])
        u = np.array([float((inputs or {}).get(v.name, v.start or 0.0)) for v in self.input_vars])
        return x, u

    def set_point(self, x: np.ndarray, u: np.ndarray, refused: type[Exception] = SimulationError) -> None:
        """Sets the inputs and the states (``refused``: as in :meth:`call`)."""
        if self.input_vars:
            vrs = [v.valueReference for v in self.input_vars]
            self.call("fmi2SetReal(inputs)", lambda: self.inst.fmu.setReal(vrs, list(u)), refused)
        self.call("fmi2SetContinuousStates", lambda: self.inst.set_states(list(x)), refused)

    def derivatives(self) -> np.ndarray:
        return self.call("fmi2GetDerivatives", self.inst.derivatives)

    def jacobian(self, unknowns: list[int], knowns: list[int]) -> np.ndarray:
        """``d unknowns / d knowns`` at the point set last, one directional derivative per
        column."""
        columns = [
            self.call(
                f"fmi2GetDirectionalDerivative(column {k})",
                partial(self.inst.fmu.getDirectionalDerivative, unknowns, [k], [1.0]),
            )
            for k in knowns
        ]
        return np.array(columns, dtype=float).reshape(len(knowns), len(unknowns)).T

    def trim(self, spec: TrimSpec, x: np.ndarray, u: np.ndarray) -> tuple[np.ndarray, np.ndarray, dict[str, float]]:
        """Newton's method (least squares where singular, with step halving) on the
        derivatives of ``spec.balanced`` = 0 over its free states and input unknowns, from
        ``(x, u)`` (a step to a point the FMU refuses is halved too); returns the states,
        the inputs and the unknowns' values. An InputError
        when no steady state is reached."""
        index = {name: i for i, name in enumerate(self.states)}
        for name in (*spec.balanced, *spec.free_states):
            if name not in index:
                raise InputError(f"{self.md.modelName}: {name!r} is not a state")
        rows = [index[n] for n in spec.balanced]
        free = [index[n] for n in spec.free_states]
        directions = np.zeros((len(self.inputs), len(spec.free_inputs)))
        for k, direction in enumerate(spec.free_inputs.values()):
            for name, weight in direction.items():
                if name not in self.inputs:
                    raise InputError(f"{self.md.modelName}: {name!r} is not a continuous Real input")
                directions[self.inputs.index(name), k] = weight
        derivative_vrs = [d.variable.valueReference for d in self.md.derivatives]
        state_vrs = [v.valueReference for v in self.state_vars]
        input_vrs = [v.valueReference for v in self.input_vars]
        scale = np.array([float(self.state_vars[i].nominal or 1.0) for i in rows])
        x, u, z = x.copy(), u.copy(), np.zeros(len(spec.free_inputs))

        def residual(x: np.ndarray, u: np.ndarray) -> np.ndarray:
            self.set_point(x, u)
            return self.derivatives()[rows] / scale

        f = residual(x, u)
        size = float(np.max(np.abs(f))) if len(f) else 0.0
        for _ in range(TRIM_ITERATIONS):
            if size <= TRIM_TOLERANCE:
                return x, u, dict(zip(spec.free_inputs, z.tolist(), strict=True))
            jx = self.jacobian(derivative_vrs, [state_vrs[i] for i in free])
            ju = self.jacobian(derivative_vrs, input_vrs) if spec.free_inputs else np.zeros((len(derivative_vrs), len(input_vrs)))
            jacobian = np.hstack([jx[rows], ju[rows] @ directions]) / scale[:, None]
            step = np.linalg.lstsq(jacobian, -f, rcond=None)[0]
            for _ in range(TRIM_HALVINGS):
                x_new, u_new = x.copy(), u + directions @ step[len(free) :]
                x_new[free] += step[: len(free)]
                f_new = self._residual_or_none(residual, x_new, u_new)
                if f_new is not None and np.all(np.isfinite(f_new)) and np.linalg.norm(f_new) < np.linalg.norm(f):
                    break
                step = 0.5 * step
            else:
                break
            x, u, z, f = x_new, u_new, z + step[len(free) :], f_new
            size = float(np.max(np.abs(f)))
        raise InputError(
            f"{self.md.modelName}: no steady state for these inputs (|dx/dt| = {size:.3g} after {TRIM_ITERATIONS} Newton steps)"
        )

    @staticmethod
    def _residual_or_none(residual: Callable[[np.ndarray, np.ndarray], np.ndarray], x: np.ndarray, u: np.ndarray) -> np.ndarray | None:
        """``residual(x, u)``, or None where the FMU refuses the point (a state or input
        beyond its bounds): a Newton step that lands there is halved like one that does not
        lower ``|dx/dt|``."""
        try:
            return residual(x, u)
        except SimulationError:
            return None

    def linearize(self, x: np.ndarray, u: np.ndarray) -> Linearization:
        """A, B, C, D at states ``x`` and inputs ``u``."""
        self.set_point(x, u)
        derivative_vrs = [d.variable.valueReference for d in self.md.derivatives]
        output_vrs = [v.valueReference for v in self.output_vars]
        unknowns = derivative_vrs + output_vrs
        jx = self.jacobian(unknowns, [v.valueReference for v in self.state_vars])
        input_vrs = [v.valueReference for v in self.input_vars]
        ju = self.jacobian(unknowns, input_vrs) if input_vrs else np.zeros((len(unknowns), 0))
        n = len(derivative_vrs)
        return Linearization(
            A=jx[:n],
            B=ju[:n],
            C=jx[n:],
            D=ju[n:],
            states=tuple(self.states),
            inputs=tuple(self.inputs),
            outputs=tuple(v.name for v in self.output_vars),
            x0=x,
            u0=u,
        )

    def close(self) -> None:
        self.importer.close()
        shutil.rmtree(self.unzipped, ignore_errors=True)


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
    with Session(Path(fmu), parameters or {}) as s:
        x, u = s.start_point(inputs, states)
        s.set_point(x, u, refused=InputError)
        if trim:
            chosen = tuple(s.states) if trim is True else tuple(trim)
            x, u, _ = s.trim(TrimSpec(balanced=tuple(s.states), free_states=chosen), x, u)
        return s.linearize(x, u)
