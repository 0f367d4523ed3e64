"""sbw4ws_sim: the Python side of the steer-by-wire, four-wheel-steered car.

It runs the whole car through ``SbwVehicle.fmu`` (one FMU) or through the five FMUs wired
by ``SbwVehicle.ssd`` (:class:`~sbw4ws_sim.master.Master`, a Gauss–Seidel master in the
signal-flow order), with one car definition (the ties of ``SbwVehicle.ties``), and gives
the same :class:`~sbw4ws_sim.results.Result` either way::

    from sbw4ws_sim import Scenario, run
    result = run(Scenario(maneuver="DoubleLaneChange", speed_kmh=60, road="dry_asphalt"))
    print(result.summary())

The command line is ``sbw4ws-sim --help`` (or ``python -m sbw4ws_sim --help``).

Linearization from the FMUs' directional derivatives: :mod:`sbw4ws_sim.linearize` (any
Model Exchange FMU), :mod:`sbw4ws_sim.linearize_vehicle` (the car at trimmed operating
points, with :mod:`sbw4ws_sim.bicycle` and :mod:`sbw4ws_sim.horiuchi`).
"""

from .errors import InputError, SimulationError
from .results import Result
from .roads import ROADS, Road
from .runner import Setup, run, setup
from .scenarios import Scenario
from .ssd import Connection, SystemDescription, read_ssd

__all__ = [
    "ROADS", "Road", "Connection", "SystemDescription", "read_ssd", "Scenario", "Result", "run", "setup",
    "Setup", "InputError", "SimulationError",
]  # fmt: skip
