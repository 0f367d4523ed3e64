"""Reads the system structure (SSP 1.0 ``SystemStructureDescription``, section 5 of the SSP
standard): the components with the FMU each comes from, the connections between their
connectors and the system's parameter bindings. It reads a ``.ssd`` file or the
``SystemStructure.ssd`` inside an ``.ssp`` archive.

Every defect of the file (not XML, truncated, empty, a component without ``source``, a
connection to an unknown connector) is an :class:`InputError` naming the file and the
defect.
"""

from __future__ import annotations

import xml.etree.ElementTree as ElementTree
import zipfile
from dataclasses import dataclass, field
from pathlib import Path

from ..errors import InputError
from .xmldoc import document_root

NAMESPACES = {
    "ssd": "http://ssp-standard.org/SSP1/SystemStructureDescription",
    "ssc": "http://ssp-standard.org/SSP1/SystemStructureCommon",
}
#: The SSD's name inside an SSP (SSP 1.0 section 4).
SSD_IN_SSP = "SystemStructure.ssd"


@dataclass(frozen=True)
class Connection:
    """``start_element.start_connector`` drives ``end_element.end_connector``."""

    start_element: str
    start_connector: str
    end_element: str
    end_connector: str

    @property
    def start(self) -> str:
        return f"{self.start_element}.{self.start_connector}"

    @property
    def end(self) -> str:
        return f"{self.end_element}.{self.end_connector}"


@dataclass(frozen=True)
class SystemDescription:
    """Components (name -> model identifier of its FMU) and connections, in file order;
    ``parameter_sources`` are the ``.ssv`` files the system's parameter bindings name."""

    name: str
    components: dict[str, str]
    connectors: dict[str, dict[str, str]]
    connections: list[Connection]
    stop_time: float
    parameter_sources: list[str] = field(default_factory=list)


def ssd_text(path: Path) -> bytes:
    """The SSD's bytes from ``path`` (an ``.ssd`` file or an ``.ssp`` archive)."""
    try:
        if zipfile.is_zipfile(path):
            with zipfile.ZipFile(path) as archive:
                return archive.read(SSD_IN_SSP)
        return path.read_bytes()
    except KeyError:
        raise InputError(f"{path}: the archive holds no {SSD_IN_SSP}") from None
    except (OSError, zipfile.BadZipFile) as error:
        raise InputError(f"{path}: cannot read the system description ({error})") from None


def _attribute(element: ElementTree.Element, name: str, path: Path, what: str) -> str:
    value = element.attrib.get(name)
    if not value:
        raise InputError(f"{path}: {what} has no {name!r} attribute")
    return value


def read_ssd(path: Path) -> SystemDescription:
    """Parses ``path``; an InputError names the first defect found."""
    root = document_root(ssd_text(path), str(path), "system description",
                         f"{{{NAMESPACES['ssd']}}}SystemStructureDescription", "ssd:SystemStructureDescription")
    system = root.find("ssd:System", NAMESPACES)
    if system is None:
        raise InputError(f"{path}: no ssd:System")
    components: dict[str, str] = {}
    connectors: dict[str, dict[str, str]] = {}
    for component in system.findall("ssd:Elements/ssd:Component", NAMESPACES):
        name = _attribute(component, "name", path, "a component")
        source = _attribute(component, "source", path, f"component {name!r}")
        if name in components:
            raise InputError(f"{path}: component {name!r} is declared twice")
        components[name] = Path(source).stem
        connectors[name] = {
            _attribute(c, "name", path, f"a connector of {name!r}"): _attribute(c, "kind", path, f"a connector of {name!r}")
            for c in component.findall("ssd:Connectors/ssd:Connector", NAMESPACES)
        }
    if not components:
        raise InputError(f"{path}: the system has no components")
    connections = [
        Connection(*(_attribute(c, a, path, "a connection") for a in ("startElement", "startConnector", "endElement", "endConnector")))
        for c in system.findall("ssd:Connections/ssd:Connection", NAMESPACES)
    ]
    for c in connections:
        if connectors.get(c.start_element, {}).get(c.start_connector) != "output":
            raise InputError(f"{path}: connection from {c.start}, which is not an output connector")
        if connectors.get(c.end_element, {}).get(c.end_connector) != "input":
            raise InputError(f"{path}: connection to {c.end}, which is not an input connector")
    sources = [
        _attribute(b, "source", path, "a parameter binding")
        for b in system.findall("ssd:ParameterBindings/ssd:ParameterBinding", NAMESPACES)
        if "source" in b.attrib
    ]
    experiment = root.find("ssd:DefaultExperiment", NAMESPACES)
    try:
        stop = float(experiment.attrib.get("stopTime", "10")) if experiment is not None else 10.0
    except ValueError:
        raise InputError(f"{path}: DefaultExperiment stopTime is not a number") from None
    name = root.attrib.get("name", path.stem)
    return SystemDescription(name, components, connectors, connections, stop, sources)
