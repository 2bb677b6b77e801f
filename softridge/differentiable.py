"""β and h_r as JAX functions of the scene: `jax.grad` works on them.

    import jax, softridge
    softridge.enable_x64()
    dbeta = jax.grad(softridge.beta_value, argnums=(1, 2))(1.0, 120.0, 0.25)   # ∂β/∂θ_S, ∂β/∂n

Each function is a `jax.custom_vjp` whose forward pass runs the static solve on the
host (`jax.pure_callback`, so it also runs under `jax.jit`; `jax.vmap` evaluates the
scenes one after another) and whose backward pass is the implicit derivative of
`softridge.sensitivity` — one adjoint solve with the factorisation the solve left,
never a derivative of the Newton iterations. Forward mode (`jax.jvp`, `jax.jacfwd`)
is not defined: use `jax.grad` / `jax.jacrev`.

Solutions live in the `SolverCache` (``cache=``, default `default_cache()`), keyed by
the exact scene, so a value and its gradient, or several n at one scene, cost one solve.
θ_S is in degrees, like everywhere else in softridge. The material is a pytree:
`jax.grad` with respect to it gives a material of the same law holding the derivatives
in its parameters (e.g. ∂β/∂I_m of a Gent solid).
"""

from __future__ import annotations

import numbers

import jax
import jax.numpy as jnp
import numpy as np

from .checks import is_concrete, validate_n
from .dissipation import beta_from_displacement, line_sampling, sampling_for
from .materials import Material, as_material
from .resolution import get_resolution, mesh_key
from .ridge import solution_for
from .scene import Scene, check_s, check_theta
from .sensitivity import beta_value_and_gradient, ridge_height_gradient
from .solver_cache import resolve_cache


def _material_argument(material, I_m, model):
    """The material slot: a Material, a name, or (as in 0.2) a number meaning Gent's I_m."""
    if isinstance(material, numbers.Real) or isinstance(material, (np.ndarray, jax.Array)) and not isinstance(
            material, Material):
        if I_m is not None:
            raise ValueError("give I_m once: as the fourth argument or as I_m=")
        material, I_m = None, material
    if isinstance(material, Material) and not all(is_concrete(x) for x in jax.tree_util.tree_leaves(material)):
        return material  # traced parameters (jax.grad in the material): checked on the host
    if I_m is not None and not is_concrete(I_m):
        traced = I_m
        m = as_material(material, model=model or "gent", I_m=1.0)
        return jax.tree_util.tree_map(lambda _: traced, m)
    return as_material(material, model=model, I_m=I_m)


def _check_scalar(name, x, check):
    if is_concrete(x):
        if isinstance(x, (jax.Array, np.ndarray)) and np.ndim(x) != 0:
            raise ValueError(f"{name} must be a scalar, got an array of shape {np.shape(x)}")
        check(x)


def _as_f64(x):
    if not jax.config.jax_enable_x64:
        raise RuntimeError("softridge computes in float64: call softridge.enable_x64() before using beta_value")
    return jnp.asarray(x, dtype=jnp.float64)


def _scene_on_host(s, theta_s, material) -> Scene:
    return Scene(float(s), float(theta_s), jax.tree_util.tree_map(float, material))


def _host_function(host, example_args):
    """A `jax.custom_vjp` function of (scalars…, material) computed on the host:
    ``host(*args, with_grad=False)`` → value, ``with_grad=True`` → (value, cotangent-like
    gradients of every argument)."""
    scalar = jax.ShapeDtypeStruct((), jnp.float64)
    grad_shapes = tuple(jax.tree_util.tree_map(lambda _: scalar, a) for a in example_args)

    def value(*args):
        return jax.pure_callback(lambda *a: host(*a, with_grad=False), scalar, *args, vmap_method="sequential")

    f = jax.custom_vjp(value)

    def fwd(*args):
        out = jax.pure_callback(lambda *a: host(*a, with_grad=True), (scalar, grad_shapes), *args,
                                vmap_method="sequential")
        return out[0], out[1]

    def bwd(grads, ct):
        return tuple(jax.tree_util.tree_map(lambda g: ct * g, g) for g in grads)

    f.defvjp(fwd, bwd)
    return f


