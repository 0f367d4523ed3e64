"""The examples run (``make`` runs the first one) and produce what they promise."""

from __future__ import annotations

import csv
import importlib.util
import subprocess
import sys
from pathlib import Path
from types import ModuleType

import numpy as np
import pytest
import sbw_reference as ref
from fmpy.model_description import ModelDescription


def load_example(repo_root: Path, name: str) -> ModuleType:
    path = repo_root / "examples" / f"{name}.py"
    assert path.is_file(), f"{path} missing"
    spec = importlib.util.spec_from_file_location(f"example_{name}", path)
    assert spec is not None and spec.loader is not None
    module = importlib.util.module_from_spec(spec)
    sys.modules[spec.name] = module  # dataclasses look their module up there
    spec.loader.exec_module(module)
    return module


@pytest.mark.parametrize("name", ["steer_by_wire_step", "benchmark"])
def test_example_help(repo_root: Path, name: str) -> None:
    done = subprocess.run(
        [sys.executable, str(repo_root / "examples" / f"{name}.py"), "--help"],
        capture_output=True,
        text=True,
        timeout=60,
    )
    assert done.returncode == 0, done.stderr
    assert "usage:" in done.stdout


def test_steer_by_wire_step_example(
    repo_root: Path, sbw_fmu: Path, sbw_md: ModelDescription, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    example = load_example(repo_root, "steer_by_wire_step")
    stop = 3.0
    assert example.main(["--out", str(tmp_path), "--stop-time", str(stop), "--fmu", str(sbw_fmu)]) == 0
    printed = capsys.readouterr().out
    assert "Mechanical" in printed and "SteerByWire" in printed

    png = tmp_path / "steer_by_wire_step.png"
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert png.stat().st_size > 20_000, "suspiciously small figure"

    with (tmp_path / "steer_by_wire_step.csv").open() as f:
        rows = list(csv.DictReader(f))
    for column in ("architecture", "time", "theta1", "theta2", "delta_f", "T_m1", "T_m2"):
        assert column in rows[0], f"CSV lacks {column}"
    by_arch: dict[str, list[dict[str, str]]] = {}
    for row in rows:
        by_arch.setdefault(row["architecture"], []).append(row)
    assert set(by_arch) == {"Mechanical", "SteerByWire"}
    n = round(stop / 1e-3) + 1
    assert all(len(r) == n for r in by_arch.values())

    p = ref.parameters(sbw_md)
    T = 2.0
    mech = by_arch["Mechanical"][-1]
    sbw = by_arch["SteerByWire"][-1]
    # Mechanical near its equilibrium after 2.9 s (slowest mode e^-8): 1e-3
    assert float(mech["theta2"]) == pytest.approx(T / p["K2"], rel=1e-3)
    assert float(mech["theta1"]) - float(mech["theta2"]) == pytest.approx(T / p["K_col"], rel=1e-2)
    # the virtual column reproduces it (delays of 1 ms and L/R only)
    for name in ("theta1", "theta2", "delta_f"):
        assert float(sbw[name]) == pytest.approx(float(mech[name]), rel=1e-3), name
    assert float(sbw["T_m2"]) == pytest.approx(T, rel=1e-3)
    assert float(sbw["T_m1"]) == pytest.approx(-T, rel=1e-3)
    theta1_sbw = np.array([float(r["theta1"]) for r in by_arch["SteerByWire"]])
    theta1_mech = np.array([float(r["theta1"]) for r in by_arch["Mechanical"]])
    assert np.max(np.abs(theta1_sbw - theta1_mech)) < 0.05 * np.max(np.abs(theta1_mech))


def test_benchmark_example_runs(repo_root: Path, sbw_fmu: Path, capsys: pytest.CaptureFixture[str]) -> None:
    example = load_example(repo_root, "benchmark")
    assert example.main(["--stop-time", "0.2", "--repeat", "1", "--fmu", str(sbw_fmu)]) == 0
    lines = [
        line
        for line in capsys.readouterr().out.splitlines()
        if line.split() and line.split()[0] in ("Mechanical", "SteerByWire")
    ]
    assert len(lines) == 4
    for line in lines:
        real_time_factor = float(line.split()[-1])
        assert real_time_factor > 1.0, f"slower than real time: {line}"
