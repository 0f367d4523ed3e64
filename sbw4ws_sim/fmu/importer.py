"""A minimal FMI 2.0 importer on fmpy's low-level classes (``fmpy.fmi2.FMU2Slave`` and
``FMU2Model``), the way a simulation tool drives an FMU: its own callbacks, its own logger,
every call checked.

The logger: the FMU calls the C logger variadically; ctypes cannot receive variadic
arguments, so fmpy interposes a native proxy (``fmpy.logging.addLoggerProxy``) that runs
``vsnprintf(message, args)`` and hands the formatted text to the Python callback. The proxy
keeps *one* global target, so every instance here shares one Python callback and each
instance's ``componentEnvironment`` (a small integer) routes its messages to its own list.
That also checks that the FMU hands ``componentEnvironment`` back unchanged.
"""

from __future__ import annotations

import itertools
import os
from collections.abc import Sequence
from ctypes import byref
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
from fmpy import calloc, free
from fmpy.fmi1 import FMICallException
from fmpy.fmi2 import (
    FMU2Model,
    FMU2Slave,
    fmi2CallbackAllocateMemoryTYPE,
    fmi2CallbackFreeMemoryTYPE,
    fmi2CallbackFunctions,
    fmi2CallbackLoggerTYPE,
    fmi2Real,
)
from fmpy.logging import addLoggerProxy
from fmpy.model_description import ModelDescription

from ..errors import InputError
from .enumerations import Enumerations


def library_error(fmu: Path, error: BaseException) -> InputError:
    """One line for an FMU whose shared library does not load: the file and the loader's
    reason, without the temporary folder it was unpacked to."""
    reason = str(error).rsplit(": ", 1)[-1] if ": " in str(error) else str(error)
    return InputError(f"{fmu}: its shared library cannot be loaded ({reason or type(error).__name__}); is the FMU complete and built for this platform?")


@dataclass(frozen=True)
class LogRecord:
    """One call of the logger, as the FMU made it (after the proxy's formatting)."""

    environment: int | None
    instance_name: bytes
    status: int
    category: str
    message: str


#: environment -> the records of that instance
_ROUTES: dict[int, list[LogRecord]] = {}
#: records whose environment matched no instance (a bug in the FMU if ever non-empty)
UNROUTED: list[LogRecord] = []
_ENVIRONMENTS = itertools.count(1000)


def _logger(environment: int | None, instance_name: bytes, status: int, category: bytes, message: bytes) -> None:
    record = LogRecord(
        environment,
        instance_name,
        status,
        (category or b"").decode("utf-8", "replace"),
        (message or b"").decode("utf-8", "replace"),
    )
    _ROUTES.get(environment or 0, UNROUTED).append(record)


_LOGGER = fmi2CallbackLoggerTYPE(_logger)
_ALLOCATE = fmi2CallbackAllocateMemoryTYPE(calloc)
_FREE = fmi2CallbackFreeMemoryTYPE(free)


def make_callbacks(environment: int) -> fmi2CallbackFunctions:
    """Callbacks whose logger records into the list registered for ``environment``."""
    callbacks = fmi2CallbackFunctions()
    callbacks.logger = _LOGGER
    callbacks.allocateMemory = _ALLOCATE
    callbacks.freeMemory = _FREE
    callbacks.componentEnvironment = environment
    addLoggerProxy(byref(callbacks))
    return callbacks


