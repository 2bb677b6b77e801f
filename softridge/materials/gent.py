"""The incompressible Gent solid, eq. (10) of the paper (W_Gent): finite extensibility."""

from __future__ import annotations

import dataclasses
import math
from types import MappingProxyType

import jax
import jax.numpy as jnp

from .base import Material, static_field


@jax.tree_util.register_dataclass
@dataclasses.dataclass(frozen=True)
class Gent(Material):
    """Incompressible Gent solid: W = −(G I_m/2) ln(1 − I/I_m); the stress diverges as I → I_m.

    Parameters
    ----------
    I_m : float
        The bound of the invariant I = tr(F·Fᵀ) − 2, > 0 (I_m → ∞: Neo-Hookean).
    formulation : {"isochoric", "paper"}
        The discrete strain measure (see `softridge.materials.base`).

    Raises
    ------
    ValueError
        If I_m is not a finite number > 0.

    Example
    -------
    >>> Gent(10.0).parameters
    {'I_m': 10.0}
    """

    I_m: float
    formulation: str = static_field("isochoric")
    name = "gent"
    bounds_strain = True
    ranges = MappingProxyType({"I_m": (0.0, math.inf)})

    def strain_energy(self, I: jax.Array) -> jax.Array:
        # log1p keeps W accurate for large I_m (W → ½ I, Neo-Hookean)
        return -0.5 * self.I_m * jnp.log1p(-I / self.I_m)

    def strain_bound(self, I: jax.Array) -> jax.Array:
        return 1.0 - I / self.I_m
