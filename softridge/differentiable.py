"""β and h_r as JAX functions of (s, θ_S, n, I_m): `jax.grad` works on them.

    import jax, softridge
    softridge.enable_x64()
    dbeta = jax.grad(softridge.beta_value, argnums=(1, 2))(1.0, 120.0, 0.25)   # ∂β/∂θ_S, ∂β/∂n

Each function is a `jax.custom_vjp` whose forward pass runs the static solve on the
host (`jax.pure_callback`, so it also runs under `jax.jit`; `jax.vmap` evaluates
the scenes one after another) and whose backward pass is the implicit derivative of
`softridge.implicit` — one adjoint solve with the factorisation the solve left, never
a derivative of the Newton iterations. Forward-mode (`jax.jvp`, `jax.jacfwd`) is not
defined: use `jax.grad` / `jax.jacrev`.

Solutions are kept in a small cache keyed by the exact parameters, so a value and
its gradient, or several n at one scene, cost one solve. θ_S is in degrees, like
everywhere else in softridge; I_m is ignored (zero gradient) for Neo-Hookean.
"""

from __future__ import annotations

import collections
import contextlib
import functools
import math

import jax
import jax.numpy as jnp
import numpy as np

from .dissipation import beta_from_displacement, get_sampling, line_sampling, validate_n
from .errors import SolverError
from .implicit import beta_value_and_gradient, ridge_height_gradient
from .parameters import validate_parameters
from .resolution import get_resolution, mesh_key
from .ridge import resolve_ridge, solve_ridge
from .solution import RidgeSolution

_CACHE_SIZE = 32
_solutions: collections.OrderedDict = collections.OrderedDict()
_samplings: dict = {}
_mesh_keys: dict = {}
_FAIL_AS_NAN = False
# what the cache did since the last clear_cache(): fits report these
STATS = {"cold_solves": 0, "warm_solves": 0, "failed_solves": 0, "beta_evaluations": 0, "gradient_evaluations": 0}


@contextlib.contextmanager
def failures_as_nan():
    """Inside this block a scene whose solve fails evaluates to NaN instead of raising.

    For line searches only (optax's zoom line search treats a non-finite value as
    outside the domain and shortens the step): a trial I_m far outside the range where
    the ridge exists must not end the fit. Never use it to produce results.
    """
    global _FAIL_AS_NAN
    before, _FAIL_AS_NAN = _FAIL_AS_NAN, True
    try:
        yield
    finally:
        _FAIL_AS_NAN = before


def clear_cache() -> None:
    """Forget the cached static solutions (each holds its mesh and a factorisation)."""
    _solutions.clear()
    _samplings.clear()
    _mesh_keys.clear()
    for k in STATS:
        STATS[k] = 0


def remember(solution: RidgeSolution) -> None:
    """Seed the cache with a solution you already have (e.g. loaded from a file)."""
    p = solution.parameters
    key = (p.model, solution.resolution, p.s, p.theta_s, p.I_m)
    _solutions[key] = solution
    _mesh_keys[key] = mesh_key(p, get_resolution(solution.resolution))


def _solution(model, resolution, s, theta_s, I_m) -> RidgeSolution:
    """The cached solution, else a warm re-solve from a cached scene that has the very
    mesh a cold solve would build (same s, resolution and ridge width: a fit changing
    I_m, or θ_S ≥ 120°), else a cold solve."""
    try:
        params = validate_parameters(float(s), float(theta_s), model, None if model == "neo-hookean" else float(I_m))
    except ValueError:
        if _FAIL_AS_NAN:  # a line-search trial outside the parameter range
            STATS["failed_solves"] += 1
            return None
        raise
    key = (model, resolution, params.s, params.theta_s, params.I_m)
    if key in _solutions:
        _solutions.move_to_end(key)
        return _solutions[key]
    res = get_resolution(resolution)
    mk = mesh_key(params, res)
    near = [(abs(math.log(k[4] / params.I_m)) if params.I_m else 0.0) + abs(k[3] - params.theta_s) / 10.0
            for k in _solutions if k[:2] == key[:2] and _mesh_keys[k] == mk]
    sol = None
    if near:
        start = [k for k in _solutions if k[:2] == key[:2] and _mesh_keys[k] == mk][int(np.argmin(near))]
        try:
            sol = resolve_ridge(_solutions[start], theta_s=params.theta_s, I_m=params.I_m)
            STATS["warm_solves"] += 1
        except SolverError:
            if _FAIL_AS_NAN:
                STATS["failed_solves"] += 1
                return None
            sol = None
    if sol is None:
        try:
            sol = solve_ridge(params.s, params.theta_s, model=model, I_m=params.I_m, resolution=resolution)
        except SolverError:
            if _FAIL_AS_NAN:
                STATS["failed_solves"] += 1
                return None
            raise
        STATS["cold_solves"] += 1
    _solutions[key] = sol
    _mesh_keys[key] = mk
    while len(_solutions) > _CACHE_SIZE:
        old, _ = _solutions.popitem(last=False)
        _mesh_keys.pop(old, None)
    return sol


def _line_sampling(sol: RidgeSolution, sampling):
    """Sample lines depend on the mesh only: scenes that share a mesh share them."""
    k = (mesh_key(sol.parameters, get_resolution(sol.resolution)), sampling)
    if k not in _samplings:
        if len(_samplings) >= _CACHE_SIZE:
            _samplings.clear()
        _samplings[k] = line_sampling(sol, sampling)
    return _samplings[k]


_NO_N = object()  # _check for h_r: there is no n


def _concrete(x) -> bool:
    return not isinstance(x, jax.core.Tracer)


