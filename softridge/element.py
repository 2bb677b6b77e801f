"""Taylor–Hood P2/P1 triangle: shape functions and quadrature rules.

Reference triangle with vertices (0,0), (1,0), (0,1). P2 nodes are ordered
v0, v1, v2, m01, m12, m20 (mid-edge nodes last); P1 uses the vertices only.
"""

from __future__ import annotations

import numpy as np

from .frozen import readonly

# Dunavant degree-4 rule (6 interior points, positive weights). The Neo-Hookean
# integrand of the paper's formulation, tr(FᵀF) − p(det F − 1), is a polynomial of
# degree 3 on a P2/P1 element, so this rule integrates that energy, its gradient and its
# Hessian exactly; the isochoric and Gent energies are not polynomials, and for them it
# is a degree-4 quadrature.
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
    """Barycentric coordinates (L0, L1, L2) = (1 − ξ − η, ξ, η) of reference points.

    Parameters
    ----------
    points : ndarray (…, 2)
        Reference coordinates (ξ, η).

    Returns
    -------
    ndarray (…, 3)

    Example
    -------
    >>> import numpy as np
    >>> barycentric(np.array([0.25, 0.5]))
    array([0.25, 0.25, 0.5 ])
    """
    xi, eta = points[..., 0], points[..., 1]
    return np.stack([1.0 - xi - eta, xi, eta], axis=-1)


def p2_values(points: np.ndarray) -> np.ndarray:
    """P2 shape functions at reference points, in the node order v0 v1 v2 m01 m12 m20.

    Parameters
    ----------
    points : ndarray (…, 2)
        Reference coordinates (ξ, η).

    Returns
    -------
    ndarray (…, 6)
        They sum to 1 (partition of unity).

    Example
    -------
    >>> import numpy as np
    >>> p2_values(np.array([0.5, 0.0])) + 0.0  # the midpoint m01 (+ 0.0: no −0.)
    array([0., 0., 0., 1., 0., 0.])
    """
    L0, L1, L2 = np.moveaxis(barycentric(points), -1, 0)
    return np.stack(
        [L0 * (2 * L0 - 1), L1 * (2 * L1 - 1), L2 * (2 * L2 - 1), 4 * L0 * L1, 4 * L1 * L2, 4 * L2 * L0],
        axis=-1,
    )


def p2_gradients(points: np.ndarray) -> np.ndarray:
    """Reference gradients ∂N_a/∂(ξ, η) of the P2 shape functions.

    Parameters
    ----------
    points : ndarray (…, 2)
        Reference coordinates (ξ, η).

    Returns
    -------
    ndarray (…, 6, 2)
        They sum to zero over the six functions.

    Example
    -------
    >>> import numpy as np
    >>> p2_gradients(np.array([0.2, 0.3])).sum(axis=-2)
    array([0., 0.])
    """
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
    """P1 (vertex) shape functions at reference points: the barycentric coordinates.

    Parameters
    ----------
    points : ndarray (…, 2)
        Reference coordinates (ξ, η).

    Returns
    -------
    ndarray (…, 3)

    Example
    -------
    >>> import numpy as np
    >>> p1_values(np.array([[0.0, 0.0], [1.0, 0.0]]))
    array([[1., 0., 0.],
           [0., 1., 0.]])
    """
    return barycentric(points)


def edge_p2_values(t: np.ndarray) -> np.ndarray:
    """Quadratic shape functions on an edge, t ∈ [0, 1], with nodes (t = 0, t = 1, t = ½).

    The order matches `Mesh.surface_edges` (left vertex, right vertex, midpoint).

    Parameters
    ----------
    t : ndarray
        Edge parameter.

    Returns
    -------
    ndarray (…, 3)

    Example
    -------
    >>> import numpy as np
    >>> edge_p2_values(np.array(0.5))
    array([0., 0., 1.])
    """
    return np.stack([(1 - t) * (1 - 2 * t), t * (2 * t - 1), 4 * t * (1 - t)], axis=-1)


def edge_p2_derivatives(t: np.ndarray) -> np.ndarray:
    """d/dt of :func:`edge_p2_values`.

    Parameters
    ----------
    t : ndarray
        Edge parameter.

    Returns
    -------
    ndarray (…, 3)

    Example
    -------
    >>> import numpy as np
    >>> edge_p2_derivatives(np.array(0.0))
    array([-3., -1.,  4.])
    """
    return np.stack([4 * t - 3, 4 * t - 1, 4 - 8 * t], axis=-1)



def physical_p2_gradients(J: np.ndarray, points: np.ndarray) -> np.ndarray:
    """Physical gradients ∂N_a/∂X of the P2 shape functions at shared reference points.

    The same reference points in every affine triangle.

    Parameters
    ----------
    J : ndarray (ne, 2, 2)
        Jacobians ∂X/∂(ξ, η) (`Mesh.affine`).
    points : ndarray (nq, 2)
        Reference coordinates, shared by all triangles (e.g. the quadrature points).

    Returns
    -------
    ndarray (ne, nq, 6, 2)

    Example
    -------
    >>> import numpy as np
    >>> physical_p2_gradients(2.0 * np.eye(2)[None], TRI_POINTS).shape
    (1, 6, 6, 2)
    """
    return np.einsum("qak,ekd->eqad", p2_gradients(points), np.linalg.inv(J))


def physical_p2_gradients_at(J: np.ndarray, local: np.ndarray) -> np.ndarray:
    """Physical gradients ∂N_a/∂X of the P2 shape functions at one reference point per triangle.

    Parameters
    ----------
    J : ndarray (P, 2, 2)
        Jacobians ∂X/∂(ξ, η) of the triangles holding the points.
    local : ndarray (P, 2)
        Reference coordinates of each point in its triangle (`softridge.locate.locate`).

    Returns
    -------
    ndarray (P, 6, 2)

    Example
    -------
    >>> import numpy as np
    >>> physical_p2_gradients_at(np.eye(2)[None], np.array([[0.2, 0.2]])).shape
    (1, 6, 2)
    """
    return np.einsum("pak,pkd->pad", p2_gradients(local), np.linalg.inv(J))
