"""One line for every bad input (issue 20, section 2): a broken ``.fmu`` given to any command,
output into a closed pipe, a value the FMU refuses, an option in degrees, enumerations by
item name, an ``--out`` folder left empty, an unreachable scheduler, a sweep's friction out of
range, extracted FMUs left by a sweep's workers, the journal the README describes, the
linearization's units and road, and the alias ``run``'s help."""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
import time
import zipfile
from collections.abc import Callable
from pathlib import Path

import numpy as np
import pytest
from conftest import REPO_ROOT

from sbw4ws_sim import Scenario, run, setup
from sbw4ws_sim.cli import linearize as linearize_cli
from sbw4ws_sim.cli import run as cli
from sbw4ws_sim.cli.sweep import main as sweep_main
from sbw4ws_sim.sweep import api as sweep_api

DIST = REPO_ROOT / "dist"
SHORT = ["--maneuver", "StepSteer", "--mode", "FrontOnly", "--duration", "0.2", "--no-plots"]
ENV = {**os.environ, "PYTHONPATH": str(REPO_ROOT)}


def error_lines(err: str) -> list[str]:
    """stderr without the progress lines of a run."""
    return [line for line in err.splitlines() if line.strip() and not line.startswith("running ")]


def one_line(err: str, *needles: str) -> str:
    lines = error_lines(err)
    assert len(lines) == 1, err
    assert "Traceback" not in err
    for needle in needles:
        assert needle in lines[0], (needle, lines[0])
    return lines[0]


def sim(*args: str, cwd: Path | None = None, env: dict[str, str] | None = None, timeout: float = 300) -> subprocess.CompletedProcess[str]:
    return subprocess.run([sys.executable, "-m", "sbw4ws_sim", *args], capture_output=True, text=True, timeout=timeout,
                          cwd=cwd or REPO_ROOT, env=env or ENV)  # fmt: skip


# ---------------------------------------------------------------------------------------
# A broken .fmu, given to any command


