"""Reads the system structure (SSP 1.0 ``SystemStructureDescription``): the components with
the FMU each comes from, and the connections between their connectors."""

from __future__ import annotations

import xml.etree.ElementTree as ElementTree
from dataclasses import dataclass
from pathlib import Path

NAMESPACES = {
    "ssd": "http://ssp-standard.org/SSP1/SystemStructureDescription",
    "ssc": "http://ssp-standard.org/SSP1/SystemStructureCommon",
}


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
    """Components (name -> model identifier of its FMU) and connections, in file order."""

    name: str
    components: dict[str, str]
    connectors: dict[str, dict[str, str]]
    connections: list[Connection]
    stop_time: float


def read_ssd(path: Path) -> SystemDescription:
    """Parses ``path``; raises ValueError when a connection names an unknown connector."""
    root = ElementTree.parse(path).getroot()
    system = root.find("ssd:System", NAMESPACES)
    if system is None:
        raise ValueError(f"{path}: no ssd:System")
    components: dict[str, str] = {}
    connectors: dict[str, dict[str, str]] = {}
    for component in system.findall("ssd:Elements/ssd:Component", NAMESPACES):
        name = component.attrib["name"]
        components[name] = Path(component.attrib["source"]).stem
        connectors[name] = {
            c.attrib["name"]: c.attrib["kind"]
            for c in component.findall("ssd:Connectors/ssd:Connector", NAMESPACES)
        }
    connections = [
        Connection(
            c.attrib["startElement"],
            c.attrib["startConnector"],
            c.attrib["endElement"],
            c.attrib["endConnector"],
        )
        for c in system.findall("ssd:Connections/ssd:Connection", NAMESPACES)
    ]
    for c in connections:
        if connectors.get(c.start_element, {}).get(c.start_connector) != "output":
            raise ValueError(f"{path}: {c.start} is not an output connector")
        if connectors.get(c.end_element, {}).get(c.end_connector) != "input":
            raise ValueError(f"{path}: {c.end} is not an input connector")
    experiment = root.find("ssd:DefaultExperiment", NAMESPACES)
    stop = float(experiment.attrib.get("stopTime", "10")) if experiment is not None else 10.0
    return SystemDescription(root.attrib["name"], components, connectors, connections, stop)
