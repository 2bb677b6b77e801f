"""Dissipation near the tip: the fold map and eq. (34) of the paper (epsilonasymptotic).

Close to the contact line a static ridge is the incompressible fold map of the
reference half-space (Sec. 4.1.2 "Asymptotics: Zooming in near the tip", eq. (33), and
appendix B "Asymptotics", eq. (52)): in reference polar coordinates (R, Φ), −π ≤ Φ ≤ 0,
and deformed (r, φ),

    (r, φ) = (R/√b, b(Φ + π/2) − π/2),   b = θ_S/π.

Its deformation gradient is F = Q(φ) diag(b^{-1/2}, b^{1/2}) Q(Φ)ᵀ, with Q(·) the
rotation matrix, so the metric of the reference Cartesian coordinates (X, Y) is
C = FᵀF = Q(Φ) diag(1/b, b) Q(Φ)ᵀ: homogeneous of degree 0 in (X, Y), det C = 1.

Translating this metric as a travelling wave g = 𝒢(X − Ut, Y) through the
Chasset–Thirion memory integral (eqs. (12) (sigmacurvilinear) and (23) (CT_fourier);
only the time-dependent part t̄^{-n}/Γ(1−n) of ψ, eq. (24), matters) and taking
ε = −½ g_ij σ̇^ij (eq. (22) (epsilon_def)) gives eq. (34),

    ε = ½ G λⁿ ((b²−1)²/b²) π n(n+1)/(Γ(1−n) sin nπ) sin Φ sin(nΦ) (U/R)^{n+1}.

Since Γ(n)Γ(1−n) = π/sin nπ, π n(n+1)/(Γ(1−n) sin nπ) = Γ(n+2); that form is used
here (no 0/0 at n → 0, smooth in n). tests/test_asymptotics.py checks the formula
against a direct quadrature of the definitions.

Units. The library's dissipation densities use the scaling of α (eqs. (26) (alpha_def)
and (28) (localwork_nondim)): ε̄ = ε / [(Uγ/H²)(U/U*)ⁿ], U* = γ_s/(Gλ), lengths in H. With
R = R̄H,

    ε̄ = ½ ((b²−1)²/b²) Γ(n+2) sin Φ sin(nΦ) R̄^{-(n+1)} · G^{1−n} H^{1−n} γ_sⁿ / γ
      = ½ ((b²−1)²/b²) Γ(n+2) sin Φ sin(nΦ) R̄^{-(n+1)} · (γ_s/γ) s^{n−1},

with s = γ_s/(GH) and γ/γ_s = 2 cos(θ_S/2) (eq. (4) (theta_s)): the same factor
(γ_s/γ) s^{n−1} that multiplies the integral in eq. (28).

Angles θ_S are in degrees, as in `softridge.scene.Scene`. All functions are pure JAX,
broadcast over their arguments and are differentiable (jax.grad, jax.jacfwd).
"""

from __future__ import annotations

import math

import jax.numpy as jnp
import numpy as np
from jax.scipy.special import gammaln

from .angles import surface_energy_ratio
from .checks import N_RANGE, check_range, check_shapes


def _b(theta_s_deg):
    """b = θ_S/π, the azimuthal compression factor of the fold map."""
    return jnp.asarray(theta_s_deg, dtype=float) / 180.0


def _rotation(angle):
    c, s = jnp.cos(angle), jnp.sin(angle)
    return jnp.stack([jnp.stack([c, -s], -1), jnp.stack([s, c], -1)], -2)


def reference_polar(X, Y):
    """(R, Φ) of reference points, with Φ ∈ [−π, 0] on the material half-space Y ≤ 0.

    Points on Y = 0 with X < 0 get Φ = −π whatever the sign of the zero.

    Parameters
    ----------
    X, Y : array
        Reference coordinates relative to the tip (any length unit), broadcast.

    Returns
    -------
    R : jax.Array
    Phi : jax.Array
        In radians; points with Y > 0 are mapped below −π.

    Example
    -------
    >>> R, Phi = reference_polar(0.0, -2.0)
    >>> float(R), round(float(Phi), 6)
    (2.0, -1.570796)
    """
    X, Y = jnp.broadcast_arrays(jnp.asarray(X, dtype=float), jnp.asarray(Y, dtype=float))
    Phi = jnp.arctan2(Y, X)
    return jnp.hypot(X, Y), jnp.where(Phi > 0.0, Phi - 2.0 * math.pi, Phi)


