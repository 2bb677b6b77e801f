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
  reuses them, and asks only for what is missing (a new n reuses the stored solution);
  a scene that another process is computing into the same cache is waited for, not
  solved twice (`cache.SceneCache.claim`).

Parallel: scenes of one (θ_S, I_m) chain in s; chains (split into contiguous
segments when there are fewer chains than workers) run on local processes
(``concurrent.futures``, spawned, float64) or on a Dask ``distributed.Client``.
Where spawned workers cannot start (a script read from standard input, a script that
calls `sweep` outside ``if __name__ == "__main__":``), the sweep says so once
(`ParallelFallbackWarning`) and runs in this process.

Failures: a scene the solver refuses (`SolverError`) is cached as a failure; any other
exception of a scene is recorded too (its type, message and where it was raised, with
a warning) but not cached, so a rerun tries again. Everything the input alone decides
(types, ranges, the output suffix, a cache directory that cannot be written) is refused
before any scene is computed.
"""

from __future__ import annotations

import concurrent.futures as cf
import dataclasses
import importlib.util
import json
import math
import multiprocessing
import numbers
import os
import re
import time
import traceback
import warnings
from collections.abc import Mapping
from concurrent.futures.process import BrokenProcessPool
from pathlib import Path

import jax
import numpy as np

from .cache import SceneCache, scene_key
from .checks import validate_n
from .dissipation import Sampling, sampling_for
from .errors import ParallelFallbackWarning, SolverError
from .materials import as_material
from .processes import check_workers, init_worker, pool_unavailable, spawn_pool
from .resolution import Resolution, get_resolution, tip_element_size
from .scene import Scene, as_scene, check_s, check_theta, surface_energy_ratio
from .solution import RidgeSolution

STATIC_OUTPUTS = ("ridge_height", "tip_angle", "profile")
LINEAR_OUTPUTS = ("beta_linear", "beta_hat_inf", "ridge_height_linear")
# "dissipation": D(U) of `force_velocity.dissipation_force` for a rheology, over a U dimension
OUTPUTS = STATIC_OUTPUTS + ("beta", "dissipation") + LINEAR_OUTPUTS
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
    # (rheology, speeds U [m/s], H [m]) for "dissipation"; one per sweep, so not part of a
    # task's identity (a Prony series holds arrays, which do not hash)
    force: tuple | None = dataclasses.field(default=None, compare=False)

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
    unexpected: bool = False  # the error is not a refusal of the solver (not cached)


def _beta_key(sampling: Sampling, n: float) -> str:
    return f"beta[{sampling.lines_per_octave},{sampling.points},{sampling.first_depth!r}][n={n!r}]"


def _rheology_key(rheology) -> str:
    """The rheology's law and parameters, to the last bit, as a cache key."""
    leaves = [np.asarray(x, float).ravel().tolist() for x in jax.tree_util.tree_leaves(rheology)]
    return f"{type(rheology).__name__}{[[float(v).hex() for v in x] for x in leaves]}"


def _dissipation_key(sampling: Sampling, force: tuple, U: float) -> str:
    rheology, _, H = force
    return (f"dissipation[{sampling.lines_per_octave},{sampling.points},{sampling.first_depth!r}]"
            f"[{_rheology_key(rheology)}][H={H!r}][U={U!r}]")


def _missing(task: SceneTask, stored: dict) -> tuple[list, list, list]:
    if "failure" in stored and not task.retry_failed:
        return [], [], []  # a cached failure: nothing to compute unless asked to retry
    static = [o for o in task.static if (o if o != "profile" else f"profile[{PROFILE_POINTS}]") not in stored]
    if "ridge_height" not in stored and (task.ns or task.force):
        static.append("ridge_height")  # every scene records its static numbers
    ns = [n for n in task.ns if _beta_key(task.sampling, n) not in stored]
    speeds = [] if task.force is None else [u for u in task.force[1]
                                            if _dissipation_key(task.sampling, task.force, u) not in stored]
    return static, ns, speeds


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
    cache = SceneCache(task.cache_root) if task.cache_root else None
    if cache is None:
        return _compute_scene(task, start, None)
    with cache.claim(task.key):  # another process computing this scene: wait, then read what it stored
        return _compute_scene(task, start, cache)


