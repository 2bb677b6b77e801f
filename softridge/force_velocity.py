"""The force–velocity curve of a contact line on a substrate of any linear rheology.

`dissipation_force` takes a scene (s = γ_s/(GH), θ_S, the elastic law), a rheology of
`softridge.rheology` (Chasset–Thirion, a Prony series, one fitted to measurements) and
speeds U, and from ONE static solve gives, for every U:

* D(U), the power dissipated per unit contact-line length [W/m]: eq. (19)
  (dissipation_integral) with the power density of eq. (18) (P_psi) for the rheology's
  ψ₁ — the kernel ψ̃((X̃ − X)/(Uλ)) of the travelling-wave integral is the rheology's
  (`Rheology.line_kernel`), its β-slot D/(γU) (for the power law β (U/U*)^n, eq. (1));
* the dissipative force per unit length F = D/U [N/m];
* the contact-angle shift of the power balance γ(cos θ_eq − cos θ) U = D, i.e.
  cos θ_eq − cos θ = D/(γU), and θ(U) when the liquid's θ_eq is given;
* the linear theory for the same G*(ω) (`softridge.linear.dissipation_hat`);
* the validity indicator tan δ = G″/G′ at the ridge's frequency ω = U/ℓ, ℓ = h_r the
  ridge height: the translated static ridge is the leading order in the viscous stress,
  which is small against the elastic one where tan δ ≪ 1.

All U share the static solution and the sampled metric; for a Prony series all speeds
and terms are one exponential recursion per line (`kernel.PronyKernel`).

`dissipation_value` is the differentiable form, a JAX function of (s, θ_S, rheology,
U, H, material) whose reverse-mode derivative is the implicit adjoint at the
equilibrium (`softridge.implicit`): one adjoint solve per cotangent, never a derivative
of the Newton iterations; `dissipation_gradient` is its host-side core.
"""

from __future__ import annotations

import dataclasses
import functools
import math
import time

import jax
import jax.numpy as jnp
import numpy as np

from . import linear
from .angles import surface_energy_ratio
from .checks import finite_number, is_concrete
from .dissipation import (
    beta_parts_of_fields,
    line_sampling,
    one_field,
    padded_lines,
    sampling_for,
    state_displacement,
)
from .materials import as_material
from .resolution import get_resolution, mesh_key
from .rheology import Rheology, check_rheology
from .ridge import solution_for, solved
from .scene import Scene, as_scene, check_s, check_theta
from .sensitivity import adjoint_parts, ridge_implicit_gradient, scene_parameters
from .solution import RidgeSolution
from .solver_cache import resolve_cache

VALID_LOSS_TANGENT = 0.2  # ForceVelocity.valid: tan δ at the ridge's frequency below this


