"""The examples that are sweeps (lane_change_limits, thesis_cases, guard_sweep) run on small
grids, in this process, and write and print what docs/results.md quotes."""

from __future__ import annotations

import csv
import subprocess
import sys
from pathlib import Path

from conftest import REPO_ROOT


def run_example(name: str, *args: str) -> str:
    done = subprocess.run([sys.executable, str(REPO_ROOT / "examples" / f"{name}.py"), *args, "--serial"],
                          capture_output=True, text=True, timeout=300, cwd=REPO_ROOT)
    assert done.returncode == 0, done.stderr
    return done.stdout


def test_lane_change_limits_prints_the_table_and_writes_the_csv(tmp_path: Path) -> None:
    out = run_example("lane_change_limits", "--roads", "wet_asphalt", "--speeds", "50,90",
                      "--data", str(tmp_path / "data"), "--figures", str(tmp_path / "data"), "--out", str(tmp_path / "sweep"))
    assert "| speed | FrontOnly | Horiuchi | HoriuchiGuard |" in out
    assert "| 50 km/h | in the lane" in out and "| 90 km/h | cone hit" in out
    with (tmp_path / "data" / "lane_change_wet_asphalt.csv").open() as f:
        rows = list(csv.DictReader(f))
    assert [(r["speed_kmh"], r["mode"]) for r in rows] == [
        ("50", m) for m in ("FrontOnly", "Horiuchi", "HoriuchiGuard")] + [("90", m) for m in ("FrontOnly", "Horiuchi", "HoriuchiGuard")]
    assert (tmp_path / "sweep" / "results.parquet").is_file()
    assert (tmp_path / "data" / "limit_map_SteerByWire.png").is_file()


def test_thesis_cases_print_the_lqg_table(tmp_path: Path) -> None:
    out = run_example("thesis_cases", "--cases", "3", "--duration", "4", "--data", str(tmp_path), "--figures",
                      str(tmp_path), "--out", str(tmp_path / "sweep"))
    rows = [line for line in out.splitlines() if line.startswith("| with")]
    assert len(rows) == 2, out
    with_lqg, without = (float(r.split("|")[-2].split("/")[1]) for r in rows)  # std of u2 after 3 s [V]
    assert with_lqg < 0.3 * without  # the Kalman filter keeps the road-wheel motor quiet
    assert (tmp_path / "thesis_lqg.png").is_file() and (tmp_path / "thesis_summary.csv").is_file()


def test_guard_sweep_compares_the_guard_with_horiuchi(tmp_path: Path) -> None:
    out = run_example("guard_sweep", "--speeds", "72", "--amplitudes", "0.03,0.07", "--data", str(tmp_path),
                      "--figures", str(tmp_path), "--out", str(tmp_path / "sweep"))
    small, large = (line.split(" | ") for line in out.splitlines() if line.startswith("| 72 km/h"))
    assert small[2] == "0" and small[3] == "+0.0 %"  # below the guard's threshold: no change
    assert int(large[2]) > 0  # the guard acts at 0.07 rad
    assert (tmp_path / "guard_sweep.png").is_file()
