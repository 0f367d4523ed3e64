"""The README's Python snippets run as a newcomer runs them: from the repository root, with
every warning an error, and every line they print names what it prints."""

from __future__ import annotations

import re
import subprocess
import sys

import pytest
from conftest import REPO_ROOT

SNIPPETS = re.findall(r"```python\n(.*?)```", (REPO_ROOT / "README.md").read_text(), re.S)


def test_the_readme_has_snippets() -> None:
    assert len(SNIPPETS) >= 5


@pytest.mark.parametrize("snippet", SNIPPETS, ids=[f"snippet{i}" for i in range(len(SNIPPETS))])
def test_a_readme_snippet_runs_without_warnings_and_prints_named_results(snippet: str) -> None:
    done = subprocess.run([sys.executable, "-W", "error", "-c", snippet], capture_output=True, text=True,
                          timeout=300, cwd=REPO_ROOT)  # fmt: skip
    assert done.returncode == 0, done.stderr
    assert "warning" not in (done.stdout + done.stderr).lower(), done.stdout + done.stderr
    lines = done.stdout.strip().splitlines()
    assert lines, "prints nothing"
    for line in lines:
        assert re.match(r"^\s*[A-Za-z_][\w. \[\]/]*\s*[=:]", line), f"unnamed output: {line!r}"


def test_fmpy_plots_work_in_the_venv() -> None:
    """fmpy's --show-plot builds a plotly figure (plotly is pinned in requirements.txt)."""
    from fmpy import simulate_fmu
    from fmpy.util import create_plotly_figure

    result = simulate_fmu(str(REPO_ROOT / "dist" / "SteerByWire.fmu"), stop_time=0.1)
    html = create_plotly_figure(result).to_html(include_plotlyjs=False)
    assert "theta1" in html
