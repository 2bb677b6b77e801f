"""Executed example notebooks shared by the test suite and the docs build (no Sphinx needed).

tests/test_notebooks.py executes every example and stores the notebook in `EXECUTED` with
its `execution_key`; the docs build (softridge_docs.read_example) shows a stored notebook
instead of executing the example again when the key matches.
"""

from __future__ import annotations

import hashlib
from pathlib import Path

EXECUTED = Path(__file__).resolve().parents[1] / "_build" / "executed"  # tests/test_notebooks.py writes here


def execution_key(script: str) -> str:
    """What an executed notebook's outputs depend on: the example's text and every source
    file of the softridge it ran against (a SHA-256). tests/test_notebooks.py stores it
    in the notebooks it executed; `read_example` takes such a notebook only when it
    matches."""
    digest = hashlib.sha256(script.encode("utf-8"))
    package = Path(__file__).resolve().parents[2] / "softridge"
    for path in sorted(package.rglob("*.py")):
        digest.update(path.relative_to(package).as_posix().encode() + b"\0" + path.read_bytes())
    return digest.hexdigest()


def executed(script: str):
    """The notebook tests/test_notebooks.py executed from this example text and the present
    softridge sources, or None.

    Parameters
    ----------
    script : str
        The example's source (jupytext percent format).

    Returns
    -------
    nbformat.NotebookNode or None
    """
    import nbformat

    key = execution_key(script)
    for path in sorted(EXECUTED.glob("*.ipynb")) if EXECUTED.is_dir() else ():
        notebook = nbformat.read(path, as_version=4)
        if notebook.metadata.get("softridge", {}).get("execution_key") == key:
            return notebook
    return None
