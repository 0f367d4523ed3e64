"""The command line of the whole car: ``sbw4ws-sim [options]`` (``python -m sbw4ws_sim``)
runs one scenario in one or all three 4WS modes, writes a CSV per run and one figure per
command, and prints a summary table.

A user's mistake (an option, a file, the output folder, a value an FMU refuses when it is
set or when its initialization ends) ends the command with one line naming it and exit
status 2; a run that did not finish its course is reported as such and gives exit status 3;
an FMU failure later in the run exit status 1; Ctrl-C exit status 130. Nothing is written
unless every run completed: the files are written under temporary names and renamed at the
end, so a folder never shows a partial set that looks complete, and an output folder the
command created is removed again when nothing was written.
"""

from __future__ import annotations

import argparse
import difflib
import importlib
import sys
from collections.abc import Callable, Iterable, Sequence
from dataclasses import replace
from pathlib import Path
from typing import NoReturn

import numpy as np

from .errors import InputError, SimulationError
from .fmus import check_degrees, open_model
from .outputs import OutputFolder
from .results import Result, table
from .roads import ROADS
from .runner import BACKENDS, run, setup
from .scenarios import ARCHITECTURES, MANEUVERS, MODES, Scenario
from .ssv import Parameters, Value, read_ssv

PROG = "sbw4ws-sim"
#: Exit statuses.
EXIT_FAILED, EXIT_USAGE, EXIT_NOT_FINISHED, EXIT_INTERRUPTED = 1, 2, 3, 130


class _Help(argparse.ArgumentDefaultsHelpFormatter):
    """Shows each option's default, unless its help says it or there is none to show."""

    def _get_help_string(self, action: argparse.Action) -> str:
        text = action.help or ""
        if "(default" in text or action.default in (None, False, [], argparse.SUPPRESS):
            return text
        return f"{text} (default: %(default)s)"


class _Parser(argparse.ArgumentParser):
    """An ArgumentParser whose errors are one line."""

    def error(self, message: str) -> NoReturn:
        self.exit(EXIT_USAGE, f"{self.prog}: error: {message} (see --help)\n")


def print_report(prog: str, report: Callable[[], str]) -> int:
    """Prints the text `report` makes and returns 0, or prints its error in one line and
    returns the exit code: EXIT_USAGE for the user's mistake, EXIT_FAILED for a failed run."""
    try:
        text = report()
    except InputError as e:
        print(f"{prog}: error: {e}", file=sys.stderr)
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


def _number(what: str) -> Callable[[str], float]:
    def parse(text: str) -> float:
        try:
            return float(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"{what} must be a number, got {text!r}") from None

    parse.__name__ = what
    return parse


def parse_value(text: str) -> Value:
    """``true``/``false``, an integer, a real number, or else the text itself (for a String
    parameter such as ``vehicle.tyre_file_front``; a Real or Integer parameter refuses it
    when it is set)."""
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


def assignment(text: str) -> tuple[str, str, Value]:
    """``component.parameter=value`` as a (component, parameter, value) override."""
    name, equals, value = text.partition("=")
    component, dot, parameter = name.strip().partition(".")
    if not equals or not dot or not component or not parameter:
        raise argparse.ArgumentTypeError(f"--set needs component.parameter=value, got {text!r}")
    return component, parameter, parse_value(value)


def mu_change(text: str) -> tuple[float, float]:
    """``TIME:MU``."""
    at, colon, mu = text.partition(":")
    try:
        if colon:
            return float(at), float(mu)
    except ValueError:
        pass
    raise argparse.ArgumentTypeError(f"--mu-change needs TIME:MU (e.g. 2.0:0.2), got {text!r}")


