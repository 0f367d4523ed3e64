"""The axes of a sweep and the cases they span: values written as a comma list or as
``start:stop:step`` (both ends included), named choices (or ``all``), a full grid over every
axis, or an explicit list of cases from a CSV or TOML file."""

from __future__ import annotations

import csv
import difflib
import itertools
import math
import tomllib
from collections.abc import Callable, Iterable, Mapping, Sequence
from dataclasses import dataclass, field, fields
from pathlib import Path

from ..roads import ROADS
from .cases import ARCHITECTURES, MANEUVERS, MODES, Case

#: The named inputs of a case that an axis may span, with the table of their choices.
CHOICES: dict[str, Sequence[str]] = {
    "road": list(ROADS),
    "mode": list(MODES),
    "architecture": list(ARCHITECTURES),
    "maneuver": list(MANEUVERS),
}
NUMBERS = ("speed_kmh", "mu", "amplitude_deg", "seed", "duration")
NAMED = tuple(f.name for f in fields(Case) if f.name != "params")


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


def parse_choices(text: str, what: str) -> list[str]:
    """A comma list of ``what``'s choices (case-insensitive), or ``all``."""
    table = CHOICES[what]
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
#: Enumeration parameter (``sbw.architecture=Mechanical``), resolved by :data:`Resolve`.
ParamValue = float | str
#: ``(component.parameter, value) -> number``: an enumeration item name's value, read from
#: the FMU (:func:`sbw4ws_sim.sweep.api.enumeration_resolver`).
Resolve = Callable[[str, ParamValue], float]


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


def numeric(name: str, value: ParamValue, resolve: Resolve | None) -> float:
    """``value`` as the number a case holds: an item name through ``resolve``."""
    if isinstance(value, str):
        if resolve is None:
            raise GridError(f"{name}: {value!r} is not a number")
        return float(resolve(name, value))
    return float(value)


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
    defaults of :class:`Case`; ``params`` spans parameters by structured name."""

    axes: dict[str, list[object]] = field(default_factory=dict)
    params: dict[str, list[ParamValue]] = field(default_factory=dict)

    @classmethod
    def of(cls, spec: Mapping[str, object]) -> Grid:
        """A grid from a mapping such as ``{"speed_kmh": "40:80:10", "mode": "all",
        "vehicle.m": [1400, 1800]}``: strings are parsed as on the command line."""
        grid = cls()
        for name, value in spec.items():
            values = _values(name, value)
            if "." in name:
                grid.params[name] = [v if isinstance(v, str) else float(v) for v in values]  # type: ignore[arg-type]
            elif name in NAMED:
                grid.axes[name] = values
            else:
                raise GridError(f"unknown axis {name!r}; axes: {', '.join(NAMED)} or component.parameter")
        return grid

    def cases(self, resolve: Resolve | None = None) -> list[Case]:
        """Every combination; ``resolve`` turns enumeration item names into numbers."""
        names = list(self.axes)
        params = list(self.params)
        if "mu" in self.axes and "road" not in self.axes:
            fixed: dict[str, object] = {"road": None}
        else:
            fixed = {}
        numbers = {p: [numeric(p, v, resolve) for v in self.params[p]] for p in params}
        combos = itertools.product(*(self.axes[n] for n in names), *(numbers[p] for p in params))
        cases = []
        for combo in combos:
            named = dict(zip(names, combo[: len(names)]))
            try:
                cases.append(Case(**{**fixed, **named}, params=tuple(zip(params, combo[len(names):]))))  # type: ignore[arg-type]
            except (TypeError, ValueError) as error:
                raise GridError(str(error)) from None
        return cases


def _values(name: str, value: object) -> list[object]:
    if isinstance(value, str):
        if name in CHOICES:
            return list(parse_choices(value, name))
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


def read_cases(path: Path, resolve: Resolve | None = None) -> list[Case]:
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
    return [_case(record, f"{path} case {k + 1}", resolve) for k, record in enumerate(records)]


def _case(record: Mapping[str, object], where: str, resolve: Resolve | None = None) -> Case:
    named: dict[str, object] = {}
    params: list[tuple[str, float]] = []
    for name, value in record.items():
        if "." in name:
            text = str(value).strip()
            if resolve is not None and is_name(text):
                params.append((name, numeric(name, text, resolve)))
            else:
                params.append((name, _number(text, f"{where}: {name}")))
        elif name in CHOICES:
            named[name] = parse_choices(str(value), name)[0]
        elif name in NUMBERS:
            named[name] = _number(str(value), f"{where}: {name}")
        else:
            raise GridError(f"{where}: unknown column {name!r}; axes: {', '.join(NAMED)} or component.parameter")
    if "mu" in named and "road" not in named:
        named["road"] = None
    try:
        return Case(**named, params=tuple(params))  # type: ignore[arg-type]
    except ValueError as error:
        raise GridError(f"{where}: {error}") from None
