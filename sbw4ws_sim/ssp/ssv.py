"""Parameter sets in the SSP 1.0 ``SystemStructureParameterValues`` format (``.ssv``, SSP
standard section 7): ``<ssv:Parameter name="component.parameter">`` with one typed value
(``ssv:Real``, ``ssv:Integer``, ``ssv:Boolean``).

The same format serves the parameter set shipped in ``dist/SbwVehicle.ssp`` (the default
lane change, bound to the system so that fmpy's SSP runner can apply it) and the command
line's ``--params FILE``.
"""

from __future__ import annotations

import zipfile
from collections.abc import Mapping
from pathlib import Path
from xml.sax.saxutils import escape

from ..errors import InputError
from .xmldoc import document_root

Value = float | int | bool | str
#: ``{component: {parameter: value}}``
Parameters = dict[str, dict[str, Value]]

NAMESPACE = "http://ssp-standard.org/SSP1/SystemStructureParameterValues"
_TAG = f"{{{NAMESPACE}}}"


def _value(kind: str, text: str, where: str) -> Value:
    try:
        if kind == "Real":
            return float(text)
        if kind == "Integer":
            return int(text)
        if kind == "Enumeration":  # SSP: the item's name; its number is accepted too
            return int(text) if text.strip().lstrip("+-").isdigit() else text.strip()
        if kind == "Boolean":
            if text not in ("true", "false", "1", "0"):
                raise ValueError(text)
            return text in ("true", "1")
        if kind == "String":
            return text
    except ValueError:
        raise InputError(f"{where}: {text!r} is not a valid {kind} value") from None
    raise InputError(f"{where}: values of type {kind} are not supported")


def parse_ssv(text: bytes, where: str) -> Parameters:
    """The parameters of an ``.ssv`` document; ``where`` names it in errors."""
    root = document_root(text, where, "parameter set", f"{_TAG}ParameterSet", "ssv:ParameterSet")
    out: Parameters = {}
    for parameter in root.iter(f"{_TAG}Parameter"):
        name = parameter.attrib.get("name", "")
        component, dot, variable = name.partition(".")
        if not dot or not component or not variable:
            raise InputError(f"{where}: parameter name {name!r} is not component.parameter")
        typed = [child for child in parameter if child.tag.startswith(_TAG)]
        if len(typed) != 1 or "value" not in typed[0].attrib:
            raise InputError(f"{where}: parameter {name!r} needs exactly one typed value")
        kind = typed[0].tag[len(_TAG):]
        out.setdefault(component, {})[variable] = _value(kind, typed[0].attrib["value"], f"{where}: {name}")
    return out


def read_ssv(path: Path, member: str | None = None) -> Parameters:
    """Reads ``path`` (or the archive member ``member`` of the SSP ``path``)."""
    where = f"{path}:{member}" if member else str(path)
    try:
        if member is not None:
            with zipfile.ZipFile(path) as archive:
                text = archive.read(member)
        else:
            text = path.read_bytes()
    except (OSError, KeyError, zipfile.BadZipFile) as error:
        raise InputError(f"{where}: cannot read the parameter file ({error})") from None
    return parse_ssv(text, where)


def _typed(value: Value) -> tuple[str, str]:
    if isinstance(value, str):
        return "String", escape(value, {'"': "&quot;"})
    if isinstance(value, bool):
        return "Boolean", "true" if value else "false"
    if isinstance(value, int):
        return "Integer", str(value)
    return "Real", repr(float(value))


def format_ssv(parameters: Mapping[str, Mapping[str, Value]], name: str, description: str) -> str:
    """An ``.ssv`` document of ``parameters`` (components and names in the given order)."""
    lines = [
        '<?xml version="1.0" encoding="UTF-8"?>',
        f"<!-- {description} -->",
        f'<ssv:ParameterSet xmlns:ssv="{NAMESPACE}" version="1.0" name="{name}">',
        "  <ssv:Parameters>",
    ]
    for component, values in parameters.items():
        for variable, value in values.items():
            kind, text = _typed(value)
            lines.append(f'    <ssv:Parameter name="{component}.{variable}"><ssv:{kind} value="{text}"/></ssv:Parameter>')
    lines += ["  </ssv:Parameters>", "</ssv:ParameterSet>", ""]
    return "\n".join(lines)