@dataclasses.dataclass(frozen=True, eq=False)
class ForceVelocity:
    """D(U), F(U), the contact-angle shift and the validity indicator, one entry per speed.

    Parameters
    ----------
    U : ndarray (B,)
        Contact-line speeds [m/s].
    dissipation : ndarray (B,)
        D [W/m], eq. (19).
    force : ndarray (B,)
        F = D/U [N/m].
    delta_cos : ndarray (B,)
        cos θ_eq − cos θ = D/(γU) (dimensionless; β (U/U*)^n for Chasset–Thirion).
    delta_cos_error : ndarray (B,)
        The uncertainty of ``delta_cos`` from the part above the first sample line (`dissipation`).
    delta_cos_linear : ndarray (B,)
        Linear theory for the same G*(ω) (`linear.dissipation_hat`).
    theta : ndarray (B,) or None
        The dynamic liquid angle θ(U) [deg] from θ_eq (NaN where |cos θ| > 1).
    frequency : ndarray (B,)
        The ridge's frequency ω = U/h_r [rad/s].
    loss_tangent : ndarray (B,)
        tan δ = G″/G′ at ``frequency``: the result is leading order in it.
    H : float
        Layer thickness [m].
    gamma : float
        Liquid surface tension γ = (γ/γ_s) s G H [N/m].
    s, theta_s : float
        The scene.
    rheology : Rheology
    wall_time : float
        Seconds for all U from the solution (the static solve excluded).
    solve_time : float
        Seconds of the static solve (0 when a solution was given).
    solution : RidgeSolution
    """

    U: np.ndarray
    dissipation: np.ndarray
    force: np.ndarray
    delta_cos: np.ndarray
    delta_cos_error: np.ndarray
    delta_cos_linear: np.ndarray
    theta: np.ndarray | None
    frequency: np.ndarray
    loss_tangent: np.ndarray
    H: float
    gamma: float
    s: float
    theta_s: float
    rheology: Rheology
    wall_time: float
    solve_time: float
    solution: RidgeSolution = dataclasses.field(repr=False)

    @property
    def valid(self) -> np.ndarray:
        """Where tan δ at the ridge's frequency is below :data:`VALID_LOSS_TANGENT`."""
        return self.loss_tangent < VALID_LOSS_TANGENT

    def summary(self) -> dict:
        """The result as a plain, JSON-able dict (what ``softridge force --json`` prints).

        Returns
        -------
        dict
        """
        def lst(x):
            return None if x is None else [float(v) for v in x]

        return {"s": self.s, "theta_s_deg": self.theta_s, "H_m": self.H, "gamma_N_per_m": self.gamma,
                "rheology": type(self.rheology).__name__, "U_m_per_s": lst(self.U),
                "dissipation_W_per_m": lst(self.dissipation), "force_N_per_m": lst(self.force),
                "delta_cos": lst(self.delta_cos), "delta_cos_error": lst(self.delta_cos_error),
                "delta_cos_linear": lst(self.delta_cos_linear), "theta_deg": lst(self.theta),
                "frequency_rad_per_s": lst(self.frequency), "loss_tangent": lst(self.loss_tangent),
                "valid": [bool(v) for v in self.valid], "ridge_height": self.solution.ridge_height,
                "resolution": self.solution.resolution, "wall_time_s": self.wall_time,
                "solve_time_s": self.solve_time}


def check_speeds(U) -> np.ndarray:
    """Speeds as a non-empty 1-D float array of finite values > 0 [m/s].

    Parameters
    ----------
    U : float or array_like

    Returns
    -------
    ndarray (B,)

    Raises
    ------
    ValueError
        Naming U.

    Example
    -------
    >>> check_speeds(1e-6).tolist()
    [1e-06]
    """
    try:
        u = np.atleast_1d(np.asarray(U, dtype=float))
    except (TypeError, ValueError):
        raise ValueError(f"U (contact-line speed, m/s) must be a number or a 1-D array of numbers, got {U!r}") from None
    if u.ndim != 1 or u.size == 0:
        raise ValueError(f"U (contact-line speed, m/s) must be a non-empty 1-D array, got shape {u.shape}")
    bad = ~(np.isfinite(u) & (u > 0.0))
    if bad.any():
        raise ValueError(f"U (contact-line speed) must be finite and > 0 m/s, got {u[bad][0]!r}")
    return u


def _positive(name, value) -> float:
    x = finite_number(name, value)
    if not x > 0.0:
        raise ValueError(f"{name} must be > 0, got {value!r}")
    return x


def delta_cos_from_displacement(u, ls, s, gamma_ratio, rheology, speed):
    """cos θ_eq − cos θ = D/(γU) and its tip uncertainty for nodal displacements u, every speed.

    The β-slot of eq. (29) (beta_num) with the rheology's kernel, times its speed factor.
    JAX-differentiable in u, s, γ/γ_s, the rheology and the speeds.

    Parameters
    ----------
    u : array (n_nodes, 2)
        Displacements of a static solution, units of H.
    ls : LineSampling
    s, gamma_ratio : float
        γ_s/(GH) and γ/γ_s.
    rheology : Rheology
    speed : array (B,)
        U/H [1/s].

    Returns
    -------
    delta_cos, error : jax.Array (B,)
    """
    speed = jnp.asarray(speed, float)
    beta, tip = beta_parts_of_fields(one_field(u), ls, s, gamma_ratio, rheology.line_kernel(speed))[:2]
    factor = rheology.speed_factor(speed, s)
    return beta[0] * factor, tip[0] * factor