def _compute_scene(task: SceneTask, start, cache: SceneCache | None) -> SceneResult:
    from .beta import beta
    from .force_velocity import dissipation_force
    from .ridge import solve_ridge

    stored = cache.outputs(task.key) if cache else {}
    static, ns, speeds = _missing(task, stored)
    if not static and not ns and not speeds:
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
        if speeds:
            rheology, _, H = task.force
            fv = dissipation_force(p, rheology, speeds, H=H, solution=sol, sampling=task.sampling)
            for j, u in enumerate(speeds):
                new[_dissipation_key(task.sampling, task.force, u)] = [
                    float(fv.dissipation[j]), float(fv.delta_cos[j]), float(fv.delta_cos_error[j]),
                    float(fv.loss_tangent[j])]
    except (SolverError, FloatingPointError) as err:
        message = f"{type(err).__name__}: {err}"
        if cache:  # a rerun reports it without solving again (retry_failed=True solves again)
            cache.store(task.key, {"failure": message})
        return SceneResult(stored, None, solved=True, from_cache=False, error=message)
    except Exception as err:  # not a refusal of the solver: recorded with where it came from, never cached
        return SceneResult(stored, None, solved=True, from_cache=False, error=_describe_exception(err),
                           unexpected=True)
    if cache:
        cache.store(task.key, new, sol if solved else None)
    return SceneResult(stored | new, sol, solved=solved, from_cache=False)  # the next scene's start


def _describe_exception(err: BaseException) -> str:
    """``Type: message (at file:line in function)`` — the innermost frame of the traceback."""
    text = f"{type(err).__name__}: {err}"
    frames = traceback.extract_tb(err.__traceback__)
    if frames:
        f = frames[-1]
        text += f" (at {os.path.basename(f.filename)}:{f.lineno} in {f.name})"
    return text


def run_scene_in_worker(task: SceneTask, start=None) -> SceneResult:
    """`run_scene` in a Dask worker process, which has to be switched to float64 first."""
    init_worker()
    return run_scene(task, start)


# ---------------------------------------------------------------------------
# validation


class _Invalid(ValueError):
    """A bad argument of `sweep`, with the key it belongs to (`load_config` adds the file and line)."""

    def __init__(self, key: str, message: str):
        super().__init__(message)
        self.key = key


def _is_number(x) -> bool:
    return isinstance(x, numbers.Real) and not isinstance(x, bool)


def _values(name: str, values, check) -> tuple:
    if isinstance(values, (str, bytes, Mapping)) or values is None:
        values = [values]  # one (bad) value: the check names it
    try:
        arr = np.atleast_1d(np.asarray(values, dtype=object))
    except (TypeError, ValueError):
        raise _Invalid(name, f"{name} must be one value or a non-empty 1-D sequence, got {values!r}") from None
    if arr.ndim != 1 or arr.size == 0:
        raise _Invalid(name, f"{name} must be one value or a non-empty 1-D sequence, got {values!r}")
    try:
        out = tuple(check(v) for v in arr)
    except (ValueError, TypeError) as err:
        raise _Invalid(name, str(err)) from None
    if len(set(out)) != len(out):
        raise _Invalid(name, f"{name} has repeated values: {values!r}")
    return out


def _check_outputs(outputs, n, rheology=None) -> tuple:
    if isinstance(outputs, str):
        outputs = (outputs,)
    what = f"outputs must be one of {OUTPUTS} or a non-empty list of them"
    if outputs is None or isinstance(outputs, (bytes, Mapping)):
        raise _Invalid("outputs", f"{what}, got {outputs!r}")
    try:
        outputs = tuple(outputs)
    except TypeError:
        raise _Invalid("outputs", f"{what}, got {outputs!r}") from None
    bad = [o for o in outputs if not (isinstance(o, str) and o in OUTPUTS)]
    if bad or not outputs:
        raise _Invalid("outputs", f"{what}, got {outputs!r}")
    outputs = tuple(dict.fromkeys(outputs))  # each once, in the order given
    needs_n = [o for o in outputs if o in ("beta", "beta_linear", "beta_hat_inf")]
    if needs_n and n is None:
        raise _Invalid("outputs", f"outputs {needs_n} need the exponents n (n ∈ (0, 1))")
    if "dissipation" in outputs and rheology is None:
        raise _Invalid("outputs", "output 'dissipation' needs rheology=, U= (speeds, m/s) and H= (m)")
    return outputs


