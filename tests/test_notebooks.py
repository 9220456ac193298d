"""The notebooks execute, and each .ipynb holds the same cells as its percent-format script."""

from pathlib import Path

import jupytext
import pytest
from nbclient import NotebookClient

NOTEBOOKS = sorted((Path(__file__).parent.parent / "notebooks").glob("*.py"))


def test_there_are_notebooks():
    assert {p.stem for p in NOTEBOOKS} >= {"abort_landing", "optimal_escape"}


@pytest.mark.parametrize("script", NOTEBOOKS, ids=lambda p: p.stem)
def test_paired_ipynb_matches_the_script(script):
    stored = jupytext.read(script.with_suffix(".ipynb"))
    source = jupytext.read(script)
    assert [c.source for c in stored.cells] == [c.source for c in source.cells], (
        f"{script.name} and its .ipynb differ: run `jupytext --sync {script}`")


@pytest.mark.slow
@pytest.mark.parametrize("script", NOTEBOOKS, ids=lambda p: p.stem)
def test_notebook_executes(script, tmp_path):
    notebook = jupytext.read(script)
    NotebookClient(notebook, timeout=600, kernel_name="python3",
                   resources={"metadata": {"path": str(tmp_path)}}).execute()
    errors = [o for c in notebook.cells if c.cell_type == "code" for o in c.get("outputs", [])
              if o.output_type == "error"]
    assert not errors
