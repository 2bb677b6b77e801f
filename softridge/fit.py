"""`fit_beta`: fit n, material parameters (and optionally an amplitude) to measured β(H).

The model of data point i is A·β(s_i, θ_S, n; material) with β from the
large-deformation solve. SciPy's `least_squares` (trust-region reflective, bounds, robust
losses) minimises ½ Σ ρ(r_i²) with r_i = (A β_i − β_i^data)/σ_i when uncertainties σ_i
are given, else r_i = ln(A β_i / β_i^data) (β spans decades across thicknesses). The
Jacobian is exact: ∂β/∂n directly, ∂β/∂(material) by one adjoint solve per point
(`softridge.sensitivity`). Positive parameters are fitted in log (I_m, A), n within
bounds.

Cost: each data point is solved cold once, started from the solution of the next thicker
point of its chain (the points in order of s, dealt to ``workers`` threads in turn, which
solve side by side); later evaluations change the material only,
which keeps the point's mesh, so they are warm Newton re-solves of a few iterations
(`ridge.solution_for`); a change of n or A needs no solve at all. From a far start the
fit first converges on a cheaper mesh (``start_resolution``, default "coarse") and
finishes at ``resolution`` from its estimates, each cold solve there started from the
cheaper mesh's solution of the same scene. The fit counts what it did and reports it.

Standard errors, covariance and correlation come from the Gauss–Newton matrix JᵀJ at
the optimum, scaled by the residual variance when no σ are given.
"""

from __future__ import annotations

import concurrent.futures as cf
import dataclasses
import functools
import math
import numbers
import os
import sys
import threading
import time
from typing import Callable

import numpy as np

from .checks import is_complex, is_finite_real, validate_n
from .dissipation import beta_from_displacement, line_sampling, sampling_for
from .errors import SolverError
from .frozen import FrozenDict, freeze
from .materials import Material, as_material
from .resolution import RESOLUTIONS, get_resolution, mesh_key
from .ridge import solution_for
from .scene import S_RANGE, Scene, check_s, check_theta
from .sensitivity import beta_value_and_gradient
from .solver_cache import resolve_cache

LOSSES = ("linear", "soft_l1", "huber", "cauchy", "arctan")
METHODS = ("trf", "dogbox")
N_BOUNDS = (1e-4, 1.0 - 1e-4)  # n strictly inside (0, 1)
# the start stage's tolerance: its estimates only start the fit at `resolution`, and the mesh
# moves them by far more than this (coarse against default: 1–1.5 %)
START_TOL = 1e-3


