"""Dissipation near the tip: the fold map and eq. (epsilonasymptotic).

Close to the contact line a static ridge is the incompressible fold map of the
reference half-space (appendix "Asymptotics", Sec. "Asymptotics: Zooming in near the
tip"): in reference polar coordinates (R, Φ), −π ≤ Φ ≤ 0, and deformed (r, φ),

    (r, φ) = (R/√b, b(Φ + π/2) − π/2),   b = θ_S/π.

Its deformation gradient is F = Q(φ) diag(b^{-1/2}, b^{1/2}) Q(Φ)ᵀ, with Q(·) the
rotation matrix, so the metric of the reference Cartesian coordinates (X, Y) is
C = FᵀF = Q(Φ) diag(1/b, b) Q(Φ)ᵀ: homogeneous of degree 0 in (X, Y), det C = 1.

Translating this metric as a travelling wave g = 𝒢(X − Ut, Y) through the
Chasset–Thirion memory integral (eqs. sigmacurvilinear, CT_fourier; only the
time-dependent part t̄^{-n}/Γ(1−n) of ψ matters) and taking
ε = −½ g_ij σ̇^ij (eq. epsilon_def) gives eq. (epsilonasymptotic),

    ε = ½ G λⁿ ((b²−1)²/b²) π n(n+1)/(Γ(1−n) sin nπ) sin Φ sin(nΦ) (U/R)^{n+1}.

Since Γ(n)Γ(1−n) = π/sin nπ, π n(n+1)/(Γ(1−n) sin nπ) = Γ(n+2); that form is used
here (no 0/0 at n → 0, smooth in n). tests/test_asymptotics.py checks the formula
against a direct quadrature of the definitions.

Units. The library's dissipation densities use the scaling of α (eqs. alpha_def,
localwork_nondim): ε̄ = ε / [(Uγ/H²)(U/U*)ⁿ], U* = γ_s/(Gλ), lengths in H. With
R = R̄H,

    ε̄ = ½ ((b²−1)²/b²) Γ(n+2) sin Φ sin(nΦ) R̄^{-(n+1)} · G^{1−n} H^{1−n} γ_sⁿ / γ
      = ½ ((b²−1)²/b²) Γ(n+2) sin Φ sin(nΦ) R̄^{-(n+1)} · (γ_s/γ) s^{n−1},

with s = γ_s/(GH) and γ/γ_s = 2 cos(θ_S/2) (eq. theta_s): the same factor
(γ_s/γ) s^{n−1} that multiplies the integral in eq. (localwork_nondim).

Angles θ_S are in degrees, as in RidgeParameters. All functions are pure JAX,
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

    Points on Y = 0 with X < 0 get Φ = −π whatever the sign of the zero."""
    X, Y = jnp.broadcast_arrays(jnp.asarray(X, dtype=float), jnp.asarray(Y, dtype=float))
    Phi = jnp.arctan2(Y, X)
    return jnp.hypot(X, Y), jnp.where(Phi > 0.0, Phi - 2.0 * math.pi, Phi)


def fold_map(X, Y, theta_s_deg):
    """Deformed position (x, y) of the fold map (appendix "Asymptotics").

    Tip at the origin, material at Y < 0: r = R/√b, φ = b(Φ + π/2) − π/2."""
    b = _b(theta_s_deg)
    R, Phi = reference_polar(X, Y)
    r = R / jnp.sqrt(b)
    phi = b * (Phi + 0.5 * math.pi) - 0.5 * math.pi
    return r * jnp.cos(phi), r * jnp.sin(phi)


def fold_map_deformation_gradient(X, Y, theta_s_deg):
    """F = ∂x/∂X of the fold map at reference points (X, Y), shape (..., 2, 2).

    Chain rule through the polar coordinates: F = Q(φ) diag(b^{-1/2}, b^{1/2}) Q(Φ)ᵀ,
    F[..., i, J] = ∂x_i/∂X_J; det F = 1 (incompressible)."""
    b = _b(theta_s_deg)
    _, Phi = reference_polar(X, Y)
    phi = b * (Phi + 0.5 * math.pi) - 0.5 * math.pi
    stretch = jnp.stack([jnp.broadcast_to(b**-0.5, Phi.shape), jnp.broadcast_to(b**0.5, Phi.shape)], -1)
    return _rotation(phi) * stretch[..., None, :] @ jnp.swapaxes(_rotation(Phi), -1, -2)


