"""Memory kernels of the travelling-wave integral, eq. (15) of the paper (P_psi).

For a translated static ridge the power density on a line of constant Y is a
convolution along X with the relaxation function ψ̃((X̃ − X)/(Uλ)) of the substrate.
A kernel owns everything the dissipation code needs of ψ̃: its antiderivatives, the
exact product-integration weights on piecewise-linear metric samples (pairs of
intervals for β, point-to-interval for the fields), the prefactor of the
nondimensional power density and the tip law that closes the Y integral.

`PowerLaw` is the Chasset–Thirion kernel t̄^{−n}/Γ(1−n) (eqs. 17–18); other kernels
(a Prony series) give the same methods.
"""

from __future__ import annotations

import dataclasses
import math

import jax
import jax.numpy as jnp
import numpy as np

from .checks import is_concrete, validate_n

# 2-point Gauss–Legendre on [0, 1], for interval pairs far apart (where the closed form
# of the weight cancels catastrophically)
GAUSS2 = (np.array([0.5 - 0.5 / math.sqrt(3.0), 0.5 + 0.5 / math.sqrt(3.0)]), np.array([0.5, 0.5]))
FAR = 8.0  # a pair of intervals is "far" when the gap exceeds this many interval lengths


@jax.tree_util.register_dataclass
@dataclasses.dataclass(frozen=True)
class PowerLaw:
    """The Chasset–Thirion memory kernel ψ̃₁(t̄) = t̄^{−n}/Γ(1−n), G* = G[1 + (iωλ)^n].

    Parameters
    ----------
    n : float
        The rheological exponent, 0 ≤ n < 1 (n = 0: the elastic kernel, for the power
        density only). A data field: `jax.grad` differentiates in it.

    Example
    -------
    >>> float(PowerLaw(0.5).first_integral(4.0))
    4.0
    """

    n: float

    # ---- the kernel and its antiderivatives in ξ = X̃ − X (units of H)
    def memory(self, xi):
        """ξ^{−n} for ξ > 0, else 0."""
        x = jnp.where(xi > 0.0, xi, 1.0)
        return jnp.where(xi > 0.0, x ** (-self.n), 0.0)

    def first_integral(self, xi):
        """∫₀^ξ t^{−n} dt for ξ > 0, else 0."""
        n = self.n
        pos = xi > 0.0
        x = jnp.where(pos, xi, 1.0)
        return jnp.where(pos, x ** (1.0 - n) / (1.0 - n), 0.0)

    def second_integral(self, xi):
        """∫₀^ξ ∫₀^t τ^{−n} dτ dt for ξ > 0, else 0."""
        n = self.n
        pos = xi > 0.0
        x = jnp.where(pos, xi, 1.0)
        return jnp.where(pos, x ** (2.0 - n) / ((1.0 - n) * (2.0 - n)), 0.0)

    # ---- product-integration weights on the intervals [x_m, x_{m+1}] of one line
    def pair_weights(self, x):
        """Ŵ[m, m'] = ∫_{I_m} ∫_{I_m'} [X̃ > X] k(X̃ − X) dX̃ dX / (|I_m| |I_m'|), exact;
        2×2 Gauss for far pairs. The four corners of every pair are node pairs, so one
        table of the second antiderivative serves all of them."""
        a, b = x[:-1], x[1:]
        dx = b - a
        K2 = self.second_integral(x[None, :] - x[:, None])  # K2[p, q] = k₂(x_q − x_p)
        exact = K2[:-1, 1:] - K2[1:, 1:] - K2[:-1, :-1] + K2[1:, :-1]
        gap = a[None, :] - b[:, None]
        far = gap > FAR * jnp.maximum(dx[:, None], dx[None, :])
        t, w = GAUSS2
        xg = a[:, None] + dx[:, None] * t[None, :]  # (m, 2) Gauss points of every interval
        diff = xg[None, :, None, :] - xg[:, None, :, None]  # (m, m', 2, 2): X̃ − X
        gauss = jnp.einsum("p,q,abpq->ab", w, w, self.memory(jnp.where(far[..., None, None], diff, 1.0)))
        return jnp.where(far, gauss, exact / (dx[:, None] * dx[None, :]))

    def point_weights(self, x):
        """V[j, m] = ∫_{I_m} [X̃ > x_j] k(X̃ − x_j) dX̃: the memory integral from sample j
        of a piecewise-constant integrand, exact; 2-point Gauss for far intervals."""
        a, b = x[:-1], x[1:]
        Xj = x[:, None]
        dx = b - a
        exact = self.first_integral(b[None, :] - Xj) - self.first_integral(a[None, :] - Xj)
        t, w = GAUSS2
        far = (a[None, :] - Xj) > FAR * dx[None, :]
        pts = a[None, :, None] + dx[None, :, None] * t[None, None, :] - Xj[:, :, None]
        gauss = dx[None, :] * jnp.einsum("q,jmq->jm", w, self.memory(jnp.where(far[..., None], pts, 1.0)))
        return jnp.where(far, gauss, exact)

    # ---- nondimensionalisation and the tip
    def prefactor(self, s, gamma_ratio):
        """−½ (γ_s/γ) s^{n−1}/Γ(1−n) of eqs. (20) and (21) (localwork_nondim, beta_num)."""
        n = self.n
        return -0.5 / gamma_ratio * s ** (n - 1.0) / jnp.exp(jax.lax.lgamma(1.0 - n))

    @property
    def tip_exponent(self):
        """Near the tip a line integral at depth d grows like d^{−n} (ε ∝ R^{−(1+n)},
        eq. 22 (epsilonasymptotic), integrated along the line)."""
        return self.n

    def above(self, line_value, depth):
        """∫₀^{d} of the tip law c·δ^{−n} that has ``line_value`` at ``depth``: d·c/(1 − n)."""
        return line_value * depth / (1.0 - self.tip_exponent)


def as_kernel(kernel, allow_zero: bool = False) -> PowerLaw:
    """A kernel from a kernel or a Chasset–Thirion exponent n (validated when concrete).

    Raises
    ------
    ValueError
        For n outside (0, 1) ([0, 1) with ``allow_zero``).
    """
    if isinstance(kernel, PowerLaw):
        if is_concrete(kernel.n) and not isinstance(kernel.n, jax.Array):
            validate_n(kernel.n, allow_zero)
        return kernel
    if is_concrete(kernel) and not isinstance(kernel, jax.Array):
        return PowerLaw(validate_n(kernel, allow_zero))
    return PowerLaw(kernel)