@dataclasses.dataclass(frozen=True)
class FitResult:
    """Estimates with their uncertainties, the cost of the fit and the fitted curve.

    Attributes
    ----------
    estimates : mapping
        name → value (fitted and fixed parameters: n, the material's, amplitude).
    standard_errors : mapping
        name → standard error of each fitted parameter.
    covariance, correlation : ndarray
        Of the fitted parameters, in the order of ``fitted``.
    fitted : tuple of str
    loss, loss_history : float, tuple
        ½ Σ ρ(r²) at the optimum and after each evaluation.
    evaluations, jacobians : int
        Model evaluations (each: every data point) and Jacobians.
    cold_solves, warm_solves : int
        Static solves from rest and warm re-solves the fit caused (at ``resolution``).
    start : FitResult or None
        The fit on ``start_resolution`` whose estimates started this one (its own
        counts and estimates: their difference from these is the mesh's share of the
        estimates); ``wall_time`` includes it.
    status, message : int, str
        SciPy's `least_squares` status and message; ``converged`` = status > 0.
    """

    estimates: FrozenDict
    standard_errors: FrozenDict
    covariance: np.ndarray
    correlation: np.ndarray
    fitted: tuple
    loss: float
    loss_history: tuple
    evaluations: int
    jacobians: int
    cold_solves: int
    warm_solves: int
    iterations: int
    converged: bool
    status: int
    message: str
    wall_time: float
    s: np.ndarray
    beta_data: np.ndarray
    beta_err: np.ndarray | None
    beta_fit: np.ndarray  # the fitted model at the data points
    theta_s: float
    material: Material
    resolution: str
    robust_loss: str = "linear"
    start: FitResult | None = None  # the fit on the cheaper start_resolution it continued from

    @property
    def model(self) -> str:
        """The fitted law's name."""
        return self.material.name

    def summary(self) -> dict:
        """JSON-able numbers: estimates, ``<name>_err``, cost, status."""
        names = ("n", *[k for k in self.estimates if k not in ("n", "amplitude")], "amplitude")
        out = {k: self.estimates.get(k) for k in names}
        out |= {f"{k}_err": self.standard_errors.get(k) for k in names}
        return out | {
            "fitted": list(self.fitted),
            "correlation": np.asarray(self.correlation).tolist(),
            "loss": self.loss,
            "evaluations": self.evaluations,
            "jacobians": self.jacobians,
            "cold_solves": self.cold_solves,
            "warm_solves": self.warm_solves,
            "iterations": self.iterations,
            "converged": self.converged,
            "status": self.status,
            "message": self.message,
            "wall_time_s": self.wall_time,
            "theta_s_deg": self.theta_s,
            "model": self.model,
            "resolution": self.resolution,
            "robust_loss": self.robust_loss,
            "start": None if self.start is None else {
                **{k: self.start.estimates[k] for k in self.fitted}, "resolution": self.start.resolution,
                "evaluations": self.start.evaluations, "cold_solves": self.start.cold_solves,
                "warm_solves": self.start.warm_solves, "wall_time_s": self.start.wall_time},
        }

    def curve(self, s, cache=None, workers=None) -> np.ndarray:
        """The fitted model A·β at other s (`beta_curve`: solves each new scene)."""
        e = self.estimates
        return e["amplitude"] * beta_curve(s, self.theta_s, e["n"], self.material, resolution=self.resolution,
                                           cache=cache, workers=workers)


def beta_curve(s, theta_s, n, material=None, *, resolution="default", cache=None, workers=None) -> np.ndarray:
    """β of eq. (29) (beta_num) at each s, the scenes solved as a fit solves its points.

    The thicknesses in order of s, dealt to ``workers`` threads in turn; a scene the
    cache does not hold is solved from its thread's previous (thicker) scene.

    Parameters
    ----------
    s : array_like
        γ_s/(GH) of the points.
    theta_s, n : float
        θ_S in degrees and the Chasset–Thirion exponent.
    material : Material or str, optional
        The law (default Neo-Hookean).
    resolution : str
        Mesh preset of the static solves.
    cache : SolverCache, optional
        Where the solutions are kept (default: `default_cache()`).
    workers : int, optional
        Threads (default: one per core).

    Returns
    -------
    ndarray
        β, shaped like ``s``.

    Raises
    ------
    ValueError
        For a parameter out of range (before any solve).
    SolverError
        When a scene cannot be solved.

    Example
    -------
    >>> beta_curve([1.0, 10.0], 120.0, 0.3, "gent")                  # doctest: +SKIP
    """
    s = np.asarray(s, float)
    for si in s.ravel():
        check_s(float(si))
    theta = check_theta(theta_s)
    validate_n(n)
    mat = as_material(material)
    res = get_resolution(resolution)
    workers = _workers(workers)
    if s.size == 0:
        return np.empty(s.shape)
    start = _parameters(n, mat, 1.0)
    m = _Model(s.ravel(), theta, mat, (), start, res, sampling_for(res), resolve_cache(cache), workers)
    return m.evaluate(np.zeros(0), with_jacobian=False)[0].reshape(s.shape)


def _parameters(n, material, amplitude) -> dict:
    """The model's parameters by name: n, the material's, the amplitude A."""
    return {"n": float(n), **{k: float(v) for k, v in material.parameters.items()}, "amplitude": float(amplitude)}


def _workers(workers) -> int:
    """The threads of a fit or a curve: ``workers``, or one per core."""
    if workers is None:
        return os.cpu_count() or 1
    if isinstance(workers, bool) or not isinstance(workers, numbers.Integral) or workers < 1:
        raise ValueError(f"workers must be an integer ≥ 1 or None, got {workers!r}")
    return int(workers)


