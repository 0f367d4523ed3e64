"""``sbw4ws-sim linearize FMU [--set NAME=VALUE] [--input NAME=VALUE] ...``: trims an FMU of
``dist/`` to a steady state, linearizes it from its own directional derivatives
(:mod:`sbw4ws_sim.analysis.linearize`) and prints its modes (eigenvalue, natural frequency, damping,
the states taking part), optionally the matrices.

``sbw4ws-sim linearize vehicle --speed KMH [--ay AY] [--road NAME | --mu MU] [--steering
2WS|Horiuchi]``: the car (Vehicle4WS) trimmed in straight running or a steady turn, at a
speed in km/h as in the other commands, on the main command's road by default (dry asphalt), its modes with the yaw/sideslip
pair marked, beside the bicycle model's (:mod:`sbw4ws_sim.analysis.linearize_vehicle`).

A user's mistake (an infeasible operating point included) ends with one line and exit
status 2, as do a broken FMU file and a parameter the FMU refuses; an FMU that refuses a
later call exits with status 1.
"""

from __future__ import annotations

import argparse
import sys
from collections.abc import Sequence
from pathlib import Path

import numpy as np

from ..analysis.linearize import Linearization, Mode, linearize
from ..analysis.linearize_vehicle import DRIVES, ROAD_INPUTS, STEERINGS, YAW_SIDESLIP, CarLinearization, OperatingPoint, linearize_car
from ..car.roads import ROADS, check_mu
from ..errors import InputError
from .common import Parser, choice, fmu_file, named_number, print_report

PROG = "sbw4ws-sim linearize"
#: the FMU argument that selects the car's operating points
CAR = "vehicle"
#: the car's road by default: the main command's (sbw4ws_sim.car.scenarios.Scenario)
DEFAULT_ROAD = "dry_asphalt"


def parser() -> argparse.ArgumentParser:
    p = Parser(prog=PROG, description="Linearize an FMU at a steady state and print its modes.")
    p.add_argument("fmu", help=f"an FMU of the dist folder by name (e.g. SteerByWire) or a path to a .fmu; {CAR!r}: the car at an operating point")
    p.add_argument("--set", action="append", type=named_number, default=[], metavar="NAME=VALUE", help="a parameter")
    p.add_argument("--input", action="append", type=named_number, default=[], metavar="NAME=VALUE", help="an input")
    p.add_argument("--state", action="append", type=named_number, default=[], metavar="NAME=VALUE", help="a state (the trim's first guess)")
    p.add_argument("--no-trim", action="store_true", help="linearize where the states are, without trimming")
    p.add_argument("--matrices", action="store_true", help="also print A, B, C, D")
    car = p.add_argument_group(f"the car ({CAR})")
    car.add_argument("--speed", type=float, default=None, metavar="KMH", help="forward speed of the operating point [km/h], as in the other commands")
    car.add_argument("--road", type=choice(ROADS, "road"), metavar="NAME", default=DEFAULT_ROAD,
                     help=f"road of Table 4.3 (`sbw4ws-sim --list-roads`): the friction of every wheel (default: {DEFAULT_ROAD}, mu {ROADS[DEFAULT_ROAD].mu:g}, as the main command)")
    car.add_argument("--mu", type=float, default=None, metavar="MU", help="friction of every wheel, instead of --road's")
    car.add_argument("--ay", type=float, default=0.0, metavar="M/S2", help="lateral acceleration (0: straight running; left positive)")
    car.add_argument("--steering", type=choice(STEERINGS, "steering"), default="2WS", help=f"{' or '.join(STEERINGS)} (Horiuchi's law as a state feedback)")
    car.add_argument("--drive", type=choice(DRIVES, "drive"), default="all", help=f"wheels driven: {', '.join(DRIVES)}")
    p.add_argument("--dist", type=Path, default=None, metavar="DIR", help="folder of the FMUs (default: $SBW4WS_DIST, else the checkout's dist/)")
    return p


MODE_HEADER = f"{'eigenvalue [1/s]':>28}  {'f_n [Hz]':>9}  {'damping':>8}  states"


def _mode_line(m: Mode, note: str = "") -> str:
    lam = m.eigenvalue
    return f"{lam.real:>13.5g} {lam.imag:>+12.5g}j  {m.natural_frequency / (2 * np.pi):>9.4g}  {m.damping:>8.4f}  {' '.join(m.states[:3])}{note}"