def parser(subcommands: Sequence[str] = (), prog: str = PROG) -> argparse.ArgumentParser:
    """The main command's options; ``prog`` is how it was called (``sbw4ws-sim`` or its
    alias ``sbw4ws-sim run``)."""
    defaults = Scenario()
    alias = f"`{prog}` is `{PROG}` without a subcommand. " if prog != PROG else ""
    p = _Parser(
        prog=prog,
        formatter_class=_Help,
        description=f"{alias}Runs the steer-by-wire, four-wheel-steered car: by default the ISO 3888-1 lane change "
        "at 60 km/h on dry asphalt for the 4WS modes FrontOnly, Horiuchi and HoriuchiGuard, through "
        "SbwVehicle.fmu when the FMU folder holds it, else through the five FMUs wired by SbwVehicle.ssd. "
        "Names of manoeuvres, roads, architectures and modes may be written in any letter case.",
        epilog=(f"subcommands: {', '.join(subcommands)} (`{PROG} NAME --help`)" if subcommands and prog == PROG else None),
    )
    add = p.add_argument
    add("--maneuver", type=choice(MANEUVERS, "maneuver"), metavar="NAME", default=defaults.maneuver, help=f"the manoeuvre: {', '.join(MANEUVERS)}")
    add("--speed", type=_number("speed"), metavar="KMH", default=defaults.speed_kmh, help="target and initial speed [km/h]")
    add("--road", type=choice(ROADS, "road"), metavar="NAME", default=defaults.road, help="road of Table 4.3 (see --list-roads); sets the friction of every wheel")
    add("--architecture", type=choice(ARCHITECTURES, "architecture"), metavar="NAME", default=defaults.architecture, help=f"steering: {', '.join(ARCHITECTURES)}")
    add("--mode", type=choice([*MODES, "all"], "mode"), metavar="NAME", default="all", help=f"4WS mode: {', '.join(MODES)}, or all three")
    add("--amplitude", type=_number("amplitude"), metavar="DEG", default=None, help="road-wheel amplitude of the open-loop manoeuvres [deg] (default: the Driver FMU's)")
    add("--duration", type=_number("duration"), metavar="S", default=None, help="simulated time [s] (default: a course manoeuvre runs until its course is done, others 10 s)")
    add("--preview-time", type=_number("preview time"), metavar="S", default=defaults.preview_time, help="the driver's preview time [s]")
    add("--mu-change", type=mu_change, default=None, metavar="TIME:MU", help="switch every wheel's friction to MU at TIME [s] (default: none, the road's friction throughout)")
    add("--set", type=assignment, action="append", default=[], metavar="COMPONENT.PARAM=VALUE", help="any FMU parameter, e.g. vehicle.m=2000 (repeatable; wins over --params and the car's ties; default: none)")
    add("--params", type=Path, default=None, metavar="FILE.ssv", help="FMU parameters from an SSP parameter set (.ssv, names component.param; default: none)")
    add("--dist", type=Path, default=None, metavar="DIR", help="folder of the FMUs (default: $SBW4WS_DIST, else the checkout's dist/)")
    add("--backend", type=choice(BACKENDS, "backend"), metavar="NAME", default="auto", help="composite: SbwVehicle.fmu; fmus: the five FMUs under the Python master; auto: the composite when there is one")
    add("--ssd", type=Path, default=None, metavar="FILE", help="a custom wiring of the five FMUs (.ssd or .ssp; runs on the five-FMU master; default: the one in the FMU folder's SbwVehicle.ssp)")
    add("--out", type=Path, default=Path("out"), metavar="DIR", help="folder for the CSV files and the figure")
    add("--no-plots", action="store_true", help="write the CSV files only, no figure")
    add("--list-roads", action="store_true", help="print the road presets and exit")
    return p


def _overrides(args: argparse.Namespace) -> tuple[tuple[str, str, Value], ...]:
    from_file: Parameters = read_ssv(args.params) if args.params is not None else {}
    pairs = [(c, n, v) for c, group in from_file.items() for n, v in group.items()]
    return tuple(pairs + list(args.set))


def scenarios(args: argparse.Namespace) -> list[Scenario]:
    """The runs the options ask for: one per 4WS mode."""
    base = Scenario(
        maneuver=args.maneuver,
        speed_kmh=args.speed,
        road=args.road,
        architecture=args.architecture,
        amplitude_deg=args.amplitude,
        duration=args.duration,
        mu_change=args.mu_change,
        preview_time=args.preview_time,
        overrides=_overrides(args),
    )
    modes = list(MODES) if args.mode == "all" else [args.mode]
    runs = [replace(base, mode=m) for m in modes]
    for s in runs:
        s.check()
    return runs


