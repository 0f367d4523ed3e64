"""The win64 binaries of the FMUs compute what the linux64 ones do.

One small C importer (``tests/windows/harness.c``) is compiled twice, with gcc for Linux and
with MinGW for Windows; the Windows build runs under wine. Both step the same FMU with the
same inputs through the C ABI, and the outputs must agree to rounding: the two builds share
the Rust code but not the maths library (``atan``, ``sin``, ``tanh`` of glibc versus the MinGW
runtime), which may differ in the last bit.

The test runs when the FMUs carry win64 binaries, i.e. when ``make fmus`` found the cross
toolchain (``.ci/run`` installs it); without it the FMUs are linux64-only and there is
nothing to compare.
"""

from __future__ import annotations

import os
import shutil
import subprocess
import zipfile
from pathlib import Path

import pytest
from conftest import REPO_ROOT
from fmpy import read_model_description

WINE = Path("/usr/lib/wine/wine64")
HARNESS = REPO_ROOT / "tests" / "windows" / "harness.c"
SHIM = REPO_ROOT / "tests" / "windows" / "bcryptprimitives.c"
RELATIVE_TOLERANCE = 1e-12


def _has_win64(fmu: Path) -> bool:
    with zipfile.ZipFile(fmu) as archive:
        return any(n.startswith("binaries/win64/") for n in archive.namelist())


@pytest.fixture(scope="module")
def tools(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """Both builds of the harness (and wine's missing bcryptprimitives.dll) in one folder."""
    fmu = REPO_ROOT / "dist" / "SteerByWire.fmu"
    if not fmu.is_file():
        pytest.fail(f"{fmu} is missing: run `make fmus`", pytrace=False)
    if not _has_win64(fmu):
        pytest.skip("FMUs built without the Windows cross toolchain (see .ci/run)")
    if not WINE.is_file() or shutil.which("x86_64-w64-mingw32-gcc") is None:
        pytest.fail("the FMUs carry win64 binaries but wine64 or MinGW is missing", pytrace=False)
    folder = tmp_path_factory.mktemp("windows")
    subprocess.run(["gcc", "-O2", "-o", str(folder / "harness"), str(HARNESS), "-ldl"], check=True)
    mingw = "x86_64-w64-mingw32-gcc"
    subprocess.run([mingw, "-O2", "-o", str(folder / "harness.exe"), str(HARNESS)], check=True)
    subprocess.run(
        [mingw, "-shared", "-O2", "-o", str(folder / "bcryptprimitives.dll"), str(SHIM),
         "-lbcrypt", "-Wl,--kill-at"],
        check=True,
    )
    return folder


def _extract(fmu: Path, member: str, folder: Path) -> Path:
    with zipfile.ZipFile(fmu) as archive:
        target = folder / Path(member).name
        target.write_bytes(archive.read(member))
    return target


def _run(command: list[str]) -> dict[int, float]:
    env = dict(os.environ, WINEDEBUG="-all", WINEPREFIX=str(Path.home() / ".wine-sbw4ws"))
    done = subprocess.run(command, capture_output=True, text=True, env=env, timeout=300)
    assert done.returncode == 0, f"{command[0]} failed: {done.stderr}"
    values = {}
    for line in done.stdout.split("\n"):
        if line.strip():
            vr, value = line.split()
            values[int(vr)] = float(value)
    return values


def _vr(fmu: Path, name: str) -> int:
    md = read_model_description(str(fmu))
    return next(v.valueReference for v in md.modelVariables if v.name == name)


CASES = {
    "SteerByWire": ({"T_hum": 2.0, "K1": 10.0}, ["theta1", "omega1", "theta2", "delta_f"]),
    "Vehicle4WS": ({"delta_fl": 0.03, "delta_fr": 0.03, "T_rl": 200.0}, ["vx", "vy", "yaw_rate", "x", "y", "Fz_fl", "T_kingpin_f"]),
    "SbwVehicle": ({"mu_fl": 0.6, "mu_fr": 0.6}, ["vehicle.x", "vehicle.y", "vehicle.yaw_rate", "sbw.theta1", "fourws.delta_rl"]),
}


@pytest.mark.parametrize("identifier", sorted(CASES))
def test_win64_binary_matches_linux64(identifier: str, tools: Path, tmp_path: Path) -> None:
    fmu = REPO_ROOT / "dist" / f"{identifier}.fmu"
    md = read_model_description(str(fmu))
    so = _extract(fmu, f"binaries/linux64/{identifier}.so", tmp_path)
    dll = _extract(fmu, f"binaries/win64/{identifier}.dll", tools)
    inputs, outputs = CASES[identifier]
    args = [md.guid, "3000", "0.001"]
    for name, value in inputs.items():
        args += [str(_vr(fmu, name)), repr(value)]
    args += ["--"] + [str(_vr(fmu, n)) for n in outputs]
    linux = _run([str(tools / "harness"), str(so)] + args)
    windows = _run([str(WINE), str(tools / "harness.exe"), str(dll)] + args)
    assert linux.keys() == windows.keys() and len(linux) == len(outputs)
    for vr, value in linux.items():
        assert windows[vr] == pytest.approx(value, rel=RELATIVE_TOLERANCE, abs=1e-300), vr
    assert any(abs(v) > 1e-3 for v in linux.values()), "the run must move"
