"""The FMU archive: its entries, the generated documentation, and deterministic packaging."""

from __future__ import annotations

import re
import subprocess
import zipfile
from html.parser import HTMLParser
from pathlib import Path

import pytest
from fmpy.model_description import ModelDescription

REQUIRED_ENTRIES = (
    "modelDescription.xml",
    "binaries/linux64/SteerByWire.so",
    "documentation/index.html",
)


class TableRows(HTMLParser):
    """Collects the text of every ``<td>``/``<th>`` cell, row by row."""

    def __init__(self) -> None:
        super().__init__()
        self.rows: list[list[str]] = []
        self._cell: list[str] | None = None

    def handle_starttag(self, tag: str, attrs: list[tuple[str, str | None]]) -> None:
        if tag == "tr":
            self.rows.append([])
        elif tag in ("td", "th"):
            self._cell = []
        elif tag == "br" and self._cell is not None:
            self._cell.append("\n")

    def handle_endtag(self, tag: str) -> None:
        if tag in ("td", "th") and self._cell is not None:
            self.rows[-1].append("".join(self._cell).strip())
            self._cell = None

    def handle_data(self, data: str) -> None:
        if self._cell is not None:
            self._cell.append(data)


def variable_rows(html: str) -> list[dict[str, str]]:
    """The rows of the table whose header starts with ``name``, as dicts keyed by header."""
    parser = TableRows()
    parser.feed(html)
    header: list[str] | None = None
    rows: list[dict[str, str]] = []
    for row in parser.rows:
        if row and row[0] == "name":
            header = row
        elif header is not None and len(row) == len(header):
            rows.append(dict(zip(header, row)))
    return rows


def without_generation_date(xml: str) -> str:
    """A packaged modelDescription.xml without the generationDateAndTime line the packager
    adds: the source XML again."""
    date = re.search(r'\n  generationDateAndTime="[^"]*"', xml)
    assert date, "no generationDateAndTime"
    return xml[:date.start()] + xml[date.end():]


def recorded_arguments(repo_root: Path) -> list[str]:
    """The packager's arguments of the last ``make fmus`` (``dist/packaged-with.txt``: the
    binaries, how they were built, the generation date), so a fresh packaging can match it."""
    record = repo_root / "dist" / "packaged-with.txt"
    assert record.is_file(), f"{record} missing: run `make fmus`"
    return record.read_text().splitlines()


def run_packager(packager: Path, out: Path, repo_root: Path) -> list[Path]:
    """Runs the packager with the recorded arguments and ``--out out``; returns the ``.fmu``
    files it wrote."""
    done = subprocess.run(
        [str(packager), *recorded_arguments(repo_root), "--out", str(out)],
        cwd=repo_root,
        capture_output=True,
        text=True,
        timeout=60,
    )
    assert done.returncode == 0, f"packager failed:\n{done.stdout}\n{done.stderr}"
    written = sorted(out.glob("*.fmu"))
    assert written, f"packager wrote no .fmu into {out}"
    return written


def test_archive_entries(sbw_fmu: Path) -> None:
    with zipfile.ZipFile(sbw_fmu) as archive:
        names = archive.namelist()
        assert archive.testzip() is None, "corrupt entry in the archive"
    for entry in REQUIRED_ENTRIES:
        assert entry in names, f"{entry} missing from {sbw_fmu.name}: {names}"
    assert names == sorted(names), "entries are not in sorted order"
    assert len(names) == len(set(names)), "duplicate entries"


def test_archive_xml_is_the_source_xml(sbw_fmu: Path, repo_root: Path) -> None:
    """The shipped modelDescription.xml is modelDescription/SteerByWire.xml, byte for byte
    (the single source of truth), but for the generationDateAndTime the packager adds."""
    with zipfile.ZipFile(sbw_fmu) as archive:
        shipped = archive.read("modelDescription.xml").decode()
    assert without_generation_date(shipped) == (repo_root / "modelDescription" / "SteerByWire.xml").read_text()


