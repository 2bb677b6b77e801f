"""`sweep`: outputs over a grid of (s, θ_S, n, I_m), as an ``xarray.Dataset``.

What a sweep computes is only what it was asked for:

* linear-theory outputs (``beta_linear``, ``beta_hat_inf``, ``ridge_height_linear``)
  need no static solve;
* one static solve per (s, θ_S, I_m) serves every n (n enters only the kernel of
  eq. beta_num), and h_r alone never builds the dissipation sampling;
* along s (each θ_S, I_m) a scene starts from its neighbour's solution
  (`solve_ridge(initial_guess=…)`), not from rest;
* with ``cache_dir`` every scene's solution and outputs go to disk as soon as they
  are computed (`cache.SceneCache`): a rerun, an interrupted sweep or another figure
  reuses them, and asks only for what is missing (a new n reuses the stored solution).

Parallel: scenes of one (θ_S, I_m) chain in s; chains (split into contiguous
segments when there are fewer chains than workers) run on local processes
(``concurrent.futures``, spawned, float64) or on a Dask ``distributed.Client``.
"""

from __future__ import annotations

import concurrent.futures as cf
import dataclasses
import json
import math
import multiprocessing
import numbers
import os
import time
from pathlib import Path

import numpy as np

from .cache import SceneCache, scene_key
from .checks import validate_n
from .dissipation import Sampling, sampling_for
from .errors import SolverError
from .materials import as_material
from .resolution import Resolution, get_resolution, tip_element_size
from .scene import Scene, as_scene, check_s, check_theta, surface_energy_ratio
from .solution import RidgeSolution

STATIC_OUTPUTS = ("ridge_height", "tip_angle", "profile")
LINEAR_OUTPUTS = ("beta_linear", "beta_hat_inf", "ridge_height_linear")
OUTPUTS = STATIC_OUTPUTS + ("beta",) + LINEAR_OUTPUTS
PROFILE_POINTS = 200


# ---------------------------------------------------------------------------
# one scene (runs in a worker)


@dataclasses.dataclass(frozen=True)
class SceneTask:
    """Everything a worker needs for one static scene (picklable)."""

    params: Scene
    resolution: Resolution
    static: tuple  # requested static outputs
    ns: tuple  # exponents for β (empty: no dissipation)
    sampling: Sampling | None
    cache_root: str | None
    version: str
    retry_failed: bool = False  # recompute a scene whose failure is cached

    @property
    def key(self) -> str:
        return scene_key(self.params, self.resolution, self.version)


@dataclasses.dataclass(frozen=True)
class SceneResult:
    outputs: dict  # JSON-able: scalars, profile, β per n
    solution: RidgeSolution | None  # for the next scene's warm start
    solved: bool  # a static solve ran (not from the cache)
    from_cache: bool  # every requested output came from the cache
    error: str | None = None


def _beta_key(sampling: Sampling, n: float) -> str:
    return f"beta[{sampling.lines_per_octave},{sampling.points},{sampling.first_depth!r}][n={n!r}]"


def _missing(task: SceneTask, stored: dict) -> tuple[list, list]:
    if "failure" in stored and not task.retry_failed:
        return [], []  # a cached failure: nothing to compute unless asked to retry
    static = [o for o in task.static if (o if o != "profile" else f"profile[{PROFILE_POINTS}]") not in stored]
    if "ridge_height" not in stored and task.ns:
        static.append("ridge_height")  # every scene records its static numbers
    ns = [n for n in task.ns if _beta_key(task.sampling, n) not in stored]
    return static, ns


def _static_record(sol: RidgeSolution) -> dict:
    return {
        "ridge_height": sol.ridge_height,
        "ridge_height_error": sol.error_estimate,
        "tip_angle": sol.tip_angle,
        "dofs": sol.dofs,
        "solve_time": sol.wall_time,
        "newton_iterations": sol.newton_iterations,
        "warm_start": bool(sol.timings.get("warm_start", False)),
    }


def surface_samples(sol: RidgeSolution, points: int = PROFILE_POINTS) -> dict:
    """The free surface at ``points`` reference positions from the tip to the wall,
    geometric from the tip element outwards (the tip is where the profile bends)."""
    prof = sol.surface_profile()
    X = np.concatenate([[0.0], np.geomspace(tip_element_size(sol.scene, get_resolution(sol.resolution)),
                                            sol.mesh.width, points - 1)])
    return {"X": X.tolist(), "x": np.interp(X, prof["X"], prof["x"]).tolist(),
            "y": np.interp(X, prof["X"], prof["y"]).tolist()}


