"""Every numerical figure of the paper as a runnable example: registry, runner, helpers.

The examples live in the repository's ``examples/`` folder (jupytext percent files,
not part of the installed package): ``examples/fig_<label>.py`` for the figure
``fig:<label>`` of the paper. Each has ``main(out, quick, cache_dir, ...)`` that writes
``<out>/<label>.png``, ``.pdf`` and ``.json`` and returns its key numbers.

* :func:`registry` — figure label → example file (each file declares its figure), in the
  paper's order (:data:`PAPER_FIGURES`);
* :func:`run_figures` — run them (one shared cache of solves), time each, write
  ``<out>/figures.json``; :func:`main` is the command ``softridge figures``;
* helpers the examples share: :func:`quick_default`, :func:`cli` (argparse from
  ``main``'s typed keywords, like nutils' ``cli.run``), :func:`save`,
  :func:`ridge_solution` (a solve cached on disk), the parameter grids, and
  small analysis functions (:func:`log_parabola_minimum`, :func:`loglog_slope`).
"""

from __future__ import annotations

import argparse
import importlib.util
import inspect
import json
import math
import os
import sys
import time
import types
import typing
from pathlib import Path
from types import MappingProxyType

import numpy as np

from . import plotting

# The paper's computed figures (fig:sketch is a drawing), in the paper's order. Which file
# draws a figure is declared by the file itself (``FIGURE = "<label>"``, user examples
# ``EXAMPLE = "<name>"``): the registry is read from the examples folder, not kept here.
PAPER_FIGURES = ("beta_lec_exp", "schematic", "profiles", "hr", "dissipation", "dissipation2", "asymptotics",
                 "beta_lec_n", "beta_min", "beta_lec", "hr_gent", "beta_gent")
FIRST_COMPUTED_FIGURE = 2  # the paper's Fig. 1 is a drawing (fig:sketch); its computed figures follow in this order
EXAMPLES_ENV = "SOFTRIDGE_EXAMPLES"  # overrides where the examples folder is
QUICK_ENV = "SOFTRIDGE_QUICK"

# Parameter grids shared by the figures, so that one cache serves them all: every
# Neo-Hookean curve over s samples (a subset of) the same s values, hence the same solves.
S_FULL = tuple(float(10.0**k) for k in np.arange(-2.0, 3.01, 0.5))  # 1e-2 … 1e3, half decades
S_THIN = (float(10.0**3.5), 1e4)  # thin layers up to the s = 1e4 (isochoric formulation)
S_QUICK = (0.01, 1.0, 100.0, 1000.0)
THETAS = (179.4, 120.0, 82.8)  # γ/γ_s = 0.0105, 1, 1.5: the panels of Fig. 9 (beta_lec_n)
THETAS_QUICK = (179.4, 120.0)
N_VALUES = (0.1, 0.25, 0.5, 0.75)
N_QUICK = (0.25, 0.5)
I_M = (5.0, 10.0, 20.0, 50.0)  # Gent's extensibility limits (Figs. 12 (hr_gent), 13 (beta_gent))
I_M_QUICK = (10.0,)
S_GENT = tuple(v for v in S_FULL if v >= 1.0) + S_THIN  # Gent = Neo-Hookean for thick layers
S_GENT_QUICK = (100.0, float(10.0**2.5), 1000.0)


def quick_default() -> bool:
    """Quick mode from the environment: ``SOFTRIDGE_QUICK=1`` (notebooks, CI).

    Returns
    -------
    bool
        True for "1", "true", "yes", "on" (any case), else False.
    """
    return os.environ.get(QUICK_ENV, "").strip().lower() in ("1", "true", "yes", "on")


def resolution(quick: bool) -> str:
    """The mesh resolution of a mode: "coarse" when quick, else "default".

    Parameters
    ----------
    quick : bool

    Returns
    -------
    str

    Example
    -------
    >>> resolution(True)
    'coarse'
    """
    return "coarse" if quick else "default"