def _check(model, resolution, s, theta_s, n, I_m):
    """Validate concrete inputs before any compute (traced ones are checked on the host)."""
    validate_parameters(s if _concrete(s) else 1.0, theta_s if _concrete(theta_s) else 90.0, model,
                        (I_m if _concrete(I_m) else 1.0) if model == "gent" else None)
    if n is not _NO_N and _concrete(n):
        validate_n(n)
    get_resolution(resolution)


def _solve_now(model, resolution, s, theta_s, I_m) -> None:
    """Solve a concrete scene here, before the host callback needs it (it then finds it in
    the cache): a SolverError reaches the caller as itself — raised inside
    jax.pure_callback it would arrive as a JaxRuntimeError. Traced scenes (jit, grad in
    s, θ_S, I_m) are solved on the host only."""
    if not _FAIL_AS_NAN and all(_concrete(x) for x in (s, theta_s, I_m)):
        _solution(model, resolution, s, theta_s, I_m)


def _model_and_I_m(model, I_m):
    if model is not None and not isinstance(model, str):
        raise ValueError(f"model must be one of ('neo-hookean', 'gent') or None, got {model!r}")
    if model is None:
        model = "neo-hookean" if I_m is None else "gent"
    if model == "gent" and I_m is None:
        raise ValueError("I_m is required for model='gent' (allowed range I_m > 0)")
    if model == "neo-hookean" and I_m is not None:
        raise ValueError("I_m applies only to model='gent'; leave it None for 'neo-hookean'")
    return model, (0.0 if I_m is None else I_m)


def _scalar():
    return jax.ShapeDtypeStruct((), jnp.float64)


def _host_function(host, n_args: int):
    """A `jax.custom_vjp` function of ``n_args`` scalars computed on the host:
    ``host(*args, with_grad=False)`` → value, ``with_grad=True`` → (value, ∂/∂arg₁, …)."""

    def value(*args):
        return jax.pure_callback(functools.partial(host, with_grad=False), _scalar(), *args,
                                 vmap_method="sequential")

    f = jax.custom_vjp(value)

    def fwd(*args):
        out = jax.pure_callback(functools.partial(host, with_grad=True), (_scalar(),) * (n_args + 1), *args,
                                vmap_method="sequential")
        return out[0], out[1:]

    def bwd(grads, ct):
        return tuple(ct * g for g in grads)

    f.defvjp(fwd, bwd)
    return f


def _nan(with_grad: bool, n_args: int):
    """What a scene that failed inside failures_as_nan() evaluates to."""
    return (np.float64(np.nan),) * (n_args + 1) if with_grad else np.float64(np.nan)


@functools.lru_cache(maxsize=None)
def _beta_primitive(model: str, resolution: str, sampling: str):
    def host(s, theta_s, n, I_m, with_grad):
        sol = _solution(model, resolution, s, theta_s, I_m)
        if sol is None:
            return _nan(with_grad, 4)
        ls = _line_sampling(sol, sampling)
        try:
            nv = validate_n(float(n))
        except ValueError:
            if not _FAIL_AS_NAN:
                raise
            return _nan(with_grad, 4)
        if not with_grad:
            p = sol.parameters
            STATS["beta_evaluations"] += 1
            return np.float64(beta_from_displacement(sol.displacement, ls, p.s, p.gamma_ratio, nv))
        value, g = beta_value_and_gradient(sol, ls, nv)
        STATS["gradient_evaluations"] += 1
        return tuple(np.float64(x) for x in (value, g["s"], g["theta_s"], g["n"], g["I_m"]))

    return _host_function(host, 4)


@functools.lru_cache(maxsize=None)
def _height_primitive(model: str, resolution: str):
    def host(s, theta_s, I_m, with_grad):
        sol = _solution(model, resolution, s, theta_s, I_m)
        if sol is None:
            return _nan(with_grad, 3)
        if not with_grad:
            return np.float64(sol.ridge_height)
        g = ridge_height_gradient(sol)
        return tuple(np.float64(x) for x in (sol.ridge_height, g["s"], g["theta_s"], g["I_m"]))

    return _host_function(host, 3)


def _as_f64(x):
    if not jax.config.jax_enable_x64:
        raise RuntimeError("softridge computes in float64: call softridge.enable_x64() before using beta_value")
    return jnp.asarray(x, dtype=jnp.float64)


def beta_value(s, theta_s, n, I_m=None, *, model: str | None = None, resolution: str = "default",
               sampling: str | None = None) -> jax.Array:
    """β(s, θ_S [deg], n[, I_m]) of eq. (beta_num) as a differentiable JAX scalar.

    ``model`` defaults to Gent when I_m is given, else Neo-Hookean. ``sampling``
    defaults to the preset named like ``resolution``.
    """
    model, I_m = _model_and_I_m(model, I_m)
    _check(model, resolution, s, theta_s, n, I_m)
    smp = resolution if sampling is None else sampling
    get_sampling(smp)
    _solve_now(model, resolution, s, theta_s, I_m)
    return _beta_primitive(model, resolution, smp)(_as_f64(s), _as_f64(theta_s), _as_f64(n), _as_f64(I_m))


def ridge_height_value(s, theta_s, I_m=None, *, model: str | None = None, resolution: str = "default") -> jax.Array:
    """h_r/H (the contact line's vertical displacement) as a differentiable JAX scalar."""
    model, I_m = _model_and_I_m(model, I_m)
    _check(model, resolution, s, theta_s, _NO_N, None if model == "neo-hookean" else I_m)
    _solve_now(model, resolution, s, theta_s, I_m)
    return _height_primitive(model, resolution)(_as_f64(s), _as_f64(theta_s), _as_f64(I_m))
