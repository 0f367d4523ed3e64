"""``sbw4ws-sim linearize FMU [--set NAME=VALUE] [--input NAME=VALUE] ...``: trims an FMU of
``dist/`` to a steady state, linearizes it from its own directional derivatives
(:mod:`sbw4ws_sim.linearize`) and prints its modes (eigenvalue, natural frequency, damping,
the states taking part), optionally the matrices. A user's mistake ends with one line and
exit status 2; an FMU that refuses a call with exit status 1.
"""

from __future__ import annotations

import argparse
import sys
from collections.abc import Sequence
from pathlib import Path

import numpy as np

from .cli import EXIT_FAILED, EXIT_USAGE, _Parser
from .errors import InputError, SimulationError
from .linearize import Linearization, linearize
from .paths import dist_dir

PROG = "sbw4ws-sim linearize"


def _named_number(text: str) -> tuple[str, float]:
    name, equals, value = text.partition("=")
    try:
        if not equals or not name.strip():
            raise ValueError
        return name.strip(), float(value)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected NAME=NUMBER, got {text!r}") from None


def parser() -> argparse.ArgumentParser:
    p = _Parser(prog=PROG, description="Linearize an FMU at a steady state and print its modes.")
    p.add_argument("fmu", help="an FMU of the dist folder by name (e.g. SteerByWire) or a path to a .fmu")
    p.add_argument("--set", action="append", type=_named_number, default=[], metavar="NAME=VALUE", help="a parameter")
    p.add_argument("--input", action="append", type=_named_number, default=[], metavar="NAME=VALUE", help="an input")
    p.add_argument("--state", action="append", type=_named_number, default=[], metavar="NAME=VALUE", help="a state (the trim's first guess)")
    p.add_argument("--no-trim", action="store_true", help="linearize where the states are, without trimming")
    p.add_argument("--matrices", action="store_true", help="also print A, B, C, D")
    p.add_argument("--dist", type=Path, default=None, metavar="DIR", help="folder of the FMUs (default: $SBW4WS_DIST, else the checkout's dist/)")
    return p


def _fmu_path(name: str, dist: Path | None) -> Path:
    path = Path(name)
    if path.suffix == ".fmu":
        if not path.is_file():
            raise InputError(f"{path}: no such FMU file")
        return path
    candidate = dist_dir(dist) / f"{name}.fmu"
    if not candidate.is_file():
        raise InputError(f"no FMU named {name!r} in {candidate.parent}")
    return candidate


def report(lin: Linearization, matrices: bool) -> str:
    """The modes as a table, and the matrices if asked."""
    lines = [f"{'eigenvalue [1/s]':>28}  {'f_n [Hz]':>9}  {'damping':>8}  states"]
    for m in lin.modes():
        lam = m.eigenvalue
        lines.append(
            f"{lam.real:>13.5g} {lam.imag:>+12.5g}j  {m.natural_frequency / (2 * np.pi):>9.4g}  {m.damping:>8.4f}  {' '.join(m.states[:3])}"
        )
    if matrices:
        with np.printoptions(precision=6, linewidth=160):
            for name, rows, cols, value in (
                ("A", lin.states, lin.states, lin.A),
                ("B", lin.states, lin.inputs, lin.B),
                ("C", lin.outputs, lin.states, lin.C),
                ("D", lin.outputs, lin.inputs, lin.D),
            ):
                lines.append(f"{name} (rows {', '.join(rows)}; columns {', '.join(cols)}):\n{value}")
    return "\n".join(lines)


def main(argv: Sequence[str] | None = None) -> int:
    a = parser().parse_args(argv)
    try:
        lin = linearize(
            _fmu_path(a.fmu, a.dist),
            parameters=dict(a.set),
            inputs=dict(a.input),
            states=dict(a.state),
            trim=not a.no_trim,
        )
    except InputError as e:
        print(f"{PROG}: error: {e}", file=sys.stderr)
        return EXIT_USAGE
    except SimulationError as e:
        print(f"{PROG}: {e}", file=sys.stderr)
        return EXIT_FAILED
    print(report(lin, a.matrices))
    return 0


if __name__ == "__main__":
    sys.exit(main())