def synthetic_beta_data(s, theta_s, n, I_m=None, *, noise: float = 0.02, seed: int = 0,
                        resolution: str = "default", G=None, gamma_s=None):
    """A synthetic data set made by the library itself: β(s) from the solver times
    (1 + noise·N(0, 1)) with a fixed seed, β_err = noise·β, labelled synthetic.

    Parameters
    ----------
    s : array
        γ_s/(GH) of the points.
    theta_s, n : float
        θ_S in degrees and the Chasset–Thirion exponent.
    I_m : float, optional
        Gent's I_m (else Neo-Hookean).
    noise : float
        Relative Gaussian noise.
    seed : int
    resolution : str
    G, gamma_s : float, optional
        With both, the thicknesses H = γ_s/(G s) [µm] are stored instead of s.

    Returns
    -------
    BetaData

    Example
    -------
    >>> data = synthetic_beta_data([1.0, 10.0], 120.0, 0.3, I_m=10.0)   # doctest: +SKIP
    """
    from .data import make_beta_data

    s = np.asarray(s, float)
    model = as_material(I_m=I_m).name
    exact = beta_curve(s, theta_s, n, as_material(I_m=I_m), resolution=resolution)
    rng = np.random.default_rng(seed)
    beta = exact * (1.0 + noise * rng.standard_normal(s.size))
    notes = (f"SYNTHETIC data generated by softridge (not measured): beta from the {model} solver at "
             f"resolution={resolution}, n={n}, I_m={I_m}, theta_s={theta_s} deg",
             f"multiplicative Gaussian noise {noise:g} (numpy default_rng seed {seed}); beta_err = {noise:g}*beta")
    kw = {"H": gamma_s / (G * s), "G": G, "gamma_s": gamma_s, "thickness_unit": "um"} if G is not None else {"s": s}
    return make_beta_data(beta, beta_err=noise * exact, theta_s=theta_s, synthetic=True, model=model,
                          I_m=I_m, n=n, notes=notes, **kw)


def _data_arrays(data):
    """(s, β, σ or None, θ_S or None) from a BetaData-like object or a tuple of arrays."""
    if hasattr(data, "s") and hasattr(data, "beta"):
        s, b, err, theta = data.s, data.beta, getattr(data, "beta_err", None), getattr(data, "theta_s", None)
    elif isinstance(data, (tuple, list)) and len(data) in (2, 3):
        (s, b, *rest), theta = data, None
        err = rest[0] if rest else None
    else:
        raise ValueError(f"data must be a BetaData or a tuple (s, beta[, beta_err]), got {type(data).__name__}")
    arrays = []
    for name, x in (("s", s), ("beta", b), ("beta_err", err)):
        if x is None:
            arrays.append(None)
            continue
        if is_complex(x):
            raise ValueError(f"data: {name} must be real numbers")
        try:
            arrays.append(np.asarray(x, float))
        except (TypeError, ValueError, OverflowError):
            raise ValueError(f"data: {name} must be an array of real numbers, got {x!r}") from None
    if arrays[0] is None or arrays[1] is None:
        raise ValueError("data: s and beta are required")
    return (*arrays, theta)


