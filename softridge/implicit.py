"""Implicit differentiation through the static equilibrium r(z; s, γ/γ_s, I_m) = 0.

For an output J(z, p) of the converged state z(p) (β, h_r) the total derivative is

    dJ/dp = ∂J/∂p − λᵀ ∂r/∂p,     H λ = ∂J/∂z     (H = ∂r/∂z, symmetric),

so every parameter costs one adjoint solve in total, not one solve each — and the
Newton iterations are never differentiated. The adjoint system reuses the
factorisation Newton left at the solution: it preconditions GMRES on exact
Hessian-vector products, which makes the solve exact to its tolerance even when the
factor is a step or two old. The derivatives are those of the discrete problem on
the solution's fixed mesh (what a finite difference of `resolve_ridge` measures).
"""

from __future__ import annotations

import dataclasses
import functools
import math

import jax
import jax.numpy as jnp
import numpy as np
import scipy.sparse.linalg as spla

from .dissipation import LineSampling, beta_from_displacement
from .energy import hessian_values, hessian_vector_product, residual
from .errors import SolverError
from .linsolve import Factorization
from .material import Gent, NeoHookean
from .ridge import workspace
from .solution import RidgeSolution

PARAMETERS = ("s", "theta_s", "I_m")


@dataclasses.dataclass(frozen=True)
class AdjointStats:
    krylov_iterations: int
    relative_residual: float
    refactorized: bool


def _material(model: str, I_m, formulation: str):
    isochoric = formulation == "isochoric"
    return Gent(I_m=I_m, isochoric=isochoric) if model == "gent" else NeoHookean(isochoric=isochoric)


def adjoint_solve(solution: RidgeSolution, rhs: np.ndarray, rtol: float = 1e-12) -> tuple[np.ndarray, AdjointStats]:
    """λ with H λ = rhs at the solution (H symmetric, so the adjoint is the tangent system)."""
    disc, z, factor = workspace(solution)
    p = solution.parameters
    material = _material(p.model, p.I_m, solution.formulation)
    a, nf = disc.arrays, disc.n_full
    zj = jnp.asarray(z)
    refactorized = factor is None
    if refactorized:
        factor = Factorization(disc.csr(np.asarray(hessian_values(zj, a, material, p.s, n_full=nf))))
        solution.workspace["factorization"] = factor

    def hvp(v):
        return np.asarray(hessian_vector_product(zj, jnp.asarray(v), a, material, p.s, p.gamma_ratio, n_full=nf))

    A = spla.LinearOperator((z.size, z.size), matvec=hvp, dtype=float)
    count = [0]

    def cb(_):
        count[0] += 1

    x0 = factor.solve(rhs)
    lam, info = spla.gmres(A, rhs, x0=x0, M=factor.as_operator(), rtol=rtol, atol=0.0, restart=20, maxiter=5,
                           callback=cb, callback_type="pr_norm")
    rel = float(np.linalg.norm(hvp(lam) - rhs) / max(np.linalg.norm(rhs), 1e-300))
    if info != 0 and rel > 1e3 * rtol or not np.all(np.isfinite(lam)):
        raise SolverError(
            "adjoint solve at the equilibrium did not converge",
            {"gmres_info": info, "relative_residual": rel, "krylov_iterations": count[0],
             "suggestion": "the Hessian may be singular here (a bifurcation): check solution.residual_history"},
        )
    return lam, AdjointStats(count[0], rel, refactorized)


@functools.partial(jax.jit, static_argnames=("n_full", "model", "formulation"))
def _residual_parameter_grad(z, lam, a, s, load, I_m, n_full, model, formulation):
    def contracted(s, load, I_m):
        return jnp.dot(lam, residual(z, a, _material(model, I_m, formulation), s, load, n_full=n_full))

    return jax.grad(contracted, argnums=(0, 1, 2))(s, load, I_m)


def parameter_vjp(solution: RidgeSolution, lam: np.ndarray) -> dict:
    """λᵀ ∂r/∂p for p = s, θ_S (degrees) and I_m (0 for Neo-Hookean)."""
    disc, z, _ = workspace(solution)
    p = solution.parameters
    a, nf = disc.arrays, disc.n_full
    I_m = 1.0 if p.I_m is None else p.I_m
    ds, dload, dI = _residual_parameter_grad(jnp.asarray(z), jnp.asarray(lam), a, p.s, p.gamma_ratio, I_m,
                                             n_full=nf, model=p.model, formulation=solution.formulation)
    return {
        "s": float(ds),
        "theta_s": float(dload) * _dload_dtheta(p.theta_s),
        "I_m": float(dI) if p.model == "gent" else 0.0,
    }


def _dload_dtheta(theta_s_deg: float) -> float:
    """d(γ/γ_s)/dθ_S with γ/γ_s = 2 cos(θ_S/2) and θ_S in degrees."""
    return -math.sin(math.radians(theta_s_deg) / 2.0) * math.pi / 180.0


def ridge_height_gradient(solution: RidgeSolution) -> dict:
    """dh_r/dp for p = s, θ_S, I_m: h_r = z[tip] has no explicit parameter dependence."""
    disc, z, _ = workspace(solution)
    e = np.zeros(z.size)
    e[int(disc.arrays.tip_uy)] = 1.0
    lam, _ = adjoint_solve(solution, e)
    return {k: -v for k, v in parameter_vjp(solution, lam).items()}


@functools.partial(jax.jit, static_argnames=("n_nodes", "n_full"))
def _beta_value_and_grad(z, free, ls, s, load, n, n_nodes, n_full):
    def beta_of(zr, s, load, n):
        u = jnp.zeros(n_full).at[free].set(zr)[: 2 * n_nodes].reshape(n_nodes, 2)
        return beta_from_displacement(u, ls, s, load, n)

    return jax.value_and_grad(beta_of, argnums=(0, 1, 2, 3))(z, s, load, n)


def beta_value_and_gradient(solution: RidgeSolution, ls: LineSampling, n: float) -> tuple[float, dict]:
    """β and dβ/dp for p = s, θ_S, I_m (one adjoint solve) and n (no solve at all)."""
    disc, z, _ = workspace(solution)
    p = solution.parameters
    value, grads = _beta_value_and_grad(jnp.asarray(z), jnp.asarray(disc.free), ls, p.s, p.gamma_ratio, n,
                                        n_nodes=disc.mesh.n_nodes, n_full=disc.n_full)
    dz, ds, dload, dn = (np.asarray(g) for g in grads)
    lam, _ = adjoint_solve(solution, dz)
    implicit = parameter_vjp(solution, lam)
    return float(value), {
        "s": float(ds) - implicit["s"],
        "theta_s": float(dload) * _dload_dtheta(p.theta_s) - implicit["theta_s"],
        "I_m": -implicit["I_m"],
        "n": float(dn),
    }
