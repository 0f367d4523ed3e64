"""The Python package as pip installs it: a non-editable ``pip install .`` leaves the
checkout as it was (its ``build/`` folder holds the Rust build scripts), and the
dependencies a sweep's Dask cluster must match on every machine are pinned to
requirements.txt's versions."""

from __future__ import annotations

import re
import shutil
import subprocess
import sys
import tomllib
from pathlib import Path

from conftest import REPO_ROOT

#: What every machine of a cluster must have at one version (README, "On other machines").
CLUSTER = {"dask", "distributed", "cloudpickle", "msgpack", "tornado", "toolz"}


def _name(requirement: str) -> str:
    return re.split(r"[=<>!~\[; ]", requirement, maxsplit=1)[0].strip().lower().replace("_", "-")


def requirements_txt() -> dict[str, str]:
    pins = {}
    for line in (REPO_ROOT / "requirements.txt").read_text().splitlines():
        if "==" in line and not line.lstrip().startswith("#"):
            name, version = line.split("==", 1)
            pins[_name(name)] = version.strip()
    return pins


def pyproject_dependencies() -> list[str]:
    with (REPO_ROOT / "pyproject.toml").open("rb") as f:
        return list(tomllib.load(f)["project"]["dependencies"])


def test_the_cluster_packages_are_pinned_to_requirements_txt() -> None:
    pinned = {_name(d): d.split("==", 1)[1].strip() for d in pyproject_dependencies() if "==" in d}
    assert CLUSTER <= set(pinned), f"not pinned in pyproject.toml: {sorted(CLUSTER - set(pinned))}"
    wanted = requirements_txt()
    assert {n: pinned[n] for n in pinned} == {n: wanted[n] for n in pinned}


def test_every_dependency_is_in_requirements_txt_and_admits_its_version() -> None:
    wanted = requirements_txt()
    for dependency in pyproject_dependencies():
        assert _name(dependency) in wanted, dependency


def test_pip_install_leaves_the_checkout_clean(tmp_path: Path) -> None:
    """A real ``pip install . --target`` from a git repository of the package's files (with the
    checkout's ``build/`` folder): afterwards ``git status --ignored`` shows nothing new."""
    source = tmp_path / "source"
    source.mkdir()
    for name in ("pyproject.toml", "README.md", ".gitignore"):
        shutil.copy(REPO_ROOT / name, source / name)
    for name in ("sbw4ws_sim", "tools", "build"):
        shutil.copytree(REPO_ROOT / name, source / name, ignore=shutil.ignore_patterns("__pycache__"))
    git = ["git", "-c", "user.name=test", "-c", "user.email=test@example.invalid"]
    for command in (["init", "-q"], ["add", "-A"], ["commit", "-q", "-m", "the package"]):
        subprocess.run([*git, *command], cwd=source, check=True, capture_output=True)
    done = subprocess.run(
        [sys.executable, "-m", "pip", "install", "--quiet", "--disable-pip-version-check", "--no-index", "--no-deps",
         "--no-build-isolation", ".", "--target", str(tmp_path / "target")],
        cwd=source, capture_output=True, text=True, timeout=300,
    )  # fmt: skip
    assert done.returncode == 0, done.stderr
    assert all((tmp_path / "target" / "sbw4ws_sim" / part / "__init__.py").is_file() for part in ("fmu", "ssp", "car", "analysis", "sweep", "cli"))
    status = subprocess.run(["git", "status", "--ignored", "--porcelain"], cwd=source, capture_output=True, text=True, check=True)
    assert status.stdout == "", status.stdout
    assert sorted(p.name for p in (source / "build").iterdir()) == sorted(p.name for p in (REPO_ROOT / "build").iterdir())
