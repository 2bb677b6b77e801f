"""The converged static ridge: fields, measured quantities, diagnostics, save/load."""

from __future__ import annotations

import dataclasses
import json
import math
from pathlib import Path

import numpy as np

from .element import edge_p2_derivatives, p1_values, p2_gradients, p2_values
from .mesh import Mesh
from .parameters import RidgeParameters

FORMAT_VERSION = 1


@dataclasses.dataclass(frozen=True, eq=False)
class RidgeSolution:
    """Static wetting ridge of one scene (lengths in H, pressure in G).

    ``ridge_height`` is h_r/H, the vertical displacement of the contact line;
    ``tip_angle`` the measured solid opening angle in degrees; ``error_estimate``
    bounds |h_r − h_r(exact)| from the difference with the next-coarser level.
    """

    parameters: RidgeParameters
    resolution: str
    mesh: Mesh
    displacement: np.ndarray  # (n_nodes, 2)
    pressure: np.ndarray  # (n_vertices,)
    ridge_height: float
    tip_angle: float
    error_estimate: float
    dofs: int
    newton_iterations: int
    residual_history: tuple
    wall_time: float
    converged: bool
    level_ridge_heights: tuple = ()  # h_r on each mesh level, coarse → fine
    level_dofs: tuple = ()
    timings: dict = dataclasses.field(default_factory=dict)
    continuation_loads: tuple = ()
    # the next-coarser level's displacement, interpolated exactly onto ``mesh``: any
    # derived quantity (β) evaluated on both gives its own discretisation error estimate
    previous_displacement: np.ndarray | None = None
    # the discrete strain measure the solve used (material.FORMULATIONS); it fixes
    # what ``pressure`` means: the paper's multiplier, or that of the isochoric W
    formulation: str = "isochoric"
    # solver state kept for warm re-solves and adjoint solves on this mesh (the
    # discretisation and the last factorised Hessian); never saved, rebuilt on demand
    workspace: dict = dataclasses.field(default_factory=dict, repr=False, compare=False)

    # ---- derived quantities
    @property
    def s(self) -> float:
        return self.parameters.s

    @property
    def theta_s(self) -> float:
        return self.parameters.theta_s

    def surface_profile(self) -> dict:
        """Free surface, tip first: reference X and deformed (x, y), in units of H."""
        idx = self.mesh.surface_nodes()
        X = self.mesh.nodes[idx, 0]
        x = X + self.displacement[idx, 0]
        y = 1.0 + self.displacement[idx, 1]
        return {"X": X, "x": x, "y": y}

    def chord_angles(self, count: int = 6) -> tuple[np.ndarray, np.ndarray]:
        """Opening angle (deg) of the chords from the tip to the first surface vertices,
        and their reference distances d: the chord angle → θ_S as d → 0."""
        return _chord_angles(self.mesh, self.displacement, count)

    # ---- point evaluation (reference coordinates)
    def _locate(self, points):
        pts = np.atleast_2d(np.asarray(points, float))
        tri, local = _locate(self.mesh, pts)
        return pts, tri, local

    def displacement_at(self, points) -> np.ndarray:
        """u(X, Y) at reference points (…, 2) → (…, 2)."""
        _, tri, local = self._locate(points)
        N = p2_values(local)
        return np.einsum("pa,pad->pd", N, self.displacement[self.mesh.elements[tri]])

    def deformation_gradient_at(self, points) -> np.ndarray:
        """F = I + ∂u/∂X at reference points → (…, 2, 2); piecewise linear, so it jumps
        across element edges (each point takes the element that contains it)."""
        _, tri, local = self._locate(points)
        grad = _physical_gradients(self.mesh, tri, local)  # (P, 6, 2)
        gu = np.einsum("pai,paj->pij", self.displacement[self.mesh.elements[tri]], grad)
        return np.eye(2) + gu

    def pressure_at(self, points) -> np.ndarray:
        _, tri, local = self._locate(points)
        return np.einsum("pa,pa->p", p1_values(local), self.pressure[self.mesh.elements[tri, :3]])

    # ---- reporting
    def summary(self) -> dict:
        return {
            "s": self.s,
            "theta_s_deg": self.theta_s,
            "model": self.parameters.model,
            "I_m": self.parameters.I_m,
            "resolution": self.resolution,
            "formulation": self.formulation,
            "ridge_height": self.ridge_height,
            "tip_angle_deg": self.tip_angle,
            "error_estimate": self.error_estimate,
            "dofs": self.dofs,
            "elements": self.mesh.n_elements,
            "domain_width": self.mesh.width,
            "smallest_tip_element": self.mesh.min_tip_element_size(),
            "newton_iterations": self.newton_iterations,
            "final_residual": self.residual_history[-1] if self.residual_history else None,
            "wall_time_s": self.wall_time,
            "converged": self.converged,
            "level_ridge_heights": list(self.level_ridge_heights),
            "level_dofs": list(self.level_dofs),
            "continuation_loads": list(self.continuation_loads),
            "timings_s": dict(self.timings),
        }

    # ---- persistence
    def save(self, path) -> Path:
        """Write everything to one ``.npz`` file (arrays plus a JSON header)."""
        path = Path(path)
        if path.suffix != ".npz":
            path = path.with_suffix(".npz")
        meta = self.summary() | {
            "format_version": FORMAT_VERSION,
            "parameters": self.parameters.to_dict(),
            "residual_history": list(self.residual_history),
            "n_vertices": self.mesh.n_vertices,
            "level": self.mesh.level,
        }
        np.savez_compressed(
            path,
            meta=np.array(json.dumps(meta)),
            nodes=self.mesh.nodes,
            elements=self.mesh.elements,
            surface_edges=self.mesh.surface_edges,
            displacement=self.displacement,
            pressure=self.pressure,
            **({} if self.previous_displacement is None else {"previous_displacement": self.previous_displacement}),
        )
        return path

    @classmethod
    def load(cls, path) -> "RidgeSolution":
        with np.load(Path(path), allow_pickle=False) as f:
            meta = json.loads(str(f["meta"]))
            if meta.get("format_version") != FORMAT_VERSION:
                raise ValueError(f"{path}: unsupported softridge file format {meta.get('format_version')}")
            mesh = Mesh(f["nodes"], f["elements"], int(meta["n_vertices"]), f["surface_edges"],
                        float(meta["domain_width"]), int(meta["level"]))
            return cls(
                parameters=RidgeParameters(**meta["parameters"]),
                resolution=meta["resolution"],
                mesh=mesh,
                displacement=f["displacement"],
                pressure=f["pressure"],
                ridge_height=meta["ridge_height"],
                tip_angle=meta["tip_angle_deg"],
                error_estimate=meta["error_estimate"],
                dofs=meta["dofs"],
                newton_iterations=meta["newton_iterations"],
                residual_history=tuple(meta["residual_history"]),
                wall_time=meta["wall_time_s"],
                converged=meta["converged"],
                level_ridge_heights=tuple(meta["level_ridge_heights"]),
                level_dofs=tuple(meta["level_dofs"]),
                timings=meta["timings_s"],
                continuation_loads=tuple(meta["continuation_loads"]),
                previous_displacement=f["previous_displacement"] if "previous_displacement" in f else None,
                # files written before the isochoric form existed hold the paper's
                formulation=meta.get("formulation", "paper"),
            )


