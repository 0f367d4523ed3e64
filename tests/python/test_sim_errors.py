"""Bad input to sbw4ws_sim: one line naming the problem and a non-zero exit, no traceback,
nothing written that looks complete, every instance freed and every temporary folder
removed; a course not finished is reported as not finished, never as a pass."""

from __future__ import annotations

import os
import shutil
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest
from conftest import REPO_ROOT, interruptible

from sbw4ws_sim import InputError, Scenario, run, setup
from sbw4ws_sim.car.runner import car_ties
from sbw4ws_sim.car.scenarios import MAX_DURATION
from sbw4ws_sim.cli import run as cli

DIST = REPO_ROOT / "dist"
SHORT = ["--maneuver", "StepSteer", "--mode", "FrontOnly", "--no-plots"]


def one_line_error(capsys: pytest.CaptureFixture[str], *needles: str) -> str:
    err = capsys.readouterr().err
    lines = [line for line in err.splitlines() if not line.startswith("running ")]
    assert len(lines) == 1, err
    assert "Traceback" not in err
    for needle in needles:
        assert needle in lines[0], (needle, lines[0])
    return lines[0]


@pytest.mark.parametrize("duration", ["-1", "0", "0.0004", "inf", "nan", "1e9", "ten"])
def test_bad_durations_are_refused(duration: str, tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    try:
        status = cli.main([*SHORT, "--duration", duration, "--out", str(tmp_path)])
    except SystemExit as exit_info:  # argparse: not a number
        status = int(exit_info.code or 0)
    assert status == 2
    one_line_error(capsys, "duration")
    assert list(tmp_path.iterdir()) == []


@pytest.mark.parametrize("speed", ["0", "-10", "nan", "400"])
def test_bad_speeds_are_refused(speed: str, tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    assert cli.main([*SHORT, "--speed", speed, "--out", str(tmp_path)]) == 2
    one_line_error(capsys, "speed")


def test_a_course_runs_until_it_is_done_at_any_speed() -> None:
    """16.7 km/h (a user thinking in m/s): the run lasts until the car is past the course."""
    def values(kmh: float) -> dict[str, float]:
        return {"driver.course_x0": 30.0, "driver.vehicle_length": 4.6, "driver.v_target": kmh / 3.6}

    assert Scenario(speed_kmh=16.7).stop_time(values(16.7)) == pytest.approx((30 + 125 + 2.3) / (16.7 / 3.6) + 1.0, abs=0.1)
    assert Scenario(speed_kmh=60).stop_time(values(60)) == pytest.approx(10.5)
    assert Scenario(maneuver="StepSteer").stop_time(values(60)) == 10.0
    with pytest.raises(InputError, match="more than"):
        Scenario(speed_kmh=0.1).stop_time(values(0.1))
    # the target speed the run uses, not the scenario's field, sets the time (a --set driver.v_target)
    assert Scenario(speed_kmh=60).stop_time(values(30)) == pytest.approx((30 + 125 + 2.3) / (30 / 3.6) + 1.0, abs=0.1)
    assert MAX_DURATION == 3600.0


def test_a_run_that_ends_before_the_course_end_is_reported_as_not_finished(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    status = cli.main(["--speed", "16.7", "--duration", "10", "--mode", "FrontOnly", "--no-plots", "--out", str(tmp_path)])
    assert status == 3
    captured = capsys.readouterr()
    row = next(line for line in captured.out.splitlines() if line.startswith("FrontOnly"))
    assert row.split()[1] == "NO"
    assert "not finished" in captured.out and "the course ends at X = 157.3 m" in captured.out
    assert "did not finish" in captured.err
    result = run(Scenario(speed_kmh=16.7, duration=10.0, mode="FrontOnly"))
    assert not result.finished and result.summary()["finished"] is False


def write(path: Path, text: str) -> Path:
    path.write_text(text)
    return path


SSD_TEXT = (REPO_ROOT / "modelDescription" / "SbwVehicle.ssd").read_text()


@pytest.mark.parametrize(
    ("name", "text", "needle"),
    [
        ("garbage", "this is not XML <<<", "not a well-formed system description"),
        ("truncated", SSD_TEXT[: len(SSD_TEXT) // 2], "not a well-formed system description"),
        ("empty", "", "empty"),
        ("no_source", SSD_TEXT.replace(' source="resources/Driver.fmu"', ""), "component 'driver' has no 'source'"),
        ("bad_connector", SSD_TEXT.replace('endConnector="T_hum"', 'endConnector="T_hand"'), "sbw.T_hand"),
        ("wrong_root", "<a/>", "not ssd:SystemStructureDescription"),
    ],
)
def test_bad_system_descriptions(name: str, text: str, needle: str, tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    ssd = write(tmp_path / f"{name}.ssd", text)
    assert cli.main([*SHORT, "--ssd", str(ssd), "--out", str(tmp_path / "out")]) == 2
    one_line_error(capsys, str(ssd), needle)


def dist_copy(tmp_path: Path) -> Path:
    copy = tmp_path / "dist"
    shutil.copytree(DIST, copy)
    return copy


def test_a_truncated_fmu_is_refused(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    dist = dist_copy(tmp_path)
    data = (dist / "Driver.fmu").read_bytes()
    (dist / "Driver.fmu").write_bytes(data[: len(data) // 2])
    # the composite does not read Driver.fmu; the five-FMU master does
    assert cli.main([*SHORT, "--dist", str(dist), "--backend", "fmus", "--out", str(tmp_path / "out")]) == 2
    one_line_error(capsys, "Driver.fmu", "not a complete FMU archive")


def test_another_fmu_copied_over_one_is_refused_before_it_is_loaded(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    dist = dist_copy(tmp_path)
    shutil.copy(dist / "SteerByWire.fmu", dist / "Driver.fmu")
    assert cli.main([*SHORT, "--dist", str(dist), "--backend", "fmus", "--out", str(tmp_path / "out")]) == 2
    one_line_error(capsys, "Driver.fmu", "'SteerByWire'", "not 'Driver'")
    shutil.copy(dist / "Vehicle4WS.fmu", dist / "SbwVehicle.fmu")
    shutil.copy(DIST / "Driver.fmu", dist / "Driver.fmu")
    assert cli.main([*SHORT, "--dist", str(dist), "--out", str(tmp_path / "out")]) == 2
    one_line_error(capsys, "SbwVehicle.fmu", "'Vehicle4WS'")


def test_an_unknown_parameter_is_named_with_the_nearest_one(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    assert cli.main([*SHORT, "--set", "vehicle.mass=2000", "--out", str(tmp_path)]) == 2
    one_line_error(capsys, "vehicle has no variable 'mass'")
    assert cli.main([*SHORT, "--set", "vehicel.m=2000", "--out", str(tmp_path)]) == 2
    one_line_error(capsys, "did you mean 'vehicle'?")
    with pytest.raises(SystemExit):
        cli.main([*SHORT, "--set", "m=2000"])
    one_line_error(capsys, "component.parameter=value")


def test_bad_parameter_files(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    for text, needle in [("<x", "not a well-formed parameter set"), ("", "empty"),
                         ('<ssv:ParameterSet xmlns:ssv="http://ssp-standard.org/SSP1/SystemStructureParameterValues"><ssv:Parameters>'
                          '<ssv:Parameter name="m"><ssv:Real value="1"/></ssv:Parameter></ssv:Parameters></ssv:ParameterSet>', "component.parameter")]:
        path = write(tmp_path / "p.ssv", text)
        assert cli.main([*SHORT, "--params", str(path), "--out", str(tmp_path / "out")]) == 2
        one_line_error(capsys, str(path), needle)
    assert cli.main([*SHORT, "--params", str(tmp_path / "missing.ssv"), "--out", str(tmp_path / "out")]) == 2
    one_line_error(capsys, "missing.ssv")


def test_an_unwritable_out_is_refused_before_the_run(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    blocker = write(tmp_path / "a_file", "x")
    started = time.perf_counter()
    assert cli.main([*SHORT, "--duration", "5", "--out", str(blocker / "out")]) == 2
    assert time.perf_counter() - started < 2.0
    err = one_line_error(capsys, "--out", "cannot write there")
    assert "running" not in err


@pytest.mark.parametrize("backend", ["fmus", "composite"])
def test_a_refused_parameter_frees_everything(backend: str, tmp_path: Path) -> None:
    """A value the FMU refuses when it is set: the user's mistake, one line naming it with the
    FMU's reason, exit 2, no unpacked FMU left."""
    temporary = tmp_path / "tmp"
    temporary.mkdir()
    done = subprocess.run(
        [sys.executable, "-m", "sbw4ws_sim", *SHORT, "--backend", backend, "--set", "vehicle.Iz=-5", "--out", str(tmp_path / "out")],
        capture_output=True, text=True, timeout=120, env={**os.environ, "TMPDIR": str(temporary)}, cwd=tmp_path,
    )  # fmt: skip
    assert done.returncode == 2, done.stderr
    assert "Traceback" not in done.stderr and "Iz" in done.stderr
    lines = [line for line in done.stderr.splitlines() if not line.startswith("running ")]
    assert len(lines) == 1 and lines[0].startswith("sbw4ws-sim: error: vehicle.Iz = -5") and "below its minimum" in lines[0]
    assert list(temporary.iterdir()) == []
    with pytest.raises(InputError, match="Iz"):
        run(Scenario(maneuver="StepSteer", duration=0.1, overrides=(("vehicle", "Iz", -5.0),)), setup(backend="composite"))


def test_ctrl_c_says_interrupted_and_leaves_nothing_that_looks_finished(tmp_path: Path) -> None:
    out = tmp_path / "out"
    temporary = tmp_path / "tmp"
    temporary.mkdir()
    process = subprocess.Popen(
        [sys.executable, "-m", "sbw4ws_sim", "--backend", "fmus", "--duration", "60", "--out", str(out)],
        stderr=subprocess.PIPE, stdout=subprocess.PIPE, text=True, cwd=tmp_path, env={**os.environ, "TMPDIR": str(temporary)},
        preexec_fn=interruptible,
    )  # fmt: skip
    assert process.stderr is not None
    first = process.stderr.readline()
    assert first.startswith("running"), first
    time.sleep(1.0)
    process.send_signal(signal.SIGINT)
    _, err = process.communicate(timeout=60)
    assert process.returncode == 130, err
    assert "interrupted" in err and "Traceback" not in err
    assert not out.exists()  # no CSV, no figure, no temporary file, and no folder it created
    assert list(temporary.iterdir()) == []


def test_the_ties_of_the_car_come_with_the_fmus() -> None:
    ties = car_ties(DIST)
    followers = {t.target for t in ties}
    assert {"fourws.m", "driver.wheelbase", "lqg.J1", "fourws.mu"} <= followers


def test_a_folder_without_the_ssp_takes_the_checkouts_ties(tmp_path: Path) -> None:
    """FMUs copied somewhere without SbwVehicle.ssp: the checkout's ties, not an exception."""
    assert {t.target for t in car_ties(tmp_path)} == {t.target for t in car_ties(DIST)}