def _check_path(name: str, value) -> Path:
    if isinstance(value, bool) or not isinstance(value, (str, os.PathLike)) or not os.fspath(value):
        raise _Invalid(name, f"{name} must be a non-empty path (str or os.PathLike), got {value!r}")
    return Path(value)


def check_out_path(out, name: str = "out") -> Path:
    """The path a sweep is saved to, checked before anything is computed.

    Parameters
    ----------
    out : str or os.PathLike
        A file ending in ``.nc`` (NetCDF) or ``.zarr``.
    name : str
        How the message names the parameter (``"out"``, ``"--out"``).

    Returns
    -------
    Path

    Raises
    ------
    ValueError
        Naming ``name``, for anything else (and for ``.zarr`` without the zarr package).

    Example
    -------
    >>> check_out_path("beta.nc").suffix
    '.nc'
    """
    try:
        path = _check_path(name, out)
    except _Invalid as err:
        raise ValueError(str(err)) from None
    if path.suffix not in (".nc", ".zarr"):
        raise ValueError(f"{name} must end in .nc (NetCDF) or .zarr, got {str(path)!r}")
    if path.suffix == ".zarr" and importlib.util.find_spec("zarr") is None:
        raise ValueError(f"{name}: writing {str(path)!r} (a .zarr store) needs the zarr package "
                         "(pip install zarr); or end it in .nc")
    return path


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
    try:
        return check_workers(workers)
    except ValueError as err:
        raise _Invalid("workers", str(err)) from None


@dataclasses.dataclass(frozen=True)
class _Arguments:
    s: tuple
    theta_s: tuple
    I_m: tuple
    n: tuple
    outputs: tuple
    resolution: Resolution
    sampling: Sampling
    cache: SceneCache | None
    workers: int | None
    materials: dict
    force: tuple | None  # (rheology, U, H) for "dissipation"


