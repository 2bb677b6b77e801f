import os

import jax
import pytest

# The command-line tests run `softridge.cli.main` in this process, and the CLI switches on JAX's
# persistent compilation cache in the user's directory: softridge's switch is off in the tests,
# which use a cache of their own for the session instead (`pytest_configure` below).
os.environ["SOFTRIDGE_COMPILATION_CACHE"] = "off"

# Tests compute in float64, set here explicitly (the library never flips it on import).
jax.config.update("jax_enable_x64", True)

# One JAX persistent compilation cache for the whole session, shared by both pytest-xdist
# workers, the notebook kernels and the sweep worker processes the tests start: since the
# Newton and β kernels compile once per law and line shape whatever the mesh, most of what
# one process compiles another needs, and a module after `_release_compiled_code` (below)
# loads instead of compiling again. The controller makes the directory (workers inherit
# the variable) and removes it at the end. softridge's own switch stays off (above).
SESSION_CACHE_ENV = "SOFTRIDGE_TEST_JAX_CACHE"


def pytest_configure(config):
    import tempfile

    if not hasattr(config, "workerinput") and SESSION_CACHE_ENV not in os.environ:
        os.environ[SESSION_CACHE_ENV] = tempfile.mkdtemp(prefix="softridge-test-jax-")
        config._softridge_session_cache = os.environ[SESSION_CACHE_ENV]
    jax.config.update("jax_compilation_cache_dir", os.environ[SESSION_CACHE_ENV])
    jax.config.update("jax_persistent_cache_min_compile_time_secs", 0.0)
    jax.config.update("jax_persistent_cache_min_entry_size_bytes", -1)


def pytest_unconfigure(config):
    import shutil

    directory = getattr(config, "_softridge_session_cache", None)
    if directory is not None:
        shutil.rmtree(directory, ignore_errors=True)
        os.environ.pop(SESSION_CACHE_ENV, None)


# With pytest-xdist (`make test` runs two workers), a module's tests stay on one worker (its
# module-scoped fixtures are built once), and the three modules that share the executed
# examples (`example_notebook`) stay together, so each example still runs once.
SHARING_EXAMPLES = {"test_examples", "test_figures", "test_notebooks"}


def pytest_collection_modifyitems(config, items):
    for item in items:
        module = item.module.__name__.rsplit(".", 1)[-1]
        item.add_marker(pytest.mark.xdist_group("examples" if module in SHARING_EXAMPLES else module))


MAPPING_LIMIT = 30_000  # of the kernel's vm.max_map_count = 65,530


@pytest.fixture(scope="module", autouse=True)
def _release_compiled_code():
    """Drop JAX's compiled executables after a test module once the process holds many memory
    mappings. Every XLA CPU executable keeps some: two modules left 14,213 (measured), and the
    whole suite ran past the kernel's limit of 65,530 (vm.max_map_count), where XLA crashed
    compiling (a segmentation fault in the last module, twice on a clean checkout). Dropping
    them after every module instead costs a recompilation per module."""
    yield
    try:
        with open("/proc/self/maps") as maps:
            mappings = sum(1 for _ in maps)
    except OSError:  # not Linux: no such limit to watch
        return
    if mappings > MAPPING_LIMIT:
        import gc

        jax.clear_caches()
        gc.collect()


@pytest.fixture(scope="session")
def solve():
    """Memoised solve_ridge: scenes shared between tests are solved once."""
    import softridge

    cache = {}

    def _solve(s, theta, resolution="coarse", **kw):
        key = (s, theta, resolution, tuple(sorted(kw.items())))
        if key not in cache:
            cache[key] = softridge.solve_ridge(s, theta, resolution=resolution, **kw)
        return cache[key]

    return _solve


@pytest.fixture
def worker_compilation_cache(monkeypatch):
    """Sweep worker processes started by the test use the session's persistent compilation
    cache (workers switch it on from $SOFTRIDGE_COMPILATION_CACHE; softridge's switch in the
    test process stays off): a pool loads the kernels the tests and earlier pools compiled."""
    from softridge import compilation

    directory = os.environ[SESSION_CACHE_ENV]
    monkeypatch.setenv(compilation.ENV, directory)
    return directory


