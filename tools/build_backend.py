"""The package's build backend: setuptools (``setuptools.build_meta``), run on a copy of
the package's sources in a temporary folder, so that ``pip install .`` writes nothing into
the checkout. setuptools itself would write ``build/lib``, ``build/bdist.*`` and
``sbw4ws_sim.egg-info`` beside ``pyproject.toml``, and this repository's ``build/`` folder
holds the Rust build scripts (``build/sbw_vehicle.rs``).

Only an editable install (``pip install -e .``, the Makefile's) builds in place: it has to
point at the checkout."""

from __future__ import annotations

import os
import shutil
import tempfile
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from pathlib import Path
from typing import Any

from setuptools import build_meta as _setuptools

#: What a wheel or an sdist is built from (relative to the folder of pyproject.toml).
SOURCES = ("pyproject.toml", "README.md", "sbw4ws_sim")

# the editable install works on the checkout itself
build_editable = _setuptools.build_editable
get_requires_for_build_editable = _setuptools.get_requires_for_build_editable
prepare_metadata_for_build_editable = _setuptools.prepare_metadata_for_build_editable


@contextmanager
def _in_copy() -> Iterator[None]:
    """Runs the body in a temporary copy of :data:`SOURCES`, removed afterwards."""
    source = Path.cwd()
    with tempfile.TemporaryDirectory(prefix="sbw4ws-sim-build-") as folder:
        for name in SOURCES:
            if (source / name).is_dir():
                shutil.copytree(source / name, Path(folder, name), ignore=shutil.ignore_patterns("__pycache__", "*.pyc"))
            else:
                shutil.copy2(source / name, Path(folder, name))
        os.chdir(folder)
        try:
            yield
        finally:
            os.chdir(source)


def _copied(hook: Callable[..., Any]) -> Callable[..., Any]:
    def run(*args: Any, **kwargs: Any) -> Any:
        with _in_copy():
            return hook(*args, **kwargs)

    run.__name__ = hook.__name__
    run.__doc__ = f"``setuptools.build_meta.{hook.__name__}`` on a temporary copy of the sources."
    return run


build_wheel = _copied(_setuptools.build_wheel)
build_sdist = _copied(_setuptools.build_sdist)
get_requires_for_build_wheel = _copied(_setuptools.get_requires_for_build_wheel)
get_requires_for_build_sdist = _copied(_setuptools.get_requires_for_build_sdist)
prepare_metadata_for_build_wheel = _copied(_setuptools.prepare_metadata_for_build_wheel)
