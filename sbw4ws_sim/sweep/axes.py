"""The axes of a sweep and the cases they span: values written as a comma list or as
``start:stop:step`` (both ends included), named choices (or ``all``), a full grid over every
axis, or an explicit list of cases from a CSV or TOML file."""

from __future__ import annotations

import csv
import difflib
import itertools
import math
import tomllib
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path

from ..car.roads import ROADS
from ..car.scenarios import NAMED, Scenario
from ..errors import InputError
from ..fmu.enumerations import ARCHITECTURE, MANEUVER, MODE, Enumerations, default_enumerations

#: The named inputs of a case that an axis may span by name, and the enumeration parameter
#: of the FMUs whose items they are (the roads are this package's presets).
ENUMERATED = {"mode": MODE, "architecture": ARCHITECTURE, "maneuver": MANEUVER}
CHOICE_AXES = ("road", *ENUMERATED)
NUMBERS = ("speed_kmh", "mu", "amplitude_deg", "seed", "duration", "preview_time")
AXES = (*NUMBERS, *CHOICE_AXES)
__all__ = ["NAMED", "AXES", "Grid", "GridError", "read_cases", "parse_numbers", "parse_choices", "parse_axis", "choices"]


def choices(what: str, enums: Enumerations | None = None) -> Sequence[str]:
    """The choices of the named input ``what``: the road presets, or the items of the
    FMUs' enumeration (``enums``; by default those of the FMUs found by default)."""
    if what == "road":
        return list(ROADS)
    return (enums or default_enumerations()).names(ENUMERATED[what])


class GridError(ValueError):
    """A sweep's axes or case list are not understood; the message names what."""


def _number(text: str, what: str) -> float:
    try:
        value = float(text)
    except ValueError:
        raise GridError(f"{what}: {text!r} is not a number") from None
    if not math.isfinite(value):
        raise GridError(f"{what}: {text!r} is not a finite number")
    return value


def parse_numbers(text: str, what: str) -> list[float]:
    """``"40,60,80"`` or ``"40:120:10"`` (stop included) or a mix: ``"30,40:60:10"``."""
    values: list[float] = []
    for item in (part.strip() for part in text.split(",")):
        if not item:
            raise GridError(f"{what}: empty value in {text!r}")
        if ":" not in item:
            values.append(_number(item, what))
            continue
        parts = item.split(":")
        if len(parts) != 3:
            raise GridError(f"{what}: {item!r} is not start:stop:step")
        start, stop, step = (_number(p, what) for p in parts)
        if step <= 0 or stop < start:
            raise GridError(f"{what}: {item!r} needs step > 0 and stop >= start")
        count = int(math.floor((stop - start) / step + 1e-9)) + 1
        if count > 100_000:
            raise GridError(f"{what}: {item!r} has {count} values, more than 100000")
        values.extend(round(start + k * step, 12) for k in range(count))
    return values


def parse_choices(text: str, what: str, enums: Enumerations | None = None) -> list[str]:
    """A comma list of ``what``'s choices (case-insensitive), or ``all``."""
    table = choices(what, enums)
    if text.strip().lower() == "all":
        return list(table)
    by_lower = {c.lower(): c for c in table}
    chosen = []
    for item in (part.strip() for part in text.split(",")):
        if item.lower() not in by_lower:
            near = difflib.get_close_matches(item.lower(), by_lower, n=1)
            hint = f"; did you mean {by_lower[near[0]]}?" if near else f"; choose from {', '.join(table)} or all"
            raise GridError(f"unknown {what} {item!r}{hint}")
        chosen.append(by_lower[item.lower()])
    return chosen


#: A parameter's value in an axis or a case list: a number, or the item name of an
#: Enumeration parameter (``sbw.architecture=Mechanical``), read from the FMUs.
ParamValue = float | str


def is_name(text: str) -> bool:
    """A word such as ``Mechanical`` (letters and underscores), not a number (``nan``, ``inf``)."""
    try:
        float(text)
    except ValueError:
        return bool(text) and text.replace("_", "").isalpha()
    return False


def parse_values(text: str, what: str) -> list[ParamValue]:
    """:func:`parse_numbers`, where an item that is a name (``Mechanical``) stays a name."""
    values: list[ParamValue] = []
    for item in (part.strip() for part in text.split(",")):
        if is_name(item):
            values.append(item)
        else:
            values.extend(parse_numbers(item, what))
    return values


def numeric(name: str, value: ParamValue, enums: Enumerations | None) -> float:
    """``value`` as the number a case holds: an item name as its value in the FMUs'
    enumeration (``enums``; by default those of the FMUs found by default)."""
    if not isinstance(value, str):
        return float(value)
    tables = (enums or default_enumerations()).tables
    if name not in tables:
        raise GridError(f"{name}: {value!r} is not a number (only an Enumeration parameter takes item names)")
    try:
        return float((enums or default_enumerations()).value(name, value))
    except InputError as error:
        raise GridError(str(error)) from None