@dataclass
class Instance:
    """One FMU instance and its log."""

    fmu: FMU2Slave | FMU2Model
    md: ModelDescription
    environment: int
    log: list[LogRecord]
    callbacks: fmi2CallbackFunctions
    time: float = 0.0
    vr: dict[str, int] = field(default_factory=dict)

    # -- values ---------------------------------------------------------------------------
    def get(self, *names: str) -> list[float]:
        return self.fmu.getReal([self.vr[n] for n in names])

    def set(self, **values: float) -> None:
        self.fmu.setReal([self.vr[n] for n in values], list(values.values()))

    def get_integer(self, *names: str) -> list[int]:
        return self.fmu.getInteger([self.vr[n] for n in names])

    def set_integer(self, **values: int) -> None:
        self.fmu.setInteger([self.vr[n] for n in values], list(values.values()))

    def get_string(self, *names: str) -> list[str]:
        return [bytes(s).decode("utf-8") for s in self.fmu.getString([self.vr[n] for n in names])]

    def set_string(self, **values: str) -> None:
        self.fmu.setString([self.vr[n] for n in values], list(values.values()))

    # -- Co-Simulation --------------------------------------------------------------------
    def step(self, h: float) -> None:
        """``fmi2DoStep(time, h)``, then advances the importer's clock."""
        self.fmu.doStep(self.time, h)
        self.time += h

    def run(self, n: int, h: float, outputs: Sequence[str]) -> np.ndarray:
        """``n`` steps of ``h``; the outputs after each step as an (n, len(outputs)) array."""
        rows = []
        for _ in range(n):
            self.step(h)
            rows.append(self.get(*outputs))
        return np.array(rows)

    # -- Model Exchange -------------------------------------------------------------------
    def states(self) -> np.ndarray:
        nx = len(self.md.derivatives)
        x = (fmi2Real * nx)()
        self.fmu.getContinuousStates(x, nx)
        return np.array(x)

    def set_states(self, x: Sequence[float]) -> None:
        buf = (fmi2Real * len(x))(*x)
        self.fmu.setContinuousStates(buf, len(x))

    def derivatives(self) -> np.ndarray:
        nx = len(self.md.derivatives)
        dx = (fmi2Real * nx)()
        self.fmu.getDerivatives(dx, nx)
        return np.array(dx)

    # -- log helpers ----------------------------------------------------------------------
    def errors(self) -> list[str]:
        """Messages logged with status fmi2Error."""
        return [r.message for r in self.log if r.status == 3]


class Importer:
    """Creates instances of one unzipped FMU and frees them all on ``close``."""

    def __init__(self, unzipped: Path, md: ModelDescription, source: Path | None = None) -> None:
        self.unzipped = unzipped
        self.md = md
        #: the .fmu file the folder was unpacked from (named in errors)
        self.source = source
        self.vr = {v.name: v.valueReference for v in md.modelVariables}
        self._open: list[Instance] = []

    def instantiate(
        self,
        interface: str = "CoSimulation",
        name: str = "sbw",
        logging_on: bool = False,
    ) -> Instance:
        """``fmi2Instantiate`` only (state Instantiated)."""
        cls = FMU2Slave if interface == "CoSimulation" else FMU2Model
        cwd = os.getcwd()  # fmpy changes into the library's folder to load it
        try:
            fmu = cls(
                guid=self.md.guid,
                modelIdentifier=self.md.coSimulation.modelIdentifier
                if interface == "CoSimulation"
                else self.md.modelExchange.modelIdentifier,
                unzipDirectory=str(self.unzipped),
                instanceName=name,
            )
        except Exception as error:  # noqa: BLE001 - fmpy raises a bare Exception when dlopen fails
            os.chdir(cwd)  # ... and stays there when loading fails
            raise library_error(self.source or self.unzipped, error) from None
        environment = next(_ENVIRONMENTS)
        log: list[LogRecord] = []
        _ROUTES[environment] = log
        callbacks = make_callbacks(environment)
        fmu.instantiate(callbacks=callbacks, loggingOn=logging_on)
        instance = Instance(fmu, self.md, environment, log, callbacks, vr=self.vr)
        self._open.append(instance)
        return instance

    def open(
        self,
        interface: str = "CoSimulation",
        name: str = "sbw",
        logging_on: bool = False,
        parameters: dict[str, float] | None = None,
        inputs: dict[str, float] | None = None,
    ) -> Instance:
        """Instantiate, set parameters, initialize; ME instances end in continuous-time mode,
        CS instances in step mode at t = 0."""
        instance = self.instantiate(interface, name, logging_on)
        fmu = instance.fmu
        for key, value in (parameters or {}).items():
            if key == "architecture":
                instance.set_integer(architecture=int(value))
            else:
                instance.set(**{key: value})
        fmu.setupExperiment(startTime=0.0)
        fmu.enterInitializationMode()
        if inputs:
            instance.set(**inputs)
        fmu.exitInitializationMode()
        if interface == "ModelExchange":
            while fmu.newDiscreteStates()[0]:
                pass
            fmu.enterContinuousTimeMode()
        return instance

    def free(self, instance: Instance) -> None:
        if instance in self._open:
            self._open.remove(instance)
            instance.fmu.freeInstance()
            _ROUTES.pop(instance.environment, None)

    def close(self) -> None:
        for instance in list(self._open):
            self.free(instance)



