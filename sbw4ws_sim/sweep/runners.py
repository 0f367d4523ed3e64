"""Case runners: what a worker holds to simulate case after case. A runner is built once
per worker (thread) from a picklable :class:`RunnerSpec` and is never sent anywhere itself.

- :class:`CompositeRunner` runs the whole car through ``SbwVehicle.fmu``: the FMU is
  extracted and instantiated once; each further case starts with ``fmi2Reset`` (FMI 2.0
  section 2.1.6), then its parameters and road friction, initialization and a fixed-step
  loop of ``fmi2DoStep``.
- :class:`FiveFmuRunner` runs the five FMUs wired by ``SbwVehicle.ssd`` through the
  project's Python master (``sbw4ws_sim.master``), new instances per case.

Both take the same :class:`~.cases.Case` (structured parameter names) and return the
signals of :data:`~.metrics.RECORD`; an FMU that refuses a call raises :class:`CaseFailed`
with the FMU's log lines.
"""

from __future__ import annotations

import difflib
import hashlib
import shutil
import time
from collections.abc import Iterable
from ctypes import byref, c_void_p
from dataclasses import dataclass
from pathlib import Path
from typing import Protocol

import numpy as np
from fmpy import extract, read_model_description
from fmpy.fmi1 import FMICallException
from fmpy.fmi2 import FMU2Slave, fmi2Boolean, fmi2CallbackFunctions, fmi2CallbackLoggerTYPE, fmi2Real, fmi2ValueReference
from fmpy.logging import addLoggerProxy

from ..fmus import check_loadable, open_model
from ..paths import SSP_NAME
from ..ssd import SystemDescription, read_ssd
from .cases import WHEELS, Case
from .metrics import RECORD

#: Communication step of the composite and recording interval of both runners [s].
OUTPUT_STEP = 0.01
COMPOSITE = "SbwVehicle.fmu"


class CaseFailed(RuntimeError):
    """The FMU refused the case, or the case ran out of time; ``log`` has the FMU's lines."""

    def __init__(self, reason: str, log: list[str]) -> None:
        super().__init__(reason)
        self.reason = reason
        self.log = log


@dataclass(frozen=True)
class RunnerSpec:
    """How a worker builds its runner: ``kind`` is ``composite`` (``path`` names
    SbwVehicle.fmu) or ``five`` (``path`` names the folder of the five FMUs). ``sha256``
    identifies the FMU's bytes, so a worker that received them by upload stores them once."""

    kind: str
    path: str
    guid: str
    sha256: str


class CaseRunner(Protocol):
    guid: str

    def simulate(self, case: Case, deadline: float) -> np.ndarray:
        """The records of :data:`RECORD` (and ``time``) every :data:`OUTPUT_STEP`; raises
        :class:`CaseFailed` when the FMU refuses or ``time.monotonic()`` passes ``deadline``."""
        ...

    def close(self) -> None: ...


def file_sha256(path: Path) -> str:
    digest = hashlib.sha256()
    with path.open("rb") as f:
        for block in iter(lambda: f.read(1 << 20), b""):
            digest.update(block)
    return digest.hexdigest()


def _checked(fmu: Path, model: str) -> str:
    """The GUID of ``fmu``, a complete ``model`` FMU whose library loads here (an
    InputError naming the file otherwise, before any case runs)."""
    checked = open_model(fmu, model)
    check_loadable(checked)
    return checked.md.guid


def composite_spec(fmu: Path) -> RunnerSpec:
    return RunnerSpec("composite", str(fmu.resolve()), _checked(fmu, "SbwVehicle"), file_sha256(fmu))


def _system(dist: Path) -> SystemDescription:
    return read_ssd(dist / SSP_NAME)


def five_fmu_spec(dist: Path) -> RunnerSpec:
    guids, digests = [], []
    for _, model in sorted(_system(dist).components.items()):
        path = dist / f"{model}.fmu"
        guids.append(_checked(path, model))
        digests.append(file_sha256(path))
    joined = hashlib.sha256("".join(digests).encode()).hexdigest()
    return RunnerSpec("five", str(dist.resolve()), "+".join(guids), joined)