def gamma_ratio(theta_s):
    """γ/γ_s = 2 cos(θ_S/2), eq. (4) of the paper (theta_s), θ_S in degrees.

    The one implementation is `softridge.angles.surface_energy_ratio`.

    Parameters
    ----------
    theta_s : float or array
        θ_S in degrees.

    Returns
    -------
    ndarray

    Example
    -------
    >>> round(float(gamma_ratio(120.0)), 12)
    1.0
    """
    from .scene import surface_energy_ratio

    return surface_energy_ratio(np.asarray(theta_s, float))


# --------------------------------------------------------------------------- locating and running examples
def figure_number(label: str) -> int:
    """The number the paper prints for its figure ``label`` (a name of `PAPER_FIGURES`).

    Example
    -------
    >>> figure_number("hr")
    5
    """
    return PAPER_FIGURES.index(label) + FIRST_COMPUTED_FIGURE


def examples_dir(folder=None) -> Path:
    """The folder of example scripts.

    ``folder``, else ``$SOFTRIDGE_EXAMPLES``, else ``./examples``, else the source
    checkout's ``examples/``: the first that holds a script declaring a paper figure.

    Parameters
    ----------
    folder : str or Path, optional

    Returns
    -------
    Path

    Raises
    ------
    FileNotFoundError
        When none of them holds a script declaring a paper figure.
    """
    env = os.environ.get(EXAMPLES_ENV)
    candidates = [Path(folder)] if folder is not None else [Path(env)] if env else [
        Path.cwd() / "examples", Path(__file__).resolve().parents[1] / "examples"]
    for c in candidates:
        if _declarations(c, "FIGURE"):
            return c
    raise FileNotFoundError(
        f"softridge figures: no example scripts declaring FIGURE = '<label>' in {', '.join(map(str, candidates))}. "
        f"They are not installed with the package: run from a source checkout or set "
        f"{EXAMPLES_ENV}=/path/to/softridge/examples.")


def _declarations(folder: Path, key: str) -> dict:
    """{value: path} of the scripts in ``folder`` with a module-level ``key = "value"``
    (read from the source, nothing is imported)."""
    import ast

    found = {}
    for path in sorted(Path(folder).glob("*.py")) if Path(folder).is_dir() else []:
        try:
            tree = ast.parse(path.read_text(encoding="utf-8"))
        except (SyntaxError, UnicodeDecodeError, OSError):
            continue
        for node in tree.body:
            if (isinstance(node, ast.Assign) and len(node.targets) == 1 and isinstance(node.targets[0], ast.Name)
                    and node.targets[0].id == key and isinstance(node.value, ast.Constant)):
                found[str(node.value.value)] = path
    return found


def registry(folder=None) -> MappingProxyType:
    """Figure label → script, in the paper's order, as the example files declare them.

    Parameters
    ----------
    folder : str or Path, optional
        The examples folder (default: `examples_dir`'s search).

    Returns
    -------
    MappingProxyType
        Only the figures of :data:`PAPER_FIGURES` that some script declares.

    Raises
    ------
    FileNotFoundError
        As `examples_dir`.

    Example
    -------
    >>> list(registry())[:2]                       # doctest: +SKIP
    ['beta_lec_exp', 'schematic']
    """
    found = _declarations(examples_dir(folder), "FIGURE")
    return MappingProxyType({k: found[k] for k in PAPER_FIGURES if k in found})


def user_examples(folder=None) -> MappingProxyType:
    """Example name → script of the examples that are not paper figures (``EXAMPLE = "<name>"``).

    Parameters
    ----------
    folder : str or Path, optional

    Returns
    -------
    MappingProxyType

    Raises
    ------
    FileNotFoundError
        As `examples_dir`.
    """
    return MappingProxyType(_declarations(examples_dir(folder), "EXAMPLE"))


