"""What a tool shows a user of the packaged FMUs: display units, state nominals, the
generation date, and the documentation page.

- Display units: fmpy reads km/h for speeds, deg/s for rates, deg for angles, each defined
  in its unit's ``UnitDefinitions`` with the right factor.
- Nominals: every continuous state has one in the XML, and the FMU's
  ``fmi2GetNominalsOfContinuousStates`` returns exactly those.
- ``generationDateAndTime``: from ``SOURCE_DATE_EPOCH`` or the last commit, so packaging the
  same inputs twice gives the same bytes.
- ``documentation/index.html``: valid HTML5 (html5lib, strict), equations in MathML, the
  axes sketch as inline SVG, every link inside the FMU, every variable with its display
  unit, open ranges printed as open, no text repeated.
- ``fmutool -check`` (FMU Manipulation Toolbox) finds nothing to complain about.
"""

from __future__ import annotations

import ctypes
import math
import os
import re
import subprocess
import sys
import zipfile
from datetime import UTC, datetime
from html.parser import HTMLParser
from pathlib import Path

import html5lib
import pytest
from conftest import REPO_ROOT
from fmpy import extract, read_model_description
from fmpy.fmi2 import FMU2Model
from test_packaging import variable_rows

DIST = REPO_ROOT / "dist"
#: Every FMU of the registry (the whole car's XML is generated from its parts').
FMUS = sorted(p.stem for p in DIST.glob("*.fmu"))
DEG = 180.0 / math.pi

#: Variables that must show in km/h, and in deg/s, by FMU.
KMH = {
    "Vehicle4WS": ["vx0", "vx"], "Driver": ["v_target", "vx", "v_ref"], "FourWsController": ["vx"],
    "SbwVehicle": ["vehicle.vx0", "vehicle.vx", "driver.v_target"],
}
DEG_PER_S = {
    "Vehicle4WS": ["yaw_rate", "roll_rate", "pitch_rate"], "Driver": ["yaw_rate", "omega1"],
    "FourWsController": ["yaw_rate"], "SteerByWire": ["omega1", "omega2"],
    "LqgController": ["omega1_hat", "omega2_hat"], "SbwVehicle": ["vehicle.yaw_rate", "sbw.omega1"],
}


def _fmu(name: str) -> Path:
    path = DIST / f"{name}.fmu"
    if not path.is_file():
        pytest.fail(f"{path} is missing: run `make fmus`", pytrace=False)
    return path


def _factors(md) -> dict[tuple[str, str], float]:
    return {(u.name, d.name): d.factor for u in md.unitDefinitions for d in u.displayUnits}


@pytest.mark.parametrize("name", FMUS)
def test_display_units_are_where_engineers_expect_them(name: str) -> None:
    md = read_model_description(str(_fmu(name)))
    variables = {v.name: v for v in md.modelVariables}
    factors = _factors(md)
    for v in md.modelVariables:
        if v.displayUnit:
            assert (v.unit, v.displayUnit) in factors, f"{v.name}: {v.displayUnit} not defined for {v.unit}"
        if v.unit == "rad":
            assert v.displayUnit == "deg", f"angle {v.name} has display unit {v.displayUnit!r}"
    for speed in KMH.get(name, []):
        assert variables[speed].displayUnit == "km/h", speed
    for rate in DEG_PER_S.get(name, []):
        assert variables[rate].displayUnit == "deg/s", rate
    for (unit, display), factor in factors.items():
        expected = {("m/s", "km/h"): 3.6, ("rad", "deg"): DEG, ("rad/s", "deg/s"): DEG,
                    ("rad/s", "rpm"): 30 / math.pi}[(unit, display)]
        assert factor == pytest.approx(expected, rel=1e-15), f"{unit} -> {display}"