def figure_name(runs: list[Scenario]) -> str:
    """One name per command: the scenario without the mode when several modes run."""
    s = runs[0]
    mode = f"_{s.mode}" if len(runs) == 1 else ""
    return f"{s.maneuver}_{s.speed_kmh:g}kmh_{s.road}_{s.architecture}{mode}.png"


def _car_lines(result: Result) -> list[str]:
    """The explicit parameters, and every tie they override or move."""
    explicit = {f"{c}.{n}" for c, n, _ in result.scenario.overrides}
    lines = [f"set: {c}.{n} = {v}" for c, n, v in result.scenario.overrides]
    for tied in result.ties:
        if tied.overridden or explicit & set(tied.tie.sources):
            lines.append(f"car: {tied.describe()}")
    return lines


def _run_all(args: argparse.Namespace) -> int:
    runs = scenarios(args)
    where = setup(args.dist, args.backend, args.ssd)
    if args.amplitude is not None:  # an option in degrees, checked in degrees
        check_degrees(args.amplitude, open_model(where.dist / "Driver.fmu", "Driver"), "amplitude", "--amplitude")
    out = OutputFolder(args.out)
    results: list[Result] = []
    with out:
        for scenario in runs:
            print(f"running {scenario.label} ({where.label})", file=sys.stderr)
            result = run(scenario, where, progress=True)
            out.stage_csv(result, f"{scenario.label}.csv")
            results.append(result)
        if not args.no_plots:
            from .plots import plot_runs

            out.stage(figure_name(runs), lambda path: plot_runs(results, path))
        out.commit()
    for line in _car_lines(results[0]):
        print(line)
    print(table(results))
    unfinished = [r for r in results if not r.finished]
    for r in unfinished:
        print(f"{r.scenario.mode}: {r.note}")
    for i, r in enumerate(results):
        twin = next((o for o in results[:i] if np.array_equal(o.data, r.data)), None)
        if twin is not None:
            print(f"{r.scenario.mode} coincides with {twin.scenario.mode}: every recorded signal is equal")
    print(f"\nwritten to {args.out}/:")
    for name in out.committed:
        print(f"  {name}")
    if unfinished:
        print(f"{PROG}: {len(unfinished)} of {len(results)} runs did not finish the course (a longer --duration or a higher --speed?)", file=sys.stderr)
        return EXIT_NOT_FINISHED
    return 0


def main(argv: Sequence[str] | None = None, subcommands: Sequence[str] = (), prog: str = PROG) -> int:
    args = parser(subcommands, prog).parse_args(argv)
    if args.list_roads:
        for r in ROADS.values():
            print(f"{r.name:<24} mu {r.mu_low:.2f}-{r.mu_high:.2f} (uses {r.mu:.3f})  {r.description}")
        return 0
    try:
        return _run_all(args)
    except InputError as error:
        print(f"{PROG}: error: {error}", file=sys.stderr)
        return EXIT_USAGE
    except SimulationError as error:
        lines = str(error).splitlines() or [""]
        cause = f" ({lines[-1].strip()})" if len(lines) > 1 else ""
        print(f"{PROG}: simulation failed: {lines[0].rstrip('.')}{cause}", file=sys.stderr)
        return EXIT_FAILED
    except KeyboardInterrupt:
        print(f"\n{PROG}: interrupted; no results written", file=sys.stderr)
        return EXIT_INTERRUPTED


def dispatch(subcommands: dict[str, str], argv: Sequence[str]) -> int:
    """``argv[0]`` names a subcommand of ``subcommands`` (name -> module with
    ``main(argv)``): run it with the rest; anything else runs :func:`main`."""
    if argv and argv[0] in subcommands and subcommands[argv[0]] != __name__:
        module = importlib.import_module(subcommands[argv[0]])
        return int(module.main(list(argv[1:])) or 0)
    if argv and argv[0] in subcommands:  # an alias of the main command, e.g. `run`
        return main(list(argv[1:]), list(subcommands), prog=f"{PROG} {argv[0]}")
    return main(list(argv), list(subcommands))