def fold_map_metric(X, Y, theta_s_deg):
    """(C, C⁻¹): covariant metric g_ij = C_ij = (FᵀF)_ij of the reference coordinates
    (X, Y) and its inverse g^ij (appendix "Deformation in terms of metric tensor").

    C = Q(Φ) diag(1/b, b) Q(Φ)ᵀ, C⁻¹ = Q(Φ) diag(b, 1/b) Q(Φ)ᵀ; shapes (..., 2, 2)."""
    b = _b(theta_s_deg)
    _, Phi = reference_polar(X, Y)
    Q = _rotation(Phi)
    Qt = jnp.swapaxes(Q, -1, -2)
    ones = jnp.ones_like(Phi)
    d = jnp.stack([ones / b, ones * b], -1)[..., None, :]
    return (Q * d) @ Qt, (Q / d) @ Qt


def epsilon_angular(Phi, n):
    """Angular shape of eq. (epsilonasymptotic): sin Φ sin(nΦ), not normalised.

    Non-negative on −π ≤ Φ ≤ 0 for 0 < n < 1, zero on the free surface Φ = 0, −π."""
    Phi = jnp.asarray(Phi, dtype=float)
    return jnp.sin(Phi) * jnp.sin(n * Phi)


def epsilon_prefactor(theta_s_deg, n):
    """½ ((b²−1)²/b²) π n(n+1)/(Γ(1−n) sin nπ) = ½ ((b²−1)²/b²) Γ(n+2), b = θ_S/π.

    Dimensional ε = G λⁿ · prefactor · epsilon_angular(Φ, n) · (U/R)^{n+1}
    (eq. epsilonasymptotic); vanishes like (b²−1)² at θ_S → 180°."""
    b = _b(theta_s_deg)
    return 0.5 * (b * b - 1.0) ** 2 / (b * b) * jnp.exp(gammaln(jnp.asarray(n, dtype=float) + 2.0))


def epsilon_asymptotic_dimensional(R, Phi, theta_s_deg, n, G, lam, U):
    """Eq. (epsilonasymptotic) in dimensional units: ε = G λⁿ P(θ_S, n) A(Φ, n) (U/R)^{n+1}."""
    R = jnp.asarray(R, dtype=float)
    return G * lam**n * epsilon_prefactor(theta_s_deg, n) * epsilon_angular(Phi, n) * (U / R) ** (n + 1.0)


def check_inputs(**checks):
    """ValueError naming the first concrete input outside its range; ``checks`` maps a name
    to (value, lo, hi, closed ends "()", "(]", "[]"). Traced values are not checked; returns
    whether every input was concrete."""
    concrete = True
    for name, (value, lo, hi, ends) in checks.items():
        concrete &= check_range(name, value, lo, hi, lo_closed=ends[0] == "[", hi_closed=ends[1] == "]")
    check_shapes(**{name: value for name, (value, *_) in checks.items()})
    return concrete


def epsilon_asymptotic(R, Phi, theta_s_deg, n, s):
    """Dissipation density ε̄ near the tip in the library's units (those of α, eq. alpha_def).

    ε̄ = ε / [(Uγ/H²)(U/U*)ⁿ] = P(θ_S, n) A(Φ, n) R^{-(n+1)} (γ_s/γ) s^{n−1}, with R in
    units of H, s = γ_s/(GH), γ_s/γ = 1/(2 cos(θ_S/2)), P = epsilon_prefactor and
    A = epsilon_angular (see the module docstring for the derivation). Concrete inputs are
    checked: R > 0, −π ≤ Φ ≤ 0, 0 < θ_S ≤ 180°, 0 ≤ n < 1, s > 0, and the result must be finite."""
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
