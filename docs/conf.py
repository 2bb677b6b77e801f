"""Sphinx configuration of the softridge documentation (``make docs``).

Sphinx + myst-nb + pydata-sphinx-theme; NumPy-style docstrings through napoleon.
The examples (``examples/*.py``, jupytext percent files) are executed as notebooks in
quick mode (``SOFTRIDGE_QUICK=1``, coarse meshes) by a fresh Jupyter kernel each.
"""

import os
import shutil
import sys
from pathlib import Path

DOCS = Path(__file__).resolve().parent
ROOT = DOCS.parent
BUILD = DOCS / "_build"
sys.path.insert(0, str(DOCS / "_ext"))

# The kernels that execute the examples inherit this process's environment.
os.environ["SOFTRIDGE_QUICK"] = "1"  # softridge.figures.quick_default(): coarse meshes and samplings
# JAX's persistent compilation cache for every kernel: softridge's own (softridge.compilation:
# $SOFTRIDGE_COMPILATION_CACHE, else ~/.cache/softridge/jax; "off" switches it off), shared with
# the command line and the tests, so a rebuild loads the compiled kernels instead of compiling.
sys.path.insert(0, str(ROOT))
from softridge import compilation  # noqa: E402  (the kernels read the variables below at their start)

_jax_cache = os.environ.get(compilation.ENV) or str(compilation.default_directory())
if _jax_cache.strip().lower() not in compilation.OFF:
    os.environ.setdefault("JAX_COMPILATION_CACHE_DIR", _jax_cache)
    os.environ.setdefault("JAX_PERSISTENT_CACHE_MIN_COMPILE_TIME_SECS", "0")
    os.environ.setdefault("JAX_PERSISTENT_CACHE_MIN_ENTRY_SIZE_BYTES", "-1")
os.environ.setdefault("JAX_PLATFORMS", "cpu")  # the examples are CPU examples; no probing for accelerators
# Every kernel starts in one folder inside the build (an IPython startup file, below), as the
# examples do when `softridge figures` runs them side by side: they share the solutions in
# out/cache there, so a scene solved by one example is read by the next. (In a notebook an
# example shows its figures inline and saves none; run as a script it writes out/<example>/.)
RUN_DIR = BUILD / "gallery_run"
RUN_DIR.mkdir(parents=True, exist_ok=True)
os.environ["SOFTRIDGE_DOCS_RUN_DIR"] = str(RUN_DIR)
os.environ["IPYTHONDIR"] = str(BUILD / ".ipython")
_startup = BUILD / ".ipython" / "profile_default" / "startup" / "00-softridge-docs.py"
_startup.parent.mkdir(parents=True, exist_ok=True)
_startup.write_text(
    "import os\nimport warnings\n\n"
    "os.chdir(os.environ['SOFTRIDGE_DOCS_RUN_DIR'])\n"
    "# tqdm.auto warns in a kernel without ipywidgets (softridge.sweep imports it): not shown here\n"
    "warnings.filterwarnings('ignore', message='IProgress not found')\n")

import softridge  # noqa: E402

project = "softridge"
author = "the softridge authors"
copyright = "the softridge authors, MIT licence"
release = softridge.__version__
version = release

extensions = [
    "myst_nb",
    "sphinx.ext.autodoc",
    "sphinx.ext.autosummary",
    "sphinx.ext.napoleon",
    "sphinx.ext.mathjax",
    "sphinx.ext.viewcode",
    "softridge_docs",  # docs/_ext/softridge_docs.py: API summary, gallery downloads, local MathJax
]

exclude_patterns = [
    "README.md",  # how these docs are built, for the people who write them
    "_build",
    "_ext",
    "conf.py",
    "gallery/data",
    "gallery/out",
    "**/__pycache__",
    "**.ipynb_checkpoints",
]