def test_documentation_lists_every_variable(sbw_fmu: Path, sbw_md: ModelDescription) -> None:
    with zipfile.ZipFile(sbw_fmu) as archive:
        html = archive.read("documentation/index.html").decode("utf-8")
    rows = variable_rows(html)
    assert rows, "no variable table (a table whose first header cell is 'name')"
    documented = [r["name"] for r in rows]
    expected = [v.name for v in sbw_md.modelVariables]
    missing = sorted(set(expected) - set(documented))
    extra = sorted(set(documented) - set(expected))
    assert not missing and not extra, f"missing from HTML: {missing}; not in XML: {extra}"
    assert documented == expected, "variables not in XML order"
    by_name = {r["name"]: r for r in rows}
    for v in sbw_md.modelVariables:
        row = by_name[v.name]
        if "unit" in row:
            assert row["unit"] == (v.unit or ""), f"{v.name}: unit {row['unit']!r} != {v.unit!r}"
        if "causality" in row:
            assert row["causality"].lower() == v.causality.lower(), f"{v.name}: causality"


def test_documentation_includes_the_model_page(sbw_fmu: Path, repo_root: Path) -> None:
    """docs/fmu/SteerByWire.html (the hand-written model description and equations) is
    embedded verbatim in the generated documentation/index.html."""
    page = (repo_root / "docs" / "fmu" / "SteerByWire.html").read_text("utf-8").strip()
    with zipfile.ZipFile(sbw_fmu) as archive:
        html = archive.read("documentation/index.html").decode("utf-8")
    assert page in html, "docs/fmu/SteerByWire.html not in the FMU's index.html (dist/ stale?)"
    for phrase in (r"T_{col} = K_{col} (\theta_1 - \theta_2)", "u_max"):
        assert phrase in html


def test_packaging_is_deterministic(
    packager: Path,
    release_library: Path,
    repo_root: Path,
    dist_dir: Path,
    sbw_fmu: Path,
    tmp_path: Path,
) -> None:
    first = run_packager(packager, tmp_path / "first", repo_root)
    second = run_packager(packager, tmp_path / "second", repo_root)
    assert [p.name for p in first] == [p.name for p in second]
    assert "SteerByWire.fmu" in [p.name for p in first]
    for a, b in zip(first, second):
        assert a.read_bytes() == b.read_bytes(), f"{a.name} differs between two packager runs"
    for a in first:
        shipped = dist_dir / a.name
        assert shipped.is_file(), f"packager writes {a.name} but dist/ has none: run `make fmus`"
        assert a.read_bytes() == shipped.read_bytes(), (
            f"dist/{a.name} differs from a fresh packaging of the recorded binaries "
            "(dist/ is stale, or packaging is not reproducible): run `make fmus`"
        )


def test_packaged_library_is_the_recorded_build(sbw_fmu: Path, repo_root: Path) -> None:
    arguments = recorded_arguments(repo_root)
    library = repo_root / arguments[arguments.index("--linux64") + 1]
    with zipfile.ZipFile(sbw_fmu) as archive:
        shipped = archive.read("binaries/linux64/SteerByWire.so")
    assert shipped == library.read_bytes(), "dist/ is stale: run `make fmus`"


def test_fixed_timestamps_and_permissions(sbw_fmu: Path) -> None:
    with zipfile.ZipFile(sbw_fmu) as archive:
        for info in archive.infolist():
            assert info.date_time == (1980, 1, 1, 0, 0, 0), f"{info.filename}: {info.date_time}"
            mode = (info.external_attr >> 16) & 0o777
            assert mode == 0o644, f"{info.filename}: mode {oct(mode)}"


@pytest.mark.parametrize("flag", ["--help", "-h"])
def test_packager_help(packager: Path, flag: str) -> None:
    done = subprocess.run([str(packager), flag], capture_output=True, text=True, timeout=30)
    assert done.returncode == 0
    assert "--out" in done.stdout


def test_packager_rejects_unknown_argument(packager: Path, tmp_path: Path) -> None:
    done = subprocess.run(
        [str(packager), "--bogus", "--out", str(tmp_path)], capture_output=True, text=True, timeout=30
    )
    assert done.returncode != 0
    assert "--bogus" in done.stderr
    assert not list(tmp_path.glob("*.fmu"))
