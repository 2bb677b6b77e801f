"""A law seen through a shifted volume: the solver's bridge across a fold between quadrature points.

Not a material of the paper and not in the registry. `softridge.ridge` uses it when the
exactly interpolated solution of a coarser level folds (det F ≤ 0) at a few quadrature
points of the finer one: with det F replaced by det F + δ in the isochoric invariant and in
its admissibility, that state is admissible, Newton finds the equilibrium of the shifted
law on the finer level, and δ → 0 by continuation leads to the equilibrium of the law
itself. Where det F = 1, as almost everywhere in an incompressible layer, the shifted law
is the law: the shift changes the problem only where the volume is lost.
"""

from __future__ import annotations

import dataclasses

import jax

from .base import Material


@jax.tree_util.register_dataclass
@dataclasses.dataclass(frozen=True)
class VolumeShifted(Material):
    """``law`` with its isochoric invariant tr(F·Fᵀ)(1 + δ)/(det F + δ) − 2 and det F + δ > 0.

    Parameters
    ----------
    law : Material
        An isochoric-formulation law (its strain energy and bound are used as they are).
    volume_shift : float
        δ ≥ 0; 0 gives the law's own energy.

    Example
    -------
    >>> import jax.numpy as jnp
    >>> from softridge.materials import NeoHookean
    >>> folded = jnp.array([[1.0, 0.0], [0.0, -0.1]])  # det F = −0.1
    >>> round(float(VolumeShifted(NeoHookean(), 0.5).strain_margin(folded)), 6)
    0.4
    """

    law: Material
    volume_shift: float
    name = "volume-shifted"

    @property
    def formulation(self) -> str:
        return self.law.formulation

    @property
    def bounds_strain(self) -> bool:
        return self.law.bounds_strain

    def strain_energy(self, I: jax.Array) -> jax.Array:
        """The law's W/G (`Material.strain_energy`), of the shifted invariant."""
        return self.law.strain_energy(I)

    def strain_bound(self, I: jax.Array) -> jax.Array:
        """The law's bound (`Material.strain_bound`), of the shifted invariant."""
        return self.law.strain_bound(I)
