"""The car (Vehicle4WS.fmu) linearized at a trimmed operating point from its own exact
directional derivatives (:mod:`sbw4ws_sim.analysis.linearize`), with its yaw/sideslip modes, 2WS or
with Horiuchi's rear-steer law closed as a state feedback (:mod:`sbw4ws_sim.analysis.horiuchi`).

Operating points (docs/results.md §10):

- **straight running** at forward speed ``v`` (``ay = 0``): no steer, the wheel torques hold
  the speed against rolling resistance and drag, every wheel spins at the speed its
  longitudinal slip needs for its share of that torque;
- **steady cornering** at ``v`` and lateral acceleration ``ay`` (left positive): yaw rate
  ``r = ay / v``; the front steer angle (both front wheels alike; with Horiuchi the rear
  follows the law), the drive torque and every state but the position and heading are
  solved so that every derivative is zero except those of ``x``, ``y`` and ``psi``.

The trim is Newton's method with the FMU's Jacobian (:meth:`Session.trim`), over 13
unknowns (``vy``, roll and pitch with their rates, the four wheel speeds, the two lagged
accelerations, the front steer and the drive torque) for the 13 derivatives other than
``x``, ``y``, ``psi``; ``vx`` and ``yaw_rate`` are held. Large lateral accelerations are
reached by continuation from smaller ones. A lateral acceleration beyond ``mu g`` of the
least-gripping wheel, or one the tyres cannot hold (the trim does not converge), is an
InputError naming the point.

The yaw/sideslip modes are the two eigenvalues (a complex pair, or two real ones) of the
state matrix with the largest participation factors in ``vy`` and ``yaw_rate``, among all
states but the integrators ``x``, ``y``, ``psi``.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path

import numpy as np
from fmpy import read_model_description

from ..car.runner import TIES_IN_CHECKOUT, car_ties
from ..errors import InputError, SimulationError
from ..paths import SSP_NAME
from ..ssp.ties import Tie, evaluate, read_ties
from .bicycle import Bicycle
from .horiuchi import HoriuchiLaw, close_loop
from .linearize import Linearization, Mode, Session, TrimSpec, dominant_modes, modal_analysis
from .vehicle import GRAVITY, WHEELS, start_values

#: rear steering: front steer only, or Horiuchi's law as a state feedback
STEERINGS: tuple[str, ...] = ("2WS", "Horiuchi")
#: which wheels carry the drive torque, and their shares
DRIVES: dict[str, tuple[float, float, float, float]] = {
    "all": (0.25, 0.25, 0.25, 0.25),
    "front": (0.5, 0.5, 0.0, 0.0),
    "rear": (0.0, 0.0, 0.5, 0.5),
}
#: the inputs an operating point takes as given (the steer angles and torques are trimmed)
ROAD_INPUTS: tuple[str, ...] = tuple(f"mu_{w}" for w in WHEELS)
#: the states whose derivatives stay free in a steady turn
POSE: tuple[str, ...] = ("x", "y", "psi")
#: the states the yaw/sideslip modes are picked by
YAW_SIDESLIP: tuple[str, ...] = ("vy", "yaw_rate")
#: largest and smallest step of the lateral acceleration between two trims of the
#: continuation [m/s2]
AY_STEP, AY_STEP_MIN = 1.0, 0.05
#: lowest forward speed of an operating point [m/s] (below it the slips' low-speed floors act)
MIN_SPEED = 1.0


@dataclass(frozen=True)
class OperatingPoint:
    """Forward speed [m/s], lateral acceleration [m/s2], steering (:data:`STEERINGS`) and
    drive (:data:`DRIVES`)."""

    speed: float
    ay: float = 0.0
    steering: str = "2WS"
    drive: str = "all"

    def describe(self) -> str:
        turn = "straight running" if self.ay == 0.0 else f"steady cornering at ay = {self.ay:g} m/s2"
        return f"{turn}, {self.speed:g} m/s ({self.speed * 3.6:.4g} km/h), {self.steering}, drive {self.drive}"


@dataclass(frozen=True)
class CarLinearization:
    """The car at a trimmed operating point."""

    point: OperatingPoint
    #: Vehicle4WS's own A, B, C, D at the trim (open loop)
    plant: Linearization
    #: the state matrix of the modes: ``plant.A`` (2WS) or ``A + B_r K`` (Horiuchi)
    a: np.ndarray
    #: Horiuchi's ``K = d delta_r / d x`` over ``plant.states`` (None for 2WS)
    feedback: np.ndarray | None
    #: the law (None for 2WS)
    law: HoriuchiLaw | None
    #: the trim: front and rear steer angles [rad], drive torque of each wheel [N m]
    delta_f: float
    delta_r: float
    torques: tuple[float, float, float, float]
    #: every mode but the integrators', and the two yaw/sideslip ones among them
    modes: tuple[Mode, ...]
    yaw_sideslip: tuple[Mode, ...]
    #: the bicycle model of the same car, 2WS or with the same law
    bicycle: Bicycle

    def state(self, name: str) -> float:
        """The trimmed value of a state."""
        return float(self.plant.x0[self.plant.states.index(name)])

    def bicycle_eigenvalues(self) -> np.ndarray:
        """The bicycle model's yaw/sideslip eigenvalues at this speed, with the same steering."""
        v = self.point.speed
        k_omega = self.law.k_omega_used(v)[0] if self.law else 0.0
        return np.linalg.eigvals(self.bicycle.closed_loop(v, k_omega))


