"""The example notebooks (examples/*.ipynb) run from top to bottom with this project's venv as
the kernel, and are committed with their outputs stripped (a notebook with outputs in git
shows stale results and bloats the diff)."""

from __future__ import annotations

import sys
from pathlib import Path

import nbformat
import pytest
from nbclient import NotebookClient

ROOT = Path(__file__).resolve().parent.parent
NOTEBOOKS = sorted((ROOT / "examples").glob("*.ipynb"))


def test_there_is_a_walkthrough() -> None:
    assert ROOT / "examples" / "capture_walkthrough.ipynb" in NOTEBOOKS


@pytest.mark.parametrize("path", NOTEBOOKS, ids=lambda p: p.name)
def test_committed_without_outputs(path: Path) -> None:
    nb = nbformat.read(path, as_version=4)
    dirty = [i for i, c in enumerate(nb.cells) if c.cell_type == "code" and (c.get("outputs") or c.get("execution_count") is not None)]
    assert not dirty, f"{path.name}: cells {dirty} have outputs; strip them (Jupyter: Clear All Outputs) before committing"


@pytest.mark.parametrize("path", NOTEBOOKS, ids=lambda p: p.name)
def test_runs_with_the_project_kernel(path: Path) -> None:
    nb = nbformat.read(path, as_version=4)
    # The kernel must be this venv's Python (the one with freefloat installed): check it in the notebook itself.
    nb.cells.insert(0, nbformat.v4.new_code_cell(f"import sys; assert sys.executable == {sys.executable!r}, sys.executable"))
    client = NotebookClient(nb, timeout=600, kernel_name="python3", resources={"metadata": {"path": str(path.parent)}})
    client.execute()
    errors = [o for c in nb.cells if c.cell_type == "code" for o in c.outputs if o.output_type == "error"]
    assert not errors