# --------------------------------------------------------------------------- the examples, executed as notebooks
# Each example runs once per session, as a notebook in a fresh Jupyter kernel (quick mode):
# tests/test_notebooks.py checks the notebook (no error, its figure inline, the user's
# matplotlib state kept), tests/test_figures.py the figure and key numbers that the same
# state saves through `figures.save` (the last step of each example's `main`), so that the
# examples are computed once, not once as notebooks and again as scripts.
NOTEBOOK_TIMEOUT = 240  # seconds per notebook (and per cell); the slowest measured 74 s on a loaded 2-core machine
STATE_CELL = """
import json, matplotlib
print("STATE " + json.dumps({"backend": matplotlib.get_backend(),
                             "rc": {k: str(matplotlib.rcParams[k]) for k in ("font.family", "savefig.dpi",
                                                                              "font.size", "mathtext.fontset",
                                                                              "figure.dpi", "xtick.direction")}}))
"""
VARIABLES_CELL = """
import json
print("VARIABLES " + json.dumps(sorted(k for k in globals() if not k.startswith("_"))))
"""
SAVE_CELL = """
import json
from softridge import figures as _figures
_fig = globals().get("fig") or getattr(globals().get("ax"), "figure", None)
if "numbers" in globals() and _fig is not None:
    print("SAVED " + json.dumps(_figures.save(_fig, {out!r}, {name!r}, numbers)))
elif "result" in globals():  # an example without a figure: the result it shows
    print("RESULT " + json.dumps(_figures.jsonable(result)))
"""
ADDED_AFTER = 3  # cells appended: STATE, VARIABLES, SAVE


class ExecutedExample:
    """An example executed as a notebook: the notebook with its outputs (a STATE cell in front
    and STATE, VARIABLES, SAVE cells behind), its wall time, where SAVE wrote the figure and
    numbers (``saved`` is None for an example that leaves no numbers and figure), and the
    ``result`` an example without a figure leaves (else None)."""

    def __init__(self, nb, seconds, out, saved, result):
        self.nb, self.seconds, self.out, self.saved, self.result = nb, seconds, out, saved, result


def _kernel_env():
    """The kernels' environment: quick mode, the inline backend, and the session's JAX
    persistent compilation cache (softridge's own is off in the tests, above), so that a
    kernel loads what the tests and earlier kernels compiled."""
    from softridge import figures

    env = dict(os.environ)
    env["JAX_COMPILATION_CACHE_DIR"] = os.environ[SESSION_CACHE_ENV]
    env.update({figures.QUICK_ENV: "1",  # read inside the kernel by figures.quick_default()
                "JAX_PLATFORMS": "cpu",
                "JAX_PERSISTENT_CACHE_MIN_COMPILE_TIME_SECS": "0",  # every kernel counts (softridge.compilation)
                "JAX_PERSISTENT_CACHE_MIN_ENTRY_SIZE_BYTES": "-1"})
    env.pop("MPLBACKEND", None)  # the kernel's own default: the inline backend
    return env


@pytest.fixture(scope="session")
def example_notebook(tmp_path_factory):
    """example_notebook(name) → ExecutedExample, each example executed once per session.

    The kernels share one working folder, as in `softridge figures` and the docs build: a
    scene solved by one notebook (``out/cache``) is read by the next."""
    import json
    import time

    import jupytext
    import nbclient

    from softridge import figures

    run_dir = tmp_path_factory.mktemp("notebooks")
    saved_root = tmp_path_factory.mktemp("notebook_figures")
    env = _kernel_env()
    done = {}

    def cell(source):
        return jupytext.reads(source, fmt="py:percent").cells[0]

    # an example by its label (figures.registry, figures.user_examples) or its file's stem
    named = dict(figures.registry()) | dict(figures.user_examples())
    label = {path.stem: name for name, path in named.items()}

    def run(name):
        path = named.get(name, figures.examples_dir() / f"{name}.py")
        name = label.get(path.stem, path.stem)  # what `main` saves it as
        if name not in done:
            nb = jupytext.read(path)
            nb.cells.insert(0, cell(STATE_CELL))
            nb.cells += [cell(STATE_CELL), cell(VARIABLES_CELL),
                         cell(SAVE_CELL.format(out=str(saved_root / name), name=name))]
            client = nbclient.NotebookClient(nb, timeout=NOTEBOOK_TIMEOUT, kernel_name="python3",
                                             resources={"metadata": {"path": str(run_dir)}})
            t0 = time.perf_counter()
            client.execute(env=env)
            seconds = time.perf_counter() - t0
            text = "".join(o.get("text", "") for o in nb.cells[-1].outputs if o.get("output_type") == "stream")
            marked = {mark: json.loads(text.split(mark + " ", 1)[1].splitlines()[0]) if mark + " " in text else None
                      for mark in ("SAVED", "RESULT")}
            done[name] = ExecutedExample(nb, seconds, saved_root / name, marked["SAVED"], marked["RESULT"])
        return done[name]

    run.run_dir = run_dir
    return run