class _Model:
    """A·β at the data points and its exact Jacobian in the free parameters, counting
    the solves it causes. Free coordinates: n as it is; positive parameters in log."""

    def __init__(self, s, theta, material, fit, start, resolution, sampling, cache, workers=1, guesses=None):
        self.s, self.theta, self.material, self.fit = s, theta, material, fit
        self.start, self.res, self.smp, self.cache = start, resolution, sampling, cache
        self.guesses = guesses  # the resolution whose cached solution of a scene starts its cold solve
        self.counts = {"cold": 0, "warm": 0, "cached": 0}
        # the thicknesses in order, dealt to the workers in turn: each walks its chain in order
        # of s, so that a cold solve starts from the chain's previous (thicker) point; the
        # points of one thickness share its solve
        thicknesses, which = np.unique(s, return_inverse=True)
        points = [np.flatnonzero(which == k) for k in range(thicknesses.size)]
        self.chains = [points[k::workers] for k in range(min(workers, thicknesses.size))]
        # positive parameters (open bound 0: Gent's I_m, the amplitude) in log; others raw,
        # within their ranges (Yeoh's c2 ≥ 0 may reach 0)
        self.ranges = {"n": (*N_BOUNDS, True), "amplitude": (0.0, math.inf)} | dict(material.ranges)
        self.log = {k: self.ranges.get(k, (-math.inf,))[0] == 0.0 and not (self.ranges[k][2:] or (False,))[0]
                    for k in fit}

    def physical(self, x) -> dict:
        p = dict(self.start)
        for i, k in enumerate(self.fit):
            p[k] = math.exp(x[i]) if self.log[k] else float(x[i])
        return p

    def free(self, p) -> np.ndarray:
        return np.array([math.log(p[k]) if self.log[k] else p[k] for k in self.fit])

    def bounds(self) -> tuple[np.ndarray, np.ndarray]:
        """Bounds of the free coordinates (none for the log-transformed ones)."""
        lo = [-np.inf if self.log[k] else self.ranges.get(k, (-np.inf, np.inf))[0] for k in self.fit]
        hi = [np.inf if self.log[k] else self.ranges.get(k, (-np.inf, np.inf))[1] for k in self.fit]
        return np.array(lo, float), np.array(hi, float)

    def material_at(self, p) -> Material:
        return dataclasses.replace(self.material, **{k: p[k] for k in self.material.parameters}).checked()

    def evaluate(self, x, with_jacobian: bool):
        """(A β_i, ∂(A β_i)/∂x) at the free parameters x: the chains on threads of their own
        (JAX, SuperLU and NumPy release the GIL while they compute)."""
        p = self.physical(x)
        material = self.material_at(p)
        values, jac = np.empty(self.s.size), np.zeros((self.s.size, len(self.fit)))
        stop = threading.Event()  # a failed chain (or an interrupt) stops the others at their next point

        def run(chain):
            try:
                return self._chain(chain, p, material, with_jacobian, values, jac, stop)
            except BaseException:
                stop.set()
                raise

        if len(self.chains) == 1:
            done = [run(self.chains[0])]
        else:
            with cf.ThreadPoolExecutor(len(self.chains), thread_name_prefix="softridge-fit") as pool:
                futures = [pool.submit(run, c) for c in self.chains]
                try:
                    done = [f.result() for f in futures]
                except BaseException:
                    stop.set()
                    raise
        for how in done:
            for k, v in how.items():
                self.counts[k] += v
        return values, jac

    def _chain(self, chain, p, material, with_jacobian, values, jac, stop) -> dict:
        """Fill the rows of one chain's points; the solves it caused, by kind."""
        counts = dict.fromkeys(self.counts, 0)
        neighbour = None
        for same in chain:
            if stop.is_set():
                break
            i = same[0]
            scene = Scene(float(self.s[i]), self.theta, material)
            # a cold solve starts from the start stage's solution of this very scene, else from
            # the chain's previous (thicker) point
            guess = None if self.guesses is None else self.cache.get("solution", (scene, self.guesses))
            sol, how = solution_for(scene, self.res, self.cache, neighbour=guess or neighbour)
            neighbour = sol
            counts[how] += 1
            ls = self.cache.get("sampling", (mesh_key(scene, self.res), self.smp),
                                lambda sol=sol: line_sampling(sol, self.smp, cache=self.cache))
            if with_jacobian:
                b, g = beta_value_and_gradient(sol, ls, p["n"], self.cache)
                for j, k in enumerate(self.fit):
                    d = b if k == "amplitude" else (g["n"] if k == "n" else g["material"].parameters[k])
                    d *= p["amplitude"] if k != "amplitude" else 1.0
                    jac[same, j] = d * (p[k] if self.log[k] else 1.0)
            else:
                b = float(beta_from_displacement(sol.displacement, ls, scene.s, scene.gamma_ratio, p["n"]))
            values[same] = p["amplitude"] * b
        return counts