def dissipation_force(scene, rheology, U, *, H, theta_eq=None, solution: RidgeSolution | None = None,
                      resolution="default", sampling=None, cache=None) -> ForceVelocity:
    """D(U), F(U) = D/U and cos θ_eq − cos θ for every speed, from one static solve.

    Parameters
    ----------
    scene : Scene
        s = γ_s/(GH), θ_S and the elastic law (its G is ``rheology.G``).
    rheology : Rheology
        `rheology.ChassetThirion`, `rheology.Prony` (e.g. `rheology.from_measurements`).
    U : float or array_like (B,)
        Contact-line speeds [m/s], > 0.
    H : float
        Layer thickness [m], > 0: with G and s it fixes γ_s = sGH and γ.
    theta_eq : float, optional
        The liquid's equilibrium contact angle [deg] in (0, 180): gives θ(U).
    solution : RidgeSolution, optional
        A static solution of ``scene`` (skips the solve).
    resolution : str or Resolution
        Of the static solve.
    sampling : Sampling or str, optional
        Of the travelling-wave integral (default: named like the resolution).
    cache : SolverCache, optional

    Returns
    -------
    ForceVelocity

    Raises
    ------
    ValueError
        Naming the parameter (U, H, theta_eq, the rheology's fields), before any compute.
    TypeError
        For a rheology or solution of the wrong type.
    SolverError
        When the static solve fails.

    Example
    -------
    >>> ct = softridge.rheology.ChassetThirion(0.5, 1e-2, 1e3)                  # doctest: +SKIP
    >>> fv = dissipation_force(softridge.Scene(1.0, 120.0), ct, [1e-6, 1e-5], H=36e-6)  # doctest: +SKIP
    >>> fv.force, fv.loss_tangent                                                # doctest: +SKIP
    """
    scene = as_scene(scene)
    rheology = check_rheology(rheology)
    speeds = check_speeds(U)
    H = _positive("H (layer thickness, m)", H)
    if theta_eq is not None:
        theta_eq = finite_number("theta_eq (liquid equilibrium angle, deg)", theta_eq)
        if not 0.0 < theta_eq < 180.0:
            raise ValueError(f"theta_eq (liquid equilibrium angle) must lie in (0, 180) degrees, got {theta_eq!r}")
    smp = sampling_for(solution.resolution if isinstance(solution, RidgeSolution) else get_resolution(resolution),
                       sampling)
    cache = resolve_cache(cache)
    solution, solve_time = solved(scene, solution, resolution, cache)
    t0 = time.perf_counter()
    s, g = solution.s, solution.scene.gamma_ratio
    ls = line_sampling(solution, smp, cache=cache)
    dc, err = (np.asarray(x) for x in delta_cos_from_displacement(solution.displacement, ls, s, g, rheology,
                                                                 speeds / H))
    dc_lin = np.asarray(linear.dissipation_hat(s, g, speeds / H, rheology.loss_ratio))
    omega = speeds / (solution.ridge_height * H)
    tan_delta = np.asarray(rheology.loss_tangent(omega))
    wall = time.perf_counter() - t0
    gamma = g * s * float(rheology.G) * H
    theta = None
    if theta_eq is not None:
        c = math.cos(math.radians(theta_eq)) - dc
        with np.errstate(invalid="ignore"):
            theta = np.where(np.abs(c) <= 1.0, np.degrees(np.arccos(np.clip(c, -1.0, 1.0))), np.nan)
    return ForceVelocity(U=speeds, dissipation=dc * gamma * speeds, force=dc * gamma, delta_cos=dc,
                         delta_cos_error=err, delta_cos_linear=dc_lin, theta=theta, frequency=omega,
                         loss_tangent=tan_delta, H=H, gamma=gamma, s=s, theta_s=solution.theta_s,
                         rheology=rheology, wall_time=wall, solve_time=solve_time, solution=solution)