@pytest.mark.parametrize("name", ["Vehicle4WS", "SteerByWire"])
def test_nominals_of_the_states_are_the_xml_ones(name: str, tmp_path: Path) -> None:
    fmu = _fmu(name)
    md = read_model_description(str(fmu))
    states = [d.variable.derivative for d in md.derivatives]
    assert states and all(s.nominal is not None for s in states), "a state without nominal"
    expected = [float(s.nominal) for s in states]
    assert any(n != 1.0 for n in expected), "all nominals 1: not given"
    unzipped = extract(str(fmu), str(tmp_path / name))
    model = FMU2Model(guid=md.guid, unzipDirectory=unzipped,
                      modelIdentifier=md.modelExchange.modelIdentifier, instanceName="nominals")
    model.instantiate()
    try:
        model.setupExperiment(startTime=0.0)
        model.enterInitializationMode()
        model.exitInitializationMode()
        got = (ctypes.c_double * len(states))()
        model.getNominalsOfContinuousStates(got, len(states))
    finally:
        model.terminate()
        model.freeInstance()
    assert list(got) == expected


def _packaged_date(fmu: Path) -> str:
    with zipfile.ZipFile(fmu) as archive:
        xml = archive.read("modelDescription.xml").decode()
    found = re.findall(r'generationDateAndTime="([^"]*)"', xml)
    assert len(found) == 1, f"generationDateAndTime {found}"
    return found[0]


def _recorded_arguments() -> list[str]:
    record = DIST / "packaged-with.txt"
    assert record.is_file(), "dist/packaged-with.txt missing: run `make fmus`"
    return record.read_text().splitlines()


def test_generation_date_is_the_recorded_one() -> None:
    arguments = _recorded_arguments()
    date = arguments[arguments.index("--date") + 1]
    datetime.strptime(date, "%Y-%m-%dT%H:%M:%SZ")
    for name in FMUS:
        assert _packaged_date(_fmu(name)) == date


def _package(packager: Path, out: Path, environment: dict[str, str]) -> None:
    arguments = _recorded_arguments()
    at = arguments.index("--date")
    del arguments[at:at + 2]
    done = subprocess.run([str(packager), *arguments, "--out", str(out)], cwd=REPO_ROOT,
                          capture_output=True, text=True, timeout=120, env=environment)
    assert done.returncode == 0, done.stderr


def test_generation_date_comes_from_source_date_epoch_or_the_commit(packager: Path, tmp_path: Path) -> None:
    environment = {k: v for k, v in os.environ.items() if k != "SOURCE_DATE_EPOCH"}
    epoch = {**environment, "SOURCE_DATE_EPOCH": "1700000000"}
    _package(packager, tmp_path / "a", epoch)
    _package(packager, tmp_path / "b", epoch)
    for name in FMUS:
        a, b = tmp_path / "a" / f"{name}.fmu", tmp_path / "b" / f"{name}.fmu"
        assert _packaged_date(a) == "2023-11-14T22:13:20Z"
        assert a.read_bytes() == b.read_bytes(), f"{name}: two packagings differ"
    commit = subprocess.run(["git", "log", "-1", "--format=%ct"], cwd=REPO_ROOT,
                            capture_output=True, text=True)
    if commit.returncode != 0:
        pytest.skip("not a git checkout: the commit-time fallback cannot be checked here")
    _package(packager, tmp_path / "c", environment)
    expected = datetime.fromtimestamp(int(commit.stdout), UTC).strftime("%Y-%m-%dT%H:%M:%SZ")
    assert _packaged_date(tmp_path / "c" / "Driver.fmu") == expected


def _page(name: str) -> tuple[str, list[str]]:
    with zipfile.ZipFile(_fmu(name)) as archive:
        return archive.read("documentation/index.html").decode(), archive.namelist()


class Links(HTMLParser):
    """Collects ids, link targets and the text nodes of a page (outside MathML annotations
    and style)."""

    def __init__(self) -> None:
        super().__init__()
        self.ids: set[str] = set()
        self.links: list[str] = []
        self.texts: list[str] = []
        self._skip = 0

    def handle_starttag(self, tag: str, attrs: list[tuple[str, str | None]]) -> None:
        values = dict(attrs)
        if "id" in values:
            self.ids.add(values["id"] or "")
        for key in ("href", "src", "xlink:href"):
            if values.get(key) is not None:
                self.links.append(values[key] or "")
        if tag in ("annotation", "style", "title"):
            self._skip += 1

    def handle_endtag(self, tag: str) -> None:
        if tag in ("annotation", "style", "title"):
            self._skip -= 1

    def handle_data(self, data: str) -> None:
        if not self._skip and data.strip():
            self.texts.append(" ".join(data.split()))


