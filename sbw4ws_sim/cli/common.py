"""What the commands of ``sbw4ws-sim`` share (the main command ``run``, ``sweep``,
``linearize``, ``sensitivities``): the exit statuses, the one-line error, the argparse
parser and types, the FMU argument, and the quiet end in a closed pipe.

A command module imports these names from here, never another command's private ones."""

from __future__ import annotations

import argparse
import difflib
import os
import sys
from collections.abc import Callable, Iterable
from pathlib import Path
from typing import NoReturn

from ..errors import InputError, SimulationError
from ..fmu.model import open_model
from ..paths import dist_dir
from ..ssp.ssv import Value

#: The command's name, which starts its error lines.
PROG = "sbw4ws-sim"

#: Exit statuses: a run or an FMU failed; the user's mistake (an option, a file, a value an
#: FMU refuses); a run did not finish its course; a run missed a gate of the course; Ctrl-C;
#: the reader of the output went away (128 + SIGPIPE, as a shell reports it).
EXIT_FAILED, EXIT_USAGE, EXIT_NOT_FINISHED, EXIT_MISSED_GATE = 1, 2, 3, 4
EXIT_INTERRUPTED, EXIT_BROKEN_PIPE = 130, 141


def print_error(prog: str, error: object) -> None:
    """The one line of a user's mistake on stderr: ``PROG: error: MESSAGE``."""
    print(f"{prog}: error: {error}", file=sys.stderr)


class HelpFormatter(argparse.ArgumentDefaultsHelpFormatter):
    """Shows each option's default, unless its help says it or there is none to show."""

    def _get_help_string(self, action: argparse.Action) -> str:
        text = action.help or ""
        if "(default" in text or action.default in (None, False, [], argparse.SUPPRESS):
            return text
        return f"{text} (default: %(default)s)"


class Parser(argparse.ArgumentParser):
    """An ArgumentParser whose errors are one line and exit status :data:`EXIT_USAGE`."""

    def error(self, message: str) -> NoReturn:
        self.exit(EXIT_USAGE, f"{self.prog}: error: {message} (see --help)\n")


def print_report(prog: str, report: Callable[[], str]) -> int:
    """Prints the text `report` makes and returns 0, or prints its error in one line and
    returns the exit status: EXIT_USAGE for the user's mistake, EXIT_FAILED for a failed run."""
    try:
        text = report()
    except InputError as e:
        print_error(prog, e)
        return EXIT_USAGE
    except SimulationError as e:
        print(f"{prog}: {e}", file=sys.stderr)
        return EXIT_FAILED
    print(text)
    return 0


def choice(names: Iterable[str], what: str) -> Callable[[str], str]:
    """An argparse type: one of ``names``, in any letter case, with a "did you mean"."""
    options = list(names)

    def parse(text: str) -> str:
        for name in options:
            if name.casefold() == text.casefold():
                return name
        folded = {n.casefold(): n for n in options}
        near = difflib.get_close_matches(text.casefold(), list(folded), n=1, cutoff=0.4)
        hint = f"; did you mean {folded[near[0]]!r}?" if near else ""
        raise argparse.ArgumentTypeError(f"unknown {what} {text!r}{hint} (choices: {', '.join(options)})")

    parse.__name__ = what
    return parse


def numeric(what: str) -> Callable[[str], float]:
    """An argparse type: a number, or a one-line error naming ``what``."""

    def parse(text: str) -> float:
        try:
            return float(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"{what} must be a number, got {text!r}") from None

    parse.__name__ = what
    return parse


def parse_value(text: str) -> Value:
    """``true``/``false``, an integer, a real number, or else the text itself (for a String
    parameter such as ``vehicle.tyre_file_front``, or an enumeration's item by name; a Real
    or Integer parameter refuses it when it is set)."""
    lowered = text.strip().casefold()
    if lowered in ("true", "false"):
        return lowered == "true"
    try:
        return int(text)
    except ValueError:
        pass
    try:
        return float(text)
    except ValueError:
        return text


def named_number(text: str) -> tuple[str, float]:
    """An argparse type: ``NAME=NUMBER``."""
    name, equals, value = text.partition("=")
    try:
        if not equals or not name.strip():
            raise ValueError
        return name.strip(), float(value)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected NAME=NUMBER, got {text!r}") from None


def fmu_file(name: str, dist: Path | None, interface: str = "ModelExchange") -> Path:
    """The FMU a command's argument gives: a path to a ``.fmu``, or a name of the FMUs'
    folder (``--dist``), checked: a complete archive whose library for ``interface`` loads
    (:func:`sbw4ws_sim.fmu.model.open_model`)."""
    path = Path(name)
    if path.suffix == ".fmu":
        if not path.is_file():
            raise InputError(f"{path}: no such FMU file")
    else:
        path = dist_dir(dist) / f"{name}.fmu"
        if not path.is_file():
            raise InputError(f"no FMU named {name!r} in {path.parent}")
    open_model(path, interface=interface)
    return path


def _silence_stdout() -> None:
    """Points stdout at /dev/null, so that the interpreter's last flush at exit does not
    fail again on the closed pipe."""
    try:
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, sys.stdout.fileno())
        os.close(devnull)
    except (OSError, ValueError):
        pass


def quiet_in_closed_pipe(command: Callable[[], int]) -> int:
    """Runs ``command`` and returns its exit status; output into a closed pipe
    (``sbw4ws-sim --list-roads | head -1``) ends it quietly with :data:`EXIT_BROKEN_PIPE`,
    as a command killed by SIGPIPE, never with a traceback."""
    try:
        try:
            return command()
        finally:  # also after --help's SystemExit: what is buffered must reach the pipe now
            sys.stdout.flush()
    except BrokenPipeError:
        _silence_stdout()
        return EXIT_BROKEN_PIPE
