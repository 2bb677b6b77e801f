"""Implicit differentiation of an output J(z*, p) of an equilibrium r(z*; p) = 0.

For the converged state z*(p) the total derivative is

    dJ/dp = ∂J/∂p − λᵀ ∂r/∂p,     H λ = ∂J/∂z     (H = ∂r/∂z, symmetric),

so any number of parameters costs one adjoint solve, and the iterations that found z*
are never differentiated. This module knows nothing of ridges: it takes the residual as
a function r(z, p, *args) of a parameter pytree p, the Hessian-vector product at z*
and a factorisation near H (which preconditions `linsolve.polished_solve`).
"""

from __future__ import annotations

import dataclasses
import functools

import jax
import jax.numpy as jnp
import numpy as np

from .errors import SolverError
from .linsolve import Factorization, polished_solve


@dataclasses.dataclass(frozen=True)
class AdjointStats:
    """What the adjoint solve did: GMRES iterations and the relative residual reached."""

    krylov_iterations: int
    relative_residual: float


# The relative residual asked of the adjoint: above the round-off floor of the exact
# Hessian-vector products, which on thin layers (κ(H) ~ 1e10) lies at a few 1e-12: asked
# for less, GMRES spends its whole budget at the floor for no change in the gradient.
ADJOINT_RTOL = 1e-10


def adjoint_solve(factor: Factorization, hvp, rhs: np.ndarray,
                  rtol: float = ADJOINT_RTOL) -> tuple[np.ndarray, AdjointStats]:
    """λ with H λ = rhs (H symmetric, so the adjoint system is the tangent system).

    Parameters
    ----------
    factor : Factorization
        An LU of H or of a nearby Hessian (the preconditioner).
    hvp : callable
        v ↦ H v at the equilibrium.
    rhs : ndarray
        ∂J/∂z.
    rtol : float
        Relative residual asked of GMRES.

    Returns
    -------
    lam : ndarray
    stats : AdjointStats

    Raises
    ------
    SolverError
        When GMRES does not reach the tolerance (a singular Hessian: a bifurcation).
    """
    rhs = np.asarray(rhs, float)
    lam, ks = polished_solve(factor, hvp, rhs, x0=factor.solve(rhs), rtol=rtol, restart=20, maxiter=5)
    rel = float(np.linalg.norm(hvp(lam) - rhs) / max(np.linalg.norm(rhs), 1e-300))
    if (ks.info != 0 and rel > 1e3 * rtol) or not np.all(np.isfinite(lam)):
        raise SolverError(
            "adjoint solve at the equilibrium did not converge",
            {"gmres_info": ks.info, "relative_residual": rel, "krylov_iterations": ks.iterations,
             "suggestion": "the Hessian may be singular here (a bifurcation): check solution.residual_history"},
        )
    return lam, AdjointStats(ks.iterations, rel)


@functools.partial(jax.jit, static_argnums=(0,))
def _contracted_grad(residual, z, lam, params, *args):
    return jax.grad(lambda p: jnp.dot(lam, residual(z, p, *args)))(params)


def parameter_vjp(residual, z, lam, params, *args):
    """λᵀ ∂r/∂p as a pytree like ``params``.

    Parameters
    ----------
    residual : callable
        r(z, params, *args); hashable (it is a static argument of a jitted function:
        use a module-level function or a frozen dataclass).
    z, lam : arrays
        The equilibrium and the adjoint solution.
    params : pytree
        The parameters to differentiate in.
    *args
        Further arguments of ``residual`` (arrays: not differentiated).
    """
    return _contracted_grad(residual, jnp.asarray(z), jnp.asarray(lam), params, *args)


def implicit_gradient(residual, z, params, args, hvp, factor, dJ_dz, dJ_dp=None, pad=None):
    """dJ/dp = ∂J/∂p − λᵀ ∂r/∂p with H λ = ∂J/∂z: one adjoint solve.

    Parameters
    ----------
    residual, z, params, args
        As for `parameter_vjp` (``args`` a tuple).
    hvp, factor
        As for `adjoint_solve`.
    dJ_dz : ndarray
        ∂J/∂z at the equilibrium.
    dJ_dp : pytree, optional
        The explicit ∂J/∂p (like ``params``; zero when None).
    pad : callable, optional
        Makes a vector of z's size the size ``residual`` takes (arrays padded to size
        buckets: the padded rows get zero weight); None when it takes z as it is.

    Returns
    -------
    grad : pytree like ``params``
    stats : AdjointStats
    """
    lam, stats = adjoint_solve(factor, hvp, dJ_dz)
    if pad is not None:
        z, lam = pad(z), pad(lam)
    vjp = parameter_vjp(residual, z, lam, params, *args)
    if dJ_dp is None:
        return jax.tree_util.tree_map(lambda g: -g, vjp), stats
    return jax.tree_util.tree_map(lambda a, g: a - g, dJ_dp, vjp), stats
