"""Exact derivatives of a ridge's outputs (h_r, β) in the scene's parameters.

The generic rule of `softridge.implicit` applied to the ridge: the residual
r(z; s, θ_S, material) = ∂𝒰/∂z of `softridge.energy`, with θ_S → γ/γ_s inside (so
JAX carries the chain rule of eq. (4), theta_s), the factorisation the solve left in the cache
as preconditioner. The derivatives are those of the discrete problem on the
solution's fixed mesh (what a finite difference of `resolve_ridge` measures).
"""

from __future__ import annotations

import dataclasses

import jax
import jax.numpy as jnp
import numpy as np

from . import blockwise
from .dissipation import (
    LineSampling,
    beta_parts_of_line_F,
    line_deformation_gradient,
    padded_lines,
    state_displacement,
)
from .energy import residual
from .implicit import implicit_gradient
from .kernel import as_kernel
from .ridge import factorization, workspace
from .scene import surface_energy_ratio
from .solution import RidgeSolution
from .solver_cache import resolve_cache


@dataclasses.dataclass(frozen=True)
class RidgeResidual:
    """r(z, p, arrays) for the parameter pytree p = {s, theta_s, material} (hashable:
    a static argument of the jitted adjoint)."""

    n_full: int

    def __call__(self, z, p, arrays):
        load = surface_energy_ratio(p["theta_s"])
        return residual(z, arrays, p["material"], p["s"], load, n_full=self.n_full)


def scene_parameters(solution: RidgeSolution) -> dict:
    """The differentiable parameters of a solution's scene, as a pytree of JAX scalars."""
    sc = solution.scene
    return {"s": jnp.asarray(sc.s, float), "theta_s": jnp.asarray(sc.theta_s, float), "material": sc.material}


def adjoint_parts(solution: RidgeSolution, cache):
    """What an adjoint solve at the equilibrium needs (`implicit.implicit_gradient`).

    Parameters
    ----------
    solution : RidgeSolution
    cache : SolverCache

    Returns
    -------
    disc : Discretization
    z : ndarray (n_dofs,)
        The equilibrium state.
    factor : Factorization
        Of the Hessian there.
    hvp : callable
        v ↦ ∂²𝒰/∂z² v at z (numpy in, numpy out).
    """
    disc, z, _ = workspace(solution, cache)
    factor = factorization(solution, cache)
    sc = solution.scene

    def hvp(v):  # the Newton kernel itself (block by block, shared with the solve)
        return blockwise.hessian_vector_product(disc, sc.material, sc.s, z, v)

    return disc, z, factor, hvp


def ridge_implicit_gradient(solution: RidgeSolution, disc, z, factor, hvp, dJ_dz, dJ_dp=None) -> tuple[dict, object]:
    """`implicit.implicit_gradient` of the ridge residual at a solution's equilibrium.

    On the bucketed arrays of the discretisation (`assembly.BucketedArrays`), so that
    meshes of one size bucket share the compiled parameter contraction.

    Parameters
    ----------
    solution : RidgeSolution
    disc, z, factor, hvp
        From `adjoint_parts`.
    dJ_dz : ndarray (n_dofs,)
        ∂J/∂z at the equilibrium.
    dJ_dp : dict, optional
        The explicit ∂J/∂p, like `scene_parameters`.

    Returns
    -------
    grad : dict
        Like `scene_parameters`.
    stats : AdjointStats
    """
    b = disc.bucketed
    return implicit_gradient(RidgeResidual(b.n_full), z, scene_parameters(solution), (b.arrays,), hvp, factor,
                             dJ_dz, dJ_dp, pad=b.pad)


def ridge_height_gradient(solution: RidgeSolution, cache=None) -> dict:
    """dh_r/dp for p = s, θ_S (per degree) and the material's parameters.

    Parameters
    ----------
    solution : RidgeSolution
    cache : SolverCache, optional

    Returns
    -------
    dict
        ``{"s": float, "theta_s": float, "material": Material}`` — the material entry is
        a pytree of the same law holding the derivatives in its parameters.

    Raises
    ------
    SolverError
        When the adjoint solve fails (a singular Hessian).
    """
    cache = resolve_cache(cache)
    disc, z, factor, hvp = adjoint_parts(solution, cache)
    e = np.zeros(z.size)
    e[int(disc.arrays.tip_uy)] = 1.0  # h_r = z[tip]: no explicit parameter dependence
    grad, _ = ridge_implicit_gradient(solution, disc, z, factor, hvp, e)
    return _floats(grad)


@jax.jit
def _state_line_F(z, displacement, ls):
    """F at the samples of ls from the padded state z (per mesh bucket: a few gathers)."""
    return line_deformation_gradient(displacement(z), ls)


@jax.jit
def _state_cotangent(z, displacement, ls, F_cotangent):
    """dβ/dz from dβ/dF: the transpose of the (affine) map z → F at the samples."""
    return jax.vjp(lambda zr: _state_line_F(zr, displacement, ls), z)[1](F_cotangent)[0]


@jax.jit
def _beta_value_and_grad(F, lines, s, theta_s, kernel):
    """β and its derivatives in (F, s, θ_S, kernel): compiled per line shape, not per mesh."""
    def beta_of(F, s, theta_s, kernel):
        return beta_parts_of_line_F(F[None], lines, s, surface_energy_ratio(theta_s), kernel)[0][0]

    return jax.value_and_grad(beta_of, argnums=(0, 1, 2, 3))(F, s, theta_s, kernel)


def beta_value_and_gradient(solution: RidgeSolution, ls: LineSampling, n, cache=None) -> tuple[float, dict]:
    """β and dβ/dp for p = s, θ_S, the material's parameters (one adjoint solve) and n
    (no solve at all).

    Parameters
    ----------
    solution : RidgeSolution
    ls : LineSampling
        The sample lines of β (`dissipation.line_sampling`).
    n : float or PowerLaw
        The Chasset–Thirion exponent.
    cache : SolverCache, optional

    Returns
    -------
    beta : float
    grad : dict
        ``{"s", "theta_s", "n": float, "material": Material of derivatives}``.
    """
    cache = resolve_cache(cache)
    disc, z, factor, hvp = adjoint_parts(solution, cache)
    sc = solution.scene
    kernel = as_kernel(n)
    displacement = state_displacement(disc.free, disc.mesh.n_nodes, ls)
    padded = padded_lines(ls)
    zp = displacement.pad(z)
    value, (dF, ds, dtheta, dkernel) = _beta_value_and_grad(_state_line_F(zp, displacement, padded), padded.lines,
                                                            np.float64(sc.s), np.float64(sc.theta_s), kernel)
    dz = np.asarray(_state_cotangent(zp, displacement, padded, dF))[: z.size]
    explicit = {"s": ds, "theta_s": dtheta,
                "material": jax.tree_util.tree_map(jnp.zeros_like, scene_parameters(solution)["material"])}
    grad, _ = ridge_implicit_gradient(solution, disc, z, factor, hvp, dz, explicit)
    out = _floats(grad)
    out["n"] = float(dkernel.n)
    return float(value), out


def _floats(grad: dict) -> dict:
    return {"s": float(grad["s"]), "theta_s": float(grad["theta_s"]),
            "material": jax.tree_util.tree_map(float, grad["material"])}
