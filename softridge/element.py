"""Taylor–Hood P2/P1 triangle: shape functions and quadrature rules.

Reference triangle with vertices (0,0), (1,0), (0,1). P2 nodes are ordered
v0, v1, v2, m01, m12, m20 (mid-edge nodes last); P1 uses the vertices only.
"""

from __future__ import annotations

import numpy as np

from .frozen import readonly

# Dunavant degree-4 rule (6 interior points, positive weights). The Neo-Hookean
# integrand tr(FᵀF) − p(det F − 1) is a polynomial of degree 3 on a P2/P1 element,
# so this rule integrates the energy, its gradient and its Hessian exactly.
_A, _WA = 0.445948490915965, 0.223381589678011
_B, _WB = 0.091576213509771, 0.109951743655322
TRI_POINTS = np.array(
    [[_A, _A], [1 - 2 * _A, _A], [_A, 1 - 2 * _A], [_B, _B], [1 - 2 * _B, _B], [_B, 1 - 2 * _B]]
)
TRI_WEIGHTS = 0.5 * np.array([_WA, _WA, _WA, _WB, _WB, _WB])  # sum = reference area 1/2

# Gauss–Legendre on [0, 1] for the surface energy along P2 edges; λ_s = |∂x/∂X| is
# the root of a quadratic, not a polynomial, so we take more points than degree 2 needs.
_gl_x, _gl_w = np.polynomial.legendre.leggauss(5)
EDGE_POINTS = 0.5 * (_gl_x + 1.0)
EDGE_WEIGHTS = 0.5 * _gl_w
readonly(TRI_POINTS, TRI_WEIGHTS, EDGE_POINTS, EDGE_WEIGHTS, _gl_x, _gl_w)


def barycentric(points: np.ndarray) -> np.ndarray:
    """(…, 2) reference coordinates → (…, 3) barycentric coordinates (L0, L1, L2)."""
    xi, eta = points[..., 0], points[..., 1]
    return np.stack([1.0 - xi - eta, xi, eta], axis=-1)


def p2_values(points: np.ndarray) -> np.ndarray:
    """P2 shape functions at reference points: (…, 6)."""
    L0, L1, L2 = np.moveaxis(barycentric(points), -1, 0)
    return np.stack(
        [L0 * (2 * L0 - 1), L1 * (2 * L1 - 1), L2 * (2 * L2 - 1), 4 * L0 * L1, 4 * L1 * L2, 4 * L2 * L0],
        axis=-1,
    )


def p2_gradients(points: np.ndarray) -> np.ndarray:
    """Reference gradients of the P2 shape functions: (…, 6, 2)."""
    L0, L1, L2 = np.moveaxis(barycentric(points), -1, 0)
    # dL/dξ = (−1, 1, 0), dL/dη = (−1, 0, 1)
    d_xi = np.stack(
        [-(4 * L0 - 1), 4 * L1 - 1, 0 * L2, 4 * (L0 - L1), 4 * L2, -4 * L2], axis=-1
    )
    d_eta = np.stack(
        [-(4 * L0 - 1), 0 * L1, 4 * L2 - 1, -4 * L1, 4 * L1, 4 * (L0 - L2)], axis=-1
    )
    return np.stack([d_xi, d_eta], axis=-1)


def p1_values(points: np.ndarray) -> np.ndarray:
    """P1 (vertex) shape functions at reference points: (…, 3)."""
    return barycentric(points)


def edge_p2_values(t: np.ndarray) -> np.ndarray:
    """Quadratic shape functions on [0, 1] with nodes (t=0, t=1, t=1/2): (…, 3)."""
    return np.stack([(1 - t) * (1 - 2 * t), t * (2 * t - 1), 4 * t * (1 - t)], axis=-1)


def edge_p2_derivatives(t: np.ndarray) -> np.ndarray:
    """d/dt of :func:`edge_p2_values`: (…, 3)."""
    return np.stack([4 * t - 3, 4 * t - 1, 4 - 8 * t], axis=-1)



def physical_p2_gradients(J: np.ndarray, points: np.ndarray) -> np.ndarray:
    """∂N_a/∂X of the P2 shape functions at the same reference ``points`` (nq, 2) of
    every affine triangle with Jacobian J (ne, 2, 2): (ne, nq, 6, 2)."""
    return np.einsum("qak,ekd->eqad", p2_gradients(points), np.linalg.inv(J))


def physical_p2_gradients_at(J: np.ndarray, local: np.ndarray) -> np.ndarray:
    """∂N_a/∂X at one reference point per triangle: J (P, 2, 2), local (P, 2) → (P, 6, 2)."""
    return np.einsum("pak,pkd->pad", p2_gradients(local), np.linalg.inv(J))
