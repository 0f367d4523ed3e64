"""Where the package finds the FMUs: ``--dist DIR``, else the environment variable
``SBW4WS_DIST``, else the ``dist/`` folder of the checkout the package runs from.

The system description, its parameter set and the car's ties travel inside
``<dist>/SbwVehicle.ssp`` (the packager puts them there), so an installed package needs
nothing but that folder.
"""

from __future__ import annotations

import argparse
import os
from pathlib import Path

from .errors import InputError

#: The environment variable naming the folder of the FMUs.
DIST_VARIABLE = "SBW4WS_DIST"
#: The checkout this package sits in (meaningful for a checkout or an editable install).
CHECKOUT = Path(__file__).resolve().parents[1]
#: The whole car's SSP inside the FMU folder.
SSP_NAME = "SbwVehicle.ssp"
#: The whole car as one FMU.
COMPOSITE_NAME = "SbwVehicle.fmu"


def dist_dir(explicit: Path | None = None) -> Path:
    """The folder of the FMUs; an InputError names where it looked when it holds none."""
    if explicit is not None:
        where = f"--dist {explicit}"
        folder = explicit
    elif os.environ.get(DIST_VARIABLE):
        folder = Path(os.environ[DIST_VARIABLE])
        where = f"{DIST_VARIABLE}={folder}"
    else:
        folder = CHECKOUT / "dist"
        where = f"{folder} (neither --dist DIR nor {DIST_VARIABLE} was given)"
    if not (folder / SSP_NAME).is_file():
        raise InputError(
            f"no FMUs found in {where}: pass --dist DIR or set {DIST_VARIABLE} to the folder "
            f"holding {SSP_NAME} and the .fmu files (a checkout builds them with `make fmus`)"
        )
    return folder


def add_output_options(parser: argparse.ArgumentParser, example: str, data: bool = True) -> None:
    """``--figures DIR``, ``--data DIR`` and ``--docs`` for an example: by default it writes
    under ``out/<example>/``; ``--docs`` regenerates the committed files under ``docs/``."""
    parser.add_argument("--figures", type=Path, default=None, help=f"folder for the PNG files (default: out/{example}/, or docs/figures with --docs)")
    if data:
        parser.add_argument("--data", type=Path, default=None, help=f"folder for the CSV files (default: out/{example}/, or docs/data with --docs)")
    parser.add_argument("--docs", action="store_true", help="regenerate the committed figures and data under docs/")


def output_folders(args: argparse.Namespace, example: str) -> tuple[Path, Path]:
    """The (figures, data) folders of an example's options, created."""
    default = CHECKOUT / "out" / example
    figures = args.figures or (CHECKOUT / "docs" / "figures" if args.docs else default)
    data = getattr(args, "data", None) or (CHECKOUT / "docs" / "data" if args.docs else default)
    figures.mkdir(parents=True, exist_ok=True)
    data.mkdir(parents=True, exist_ok=True)
    return figures, data
