"""Point location in a mesh: which triangle holds a reference point, and where in it."""

from __future__ import annotations

import numpy as np

from .mesh import Mesh
from .solver_cache import resolve_cache


def _finder(mesh: Mesh):
    from matplotlib.tri import Triangulation  # its trifinder: a fast, well-kept point locator

    return Triangulation(mesh.vertices[:, 0], mesh.vertices[:, 1], mesh.triangles).get_trifinder()


def locate(mesh: Mesh, points, cache=None) -> tuple[np.ndarray, np.ndarray]:
    """Containing triangle and reference coordinates (ξ, η) of each point.

    Parameters
    ----------
    mesh : Mesh
    points : array (P, 2)
        Reference coordinates (X, Y), units of H.
    cache : SolverCache, optional
        Where the point locator of the mesh is kept (default: `default_cache()`).

    Returns
    -------
    tri : ndarray (P,)
    local : ndarray (P, 2)

    Raises
    ------
    ValueError
        For a point outside the reference domain [0, W] × [0, 1].
    """
    pts = np.atleast_2d(np.asarray(points, float))
    finder = resolve_cache(cache).get("locator", mesh, lambda: _finder(mesh))
    tri = finder(pts[:, 0], pts[:, 1])
    if np.any(tri < 0):
        bad = pts[tri < 0][0]
        raise ValueError(f"point {tuple(bad)} lies outside the reference domain [0, W] × [0, 1]")
    origin, J = mesh.affine(tri)
    local = np.linalg.solve(J, (pts - origin)[..., None])[..., 0]
    return tri, local