def _start_solution(start, cache: SceneCache | None):
    """The neighbour's solution: handed on, or loaded from the cache by its key."""
    if isinstance(start, SceneResult):
        start = start.solution
    if isinstance(start, str):
        return cache.solution(start) if cache is not None else None
    return start


def run_scene(task: SceneTask, start=None) -> SceneResult:
    """Compute what ``task`` is missing; ``start`` is the neighbour (a solution, a
    SceneResult, a cache key, or None) used only if a static solve is needed."""
    from .beta import beta
    from .ridge import solve_ridge

    cache = SceneCache(task.cache_root) if task.cache_root else None
    stored = cache.outputs(task.key) if cache else {}
    static, ns = _missing(task, stored)
    if not static and not ns:
        if "failure" in stored:
            return SceneResult(stored, None, solved=False, from_cache=True, error=stored["failure"])
        return SceneResult(stored, cache.solution(task.key), solved=False, from_cache=True)  # the next scene's start
    sol = cache.solution(task.key) if cache else None
    solved = sol is None
    p = task.params
    try:
        if sol is None:
            sol = solve_ridge(p, resolution=task.resolution, initial_guess=_start_solution(start, cache))
        new = _static_record(sol)
        if "profile" in static:
            new[f"profile[{PROFILE_POINTS}]"] = surface_samples(sol)
        if ns:
            res = beta(p, n=ns, solution=sol, sampling=task.sampling)
            for n, b, e in zip(res.n, res.beta, res.error_estimate, strict=True):
                new[_beta_key(task.sampling, n)] = [b, e]
    except (SolverError, FloatingPointError) as err:
        message = f"{type(err).__name__}: {err}"
        if cache:  # a rerun reports it without solving again (retry_failed=True solves again)
            cache.store(task.key, {"failure": message})
        return SceneResult(stored, None, solved=True, from_cache=False, error=message)
    if cache:
        cache.store(task.key, new, sol if solved else None)
    return SceneResult(stored | new, sol, solved=solved, from_cache=False)  # the next scene's start


def _init_worker() -> None:
    from ._config import enable_x64

    enable_x64()  # the user asked for a sweep: its worker processes compute in float64


def run_scene_in_worker(task: SceneTask, start=None) -> SceneResult:
    """`run_scene` in a Dask worker process, which has to be switched to float64 first."""
    _init_worker()
    return run_scene(task, start)


# ---------------------------------------------------------------------------
# validation


def _values(name: str, values, check) -> tuple:
    arr = np.atleast_1d(np.asarray(values, dtype=object))
    if arr.ndim != 1 or arr.size == 0:
        raise ValueError(f"{name} must be one value or a non-empty 1-D sequence, got {values!r}")
    out = tuple(check(v) for v in arr)
    if len(set(out)) != len(out):
        raise ValueError(f"{name} has repeated values: {values!r}")
    return out


def _check_outputs(outputs, n) -> tuple:
    if isinstance(outputs, str):
        outputs = (outputs,)
    outputs = tuple(outputs)
    bad = [o for o in outputs if o not in OUTPUTS]
    if bad or not outputs:
        raise ValueError(f"outputs must be a non-empty selection of {OUTPUTS}, got {outputs!r}")
    needs_n = [o for o in outputs if o in ("beta", "beta_linear", "beta_hat_inf")]
    if needs_n and n is None:
        raise ValueError(f"outputs {needs_n} need the exponents n (n ∈ (0, 1))")
    return outputs


def cached_solution(s, theta_s, model: str = "neo-hookean", I_m=None, resolution="default", *, cache_dir):
    """The `RidgeSolution` a sweep stored in ``cache_dir`` for this scene, or None."""
    from . import __version__

    params = as_scene(s, theta_s, model=model, I_m=I_m)
    return SceneCache(Path(cache_dir)).solution(scene_key(params, get_resolution(resolution), __version__))


