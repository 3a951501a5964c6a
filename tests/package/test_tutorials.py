"""The tutorials (``docs/tutorials/*.md``) run from top to bottom.

Each tutorial is a Jupyter notebook stored as jupytext Markdown, so that it diffs as text.
The test converts it with jupytext and executes it with nbclient on the ``python3`` kernel
(the kernelspec that ipykernel installs into the environment's ``share/jupyter``; jupyter
starts it with the interpreter running the tests), in a temporary working folder. A cell
that raises, an ``assert`` of the tutorial's text included, fails the test.
"""

from __future__ import annotations

import os
import time
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
#: The notebooks (``index.md`` is the section's page that lists them).
TUTORIALS = sorted(p for p in (ROOT / "docs" / "tutorials").glob("*.md") if p.name != "index.md")

#: Seconds one cell may take before the run is stopped.
CELL_TIMEOUT = 300


def notebook_tools():
    """Skip unless the notebook tools are installed (the docs extra, part of dev)."""
    for module in ("jupytext", "nbclient", "nbformat", "ipykernel"):
        pytest.importorskip(module, reason='the notebook tools: pip install -e ".[docs]"')


def header(path: Path) -> dict:
    """The jupytext metadata of a tutorial (its YAML header)."""
    import jupytext

    return jupytext.read(path).metadata


def test_there_are_at_least_three_tutorials():
    assert len(TUTORIALS) >= 3, TUTORIALS


@pytest.mark.parametrize("path", TUTORIALS, ids=lambda p: p.stem)
def test_each_tutorial_is_a_jupytext_markdown_notebook_on_python3(path):
    notebook_tools()
    meta = header(path)
    assert meta["jupytext"]["text_representation"]["format_name"] in ("markdown", "myst")
    assert meta["kernelspec"]["name"] == "python3"
    assert meta["kernelspec"]["language"] == "python"


@pytest.mark.slow
@pytest.mark.parametrize("path", TUTORIALS, ids=lambda p: p.stem)
def test_tutorial_runs_without_error(path, tmp_path):
    notebook_tools()
    import jupytext
    from jupyter_client.kernelspec import KernelSpecManager, NoSuchKernel
    from nbclient import NotebookClient

    try:
        KernelSpecManager().get_kernel_spec("python3")
    except NoSuchKernel:
        pytest.fail("no python3 kernelspec: pip install ipykernel (it ships one into the "
                    "environment's share/jupyter/kernels)")
    notebook = jupytext.read(path)
    # the kernel imports the chutedyn under test, also from a source tree
    src = str(ROOT / "src")
    env = {**os.environ, "PYTHONPATH": os.pathsep.join(
        p for p in (src, os.environ.get("PYTHONPATH")) if p)}
    env.pop("MPLBACKEND", None)
    client = NotebookClient(notebook, timeout=CELL_TIMEOUT, kernel_name="python3",
                            resources={"metadata": {"path": str(tmp_path)}})
    start = time.perf_counter()
    client.execute(env=env)
    elapsed = time.perf_counter() - start
    images = sum("image/png" in out.get("data", {})
                 for cell in notebook.cells if cell.cell_type == "code"
                 for out in cell.outputs)
    assert images >= 2, f"{path.name} shows {images} figures"
    print(f"{path.name}: {elapsed:.1f} s, {images} figures")