def _matrices(lin: Linearization) -> list[str]:
    lines = []
    with np.printoptions(precision=6, linewidth=160):
        for name, rows, cols, value in (
            ("A", lin.states, lin.states, lin.A),
            ("B", lin.states, lin.inputs, lin.B),
            ("C", lin.outputs, lin.states, lin.C),
            ("D", lin.outputs, lin.inputs, lin.D),
        ):
            lines.append(f"{name} (rows {', '.join(rows)}; columns {', '.join(cols)}):\n{value}")
    return lines


def report(lin: Linearization, matrices: bool) -> str:
    """The modes as a table, and the matrices if asked."""
    lines = [MODE_HEADER, *(_mode_line(m) for m in lin.modes())]
    if matrices:
        lines += _matrices(lin)
    return "\n".join(lines)


def report_car(car: CarLinearization, matrices: bool) -> str:
    """The trimmed operating point, the modes (the yaw/sideslip ones marked) and the
    bicycle model's eigenvalues."""
    deg = np.degrees
    p = car.point
    lines = [
        f"Vehicle4WS, {p.describe()}",
        f"trim: delta_f {deg(car.delta_f):.4f} deg, delta_r {deg(car.delta_r):.4f} deg, "
        f"torques {' '.join(f'{t:.2f}' for t in car.torques)} N m (fl fr rl rr), "
        f"vy {car.state('vy'):.4f} m/s, yaw rate {car.state('yaw_rate'):.4f} rad/s, roll {deg(car.state('roll')):.3f} deg",
        f"modes of {'A' if car.law is None else 'A + B_r K (Horiuchi)'} without the integrators x, y, psi "
        f"(* = yaw/sideslip, by participation in {' and '.join(YAW_SIDESLIP)}):",
        MODE_HEADER,
    ]
    chosen = {id(m) for m in car.yaw_sideslip}
    lines += [_mode_line(m, "  *" if id(m) in chosen else "") for m in car.modes]
    bicycle = car.bicycle_eigenvalues()
    lines.append(f"bicycle model ({p.steering}): " + ", ".join(f"{z.real:.5g} {z.imag:+.5g}j" for z in bicycle))
    if matrices:
        lines += _matrices(car.plant)
        if car.feedback is not None:
            with np.printoptions(precision=6, linewidth=160):
                lines.append(f"K = d delta_r / d x (columns {', '.join(car.plant.states)}):\n{car.feedback}")
                lines.append(f"A + B_r K (rows and columns {', '.join(car.plant.states)}):\n{car.a}")
    return "\n".join(lines)


def road_inputs(a: argparse.Namespace) -> dict[str, float]:
    """The friction of every wheel: ``--mu``, else the road preset's (``--road``)."""
    mu = ROADS[a.road].mu if a.mu is None else a.mu
    try:
        check_mu(mu, "--mu")
    except ValueError as error:
        raise InputError(str(error)) from None
    return {name: mu for name in ROAD_INPUTS}


def _run(a: argparse.Namespace) -> str:
    if a.fmu.casefold() != CAR:
        given = [o for o, on in (("--speed", a.speed is not None), ("--ay", a.ay != 0.0), ("--road", a.road != DEFAULT_ROAD), ("--mu", a.mu is not None)) if on]
        if given:
            raise InputError(f"{' and '.join(given)}: options of the car ({CAR!r}), not of {a.fmu}")
        lin = linearize(fmu_file(a.fmu, a.dist), parameters=dict(a.set), inputs=dict(a.input), states=dict(a.state), trim=not a.no_trim)
        return report(lin, a.matrices)
    if a.speed is None:
        raise InputError(f"{CAR}: give the operating point's forward speed with --speed KMH")
    if a.state or a.no_trim:
        raise InputError(f"{CAR}: the operating point is trimmed from --speed and --ay; --state and --no-trim do not apply")
    point = OperatingPoint(a.speed / 3.6, a.ay, a.steering, a.drive)
    car = linearize_car(fmu_file("Vehicle4WS", a.dist), point, parameters=dict(a.set), inputs={**road_inputs(a), **dict(a.input)})
    return report_car(car, a.matrices)


def main(argv: Sequence[str] | None = None) -> int:
    a = parser().parse_args(argv)
    return print_report(PROG, lambda: _run(a))


if __name__ == "__main__":
    sys.exit(main())