def _broken_dist(tmp_path: Path, how: str) -> Path:
    """A copy of dist/ whose every .fmu is cut in half (``truncated``) or carries a shared
    library of garbage bytes (``garbage``)."""
    dist = tmp_path / how
    shutil.copytree(DIST, dist)
    for fmu in dist.glob("*.fmu"):
        if how == "truncated":
            data = fmu.read_bytes()
            fmu.write_bytes(data[: len(data) // 2])
            continue
        with zipfile.ZipFile(fmu) as archive:
            members = [(info, archive.read(info)) for info in archive.infolist()]
        with zipfile.ZipFile(fmu, "w") as archive:
            for info, data in members:
                garbage = info.filename.startswith("binaries/") and not info.is_dir()
                archive.writestr(info, b"\x7fELF this is not a shared library" if garbage else data)
    return dist


COMMANDS: dict[str, Callable[[Path, Path], list[str]]] = {
    "run composite": lambda dist, out: [*SHORT, "--out", str(out), "--dist", str(dist)],
    "run fmus": lambda dist, out: [*SHORT, "--backend", "fmus", "--out", str(out), "--dist", str(dist)],
    "sweep": lambda dist, out: ["sweep", "--serial", "--speeds", "60", "--duration", "0.2", "--no-figures", "--out", str(out), "--dist", str(dist)],
    "sweep five": lambda dist, out: ["sweep", "--serial", "--runner", "five", "--speeds", "60", "--duration", "0.2", "--no-figures",
                                     "--out", str(out), "--dist", str(dist)],
    "linearize": lambda dist, out: ["linearize", "SteerByWire", "--set", "architecture=1", "--input", "T_hum=2", "--dist", str(dist)],
    "linearize vehicle": lambda dist, out: ["linearize", "vehicle", "--speed", "72", "--dist", str(dist)],
    "sensitivities": lambda dist, out: ["sensitivities", "SteerByWire", "--dist", str(dist)],
}  # fmt: skip


@pytest.fixture(scope="module", params=["truncated", "garbage"])
def broken(request: pytest.FixtureRequest, tmp_path_factory: pytest.TempPathFactory) -> tuple[str, Path]:
    return request.param, _broken_dist(tmp_path_factory.mktemp("broken"), request.param)


@pytest.mark.parametrize("command", list(COMMANDS))
def test_a_broken_fmu_is_one_line_naming_the_file(command: str, broken: tuple[str, Path], tmp_path: Path) -> None:
    how, dist = broken
    out = tmp_path / "out"
    done = sim(*COMMANDS[command](dist, out), cwd=tmp_path)
    assert done.returncode == 2, done.stderr
    needle = "not a complete FMU archive" if how == "truncated" else "shared library cannot be loaded"
    line = one_line(done.stderr, needle)
    assert str(dist) in line and ".fmu" in line
    assert not out.exists()
    assert sorted(p.name for p in tmp_path.iterdir()) == [], "nothing written, the working directory left as it was"


# ---------------------------------------------------------------------------------------
# Output into a closed pipe


@pytest.mark.parametrize(
    "args",
    [["--list-roads"], ["run", "--help"], ["sweep", "--help"], ["linearize", "SteerByWire", "--set", "architecture=1", "--input", "T_hum=2"]],
)
def test_output_into_a_closed_pipe_is_no_traceback(args: list[str]) -> None:
    """The reader is gone before the command writes (``| head -1`` that already exited)."""
    process = subprocess.Popen([sys.executable, "-m", "sbw4ws_sim", *args], stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                               cwd=REPO_ROOT, env=ENV)  # fmt: skip
    assert process.stdout is not None and process.stderr is not None
    process.stdout.close()
    err = process.stderr.read().decode()
    status = process.wait(timeout=120)
    assert err == "", err
    # argparse's --help drops what it cannot write and exits 0; everything else says 141
    assert status == 141 or ("--help" in args and status == 0), status


# ---------------------------------------------------------------------------------------
# Values the FMU refuses are the user's mistake


@pytest.mark.parametrize("backend", ["composite", "fmus"])
@pytest.mark.parametrize(
    ("assignment", "needles"),
    [
        ("vehicle.m=-5", ("m = -5", "below its minimum")),
        ("fourws.mode=7", ("fourws.mode = 7", "not one of FrontOnly=1")),
        ("vehicle.tyre_file_front=/nonexistent.tir", ("initialized", "tyre file /nonexistent.tir", "No such file")),
    ],
)
def test_a_value_the_fmu_refuses_is_exit_2_with_the_fmus_reason(backend: str, assignment: str, needles: tuple[str, ...], tmp_path: Path) -> None:
    temporary = tmp_path / "tmp"
    temporary.mkdir()
    out = tmp_path / "out" / "deeper"
    done = sim(*SHORT, "--backend", backend, "--set", assignment, "--out", str(out), env={**ENV, "TMPDIR": str(temporary)})
    assert done.returncode == 2, done.stderr
    line = one_line(done.stderr, *needles)
    assert line.startswith("sbw4ws-sim: error: ") and "status 3" not in line
    assert not (tmp_path / "out").exists(), "the --out folder the command created is gone again"
    assert list(temporary.iterdir()) == [], "no unpacked FMU left"


def test_an_amplitude_in_degrees_is_refused_in_degrees(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    assert cli.main([*SHORT, "--amplitude", "90", "--out", str(tmp_path / "out")]) == 2
    line = one_line(capsys.readouterr().err, "--amplitude 90 deg", "-28.65 to 28.65 deg")
    assert "rad" not in line
    assert not (tmp_path / "out").exists()
    assert sweep_main(["--serial", "--maneuvers", "StepSteer", "--amplitudes", "2,90", "--out", str(tmp_path / "sweep")]) == 2
    one_line(capsys.readouterr().err, "--amplitudes 90 deg", "28.65 deg")
    assert not (tmp_path / "sweep").exists()


@pytest.mark.parametrize("backend", ["composite", "fmus"])
def test_enumerations_by_item_name(backend: str) -> None:
    """``sbw.architecture=Mechanical`` (any letter case) is ``1``, and the car's ties follow it."""
    where = setup(backend=backend)

    def ran(value: object) -> np.ndarray:
        scenario = Scenario(maneuver="StepSteer", mode="FrontOnly", duration=0.3, overrides=(("sbw", "architecture", value),))
        return run(scenario, where).data

    by_number = ran(1)
    assert np.array_equal(ran("Mechanical"), by_number) and np.array_equal(ran("mechanical"), by_number)
    assert not np.array_equal(ran(2), by_number)


def test_an_unknown_item_name_lists_the_items(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    assert cli.main([*SHORT, "--set", "sbw.architecture=Mechanic", "--out", str(tmp_path)]) == 2
    one_line(capsys.readouterr().err, "Mechanic", "Mechanical (1)", "SteerByWire (2)")
    assert cli.main([*SHORT, "--set", "lqg.seed=abc", "--out", str(tmp_path)]) == 2
    one_line(capsys.readouterr().err, "seed is an Integer variable")


def test_a_parameter_set_with_an_enumeration_by_name(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    ssv = tmp_path / "car.ssv"
    ssv.write_text('<ssv:ParameterSet xmlns:ssv="http://ssp-standard.org/SSP1/SystemStructureParameterValues" version="1.0" '
                   'name="car"><ssv:Parameters><ssv:Parameter name="sbw.architecture"><ssv:Enumeration value="Mechanical"/>'
                   '</ssv:Parameter></ssv:Parameters></ssv:ParameterSet>')  # fmt: skip
    assert cli.main([*SHORT, "--params", str(ssv), "--out", str(tmp_path / "out")]) == 0, capsys.readouterr().err
    assert len(list((tmp_path / "out").glob("*.csv"))) == 1


def test_sweep_axes_and_case_lists_take_item_names(tmp_path: Path) -> None:
    common = ["--serial", "--maneuvers", "StepSteer", "--duration", "0.2", "--no-figures"]
    assert sweep_main([*common, "--axis", "sbw.architecture=mechanical,SteerByWire", "--out", str(tmp_path / "a")]) == 0
    assert sweep_main([*common, "--axis", "sbw.architecture=1,2", "--out", str(tmp_path / "b")]) == 0
    by_name, by_number = (sweep_api.Store(tmp_path / x).load() for x in "ab")
    assert set(by_name) == set(by_number) and len(by_name) == 2
    cases = tmp_path / "cases.csv"
    cases.write_text("maneuver,duration,sbw.architecture\nStepSteer,0.2,MECHANICAL\n")
    assert sweep_main(["--serial", "--cases", str(cases), "--no-figures", "--out", str(tmp_path / "c")]) == 0
    assert set(sweep_api.Store(tmp_path / "c").load()) <= set(by_number)
    assert sweep_main([*common, "--axis", "vehicle.m=heavy", "--out", str(tmp_path / "d")]) == 2
    assert not (tmp_path / "d").exists()


# ---------------------------------------------------------------------------------------
# Nothing half-written


def test_a_run_that_fails_leaves_no_empty_out_folder(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    out = tmp_path / "new" / "out"
    assert cli.main([*SHORT, "--set", "vehicle.Iz=-5", "--out", str(out)]) == 2
    one_line(capsys.readouterr().err, "Iz")
    assert list(tmp_path.iterdir()) == []
    existing = tmp_path / "existing"
    existing.mkdir()
    assert cli.main([*SHORT, "--set", "vehicle.Iz=-5", "--out", str(existing)]) == 2
    assert existing.is_dir() and list(existing.iterdir()) == [], "a folder that was there stays"


def test_an_unreachable_scheduler_fails_fast_and_writes_nothing(tmp_path: Path) -> None:
    out = tmp_path / "out"
    started = time.monotonic()
    done = sim("sweep", "--speeds", "60", "--duration", "0.2", "--scheduler", "tcp://127.0.0.1:9", "--out", str(out))
    assert time.monotonic() - started < 25.0
    assert done.returncode == 2, done.stderr
    one_line(done.stderr, "tcp://127.0.0.1:9", "within 5 s")
    assert not out.exists()


@pytest.mark.parametrize("mu", ["-1", "100", "0.3,2.5"])
def test_a_sweep_refuses_a_friction_out_of_range_up_front(mu: str, tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    assert sweep_main(["--serial", "--mu", mu, "--out", str(tmp_path / "out")]) == 2
    one_line(capsys.readouterr().err, "[0, 2]")
    assert not (tmp_path / "out").exists()
    assert cli.main([*SHORT, "--mu-change", f"1:{mu.split(',')[-1]}", "--out", str(tmp_path / "main")]) == 2
    one_line(capsys.readouterr().err, "[0, 2]")


def _extracted(folder: Path) -> list[Path]:
    """Folders under ``folder`` holding an unpacked FMU."""
    return sorted(p.parent for p in folder.rglob("modelDescription.xml"))


def test_the_workers_of_a_sweep_leave_no_extracted_fmu(tmp_path: Path) -> None:
    temporary = tmp_path / "tmp"
    temporary.mkdir()
    before = _extracted(temporary)
    done = sim("sweep", "--workers", "2", "--maneuvers", "StepSteer", "--speeds", "50,60,70,80", "--duration", "0.3",
               "--no-figures", "--out", str(tmp_path / "out"), env={**ENV, "TMPDIR": str(temporary)})  # fmt: skip
    assert done.returncode == 0, done.stderr
    assert "4 cases run" in done.stdout
    assert _extracted(temporary) == before == []


def test_the_journal_is_as_the_readme_says(tmp_path: Path) -> None:
    """README: journalled in OUT/journal.jsonl while the sweep runs, removed once the
    results files hold its rows."""
    readme = " ".join((REPO_ROOT / "README.md").read_text().split())
    assert "runs, every finished case is journalled in `OUT/journal.jsonl` as it comes back" in readme
    assert "and the journal, whose rows they now hold, is removed" in readme
    journal = tmp_path / "journal.jsonl"
    seen: list[int] = []

    def on_row(row: dict[str, object]) -> None:
        seen.append(len(journal.read_text().splitlines()))

    grid = {"maneuver": "StepSteer", "speed_kmh": [50, 60, 70], "duration": [0.2]}
    sweep_api.run(grid, tmp_path, serial=True, on_row=on_row)
    assert seen == [1, 2, 3]
    assert not journal.exists() and (tmp_path / "results.parquet").is_file()


# ---------------------------------------------------------------------------------------
# Units, defaults and help that say what runs


def test_linearize_takes_km_per_h_and_the_main_commands_road(capsys: pytest.CaptureFixture[str]) -> None:
    def first_lines(*args: str) -> list[str]:
        assert linearize_cli.main(["vehicle", *args]) == 0, capsys.readouterr().err
        return capsys.readouterr().out.splitlines()[:2]

    default = first_lines("--speed", "72", "--ay", "3")
    assert default[0].startswith("Vehicle4WS, steady cornering at ay = 3 m/s2, 20 m/s (72 km/h)")
    assert default == first_lines("--speed", "72", "--ay", "3", "--road", "dry_asphalt")
    assert default == first_lines("--speed", "72", "--ay", "3", "--mu", "0.675")
    assert default != first_lines("--speed", "72", "--ay", "3", "--mu", "0.85")
    parser_help = linearize_cli.parser().format_help()
    assert "[km/h]" in parser_help and "dry_asphalt" in parser_help


def test_run_help_is_the_help_of_run() -> None:
    done = sim("run", "--help")
    assert done.returncode == 0
    assert done.stdout.startswith("usage: sbw4ws-sim run ")
    assert "`sbw4ws-sim run` is `sbw4ws-sim` without a subcommand" in " ".join(done.stdout.split())
    plain = sim("--help")
    assert plain.stdout.startswith("usage: sbw4ws-sim [")


def test_no_a_integer_anywhere() -> None:
    """"a Integer": in no tracked file, and from no message that puts "a" before a type name
    it formats (the FMUs' value-reference type error, src/fmi/fmi2/instance.rs, takes its
    article from the type: with_article, unit-tested there; the Python setter's message is
    checked by test_an_unknown_item_name_lists_the_items)."""
    tracked = subprocess.run(["git", "grep", "-n", "-I", "a Integer", "--", ".", f":!{Path(__file__).relative_to(REPO_ROOT)}"],
                             cwd=REPO_ROOT, capture_output=True, text=True)  # fmt: skip
    assert tracked.stdout == ""
    formats = subprocess.run(["git", "grep", "-n", "-E", r"\ba \{(:\?|kind|[a-z_.]*kind)\}", "--", "src", "sbw4ws_sim", "codegen", "build"],
                             cwd=REPO_ROOT, capture_output=True, text=True)  # fmt: skip
    assert formats.stdout == "", formats.stdout