# --------------------------------------------------------------------------- derivatives
@jax.jit
def _delta_cos_vjp(z, displacement, ls, s, theta_s, rheology, speed, ct):
    def of(zr, s, theta_s, rheology, speed):
        return delta_cos_from_displacement(displacement(zr), ls, s, surface_energy_ratio(theta_s), rheology, speed)[0]

    value, vjp = jax.vjp(of, z, s, theta_s, rheology, speed)
    return value, vjp(ct)


def dissipation_gradient(solution: RidgeSolution, rheology, speed, cotangent=None, sampling=None, cache=None):
    """cos θ_eq − cos θ at every speed and the gradient of Σ_i w_i (cos θ_eq − cos θ)_i.

    In s, θ_S (per degree) and the material through one adjoint solve at the equilibrium
    (`implicit.implicit_gradient`), and explicitly in the rheology and the speeds.

    Parameters
    ----------
    solution : RidgeSolution
    rheology : Rheology
    speed : array (B,)
        U/H [1/s].
    cotangent : array (B,), optional
        The weights w (default: ones).
    sampling : Sampling or str, optional
    cache : SolverCache, optional

    Returns
    -------
    value : ndarray (B,)
    grad : dict
        ``{"s", "theta_s": float, "material": Material, "rheology": Rheology, "speed": ndarray}``.

    Raises
    ------
    SolverError
        When the adjoint solve fails (a singular Hessian).
    """
    cache = resolve_cache(cache)
    speed = jnp.asarray(speed, float)
    ct = jnp.ones(speed.shape) if cotangent is None else jnp.asarray(cotangent, float)
    smp = sampling_for(solution.resolution, sampling)
    ls = line_sampling(solution, smp, cache=cache)
    disc, z, factor, hvp = adjoint_parts(solution, cache)
    sc = solution.scene
    displacement = state_displacement(disc.free, disc.mesh.n_nodes, ls)
    value, (dz, ds, dtheta, drheo, dspeed) = _delta_cos_vjp(
        displacement.pad(z), displacement, padded_lines(ls), np.float64(sc.s), np.float64(sc.theta_s), rheology,
        speed, ct)
    params = scene_parameters(solution)
    explicit = {"s": ds, "theta_s": dtheta, "material": jax.tree_util.tree_map(jnp.zeros_like, params["material"])}
    grad, _ = ridge_implicit_gradient(solution, disc, z, factor, hvp, np.asarray(dz)[: z.size], explicit)
    return np.asarray(value), {"s": float(grad["s"]), "theta_s": float(grad["theta_s"]),
                               "material": jax.tree_util.tree_map(float, grad["material"]),
                               "rheology": jax.tree_util.tree_map(np.asarray, drheo), "speed": np.asarray(dspeed)}