def load_example(name: str, folder=None) -> types.ModuleType:
    """Import an example (a figure label, a user example name, or a file name) by path.

    Parameters
    ----------
    name : str
    folder : str or Path, optional

    Returns
    -------
    module
        Executed, not registered in ``sys.modules``.

    Raises
    ------
    FileNotFoundError
        When the examples folder or the example does not exist.
    """
    path = registry(folder).get(name) or user_examples(folder).get(name) or examples_dir(folder) / name
    if not path.is_file():
        raise FileNotFoundError(f"softridge figures: no example {name!r} ({path} does not exist)")
    spec = importlib.util.spec_from_file_location(f"softridge_example_{path.stem}", path)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def _select(only) -> list:
    if not only:
        return list(registry())
    names = [only] if isinstance(only, str) else list(only)
    unknown = [n for n in names if n not in PAPER_FIGURES]
    if unknown:
        raise ValueError(f"unknown figure(s) {unknown}; choose from {list(PAPER_FIGURES)}")
    return names


def run_figures(out, quick: bool = False, only=None, cache_dir=None, workers: int | None = None) -> dict:
    """Run the figure examples into ``out/<name>/``, time each and write ``out/figures.json``.

    One shared cache of solves serves them all (``out/cache`` unless ``cache_dir``).

    A figure that raises is recorded (status "failed", the error) and the others still
    run. Rerunning a subset (``only``) updates those rows of an existing figures.json
    (of the same mode). Each runs inside `plotting.style`.

    With more than one worker the figures run side by side on spawned processes (in the
    paper's order, each taken by the next free process), and the sweeps inside a figure
    run in its process: the processes then match the cores, and a figure whose sweep is
    one long chain (Fig. hr ends at γ_s/GH = 1e4) no longer keeps the other core idle. A
    scene two figures need is solved once: the other waits for it (`cache.SceneCache.claim`).

    Parameters
    ----------
    out : str or Path
        Output folder.
    quick : bool
        Coarse resolution and few points.
    only : str or sequence of str, optional
        Figure labels (default: all that the examples declare).
    cache_dir : str or Path, optional
        The shared cache of solves (default ``out/cache``).
    workers : int, optional
        Figures run side by side (default: one per core, at most one per figure; 1 runs
        them in this process).

    Returns
    -------
    dict
        What figures.json holds: quick, total_seconds (the figures' own seconds added),
        wall_seconds, workers, failed, figures (one row each: name, status, seconds,
        files, numbers, error).

    Raises
    ------
    ValueError
        For an unknown figure label or a bad ``workers``.
    FileNotFoundError
        When the examples folder cannot be found.

    Example
    -------
    >>> run_figures("figures", quick=True, only="hr")["failed"]     # doctest: +SKIP
    []
    """
    out = Path(out)
    names = _select(only)
    cache = Path(cache_dir) if cache_dir is not None else out / "cache"
    examples_dir()  # a clear error before anything runs
    workers = _figure_workers(workers, len(names))
    t0 = time.perf_counter()
    rows = _run_all(names, out, quick, cache, workers)
    summary = _merge(out / "figures.json", rows, quick)
    summary.update(wall_seconds=round(time.perf_counter() - t0, 2), workers=workers)
    out.mkdir(parents=True, exist_ok=True)
    (out / "figures.json").write_text(json.dumps(summary, indent=1, allow_nan=False))
    return summary


def _figure_workers(workers, count: int) -> int:
    from .processes import check_workers

    workers = check_workers(workers)
    return max(1, min(workers or os.cpu_count() or 1, count))


def _run_figure(name: str, out: Path, quick: bool, cache: Path, sweep_workers: int | None = None) -> dict:
    """One figure, timed: its row of figures.json (a figure that raises is a failed row).
    ``sweep_workers`` goes to the example's ``main`` where it takes ``workers``."""
    module = load_example(name)
    target = out / name
    options = {"out": target, "quick": quick, "cache_dir": cache}
    if sweep_workers is not None and "workers" in inspect.signature(module.main).parameters:
        options["workers"] = sweep_workers
    t0 = time.perf_counter()
    try:
        with plotting.style():
            numbers, status, error = module.main(**options), "ok", None
    except Exception as err:  # one broken figure must not hide the others' results
        numbers, status, error = {}, "failed", f"{type(err).__name__}: {err}"
    seconds = time.perf_counter() - t0
    files = sorted(p.relative_to(out).as_posix() for p in target.rglob("*") if p.is_file()) \
        if target.is_dir() else []
    print(f"[figures] {name}: {status} in {seconds:.1f} s" + (f" ({error})" if error else ""), flush=True)
    return {"name": name, "status": status, "seconds": round(seconds, 2), "files": files,
            "numbers": jsonable(numbers), "error": error}


