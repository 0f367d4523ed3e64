"""Runs a :class:`~sbw4ws_sim.scenarios.Scenario` of the whole car, one of two ways with
the same result:

- ``composite``: ``SbwVehicle.fmu``, the whole car as one FMU (the default when ``dist/``
  holds it);
- ``fmus``: the five FMUs of ``SbwVehicle.ssd`` under :class:`~sbw4ws_sim.master.Master`
  (the reference, and the way to run a custom wiring: ``ssd=``).

Either way the parameters are resolved the same: the scenario's values (overrides
included), then the car's ties of ``SbwVehicle.ties`` for every tied parameter not set
explicitly (:mod:`sbw4ws_sim.ties`), over the FMUs' start values.
"""

from __future__ import annotations

import difflib
import zipfile
from dataclasses import dataclass
from pathlib import Path

from .composite import Event, composite_name, run_composite
from .enumerations import resolve as resolve_enumerations
from .errors import InputError
from .fmus import Model, open_model
from .master import Master, connected_signals
from .paths import CHECKOUT, COMPOSITE_NAME, SSP_NAME, dist_dir
from .results import Result
from .scenarios import WHEELS, Scenario
from .ssd import SystemDescription, read_ssd
from .ssv import Parameters
from .ties import Tie, apply_ties, evaluate, followers_of, parse_ties, read_ties

#: Backends: the whole-car FMU, the five FMUs under the Python master.
BACKENDS = ("auto", "composite", "fmus")
#: The ties inside the SSP (the packager puts them there) and in a checkout.
TIES_IN_SSP = "resources/SbwVehicle.ties"
TIES_IN_CHECKOUT = CHECKOUT / "modelDescription" / "SbwVehicle.ties"

#: Signals recorded besides the connected ones.
EXTRA = [
    "vehicle.vy", "vehicle.beta", "vehicle.ay", "vehicle.roll", "vehicle.mu_fl",
    "driver.theta1_target", "driver.lateral_error", "driver.cone_hit",
    "sbw.T_m1", "sbw.T_m2",
] + [f"fourws.guard_{w}" for w in WHEELS]  # fmt: skip


@dataclass(frozen=True)
class Setup:
    """Where the FMUs are and which way the car runs; ``ssd`` is a custom wiring (five-FMU
    master only); ``step`` the macro step, ``every`` the recording interval in steps."""

    dist: Path
    backend: str
    ssd: Path | None = None
    step: float = 1e-3
    every: int = 10

    @property
    def label(self) -> str:
        if self.backend == "composite":
            return COMPOSITE_NAME
        return f"five FMUs wired by {self.ssd.name if self.ssd else 'SbwVehicle.ssd'}"


def setup(dist: Path | None = None, backend: str = "auto", ssd: Path | None = None) -> Setup:
    """Resolves the FMU folder (:func:`sbw4ws_sim.paths.dist_dir`) and the backend: ``auto``
    is the composite when ``dist`` holds it and no custom wiring is given."""
    folder = dist_dir(dist)
    if backend not in BACKENDS:
        raise InputError(f"unknown backend {backend!r}; choose one of {', '.join(BACKENDS)}")
    if backend == "composite" and ssd is not None:
        raise InputError("a custom wiring (--ssd) runs on the five-FMU master, not on SbwVehicle.fmu")
    if backend == "auto":
        backend = "composite" if ssd is None and (folder / COMPOSITE_NAME).is_file() else "fmus"
    if backend == "composite" and not (folder / COMPOSITE_NAME).is_file():
        raise InputError(f"{folder / COMPOSITE_NAME} is missing (use --backend fmus for the five-FMU master)")
    return Setup(folder, backend, ssd)


def car_ties(dist: Path) -> list[Tie]:
    """The car's ties: from the SSP of ``dist``, else from the checkout's
    ``modelDescription``; none when neither has them."""
    ssp = dist / SSP_NAME
    if ssp.is_file():
        try:
            with zipfile.ZipFile(ssp) as archive:
                if TIES_IN_SSP in archive.namelist():
                    return parse_ties(archive.read(TIES_IN_SSP).decode(), f"{ssp}:{TIES_IN_SSP}")
        except zipfile.BadZipFile:
            raise InputError(f"{ssp} is not a complete SSP archive") from None
    if TIES_IN_CHECKOUT.is_file():
        return read_ties(TIES_IN_CHECKOUT)
    return []