def beta_value(s, theta_s, n, material=None, *, I_m=None, model: str | None = None, resolution: str = "default",
               sampling: str | None = None, cache=None) -> jax.Array:
    """β(s, θ_S, n; material) of eq. (29) (beta_num) as a differentiable JAX scalar.

    Parameters
    ----------
    s : float
        γ_s/(GH).
    theta_s : float
        θ_S in degrees.
    n : float
        Chasset–Thirion exponent in (0, 1).
    material : Material, str or float, optional
        The law (default Neo-Hookean); a number here is Gent's I_m (as in softridge 0.2).
    I_m, model : optional
        Conveniences that build the material (a given I_m means Gent).
    resolution : str
        Mesh preset of the static solve.
    sampling : str, optional
        Sampling preset of the travelling-wave integral (default: named like ``resolution``).
    cache : SolverCache, optional
        Where solutions, factorisations and samplings are kept.

    Returns
    -------
    jax.Array
        A float64 scalar; `jax.grad` gives ∂β/∂s, ∂β/∂θ_S (per degree), ∂β/∂n and, for a
        material argument, a material of derivatives.

    Raises
    ------
    ValueError
        For a parameter out of range (before any compute).
    SolverError
        When the static solve of a concrete scene fails.

    Example
    -------
    >>> b, g = jax.value_and_grad(beta_value, argnums=(0, 1, 2))(1.0, 120.0, 0.25)   # doctest: +SKIP
    """
    material = _material_argument(material, I_m, model)
    _check_scalar("s", s, check_s)
    _check_scalar("theta_s", theta_s, check_theta)
    _check_scalar("n", n, validate_n)
    res = get_resolution(resolution)
    smp = sampling_for(res, sampling)
    cache = resolve_cache(cache)
    if all(is_concrete(x) for x in (s, theta_s, *jax.tree_util.tree_leaves(material))):
        # solve here: a SolverError reaches the caller as itself (inside jax.pure_callback
        # it would arrive as a JaxRuntimeError); traced scenes are solved on the host only
        solution_for(_scene_on_host(s, theta_s, material), res, cache)

    def host(s, theta_s, n, material, with_grad):
        scene = _scene_on_host(s, theta_s, material)
        sol, _ = solution_for(scene, res, cache)
        ls = cache.get("sampling", (mesh_key(scene, res), smp), lambda: line_sampling(sol, smp, cache=cache))
        nv = validate_n(float(n))
        if not with_grad:
            return np.float64(beta_from_displacement(sol.displacement, ls, scene.s, scene.gamma_ratio, nv))
        value, g = beta_value_and_gradient(sol, ls, nv, cache)
        dmat = jax.tree_util.tree_map(np.float64, g["material"])
        return np.float64(value), (np.float64(g["s"]), np.float64(g["theta_s"]), np.float64(g["n"]), dmat)

    args = (_as_f64(s), _as_f64(theta_s), _as_f64(n), jax.tree_util.tree_map(_as_f64, material))
    return _host_function(host, args)(*args)


def ridge_height_value(s, theta_s, material=None, *, I_m=None, model: str | None = None,
                       resolution: str = "default", cache=None) -> jax.Array:
    """h_r/H (the contact line's vertical displacement) as a differentiable JAX scalar.

    Parameters
    ----------
    s, theta_s : float
        γ_s/(GH) and θ_S in degrees.
    material : Material, str or float, optional
        The law (default Neo-Hookean); a number here is Gent's I_m.
    I_m, model, resolution, cache : optional
        As for `beta_value`.

    Returns
    -------
    jax.Array

    Raises
    ------
    ValueError, SolverError
        As for `beta_value`.

    Example
    -------
    >>> jax.grad(ridge_height_value, argnums=(0, 1))(1.0, 120.0)   # doctest: +SKIP
    """
    material = _material_argument(material, I_m, model)
    _check_scalar("s", s, check_s)
    _check_scalar("theta_s", theta_s, check_theta)
    res = get_resolution(resolution)
    cache = resolve_cache(cache)
    if all(is_concrete(x) for x in (s, theta_s, *jax.tree_util.tree_leaves(material))):
        solution_for(_scene_on_host(s, theta_s, material), res, cache)

    def host(s, theta_s, material, with_grad):
        sol, _ = solution_for(_scene_on_host(s, theta_s, material), res, cache)
        if not with_grad:
            return np.float64(sol.ridge_height)
        g = ridge_height_gradient(sol, cache)
        dmat = jax.tree_util.tree_map(np.float64, g["material"])
        return np.float64(sol.ridge_height), (np.float64(g["s"]), np.float64(g["theta_s"]), dmat)

    args = (_as_f64(s), _as_f64(theta_s), jax.tree_util.tree_map(_as_f64, material))
    return _host_function(host, args)(*args)