def parse_axis(text: str) -> tuple[str, list[ParamValue]]:
    """``component.parameter=values``, e.g. ``vehicle.m=1400,1573,1800`` or
    ``sbw.architecture=Mechanical,SteerByWire`` (an Enumeration's items by name)."""
    name, sep, values = text.partition("=")
    name = name.strip()
    if not sep or "." not in name or not values.strip():
        raise GridError(f"--axis {text!r}: write it as component.parameter=values, e.g. vehicle.m=1400,1573")
    return name, parse_values(values, name)


@dataclass
class Grid:
    """A full grid: every combination of the values of every axis. Axes left out keep the
    defaults of :class:`~sbw4ws_sim.car.scenarios.Scenario`; ``params`` spans parameters by
    structured name."""

    axes: dict[str, list[object]] = field(default_factory=dict)
    params: dict[str, list[ParamValue]] = field(default_factory=dict)
    enums: Enumerations | None = None

    @classmethod
    def of(cls, spec: Mapping[str, object], enums: Enumerations | None = None) -> Grid:
        """A grid from a mapping such as ``{"speed_kmh": "40:80:10", "mode": "all",
        "vehicle.m": [1400, 1800]}``: strings are parsed as on the command line, names
        against the FMUs' enumerations ``enums``."""
        grid = cls(enums=enums)
        if "road" in spec and "mu" in spec:
            raise GridError("give a road axis or a friction (mu) axis, not both")
        for name, value in spec.items():
            values = _values(name, value, enums)
            if "." in name:
                grid.params[name] = [v if isinstance(v, str) else float(v) for v in values]  # type: ignore[arg-type]
            elif name in AXES:
                grid.axes[name] = values
            else:
                raise GridError(f"unknown axis {name!r}; axes: {', '.join(AXES)} or component.parameter")
        return grid

    def cases(self) -> list[Scenario]:
        """Every combination; enumeration item names (``sbw.architecture=Mechanical``)
        become the FMUs' numbers, so a case is the same however it was written."""
        names = list(self.axes)
        params = list(self.params)
        numbers = {p: [numeric(p, v, self.enums) for v in self.params[p]] for p in params}
        combos = itertools.product(*(self.axes[n] for n in names), *(numbers[p] for p in params))
        cases = []
        for combo in combos:
            named = dict(zip(names, combo[: len(names)]))
            try:
                cases.append(Scenario(**named, overrides=tuple(zip(params, combo[len(names):]))))  # type: ignore[arg-type]
            except (TypeError, ValueError) as error:
                raise GridError(str(error)) from None
        return cases


def _values(name: str, value: object, enums: Enumerations | None) -> list[object]:
    if isinstance(value, str):
        if name in CHOICE_AXES:
            return list(parse_choices(value, name, enums))
        values: list[object] = list(parse_values(value, name) if "." in name else parse_numbers(value, name))
    elif isinstance(value, Iterable):
        values = list(value)
    else:
        values = [value]
    if name == "seed":
        values = [int(v) for v in values]  # type: ignore[call-overload]
    if not values:
        raise GridError(f"axis {name!r} has no values")
    return values


def read_cases(path: Path, enums: Enumerations | None = None) -> list[Scenario]:
    """An explicit case list: a CSV file with a header row of axis names (``speed_kmh``,
    ``road``, ``mode``, ..., or ``component.parameter``), or a TOML file of ``[[case]]``
    tables with the same keys. Empty cells keep the defaults; ``resolve`` turns an
    Enumeration parameter's item names into numbers."""
    try:
        if path.suffix.lower() == ".toml":
            with path.open("rb") as f:
                records = tomllib.load(f).get("case", [])
        else:
            with path.open(newline="") as f:
                records = [{k: v for k, v in row.items() if v not in ("", None)} for row in csv.DictReader(f)]
    except (OSError, tomllib.TOMLDecodeError, csv.Error, UnicodeDecodeError) as error:
        raise GridError(f"case list {path}: {error}") from None
    if not records:
        raise GridError(f"case list {path}: no cases (CSV rows, or TOML [[case]] tables)")
    return [_case(record, f"{path} case {k + 1}", enums) for k, record in enumerate(records)]


def _case(record: Mapping[str, object], where: str, enums: Enumerations | None) -> Scenario:
    named: dict[str, object] = {}
    params: list[tuple[str, float]] = []
    for name, value in record.items():
        if "." in name:
            text = str(value).strip()
            if is_name(text):
                params.append((name, numeric(name, text, enums)))
            else:
                params.append((name, _number(text, f"{where}: {name}")))
        elif name in CHOICE_AXES:
            named[name] = parse_choices(str(value), name, enums)[0]
        elif name in NUMBERS:
            named[name] = _number(str(value), f"{where}: {name}")
        else:
            raise GridError(f"{where}: unknown column {name!r}; axes: {', '.join(AXES)} or component.parameter")
    if "mu" in named and "road" in named:
        raise GridError(f"{where}: give a road or a friction mu, not both")
    try:
        return Scenario(**named, overrides=tuple(params))  # type: ignore[arg-type]
    except (InputError, ValueError) as error:
        raise GridError(f"{where}: {error}") from None
