"""Sweeps of the whole car on Dask: a grid of cases (speed, road, 4WS mode, architecture,
manoeuvre, amplitude, noise seed, any parameter by structured name) run serially, on a
``LocalCluster`` or on a remote Dask scheduler, one row of reduced metrics per case in
``results.parquet``/``results.csv``, resumable, with the limit map and heat maps.

    from sbw4ws_sim import sweep
    result = sweep.run({"speed_kmh": "40:120:10", "road": "all", "mode": "all"}, out="out/limits")

Command line: ``sbw4ws-sim sweep --help`` (``python -m sbw4ws_sim sweep --help``; :mod:`sbw4ws_sim.cli.sweep`).

Its cases are :class:`sbw4ws_sim.car.scenarios.Scenario`, the same type as a single run's, with
the same parameters, stop time and metrics (:mod:`sbw4ws_sim.car.metrics`).
"""

from .api import SweepInterrupted, SweepResult, run
from .axes import Grid, GridError, read_cases

__all__ = ["Grid", "GridError", "SweepInterrupted", "SweepResult", "read_cases", "run"]