def horiuchi_of_car(car: Mapping[str, float], controller_fmu: Path, ties: Sequence[Tie]) -> HoriuchiLaw:
    """The FourWsController's law for the car of ``car`` (Vehicle4WS's parameters and
    inputs by name): the controller's own start values, with the parameters the car's
    ``ties`` make follow the vehicle's."""
    if not controller_fmu.is_file():
        raise InputError(f"{controller_fmu} is missing: Horiuchi's law is read from the FourWsController FMU")
    controller = start_values(read_model_description(str(controller_fmu)))
    values = {f"vehicle.{name}": value for name, value in car.items()}
    for tie in ties:
        component, _, parameter = tie.target.partition(".")
        if component == "fourws" and all(source.startswith("vehicle.") for source in tie.sources):
            controller[parameter] = evaluate(tie, values)
    return HoriuchiLaw.of(controller)


def _ties(folder: Path) -> list[Tie]:
    if (folder / SSP_NAME).is_file():
        return car_ties(folder)
    if TIES_IN_CHECKOUT.is_file():
        return read_ties(TIES_IN_CHECKOUT)
    raise InputError(f"no car ties: neither {folder / SSP_NAME} nor {TIES_IN_CHECKOUT} exists")


def _check(point: OperatingPoint, mu: float) -> None:
    if point.steering not in STEERINGS:
        raise InputError(f"steering {point.steering!r} is not one of {', '.join(STEERINGS)}")
    if point.drive not in DRIVES:
        raise InputError(f"drive {point.drive!r} is not one of {', '.join(DRIVES)}")
    if not np.isfinite(point.speed) or point.speed < MIN_SPEED:
        raise InputError(f"speed {point.speed:g} m/s: an operating point needs a forward speed of at least {MIN_SPEED:g} m/s")
    if not np.isfinite(point.ay) or abs(point.ay) >= mu * GRAVITY:
        raise InputError(
            f"ay = {point.ay:g} m/s2 is beyond mu g = {mu * GRAVITY:.3g} m/s2 (mu = {mu:g}): no steady cornering there"
        )


def _guess(session: Session, car: Mapping[str, float], bicycle: Bicycle, point: OperatingPoint, law: HoriuchiLaw | None) -> dict[str, float]:
    """A first guess of the states: the bicycle model's steady turn, wheels rolling at the
    speed of their contact points."""
    v, r = point.speed, point.ay / point.speed
    k_delta, k_omega = (law.k_delta, law.k_omega_used(v)[0]) if law else (0.0, 0.0)
    _, vy = bicycle.steady_turn(v, point.ay, k_delta, k_omega)
    lateral = {"fl": 0.5 * car["track_f"], "fr": -0.5 * car["track_f"], "rl": 0.5 * car["track_r"], "rr": -0.5 * car["track_r"]}
    guess = {"vx": v, "vy": vy, "yaw_rate": r, "ay_lag": point.ay, "ax_lag": -vy * r}
    for w in WHEELS:
        guess[f"omega_{w}"] = (v - lateral[w] * r) / car["Rw"]
    return {name: value for name, value in guess.items() if name in session.states}