def fold_map(X, Y, theta_s_deg):
    """Deformed position (x, y) of the fold map, eq. (33).

    Tip at the origin, material at Y < 0: r = R/√b, φ = b(Φ + π/2) − π/2.

    Parameters
    ----------
    X, Y : array
        Reference coordinates relative to the tip, broadcast.
    theta_s_deg : float or array
        θ_S in degrees.

    Returns
    -------
    x, y : jax.Array
        In the unit of X and Y.

    Example
    -------
    >>> x, y = fold_map(1.0, 0.0, 90.0)  # the free surface folds down to 45°
    >>> round(float(x), 6), round(float(y), 6)
    (1.0, -1.0)
    """
    b = _b(theta_s_deg)
    R, Phi = reference_polar(X, Y)
    r = R / jnp.sqrt(b)
    phi = b * (Phi + 0.5 * math.pi) - 0.5 * math.pi
    return r * jnp.cos(phi), r * jnp.sin(phi)


def fold_map_deformation_gradient(X, Y, theta_s_deg):
    """F = ∂x/∂X of the fold map at reference points (X, Y).

    Chain rule through the polar coordinates: F = Q(φ) diag(b^{-1/2}, b^{1/2}) Q(Φ)ᵀ,
    F[..., i, J] = ∂x_i/∂X_J; det F = 1 (incompressible). Homogeneous of degree 0.

    Parameters
    ----------
    X, Y : array
        Reference coordinates relative to the tip, broadcast.
    theta_s_deg : float or array
        θ_S in degrees.

    Returns
    -------
    jax.Array (..., 2, 2)

    Example
    -------
    >>> import numpy as np
    >>> round(float(np.linalg.det(fold_map_deformation_gradient(0.3, -0.4, 120.0))), 6)
    1.0
    """
    b = _b(theta_s_deg)
    _, Phi = reference_polar(X, Y)
    phi = b * (Phi + 0.5 * math.pi) - 0.5 * math.pi
    stretch = jnp.stack([jnp.broadcast_to(b**-0.5, Phi.shape), jnp.broadcast_to(b**0.5, Phi.shape)], -1)
    return _rotation(phi) * stretch[..., None, :] @ jnp.swapaxes(_rotation(Phi), -1, -2)


def fold_map_metric(X, Y, theta_s_deg):
    """(C, C⁻¹): the covariant metric g_ij = C_ij = (FᵀF)_ij of the fold map and its inverse g^ij.

    In the reference coordinates (X, Y) (appendix A "Deformation in terms of metric
    tensor", eq. (44)): C = Q(Φ) diag(1/b, b) Q(Φ)ᵀ, C⁻¹ = Q(Φ) diag(b, 1/b) Q(Φ)ᵀ.

    Parameters
    ----------
    X, Y : array
        Reference coordinates relative to the tip, broadcast.
    theta_s_deg : float or array
        θ_S in degrees.

    Returns
    -------
    C, Cinv : jax.Array (..., 2, 2)

    Example
    -------
    >>> import numpy as np
    >>> C, Cinv = fold_map_metric(0.3, -0.4, 120.0)
    >>> bool(np.allclose(C @ Cinv, np.eye(2), atol=1e-6))
    True
    """
    b = _b(theta_s_deg)
    _, Phi = reference_polar(X, Y)
    Q = _rotation(Phi)
    Qt = jnp.swapaxes(Q, -1, -2)
    ones = jnp.ones_like(Phi)
    d = jnp.stack([ones / b, ones * b], -1)[..., None, :]
    return (Q * d) @ Qt, (Q / d) @ Qt


def epsilon_angular(Phi, n):
    """Angular shape of eq. (34): A(Φ, n) = sin Φ sin(nΦ), not normalised.

    Non-negative on −π ≤ Φ ≤ 0 for 0 < n < 1, zero on the free surface Φ = 0, −π.

    Parameters
    ----------
    Phi : array
        Reference polar angle in radians.
    n : float or array
        Chasset–Thirion exponent.

    Returns
    -------
    jax.Array

    Example
    -------
    >>> import math
    >>> round(float(epsilon_angular(-math.pi / 2, 0.5)), 6)
    0.707107
    """
    Phi = jnp.asarray(Phi, dtype=float)
    return jnp.sin(Phi) * jnp.sin(n * Phi)


def epsilon_prefactor(theta_s_deg, n):
    """P(θ_S, n) = ½ ((b²−1)²/b²) π n(n+1)/(Γ(1−n) sin nπ) = ½ ((b²−1)²/b²) Γ(n+2), b = θ_S/π.

    Dimensional ε = G λⁿ · P · epsilon_angular(Φ, n) · (U/R)^{n+1} (eq. (34));
    vanishes like (b²−1)² at θ_S → 180°.

    Parameters
    ----------
    theta_s_deg : float or array
        θ_S in degrees.
    n : float or array
        Chasset–Thirion exponent, n ≥ 0.

    Returns
    -------
    jax.Array

    Example
    -------
    >>> round(float(epsilon_prefactor(90.0, 0.0)), 6), float(epsilon_prefactor(180.0, 0.5))
    (1.125, 0.0)
    """
    b = _b(theta_s_deg)
    return 0.5 * (b * b - 1.0) ** 2 / (b * b) * jnp.exp(gammaln(jnp.asarray(n, dtype=float) + 2.0))