def _arguments(s, theta_s, n, I_m, model, outputs, resolution, sampling, progress, client, cache_dir, workers,
               on_failure, retry_failed, rheology=None, U=None, H=None) -> _Arguments:
    """Every argument of `sweep` checked (no compute); `_Invalid` names the key."""

    def keyed(key, check, *args):
        try:
            return check(*args)
        except _Invalid:
            raise
        except ValueError as err:
            raise _Invalid(key, str(err)) from None

    s_vals = _values("s", s, check_s)
    theta_vals = _values("theta_s", theta_s, check_theta)
    if model == "gent":
        if I_m is None:
            raise _Invalid("I_m", "I_m is required for model='gent' (allowed range I_m > 0)")
        im_vals = _values("I_m", I_m, lambda v: as_material(model="gent", I_m=v).I_m)
    else:
        keyed("model" if I_m is None else "I_m", lambda: as_material(model=model, I_m=I_m))  # a stray I_m
        im_vals = (None,)
    outputs = _check_outputs(outputs, n, rheology)
    n_vals = () if n is None else _values("n", n, validate_n)
    force = None
    if "dissipation" in outputs:
        from .force_velocity import check_speeds
        from .rheology import check_rheology

        rheology = keyed("rheology", check_rheology, rheology)
        if U is None or H is None:
            raise _Invalid("U" if U is None else "H", "output 'dissipation' needs U= (speeds, m/s) and H= (m)")
        speeds = tuple(float(u) for u in keyed("U", check_speeds, U))
        if len(set(speeds)) != len(speeds):
            raise _Invalid("U", f"U has repeated values: {list(speeds)}")
        if not (_is_number(H) and math.isfinite(H) and H > 0):
            raise _Invalid("H", f"H (the layer thickness, m) must be a finite number > 0, got {H!r}")
        force = (rheology, speeds, float(H))
    elif rheology is not None or U is not None or H is not None:
        raise _Invalid("rheology", "rheology, U and H apply only to the output 'dissipation'")
    res = keyed("resolution", get_resolution, resolution)
    smp = keyed("sampling", sampling_for, res, sampling)
    if not isinstance(progress, bool):
        raise _Invalid("progress", f"progress must be True or False, got {progress!r}")
    if not (isinstance(on_failure, str) and on_failure in ("raise", "record")):
        raise _Invalid("on_failure", f"on_failure must be 'raise' or 'record', got {on_failure!r}")
    if not isinstance(retry_failed, bool):
        raise _Invalid("retry_failed", f"retry_failed must be True or False, got {retry_failed!r}")
    workers = _check_workers(workers, client)
    cache = None if cache_dir is None else keyed("cache_dir", SceneCache, _check_path("cache_dir", cache_dir))
    materials = {im: as_material(model=model, I_m=im) for im in im_vals}
    return _Arguments(s_vals, theta_vals, im_vals, n_vals, outputs, res, smp, cache, workers, materials, force)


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
    rheology=None,
    U=None,
    H=None,
):
    """Requested outputs over the grid s × θ_S (degrees) × n × I_m (× U), as an ``xarray.Dataset``.

    Parameters
    ----------
    s, theta_s : float or sequence of float
        s = γ_s/(GH) and θ_S in degrees (no repeated values).
    n : float or sequence of float, optional
        Chasset–Thirion exponents in (0, 1); needed by "beta", "beta_linear", "beta_hat_inf".
    I_m : float or sequence of float, optional
        Gent's I_m (model="gent" only, and then required).
    model : str
        "neo-hookean" or "gent".
    outputs : str or sequence of str
        ⊂ {"ridge_height" (+ ridge_height_error), "tip_angle", "profile" (free surface:
        profile_X, profile_x, profile_y over profile_point), "beta" (+ beta_error),
        "beta_linear", "beta_hat_inf", "ridge_height_linear", "dissipation" (D(U) [W/m],
        with delta_cos = cos θ_eq − cos θ, its error and the loss tangent at the ridge's
        frequency, over a U dimension: `softridge.dissipation_force`)}.
    resolution : str or Resolution
        Mesh preset of every static solve.
    sampling : str or Sampling, optional
        β's line sampling; defaults to the preset named like ``resolution``.
    progress : bool
        A tqdm progress bar.
    client : dask.distributed.Client, optional
        Run the scenes on a Dask cluster instead of local processes.
    cache_dir : str or os.PathLike, optional
        Keep solutions and outputs on disk: reruns and resumes reuse them. Failures
        the solver reports are cached too: a rerun reports them without solving again.
    workers : int, optional
        Local processes (None: one per CPU core, at most one per scene to compute; 1: in
        this process). Where spawned processes cannot start (the calling script read from
        standard input, or an unguarded script) the sweep warns once
        (`ParallelFallbackWarning`) and runs in this process.
    on_failure : {"raise", "record"}
        "raise": a failed scene raises SolverError once the other running scenes have
        finished and been cached. "record": its values are NaN, ``converged`` 0 and the
        message in ``attrs["failures"]``. Exceptions other than SolverError are recorded
        in the same way (type, message and where they were raised; with a RuntimeWarning)
        but not cached.
    retry_failed : bool
        Solve again the scenes whose failure is cached.
    rheology : Rheology, optional
        For "dissipation": `softridge.ChassetThirion`, `softridge.Prony` (its G with s and
        H fixes γ_s = sGH).
    U : float or sequence of float, optional
        For "dissipation": contact-line speeds [m/s] (no repeated values).
    H : float, optional
        For "dissipation": the layer thickness [m].

    Returns
    -------
    xarray.Dataset
        Dimensions s, theta_s, then I_m (model="gent" only), n (when given) and U (for
        "dissipation");
        ``converged`` (int8) is 0 where a scene failed; ``attrs`` count the scenes solved,
        taken from the cache and failed, and hold the failures as JSON.

    Raises
    ------
    ValueError
        Naming the argument, for bad input — before any scene is computed.
    softridge.errors.CacheWriteError
        (an OSError) Naming ``cache_dir``, when the cache cannot be written: before any
        scene is computed for a directory that cannot be created or written, else at the
        first write that fails (disk full); finished entries stay valid.
    SolverError
        With on_failure="raise", when a scene failed (diagnostics of every failure).

    Example
    -------
    >>> ds = sweep([1.0, 2.0], 120.0, outputs="ridge_height_linear", progress=False)  # no solve
    >>> ds.ridge_height_linear.dims
    ('s', 'theta_s')
    """
    import xarray as xr

    from . import __version__, linear

    t_start = time.perf_counter()
    if getattr(multiprocessing.current_process(), "_inheriting", False):
        # a spawned worker re-running an unguarded script: end it quietly (one line); the
        # sweep that started it falls back to one process and says why
        raise SystemExit(f"softridge.sweep: worker process {os.getpid()} stops: it was asked to run a sweep while "
                         "importing the main script (call softridge.sweep under `if __name__ == \"__main__\":`)")
    try:
        a = _arguments(s, theta_s, n, I_m, model, outputs, resolution, sampling, progress, client, cache_dir,
                       workers, on_failure, retry_failed, rheology, U, H)
    except _Invalid as err:
        raise ValueError(str(err)) from None
    s_vals, theta_vals, im_vals, n_vals, outputs = a.s, a.theta_s, a.I_m, a.n, a.outputs
    res, smp, cache, workers, materials = a.resolution, a.sampling, a.cache, a.workers, a.materials

    static = tuple(o for o in outputs if o in STATIC_OUTPUTS)
    ns = n_vals if "beta" in outputs else ()
    force = a.force
    speeds = () if force is None else force[1]
    chains = []  # one per (θ_S, I_m): its tasks in increasing s
    if static or ns or force:
        for th in theta_vals:
            for im in im_vals:
                chains.append([SceneTask(Scene(sv, th, materials[im]), res, static, ns,
                                         smp if ns or force else None, str(cache.root) if cache else None,
                                         __version__, bool(retry_failed), force)
                               for sv in sorted(s_vals)])
    results, stats = _run(chains, cache, workers, client, progress, on_failure)

    # --- the dataset
    dims = ["s", "theta_s"] + (["I_m"] if model == "gent" else [])
    coords = {"s": list(s_vals), "theta_s": list(theta_vals)}
    if model == "gent":
        coords["I_m"] = list(im_vals)
    if n_vals:
        coords["n"] = list(n_vals)
    if speeds:
        coords["U"] = list(speeds)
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
        diss = {k: grid((len(speeds),)) for k in ("dissipation", "delta_cos", "delta_cos_error", "loss_tangent")}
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
            for j, u in enumerate(speeds):
                for k, v in zip(diss, r.outputs[_dissipation_key(smp, force, u)], strict=True):
                    diss[k][i + (j,)] = v
        data["converged"] = (dims, converged)
        wanted = [k for k in ("ridge_height", "tip_angle") if k in static] or ["ridge_height"]
        if "ridge_height" in wanted:
            wanted.append("ridge_height_error")
        for k in wanted + ["solve_time"]:
            data[k] = (dims, cols[k])
        if ns:
            data["beta"] = (dims + ["n"], beta_vals)
            data["beta_error"] = (dims + ["n"], beta_errs)
        for k, v in diss.items() if speeds else ():
            data[k] = (dims + ["U"], v)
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
        sampling=json.dumps(dataclasses.asdict(smp)) if ns or force else "",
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
    if force:  # the rheology and layer thickness of the "dissipation" output
        ds.attrs.update(rheology=repr(force[0]), H=force[2])
    _describe(ds)
    return ds