def _check_workers(workers, client):
    if client is not None:
        if not (hasattr(client, "submit") and hasattr(client, "gather")):
            raise TypeError(f"client must be a dask.distributed.Client, got {type(client).__name__}")
        return None
    if workers is None:
        return None
    if isinstance(workers, bool) or not isinstance(workers, numbers.Integral) or workers < 1:
        raise ValueError(f"workers must be an integer ≥ 1 or None (one per CPU core), got {workers!r}")
    return int(workers)


# ---------------------------------------------------------------------------
# the sweep


def sweep(
    s,
    theta_s,
    n=None,
    I_m=None,
    model: str = "neo-hookean",
    outputs=("ridge_height", "beta"),
    resolution="default",
    sampling=None,
    progress: bool = True,
    client=None,
    cache_dir=None,
    workers: int | None = None,
    on_failure: str = "raise",
    retry_failed: bool = False,
):
    """Requested outputs over the grid s × θ_S (degrees) × n × I_m, as an ``xarray.Dataset``.

    outputs ⊂ {"ridge_height" (+ ridge_height_error), "tip_angle", "profile" (free
    surface: profile_X, profile_x, profile_y over profile_point), "beta" (+ beta_error),
    "beta_linear", "beta_hat_inf", "ridge_height_linear"}. Dimensions: s, theta_s, then
    I_m (model="gent" only) and n (when given). ``converged`` (int8) is 0 where a scene
    failed; with on_failure="raise" (default) a failure raises SolverError once the
    other running scenes have finished and been cached, with on_failure="record" its
    values are NaN, ``converged`` 0 and the message in ``attrs["failures"]``.

    ``workers``: local processes (None: one per CPU core, at most one per scene to
    compute; 1: in this process). ``client``: a dask.distributed.Client instead.
    ``cache_dir``: keep solutions and outputs on disk (reruns and resumes reuse them).
    Failures are cached too: a rerun reports them without solving again, unless
    ``retry_failed=True``.
    ``sampling`` (β) defaults to the preset named like ``resolution``.
    """
    import xarray as xr

    from . import __version__, linear

    t_start = time.perf_counter()
    s_vals = _values("s", s, check_s)
    theta_vals = _values("theta_s", theta_s, check_theta)
    if model == "gent":
        if I_m is None:
            raise ValueError("I_m is required for model='gent' (allowed range I_m > 0)")
        im_vals = _values("I_m", I_m, lambda v: as_material(model="gent", I_m=v).I_m)
    else:
        as_material(model=model, I_m=I_m)  # names model or a stray I_m
        im_vals = (None,)
    outputs = _check_outputs(outputs, n)
    n_vals = () if n is None else _values("n", n, validate_n)
    res = get_resolution(resolution)
    smp = sampling_for(res, sampling)
    if on_failure not in ("raise", "record"):
        raise ValueError(f"on_failure must be 'raise' or 'record', got {on_failure!r}")
    if not isinstance(retry_failed, bool):
        raise ValueError(f"retry_failed must be True or False, got {retry_failed!r}")
    workers = _check_workers(workers, client)
    cache = None if cache_dir is None else SceneCache(Path(cache_dir))
    materials = {im: as_material(model=model, I_m=im) for im in im_vals}

    static = tuple(o for o in outputs if o in STATIC_OUTPUTS)
    ns = n_vals if "beta" in outputs else ()
    chains = []  # one per (θ_S, I_m): its tasks in increasing s
    if static or ns:
        for th in theta_vals:
            for im in im_vals:
                chains.append([SceneTask(Scene(sv, th, materials[im]), res, static, ns,
                                         smp if ns else None, str(cache.root) if cache else None, __version__,
                                         bool(retry_failed))
                               for sv in sorted(s_vals)])
    results, stats = _run(chains, cache, workers, client, progress, on_failure)

    # --- the dataset
    dims = ["s", "theta_s"] + (["I_m"] if model == "gent" else [])
    coords = {"s": list(s_vals), "theta_s": list(theta_vals)}
    if model == "gent":
        coords["I_m"] = list(im_vals)
    if n_vals:
        coords["n"] = list(n_vals)
    shape = tuple(len(coords[d]) for d in dims)
    data = {}

    def grid(extra=()):
        return np.full(shape + tuple(extra), np.nan)

    def index(task):
        p = task.params
        i = (s_vals.index(p.s), theta_vals.index(p.theta_s))
        return i + ((im_vals.index(p.I_m),) if model == "gent" else ())

    failures = []
    if chains:
        converged = np.zeros(shape, np.int8)
        cols = {k: grid() for k in ("ridge_height", "ridge_height_error", "tip_angle", "solve_time")}
        beta_vals, beta_errs = grid((len(ns),)), grid((len(ns),))
        prof = {k: grid((PROFILE_POINTS,)) for k in "Xxy"}
        for task, r in results.items():
            i = index(task)
            if r.error is not None:
                failures.append({"s": task.params.s, "theta_s": task.params.theta_s, "I_m": task.params.I_m,
                                 "error": r.error})
                continue
            converged[i] = 1
            for k in cols:
                cols[k][i] = r.outputs[k]
            if "profile" in static:
                for k in "Xxy":
                    prof[k][i] = r.outputs[f"profile[{PROFILE_POINTS}]"][k]
            for j, nv in enumerate(ns):
                beta_vals[i + (j,)], beta_errs[i + (j,)] = r.outputs[_beta_key(smp, nv)]
        data["converged"] = (dims, converged)
        wanted = [k for k in ("ridge_height", "tip_angle") if k in static] or ["ridge_height"]
        if "ridge_height" in wanted:
            wanted.append("ridge_height_error")
        for k in wanted + ["solve_time"]:
            data[k] = (dims, cols[k])
        if ns:
            data["beta"] = (dims + ["n"], beta_vals)
            data["beta_error"] = (dims + ["n"], beta_errs)
        if "profile" in static:
            for k in "Xxy":
                data[f"profile_{k}"] = (dims + ["profile_point"], prof[k])
    g = surface_energy_ratio(np.array(theta_vals, float))
    S = np.array(s_vals)
    if "beta_linear" in outputs:
        data["beta_linear"] = (["s", "theta_s", "n"], np.asarray(linear.beta_hat(
            S[:, None, None], np.array(n_vals)[None, None, :], g[None, :, None])))
    if "beta_hat_inf" in outputs:
        data["beta_hat_inf"] = (["theta_s", "n"], np.asarray(linear.beta_hat_inf(
            np.array(n_vals)[None, :], g[:, None])))
    if "ridge_height_linear" in outputs:
        data["ridge_height_linear"] = (["s", "theta_s"], np.asarray(linear.ridge_height(S[:, None], g[None, :])))
    ds = xr.Dataset(data, coords=coords | {"gamma_ratio": ("theta_s", g)})
    ds.attrs.update(
        model=model,
        resolution=res.name,
        sampling=json.dumps(dataclasses.asdict(smp)) if ns else "",
        softridge_version=__version__,
        scenes=sum(len(c) for c in chains),
        solved=stats["solved"],
        from_cache=stats["from_cache"],
        warm_starts=stats["warm_starts"],
        failed=len(failures),
        failures=json.dumps(failures),
        workers=stats["workers"],
        wall_time_s=time.perf_counter() - t_start,
    )
    _describe(ds)
    return ds