def tip_angle(mesh: Mesh, u: np.ndarray) -> float:
    """Solid opening angle (deg) from the deformed surface tangent at the tip.

    The tangent is the exact derivative of the P2 surface edge at the contact line;
    the left side is the mirror image, so the opening angle is twice the angle
    between the right tangent and the downward vertical.
    """
    edge = mesh.surface_edges[0]  # starts at the tip (X = 0)
    x = mesh.nodes[edge] + u[edge]
    dN = edge_p2_derivatives(np.array(0.0))
    dx, dy = dN @ x
    return 2.0 * math.degrees(math.atan2(dx, -dy))


def _chord_angles(mesh: Mesh, u: np.ndarray, count: int):
    idx = mesh.surface_edges[:count, 1]
    tip = mesh.tip_node
    d = mesh.nodes[idx, 0]
    rel = (mesh.nodes[idx] + u[idx]) - (mesh.nodes[tip] + u[tip])
    return 2.0 * np.degrees(np.arctan2(rel[:, 0], -rel[:, 1])), d


def _affine(mesh: Mesh, tri: np.ndarray):
    """First vertex and Jacobian ∂X/∂(ξ, η) of the affine map of each triangle."""
    v = mesh.nodes[mesh.elements[tri, :3]]
    return v[:, 0], np.stack([v[:, 1] - v[:, 0], v[:, 2] - v[:, 0]], axis=-1)


def _physical_gradients(mesh: Mesh, tri: np.ndarray, local: np.ndarray) -> np.ndarray:
    _, J = _affine(mesh, tri)
    return np.einsum("pak,pkd->pad", p2_gradients(local), np.linalg.inv(J))


def _locate(mesh: Mesh, pts: np.ndarray):
    """Containing triangle and reference coordinates of each point."""
    from matplotlib.tri import Triangulation

    key = id(mesh)
    cache = _FINDERS.get(key)
    if cache is None or cache[0] is not mesh:
        triang = Triangulation(mesh.vertices[:, 0], mesh.vertices[:, 1], mesh.triangles)
        cache = (mesh, triang.get_trifinder())
        _FINDERS.clear()
        _FINDERS[key] = cache
    tri = cache[1](pts[:, 0], pts[:, 1])
    if np.any(tri < 0):
        bad = pts[tri < 0][0]
        raise ValueError(f"point {tuple(bad)} lies outside the reference domain [0, W] × [0, 1]")
    origin, J = _affine(mesh, tri)
    local = np.linalg.solve(J, (pts - origin)[..., None])[..., 0]
    return tri, local


_FINDERS: dict = {}