def _describe(ds) -> None:
    text = {
        "ridge_height": ("h_r/H", "ridge height: vertical displacement of the contact line"),
        "ridge_height_error": ("h_r/H", "|h_r − h_r(one level coarser)|"),
        "tip_angle": ("degree", "measured solid opening angle at the tip"),
        "solve_time": ("s", "wall time of the static solve"),
        "beta": ("1", "dissipation factor β, eq. (29)"),
        "beta_error": ("1", "error estimate of β (mesh + sampling + tip law)"),
        "beta_linear": ("1", "linear theory β̂, eq. (30)"),
        "beta_hat_inf": ("1", "half-space linear theory β̂_∞"),
        "ridge_height_linear": ("h_r/H", "linear-theory ridge height"),
        "converged": ("1", "1 where the scene converged"),
        "dissipation": ("W/m", "dissipated power per unit contact-line length D(U), eq. (19)"),
        "delta_cos": ("1", "cos θ_eq − cos θ = D/(γU)"),
        "delta_cos_error": ("1", "uncertainty of delta_cos from the tip part"),
        "loss_tangent": ("1", "tan δ = G″/G′ at the ridge's frequency U/h_r"),
        "profile_X": ("H", "reference position along the free surface"),
        "profile_x": ("H", "deformed horizontal position of the free surface"),
        "profile_y": ("H", "deformed height of the free surface above the base"),
    }
    for name, (units, long_name) in text.items():
        if name in ds:
            ds[name].attrs.update(units=units, long_name=long_name)
    ds["s"].attrs.update(long_name="s = γ_s/(GH)")
    ds["theta_s"].attrs.update(units="degree", long_name="solid angle θ_S")
    if "U" in ds.coords:
        ds["U"].attrs.update(units="m/s", long_name="contact-line speed U")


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


