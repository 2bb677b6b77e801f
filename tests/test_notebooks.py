"""Every example executed as a notebook (jupytext → nbclient, a fresh kernel each, quick mode).

Each example in examples/ is its own test. A notebook must run top to bottom without an
error, show its figure inline (an image/png output in every cell that draws one), leave
its state to inspect (the figure, and the key numbers of the paper's figures), write no figure
files (a notebook shows, a script saves), and leave the user's matplotlib backend
(inline) and rcParams as they were.

The kernels share one working folder, as in `softridge figures` and the docs build: a
scene solved by one notebook (``out/cache``) is read by the next, and JAX's persistent
compilation cache (softridge's, as for the docs) saves each new kernel the compilation of
what an earlier one compiled for the same mesh. The examples run in the paper's order, then
the others. Each notebook's wall time is printed (``pytest -s``) and bounded by ``TIMEOUT``.
"""

import json
import os
import re
import sys
import time
from pathlib import Path

import jupytext
import nbclient
import pytest

from softridge import compilation, figures

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "docs" / "_ext"))
import executed_notebooks  # noqa: E402  (the docs build reads the notebooks this test executes)

TIMEOUT = 240  # seconds per notebook (and per cell); the slowest measured 74 s on a loaded 2-core machine
# examples that make no figure: what they show instead, a string in their outputs
NO_FIGURE = {"dissipation_tables": "β_min"}

CHECK = """
import json, matplotlib
print("STATE " + json.dumps({"backend": matplotlib.get_backend(),
                             "rc": {k: str(matplotlib.rcParams[k]) for k in ("font.family", "savefig.dpi",
                                                                              "font.size", "mathtext.fontset",
                                                                              "figure.dpi", "xtick.direction")}}))
"""
VARIABLES = """
import json
import re
print("VARIABLES " + json.dumps(sorted(k for k in globals() if not k.startswith("_"))))
"""


def _examples() -> list[str]:
    """Every example script: the paper's figures in the paper's order, then the others by name."""
    folder = figures.examples_dir()
    ordered = [p.stem for p in figures.registry(folder).values()]
    return ordered + sorted(p.stem for p in folder.glob("*.py") if p.stem not in ordered)


def _cell(source: str):
    return jupytext.reads(source, fmt="py:percent").cells[0]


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


@pytest.fixture(scope="module")
def kernel_env(tmp_path_factory):
    """(working folder shared by the kernels, their environment).

    The kernels share a JAX persistent compilation cache: softridge's own
    (`softridge.compilation`: $SOFTRIDGE_COMPILATION_CACHE, else ~/.cache/softridge/jax)
    where it is on, else (as under tests/conftest.py, which switches it off for the test
    process) a folder of this session, so that a kernel loads what an earlier one compiled."""
    run_dir = tmp_path_factory.mktemp("notebooks")
    env = dict(os.environ)
    jax_cache = os.environ.get(compilation.ENV) or str(compilation.default_directory())
    if jax_cache.strip().lower() in compilation.OFF:
        jax_cache = str(tmp_path_factory.mktemp("jax_cache"))
    env.setdefault("JAX_COMPILATION_CACHE_DIR", jax_cache)
    env.update({figures.QUICK_ENV: "1",  # read inside the kernel by figures.quick_default()
                "JAX_PLATFORMS": "cpu",
                "JAX_PERSISTENT_CACHE_MIN_COMPILE_TIME_SECS": "0",  # every kernel counts (softridge.compilation)
                "JAX_PERSISTENT_CACHE_MIN_ENTRY_SIZE_BYTES": "-1"})
    env.pop("MPLBACKEND", None)  # the kernel's own default: the inline backend
    return run_dir, env


@pytest.mark.timeout(TIMEOUT + 60)
@pytest.mark.parametrize("name", _examples())
def test_example_runs_as_a_notebook_and_shows_its_figure(name, kernel_env):
    run_dir, env = kernel_env
    path = figures.examples_dir() / f"{name}.py"
    nb = jupytext.read(path)
    drawing = [i for i, c in enumerate(nb.cells) if c.cell_type == "code" and "plotting.style()" in c.source]
    nb.cells.insert(0, _cell(CHECK))
    nb.cells += [_cell(CHECK), _cell(VARIABLES)]
    client = nbclient.NotebookClient(nb, timeout=TIMEOUT, kernel_name="python3",
                                     resources={"metadata": {"path": str(run_dir)}})
    t0 = time.perf_counter()
    client.execute(env=env)
    seconds = time.perf_counter() - t0
    print(f"[notebook] {name}: {seconds:.1f} s (slowest cell {_slowest_cell(nb):.1f} s)")
    assert seconds < TIMEOUT

    errors = [o for c in nb.cells for o in c.get("outputs", []) if o.get("output_type") == "error"]
    assert not errors
    before, after = _marked(nb.cells[0], "STATE"), _marked(nb.cells[-2], "STATE")
    assert "inline" in before["backend"].lower()
    assert after == before, "the notebook left the user's backend and rcParams as they were"
    variables = set(_marked(nb.cells[-1], "VARIABLES"))
    assert "QUICK" in variables
    if name in NO_FIGURE:
        assert not drawing and not any(_has_image(c) for c in nb.cells)
        assert NO_FIGURE[name] in _text(nb)
        _keep_for_the_docs(name, path, nb)
        return
    assert drawing, f"{name}: no cell draws its figure (with plotting.style(): …)"
    for i in drawing:  # +1: the CHECK cell inserted in front
        assert _has_image(nb.cells[i + 1]), f"{name}: the cell drawing the figure shows no image/png:\n" \
                                            f"{nb.cells[i + 1].source}"
    assert variables & {"fig", "ax"}, f"{name}: the figure (or its axes) is left to inspect"
    if name in figures.registry():
        assert "numbers" in variables, f"{name}: its key numbers are left to inspect"
    out = run_dir / "out" / name
    saved = sorted(out.glob(f"{name}.*")) if out.is_dir() else []
    assert not saved, f"{name}: a notebook shows its figure, it does not save it ({saved})"
    _keep_for_the_docs(name, path, nb)


def _keep_for_the_docs(name, path, nb):
    """The executed notebook, without the cells this test added, for the docs build (`make test`
    builds the docs after the tests: it shows these outputs instead of executing again)."""
    import nbformat

    nb.cells = nb.cells[1:-2]
    nb.metadata["softridge"] = {"execution_key": executed_notebooks.execution_key(path.read_text(encoding="utf-8"))}
    executed_notebooks.EXECUTED.mkdir(parents=True, exist_ok=True)
    nbformat.write(nb, executed_notebooks.EXECUTED / f"{name}.ipynb")


@pytest.mark.parametrize("name", _examples())
def test_example_cites_equations_by_the_papers_numbers(name):
    """ "eq. (29)", as the published paper prints it, never its LaTeX label ("eq. beta_num")."""
    text = (figures.examples_dir() / f"{name}.py").read_text(encoding="utf-8")
    labels = re.findall(r"\beqs?\.\s*\(?(?![0-9])\w+", text)
    assert not labels, f"{name}: equations cited by label: {labels}"