@pytest.mark.parametrize("name", FMUS)
def test_documentation_page_is_valid_html(name: str) -> None:
    html, _ = _page(name)
    parser = html5lib.HTMLParser(strict=True)
    parser.parse(html)
    assert html.startswith("<!DOCTYPE html>")


@pytest.mark.parametrize("name", FMUS)
def test_documentation_links_stay_inside_the_fmu(name: str) -> None:
    html, members = _page(name)
    page = Links()
    page.feed(html)
    assert page.links, "no links at all (the contents list is missing)"
    for link in page.links:
        if link.startswith("#"):
            assert link[1:] in page.ids, f"link {link} to no id"
        else:
            assert not re.match(r"^[a-z]+:|^//|^/|\.\./", link), f"external link {link}"
            assert f"documentation/{link}" in members, f"link {link} to no file of the FMU"
    assert "http://" not in html.replace('xmlns="http://www.w3.org/2000/svg"', "").replace(
        'xmlns="http://www.w3.org/1998/Math/MathML"', ""
    ), "an http address in the page"


@pytest.mark.parametrize("name", FMUS)
def test_documentation_renders_equations_and_the_axes_sketch(name: str) -> None:
    html, _ = _page(name)
    assert html.count('<math display="block">') >= 2, "equations are not MathML"
    assert "<pre>" not in html, "equations left as preformatted text"
    assert "<svg" in html and "x (forward)" in html and "y (left)" in html


@pytest.mark.parametrize("name", FMUS)
def test_documentation_lists_every_variable_with_its_display_unit(name: str) -> None:
    html, _ = _page(name)
    md = read_model_description(str(_fmu(name)))
    rows = {r["name"]: r for r in variable_rows(html)}
    assert list(rows) == [v.name for v in md.modelVariables]
    for v in md.modelVariables:
        row = rows[v.name]
        assert row["display unit"] == (v.displayUnit or ""), v.name
        if v.type == "Real":
            low = f"[{float(v.min):g}" if v.min is not None else "(−∞"
            high = f"{float(v.max):g}]" if v.max is not None else "∞)"
            shown = row["range"].split(", ")
            assert len(shown) == 2, f"{v.name}: range {row['range']!r}"
            assert shown[0][0] == low[0] and shown[1][-1] == high[-1], f"{v.name}: {row['range']!r}"
            if v.min is not None:
                assert float(shown[0][1:]) == float(v.min)
            if v.max is not None:
                assert float(shown[1][:-1]) == float(v.max)


@pytest.mark.parametrize("name", FMUS)
def test_documentation_repeats_no_text(name: str) -> None:
    html, _ = _page(name)
    page = Links()
    page.feed(html)
    seen: set[str] = set()
    for text in page.texts:
        if len(text) >= 40:
            assert text not in seen, f"repeated: {text!r}"
            seen.add(text)


def _fmutool() -> Path:
    tool = Path(sys.executable).with_name("fmutool")
    if not tool.is_file():
        pytest.fail("fmutool missing from the venv (fmu-manipulation-toolbox in requirements.txt)")
    return tool


@pytest.mark.parametrize("name", FMUS)
def test_fmutool_check_is_clean(name: str) -> None:
    done = subprocess.run([str(_fmutool()), "-input", str(_fmu(name)), "-check"],
                          capture_output=True, text=True, timeout=120)
    output = done.stdout + done.stderr
    assert done.returncode == 0, output
    problems = [line for line in output.splitlines() if re.search(r"\b(ERROR|WARNING)\b", line)]
    assert not problems, "\n".join(problems)
    assert "compliant with FMI-2.0" in output and "No semantic error" in output, output
