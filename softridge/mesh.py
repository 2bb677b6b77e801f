"""Graded P2 triangle meshes of the half layer X ∈ [0, W], Y ∈ [0, 1] (units of H).

The base mesh is built in "square-polar" coordinates around the contact line
(0, 1): rings of constant ρ = max(X, 1 − Y) spaced geometrically from ρ_min to 1,
each cut into the same number of elements, so the element size is proportional
to the distance from the tip over every scale from ρ_min up to H — a smooth
grading, because the discretisation error of h_r and β sits at the intermediate
scales, not at the tip. Beyond X = 1 the columns continue with growing width up to
the clamped wall at X = W.

Finer levels are red refinements (each triangle split in four), so a coarse P2
field is interpolated exactly onto the next level: the coarse solve is the start
of the fine one and, with it, an error estimate.
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np

from .element import p1_values, p2_values
from .frozen import readonly
from .unique import unique_with_inverse


@dataclasses.dataclass(frozen=True, eq=False)
class Mesh:
    """An immutable P2 triangle mesh of the reference half layer, with its free surface.

    Built by `graded_mesh`, `refine` or `coarsen`, not by hand. Coordinates are
    reference positions (X, Y) in units of H; the contact line is at (0, 1).

    Parameters
    ----------
    nodes : ndarray (n_nodes, 2)
        P2 node coordinates; the first ``n_vertices`` are the triangles' vertices.
    elements : ndarray (n_elements, 6)
        P2 node indices per triangle, ordered v0 v1 v2 m01 m12 m20, counter-clockwise.
    n_vertices : int
        Number of vertex nodes.
    surface_edges : ndarray (n_surface, 3)
        Nodes (left vertex, right vertex, midpoint) of the edges on the free surface
        Y = 1, sorted by X.
    width : float
        The domain width W (the clamped wall is at X = W).
    level : int
        Red refinements since the base mesh (0: the base mesh).

    Example
    -------
    >>> import numpy as np
    >>> mesh = graded_mesh(0.01, 2.0, 2, np.array([0.5, 1.0]))
    >>> mesh.width, mesh.n_vertices, mesh.n_nodes, mesh.n_elements
    (2.5, 47, 161, 68)
    """

    nodes: np.ndarray
    elements: np.ndarray
    n_vertices: int
    surface_edges: np.ndarray
    width: float
    level: int = 0

    @property
    def vertices(self) -> np.ndarray:
        """The vertex nodes (n_vertices, 2): where the P1 pressure lives."""
        return self.nodes[: self.n_vertices]

    @property
    def triangles(self) -> np.ndarray:
        """The vertex indices (n_elements, 3) of each triangle."""
        return self.elements[:, :3]

    @property
    def tip_node(self) -> int:
        """Index of the node at the contact line (X, Y) = (0, 1)."""
        return int(np.flatnonzero((self.nodes[:, 0] == 0.0) & (self.nodes[:, 1] == 1.0))[0])

    @property
    def n_nodes(self) -> int:
        """Number of P2 nodes (vertices and mid-edge nodes)."""
        return self.nodes.shape[0]

    @property
    def n_elements(self) -> int:
        """Number of triangles."""
        return self.elements.shape[0]

    def affine(self, tri: np.ndarray | None = None) -> tuple[np.ndarray, np.ndarray]:
        """The affine map X = X₀ + J (ξ, η) of each triangle from the reference triangle.

        Parameters
        ----------
        tri : ndarray of int, optional
            Triangles to take (default: all).

        Returns
        -------
        origin : ndarray (…, 2)
            The first vertex X₀.
        J : ndarray (…, 2, 2)
            The Jacobian ∂X/∂(ξ, η); its columns are the edges v1 − v0 and v2 − v0.

        Example
        -------
        >>> import numpy as np
        >>> origin, J = graded_mesh(0.01, 2.0, 2, np.array([0.5, 1.0])).affine([0, 1])
        >>> origin.shape, J.shape
        ((2, 2), (2, 2, 2))
        """
        el = self.elements[:, :3] if tri is None else self.elements[tri, :3]
        v = self.nodes[el]
        return v[..., 0, :], np.stack([v[..., 1, :] - v[..., 0, :], v[..., 2, :] - v[..., 0, :]], axis=-1)

    def element_sizes(self) -> np.ndarray:
        """Longest edge of each triangle, in units of H.

        Returns
        -------
        ndarray (n_elements,)
        """
        v = self.nodes[self.triangles]
        edges = v[:, [1, 2, 0]] - v
        return np.sqrt((edges**2).sum(-1)).max(-1)

    def min_tip_element_size(self) -> float:
        """Size of the largest element touching the contact line, in units of H.

        The tip resolution of the mesh (halved by each refinement): the line sampling
        of the dissipation integral starts a few of these below the surface.

        Returns
        -------
        float

        Example
        -------
        >>> import numpy as np
        >>> mesh = graded_mesh(0.01, 2.0, 2, np.array([0.5, 1.0]))
        >>> round(mesh.min_tip_element_size(), 12), round(refine(mesh).min_tip_element_size(), 12)
        (0.014142135624, 0.007071067812)
        """
        touching = np.any(self.triangles == self.tip_node, axis=1)
        return float(self.element_sizes()[touching].max())

    def surface_nodes(self) -> np.ndarray:
        """All P2 nodes on Y = 1 in increasing X (vertices and midpoints).

        Returns
        -------
        ndarray of int (2 n_surface + 1,)
            Starting with the tip node at X = 0.

        Example
        -------
        >>> import numpy as np
        >>> mesh = graded_mesh(0.01, 2.0, 2, np.array([0.5, 1.0]))
        >>> mesh.nodes[mesh.surface_nodes()[:3], 0]
        array([0.   , 0.005, 0.01 ])
        """
        e = self.surface_edges
        order = np.concatenate([e[:, [0, 2]].ravel(), e[-1:, 1]])
        return order


def _with_midpoints(vertices: np.ndarray, triangles: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Add one P2 node per unique edge; returns (nodes, elements)."""
    nv = vertices.shape[0]
    local = np.array([[0, 1], [1, 2], [2, 0]])
    pairs = np.sort(triangles[:, local], axis=-1).reshape(-1, 2).astype(np.int64)
    keys, inverse = unique_with_inverse(pairs[:, 0] * nv + pairs[:, 1])
    unique = np.stack([keys // nv, keys % nv], axis=1)
    mids = 0.5 * (vertices[unique[:, 0]] + vertices[unique[:, 1]])
    nodes = np.concatenate([vertices, mids])
    elements = np.concatenate([triangles, nv + inverse.reshape(-1, 3)], axis=1)
    return nodes, elements


def _surface_edges(nodes: np.ndarray, elements: np.ndarray) -> np.ndarray:
    local = [(0, 1, 3), (1, 2, 4), (2, 0, 5)]
    y = nodes[:, 1]
    found = []
    for a, b, m in local:
        on_top = (y[elements[:, a]] == 1.0) & (y[elements[:, b]] == 1.0)
        found.append(elements[on_top][:, [a, b, m]])
    edges = np.concatenate(found)
    x = nodes[:, 0]
    flip = x[edges[:, 0]] > x[edges[:, 1]]
    edges[flip] = edges[flip][:, [1, 0, 2]]
    return edges[np.argsort(x[edges[:, 0]])]


def _orient(vertices: np.ndarray, triangles: np.ndarray) -> np.ndarray:
    v = vertices[triangles]
    area2 = (v[:, 1, 0] - v[:, 0, 0]) * (v[:, 2, 1] - v[:, 0, 1]) - (v[:, 2, 0] - v[:, 0, 0]) * (
        v[:, 1, 1] - v[:, 0, 1]
    )
    if np.any(area2 == 0.0):
        raise RuntimeError("degenerate triangle in mesh construction")
    out = triangles.copy()
    out[area2 < 0] = out[area2 < 0][:, [0, 2, 1]]
    return out


def graded_mesh(
    rho_min: float,
    ring_ratio: float,
    elements_per_arm: int,
    column_widths: np.ndarray,
) -> Mesh:
    """Base mesh: square-polar rings from ``rho_min`` to 1, then columns out to X = W.

    Parameters
    ----------
    rho_min : float
        The innermost ring's ρ = max(X, 1 − Y), in (0, 1) (units of H).
    ring_ratio : float
        The geometric ratio of successive rings (> 1); the ring count is rounded up so
        that the rings reach ρ = 1 exactly.
    elements_per_arm : int
        Elements along each of the two arms of a ring (the symmetry axis side and the
        free-surface side); also the number of elements across the layer in the columns.
    column_widths : ndarray
        Widths of the columns beyond X = 1; W = 1 + their sum (W = 1 without columns).

    Returns
    -------
    Mesh
        At level 0.

    Raises
    ------
    ValueError
        When ``rho_min`` is not in (0, 1).
    RuntimeError
        When a triangle is degenerate (zero area).

    Example
    -------
    >>> import numpy as np
    >>> graded_mesh(0.01, 2.0, 2, np.array([0.5, 1.0])).width
    2.5
    """
    if not (0.0 < rho_min < 1.0):
        raise ValueError(f"rho_min must lie in (0, 1), got {rho_min}")
    M = int(elements_per_arm)
    n_rings = max(1, math.ceil(math.log(1.0 / rho_min) / math.log(ring_ratio)))
    rho = rho_min ** (1.0 - np.arange(n_rings + 1) / n_rings)  # rho[-1] == 1 exactly
    rho[-1] = 1.0
    t = np.arange(2 * M + 1) / M
    # P(t): first arm (ξ, η) = (t, 1) runs from the symmetry axis along depth η = ρ,
    # second arm (1, 2 − t) rises to the free surface; X = ρ ξ, Y = 1 − ρ η.
    xi = np.minimum(t, 1.0)
    eta = np.minimum(2.0 - t, 1.0)
    X = rho[:, None] * xi[None, :]
    Y = 1.0 - rho[:, None] * eta[None, :]
    X[:, 0] = 0.0
    Y[:, -1] = 1.0
    Y[-1, : M + 1] = 0.0
    X[-1, M:] = 1.0
    nt = 2 * M + 1
    ring_id = 1 + np.arange((n_rings + 1) * nt).reshape(n_rings + 1, nt)
    verts = [np.array([[0.0, 1.0]]), np.stack([X.ravel(), Y.ravel()], axis=1)]
    tris = [np.stack([np.zeros(2 * M, int), ring_id[0, :-1], ring_id[0, 1:]], axis=1)]
    a, b = ring_id[:-1, :-1].ravel(), ring_id[1:, :-1].ravel()
    c, d = ring_id[1:, 1:].ravel(), ring_id[:-1, 1:].ravel()
    tris += [np.stack([a, b, c], 1), np.stack([a, c, d], 1)]

    # Columns beyond X = 1 share the η-points of the last ring's outer arm.
    col_x = 1.0 + np.cumsum(np.asarray(column_widths, float))
    width = float(col_x[-1]) if col_x.size else 1.0
    if col_x.size:
        prev = ring_id[-1, M:]  # from the bottom (Y = 0) to the surface (Y = 1)
        y_col = Y[-1, M:]
        next_id = ring_id[-1, -1] + 1
        for xc in col_x:
            ids = next_id + np.arange(M + 1)
            next_id += M + 1
            verts.append(np.stack([np.full(M + 1, xc), y_col], axis=1))
            p0, p1, q0, q1 = prev[:-1], prev[1:], ids[:-1], ids[1:]
            tris += [np.stack([p0, q0, q1], 1), np.stack([p0, q1, p1], 1)]
            prev = ids
    vertices = np.concatenate(verts)
    triangles = _orient(vertices, np.concatenate(tris))
    nodes, elements = _with_midpoints(vertices, triangles)
    return Mesh(nodes, elements, vertices.shape[0], _surface_edges(nodes, elements), width, 0)


# Red refinement: child triangles in terms of the parent's P2 nodes.
_CHILDREN = np.array([[0, 3, 5], [3, 1, 4], [5, 4, 2], [3, 4, 5]])
_PARENT_BARY = np.array(
    [[1, 0, 0], [0, 1, 0], [0, 0, 1], [0.5, 0.5, 0], [0, 0.5, 0.5], [0.5, 0, 0.5]]
)


def _child_node_bary() -> np.ndarray:
    """Barycentric coordinates, in the parent, of every P2 node of every child: (4, 6, 3)."""
    out = np.empty((4, 6, 3))
    for k, child in enumerate(_CHILDREN):
        corners = _PARENT_BARY[child]
        out[k, :3] = corners
        out[k, 3] = 0.5 * (corners[0] + corners[1])
        out[k, 4] = 0.5 * (corners[1] + corners[2])
        out[k, 5] = 0.5 * (corners[2] + corners[0])
    return out


_CHILD_BARY = _child_node_bary()
readonly(_CHILDREN, _PARENT_BARY, _CHILD_BARY)


def refine(mesh: Mesh) -> Mesh:
    """Red refinement: each triangle split in four; the coarse P2 nodes become the fine vertices.

    Child k of coarse element e is fine element 4e + k, which `coarsen` and `prolongate`
    rely on.

    Parameters
    ----------
    mesh : Mesh

    Returns
    -------
    Mesh
        One level finer, with the same width.

    Example
    -------
    >>> import numpy as np
    >>> mesh = graded_mesh(0.01, 2.0, 2, np.array([0.5, 1.0]))
    >>> fine = refine(mesh)
    >>> fine.level, fine.n_elements, fine.n_vertices == mesh.n_nodes
    (1, 272, True)
    """
    triangles = mesh.elements[:, _CHILDREN].reshape(-1, 3)
    nodes, elements = _with_midpoints(mesh.nodes, triangles)
    return Mesh(nodes, elements, mesh.n_nodes, _surface_edges(nodes, elements), mesh.width, mesh.level + 1)


def prolongate(coarse: Mesh, fine: Mesh, u: np.ndarray, p: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Interpolate a coarse P2 displacement and P1 pressure exactly onto ``fine = refine(coarse)``.

    Both fields are polynomials on every coarse triangle, so their values at the fine
    nodes reproduce them exactly: the coarse solution is a start of the fine solve.

    Parameters
    ----------
    coarse, fine : Mesh
        ``fine`` must be ``refine(coarse)``.
    u : ndarray (coarse.n_nodes, 2)
        Displacement at the coarse P2 nodes.
    p : ndarray (coarse.n_vertices,)
        Pressure at the coarse vertices.

    Returns
    -------
    u : ndarray (fine.n_nodes, 2)
    p : ndarray (fine.n_vertices,)

    Example
    -------
    >>> import numpy as np
    >>> mesh = graded_mesh(0.01, 2.0, 2, np.array([0.5, 1.0]))
    >>> u, p = prolongate(mesh, refine(mesh), np.ones((mesh.n_nodes, 2)), np.zeros(mesh.n_vertices))
    >>> u.shape, bool(np.all(u == 1.0))
    ((593, 2), True)
    """
    bary = _CHILD_BARY.reshape(-1, 3)
    ref = bary[:, 1:]  # barycentric → reference coordinates (ξ, η) = (L1, L2)
    S2 = p2_values(ref)  # (24, 6)
    S1 = p1_values(ref)  # (24, 3)
    u_f = np.einsum("qa,ead->eqd", S2, u[coarse.elements])  # (ne, 24, 2)
    p_f = np.einsum("qa,ea->eq", S1, p[coarse.elements[:, :3]])
    fine_u = np.empty((fine.n_nodes, 2))
    fine_p = np.empty(fine.n_vertices)
    ids = fine.elements.reshape(coarse.n_elements, 24)
    fine_u[ids.ravel()] = u_f.reshape(-1, 2)
    vids = fine.elements.reshape(coarse.n_elements, 4, 6)[:, :, :3].reshape(coarse.n_elements, 12)
    fine_p[vids.ravel()] = p_f.reshape(coarse.n_elements, 4, 6)[:, :, :3].reshape(-1)
    return fine_u, fine_p


def coarsen(fine: Mesh) -> Mesh:
    """The mesh that ``refine`` turned into ``fine``, read back exactly.

    Child k of parent e is fine element 4e + k, and the parent's P2 nodes are the
    children's vertices, so the parent mesh is recovered with the same node numbering
    (its nodes are the first ``fine.n_vertices`` nodes of ``fine``).

    Parameters
    ----------
    fine : Mesh
        A mesh of level ≥ 1 made by `refine`.

    Returns
    -------
    Mesh
        One level coarser.

    Raises
    ------
    ValueError
        When ``fine.level < 1``.

    Example
    -------
    >>> import numpy as np
    >>> mesh = graded_mesh(0.01, 2.0, 2, np.array([0.5, 1.0]))
    >>> bool(np.array_equal(coarsen(refine(mesh)).elements, mesh.elements))
    True
    """
    if fine.level < 1:
        raise ValueError(f"coarsen needs a refined mesh (level ≥ 1), got level {fine.level}")
    kids = fine.elements[:, :3].reshape(-1, 4, 3)
    # _CHILDREN: child 0 = (v0, m01, m20), child 1 = (m01, v1, m12), child 2 = (m20, m12, v2)
    elements = np.stack([kids[:, 0, 0], kids[:, 1, 1], kids[:, 2, 2],
                         kids[:, 0, 1], kids[:, 1, 2], kids[:, 0, 2]], axis=1)
    nodes = fine.nodes[: fine.n_vertices]
    n_vertices = int(elements[:, :3].max()) + 1
    return Mesh(nodes, elements, n_vertices, _surface_edges(nodes, elements), fine.width, fine.level - 1)
