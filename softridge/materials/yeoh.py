"""The incompressible Yeoh solid: a cubic polynomial in the first invariant (strain stiffening)."""

from __future__ import annotations

import dataclasses
import math
from types import MappingProxyType

import jax
import jax.numpy as jnp

from .base import Material, static_field


@jax.tree_util.register_dataclass
@dataclasses.dataclass(frozen=True)
class Yeoh(Material):
    """Incompressible Yeoh solid: W/G = ½ I + c2 I² + c3 I³, I = tr(F·Fᵀ) − 2.

    In three dimensions W = C1 (I1 − 3) + C2 (I1 − 3)² + C3 (I1 − 3)³; in plane strain
    I1 − 3 = tr(F·Fᵀ) + 1 − 3 = I, and in units of the shear modulus G = 2 C1 the
    coefficients are c2 = C2/G and c3 = C3/G. The base (`softridge.materials.base`) adds
    the incompressibility multiplier as in eq. (2) of the paper (W_Neo_Hookean): the
    energy density is W(F) − p (det F − 1). Unlike Mooney–Rivlin, whose second invariant
    equals the first in plane strain, Yeoh differs from Neo-Hookean there: c2, c3 > 0
    stiffen the solid at large strain; c2 = c3 = 0 is Neo-Hookean.

    Parameters
    ----------
    c2 : float
        C2/G, the coefficient of I², ≥ 0.
    c3 : float
        C3/G, the coefficient of I³, ≥ 0.
    formulation : {"isochoric", "paper"}
        The discrete strain measure (see `softridge.materials.base`).

    Raises
    ------
    ValueError
        From `checked` (at `as_material`, `Scene`), if c2 or c3 is not a finite real
        number ≥ 0, naming the law and the parameter.

    Example
    -------
    >>> Yeoh(0.5, 0.1).parameters
    {'c2': 0.5, 'c3': 0.1}
    """

    c2: float
    c3: float
    formulation: str = static_field("isochoric")
    name = "yeoh"
    ranges = MappingProxyType({"c2": (0.0, math.inf, True), "c3": (0.0, math.inf, True)})

    def strain_energy(self, I: jax.Array) -> jax.Array:
        I = jnp.asarray(I)
        return I * (0.5 + I * (self.c2 + I * self.c3))
