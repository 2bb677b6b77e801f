"""Every example executed as a notebook (jupytext → nbclient, a fresh kernel each, quick mode).

Each example in examples/ is its own test. A notebook must run top to bottom without an
error, show its figure inline (an image/png output in every cell that draws one), leave
its state to inspect (the figure, and the key numbers of the paper's figures), write no figure
files (a notebook shows, a script saves), and leave the user's matplotlib backend
(inline) and rcParams as they were.

The notebooks are executed once per session by conftest.py's `example_notebook` (which
tests/test_figures.py shares: it checks the figure and numbers the same state saves). The
kernels share one working folder, as in `softridge figures` and the docs build: a scene
solved by one notebook (``out/cache``) is read by the next, and a JAX persistent compilation
cache saves each new kernel the compilation of what an earlier one compiled for the same
mesh. Each notebook's wall time is printed (``pytest -s``) and bounded by
``NOTEBOOK_TIMEOUT``.
"""

import json
import re
import sys
from pathlib import Path

import pytest
from conftest import ADDED_AFTER, NOTEBOOK_TIMEOUT

from softridge import figures

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "docs" / "_ext"))
import executed_notebooks  # noqa: E402  (the docs build reads the notebooks this test executes)

# examples that make no figure: what they show instead, a string in their outputs
NO_FIGURE = {"dissipation_tables": "β_min"}


def _examples() -> list[str]:
    """Every example script: the paper's figures in the paper's order, then the others by name."""
    folder = figures.examples_dir()
    ordered = [p.stem for p in figures.registry(folder).values()]
    return ordered + sorted(p.stem for p in folder.glob("*.py") if p.stem not in ordered)


def _marked(cell, mark: str):
    text = "".join(o.get("text", "") for o in cell.outputs if o.get("output_type") == "stream")
    return json.loads(text.split(mark + " ", 1)[1].splitlines()[0])


def _has_image(cell) -> bool:
    return any(o.get("output_type") in ("display_data", "execute_result") and "image/png" in o.get("data", {})
               for o in cell.get("outputs", []))


def _text(nb) -> str:
    parts = []
    for c in nb.cells:
        for o in c.get("outputs", []):
            parts.append(o.get("text", ""))
            parts += [v for k, v in o.get("data", {}).items() if k.startswith("text/")]
    return "\n".join(p if isinstance(p, str) else "".join(p) for p in parts)


def _slowest_cell(nb) -> float:
    """The longest cell execution (nbclient's timestamps), in seconds."""
    from datetime import datetime

    times = [0.0]
    for c in nb.cells:
        ex = c.get("metadata", {}).get("execution", {})
        if "iopub.execute_input" in ex and "shell.execute_reply" in ex:
            t0, t1 = (datetime.fromisoformat(ex[k].replace("Z", "+00:00"))
                      for k in ("iopub.execute_input", "shell.execute_reply"))
            times.append((t1 - t0).total_seconds())
    return max(times)


@pytest.mark.timeout(NOTEBOOK_TIMEOUT + 60)
@pytest.mark.parametrize("name", _examples())
def test_example_runs_as_a_notebook_and_shows_its_figure(name, example_notebook):
    path = figures.examples_dir() / f"{name}.py"
    ran = example_notebook(name)
    nb = ran.nb
    drawing = [i for i, c in enumerate(nb.cells) if c.cell_type == "code" and "plotting.style()" in c.source]
    print(f"[notebook] {name}: {ran.seconds:.1f} s (slowest cell {_slowest_cell(nb):.1f} s)")
    assert ran.seconds < NOTEBOOK_TIMEOUT

    errors = [o for c in nb.cells for o in c.get("outputs", []) if o.get("output_type") == "error"]
    assert not errors
    before, after = _marked(nb.cells[0], "STATE"), _marked(nb.cells[-ADDED_AFTER], "STATE")
    assert "inline" in before["backend"].lower()
    assert after == before, "the notebook left the user's backend and rcParams as they were"
    variables = set(_marked(nb.cells[-ADDED_AFTER + 1], "VARIABLES"))
    assert "QUICK" in variables
    if name in NO_FIGURE:
        assert not drawing and not any(_has_image(c) for c in nb.cells)
        assert NO_FIGURE[name] in _text(nb)
        _keep_for_the_docs(name, path, nb)
        return
    assert drawing, f"{name}: no cell draws its figure (with plotting.style(): …)"
    for i in drawing:
        assert _has_image(nb.cells[i]), f"{name}: the cell drawing the figure shows no image/png:\n{nb.cells[i].source}"
    assert variables & {"fig", "ax"}, f"{name}: the figure (or its axes) is left to inspect"
    if name in figures.registry():
        assert "numbers" in variables, f"{name}: its key numbers are left to inspect"
    out = example_notebook.run_dir / "out" / name
    saved = sorted(out.glob(f"{name}.*")) if out.is_dir() else []
    assert not saved, f"{name}: a notebook shows its figure, it does not save it ({saved})"
    _keep_for_the_docs(name, path, nb)


def _keep_for_the_docs(name, path, nb):
    """The executed notebook, without the cells the tests added, for the docs build (`make test`
    builds the docs after the tests: it shows these outputs instead of executing again)."""
    import copy

    import nbformat

    nb = copy.deepcopy(nb)
    nb.cells = nb.cells[1:-ADDED_AFTER]
    nb.metadata["softridge"] = {"execution_key": executed_notebooks.execution_key(path.read_text(encoding="utf-8"))}
    executed_notebooks.EXECUTED.mkdir(parents=True, exist_ok=True)
    nbformat.write(nb, executed_notebooks.EXECUTED / f"{name}.ipynb")


@pytest.mark.parametrize("name", _examples())
def test_example_cites_equations_by_the_papers_numbers(name):
    """ "eq. (29)", as the published paper prints it, never its LaTeX label ("eq. beta_num")."""
    text = (figures.examples_dir() / f"{name}.py").read_text(encoding="utf-8")
    labels = re.findall(r"\beqs?\.\s*\(?(?![0-9])\w+", text)
    assert not labels, f"{name}: equations cited by label: {labels}"


@pytest.mark.parametrize("name", _examples())
def test_example_cites_figures_by_the_papers_numbers(name):
    """ "Fig. 5", as the paper prints it, never its label ("Fig. hr")."""
    text = (figures.examples_dir() / f"{name}.py").read_text(encoding="utf-8")
    labels = re.findall(r"\bFigs?\.\s*(?![0-9])\w+", text)
    assert not labels, f"{name}: figures cited by label: {labels}"
