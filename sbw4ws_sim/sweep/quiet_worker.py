"""Dask preload for the worker processes of a local sweep: they ignore SIGINT, so that
Ctrl-C in the terminal (sent to the whole process group) stops the sweep once, in the
process that owns the results, instead of printing a traceback from every worker; and a
worker that closes frees its case runners and removes the FMU folders they unpacked."""

from __future__ import annotations

import signal


def dask_setup(worker: object) -> None:
    signal.signal(signal.SIGINT, signal.SIG_IGN)


def dask_teardown(worker: object) -> None:
    from .worker import close_all_runners

    close_all_runners()