class _NoProgress:
    """What the sweep calls on its bar when none is shown."""

    def update(self, n: int = 1) -> None:
        pass

    def set_postfix_str(self, text: str) -> None:
        pass

    def close(self) -> None:
        pass


def _progress_bar(total: int, enabled: bool):
    # Without a bar no tqdm is made at all: even a disabled one takes tqdm's process-shared lock,
    # and a process killed while holding it leaves every later tqdm of its forks blocked.
    if not enabled:
        return _NoProgress()
    from tqdm.auto import tqdm

    return tqdm(total=total, unit="scene", desc="softridge sweep", leave=True)


def _run_serial(pending: list, results: dict, record, cache) -> None:
    """The chains in this process, in order, each scene from its neighbour's solution
    (tasks already in ``results`` are skipped: a fallback after a pool broke)."""
    for chain in pending:
        start = chain[0][1]
        for task, _ in chain:
            r = results.get(task)
            if r is None:
                r = run_scene(task, start)
                record(task, r)
            start = r.solution if r.solution is not None else (task.key if cache else None)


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
    if cache is not None and total:
        cache.check_writable()  # a directory that cannot be written is refused before any solve
    if workers is None and client is None:
        workers = max(1, min(os.cpu_count() or 1, total))
    bar = _progress_bar(total, progress)
    unexpected = []

    def record(task, r: SceneResult):
        results[task] = r
        stats["solved"] += int(r.solved)
        stats["from_cache"] += int(r.from_cache)
        stats["warm_starts"] += int(bool(r.outputs.get("warm_start")) and r.solved)
        if r.error is not None:
            failed.append((task, r.error))
            if r.unexpected:
                unexpected.append((task, r.error))
        bar.update(1)
        bar.set_postfix_str(f"s={task.params.s:.3g} θ={task.params.theta_s:g}")

    try:
        if client is not None:
            stats["workers"] = len(client.scheduler_info().get("workers", {})) or 1
            _run_dask(client, _segments(pending, stats["workers"]), record)
        elif workers == 1 or total <= 1:
            stats["workers"] = 1
            _run_serial(pending, results, record, cache)
        else:
            reason = pool_unavailable()
            if reason is None:
                stats["workers"] = workers
                before = len(results)
                try:
                    _run_processes(workers, _segments(pending, workers), record)
                except BrokenProcessPool as err:
                    if len(results) > before:  # workers ran scenes, then one died: not a start-up problem
                        raise SolverError(
                            f"a worker process of the sweep died while computing ({err}); "
                            f"{len(results) - before} scene(s) had finished",
                            {"workers": workers, "suggestion": "a worker killed by the system may have run out "
                             "of memory: use fewer workers, or workers=1 to see the error in this process"},
                        ) from None
                    reason = ("the worker processes exited while starting (a script that calls softridge.sweep "
                              "must do so under `if __name__ == \"__main__\":`)")
            if reason is not None:
                warnings.warn(f"softridge.sweep: cannot run on {workers} worker processes: {reason}; running the "
                              f"{total} scene(s) in this process instead (workers=1 does so without this warning)",
                              ParallelFallbackWarning, stacklevel=3)
                stats["workers"] = 1
                _run_serial(pending, results, record, cache)
    finally:
        bar.close()
    if unexpected:
        task, message = unexpected[0]
        warnings.warn(f"softridge.sweep: {len(unexpected)} scene(s) raised an exception that is not a SolverError "
                      f"(recorded as failed, not cached); first at s={task.params.s}, "
                      f"theta_s={task.params.theta_s}: {message}", RuntimeWarning, stacklevel=3)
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
    with spawn_pool(workers) as pool:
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


MAX_AXIS_POINTS = 100_000  # a geomspace/linspace table longer than this is a typo, not a sweep