def _describe(ds) -> None:
    text = {
        "ridge_height": ("h_r/H", "ridge height: vertical displacement of the contact line"),
        "ridge_height_error": ("h_r/H", "|h_r − h_r(one level coarser)|"),
        "tip_angle": ("degree", "measured solid opening angle at the tip"),
        "solve_time": ("s", "wall time of the static solve"),
        "beta": ("1", "dissipation factor β, eq. (beta_num)"),
        "beta_error": ("1", "error estimate of β (mesh + sampling + tip law)"),
        "beta_linear": ("1", "linear theory β̂, eq. (beta_lin)"),
        "beta_hat_inf": ("1", "half-space linear theory β̂_∞"),
        "ridge_height_linear": ("h_r/H", "linear-theory ridge height"),
        "converged": ("1", "1 where the scene converged"),
        "profile_X": ("H", "reference position along the free surface"),
        "profile_x": ("H", "deformed horizontal position of the free surface"),
        "profile_y": ("H", "deformed height of the free surface above the base"),
    }
    for name, (units, long_name) in text.items():
        if name in ds:
            ds[name].attrs.update(units=units, long_name=long_name)
    ds["s"].attrs.update(long_name="s = γ_s/(GH)")
    ds["theta_s"].attrs.update(units="degree", long_name="solid angle θ_S")


