"""Hyperelastic energy densities W(F, p) of the substrate, in units of G.

Both laws carry the incompressibility multiplier −p (det F − 1) of eqs.
(W_Neo_Hookean) and (W_Gent). Two discrete formulations, identical in the continuum
(where det F = 1), differ in the strain measure the law sees:

* ``"paper"``: I = tr(F·Fᵀ) − 2, as printed. The undeformed state is stress-free for
  p = G. Taylor–Hood enforces det F = 1 only weakly, and where it fails this W
  *rewards* lost volume (tr FFᵀ shrinks with det F): on thin layers (s ≳ 1e3),
  sheared by ~10, det F drifts to 0.06–1.9 and continuation stalls.
* ``"isochoric"`` (default): Ī = tr(F·Fᵀ)/det F − 2, the invariant of the
  volume-preserving part F/√det F. Volume changes cost nothing but the multiplier, so
  the weak constraint holds; the stress-free pressure is p = 0 and p differs from the
  paper's multiplier by G Ī/2 + G (Cauchy stresses agree). Requires det F > 0.
"""

from __future__ import annotations

import dataclasses

import jax
import jax.numpy as jnp

MODELS = ("neo-hookean", "gent")
FORMULATIONS = ("isochoric", "paper")


def strain_invariant(F: jax.Array) -> jax.Array:
    """I = tr(F·Fᵀ) − 2, the plane-strain first invariant, zero at rest."""
    return jnp.sum(F * F) - 2.0


def isochoric_invariant(F: jax.Array) -> jax.Array:
    """Ī = tr(F·Fᵀ)/det F − 2: the first invariant of F/√det F (plane strain)."""
    return jnp.sum(F * F) / jnp.linalg.det(F) - 2.0


def _static():
    return dataclasses.field(default=True, metadata={"static": True})


class _Formulation:
    """What both laws share through their ``isochoric`` flag."""

    isochoric: bool

    def invariant(self, F: jax.Array) -> jax.Array:
        """The strain measure the law sees: Ī (isochoric) or I (paper)."""
        return isochoric_invariant(F) if self.isochoric else strain_invariant(F)

    @property
    def rest_pressure(self) -> float:
        """The multiplier that makes the undeformed state stress-free (units of G)."""
        return 0.0 if self.isochoric else 1.0


@jax.tree_util.register_dataclass
@dataclasses.dataclass(frozen=True)
class NeoHookean(_Formulation):
    """Incompressible Neo-Hookean solid, eq. (W_Neo_Hookean)."""

    isochoric: bool = _static()
    name = "neo-hookean"

    def energy_density(self, F: jax.Array, p: jax.Array) -> jax.Array:
        J = jnp.linalg.det(F)
        W = 0.5 * self.invariant(F)
        if self.isochoric:  # trial states with det F ≤ 0 are rejected (strain_margin)
            W = jnp.where(J > 0.0, W, jnp.inf)
        return W - p * (J - 1.0)

    def strain_margin(self, F: jax.Array) -> jax.Array:
        """Positive while the state is admissible: det F > 0 for the isochoric form."""
        return jnp.linalg.det(F) if self.isochoric else jnp.ones(F.shape[:-2])

    @property
    def checks_admissibility(self) -> bool:
        return self.isochoric


@jax.tree_util.register_dataclass
@dataclasses.dataclass(frozen=True)
class Gent(_Formulation):
    """Incompressible Gent solid, eq. (W_Gent); I_m bounds the invariant."""

    I_m: jax.Array | float
    isochoric: bool = _static()
    name = "gent"

    def energy_density(self, F: jax.Array, p: jax.Array) -> jax.Array:
        J = jnp.linalg.det(F)
        x = self.invariant(F) / self.I_m
        ok = (1.0 - x > 0.0) & (J > 0.0) if self.isochoric else 1.0 - x > 0.0
        # The solver never accepts a state outside (see strain_margin); the `where`
        # keeps gradients finite for trial states it is about to reject.
        # log1p keeps W accurate for large I_m (W → ½ I, Neo-Hookean).
        W = -0.5 * self.I_m * jnp.log1p(-jnp.where(ok, x, 0.0))
        W = jnp.where(ok, W, jnp.inf)
        return W - p * (J - 1.0)

    def strain_margin(self, F: jax.Array) -> jax.Array:
        """1 − I/I_m (and det F for the isochoric form): must stay positive."""
        margin = 1.0 - self.invariant(F) / self.I_m
        return jnp.minimum(margin, jnp.linalg.det(F)) if self.isochoric else margin

    checks_admissibility = True


def make_material(model: str, I_m: float | None, formulation: str = "isochoric"):
    if formulation not in FORMULATIONS:
        raise ValueError(f"formulation must be one of {FORMULATIONS}, got {formulation!r}")
    isochoric = formulation == "isochoric"
    if model == "neo-hookean":
        return NeoHookean(isochoric=isochoric)
    if model == "gent":
        return Gent(I_m=float(I_m), isochoric=isochoric)
    raise ValueError(f"model must be one of {MODELS}, got {model!r}")
