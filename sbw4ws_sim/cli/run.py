"""The command line of the whole car: ``sbw4ws-sim [options]`` (``python -m sbw4ws_sim``)
runs one scenario in one or all three 4WS modes, writes a CSV per run and one figure per
command, and prints a summary table.

A user's mistake (an option, a file, the output folder, an option that a ``--set`` or
``--params`` value contradicts, a value an FMU refuses when it is set or when its
initialization ends) ends the command with one line naming it and exit status 2; a run that
missed a gate of the course gives exit status 4, one that did not finish its course exit
status 3 (each reported in a line of its own); an FMU failure later in the run exit status 1;
Ctrl-C exit status 130. The table, the file names and the figure name what ran: a parameter
given by ``--set`` or ``--params`` decides what an option left at its default would have
(``fourws.mode`` in the file runs that mode only). Nothing is written unless every run
completed: the files are written under temporary names and renamed at the end, so a folder
never shows a partial set that looks complete, and an output folder the command created is
removed again when nothing was written.
"""

from __future__ import annotations

import argparse
import math
import sys
from collections.abc import Callable, Sequence
from dataclasses import replace
from pathlib import Path

from ..car.course import STANDARDS
from ..car.results import Result, table, twins
from ..car.roads import ROADS, road
from ..car.runner import BACKENDS, Car, setup
from ..car.scenarios import FRICTION, Scenario
from ..errors import InputError, SimulationError
from ..fmu.enumerations import ARCHITECTURE, MANEUVER, MODE, Enumerations, default_names, listing
from ..fmu.model import check_degrees, open_model
from ..ssp.ssv import Value, read_ssv
from .common import (
    EXIT_FAILED,
    EXIT_INTERRUPTED,
    EXIT_MISSED_GATE,
    EXIT_NOT_FINISHED,
    EXIT_USAGE,
    PROG,
    HelpFormatter,
    Parser,
    choice,
    numeric,
    parse_value,
    print_error,
)
from .outputs import OutputFolder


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


def enum_choice(parameter: str, what: str, extra: Sequence[str] = ()) -> Callable[[str], str]:
    """An argparse type for an item of the FMUs' enumeration ``parameter``, checked against
    the FMUs found by default (the run checks it again against its own ``--dist``)."""
    names = default_names(parameter)
    if not names:
        return str
    return choice([*names, *extra], what)


def parser(subcommands: Sequence[str] = (), prog: str = PROG) -> argparse.ArgumentParser:
    """The main command's options; ``prog`` is how it was called (``sbw4ws-sim`` or its
    alias ``sbw4ws-sim run``)."""
    defaults = Scenario()
    alias = f"`{prog}` is `{PROG}` without a subcommand. " if prog != PROG else ""
    p = Parser(
        prog=prog,
        formatter_class=HelpFormatter,
        description=f"{alias}Runs the steer-by-wire, four-wheel-steered car: by default the ISO 3888-1 lane change "
        "at 60 km/h on dry asphalt for the 4WS modes FrontOnly, Horiuchi and HoriuchiGuard, through "
        "SbwVehicle.fmu when the FMU folder holds it, else through the five FMUs wired by SbwVehicle.ssd. "
        "Names of manoeuvres, roads, architectures and modes may be written in any letter case. "
        "A --set or --params value that an option given here contradicts is refused; one for an option "
        "left at its default decides what runs, and the table and the files say so.",
        epilog=(f"subcommands: {', '.join(subcommands)} (`{PROG} NAME --help`)" if subcommands and prog == PROG else None),
    )
    add = p.add_argument
    add("--maneuver", type=enum_choice(MANEUVER, "maneuver"), metavar="NAME", default=None, help=f"the manoeuvre: {listing(MANEUVER)} (default: {defaults.maneuver})")
    add("--speed", type=numeric("speed"), metavar="KMH", default=None, help=f"target and initial speed [km/h] (default: {defaults.speed_kmh:g})")
    add("--road", type=choice(ROADS, "road"), metavar="NAME", default=None, help=f"road of Table 4.3 (see --list-roads); sets the friction of every wheel (default: {defaults.road})")
    add("--architecture", type=enum_choice(ARCHITECTURE, "architecture"), metavar="NAME", default=None, help=f"steering: {listing(ARCHITECTURE)} (default: {defaults.architecture})")
    add("--mode", type=enum_choice(MODE, "mode", ["all"]), metavar="NAME", default=None, help=f"4WS mode: {listing(MODE)}, or all of them (default: all)")
    add("--amplitude", type=numeric("amplitude"), metavar="DEG", default=None, help="road-wheel amplitude of the open-loop manoeuvres [deg] (default: the Driver FMU's)")
    add("--duration", type=numeric("duration"), metavar="S", default=None, help="simulated time [s] (default: a course manoeuvre runs until its course is done, others 10 s)")
    add("--preview-time", type=numeric("preview time"), metavar="S", default=None, help=f"the driver's preview time [s] (default: {defaults.preview_time:g})")
    add("--mu-change", type=mu_change, default=None, metavar="TIME:MU", help="switch every wheel's friction to MU at TIME [s] (default: none, the road's friction throughout)")
    add("--set", type=assignment, action="append", default=[], metavar="COMPONENT.PARAM=VALUE", help="any FMU parameter, e.g. vehicle.m=2000 (repeatable; wins over --params and the car's ties; a tied parameter set to 0 follows its tie; default: none)")
    add("--params", type=Path, default=None, metavar="FILE.ssv", help="FMU parameters from an SSP parameter set (.ssv, names component.param; default: none)")
    add("--dist", type=Path, default=None, metavar="DIR", help="folder of the FMUs (default: $SBW4WS_DIST, else the checkout's dist/)")
    add("--backend", type=choice(BACKENDS, "backend"), metavar="NAME", default="auto", help="composite: SbwVehicle.fmu; fmus: the five FMUs under the Python master; auto: the composite when there is one")
    add("--ssd", type=Path, default=None, metavar="FILE", help="a custom wiring of the five FMUs (.ssd or .ssp; runs on the five-FMU master; default: the one in the FMU folder's SbwVehicle.ssp)")
    add("--out", type=Path, default=Path("out"), metavar="DIR", help="folder for the CSV files and the figure")
    add("--no-plots", action="store_true", help="write the CSV files only, no figure")
    add("--list-roads", action="store_true", help="print the road presets and exit")
    return p


