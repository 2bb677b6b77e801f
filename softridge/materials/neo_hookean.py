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

    The base (`softridge.materials.base`) adds the incompressibility multiplier
    −p (det F − 1) of eq. (2).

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
        """W/G = ½ I.

        Parameters
        ----------
        I : jax.Array

        Returns
        -------
        jax.Array

        Example
        -------
        >>> float(NeoHookean().strain_energy(2.0))
        1.0
        """
        return 0.5 * jnp.asarray(I)
