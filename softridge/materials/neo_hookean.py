"""The incompressible Neo-Hookean solid, eq. (2) of the paper (W_Neo_Hookean)."""

from __future__ import annotations

import dataclasses

import jax
import jax.numpy as jnp

from .base import Material, static_field


@jax.tree_util.register_dataclass
@dataclasses.dataclass(frozen=True)
class NeoHookean(Material):
    """Incompressible Neo-Hookean solid: W = (G/2) I, I = tr(F·Fᵀ) − 2.

    Parameters
    ----------
    formulation : {"isochoric", "paper"}
        The discrete strain measure (see `softridge.materials.base`).

    Example
    -------
    >>> NeoHookean().name
    'neo-hookean'
    """

    formulation: str = static_field("isochoric")
    name = "neo-hookean"

    def strain_energy(self, I: jax.Array) -> jax.Array:
        return 0.5 * jnp.asarray(I)