def variable_names(spec: RunnerSpec) -> set[str]:
    """The structured names a case may set: the composite's variables, or each of the five
    FMUs' variables under its component's name."""
    if spec.kind == "composite":
        return {v.name for v in read_model_description(spec.path).modelVariables}
    names: set[str] = set()
    for component, model in _system(Path(spec.path)).components.items():
        md = read_model_description(str(Path(spec.path) / f"{model}.fmu"))
        names.update(f"{component}.{v.name}" for v in md.modelVariables)
    return names


def check_parameters(spec: RunnerSpec, names: Iterable[str]) -> None:
    """A ValueError naming the first parameter the FMU does not have (with the nearest name)."""
    known = variable_names(spec)
    for name in sorted(set(names) - known):
        near = difflib.get_close_matches(name, known, n=1)
        hint = f"; did you mean {near[0]}?" if near else ""
        raise ValueError(f"unknown parameter {name!r}: the {spec.kind} FMU has no such variable{hint}")


def _time_left(deadline: float, t: float) -> None:
    if time.monotonic() > deadline:
        raise TimeoutError(f"timeout: the case ran out of time at t = {t:.3f} s")


class CompositeRunner:
    """``SbwVehicle.fmu``, one instance reused across cases."""

    def __init__(self, fmu: Path) -> None:
        self.description = read_model_description(str(fmu))
        self.guid = self.description.guid
        self.variables = {v.name: (v.valueReference, v.type) for v in self.description.modelVariables}
        missing = [n for n in (*RECORD, *(f"mu_{w}" for w in WHEELS)) if n not in self.variables]
        if missing:
            raise ValueError(f"{fmu} lacks the variables {', '.join(missing)} of the whole-car contract")
        self.reals = [k for k, n in enumerate(RECORD) if self.variables[n][1] == "Real"]
        self.others = [k for k, n in enumerate(RECORD) if self.variables[n][1] != "Real"]
        real_vrs = [self.variables[RECORD[k]][0] for k in self.reals]
        other_vrs = [self.variables[RECORD[k]][0] for k in self.others]
        # One pair of ctypes buffers for every step: no arrays built per call.
        self._real_vrs = (fmi2ValueReference * len(real_vrs))(*real_vrs)
        self._other_vrs = (fmi2ValueReference * len(other_vrs))(*other_vrs)
        self._real_values = (fmi2Real * len(real_vrs))()
        self._other_values = (fmi2Boolean * len(other_vrs))()
        self._real_view = np.ctypeslib.as_array(self._real_values)
        self._other_view = np.ctypeslib.as_array(self._other_values)
        if any(self.variables[RECORD[k]][1] != "Boolean" for k in self.others):
            raise ValueError(f"{fmu}: the recorded outputs must be Real or Boolean")
        self.unzipdir = extract(str(fmu))
        self.log: list[str] = []
        self._logger = fmi2CallbackLoggerTYPE(self._log_message)
        self._callbacks = fmi2CallbackFunctions()
        self._callbacks.logger = self._logger
        addLoggerProxy(byref(self._callbacks))
        self.fmu: FMU2Slave | None = None
        self._used = False

    def _log_message(self, env: c_void_p, name: bytes, status: int, category: bytes, message: bytes) -> None:
        self.log.append(f"[{(category or b'').decode()}] {(message or b'').decode('utf-8', 'replace')}")

    def _instance(self) -> FMU2Slave:
        """The instance, reset if it ran a case before; a new one if the reset is refused."""
        if self.fmu is not None and self._used:
            try:
                self.fmu.reset()
            except FMICallException:
                self._free()
        if self.fmu is None:
            cs = self.description.coSimulation
            self.fmu = FMU2Slave(guid=self.guid, unzipDirectory=self.unzipdir,
                                 modelIdentifier=cs.modelIdentifier, instanceName="sweep")
            self.fmu.instantiate(callbacks=self._callbacks)
        self._used = True
        return self.fmu

    def _set(self, fmu: FMU2Slave, name: str, value: float) -> None:
        if name not in self.variables:
            raise CaseFailed(f"SbwVehicle.fmu has no variable {name!r}", [])
        vr, kind = self.variables[name]
        if kind == "Real":
            fmu.setReal([vr], [float(value)])
        elif kind == "Boolean":
            fmu.setBoolean([vr], [bool(value)])
        else:
            fmu.setInteger([vr], [int(value)])

    def simulate(self, case: Case, deadline: float) -> np.ndarray:
        self.log.clear()
        t = 0.0
        try:
            fmu = self._instance()
            fmu.setupExperiment(startTime=0.0)
            for name, value in case.parameters().items():
                self._set(fmu, name, value)
            for w in WHEELS:
                self._set(fmu, f"mu_{w}", case.friction)
            fmu.enterInitializationMode()
            fmu.exitInitializationMode()
            steps = int(round(case.stop_time / OUTPUT_STEP))
            rows = np.empty((steps + 1, len(RECORD)))
            self._record(fmu, rows[0])
            for k in range(1, steps + 1):
                fmu.doStep(currentCommunicationPoint=t, communicationStepSize=OUTPUT_STEP)
                t = round(k * OUTPUT_STEP, 12)
                self._record(fmu, rows[k])
                _time_left(deadline, t)
            fmu.terminate()
        except FMICallException as error:
            raise CaseFailed(f"SbwVehicle.fmu refused the case at t = {t:.6g} s: {error}", list(self.log)) from error
        except TimeoutError as error:
            raise CaseFailed(str(error), list(self.log)) from error
        return _structured(np.arange(steps + 1) * OUTPUT_STEP, rows)

    def _record(self, fmu: FMU2Slave, row: np.ndarray) -> None:
        fmu.fmi2GetReal(fmu.component, self._real_vrs, len(self._real_vrs), self._real_values)
        fmu.fmi2GetBoolean(fmu.component, self._other_vrs, len(self._other_vrs), self._other_values)
        row[self.reals] = self._real_view
        row[self.others] = self._other_view

    def _free(self) -> None:
        if self.fmu is not None:
            self.fmu.freeInstance()
            self.fmu = None

    def close(self) -> None:
        self._free()
        shutil.rmtree(self.unzipdir, ignore_errors=True)


