"""The incompressible Gent solid, eq. (36) of the paper (W_Gent): finite extensibility."""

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

    The base (`softridge.materials.base`) adds the incompressibility multiplier
    −p (det F − 1) of eq. (36); for I/I_m → 0 the law becomes Neo-Hookean, eq. (2)
    (W_Neo_Hookean).

    Parameters
    ----------
    I_m : float
        The bound of the invariant I = tr(F·Fᵀ) − 2, > 0 (I_m → ∞: Neo-Hookean).
    formulation : {"isochoric", "paper"}
        The discrete strain measure (see `softridge.materials.base`).

    Raises
    ------
    ValueError
        From `checked` (at `as_material`, `Scene`), if I_m is not a finite real number
        > 0, naming the law and the parameter.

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
        """W/G = −(I_m/2) ln(1 − I/I_m).

        Parameters
        ----------
        I : jax.Array
            The invariant, I < I_m.

        Returns
        -------
        jax.Array

        Example
        -------
        >>> round(float(Gent(10.0).strain_energy(1.0)), 6)  # −5 ln 0.9
        0.526803
        """
        # log1p keeps W accurate for large I_m (W → ½ I, Neo-Hookean)
        return -0.5 * self.I_m * jnp.log1p(-I / self.I_m)

    def strain_bound(self, I: jax.Array) -> jax.Array:
        """1 − I/I_m: positive while the invariant is below the extensibility limit.

        Parameters
        ----------
        I : jax.Array

        Returns
        -------
        jax.Array

        Example
        -------
        >>> float(Gent(10.0).strain_bound(2.5))
        0.75
        """
        return 1.0 - I / self.I_m

    @property
    def stretch_limit(self) -> float:
        """The largest principal stretch b of a plane, incompressible state, F = diag(1/b, b).

        There I = b² + b⁻² − 2, so I < I_m bounds b by the larger root of
        b² + b⁻² = I_m + 2. On the symmetry axis under the contact line F has this form,
        so the ridge of a layer of thickness H is bounded: h_r < (b − 1) H.

        Returns
        -------
        float

        Example
        -------
        >>> round(Gent(1.0).stretch_limit, 6)  # the golden ratio
        1.618034
        """
        c = self.I_m + 2.0
        return math.sqrt(0.5 * (c + math.sqrt(c * c - 4.0)))