def _axis(name: str, value):
    """A number, a list of numbers, or a table {geomspace|linspace = [start, stop, count]}
    (TOML types only; the values' ranges are `sweep`'s to check)."""
    if isinstance(value, dict):
        if len(value) != 1 or next(iter(value)) not in ("geomspace", "linspace"):
            raise _Invalid(name, f"{name}: a table must be {{geomspace = [start, stop, count]}} or "
                                 f"{{linspace = [start, stop, count]}}, got {value!r}")
        kind, spec = next(iter(value.items()))
        key = f"{name}.{kind}"
        if not (isinstance(spec, list) and len(spec) == 3):
            raise _Invalid(name, f"{key}: must be [start, stop, count], got {spec!r}")
        start, stop, count = spec
        for label, x in (("start", start), ("stop", stop)):
            if not _is_number(x):
                raise _Invalid(name, f"{key}: {label} must be a number, got {x!r}")
            if not math.isfinite(x):
                raise _Invalid(name, f"{key}: {label} must be finite, got {x!r}")
            if kind == "geomspace" and not x > 0:
                raise _Invalid(name, f"{key}: {label} must be > 0, got {x!r}")
        if isinstance(count, bool) or not isinstance(count, int) or not 1 <= count <= MAX_AXIS_POINTS:
            raise _Invalid(name, f"{key}: count must be an integer in [1, {MAX_AXIS_POINTS}], got {count!r}")
        return getattr(np, kind)(float(start), float(stop), count).tolist()
    if isinstance(value, list):
        for i, v in enumerate(value):
            if not _is_number(v):
                raise _Invalid(name, f"{name}[{i}]: must be a number, got {v!r}")
        return value
    if not _is_number(value):
        raise _Invalid(name, f"{name}: must be a number, a list of numbers or a table "
                             f"{{geomspace|linspace = [start, stop, count]}}, got {value!r}")
    return value


def _config_value(key: str, value):
    """One TOML value of the right type (or `_Invalid` naming the key)."""
    if key in ("s", "theta_s", "n", "I_m"):
        return _axis(key, value)
    if key in ("model", "resolution", "sampling", "on_failure"):
        if not isinstance(value, str):
            raise _Invalid(key, f"{key} must be a string, got {value!r}")
    elif key == "outputs":
        if not (isinstance(value, str) or (isinstance(value, list) and value
                                           and all(isinstance(o, str) for o in value))):
            raise _Invalid(key, f"outputs must be a string or a non-empty list of strings from {OUTPUTS}, "
                                f"got {value!r}")
    elif key in ("cache_dir", "out"):
        if not (isinstance(value, str) and value):
            raise _Invalid(key, f"{key} must be a path (a non-empty string), got {value!r}")
    elif key == "workers":
        if isinstance(value, bool) or not isinstance(value, int) or value < 1:
            raise _Invalid(key, f"workers must be an integer ≥ 1, got {value!r}")
    elif key == "retry_failed":
        if not isinstance(value, bool):
            raise _Invalid(key, f"retry_failed must be true or false, got {value!r}")
    return value


def _key_line(text: str, key: str) -> int | None:
    """The line (1-based) where a TOML file sets ``key`` (``key =``, ``key.x =``, ``[key]``)."""
    pattern = rf"""^[ \t]*(?:\[[ \t]*)?["']?{re.escape(key)}["']?[ \t]*(?:=|\.|\])"""
    m = re.search(pattern, text, re.MULTILINE)
    return None if m is None else text.count("\n", 0, m.start()) + 1


