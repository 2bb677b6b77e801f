"""A solution's mesh and fields for other tools: VTU/XDMF through meshio (ParaView, VisIt).

The P2 triangles are written as VTK quadratic triangles (``triangle6``: vertices, then
the mid-edge nodes of edges 01, 12, 20 — softridge's own ordering), at their deformed
positions x = X + u. Point data: the displacement u, the reference position X, and the
multiplier p (P1: at the vertices, the mean of the two ends at mid-edge nodes). Cell
data: det F at each element's centroid (Taylor–Hood enforces det F = 1 weakly; this is
where to see by how much). The dissipation fields (α, D𝒲/Dt, ε of
`softridge.dissipation_fields`, on their sample lines) go to a second file of points.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from .element import physical_p2_gradients

SUFFIXES = (".vtu", ".xdmf")


def check_path(path) -> Path:
    """``path`` as a Path, ValueError unless it ends in .vtu or .xdmf."""
    path = Path(path)
    if path.suffix not in SUFFIXES:
        raise ValueError(f"path must end in {' or '.join(SUFFIXES)}, got {str(path)!r}")
    return path


def element_det_F(solution) -> np.ndarray:
    """det F at each element's centroid (Taylor–Hood holds det F = 1 only weakly).

    Parameters
    ----------
    solution : RidgeSolution

    Returns
    -------
    ndarray (n_elements,)
    """
    mesh, u = solution.mesh, np.asarray(solution.displacement)
    _, J = mesh.affine()
    grad = physical_p2_gradients(J, np.array([[1.0 / 3.0, 1.0 / 3.0]]))[:, 0]  # (ne, 6, 2)
    F = np.eye(2) + np.einsum("eai,eaj->eij", u[mesh.elements], grad)
    return np.linalg.det(F)


def nodal_pressure(solution) -> np.ndarray:
    """The P1 multiplier at every P2 node (at the mid-edge nodes: the mean of the edge's ends).

    Parameters
    ----------
    solution : RidgeSolution

    Returns
    -------
    ndarray (n_nodes,)
    """
    mesh, p = solution.mesh, np.asarray(solution.pressure)
    out = np.empty(mesh.n_nodes)
    out[: mesh.n_vertices] = p
    for a, b, m in ((0, 1, 3), (1, 2, 4), (2, 0, 5)):
        out[mesh.elements[:, m]] = 0.5 * (p[mesh.elements[:, a]] + p[mesh.elements[:, b]])
    return out


def write_solution(solution, path, fields=None) -> list[Path]:
    """Write the deformed mesh of ``solution`` with its fields (and, given, the
    dissipation fields) to ``path`` (.vtu or .xdmf).

    Parameters
    ----------
    solution : RidgeSolution
    path : str or Path
        ``.vtu`` (VTK XML) or ``.xdmf`` (needs h5py).
    fields : DissipationFields, optional
        Also written, as points with α, D𝒲/Dt and ε, to ``<stem>_dissipation<suffix>``.

    Returns
    -------
    list of Path
        The files written.

    Raises
    ------
    ValueError
        For another suffix (before anything is written).
    OSError
        When the file cannot be written.

    Example
    -------
    >>> sol.to_vtk("ridge.vtu")                                       # doctest: +SKIP
    """
    import meshio  # the field's mesh I/O library; imported only when exporting

    path = check_path(path)
    mesh, u = solution.mesh, np.asarray(solution.displacement)
    X = mesh.nodes
    nodal_p = nodal_pressure(solution)
    points = np.column_stack([X + u, np.zeros(mesh.n_nodes)])
    out = meshio.Mesh(points, [("triangle6", mesh.elements)],
                      point_data={"displacement": np.column_stack([u, np.zeros(mesh.n_nodes)]),
                                  "reference_position": np.column_stack([X, np.zeros(mesh.n_nodes)]),
                                  "pressure": nodal_p},
                      cell_data={"det_F": [element_det_F(solution)]})
    path.parent.mkdir(parents=True, exist_ok=True)
    out.write(path)
    written = [path]
    if fields is not None:
        Xs, Y = np.asarray(fields.X), np.broadcast_to(np.asarray(fields.Y)[:, None], np.shape(fields.X))
        pts = np.column_stack([Xs.ravel(), Y.ravel(), np.zeros(Xs.size)])
        cloud = meshio.Mesh(pts, [("vertex", np.arange(Xs.size)[:, None])], point_data={
            "power_density": np.asarray(fields.power_density).ravel(),
            "stored_energy_rate": np.asarray(fields.stored_energy_rate).ravel(),
            "dissipation_density": np.asarray(fields.dissipation_density).ravel()})
        second = path.with_name(f"{path.stem}_dissipation{path.suffix}")
        cloud.write(second)
        written.append(second)
    return written