class FiveFmuRunner:
    """The five FMUs under the Python master, new instances per case; the car's ties of
    ``SbwVehicle.ties`` resolved as :func:`sbw4ws_sim.runner.run` resolves them."""

    def __init__(self, dist: Path, guid: str) -> None:
        from ..runner import car_ties, integer_parameters, models_of

        self.guid = guid
        self.system = _system(dist)
        self.models = models_of(self.system, dist)
        self.ties = car_ties(dist)
        self.integers = integer_parameters(self.models)
        self.defaults = {f"{n}.{p}": v for n, m in self.models.items() for p, v in m.starts().items()}

    def simulate(self, case: Case, deadline: float) -> np.ndarray:
        from ..errors import InputError, SimulationError
        from ..master import Master
        from ..ties import apply_ties

        explicit: dict[str, dict[str, float | int | bool | str]] = {}
        for path, value in case.parameters().items():
            component, name = path.split(".", 1)
            explicit.setdefault(component, {})[name] = value
        for w in WHEELS:
            explicit.setdefault("vehicle", {})[f"mu_{w}"] = case.friction
        every = int(round(OUTPUT_STEP / 1e-3))

        def check(master: Master) -> None:
            _time_left(deadline, master.time)

        try:
            resolved, _ = apply_ties(self.ties, explicit, self.defaults, self.integers)
            paths = {n: m.path for n, m in self.models.items()}
            with Master(self.system, paths, resolved, 1e-3, self.models) as master:
                data = master.run(case.stop_time, RECORD, every=every, events=check)
        except (SimulationError, InputError) as error:
            reason, *log = str(error).splitlines()
            raise CaseFailed(reason, log) from error
        except TimeoutError as error:
            raise CaseFailed(str(error), []) from error
        return data

    def close(self) -> None:
        pass


def _structured(time: np.ndarray, rows: np.ndarray) -> np.ndarray:
    dtype = [("time", float)] + [(name, float) for name in RECORD]
    return np.rec.fromarrays([np.round(time, 12), *rows.T], dtype=dtype).view(np.ndarray)


def build(spec: RunnerSpec, local_path: Path | None = None) -> CaseRunner:
    """The runner of ``spec``; ``local_path`` replaces ``spec.path`` where a worker stored an
    uploaded FMU."""
    path = local_path or Path(spec.path)
    if spec.kind == "composite":
        return CompositeRunner(path)
    if spec.kind == "five":
        return FiveFmuRunner(path, spec.guid)
    raise ValueError(f"unknown runner {spec.kind!r}")
