"""Compatibility name for the tests: the importer lives in :mod:`sbw4ws_sim.importer`."""

from sbw4ws_sim.importer import *  # noqa: F403
from sbw4ws_sim.importer import _ENVIRONMENTS, _ROUTES, UNROUTED, Importer, Instance, LogRecord, make_callbacks  # noqa: F401