def _trim(
    session: Session,
    point: OperatingPoint,
    car: Mapping[str, float],
    bicycle: Bicycle,
    law: HoriuchiLaw | None,
    inputs: Mapping[str, float],
) -> tuple[np.ndarray, np.ndarray, dict[str, float]]:
    """The trim at ``point``, by continuation in ``ay`` from smaller lateral accelerations
    (steps of :data:`AY_STEP`, halved down to :data:`AY_STEP_MIN` where a step fails); an
    InputError says how far it got."""
    balanced = tuple(s for s in session.states if s not in POSE)
    free = tuple(s for s in balanced if s not in ("vx", "yaw_rate"))
    k_delta = law.k_delta if law else 0.0
    k_omega = law.k_omega_used(point.speed)[0] if law else 0.0
    steer = {"delta_fl": 1.0, "delta_fr": 1.0, "delta_rl": k_delta, "delta_rr": k_delta}
    drive = {f"T_{w}": share for w, share in zip(WHEELS, DRIVES[point.drive], strict=True)}
    spec = TrimSpec(balanced, free, {"delta_f": steer, "torque": drive})
    reached, step, solved = 0.0, AY_STEP, None
    while solved is None or reached != point.ay:
        ay = point.ay if abs(point.ay - reached) <= step else reached + np.copysign(step, point.ay)
        r = ay / point.speed
        if solved is None:
            here = OperatingPoint(point.speed, ay, point.steering, point.drive)
            x0, _ = session.start_point(None, _guess(session, car, bicycle, here, law))
            unknowns = {"delta_f": bicycle.steady_turn(point.speed, ay, k_delta, k_omega)[0], "torque": 0.0}
        else:
            x0, unknowns = solved[0].copy(), solved[2]
            x0[session.states.index("yaw_rate")] = r
        _, u0 = session.start_point({**inputs, "delta_rl": k_omega * r, "delta_rr": k_omega * r})
        for name, direction in spec.free_inputs.items():
            for input_name, weight in direction.items():
                u0[session.inputs.index(input_name)] += weight * unknowns[name]
        try:
            x, u, found = session.trim(spec, x0, u0)
        except (InputError, SimulationError) as e:
            if step <= AY_STEP_MIN:
                held = f"the car holds ay = {reached:.3g} m/s2 here, " if solved is not None else ""
                raise InputError(f"{held}the trim at ay = {ay:.3g} m/s2 failed ({e})") from None
            step *= 0.5
            continue
        solved = (x, u, {name: unknowns[name] + found[name] for name in unknowns})
        reached = ay
    return solved


def linearize_car(
    fmu: str | Path,
    point: OperatingPoint,
    parameters: Mapping[str, float] | None = None,
    inputs: Mapping[str, float] | None = None,
) -> CarLinearization:
    """Vehicle4WS (``fmu``) trimmed at ``point`` with ``parameters`` (others at their start
    values) and road friction ``inputs`` (``mu_fl`` ...), linearized, with its modes.

    Horiuchi's law is the FourWsController's of the same folder (``FourWsController.fmu``),
    its car parameters following ``parameters`` through the car's ties."""
    path = Path(fmu)
    if not path.is_file():
        raise InputError(f"{path}: no such FMU file")
    md = read_model_description(str(path))
    car = {**start_values(md), **(parameters or {}), **(inputs or {})}
    mu = min(car.get(f"mu_{w}", 1.0) for w in WHEELS)
    _check(point, mu)
    law = horiuchi_of_car(car, path.parent / "FourWsController.fmu", _ties(path.parent)) if point.steering == "Horiuchi" else None
    bicycle = Bicycle.of_car(car)
    with Session(path, parameters or {}) as session:
        for name in inputs or {}:
            if name not in session.inputs:
                raise InputError(f"{md.modelName} has no continuous input {name!r}")
            if name not in ROAD_INPUTS:
                raise InputError(f"{name} is solved by the trim; the inputs to give are the road's, {', '.join(ROAD_INPUTS)}")
        session.set_point(*session.start_point(inputs), refused=InputError)
        try:
            x, u, unknowns = _trim(session, point, car, bicycle, law, inputs or {})
        except (InputError, SimulationError) as e:
            raise InputError(f"no steady state for {point.describe()}: {e}") from None
        plant = session.linearize(x, u)
    delta_f, rear = float(unknowns["delta_f"]), float(u[plant.inputs.index("delta_rl")])
    if law:
        feedback = law.feedback(plant.states, point.speed, point.ay / point.speed, delta_f)
        a = close_loop(plant.A, plant.B, plant.inputs, feedback)
    else:
        feedback, a = None, plant.A
    modes = modal_analysis(a, plant.states)
    torques = tuple(float(u[plant.inputs.index(f"T_{w}")]) for w in WHEELS)
    return CarLinearization(
        point=point,
        plant=plant,
        a=a,
        feedback=feedback,
        law=law,
        delta_f=delta_f,
        delta_r=rear,
        torques=(torques[0], torques[1], torques[2], torques[3]),
        modes=tuple(modes),
        yaw_sideslip=tuple(dominant_modes(modes, YAW_SIDESLIP)),
        bicycle=bicycle,
    )