def epsilon_asymptotic_dimensional(R, Phi, theta_s_deg, n, G, lam, U):
    """Eq. (34) in dimensional units: ε = G λⁿ P(θ_S, n) A(Φ, n) (U/R)^{n+1}.

    No range checks (see `epsilon_asymptotic` for the checked, nondimensional form).

    Parameters
    ----------
    R : array
        Reference distance to the tip [m].
    Phi : array
        Reference polar angle in radians, −π ≤ Φ ≤ 0.
    theta_s_deg : float or array
        θ_S in degrees.
    n : float or array
        Chasset–Thirion exponent.
    G : float
        Shear modulus [Pa].
    lam : float
        Relaxation time λ [s].
    U : float
        Contact-line speed [m/s].

    Returns
    -------
    jax.Array
        ε [W/m³].
    """
    R = jnp.asarray(R, dtype=float)
    return G * lam**n * epsilon_prefactor(theta_s_deg, n) * epsilon_angular(Phi, n) * (U / R) ** (n + 1.0)


def check_inputs(**checks):
    """Check several inputs against their intervals, and their shapes against each other.

    Parameters
    ----------
    **checks : tuple
        name ↦ (value, lo, hi, ends) with ends one of "()", "(]", "[)", "[]" (which ends
        are closed). Traced values are not checked.

    Returns
    -------
    bool
        Whether every input was concrete (and so checked).

    Raises
    ------
    ValueError
        Naming the first concrete input outside its range, or when the shapes do not
        broadcast.

    Example
    -------
    >>> check_inputs(R=(1.0, 0.0, float("inf"), "()"), n=(0.5, 0.0, 1.0, "[)"))
    True
    """
    concrete = True
    for name, (value, lo, hi, ends) in checks.items():
        concrete &= check_range(name, value, lo, hi, lo_closed=ends[0] == "[", hi_closed=ends[1] == "]")
    check_shapes(**{name: value for name, (value, *_) in checks.items()})
    return concrete


def epsilon_asymptotic(R, Phi, theta_s_deg, n, s):
    """Dissipation density ε̄ near the tip, eq. (34), in the library's units (those of α, eq. (26)).

    ε̄ = ε / [(Uγ/H²)(U/U*)ⁿ] = P(θ_S, n) A(Φ, n) R^{-(n+1)} (γ_s/γ) s^{n−1}, with
    γ_s/γ = 1/(2 cos(θ_S/2)), P = epsilon_prefactor and A = epsilon_angular (see the
    module docstring for the derivation).

    Parameters
    ----------
    R : array
        Reference distance to the tip in units of H, R > 0.
    Phi : array
        Reference polar angle in radians, −π ≤ Φ ≤ 0.
    theta_s_deg : float or array
        θ_S in degrees, 0 < θ_S ≤ 180.
    n : float or array
        Chasset–Thirion exponent, 0 ≤ n < 1.
    s : float or array
        γ_s/(GH) > 0; all five broadcast against each other.

    Returns
    -------
    jax.Array

    Raises
    ------
    ValueError
        For a concrete input out of range, shapes that do not broadcast, or a result
        that overflows float64 (concrete inputs only).

    Example
    -------
    >>> round(float(epsilon_asymptotic(0.01, -2.0, 120.0, 0.25, 1.0)), 3)
    54.233
    """
    concrete = check_inputs(R=(R, 0.0, math.inf, "()"), Phi=(Phi, -math.pi, 0.0, "[]"),
                             theta_s_deg=(theta_s_deg, 0.0, 180.0, "(]"), n=(n, *N_RANGE, "[)"),
                             s=(s, 0.0, math.inf, "()"))
    R, Phi, theta_s_deg, n, s = (jnp.asarray(x, dtype=float) for x in (R, Phi, theta_s_deg, n, s))
    gamma_s_over_gamma = 1.0 / surface_energy_ratio(theta_s_deg)
    eps = (
        epsilon_prefactor(theta_s_deg, n)
        * epsilon_angular(Phi, n)
        * R ** (-(n + 1.0))
        * gamma_s_over_gamma
        * s ** (n - 1.0)
    )
    if concrete and not np.all(np.isfinite(np.asarray(eps))):
        raise ValueError(f"epsilon_asymptotic overflows float64 at R = {np.min(R):g}, theta_s_deg = "
                         f"{np.min(theta_s_deg):g}, s = {np.min(s):g}: R^-(1+n) s^(n-1)/b² is too large there")
    return eps
