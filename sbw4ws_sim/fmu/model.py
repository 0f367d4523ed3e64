"""Opening one ``.fmu`` file for a component, with the checks a user's mistake needs: the
file exists, is a complete zip archive with a readable ``modelDescription.xml`` (FMI 2.0
section 2.3), describes the model the system expects (model name and Co-Simulation model
identifier, so a ``SteerByWire.fmu`` copied over ``Driver.fmu`` is refused before it is
loaded) and has every connector the system wires.

Also the facts about a model the master needs: variable types, units, start values, and
which outputs are sampled commands (discrete variability).
"""

from __future__ import annotations

import ctypes
import math
import os
import shutil
import tempfile
import zipfile
from dataclasses import dataclass
from pathlib import Path

from fmpy import platform as fmpy_platform
from fmpy import read_model_description, sharedLibraryExtension
from fmpy.model_description import ModelDescription

from ..errors import InputError
from .importer import library_error


def _ctypes_dlclose(handle: int) -> None:
    """Unloads a library loaded only to check it (POSIX; elsewhere it stays loaded)."""
    import _ctypes

    close = getattr(_ctypes, "dlclose", None)
    if close is not None:
        close(handle)


@dataclass(frozen=True)
class Model:
    """The checked description of one FMU file."""

    path: Path
    md: ModelDescription

    @property
    def variables(self) -> dict[str, tuple[int, str]]:
        """Name -> (value reference, type); enumerations are ``"Integer"``."""
        return {v.name: (v.valueReference, "Integer" if v.type == "Enumeration" else v.type) for v in self.md.modelVariables}

    def unit(self, name: str) -> str:
        """The variable's unit (its own or its declared type's), ``""`` if none."""
        for v in self.md.modelVariables:
            if v.name == name:
                unit = v.unit or (v.declaredType.unit if v.declaredType is not None else None)
                return unit or ""
        return ""

    def column_unit(self, name: str) -> str:
        """The unit a recorded column of the variable is headed with: its unit, else
        ``bool`` for a Boolean (recorded as 0 or 1), else ``1`` (dimensionless, as the FMUs
        write the friction coefficients' unit)."""
        unit = self.unit(name)
        if unit:
            return unit
        kind = self.variables.get(name, (0, ""))[1]
        return "bool" if kind == "Boolean" else "1"

    def starts(self) -> dict[str, float]:
        """Start values of the parameters, as numbers."""
        out: dict[str, float] = {}
        for v in self.md.modelVariables:
            if v.causality == "parameter" and v.start is not None and v.type != "String":
                out[v.name] = float(v.start in ("true", True)) if v.type == "Boolean" else float(v.start)
        return out

    def discrete_outputs(self) -> set[str]:
        """Outputs of discrete variability: a sampled controller's commands, held between
        its samples (FMI 2.0 section 2.2.7)."""
        return {v.name for v in self.md.modelVariables if v.causality == "output" and v.variability == "discrete"}


def open_model(path: Path, model_name: str | None = None, interface: str = "CoSimulation") -> Model:
    """Reads and checks ``path``; ``model_name`` is the model the caller expects in it,
    ``interface`` the FMI interface it must have (``CoSimulation`` or ``ModelExchange``)."""
    if not path.is_file():
        raise InputError(f"{path} is missing (a checkout builds it with `make fmus`)")
    if not zipfile.is_zipfile(path):
        raise InputError(f"{path} is not a complete FMU archive (truncated or not a zip file)")
    try:
        md = read_model_description(str(path), validate=False)
    except (zipfile.BadZipFile, OSError, EOFError) as error:
        raise InputError(f"{path} is not a complete FMU archive ({error})") from None
    except InputError:
        raise
    except Exception as error:  # noqa: BLE001 - fmpy raises bare Exceptions for bad XML
        raise InputError(f"{path}: unreadable modelDescription.xml ({error})") from None
    if interface == "ModelExchange":
        if md.modelExchange is None:
            raise InputError(f"{path} has no Model Exchange interface: it does not provide directional derivatives for Model Exchange")
        return Model(path, md)
    if md.coSimulation is None:
        raise InputError(f"{path} has no Co-Simulation interface")
    if model_name is not None and (md.modelName != model_name or md.coSimulation.modelIdentifier != model_name):
        raise InputError(
            f"{path} holds the model {md.modelName!r} (identifier {md.coSimulation.modelIdentifier!r}, "
            f"GUID {md.guid}), not {model_name!r}: was another FMU copied over it?"
        )
    return Model(path, md)