# ---------------------------------------------------------------------------
# execution


def _scene_cost(task: SceneTask) -> float:
    """Relative cost of a scene: a fixed part (JIT compilation, β) plus a part that grows
    with its base mesh (measured at default: ~5 s at 150 base elements, ~7.5 s at 600)."""
    from .resolution import scene_mesh

    return 1.0 + scene_mesh(task.params, task.resolution).n_elements / 600.0


def _segments(chains: list, parts: int) -> list:
    """Split chains into ≥ ``parts`` contiguous segments of about equal estimated cost
    (each segment's first scene starts cold, or from its neighbour in the cache)."""
    if len(chains) >= parts:
        return [list(c) for c in chains]
    per = math.ceil(parts / len(chains))
    out = []
    for c in chains:
        k = min(per, len(c))
        cost = np.cumsum([_scene_cost(task) for task, _ in c])
        cuts = np.searchsorted(cost, cost[-1] * np.arange(1, k) / k)
        bounds = [0, *sorted(set(int(x) + 1 for x in cuts)), len(c)]
        out += [c[a:b] for a, b in zip(bounds[:-1], bounds[1:], strict=True) if b > a]
    return out


def _progress_bar(total: int, enabled: bool):
    from tqdm.auto import tqdm

    return tqdm(total=total, disable=not enabled, unit="scene", desc="softridge sweep", leave=True)


def _run(chains, cache, workers, client, progress, on_failure):
    """Run every chain; returns ({task: SceneResult}, counters)."""
    results = {}
    stats = {"solved": 0, "from_cache": 0, "warm_starts": 0, "workers": 0}
    if not chains:
        return results, stats
    pending = []  # chains of tasks that need a worker, each with its neighbour's cache key
    failed = []
    for chain in chains:
        todo, previous = [], None
        for task in chain:
            stored = cache.outputs(task.key) if cache else {}
            missing = _missing(task, stored)
            if cache and not any(missing):
                results[task] = SceneResult(stored, None, solved=False, from_cache=True, error=stored.get("failure"))
                stats["from_cache"] += 1
                if "failure" in stored:
                    failed.append((task, stored["failure"]))
            else:
                todo.append((task, previous))
            previous = task.key if cache else None
        if todo:
            pending.append(todo)
    total = sum(len(c) for c in pending)
    if workers is None and client is None:
        workers = max(1, min(os.cpu_count() or 1, total))
    bar = _progress_bar(total, progress)

    def record(task, r: SceneResult):
        results[task] = r
        stats["solved"] += int(r.solved)
        stats["from_cache"] += int(r.from_cache)
        stats["warm_starts"] += int(bool(r.outputs.get("warm_start")) and r.solved)
        if r.error is not None:
            failed.append((task, r.error))
        bar.update(1)
        bar.set_postfix_str(f"s={task.params.s:.3g} θ={task.params.theta_s:g}")

    try:
        if client is not None:
            stats["workers"] = len(client.scheduler_info().get("workers", {})) or 1
            _run_dask(client, _segments(pending, stats["workers"]), record)
        elif workers == 1 or total <= 1:
            stats["workers"] = 1
            for chain in pending:
                start = chain[0][1]
                for task, _ in chain:
                    r = run_scene(task, start)
                    record(task, r)
                    start = r.solution if r.solution is not None else (task.key if cache else None)
        else:
            stats["workers"] = workers
            _run_processes(workers, _segments(pending, workers), record)
    finally:
        bar.close()
    if failed and on_failure == "raise":
        task, message = failed[0]
        raise SolverError(
            f"{len(failed)} scene(s) of the sweep failed; first at s={task.params.s}, theta_s={task.params.theta_s}"
            f"{'' if task.params.I_m is None else f', I_m={task.params.I_m}'}: {message}",
            {"failures": [(t.params.to_dict(), m) for t, m in failed],
             "suggestion": "pass on_failure='record' to keep the converged scenes (NaN and converged = 0 "
                           "elsewhere), narrow the range, or use resolution='coarse' to inspect the scene"},
        )
    return results, stats


