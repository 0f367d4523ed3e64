"""The enumerations of the FMUs, read from their own TypeDefinitions (FMI 2.0 section 2.2.3),
never copied by hand: ``driver.maneuver`` (StepSteer, Sine, ...), ``sbw.architecture``
(Mechanical, SteerByWire), ``fourws.mode`` (FrontOnly, Horiuchi, HoriuchiGuard) and every
other Enumeration parameter the FMUs declare. Items are named in any letter case, so
``--set sbw.architecture=Mechanical`` is ``--set sbw.architecture=1``.

:func:`enumerations` gives the car's, under each parameter's ``component.parameter`` name:
from ``SbwVehicle.fmu`` when the folder holds it (its variables already carry the component
names), else from the components' FMUs of the system description; read once per file and
modification time. :meth:`Enumerations.of_model` gives one model's, under its variables'
own names (what the importer needs to set an item by name); read once per GUID.
"""

from __future__ import annotations

import difflib
from collections.abc import Mapping
from dataclasses import dataclass
from functools import lru_cache
from pathlib import Path
from typing import TypeVar

from fmpy import read_model_description
from fmpy.model_description import ModelDescription

from ..errors import InputError
from ..paths import COMPOSITE_NAME, SSP_NAME, dist_dir
from ..ssp.ssd import read_ssd

T = TypeVar("T")

#: The scenario's named choices and the parameter each one sets.
MANEUVER, ARCHITECTURE, MODE = "driver.maneuver", "sbw.architecture", "fourws.mode"


@dataclass(frozen=True)
class Enumerations:
    """``tables["driver.maneuver"]`` maps each item's name to its value, in the FMU's order."""

    tables: Mapping[str, Mapping[str, int]]

    def items(self, parameter: str) -> dict[str, int]:
        if parameter not in self.tables:
            raise InputError(f"the FMUs declare no enumeration parameter {parameter!r}")
        return dict(self.tables[parameter])

    def names(self, parameter: str) -> list[str]:
        return list(self.items(parameter))

    @classmethod
    def of_model(cls, md: ModelDescription) -> Enumerations:
        """The enumerations of one model, under its variables' own names (computed once per
        GUID)."""
        if md.guid not in _BY_GUID:
            _BY_GUID[md.guid] = cls(_tables(md, ""))
        return _BY_GUID[md.guid]

    def canonical(self, parameter: str, text: str, what: str | None = None) -> str:
        """The item of ``parameter`` named ``text`` in any letter case, or an InputError with
        the nearest name and the items with their values (``what`` names the parameter in it,
        by default ``<parameter> item``)."""
        items = self.items(parameter)
        folded = {n.casefold(): n for n in items}
        wanted = text.strip().casefold()
        if wanted in folded:
            return folded[wanted]
        near = difflib.get_close_matches(wanted, list(folded), n=1, cutoff=0.4)
        hint = f"; did you mean {folded[near[0]]!r}?" if near else ""
        listed = ", ".join(f"{n} ({v})" for n, v in items.items())
        raise InputError(f"unknown {what or parameter + ' item'} {text!r}{hint} (items: {listed})")

    def value(self, parameter: str, name: str, what: str | None = None) -> int:
        """The value of the item ``name`` (any letter case) of ``parameter``."""
        return self.items(parameter)[self.canonical(parameter, name, what)]

    def number(self, parameter: str, value: T, what: str | None = None) -> T | int:
        """``value``, or for text given to the Enumeration parameter ``parameter`` its
        item's value (anything else is left for the setter to judge)."""
        if isinstance(value, str) and parameter in self.tables:
            return self.value(parameter, value, what)
        return value

    def name(self, parameter: str, value: float) -> str:
        """The item of ``parameter`` whose value is ``value``."""
        for item, number in self.items(parameter).items():
            if number == value:
                return item
        raise InputError(f"{parameter} = {value:g} is not one of {', '.join(f'{n} ({v})' for n, v in self.items(parameter).items())}")


_BY_GUID: dict[str, Enumerations] = {}


def _tables(md: ModelDescription, prefix: str) -> dict[str, dict[str, int]]:
    out: dict[str, dict[str, int]] = {}
    for v in md.modelVariables:
        if v.type == "Enumeration" and v.declaredType is not None:
            out[f"{prefix}{v.name}"] = {str(item.name): int(str(item.value)) for item in v.declaredType.items}
    return out


@lru_cache(maxsize=16)
def _read(path: str, stamp: float, components: tuple[tuple[str, str], ...]) -> Enumerations:
    folder = Path(path)
    if folder.is_file():
        return Enumerations(_tables(read_model_description(path, validate=False), ""))
    tables: dict[str, dict[str, int]] = {}
    for component, identifier in components:
        md = read_model_description(str(folder / f"{identifier}.fmu"), validate=False)
        tables.update(_tables(md, f"{component}."))
    return Enumerations(tables)


def enumerations(where: Path) -> Enumerations:
    """The enumerations of the FMUs at ``where``: a folder of FMUs (``SbwVehicle.fmu``, or
    the components of its ``SbwVehicle.ssp``) or a whole-car ``.fmu`` file; an FMU that
    cannot be read is an InputError naming it."""
    from .model import open_model  # the model's checks load the importer, which reads enumerations

    try:
        if where.is_file():
            open_model(where)
        elif not (where / COMPOSITE_NAME).is_file():
            for identifier in read_ssd(where / SSP_NAME).components.values():
                open_model(where / f"{identifier}.fmu", identifier)
        else:
            open_model(where / COMPOSITE_NAME, "SbwVehicle")
        return _enumerations(where)
    except InputError:
        raise
    except Exception as error:  # noqa: BLE001 - fmpy raises bare Exceptions for bad archives and XML
        raise InputError(f"{where}: cannot read the FMUs' enumerations ({error})") from None


def _enumerations(where: Path) -> Enumerations:
    if where.is_file():
        return _read(str(where.resolve()), where.stat().st_mtime, ())
    composite = where / COMPOSITE_NAME
    if composite.is_file():
        return _read(str(composite.resolve()), composite.stat().st_mtime, ())
    components = tuple(read_ssd(where / SSP_NAME).components.items())
    stamp = max((where / f"{i}.fmu").stat().st_mtime for _, i in components if (where / f"{i}.fmu").is_file())
    return _read(str(where.resolve()), stamp, components)


def default_enumerations() -> Enumerations:
    """The enumerations of the FMUs found by default (``$SBW4WS_DIST``, else the checkout's
    ``dist/``); an InputError when there are none."""
    return enumerations(dist_dir(None))


def default_names(parameter: str) -> list[str]:
    """The items of an enumeration of the FMUs found by default (``$SBW4WS_DIST`` or the
    checkout's ``dist/``); none when there are no FMUs there."""
    try:
        return enumerations(dist_dir(None)).names(parameter)
    except (InputError, OSError, ValueError):
        return []


def listing(parameter: str) -> str:
    """The items of an enumeration of the FMUs found by default (``$SBW4WS_DIST`` or the
    checkout's ``dist/``), comma-separated, for a help text; a phrase when there are none
    there (a run names them from its own FMUs)."""
    names = default_names(parameter)
    return ", ".join(names) if names else "the items of the FMUs' enumeration"
