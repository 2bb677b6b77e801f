"""Linear (small-deformation) theory of the ridge on a layer of finite thickness.

K(Q) is the elastic kernel of the layer (Sec. 3.5); the linear ridge height is
h_r/H = (γ/γ_s) s (1/π) ∫₀^∞ K / (1 + s Q² K) dQ. Written in JAX: vectorised over
s and differentiable.
"""

from __future__ import annotations

import math

import jax.numpy as jnp
import numpy as np

_Q_TAIL = 50.0  # above this e^{-2Q} < 1e-43: K = 1/(2Q) to double precision
_Q_LOW = 1e-7  # below this the integrand ~ Q²/3 contributes < 1e-21
_PANELS, _NODES = 96, 10


def kernel(Q):
    """K(Q) = (1/2Q) (sinh 2Q − 2Q)/(cosh 2Q + 2Q² + 1), without overflow at large Q
    and without cancellation at small Q."""
    Q = jnp.asarray(Q)
    e2 = jnp.exp(-2.0 * Q)
    big = (1.0 - 4.0 * Q * e2 - e2 * e2) / (1.0 + (4.0 * Q * Q + 2.0) * e2 + e2 * e2) / (2.0 * Q)
    # series of sinh(2Q) − 2Q = Σ_{k≥1} (2Q)^{2k+1}/(2k+1)!, for Q < 0.5
    q = 2.0 * jnp.minimum(Q, 0.5)
    num = sum(q ** (2 * k + 1) / float(math.factorial(2 * k + 1)) for k in range(1, 12))
    small = num / (jnp.cosh(q) + 0.5 * q * q + 1.0) / q
    return jnp.where(Q < 0.5, small, big)


def _log_grid():
    x, w = np.polynomial.legendre.leggauss(_NODES)
    edges = np.linspace(math.log(_Q_LOW), math.log(_Q_TAIL), _PANELS + 1)
    a, b = edges[:-1, None], edges[1:, None]
    t = 0.5 * (b - a) * x[None, :] + 0.5 * (a + b)
    wt = 0.5 * (b - a) * w[None, :]
    Q = np.exp(t).ravel()
    return Q, (wt.ravel() * Q)  # dQ = Q dt


_Q, _W = _log_grid()


def ridge_height(s, gamma_ratio):
    """Linear-theory h_r/H for s = γ_s/(GH) (array) and γ/γ_s."""
    s = jnp.asarray(s, dtype=float)
    K = kernel(_Q)
    body = jnp.sum(_W * K / (1.0 + s[..., None] * _Q**2 * K), axis=-1)
    tail = 0.5 * jnp.log1p(2.0 / (s * _Q_TAIL))  # ∫_{Q_TAIL}^∞ dQ / (Q (2 + s Q))
    return gamma_ratio * s * (body + tail) / math.pi
