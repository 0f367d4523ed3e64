"""Tyre property files in the real Vehicle4WS.fmu through fmpy: the shipped paper tyre in
MF 6.1 form reproduces the default lane change within its fit's error, relative and absolute
names give the same run, every kind of bad file refuses initialization with one log line
naming the file, line and key, and the instance runs after ``fmi2Reset`` with a good file.
"""

from __future__ import annotations

import csv
import shutil
import zipfile
from collections.abc import Iterator
from pathlib import Path

import numpy as np
import pytest
from fmpy.fmi1 import FMICallException

from sbw4ws_sim.analysis.vehicle import Vehicle, unzip_fmu
from sbw4ws_sim.cli import run as cli
from sbw4ws_sim.fmu.importer import Instance

TYRES = ("paper_front.tir", "paper_rear.tir")
RELATIVE = {"tyre_file_front": "tyres/paper_front.tir", "tyre_file_rear": "tyres/paper_rear.tir"}
#: The signals compared, and the fit's stated error: Fy RMS 3.0 / 3.4 % of mu Fz (the
#: header of each file); the responses agree to well within it.
SIGNALS = ("ay", "yaw_rate", "vy", "y")
FIT_ERROR = 0.034


@pytest.fixture(scope="module")
def unzipped(dist_dir: Path, tmp_path_factory: pytest.TempPathFactory) -> Path:
    fmu = dist_dir / "Vehicle4WS.fmu"
    if not fmu.is_file():
        pytest.fail(f"{fmu} is missing: build it with `make fmus`", pytrace=False)
    return unzip_fmu(fmu, tmp_path_factory.mktemp("Vehicle4WS"))


@pytest.fixture()
def vehicle(unzipped: Path) -> Iterator[Vehicle]:
    v = Vehicle(unzipped)
    yield v
    v.close()


def open_with(vehicle: Vehicle, files: dict[str, str]) -> Instance:
    """A Co-Simulation instance at 60 km/h with the tyre files ``files``, initialized."""
    inst = vehicle.instantiate()
    inst.set(vx0=60 / 3.6)
    inst.set_string(**files)
    vehicle.initialize(inst)
    return inst


def lane_change(inst: Instance, amplitude: float = 0.06) -> np.ndarray:
    """A one-period sine of front steer (2.5 s) at 60 km/h, then 2.5 s straight: the
    signals of :data:`SIGNALS` every 10 ms."""
    rows = []
    h = 0.01
    for k in range(500):
        t = k * h
        steer = amplitude * np.sin(2 * np.pi * t / 2.5) if t < 2.5 else 0.0
        inst.set(delta_fl=steer, delta_fr=steer)
        inst.fmu.doStep(t, h)
        rows.append(inst.get(*SIGNALS))
    return np.array(rows)


def test_the_fmus_that_read_tyre_files_ship_them(dist_dir: Path, repo_root: Path) -> None:
    for name in ("Vehicle4WS", "SbwVehicle"):
        with zipfile.ZipFile(dist_dir / f"{name}.fmu") as archive:
            for file in TYRES:
                assert archive.read(f"resources/tyres/{file}") == (repo_root / "resources/tyres" / file).read_bytes()
    with zipfile.ZipFile(dist_dir / "Driver.fmu") as archive:
        assert not [n for n in archive.namelist() if n.startswith("resources/")]


def test_paper_files_reproduce_the_default_lane_change(vehicle: Vehicle) -> None:
    default = lane_change(open_with(vehicle, {}))
    files = lane_change(open_with(vehicle, RELATIVE))
    peak = np.abs(default).max(axis=0)
    worst = np.abs(files - default).max(axis=0) / peak
    assert peak[0] > 3.0, f"the manoeuvre does something: peak ay {peak[0]}"
    assert np.all(worst < FIT_ERROR), dict(zip(SIGNALS, worst))
    assert np.all(worst > 1e-6), f"the files' tyres must run, not the default: {worst}"


def test_absolute_and_relative_names_run_the_same(vehicle: Vehicle, unzipped: Path, tmp_path: Path) -> None:
    elsewhere = tmp_path / "my tyres"
    elsewhere.mkdir()
    for file in TYRES:
        shutil.copy(unzipped / "resources/tyres" / file, elsewhere / file)
    absolute = {key: str(elsewhere / Path(value).name) for key, value in RELATIVE.items()}
    inst = open_with(vehicle, absolute)
    assert inst.get_string("tyre_file_front", "tyre_file_rear") == list(absolute.values())
    np.testing.assert_array_equal(lane_change(inst), lane_change(open_with(vehicle, RELATIVE)))


