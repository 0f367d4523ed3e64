"""sbw4ws_sim: the project's Python master for the steer-by-wire, four-wheel-steered car.

It reads the system's wiring from ``modelDescription/SbwVehicle.ssd`` (the single place where
the connections are written), instantiates the five FMUs of ``dist/`` with fmpy, steps them
at a fixed macro step in a documented order, records every connected signal and writes CSV.

    from sbw4ws_sim import Scenario, run
    result = run(Scenario(maneuver="DoubleLaneChange", speed_kmh=60, road="dry_asphalt"))
"""

from .roads import ROADS, Road
from .ssd import Connection, SystemDescription, read_ssd

__all__ = ["ROADS", "Road", "Connection", "SystemDescription", "read_ssd"]
