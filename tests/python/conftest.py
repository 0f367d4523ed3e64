"""Fixtures shared by the fmpy tests: where the FMUs and the packager live.

The FMUs are build products (``make fmus``). A missing one is a broken build, not an
optional feature, so the fixtures *fail* with a message saying how to build it instead of
skipping the tests that need it.
"""

from __future__ import annotations

import shutil
import signal
import zipfile
from pathlib import Path

import pytest
from fmpy import read_model_description
from fmpy.model_description import ModelDescription

#: The repository root: this file is ``<root>/tests/python/conftest.py``.
REPO_ROOT: Path = Path(__file__).resolve().parents[2]


def interruptible() -> None:
    """A ``preexec_fn`` for a child that a test interrupts with SIGINT: the signal's default
    disposition, whatever this process inherited (a shell starts background jobs with SIGINT
    ignored, and a child Python then keeps ignoring it)."""
    signal.signal(signal.SIGINT, signal.SIG_DFL)


def _require_file(path: Path, how: str) -> Path:
    """Returns ``path`` if it is a file, else fails the requesting test."""
    if not path.is_file():
        pytest.fail(f"{path} is missing: {how}", pytrace=False)
    return path


@pytest.fixture(scope="session")
def repo_root() -> Path:
    """The repository root (the directory holding Cargo.toml)."""
    return REPO_ROOT


@pytest.fixture(scope="session")
def dist_dir() -> Path:
    """``dist/``, where ``make fmus`` writes the ``.fmu`` files."""
    return REPO_ROOT / "dist"


@pytest.fixture(scope="session")
def sbw_fmu(dist_dir: Path) -> Path:
    """``dist/SteerByWire.fmu``."""
    return _require_file(
        dist_dir / "SteerByWire.fmu",
        "build it with `make fmus` (cargo build --release + the packager)",
    )


@pytest.fixture(scope="session")
def sbw_md(sbw_fmu: Path) -> ModelDescription:
    """The parsed modelDescription.xml of SteerByWire.fmu."""
    return read_model_description(str(sbw_fmu))


@pytest.fixture(scope="session")
def sbw_unzipped(sbw_fmu: Path, tmp_path_factory: pytest.TempPathFactory) -> Path:
    """SteerByWire.fmu extracted once per session (for fmpy's low-level classes)."""
    target = tmp_path_factory.mktemp("SteerByWire")
    with zipfile.ZipFile(sbw_fmu) as archive:
        archive.extractall(target)
    yield target
    shutil.rmtree(target, ignore_errors=True)


@pytest.fixture(scope="session")
def packager(repo_root: Path) -> Path:
    """``target/release/package``, the FMU packager built by ``make fmus``."""
    return _require_file(
        repo_root / "target" / "release" / "package",
        "build it with `make fmus`",
    )


@pytest.fixture(scope="session")
def release_library(repo_root: Path) -> Path:
    """``target/release/libsbw4ws.so``, the shared library the packager copies."""
    return _require_file(
        repo_root / "target" / "release" / "libsbw4ws.so",
        "build it with `make fmus`",
    )
