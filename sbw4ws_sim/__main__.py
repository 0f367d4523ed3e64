"""``sbw4ws-sim`` and ``python -m sbw4ws_sim``: without a subcommand the main job (the
whole car through a manoeuvre, :mod:`sbw4ws_sim.cli`); ``sbw4ws-sim NAME ...`` runs the
subcommand ``NAME`` (``run`` is the main job by name).

Output into a closed pipe (``sbw4ws-sim --list-roads | head -1``) ends the command quietly
with :data:`EXIT_BROKEN_PIPE`, as a command killed by SIGPIPE, never with a traceback."""

from __future__ import annotations

import os
import sys
from collections.abc import Sequence

from .cli import dispatch

#: Subcommands: name -> module whose ``main(argv)`` runs it with the remaining arguments.
SUBCOMMANDS: dict[str, str] = {
    "run": "sbw4ws_sim.cli",
    "sweep": "sbw4ws_sim.sweep.cli",
    "linearize": "sbw4ws_sim.linearize_cli",
    "sensitivities": "sbw4ws_sim.sensitivities_cli",
}
#: Exit status after the reader of the output went away (128 + SIGPIPE, as a shell reports it).
EXIT_BROKEN_PIPE = 141


def _silence_stdout() -> None:
    """Points stdout at /dev/null, so that the interpreter's last flush at exit does not
    fail again on the closed pipe."""
    try:
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, sys.stdout.fileno())
        os.close(devnull)
    except (OSError, ValueError):
        pass


def main(argv: Sequence[str] | None = None) -> int:
    try:
        try:
            return dispatch(SUBCOMMANDS, sys.argv[1:] if argv is None else argv)
        finally:  # also after --help's SystemExit: what is buffered must reach the pipe now
            sys.stdout.flush()
    except BrokenPipeError:
        _silence_stdout()
        return EXIT_BROKEN_PIPE


if __name__ == "__main__":
    sys.exit(main())