_TABLES: dict[str, dict[str, tuple[int, str]]] = {}


def variable_table(md: ModelDescription) -> dict[str, tuple[int, str]]:
    """Variable name -> (value reference, ``"Real"``, ``"Integer"``, ``"Boolean"`` or
    ``"String"``), enumerations as Integer; computed once per model, keyed by its GUID (an
    ``id()`` of a freed description can be reused by another model's)."""
    if md.guid not in _TABLES:
        _TABLES[md.guid] = {
            v.name: (v.valueReference, "Integer" if v.type == "Enumeration" else v.type) for v in md.modelVariables
        }
    return _TABLES[md.guid]


def set_value(inst: Instance, name: str, value: float | int | bool | str, who: str = "") -> None:
    """Sets one variable with the setter of its type; an unknown name, or text for a variable
    that is not a String, is an InputError."""
    table = variable_table(inst.md)
    if name not in table:
        where = f"{who} ({inst.md.modelName})" if who else inst.md.modelName
        raise InputError(f"{where} has no variable {name!r}")
    vr, kind = table[name]
    if kind == "String":
        inst.fmu.setString([vr], [str(value)])
        return
    value = Enumerations.of_model(inst.md).number(name, value)
    if isinstance(value, str):
        article = "an" if kind[0] in "AEIOU" else "a"
        raise InputError(f"{name} is {article} {kind} variable: {value!r} is not a number or true/false")
    if kind == "Real":
        inst.fmu.setReal([vr], [float(value)])
    elif kind == "Integer":
        inst.fmu.setInteger([vr], [int(value)])
    elif kind == "Boolean":
        inst.fmu.setBoolean([vr], [bool(value)])
    else:
        raise InputError(f"{name}: variables of type {kind} cannot be set here")


def get_value(inst: Instance, name: str) -> float | int | bool | str:
    """The current value of one variable, read with the getter of its type."""
    vr, kind = variable_table(inst.md)[name]
    if kind == "String":
        return bytes(inst.fmu.getString([vr])[0]).decode("utf-8")
    if kind == "Real":
        return float(inst.fmu.getReal([vr])[0])
    if kind == "Integer":
        return int(inst.fmu.getInteger([vr])[0])
    return bool(inst.fmu.getBoolean([vr])[0])


def fmu_reason(inst: Instance) -> str:
    """The FMU's own reason for its last refusal: its last error log line (else its last
    line, else that it gave none)."""
    errors = inst.errors()
    if errors:
        return errors[-1].strip()
    return inst.log[-1].message.strip() if inst.log else "the FMU logged no reason"


def refused(inst: Instance, what: str) -> InputError:
    """The user's mistake of a value ``inst`` refused when it was set or when
    initialization ended, as one line: ``what`` (naming the parameter), then the FMU's
    reason."""
    return InputError(f"{what} ({fmu_reason(inst)})")


def set_parameter(inst: Instance, name: str, value: float | int | bool | str, label: str, who: str = "") -> None:
    """:func:`set_value` of a parameter the user gave; the FMU's refusal is an InputError
    naming ``label`` (e.g. ``vehicle.m = -5``) and the FMU's log line."""
    try:
        set_value(inst, name, value, who)
    except FMICallException:
        raise refused(inst, f"{label}: refused by {inst.md.modelName}") from None


def initialize(inst: Instance, start: float = 0.0, stop: float | None = None) -> None:
    """``fmi2SetupExperiment``, ``fmi2EnterInitializationMode`` and
    ``fmi2ExitInitializationMode``: a refusal there (a parameter the model checks when
    initialization ends, e.g. a tyre file) is the user's mistake, an InputError with the
    FMU's log line."""
    try:
        inst.fmu.setupExperiment(startTime=start, stopTime=stop)
        inst.fmu.enterInitializationMode()
        inst.fmu.exitInitializationMode()
    except FMICallException:
        raise refused(inst, f"a parameter was refused when {inst.md.modelName} initialized") from None