def check_connectors(model: Model, component: str, connectors: dict[str, str]) -> None:
    """Every connector of the system's ``component`` exists in ``model`` with its kind."""
    causality = {v.name: v.causality for v in model.md.modelVariables}
    for name, kind in connectors.items():
        if causality.get(name) != kind:
            found = causality.get(name, "no such variable")
            raise InputError(f"{model.path}: the system wires {component}.{name} as {kind}, the FMU has {found}")


def unpack(path: Path, shared: dict[tuple[int, int], Path]) -> str:
    """Unpacks the FMU ``path`` into a new temporary folder and returns it. A member
    byte-identical (same CRC-32 and size) to one unpacked before for another FMU, as the
    shared library the FMUs of this project all carry, is hard-linked to that copy instead
    of being decompressed again (the loader then maps one library for all of them).
    ``shared`` remembers the copies; the caller removes the folders."""
    folder = tempfile.mkdtemp(prefix=f"sbw4ws_{path.stem}_")
    with zipfile.ZipFile(path) as archive:
        for info in archive.infolist():
            target = Path(folder, info.filename)
            if info.is_dir() or not target.resolve().is_relative_to(Path(folder).resolve()):
                continue
            target.parent.mkdir(parents=True, exist_ok=True)
            key = (info.CRC, info.file_size)
            if info.filename.startswith("binaries/") and key in shared and shared[key].is_file():
                os.link(shared[key], target)
                continue
            with archive.open(info) as source, target.open("wb") as sink:
                shutil.copyfileobj(source, sink)
            if info.filename.startswith("binaries/"):
                target.chmod(0o755)
                shared.setdefault(key, target)
    return folder


def check_loadable(model: Model) -> None:
    """The FMU's Co-Simulation library for this platform is in the archive and loads (a
    garbage or foreign library is an InputError naming the file, before anything runs).
    The library is unpacked alone into a temporary folder, which is removed."""
    identifier = model.md.coSimulation.modelIdentifier
    member = f"binaries/{fmpy_platform}/{identifier}{sharedLibraryExtension}"
    folder = tempfile.mkdtemp(prefix=f"sbw4ws_check_{model.path.stem}_")
    try:
        with zipfile.ZipFile(model.path) as archive:
            if member not in archive.namelist():
                raise InputError(f"{model.path} has no {member}: it was not built for this platform")
            archive.extract(member, folder)
        library = ctypes.CDLL(str(Path(folder, member)))
        try:
            if not hasattr(library, "fmi2Instantiate"):
                raise OSError(f"{member}: it exports no fmi2Instantiate")
        finally:
            _ctypes_dlclose(library._handle)
    except (OSError, zipfile.BadZipFile) as error:
        raise library_error(model.path, error) from None
    finally:
        shutil.rmtree(folder, ignore_errors=True)


def declared_range(model: Model, name: str) -> tuple[float, float]:
    """The ``[min, max]`` a Real variable declares (its own or its declared type's; an
    absent bound is infinite)."""
    for v in model.md.modelVariables:
        if v.name == name:
            declared = v.declaredType
            low = v.min if v.min is not None else (declared.min if declared is not None else None)
            high = v.max if v.max is not None else (declared.max if declared is not None else None)
            return (float(low) if low is not None else -math.inf, float(high) if high is not None else math.inf)
    raise InputError(f"{model.path} has no variable {name!r}")


def check_degrees(value_deg: float, model: Model, name: str, option: str) -> None:
    """An option given in degrees for the radian variable ``name`` of ``model``: inside the
    variable's declared range, else an InputError stating the range in degrees."""
    low, high = declared_range(model, name)
    if not low <= math.radians(value_deg) <= high:
        raise InputError(
            f"{option} {value_deg:g} deg is outside the range {model.md.modelName} takes for {name}, "
            f"{math.degrees(low):.4g} to {math.degrees(high):.4g} deg"
        )
