"""Examples executed as notebooks (jupytext → nbclient, quick mode): they show their
figures inline and leave the user's matplotlib backend and rcParams as they were."""

import json
import os

import jupytext
import nbclient
import pytest

from softridge import figures

CHECK = """
import json, matplotlib
print("STATE " + json.dumps({"backend": matplotlib.get_backend(),
                             "rc": {k: str(matplotlib.rcParams[k]) for k in ("font.family", "savefig.dpi",
                                                                              "font.size", "mathtext.fontset")}}))
"""


def _state(cell) -> dict:
    text = "".join(o.get("text", "") for o in cell.outputs if o.get("output_type") == "stream")
    return json.loads(text.split("STATE ", 1)[1].splitlines()[0])


@pytest.mark.parametrize("name", ["getting_started"])
def test_example_runs_as_a_notebook_and_shows_its_figure(name, monkeypatch, tmp_path):
    nb = jupytext.read(figures.user_examples()[name])
    nb.cells.insert(0, jupytext.reads(CHECK, fmt="py:percent").cells[0])
    nb.cells.append(jupytext.reads(CHECK, fmt="py:percent").cells[0])
    monkeypatch.setenv("SOFTRIDGE_QUICK", "1")  # read inside the kernel by figures.quick_default()
    monkeypatch.setenv("JAX_PLATFORMS", "cpu")
    client = nbclient.NotebookClient(nb, timeout=600, kernel_name="python3",
                                     resources={"metadata": {"path": str(tmp_path)}})
    client.execute(env=dict(os.environ))
    images = [o for c in nb.cells if c.cell_type == "code" for o in c.outputs
              if o.get("output_type") == "display_data" and "image/png" in o.get("data", {})]
    assert len(images) >= 1, "the profile is shown inline"
    before, after = _state(nb.cells[0]), _state(nb.cells[-1])
    assert after == before, "the notebook left the user's backend and rcParams as they were"
    assert "inline" in before["backend"].lower()
    errors = [o for c in nb.cells for o in c.get("outputs", []) if o.get("output_type") == "error"]
    assert not errors
