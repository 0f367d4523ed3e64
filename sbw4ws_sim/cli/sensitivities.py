"""``sbw4ws-sim sensitivities FMU [--of NAME ...] [--wrt NAME ...] [--set NAME=VALUE]
[--input NAME=VALUE]``: the sensitivities of an FMU of ``dist/`` at its start point in
Initialization Mode (:mod:`sbw4ws_sim.analysis.sensitivities`) as a table, a row per known (``wrt``,
by default every Real parameter) and a column per InitialUnknown (``of``, by default all),
below a row of the unknowns' values.

A user's mistake (a name that is not an InitialUnknown or a known) ends with one line and
exit status 2, as do a broken FMU file and a parameter the FMU refuses; an FMU that
refuses a later call exits with status 1.
"""

from __future__ import annotations

import argparse
import sys
from collections.abc import Sequence
from pathlib import Path

from ..analysis.sensitivities import Sensitivities, sensitivities
from .common import Parser, fmu_file, named_number, print_report

PROG = "sbw4ws-sim sensitivities"


def parser() -> argparse.ArgumentParser:
    p = Parser(prog=PROG, description="Print d(InitialUnknowns)/d(parameters) of an FMU at its start point, in Initialization Mode.")
    p.add_argument("fmu", help="an FMU of the dist folder by name (e.g. SteerByWire) or a path to a .fmu")
    p.add_argument("--of", nargs="+", action="extend", metavar="NAME", help="InitialUnknowns (default: all)")
    p.add_argument(
        "--wrt", nargs="+", action="extend", metavar="NAME", help="parameters, inputs or exact-start states (default: every Real parameter)"
    )
    p.add_argument("--set", action="append", type=named_number, default=[], metavar="NAME=VALUE", help="a parameter or a state's start")
    p.add_argument("--input", action="append", type=named_number, default=[], metavar="NAME=VALUE", help="an input")
    p.add_argument(
        "--dist", type=Path, default=None, metavar="DIR", help="folder of the FMUs (default: $SBW4WS_DIST, else the checkout's dist/)"
    )
    return p


def table(s: Sensitivities) -> str:
    """A row per known, a column per unknown, headed by the unknowns' values."""
    first = max(len("d(column)/d(row)"), *(len(n) for n in s.wrt))
    widths = [max(12, len(n)) for n in s.of]
    lines = [f"{'d(column)/d(row)':<{first}}" + "".join(f"  {n:>{w}}" for n, w in zip(s.of, widths))]
    lines.append(f"{'value':<{first}}" + "".join(f"  {v:>{w}.5g}" for v, w in zip(s.values, widths)))
    for j, name in enumerate(s.wrt):
        lines.append(f"{name:<{first}}" + "".join(f"  {d:>{w}.5g}" for d, w in zip(s.matrix[:, j], widths)))
    return "\n".join(lines)


def main(argv: Sequence[str] | None = None) -> int:
    a = parser().parse_args(argv)
    return print_report(PROG, lambda: _run(a))


def _run(a: argparse.Namespace) -> str:
    path = fmu_file(a.fmu, a.dist)
    return table(sensitivities(path, of=a.of, wrt=a.wrt, parameters=dict(a.set), inputs=dict(a.input)))


if __name__ == "__main__":
    sys.exit(main())