#: ``component.parameter`` -> (value, where it was given: ``--set`` or the file)
Given = dict[str, tuple[Value, str]]


def _given(args: argparse.Namespace) -> Given:
    """Every parameter of ``--params`` and ``--set``, the later winning, with its origin."""
    given: Given = {}
    if args.params is not None:
        for c, group in read_ssv(args.params).items():
            for n, v in group.items():
                given[f"{c}.{n}"] = (v, str(args.params))
    for c, n, v in args.set:
        given[f"{c}.{n}"] = (v, "--set")
    return given


def _enum(enums: Enumerations, parameter: str, value: Value) -> int:
    if isinstance(value, str):
        return enums.value(parameter, value)
    return int(value)


def _valid(enums: Enumerations, parameter: str, value: Value) -> bool:
    """Whether ``value`` is an item of ``parameter`` (one that is not is the FMU's to refuse)."""
    try:
        return enums.name(parameter, _enum(enums, parameter, value)) != ""
    except (InputError, ValueError):
        return False


def _refuse(option: str, name: str, value: Value, origin: str, unit: str = "") -> None:
    shown = f"{value:g}" if isinstance(value, float) else str(value)
    raise InputError(f"{option} contradicts {name} = {shown}{unit} from {origin}: give one of the two")


def _check_conflicts(args: argparse.Namespace, given: Given, enums: Enumerations) -> None:
    """An InputError for an option given on the command line that a parameter of ``--set``
    or ``--params`` contradicts (the run would use the parameter, not the option)."""
    if args.speed is not None:
        for name in ("driver.v_target", "vehicle.vx0"):
            if name in given and not isinstance(given[name][0], str):
                speed = float(given[name][0])
                if not math.isclose(3.6 * speed, args.speed, rel_tol=1e-9):
                    _refuse(f"--speed {args.speed:g}", name, speed, given[name][1], f" m/s ({3.6 * speed:g} km/h)")
    for option, text, parameter in (("--maneuver", args.maneuver, MANEUVER), ("--architecture", args.architecture, ARCHITECTURE),
                                    ("--mode", args.mode, MODE)):
        if text is not None and parameter in given and _valid(enums, parameter, given[parameter][0]):
            value, origin = given[parameter]
            if text.casefold() == "all" or enums.value(parameter, text) != _enum(enums, parameter, value):
                _refuse(f"{option} {text}", parameter, value, origin)
    if args.road is not None:
        for name in FRICTION:
            if name in given and given[name][0] != road(args.road).mu:
                _refuse(f"--road {args.road} (mu {road(args.road).mu:g})", name, given[name][0], given[name][1])
    for option, number, name, scale in (("--preview-time", args.preview_time, "driver.preview_time", 1.0),
                                        ("--amplitude", args.amplitude, "driver.amplitude", math.radians(1.0))):
        if number is not None and name in given and not isinstance(given[name][0], str):
            if not math.isclose(float(given[name][0]), number * scale, rel_tol=1e-9):
                _refuse(f"{option} {number:g}", name, given[name][0], given[name][1])


