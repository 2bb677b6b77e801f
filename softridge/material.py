"""Hyperelastic energy densities W(F, p) of the substrate, in units of G.

Both include the incompressibility multiplier −p (det F − 1); the undeformed state
is stress-free for p = 1 (i.e. p = G), which is why solves start there.
"""

from __future__ import annotations

import dataclasses

import jax
import jax.numpy as jnp

MODELS = ("neo-hookean", "gent")


def strain_invariant(F: jax.Array) -> jax.Array:
    """I = tr(F·Fᵀ) − 2, the plane-strain first invariant, zero at rest."""
    return jnp.sum(F * F) - 2.0


@jax.tree_util.register_dataclass
@dataclasses.dataclass(frozen=True)
class NeoHookean:
    """Incompressible Neo-Hookean solid, eq. (W_Neo_Hookean)."""

    name = "neo-hookean"

    def energy_density(self, F: jax.Array, p: jax.Array) -> jax.Array:
        return 0.5 * strain_invariant(F) - p * (jnp.linalg.det(F) - 1.0)

    def strain_margin(self, I: jax.Array) -> jax.Array:
        """Positive while the state is admissible (always, for Neo-Hookean)."""
        return jnp.ones_like(I)


@jax.tree_util.register_dataclass
@dataclasses.dataclass(frozen=True)
class Gent:
    """Incompressible Gent solid, eq. (W_Gent); I_m bounds the invariant I."""

    I_m: jax.Array | float
    name = "gent"

    def energy_density(self, F: jax.Array, p: jax.Array) -> jax.Array:
        I = strain_invariant(F)
        x = I / self.I_m
        arg = 1.0 - x
        # The solver never accepts a state with arg ≤ 0 (see strain_margin); the
        # `where` keeps gradients finite for trial states it is about to reject.
        # log1p keeps W accurate for large I_m (W → ½ I, Neo-Hookean).
        W = -0.5 * self.I_m * jnp.log1p(-jnp.where(arg > 0.0, x, 0.0))
        W = jnp.where(arg > 0.0, W, jnp.inf)
        return W - p * (jnp.linalg.det(F) - 1.0)

    def strain_margin(self, I: jax.Array) -> jax.Array:
        """1 − I/I_m: must stay positive at every quadrature point."""
        return 1.0 - I / self.I_m


def make_material(model: str, I_m: float | None):
    if model == "neo-hookean":
        return NeoHookean()
    if model == "gent":
        return Gent(I_m=float(I_m))
    raise ValueError(f"model must be one of {MODELS}, got {model!r}")