def _init_figure_worker() -> None:
    import matplotlib

    from .processes import init_worker

    matplotlib.use("Agg")  # a worker writes files
    init_worker()


def _run_all(names: list, out: Path, quick: bool, cache: Path, workers: int) -> list:
    """The figures' rows: on ``workers`` spawned processes, one sweep worker each, or in
    this process (one worker, or no pool can start here). A process that dies fails the
    figures it had not finished."""
    from concurrent.futures.process import BrokenProcessPool

    from .processes import pool_unavailable, spawn_pool

    reason = pool_unavailable() if workers > 1 else None
    if reason is not None:
        print(f"[figures] running in this process: {reason}", flush=True)
    if workers == 1 or reason is not None:
        return [_run_figure(name, out, quick, cache) for name in names]
    rows = {}
    with spawn_pool(workers, initializer=_init_figure_worker) as pool:
        futures = {pool.submit(_run_figure, name, out, quick, cache, 1): name for name in names}
        for future, name in futures.items():
            try:
                rows[name] = future.result()
            except BrokenProcessPool as err:
                rows[name] = {"name": name, "status": "failed", "seconds": None, "files": [], "numbers": {},
                              "error": f"its worker process died ({err}); a process killed by the system may "
                                       "have run out of memory: rerun it with --only and fewer workers"}
    return [rows[name] for name in names]


def _merge(path: Path, rows: list, quick: bool) -> dict:
    old = []
    if path.is_file():
        try:
            previous = json.loads(path.read_text())
            if previous.get("quick") == quick:
                old = [r for r in previous.get("figures", []) if r["name"] not in {x["name"] for x in rows}]
        except (ValueError, KeyError, TypeError):
            old = []
    order = {name: i for i, name in enumerate(PAPER_FIGURES)}
    figures = sorted(old + rows, key=lambda r: order.get(r["name"], len(order)))
    return {"quick": quick, "total_seconds": round(sum(r["seconds"] or 0.0 for r in figures), 2),
            "failed": [r["name"] for r in figures if r["status"] != "ok"], "figures": figures}


def main(argv=None) -> int:
    """The command ``softridge figures --out DIR [--quick] [--only NAME ...] [--cache-dir DIR] [--workers N]``.

    Uses the Agg backend and float64, runs `run_figures` and prints a table.

    Parameters
    ----------
    argv : list of str, optional
        Arguments (default: ``sys.argv[1:]``).

    Returns
    -------
    int
        The exit code: 1 if a figure failed, else 0.
    """
    p = argparse.ArgumentParser(prog="softridge figures", description="Run every figure example of the paper.")
    p.add_argument("--out", type=Path, default=Path("figures"), help="output folder (default: figures)")
    p.add_argument("--quick", action="store_true", default=quick_default(),
                   help=f"coarse resolution, few points (default from ${QUICK_ENV})")
    p.add_argument("--only", nargs="+", metavar="NAME", choices=list(PAPER_FIGURES), help="run only these figures")
    p.add_argument("--cache-dir", type=Path, default=None, help="shared cache of solves (default: OUT/cache)")
    p.add_argument("--workers", type=int, default=None,
                   help="figures side by side on this many processes (default: one per core)")
    args = p.parse_args(argv)
    if args.workers is not None and args.workers < 1:
        p.error(f"argument --workers: must be an integer ≥ 1, got {args.workers}")
    import matplotlib

    from . import enable_x64
    from .compilation import enable_compilation_cache

    matplotlib.use("Agg")  # the command writes files
    enable_x64()
    enable_compilation_cache()
    summary = run_figures(args.out, quick=args.quick, only=args.only, cache_dir=args.cache_dir, workers=args.workers)
    for r in summary["figures"]:
        print(f"{r['name']:14s} {r['status']:6s} {r['seconds'] or 0.0:8.1f} s  {', '.join(r['files'])}")
    print(f"total {summary['total_seconds']:.1f} s of figures in {summary['wall_seconds']:.1f} s on "
          f"{summary['workers']} process(es); wrote {args.out / 'figures.json'}")
    return 1 if summary["failed"] else 0