def _edited(source: Path, target: Path, old: str, new: str) -> Path:
    text = source.read_text()
    assert old in text, old
    target.write_text(text.replace(old, new, 1))
    return target


#: (kind of damage, the edit to paper_front.tir, what the log line names besides the file)
BAD_FILES = [
    ("missing", None, ["cannot be read"]),
    ("unreadable line", ("PDY1 = 1\n", "PDY1 = 1\nTHIS LINE IS NOT A KEY\n"), ["line 44", "cannot read line 'THIS LINE IS NOT A KEY'"]),
    ("missing key", ("PKY1 = -16.76044807225553\n", ""), ["key LATERAL_COEFFICIENTS.PKY1", "missing"]),
    ("unsupported FITTYP", ("FITTYP = 61", "FITTYP = 62"), ["line 18", "key MODEL.FITTYP", "62 is not supported"]),
    ("non-numeric", ("PDY1 = 1\n", "PDY1 = one\n"), ["line 43", "key LATERAL_COEFFICIENTS.PDY1", "not a number"]),
]


@pytest.mark.parametrize(("kind", "edit", "named"), BAD_FILES, ids=[b[0] for b in BAD_FILES])
def test_a_bad_file_is_refused_with_one_line_and_reset_recovers(
    vehicle: Vehicle, unzipped: Path, tmp_path: Path, kind: str, edit: tuple[str, str] | None, named: list[str]
) -> None:
    bad = tmp_path / f"{kind.replace(' ', '_')}.tir"
    if edit is not None:
        _edited(unzipped / "resources/tyres/paper_front.tir", bad, *edit)
    inst = vehicle.instantiate()
    inst.set_string(tyre_file_front=str(bad))
    inst.fmu.setupExperiment(startTime=0.0)
    inst.fmu.enterInitializationMode()
    inst.log.clear()
    with pytest.raises(FMICallException):
        inst.fmu.exitInitializationMode()
    errors = inst.errors()
    assert len(errors) == 1, errors
    assert f"tyre file {bad}" in errors[0], errors[0]
    for part in named:
        assert part in errors[0], errors[0]
    inst.fmu.reset()
    inst.set_string(**RELATIVE)
    vehicle.initialize(inst)
    trace = lane_change(inst, 0.02)
    assert np.all(np.isfinite(trace)) and np.abs(trace[:, 0]).max() > 0.5


def _whole_car(tmp_path: Path, name: str, backend: str, *sets: str) -> tuple[int, Path]:
    out = tmp_path / name
    args = ["--maneuver", "StepSteer", "--mode", "FrontOnly", "--duration", "1.5", "--no-plots", "--backend", backend]
    for assignment in sets:
        args += ["--set", assignment]
    return cli.main([*args, "--out", str(out)]), out


def _column(out: Path, name: str) -> np.ndarray:
    (path,) = sorted(out.glob("*.csv"))
    with path.open() as f:
        rows = list(csv.reader(f))
    column = [n.split(" [")[0] for n in rows[0]].index(name)
    return np.array([float(r[column]) for r in rows[1:]])


@pytest.mark.parametrize("backend", ["composite", "fmus"])
def test_the_whole_car_takes_the_files_through_set(tmp_path: Path, backend: str, capsys: pytest.CaptureFixture[str]) -> None:
    """``sbw4ws-sim --set vehicle.tyre_file_front=...`` reaches the vehicle in SbwVehicle.fmu
    and in the five-FMU master; a missing file is one line and a non-zero exit."""
    status, default = _whole_car(tmp_path, "default", backend)
    assert status == 0
    files = [f"vehicle.{key}={value}" for key, value in RELATIVE.items()]
    status, paper = _whole_car(tmp_path, "paper", backend, *files)
    assert status == 0
    ay_default, ay_paper = _column(default, "vehicle.ay"), _column(paper, "vehicle.ay")
    difference = np.abs(ay_paper - ay_default).max() / np.abs(ay_default).max()
    assert 1e-6 < difference < FIT_ERROR, difference
    capsys.readouterr()
    status, _ = _whole_car(tmp_path, "bad", backend, "vehicle.tyre_file_front=tyres/none.tir")
    err = [line for line in capsys.readouterr().err.splitlines() if not line.startswith("running ")]
    assert status != 0
    assert len(err) == 1 and "tyres/none.tir" in err[0] and "cannot be read" in err[0], err
