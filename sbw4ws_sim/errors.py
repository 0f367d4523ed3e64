"""The two kinds of failure the package reports.

:class:`InputError` is a mistake in what the user gave (an option, a file, a folder): its
message names the thing and what is wrong with it in one line, and the command line prints
just that line. :class:`SimulationError` is an FMU that refused a call during a run; its
message starts with one summary line, followed by the FMU's own last log lines.
"""

from __future__ import annotations


class InputError(ValueError):
    """A user's mistake: an option, a file or a folder that cannot be used as given."""


class SimulationError(RuntimeError):
    """An FMU refused a call; the message holds the component, the call and its log."""
