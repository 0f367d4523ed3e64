"""Dask preload for the worker processes of a local sweep: they ignore SIGINT, so that
Ctrl-C in the terminal (sent to the whole process group) stops the sweep once, in the
process that owns the results, instead of printing a traceback from every worker."""

from __future__ import annotations

import signal


def dask_setup(worker: object) -> None:
    signal.signal(signal.SIGINT, signal.SIG_IGN)
