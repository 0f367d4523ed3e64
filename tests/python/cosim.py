"""Compatibility name for the tests and examples written against ``tests/python/cosim.py``:
the coupling lives in :mod:`sbw4ws_sim.cosim` (one master for the package)."""

from sbw4ws_sim.cosim import *  # noqa: F403
from sbw4ws_sim.cosim import CoSim, External, Stage, Trace, open_stage, set_value, sine_with_dwell, variable_types  # noqa: F401
