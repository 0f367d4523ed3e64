"""Case runners: what a worker holds to simulate case after case. A runner is a
:class:`sbw4ws_sim.car.runner.Car` (the one way the package runs the car: the one importer, the
one tie resolution, the one recording), built once per worker thread from a picklable
:class:`RunnerSpec` and never sent anywhere itself.

- ``composite``: ``SbwVehicle.fmu``, extracted and instantiated once; each further case
  starts with ``fmi2Reset``;
- ``five``: the five FMUs wired by ``SbwVehicle.ssd`` under the project's Python master,
  new instances per case.

An FMU that refuses a call, or a case that runs out of time, raises :class:`CaseFailed`
with the FMU's log lines.
"""

from __future__ import annotations

import hashlib
import time
from dataclasses import dataclass
from pathlib import Path

from ..car.results import Result
from ..car.runner import Car, Setup
from ..car.scenarios import Scenario
from ..errors import InputError, SimulationError
from ..fmu.model import check_loadable, open_model
from ..paths import COMPOSITE_NAME, SSP_NAME
from ..ssp.ssd import read_ssd

COMPOSITE = COMPOSITE_NAME


class CaseFailed(RuntimeError):
    """The FMU refused the case, or the case ran out of time; ``log`` has the FMU's lines."""

    def __init__(self, reason: str, log: list[str]) -> None:
        super().__init__(reason)
        self.reason = reason
        self.log = log


@dataclass(frozen=True)
class RunnerSpec:
    """How a worker builds its runner: ``kind`` is ``composite`` or ``five``, ``dist`` the
    folder of the FMUs, ``files`` the files of it a runner needs (what an upload sends),
    ``sha256`` identifies their bytes, so a worker that received them stores them once."""

    kind: str
    dist: str
    guid: str
    sha256: str
    files: tuple[str, ...]

    @property
    def backend(self) -> str:
        return "composite" if self.kind == "composite" else "fmus"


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


def _spec(kind: str, dist: Path, files: list[str], guid: str) -> RunnerSpec:
    joined = hashlib.sha256("".join(file_sha256(dist / n) for n in files).encode()).hexdigest()
    return RunnerSpec(kind, str(dist.resolve()), guid, joined, tuple(files))


def composite_spec(dist: Path) -> RunnerSpec:
    """``SbwVehicle.fmu`` and its SSP (the wiring the records follow and the car's ties)."""
    return _spec("composite", dist, [COMPOSITE, SSP_NAME], _checked(dist / COMPOSITE, "SbwVehicle"))


def five_fmu_spec(dist: Path) -> RunnerSpec:
    components = sorted(read_ssd(dist / SSP_NAME).components.items())
    guid = "+".join(_checked(dist / f"{model}.fmu", model) for _, model in components)
    return _spec("five", dist, [*(f"{model}.fmu" for _, model in components), SSP_NAME], guid)


def open_car(spec: RunnerSpec, dist: Path | None = None) -> Car:
    """The car of ``spec``; ``dist`` replaces ``spec.dist`` where a worker stored uploaded
    files."""
    return Car(Setup(dist or Path(spec.dist), spec.backend))


def simulate(car: Car, case: Scenario, deadline: float) -> Result:
    """Runs ``case`` on ``car``; :class:`CaseFailed` when the FMU refuses it or
    ``time.monotonic()`` passes ``deadline``."""

    def tick(t: float) -> None:
        if time.monotonic() > deadline:
            raise TimeoutError(f"timeout: the case ran out of time at t = {t:.3f} s")

    try:
        return car.run(case, tick=tick)
    except SimulationError as error:
        reason, *log = str(error).splitlines()
        raise CaseFailed(reason, log) from error
    except InputError as error:  # a value the FMU refused: the line holds its reason
        raise CaseFailed(str(error), [str(error)]) from error
    except TimeoutError as error:
        raise CaseFailed(str(error), []) from error