# ---------------------------------------------------------------- MyST and notebooks
myst_enable_extensions = ["dollarmath", "amsmath", "colon_fence", "deflist", "attrs_inline", "html_image"]
myst_heading_anchors = 3
nb_custom_formats = {".py": ["softridge_docs.read_example", {}]}  # jupytext percent files
# "force": every example is executed against the softridge it documents, unless
# tests/test_notebooks.py has just done so (`make test` runs it first): its executed
# notebook, stored with a key of the example's and softridge's sources
# (executed_notebooks.execution_key), is then excluded from execution below and shown as it
# is. `-D nb_execution_mode=off` shows the examples without outputs.
nb_execution_mode = "force"
nb_execution_in_temp = True  # never the examples/ folder (the kernels then move to RUN_DIR, above)
nb_execution_timeout = 600  # seconds per cell
nb_execution_show_tb = True
nb_merge_streams = True
def _why_not_executed(script: str) -> list[str]:
    """Why an example cannot be executed here as a notebook (empty: it is executed).

    Every example of examples/ is a notebook with a quick mode (tests/test_notebooks.py runs
    each one in a kernel), so this list is empty: it guards against a new example that
    is not."""
    reasons = []
    if "quick_default" not in script:
        reasons.append("it has no quick mode (`softridge.figures.quick_default`), so it would run at full resolution")
    if "__file__" in script:
        reasons.append("it uses `__file__`, which a notebook does not define")
    return reasons


# shown in the gallery, not executed (listed on the gallery page with the reasons)
softridge_unexecuted = {p.stem: r for p in sorted((ROOT / "examples").glob("*.py"))
                        if (r := _why_not_executed(p.read_text(encoding="utf-8")))}
# executed by tests/test_notebooks.py against the same sources: shown, not run again
from executed_notebooks import executed  # noqa: E402

softridge_preexecuted = sorted(p.stem for p in (ROOT / "examples").glob("*.py")
                               if p.stem not in softridge_unexecuted and executed(p.read_text(encoding="utf-8")))
nb_execution_excludepatterns = [f"gallery/{stem}.py" for stem in (*softridge_unexecuted, *softridge_preexecuted)]

# ---------------------------------------------------------------- API reference
default_role = "py:obj"  # `Scene` in a docstring links to it (as in NumPy's and SciPy's docs)
autodoc_default_options = {"members": True, "member-order": "bysource"}
autodoc_typehints = "signature"
autodoc_preserve_defaults = True
autosummary_generate = False  # the tables link to the module pages; no stub files are generated
napoleon_google_docstring = False
napoleon_numpy_docstring = True
napoleon_use_rtype = False
napoleon_use_ivar = True

# ---------------------------------------------------------------- HTML
html_theme = "pydata_sphinx_theme"
html_title = f"softridge {release}"
html_static_path = ["_static"]
html_css_files = ["softridge.css"]
html_theme_options = {
    "navbar_align": "left",
    "show_toc_level": 2,
    "navigation_with_keys": False,
    "header_links_before_dropdown": 7,
    # gallery pages: the width for the code (their download links are at the top of the page)
    "secondary_sidebar_items": {"**": ["page-toc", "sourcelink"],
                                **{f"gallery/{p.stem}": [] for p in (ROOT / "examples").glob("*.py")}},
    "footer_start": ["copyright"],
    "footer_end": ["sphinx-version", "theme-version"],
}
html_show_sourcelink = True
html_context = {"default_mode": "auto"}  # light or dark as the reader's system says
html_sidebars = {"index": [], "physics": [], "changelog": [], "benchmarks": []}
# MathJax from the build itself (the `mathjax` package of PyPI, MathJax 3), so that the
# site renders its equations offline; docs/_ext/softridge_docs.py copies it to _static/mathjax.
mathjax_path = "mathjax/tex-chtml.js"
mathjax3_config = {"tex": {"tags": "none"}}


def _fresh_run_folder(app, config):
    """A forced execution starts from an empty RUN_DIR: no solution of an earlier build is reused."""
    if config.nb_execution_mode == "force":
        shutil.rmtree(RUN_DIR, ignore_errors=True)
        RUN_DIR.mkdir(parents=True)


def setup(app):
    app.connect("config-inited", _fresh_run_folder)