def fit_beta(
    data,
    fit=("n", "I_m"),
    *,
    theta_s: float | None = None,
    material=None,
    model: str | None = None,
    n: float = 0.5,
    I_m: float | None = None,
    amplitude: float = 1.0,
    resolution: str = "default",
    start_resolution: str | None = "coarse",
    max_iterations: int = 40,
    tol: float = 1e-6,
    loss: str = "linear",
    f_scale: float = 1.0,
    method: str = "trf",
    progress: bool | Callable[[dict], None] = False,
    cache=None,
    workers: int | None = None,
) -> FitResult:
    """Fit the parameters named in ``fit`` to measured β against thickness.

    Parameters
    ----------
    data : BetaData or tuple
        A `BetaData` (`softridge.data.load_beta_data`) or (s, β[, σ]).
    fit : sequence of str
        From "n", "amplitude" and the material's parameters (Gent: "I_m").
    theta_s : float, optional
        θ_S in degrees (default: the data's).
    material : Material or str, optional
        The law (starting values of its fitted parameters); default Gent when I_m is
        fitted or given, else the data file's model, else Neo-Hookean.
    model, I_m : optional
        Conveniences that build the material (I_m: start or fixed value, default 10).
    n, amplitude : float
        Starting (or fixed) values.
    resolution : str or Resolution
        Mesh preset of the static solves: the estimates are the optimum of this model.
    start_resolution : str or Resolution, optional
        A cheaper mesh on which the fit first converges from the starting values; the
        fit at ``resolution`` then starts from its estimates (grid sequencing: the long
        way from a far start costs coarse solves, the last few steps fine ones). None,
        or the same as ``resolution``, fits at ``resolution`` alone. Where a point cannot
        be solved on the cheaper mesh (or at its estimates), the fit at ``resolution``
        starts from the given values instead. ``FitResult.start`` holds the first fit.
    max_iterations : int
        The most model evaluations per free parameter and stage (SciPy's ``max_nfev`` =
        this × (k + 1)).
    tol : float
        Relative tolerance on the loss and on the parameters (``ftol``, ``xtol``).
    loss : {"linear", "soft_l1", "huber", "cauchy", "arctan"}
        Robust loss ρ of `scipy.optimize.least_squares`; ``f_scale`` its soft margin.
    method : {"trf", "dogbox"}
        Trust-region variant (both take the bounds).
    progress : bool or callable
        True prints one line per evaluation to stderr; a callable receives a dict (the
        evaluation's number, loss, fitted values and the stage's resolution).
    cache : SolverCache, optional
        Where the solutions of the data points are kept (a second fit reuses them).
    workers : int, optional
        Threads that solve the data points of an evaluation side by side (default: one
        per core, at most one per thickness). Each takes every ``workers``-th thickness in
        order of s. The estimates agree with ``workers=1`` to the solver's tolerance; only
        ``workers=1`` repeats them bit for bit (the warm starts a thread finds in the
        shared cache depend on the order the threads stored their solutions).

    Returns
    -------
    FitResult

    Raises
    ------
    ValueError
        For bad data or options (naming them), before any solve.
    SolverError
        When a data point cannot be solved at the starting values.

    Example
    -------
    >>> fit = fit_beta(load_beta_data("examples/data/synthetic_beta_gent.csv"))   # doctest: +SKIP
    >>> fit.estimates["n"], fit.standard_errors["n"], fit.correlation              # doctest: +SKIP
    """
    t_start = time.perf_counter()
    s, beta_data, sigma, data_theta = _data_arrays(data)
    if isinstance(fit, str):
        fit = (fit,)
    if not isinstance(fit, (tuple, list)):
        raise ValueError(f"fit: give a tuple of parameter names, got {fit!r}")
    fit = tuple(fit)
    if not fit:
        raise ValueError("fit: name at least one parameter to fit")
    if len(set(fit)) != len(fit):
        raise ValueError(f"fit: each parameter at most once, got {fit}")
    if model is not None and not isinstance(model, str):
        raise ValueError(f"model must be a string, got {model!r}")
    if model is None and material is None:
        model = getattr(data, "model", None)
    if material is None and I_m is None and ("I_m" in fit and model in (None, "gent") or model == "gent"):
        I_m = getattr(data, "I_m", None) or 10.0  # Gent's starting value: the data file's, else 10
    mat = as_material(material, model=model, I_m=I_m)
    fittable = ("n", *mat.parameters, "amplitude")
    for name in fit:
        if not (isinstance(name, str) and name in fittable):
            raise ValueError(f"fit: unknown parameter {name!r} for the {mat.name} law; choose from {fittable}")
    theta = theta_s if theta_s is not None else data_theta
    if theta is None:
        raise ValueError("theta_s: give the solid angle (degrees) here or in the data file")
    theta = check_theta(theta)
    validate_n(n)
    if not N_BOUNDS[0] <= n <= N_BOUNDS[1]:
        raise ValueError(f"n: the fit's starting value must lie in [{N_BOUNDS[0]:g}, 1 − {N_BOUNDS[0]:g}], got {n!r}")
    if not (is_finite_real(amplitude) and amplitude > 0):
        raise ValueError(f"amplitude must be a finite real number > 0, got {amplitude!r}")
    if isinstance(max_iterations, bool) or not isinstance(max_iterations, numbers.Integral) or max_iterations < 1:
        raise ValueError(f"max_iterations must be an integer ≥ 1, got {max_iterations!r}")
    if not (is_finite_real(tol) and np.finfo(float).eps < tol < 1.0):
        raise ValueError(f"tol must be a real number in (machine epsilon, 1), got {tol!r}")
    if not (isinstance(loss, str) and loss in LOSSES):
        raise ValueError(f"loss must be one of {LOSSES}, got {loss!r}")
    if not (is_finite_real(f_scale) and f_scale > 0):
        raise ValueError(f"f_scale must be a finite real number > 0, got {f_scale!r}")
    if not (isinstance(method, str) and method in METHODS):
        raise ValueError(f"method must be one of {METHODS}, got {method!r}")
    workers = _workers(workers)
    res = get_resolution(resolution)
    try:
        start_res = None if start_resolution is None else get_resolution(start_resolution)
    except ValueError:
        raise ValueError(f"start_resolution must be None or one of {RESOLUTIONS} (or a Resolution), "
                         f"got {start_resolution!r}") from None
    if s.ndim != 1 or s.size == 0 or s.shape != beta_data.shape:
        raise ValueError("data: s and beta must be 1-D arrays of the same, non-zero length")
    bad = ~(np.isfinite(s) & (s >= S_RANGE[0]) & (s <= S_RANGE[1]))
    if np.any(bad):
        raise ValueError(f"data row {int(np.flatnonzero(bad)[0]) + 1}: s = γ_s/(GH) must be finite and lie in the "
                         f"solver's range [{S_RANGE[0]:g}, {S_RANGE[1]:g}], got {s[bad][0]:g}")
    bad = ~(np.isfinite(beta_data) & (beta_data > 0))
    if np.any(bad):
        raise ValueError(f"data row {int(np.flatnonzero(bad)[0]) + 1}: beta must be finite and > 0, "
                         f"got {beta_data[bad][0]!r}")
    if sigma is not None and sigma.shape != s.shape:
        raise ValueError(f"data: beta_err has shape {sigma.shape} but s has {s.shape}")
    if sigma is not None:
        bad = ~(np.isfinite(sigma) & (sigma > 0))
        if np.any(bad):
            raise ValueError(f"data row {int(np.flatnonzero(bad)[0]) + 1}: beta_err must be finite and > 0, "
                             f"got {sigma[bad][0]!r}")
    if len(fit) > s.size:
        raise ValueError(f"fit: {len(fit)} parameters from {s.size} data points is underdetermined")

    cache = resolve_cache(cache)
    stage = functools.partial(_fit_stage, s=s, beta_data=beta_data, sigma=sigma, theta=theta, fit=fit, cache=cache,
                              workers=workers, max_iterations=max_iterations, loss=loss, f_scale=f_scale,
                              method=method, progress=progress, tol=tol)
    first = result = None
    if start_res is not None and start_res != res:
        # grid sequencing: the far-start steps on the cheaper mesh, the last few at `resolution`
        # from its estimates (the optimum is that of `resolution`; the start only saves steps)
        try:
            first = stage(mat, _parameters(n, mat, amplitude), start_res, tol=max(tol, START_TOL))
            result = stage(first.material, dict(first.estimates), res, guesses=start_res)
        except SolverError:
            # a point the cheaper mesh cannot solve at the starting values, or one `resolution`
            # cannot solve at the start's estimates: the fit from the given values alone
            first = None
    if result is None:
        result = stage(mat, _parameters(n, mat, amplitude), res)
    return dataclasses.replace(result, start=first, wall_time=time.perf_counter() - t_start)