def load_config(path) -> dict:
    """Keyword arguments of `sweep` (plus ``out``) from a TOML file, checked.

    Every key is a `sweep` argument (``s``, ``theta_s`` and ``n``/``I_m`` as a number, a
    list or a table ``{geomspace|linspace = [start, stop, count]}``), plus ``out`` (the
    result file, ``.nc`` or ``.zarr``). Relative paths (``cache_dir``, ``out``) are taken
    relative to the file. Unknown keys are an error (a typo is not ignored). Everything
    `sweep` would refuse is refused here, with the file and line.

    Parameters
    ----------
    path : str or os.PathLike
        The TOML file (UTF-8).

    Returns
    -------
    dict
        The keyword arguments (``out`` included when given).

    Raises
    ------
    ValueError
        For a file that is not UTF-8 or not TOML (naming the file), and for a bad key
        or value: the message starts with the key and names the file and line, e.g.
        ``s.geomspace: start must be > 0, got 0.0 (beta.toml, line 1)``.
    OSError
        When the file cannot be read.

    Example
    -------
    >>> import pathlib, tempfile
    >>> p = pathlib.Path(tempfile.mkdtemp()) / "beta.toml"
    >>> _ = p.write_text('s = {geomspace = [0.1, 10.0, 3]}\\ntheta_s = 120.0\\noutputs = "ridge_height"\\n')
    >>> load_config(p)["s"]
    [0.1, 1.0, 10.0]
    """
    import inspect
    import tomllib

    path = Path(path)
    raw = path.read_bytes()
    try:
        text = raw.decode("utf-8-sig")
    except UnicodeDecodeError as err:
        raise ValueError(f"{path}: not UTF-8 text (byte {raw[err.start]:#04x} at offset {err.start}); "
                         "a sweep configuration is a UTF-8 TOML file") from None
    try:
        cfg = tomllib.loads(text)
    except tomllib.TOMLDecodeError as err:
        raise ValueError(f"{path}: not valid TOML: {err}") from None

    def where(key):
        line = _key_line(text, key) if key is not None else None
        return f" ({path}, line {line})" if line else f" ({path})"

    unknown = sorted(set(cfg) - set(CONFIG_KEYS))
    if unknown:
        raise ValueError(f"{unknown[0]}: unknown key{where(unknown[0])}; allowed: {list(CONFIG_KEYS)}"
                         + (f" (unknown: {unknown})" if len(unknown) > 1 else ""))
    for k in ("s", "theta_s"):
        if k not in cfg:
            raise ValueError(f"{k}: required{where(None)}")
    try:
        cfg = {k: _config_value(k, v) for k, v in cfg.items()}
        for k in ("cache_dir", "out"):
            if k in cfg:
                cfg[k] = str(path.parent / cfg[k])
        if "out" in cfg:
            try:
                check_out_path(cfg["out"])
            except ValueError as err:
                raise _Invalid("out", str(err)) from None
        defaults = {k: p.default for k, p in inspect.signature(sweep).parameters.items()
                    if p.default is not inspect.Parameter.empty}
        args = defaults | {k: v for k, v in cfg.items() if k != "out"}
        _arguments(**{k: args[k] for k in inspect.signature(_arguments).parameters})
    except _Invalid as err:
        raise ValueError(f"{err}{where(err.key)}") from None
    return cfg


def save_sweep(ds, path) -> Path:
    """Write a sweep's Dataset: ``.nc`` → NetCDF, ``.zarr`` → zarr (needs the zarr package).

    Parameters
    ----------
    ds : xarray.Dataset
        What `sweep` returned.
    path : str or os.PathLike
        Ends in ``.nc`` or ``.zarr``; its folder is created.

    Returns
    -------
    Path

    Raises
    ------
    ValueError
        For another suffix (before anything is written).
    OSError
        When the file cannot be written.

    Example
    -------
    >>> import tempfile
    >>> ds = sweep([1.0], 120.0, outputs="ridge_height_linear", progress=False)
    >>> save_sweep(ds, tempfile.mkdtemp() + "/h.nc").suffix
    '.nc'
    """
    path = check_out_path(path, "path")
    path.parent.mkdir(parents=True, exist_ok=True)
    if path.suffix == ".zarr":
        ds.to_zarr(path, mode="w")
    else:
        ds.to_netcdf(path)
    return path


def load_sweep(path):
    """The Dataset saved by `save_sweep` (loaded into memory; the file is closed).

    Parameters
    ----------
    path : str or os.PathLike
        A NetCDF file, or a ``.zarr`` store.

    Returns
    -------
    xarray.Dataset

    Raises
    ------
    FileNotFoundError
        When there is no such file.
    ValueError
        Naming the file, when it is not a NetCDF file (or zarr store) xarray can read.
    ImportError
        For a ``.zarr`` store without the zarr package.

    Example
    -------
    >>> import tempfile
    >>> ds = sweep([1.0], 120.0, outputs="ridge_height_linear", progress=False)
    >>> float(load_sweep(save_sweep(ds, tempfile.mkdtemp() + "/h.nc")).ridge_height_linear[0, 0]) > 0
    True
    """
    import xarray as xr

    try:
        path = _check_path("path", path)
    except _Invalid as err:
        raise ValueError(str(err)) from None
    if not path.exists():
        raise FileNotFoundError(f"path: no such file {str(path)!r}")
    if path.suffix == ".zarr":
        try:
            import zarr  # noqa: F401
        except ImportError:
            raise ImportError(f"{path}: reading a .zarr store needs the zarr package (pip install zarr)") from None
        opener = xr.open_zarr
    else:
        opener = xr.open_dataset
    try:
        with opener(path) as ds:
            return ds.load()
    except PermissionError:
        raise
    except (ValueError, TypeError, KeyError, OSError) as err:
        raise ValueError(f"{path}: not a sweep file xarray can read ({type(err).__name__}: "
                         f"{' '.join(str(err).split())})") from None