def _run_processes(workers: int, segments: list, record) -> None:
    """One future per scene; a segment's next scene is submitted when the previous one
    is done, with the previous solution as its start (that is the only dependency)."""
    ctx = multiprocessing.get_context("spawn")  # JAX is multithreaded: fork is unsafe
    with cf.ProcessPoolExecutor(max_workers=workers, mp_context=ctx, initializer=_init_worker) as pool:
        running = {}

        def submit(seg_index, position, start):
            task = segments[seg_index][position][0]
            running[pool.submit(run_scene, task, start)] = (seg_index, position)

        for k, seg in enumerate(segments):
            submit(k, 0, seg[0][1])
        try:
            while running:
                done, _ = cf.wait(running, return_when=cf.FIRST_COMPLETED)
                for fut in done:
                    k, pos = running.pop(fut)
                    task = segments[k][pos][0]
                    r = fut.result()
                    record(task, r)
                    if pos + 1 < len(segments[k]):
                        start = r.solution if r.solution is not None else (task.key if task.cache_root else None)
                        submit(k, pos + 1, start)
        except BaseException:
            for fut in running:
                fut.cancel()
            raise


def _run_dask(client, pending: list, record) -> None:
    """Each scene a Dask task that depends on its neighbour's future (Dask schedules)."""
    from distributed import as_completed

    futures = {}
    for chain in pending:
        previous = chain[0][1]
        for task, _ in chain:
            fut = client.submit(run_scene_in_worker, task, previous, pure=False)
            futures[fut] = task
            previous = fut
    for fut in as_completed(list(futures)):
        record(futures[fut], fut.result())


# ---------------------------------------------------------------------------
# configuration files and saving

CONFIG_KEYS = ("s", "theta_s", "n", "I_m", "model", "outputs", "resolution", "sampling", "cache_dir", "workers",
               "on_failure", "retry_failed", "out")


def _axis(name: str, value):
    """A list, one number, or a table {geomspace|linspace = [start, stop, count]}."""
    if isinstance(value, dict):
        if len(value) != 1 or next(iter(value)) not in ("geomspace", "linspace"):
            raise ValueError(f"{name}: a table must be {{geomspace = [start, stop, count]}} or "
                             f"{{linspace = [start, stop, count]}}, got {value!r}")
        kind, spec = next(iter(value.items()))
        if not (isinstance(spec, list) and len(spec) == 3 and isinstance(spec[2], int) and spec[2] >= 1):
            raise ValueError(f"{name}.{kind} must be [start, stop, count] with an integer count ≥ 1, got {spec!r}")
        return getattr(np, kind)(float(spec[0]), float(spec[1]), spec[2]).tolist()
    return value


def load_config(path) -> dict:
    """Keyword arguments of `sweep` (plus ``out``) from a TOML file; relative paths
    are taken relative to the file. Unknown keys are an error (a typo is not ignored)."""
    import tomllib

    path = Path(path)
    with path.open("rb") as f:
        try:
            cfg = tomllib.load(f)
        except tomllib.TOMLDecodeError as err:
            raise ValueError(f"{path}: not valid TOML: {err}") from None
    unknown = sorted(set(cfg) - set(CONFIG_KEYS))
    if unknown:
        raise ValueError(f"{path}: unknown keys {unknown}; allowed: {list(CONFIG_KEYS)}")
    for k in ("s", "theta_s"):
        if k not in cfg:
            raise ValueError(f"{path}: {k!r} is required")
    for k in ("s", "theta_s", "n", "I_m"):
        if k in cfg:
            cfg[k] = _axis(k, cfg[k])
    for k in ("cache_dir", "out"):
        if k in cfg:
            cfg[k] = str(path.parent / cfg[k])
    return cfg


def save_sweep(ds, path) -> Path:
    """Write a sweep's Dataset: ``.nc`` → NetCDF, ``.zarr`` → zarr (needs the zarr package)."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    if path.suffix == ".zarr":
        ds.to_zarr(path, mode="w")
    elif path.suffix == ".nc":
        ds.to_netcdf(path)
    else:
        raise ValueError(f"out must end in .nc (NetCDF) or .zarr, got {str(path)!r}")
    return path


def load_sweep(path):
    """The Dataset saved by `save_sweep` (loaded into memory; the file is closed)."""
    import xarray as xr

    path = Path(path)
    opener = xr.open_zarr if path.suffix == ".zarr" else xr.open_dataset
    with opener(path) as ds:
        return ds.load()