def _fit_stage(material, start, res, *, s, beta_data, sigma, theta, fit, cache, workers, max_iterations, tol,
               loss, f_scale, method, progress, guesses=None) -> FitResult:
    """One least-squares fit at one resolution from the parameters ``start`` (by name);
    cold solves start from the solutions at resolution ``guesses`` where the cache has them."""
    from scipy.optimize import least_squares

    t_start = time.perf_counter()
    m = _Model(s, theta, material, fit, start, res, sampling_for(res), cache, workers, guesses)
    history, counts = [], {"evaluations": 0, "jacobians": 0}
    memo = {}

    def residuals(values):
        return np.log(values / beta_data) if sigma is None else (values - beta_data) / sigma

    def fun(x):
        key = tuple(x)
        if key not in memo:
            try:
                values, jac = m.evaluate(x, with_jacobian=True)
            except SolverError:  # a trial outside the range where the ridge exists: reject the step
                if not history:
                    raise
                memo.clear()
                return np.full(s.size, 1e3 * (1.0 + math.sqrt(2.0 * history[-1])))
            counts["evaluations"] += 1
            memo.clear()
            r = residuals(values)
            dr = jac / values[:, None] if sigma is None else jac / sigma[:, None]
            memo[key] = (r, dr, values)
            history.append(0.5 * float(r @ r))
            _report(progress, {"evaluation": counts["evaluations"], "loss": history[-1],
                               **{k: v for k, v in m.physical(x).items() if k in fit}}, res.name)
        return memo[key][0]

    def jac(x):
        fun(x)
        counts["jacobians"] += 1
        return memo[tuple(x)][1]

    x0 = m.free(start)
    sol = least_squares(fun, x0, jac=jac, bounds=m.bounds(), method=method, loss=loss, f_scale=f_scale,
                        ftol=tol, xtol=tol, gtol=tol, max_nfev=max_iterations * (len(fit) + 1))
    r, J, values = memo.get(tuple(sol.x)) or (fun(sol.x), jac(sol.x), None)[:2] + (None,)
    if values is None:
        values = beta_data * np.exp(r) if sigma is None else beta_data + sigma * r
    Jr = sol.jac  # with the robust loss applied: JᵀJ is the Gauss–Newton Hessian of the cost
    dof = s.size - len(fit)
    scale = (2.0 * float(sol.cost) / dof if dof > 0 else float("nan")) if sigma is None else 1.0
    try:
        cov_free = np.linalg.inv(Jr.T @ Jr) * scale
    except np.linalg.LinAlgError:
        cov_free = np.full((len(fit), len(fit)), np.nan)
    p = m.physical(sol.x)
    dphys = np.array([p[k] if m.log[k] else 1.0 for k in fit])  # d(physical)/d(free)
    cov = cov_free * np.outer(dphys, dphys)
    se = np.sqrt(np.where(np.diag(cov) >= 0, np.diag(cov), np.nan))
    corr = cov / np.outer(se, se)
    return FitResult(
        estimates=freeze(dict(p)),
        standard_errors=freeze({k: float(se[i]) for i, k in enumerate(fit)}),
        covariance=cov,
        correlation=corr,
        fitted=fit,
        loss=float(sol.cost),
        loss_history=tuple(history),
        evaluations=counts["evaluations"],
        jacobians=counts["jacobians"],
        cold_solves=m.counts["cold"],
        warm_solves=m.counts["warm"],
        iterations=int(sol.nfev),
        converged=bool(sol.status > 0),
        status=int(sol.status),
        message=str(sol.message),
        wall_time=time.perf_counter() - t_start,
        s=s,
        beta_data=beta_data,
        beta_err=sigma,
        beta_fit=np.asarray(values),
        theta_s=float(theta),
        material=m.material_at(p),
        resolution=res.name,
        robust_loss=loss,
    )


def _report(progress, row: dict, resolution: str) -> None:
    if callable(progress):
        progress(row | {"resolution": resolution})
    elif progress:
        items = "  ".join(f"{k}={v:.6g}" for k, v in row.items() if k != "evaluation")
        print(f"fit evaluation {row['evaluation']:3d} ({resolution})  {items}", file=sys.stderr, flush=True)