def scenarios(args: argparse.Namespace, enums: Enumerations) -> list[Scenario]:
    """The runs the options ask for: one per 4WS mode (only the one ``fourws.mode`` names
    when a parameter gives it)."""
    given = _given(args)
    _check_conflicts(args, given, enums)
    defaults = Scenario()
    base = Scenario(
        maneuver=enums.canonical(MANEUVER, args.maneuver, "maneuver") if args.maneuver else defaults.maneuver,
        speed_kmh=args.speed if args.speed is not None else defaults.speed_kmh,
        road=args.road or defaults.road,
        architecture=enums.canonical(ARCHITECTURE, args.architecture, "architecture") if args.architecture else defaults.architecture,
        amplitude_deg=args.amplitude,
        duration=args.duration,
        mu_change=args.mu_change,
        preview_time=args.preview_time if args.preview_time is not None else defaults.preview_time,
        overrides=tuple((*name.split(".", 1), value) for name, (value, _) in given.items()),  # type: ignore[misc]
    )
    if MODE in given and _valid(enums, MODE, given[MODE][0]):
        modes = [enums.name(MODE, _enum(enums, MODE, given[MODE][0]))]
    elif args.mode is None or args.mode.casefold() == "all":
        modes = enums.names(MODE)
    else:
        modes = [enums.canonical(MODE, args.mode, "mode")]
    return [replace(base, mode=m) for m in modes]


def figure_name(runs: list[Scenario]) -> str:
    """One name per command: the scenario without the mode when several modes run."""
    s = runs[0]
    mode = f"_{s.mode}" if len(runs) == 1 else ""
    return f"{s.label.rsplit('_', 1)[0]}{mode}.png"


def _car_lines(result: Result) -> list[str]:
    """The explicit parameters, and every tie they give, override or move."""
    explicit = {f"{c}.{n}" for c, n, _ in result.scenario.overrides}
    lines = [f"set: {c}.{n} = {v}" for c, n, v in result.scenario.overrides]
    for tied in result.ties:
        if tied.overridden or tied.given is not None or explicit & set(tied.tie.sources):
            lines.append(f"car: {tied.describe()}")
    return lines


def _run_into(car: Car, runs: list[Scenario], out: OutputFolder, results: list[Result], no_plots: bool) -> None:
    """Runs ``runs`` on ``car`` into ``results``, stages their files in ``out`` and commits
    them once every run completed."""
    for scenario in runs:
        print(f"running {scenario.label} ({car.where.label})", file=sys.stderr)
        result = car.run(scenario, progress=True)
        out.stage_csv(result, f"{result.scenario.label}.csv")
        results.append(result)
    if not no_plots:
        from ..car.plots import plot_runs

        out.stage(figure_name([r.scenario for r in results]), lambda path: plot_runs(results, path))
    out.commit()


def _run_all(args: argparse.Namespace) -> int:
    where = setup(args.dist, args.backend, args.ssd)
    if args.amplitude is not None:  # an option in degrees, checked in degrees
        check_degrees(args.amplitude, open_model(where.dist / "Driver.fmu", "Driver"), "amplitude", "--amplitude")
    results: list[Result] = []
    with Car(where) as car:
        runs = [car.as_run(s) for s in scenarios(args, car.enums)]
        out = OutputFolder(args.out)
        with out:
            _run_into(car, runs, out, results, args.no_plots)
    for line in _car_lines(results[0]):
        print(line)
    print(table(results))
    unfinished = [r for r in results if not r.finished]
    for r in unfinished:
        print(f"{r.scenario.mode}: {r.note}")
    missed = [r for r in results if r.metrics.gate_missed]
    for r in missed:
        print(f"{r.scenario.mode}: missed the gate of section {r.metrics.gate_missed}: the body was never between its cones "
              f"while the car was in it ({STANDARDS.get(r.scenario.maneuver, 'the standard')}: a failed run)")
    for i, j in twins(results).items():
        print(f"{results[i].scenario.mode} coincides with {results[j].scenario.mode}: every recorded signal is equal")
    print(f"\nwritten to {args.out}/:")
    for name in out.committed:
        print(f"  {name}")
    if missed:
        print(f"{PROG}: {len(missed)} of {len(results)} runs missed a gate of the course", file=sys.stderr)
        return EXIT_MISSED_GATE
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
        print_error(PROG, error)
        return EXIT_USAGE
    except SimulationError as error:
        lines = str(error).splitlines() or [""]
        cause = f" ({lines[-1].strip()})" if len(lines) > 1 else ""
        print(f"{PROG}: simulation failed: {lines[0].rstrip('.')}{cause}", file=sys.stderr)
        return EXIT_FAILED
    except KeyboardInterrupt:
        print(f"\n{PROG}: interrupted; no results written", file=sys.stderr)
        return EXIT_INTERRUPTED
