"""Checks every FMU of dist/ shares: fmpy's validation, the archive layout, the shipped XML
being the source XML, and the generated documentation listing every variable."""

from __future__ import annotations

import zipfile
from pathlib import Path

import pytest
from conftest import REPO_ROOT
from fmpy import read_model_description
from fmpy.validation import validate_fmu
from test_packaging import variable_rows

#: The FMUs the packager wrote, one per entry of the library's registry.
IDENTIFIERS = sorted(p.stem for p in (REPO_ROOT / "dist").glob("*.fmu"))
#: FMUs whose model description the build generates (the whole car, from its SSD, its ties
#: and the components' XMLs; tests/python/test_sbw_vehicle.py checks it).
GENERATED = sorted(p.stem for p in (REPO_ROOT / "modelDescription").glob("*.ties"))


def test_every_model_description_is_packaged() -> None:
    """dist/ holds exactly one FMU per model description (the registry and the XMLs agree)."""
    sources = sorted([p.stem for p in (REPO_ROOT / "modelDescription").glob("*.xml")] + GENERATED)
    assert IDENTIFIERS, "dist/ holds no FMU: run `make fmus`"
    assert IDENTIFIERS == sources


@pytest.fixture(params=IDENTIFIERS)
def fmu(request: pytest.FixtureRequest) -> Path:
    path = REPO_ROOT / "dist" / f"{request.param}.fmu"
    if not path.is_file():
        pytest.fail(f"{path} is missing: run `make fmus`", pytrace=False)
    return path


def test_validates_without_problems(fmu: Path) -> None:
    assert validate_fmu(str(fmu)) == []


def test_archive_layout(fmu: Path) -> None:
    with zipfile.ZipFile(fmu) as archive:
        names = archive.namelist()
        assert archive.testzip() is None
        if fmu.stem not in GENERATED:
            assert archive.read("modelDescription.xml") == (REPO_ROOT / "modelDescription" / f"{fmu.stem}.xml").read_bytes()
    for entry in ["modelDescription.xml", "documentation/index.html", f"binaries/linux64/{fmu.stem}.so"]:
        assert entry in names, entry
    assert names == sorted(names)


def test_documentation_lists_every_variable_and_the_model_page(fmu: Path) -> None:
    md = read_model_description(str(fmu))
    with zipfile.ZipFile(fmu) as archive:
        html = archive.read("documentation/index.html").decode("utf-8")
    assert [r["name"] for r in variable_rows(html)] == [v.name for v in md.modelVariables]
    page = (REPO_ROOT / "docs" / "fmu" / f"{fmu.stem}.html").read_text("utf-8").strip()
    assert page in html