def dissipation_value(s, theta_s, rheology, U, H, material=None, *, I_m=None, model=None, resolution="default",
                      sampling=None, cache=None) -> jax.Array:
    """D(U) [W/m] at every speed as a differentiable JAX function (reverse mode: `jax.grad`, `jax.vjp`).

    D = (cos θ_eq − cos θ)·γU with γ = (γ/γ_s) s G H; the derivative in s, θ_S (per
    degree) and the material is the implicit adjoint at the static equilibrium (one
    adjoint solve per cotangent), in the rheology's parameters (G, n, λ, g_k, τ_k), U
    and H explicit.

    Parameters
    ----------
    s, theta_s : float
        γ_s/(GH) and θ_S [deg].
    rheology : Rheology
    U : array (B,)
        Speeds [m/s].
    H : float
        Layer thickness [m].
    material : Material or str, optional
        The elastic law (default Neo-Hookean); ``I_m``/``model`` as for `beta_value`.
    resolution, sampling, cache
        As for `dissipation_force`.

    Returns
    -------
    jax.Array (B,)

    Raises
    ------
    ValueError
        For concrete inputs out of range (before any compute).
    SolverError
        When the static solve of a concrete scene fails.

    Example
    -------
    >>> f = lambda p: dissipation_value(1.0, 120.0, p, jnp.array([1e-6]), 36e-6).sum()  # doctest: +SKIP
    >>> jax.grad(f)(prony).g                                                            # doctest: +SKIP
    """
    if not (jax.config.jax_enable_x64):
        raise RuntimeError("softridge computes in float64: call softridge.enable_x64() before dissipation_value")
    material = as_material(material, model=model, I_m=I_m) if not isinstance(material, jax.Array) else material
    for x, check in ((s, check_s), (theta_s, check_theta)):
        if is_concrete(x):
            check(x)
    check_rheology(rheology)
    if is_concrete(U):
        check_speeds(U)
    if is_concrete(H):
        _positive("H (layer thickness, m)", H)
    res = get_resolution(resolution)
    smp = sampling_for(res, sampling)
    cache = resolve_cache(cache)
    if all(is_concrete(x) for x in (s, theta_s, *jax.tree_util.tree_leaves(material))):
        solution_for(Scene(float(s), float(theta_s), material), res, cache)  # a SolverError arrives as itself
    f64 = functools.partial(jnp.asarray, dtype=jnp.float64)
    args = (f64(s), f64(theta_s), jax.tree_util.tree_map(f64, material), jax.tree_util.tree_map(f64, rheology),
            jnp.atleast_1d(f64(U)) / f64(H))
    dc = _delta_cos_function(res, smp, cache)(*args)
    gamma = surface_energy_ratio(args[1]) * args[0] * args[3].G * f64(H)
    return dc * gamma * jnp.atleast_1d(f64(U))


def _delta_cos_function(res, smp, cache):
    """cos θ_eq − cos θ as a `jax.custom_vjp` of (s, θ_S, material, rheology, U/H), on the host."""
    def host_solution(s, theta_s, material):
        scene = Scene(float(s), float(theta_s), jax.tree_util.tree_map(float, material))
        sol, _ = solution_for(scene, res, cache)
        return scene, sol

    def value_host(s, theta_s, material, rheology, speed):
        scene, sol = host_solution(s, theta_s, material)
        ls = cache.get("sampling", (mesh_key(scene, res), smp), lambda: line_sampling(sol, smp, cache=cache))
        return np.asarray(delta_cos_from_displacement(sol.displacement, ls, scene.s, scene.gamma_ratio, rheology,
                                                      speed)[0], dtype=np.float64)

    def vjp_host(s, theta_s, material, rheology, speed, ct):
        _, sol = host_solution(s, theta_s, material)
        _, g = dissipation_gradient(sol, rheology, speed, ct, smp, cache)
        f = np.float64
        return (f(g["s"]), f(g["theta_s"]), jax.tree_util.tree_map(f, g["material"]),
                jax.tree_util.tree_map(lambda x: np.asarray(x, np.float64), g["rheology"]),
                np.asarray(g["speed"], np.float64))

    def shape(x):
        return jax.ShapeDtypeStruct(jnp.shape(x), jnp.float64)

    @jax.custom_vjp
    def delta_cos(s, theta_s, material, rheology, speed):
        return jax.pure_callback(value_host, shape(speed), s, theta_s, material, rheology, speed,
                                 vmap_method="sequential")

    def fwd(*args):
        return delta_cos(*args), args

    def bwd(args, ct):
        shapes = jax.tree_util.tree_map(shape, args)
        return jax.pure_callback(vjp_host, shapes, *args, ct, vmap_method="sequential")

    delta_cos.defvjp(fwd, bwd)
    return delta_cos
