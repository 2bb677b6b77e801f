"""θ_S ↔ γ/γ_s, eq. (4) of the paper (theta_s): the one place this relation is written.

NumPy for host values, jax.numpy for JAX arrays and tracers, so that `jax.grad`
carries the chain rule through θ_S; JAX is not imported here (units uses it without).
"""

from __future__ import annotations

import sys

import numpy as np


def _namespace(x):
    jax = sys.modules.get("jax")  # a JAX array exists only once JAX is imported
    if jax is not None and isinstance(x, jax.Array):
        import jax.numpy as jnp

        return jnp
    return np


def surface_energy_ratio(theta_s):
    """γ/γ_s = 2 cos(θ_S/2), eq. (4) of the paper (theta_s), θ_S in degrees.

    NumPy for host values, jax.numpy for JAX arrays and tracers (so `jax.grad` carries
    the chain rule through θ_S).

    Parameters
    ----------
    theta_s : float or array
        Solid opening angle in degrees.

    Returns
    -------
    float or array
        The surface-energy ratio γ/γ_s ∈ (0, 2).

    Example
    -------
    >>> round(float(surface_energy_ratio(120.0)), 12)
    1.0
    """
    xp = _namespace(theta_s)
    return 2.0 * xp.cos(xp.deg2rad(theta_s) / 2.0)


def solid_angle(gamma_ratio):
    """θ_S = 2 arccos(γ/2γ_s) in degrees: the inverse of `surface_energy_ratio`.

    Parameters
    ----------
    gamma_ratio : float or array
        γ/γ_s in (0, 2).

    Returns
    -------
    float or array
        θ_S in degrees.

    Example
    -------
    >>> round(float(solid_angle(1.0)), 9)
    120.0
    """
    xp = _namespace(gamma_ratio)
    return 2.0 * xp.rad2deg(xp.arccos(gamma_ratio / 2.0))