def _check_names(parameters: Parameters, known: dict[str, set[str]]) -> None:
    """An InputError, with the nearest names, for a parameter no component has."""
    for component, values in parameters.items():
        if component not in known:
            near = difflib.get_close_matches(component, list(known), n=1)
            hint = f"; did you mean {near[0]!r}?" if near else f"; components: {', '.join(known)}"
            raise InputError(f"no component {component!r}{hint}")
        for name in values:
            if name not in known[component]:
                near = difflib.get_close_matches(name, sorted(known[component]), n=1)
                hint = f"; did you mean {component}.{near[0]}?" if near else ""
                raise InputError(f"{component} has no variable {name!r}{hint}")


def integer_parameters(models: dict[str, Model]) -> frozenset[str]:
    """``component.parameter`` of every Integer or Enumeration variable."""
    return frozenset(f"{n}.{v}" for n, m in models.items() for v, (_, kind) in m.variables.items() if kind == "Integer")


def models_of(system: SystemDescription, dist: Path) -> dict[str, Model]:
    return {name: open_model(dist / f"{identifier}.fmu", identifier) for name, identifier in system.components.items()}


def run(scenario: Scenario, where: Setup | None = None, progress: bool = False) -> Result:
    """Runs ``scenario`` and records every connected signal of the system plus
    :data:`EXTRA`, every ``where.every`` macro steps."""
    scenario.check()
    where = where or setup()
    system = read_ssd(where.ssd or where.dist / SSP_NAME)
    models = models_of(system, where.dist)
    _check_names(scenario.parameters(), {n: set(m.variables) for n, m in models.items()})
    explicit: Parameters = resolve_enumerations(scenario.parameters(), {n: m.md for n, m in models.items()})  # type: ignore[assignment]
    defaults = {f"{n}.{p}": v for n, m in models.items() for p, v in m.starts().items()}
    ties = car_ties(where.dist)
    resolved, outcomes = apply_ties(ties, explicit, defaults, integer_parameters(models))
    values = dict(defaults)
    values.update({f"{c}.{p}": float(v) for c, group in resolved.items() for p, v in group.items() if not isinstance(v, str)})
    stop = scenario.stop_time(values)
    record = list(dict.fromkeys(connected_signals(system) + EXTRA))
    events: list[Event] = []
    if scenario.mu_change is not None:
        at, mu = scenario.mu_change
        events.append((at, {f"vehicle.mu_{w}": mu for w in WHEELS}))
    if where.backend == "composite":
        composite = open_model(where.dist / COMPOSITE_NAME, "SbwVehicle")
        data = run_composite(composite, explicit, stop, record, where.every * where.step, events, progress)
        units = {p: composite.unit(composite_name(p, composite.variables)) for p in record}
    else:
        paths = {n: m.path for n, m in models.items()}

        def apply(master: Master) -> None:
            for at, change in events:
                if abs(master.time - at) < 0.5 * master.step_size:
                    for name, value in change.items():
                        master.set(name, value)
                        values[name] = float(value)
                    for tie in followers_of(ties, set(change)):
                        component, parameter = tie.target.split(".", 1)
                        if parameter not in explicit.get(component, {}):
                            values[tie.target] = evaluate(tie, values)
                            master.set(tie.target, values[tie.target])

        origins = {o.tie.target: f"following the car's tie {o.tie.target} = {o.tie.expression}" for o in outcomes if not o.overridden}
        with Master(system, paths, resolved, where.step, models, origins) as master:
            data = master.run(stop, record, every=where.every, events=apply if events else None, progress=progress)
            units = {p: master.unit(p) for p in record}
    units["time"] = "s"
    result = Result(scenario, data, units, resolved, outcomes, values, where.label)
    result.judge()
    return result