# --------------------------------------------------------------------------- helpers for the examples
def cache_path(out, cache_dir=None) -> Path:
    """The shared cache: ``cache_dir``, else ``<out>/../cache`` (figures run side by side share it).

    Parameters
    ----------
    out : str or Path
        One figure's output folder.
    cache_dir : str or Path, optional

    Returns
    -------
    Path

    Example
    -------
    >>> cache_path("figures/hr").as_posix()
    'figures/cache'
    """
    return Path(cache_dir) if cache_dir is not None else Path(out).parent / "cache"


def jsonable(value):
    """Plain JSON values: numpy → Python, NaN/inf → None, tuples → lists, Paths → str.

    Recursive through dicts (keys become str), lists and tuples.

    Parameters
    ----------
    value : object

    Returns
    -------
    object

    Example
    -------
    >>> import numpy as np
    >>> jsonable({"a": np.arange(2), "b": float("nan"), "c": (1, np.float64(2.5))})
    {'a': [0, 1], 'b': None, 'c': [1, 2.5]}
    """
    if isinstance(value, dict):
        return {str(k): jsonable(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [jsonable(v) for v in value]
    if isinstance(value, np.ndarray):
        return jsonable(value.tolist())
    if isinstance(value, Path):
        return str(value)
    if isinstance(value, (np.integer, np.bool_)):
        return value.item()
    if isinstance(value, (float, np.floating)):
        return float(value) if math.isfinite(value) else None
    return value


def save(fig, out, name: str, numbers: dict) -> dict:
    """Write ``<out>/<name>.png``, ``.pdf`` (the figure) and ``.json`` (``numbers``).

    The figure is closed (`plotting.save_figure`).

    Parameters
    ----------
    fig : matplotlib.figure.Figure
    out : str or Path
        Folder, created if missing.
    name : str
        File stem.
    numbers : dict
        The figure's key numbers.

    Returns
    -------
    dict
        What the JSON holds (plain Python values, NaN as None), the paths written under
        "files".
    """
    from .plotting import save_figure

    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    files = save_figure(fig, out / f"{name}.png", pdf=True) + [out / f"{name}.json"]
    numbers = jsonable(dict(numbers) | {"files": [str(f) for f in files]})
    (out / f"{name}.json").write_text(json.dumps(numbers, indent=1, allow_nan=False))
    return numbers


def sweep_options(quick: bool, out, cache_dir=None, workers: int | None = None) -> dict:
    """The keywords every figure passes to `softridge.sweep`.

    The resolution of the mode, the shared cache, progress output outside quick mode,
    and the workers — in quick mode one (this process: the JIT caches of earlier figures
    are reused and no process is spawned for a short computation).

    Parameters
    ----------
    quick : bool
    out : str or Path
        The figure's output folder.
    cache_dir : str or Path, optional
    workers : int, optional
        Overrides the mode's choice.

    Returns
    -------
    dict
        resolution, cache_dir, workers, progress.

    Example
    -------
    >>> sweep_options(True, "figures/hr")["workers"]
    1
    """
    return {"resolution": resolution(quick), "cache_dir": cache_path(out, cache_dir),
            "workers": 1 if (quick and workers is None) else workers, "progress": not quick}


def ridge_solution(s: float, theta_s: float, *, resolution: str = "default", cache_dir=None,
                   model: str = "neo-hookean", I_m: float | None = None):
    """One whole static solution (mesh and fields), kept in the default `SolverCache`.

    With ``cache_dir`` it is the very entry of `softridge.sweep`'s cache, so figures
    that draw fields (schematic, dissipation) share the solve with the curves over s.

    Parameters
    ----------
    s : float
        γ_s/(GH).
    theta_s : float
        θ_S in degrees.
    resolution : str
        Mesh preset.
    cache_dir : str or Path, optional
        The sweep's on-disk cache.
    model : str
        The law's name.
    I_m : float, optional
        Gent's I_m.

    Returns
    -------
    RidgeSolution

    Raises
    ------
    ValueError
        For parameters out of range.
    SolverError
        When the solve fails.
    RuntimeError
        When the sweep's cache holds no solution after the sweep.

    Example
    -------
    >>> sol = ridge_solution(1.0, 120.0, resolution="coarse")   # doctest: +SKIP
    """
    from .resolution import get_resolution
    from .ridge import solution_for
    from .scene import as_scene
    from .solver_cache import default_cache
    from .sweep import cached_solution, sweep

    scene = as_scene(s, theta_s, model=model, I_m=I_m)
    key = (scene, get_resolution(resolution))
    if cache_dir is None:
        return solution_for(scene, resolution)[0]
    sol = default_cache().get("solution", key)
    if sol is None:
        sweep([s], [theta_s], model=model, I_m=None if I_m is None else [I_m], outputs=("ridge_height",),
              resolution=resolution, cache_dir=cache_dir, workers=1, progress=False)
        sol = cached_solution(s, theta_s, model, I_m, resolution, cache_dir=cache_dir)
        if sol is None:
            raise RuntimeError(f"the sweep cache {cache_dir} holds no solution for {scene}")
        default_cache().put("solution", key, sol)
    return sol


def loglog_slope(x, y) -> float:
    """Least-squares slope of ln y against ln x over the finite, positive points.

    Parameters
    ----------
    x, y : array_like

    Returns
    -------
    float
        NaN with fewer than two usable points.

    Example
    -------
    >>> round(loglog_slope([1.0, 10.0, 100.0], [1.0, 100.0, 1e4]), 12)
    2.0
    """
    x, y = np.asarray(x, float), np.asarray(y, float)
    ok = np.isfinite(x) & np.isfinite(y) & (x > 0) & (y > 0)
    if ok.sum() < 2:
        return float("nan")
    return float(np.polyfit(np.log(x[ok]), np.log(y[ok]), 1)[0])


def log_parabola_minimum(s, values) -> dict:
    """Minimum of a curve sampled at s, from a parabola in ln s.

    The parabola goes through the smallest sample and its two neighbours.

    Parameters
    ----------
    s : array_like
        Increasing abscissae (> 0).
    values : array_like
        The curve; non-finite points are dropped.

    Returns
    -------
    dict
        beta_min, s_min and interior (False when the smallest sample is at an end: then
        that sample itself; NaN for no finite point).

    Example
    -------
    >>> log_parabola_minimum([0.1, 1.0, 10.0], [2.0, 1.0, 2.0])
    {'beta_min': 1.0, 's_min': 1.0, 'interior': True}
    """
    s, b = np.asarray(s, float), np.asarray(values, float)
    ok = np.isfinite(s) & np.isfinite(b)
    s, b = s[ok], b[ok]
    if b.size == 0:
        return {"beta_min": float("nan"), "s_min": float("nan"), "interior": False}
    i = int(np.argmin(b))
    if i == 0 or i == len(b) - 1:
        return {"beta_min": float(b[i]), "s_min": float(s[i]), "interior": False}
    x = np.log(s[i - 1:i + 2])
    c = np.polyfit(x, b[i - 1:i + 2], 2)
    xm = -c[1] / (2 * c[0])
    return {"beta_min": float(np.polyval(c, xm)), "s_min": float(math.exp(xm)), "interior": True}


def converged(ds, var: str):
    """``ds[var]`` with the scenes whose solve failed (``converged == 0``) as NaN.

    Parameters
    ----------
    ds : xarray.Dataset
        A sweep result with a ``converged`` variable.
    var : str

    Returns
    -------
    xarray.DataArray
    """
    return ds[var].where(ds["converged"] != 0)


# --------------------------------------------------------------------------- command line of one example
def in_notebook() -> bool:
    """Whether this runs in a Jupyter kernel (then an example shows its figures inline
    instead of parsing the kernel's command line).

    A kernel's shell, not an imported ipykernel: a process that drives notebooks (nbclient,
    as the tests do) imports ipykernel without being one."""
    ipython = sys.modules.get("IPython")
    shell = ipython.get_ipython() if ipython is not None else None
    return getattr(shell, "kernel", None) is not None



def _arg_type(hint, default):
    """(argparse type, nargs) for a keyword of ``main``."""
    args = [a for a in typing.get_args(hint) if a is not type(None)]
    if typing.get_origin(hint) is tuple or isinstance(default, tuple):
        inner = args[0] if args else (type(default[0]) if default else float)
        return (float if inner is float else inner), "+"
    if typing.get_origin(hint) in (typing.Union, types.UnionType):
        for t in (float, int):
            if t in args:
                return t, None
        return str, None
    if hint in (int, float):
        return hint, None
    return str, None


def cli(main, argv=None) -> dict:
    """Run an example's ``main`` from the command line, in the paper style.

    One option per keyword (``--out``, ``--quick``, ``--cache-dir``, …), typed from its
    annotations; booleans get ``--flag/--no-flag``. In a Jupyter kernel the defaults
    are used (the kernel's own argv is not ours) and the inline backend is kept;
    elsewhere Agg. Prints the returned numbers and the files written.

    Parameters
    ----------
    main : callable
        The example's ``main``, keyword arguments with defaults.
    argv : list of str, optional
        Default: ``sys.argv[1:]``.

    Returns
    -------
    dict
        What ``main`` returned.
    """
    hints = typing.get_type_hints(main)
    doc = (inspect.getmodule(main).__doc__ or "").strip() or None
    p = argparse.ArgumentParser(description=doc)
    for name, par in inspect.signature(main).parameters.items():
        flag = "--" + name.replace("_", "-")
        if isinstance(par.default, bool):
            p.add_argument(flag, dest=name, action=argparse.BooleanOptionalAction, default=par.default)
            continue
        kind, nargs = _arg_type(hints.get(name), par.default)
        p.add_argument(flag, dest=name, type=kind, nargs=nargs, default=par.default,
                       help=f"default: {par.default!r}")
    args = p.parse_args([] if in_notebook() else argv)
    kwargs = {k: (tuple(v) if isinstance(v, list) else v) for k, v in vars(args).items()}
    if not in_notebook():
        import matplotlib

        matplotlib.use("Agg")  # a script writes files; a notebook keeps its inline backend
    with plotting.style():
        numbers = main(**kwargs)
    for k, v in numbers.items():
        if k != "files":
            print(f"{k}: {json.dumps(jsonable(v))}")
    for f in numbers.get("files", []):
        print(f"wrote {f}")
    return numbers


# --------------------------------------------------------------------------- dissipation maps
# map_grid and fields_on_grid live in softridge.plotting (used by plot_field too)
map_grid = plotting.map_grid
fields_on_grid = plotting.fields_on_grid


def even_fraction(fields, name: str = "power_density") -> float:
    """‖f(X) + f(−X)‖₁ / (2‖f‖₁) over the sample lines: how far a field is from odd in X.

    0 for a field odd in X (the elastic power density, n = 0), > 0 where the
    travelling wave breaks the symmetry.

    Parameters
    ----------
    fields : DissipationFields
    name : str
        The field (default ``"power_density"``).

    Returns
    -------
    float

    Raises
    ------
    ValueError
        When the sample lines are not symmetric in X.
    """
    f = getattr(fields, name)
    if not np.allclose(fields.X, -fields.X[:, ::-1]):
        raise ValueError("the sample lines are not symmetric in X")
    return float(np.abs(f + f[:, ::-1]).sum() / (2.0 * np.abs(f).sum()))
