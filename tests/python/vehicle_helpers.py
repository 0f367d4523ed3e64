"""Compatibility name for the tests: the Vehicle4WS helpers live in :mod:`sbw4ws_sim.vehicle`."""

from sbw4ws_sim.vehicle import *  # noqa: F403
from sbw4ws_sim.vehicle import REPO_ROOT, VEHICLE_FMU, WHEELS  # noqa: F401
