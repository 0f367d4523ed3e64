"""``pip install .`` into a fresh virtual environment gives the ``sbw4ws_sim`` package and a
``sbw4ws-sim`` command that work from any directory, finding the FMUs through ``--dist`` or
``SBW4WS_DIST`` and naming both when it finds none.

The fresh environment has no packages of its own; the package's dependencies (fmpy,
numpy, matplotlib) and the build backend are made visible from the project's virtual
environment through a ``.pth`` file, so the test needs no network. The package itself comes from the fresh install, not
from the checkout (checked).
"""

from __future__ import annotations

import os
import shutil
import site
import subprocess
import sys
from pathlib import Path

import pytest
from conftest import REPO_ROOT


@pytest.fixture(scope="module")
def fresh(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """A new virtual environment with the checkout installed into it by ``pip install
    --no-deps --no-build-isolation .`` (the project's pip, run for the new interpreter)."""
    root = tmp_path_factory.mktemp("fresh")
    venv = root / "venv"
    subprocess.run([sys.executable, "-m", "venv", "--without-pip", str(venv)], check=True, timeout=300, capture_output=True)
    purelib = next((venv / "lib").glob("python3*/site-packages"))
    (purelib / "zz_project_dependencies.pth").write_text("\n".join(site.getsitepackages()) + "\n")
    source = root / "source"  # a copy, so the build leaves nothing in the checkout
    shutil.copytree(REPO_ROOT / "sbw4ws_sim", source / "sbw4ws_sim", ignore=shutil.ignore_patterns("__pycache__"))
    shutil.copytree(REPO_ROOT / "tools", source / "tools", ignore=shutil.ignore_patterns("__pycache__"))
    for name in ("pyproject.toml", "README.md"):
        shutil.copy(REPO_ROOT / name, source / name)
    done = subprocess.run(
        [sys.executable, "-m", "pip", "--python", str(venv / "bin" / "python"), "install", "--quiet",
         "--disable-pip-version-check", "--no-index", "--no-deps", "--no-build-isolation", "."],
        capture_output=True, text=True, timeout=300, cwd=source, env={**os.environ, "TMPDIR": str(root)},
    )  # fmt: skip
    assert done.returncode == 0, done.stderr
    assert (venv / "bin" / "sbw4ws-sim").is_file()
    return venv


def run_in(venv: Path, cwd: Path, *args: str, env: dict[str, str] | None = None) -> subprocess.CompletedProcess[str]:
    clean = {k: v for k, v in os.environ.items() if k not in ("SBW4WS_DIST", "PYTHONPATH", "VIRTUAL_ENV")}
    return subprocess.run([str(venv / "bin" / "sbw4ws-sim"), *args], capture_output=True, text=True, timeout=300,
                          cwd=cwd, env={**clean, **(env or {})})  # fmt: skip


def test_the_installed_package_comes_from_the_install(fresh: Path, tmp_path: Path) -> None:
    done = subprocess.run([str(fresh / "bin" / "python"), "-c", "import sbw4ws_sim; print(sbw4ws_sim.__file__)"],
                          capture_output=True, text=True, timeout=60, cwd=tmp_path)  # fmt: skip
    assert done.returncode == 0, done.stderr
    assert Path(done.stdout.strip()).is_relative_to(fresh), done.stdout


def test_the_command_runs_from_another_directory_with_dist(fresh: Path, tmp_path: Path) -> None:
    done = run_in(fresh, tmp_path, "--dist", str(REPO_ROOT / "dist"), "--maneuver", "stepsteer",
                  "--mode", "FrontOnly", "--duration", "0.5", "--no-plots")  # fmt: skip
    assert done.returncode == 0, done.stderr
    assert "FrontOnly" in done.stdout
    assert sorted(p.name for p in (tmp_path / "out").iterdir()) == ["StepSteer_60kmh_dry_asphalt_SteerByWire_FrontOnly.csv"]


def test_the_command_finds_the_fmus_through_the_environment(fresh: Path, tmp_path: Path) -> None:
    done = run_in(fresh, tmp_path, "--maneuver", "Straight", "--mode", "FrontOnly", "--duration", "0.2", "--no-plots",
                  env={"SBW4WS_DIST": str(REPO_ROOT / "dist")})  # fmt: skip
    assert done.returncode == 0, done.stderr


def test_without_fmus_the_error_names_both_ways(fresh: Path, tmp_path: Path) -> None:
    done = run_in(fresh, tmp_path, "--duration", "0.2")
    assert done.returncode == 2
    assert "--dist DIR" in done.stderr and "SBW4WS_DIST" in done.stderr and "Traceback" not in done.stderr
    assert len(done.stderr.strip().splitlines()) == 1
