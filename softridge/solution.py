"""The converged static ridge: fields, measured quantities, diagnostics, save/load."""

from __future__ import annotations

import dataclasses
import json
import math
import os
import zipfile
from collections.abc import Mapping
from pathlib import Path

import numpy as np

from .element import edge_p2_derivatives, p1_values, p2_values, physical_p2_gradients_at
from .frozen import FrozenDict, freeze, thaw
from .locate import locate
from .mesh import Mesh
from .scene import Scene

FORMAT_VERSION = 2  # 2: the scene with its material description (1: model, I_m, formulation)


@dataclasses.dataclass(frozen=True, eq=False)
class RidgeSolution:
    """Static wetting ridge of one scene (lengths in H, pressure in G): a frozen value.

    Attributes
    ----------
    scene : Scene
        s, θ_S and the material it was solved for.
    resolution : str
        The name of the mesh preset.
    mesh : Mesh
        The finest level.
    displacement : ndarray (n_nodes, 2)
        u at the P2 nodes (units of H).
    pressure : ndarray (n_vertices,)
        The incompressibility multiplier (units of G; its meaning depends on the
        material's formulation).
    ridge_height : float
        h_r/H, the vertical displacement of the contact line.
    tip_angle : float
        The measured solid opening angle in degrees.
    error_estimate : float
        |h_r − h_r(next-coarser level)|, a bound of the discretisation error.
    previous_displacement : ndarray or None
        The next-coarser level's field interpolated onto ``mesh``: a derived quantity
        (β) evaluated on both gives its own discretisation error.

    The solver state built for it (its discretisation, the factorised Hessian) is kept
    in the `SolverCache` the solve used, not on the solution.
    """

    scene: Scene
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
    timings: Mapping = FrozenDict()
    continuation_loads: tuple = ()
    previous_displacement: np.ndarray | None = None

    def __post_init__(self):
        object.__setattr__(self, "timings", freeze(self.timings))
        for name in ("displacement", "pressure", "previous_displacement"):
            a = getattr(self, name)
            if isinstance(a, np.ndarray) and a.flags.writeable:  # a value: its arrays are read-only
                a = a.copy()
                a.flags.writeable = False
                object.__setattr__(self, name, a)

    # ---- derived quantities
    @property
    def s(self) -> float:
        """s = γ_s/(GH)."""
        return self.scene.s

    @property
    def theta_s(self) -> float:
        """θ_S in degrees."""
        return self.scene.theta_s

    @property
    def material(self):
        """The scene's material."""
        return self.scene.material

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
    def displacement_at(self, points, cache=None) -> np.ndarray:
        """u(X, Y) at reference points (P, 2) → (P, 2), units of H.

        Raises
        ------
        ValueError
            For a point outside the domain [0, W] × [0, 1].
        """
        tri, local = locate(self.mesh, points, cache)
        N = p2_values(local)
        return np.einsum("pa,pad->pd", N, self.displacement[self.mesh.elements[tri]])

    def deformation_gradient_at(self, points, cache=None) -> np.ndarray:
        """F = I + ∂u/∂X at reference points → (P, 2, 2); piecewise linear, so it jumps
        across element edges (each point takes the element that contains it)."""
        tri, local = locate(self.mesh, points, cache)
        _, J = self.mesh.affine(tri)
        grad = physical_p2_gradients_at(J, local)  # (P, 6, 2)
        gu = np.einsum("pai,paj->pij", self.displacement[self.mesh.elements[tri]], grad)
        return np.eye(2) + gu

    def pressure_at(self, points, cache=None) -> np.ndarray:
        """The multiplier p at reference points → (P,), units of G."""
        tri, local = locate(self.mesh, points, cache)
        return np.einsum("pa,pa->p", p1_values(local), self.pressure[self.mesh.elements[tri, :3]])

    # ---- reporting
    def summary(self) -> dict:
        """The numbers of the solution as a JSON-able dict (no arrays)."""
        return {
            "s": self.s,
            "theta_s_deg": self.theta_s,
            "model": self.scene.model,
            "I_m": self.scene.I_m,
            "material": self.material.to_dict(),
            "resolution": self.resolution,
            "formulation": self.material.formulation,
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
            "timings_s": thaw(self.timings),
        }

    # ---- persistence
    def to_vtk(self, path, fields=None) -> list:
        """Write the deformed mesh with u, p and det F (and, given, the dissipation fields)
        to ``path`` (.vtu or .xdmf) for ParaView: see `softridge.export.write_solution`.

        Example
        -------
        >>> sol.to_vtk("ridge.vtu", fields=softridge.dissipation_fields(sol, 0.25))   # doctest: +SKIP
        """
        from .export import write_solution

        return write_solution(self, path, fields)

    def save(self, path):
        """Write everything to one ``.npz`` file (arrays plus a JSON header).

        Parameters
        ----------
        path : str, os.PathLike or binary file
            The file (``.npz`` is appended to another suffix), or an open binary file.

        Returns
        -------
        Path or file
            Where it was written.

        Example
        -------
        >>> import tempfile
        >>> sol = solve_ridge(1.0, 120.0, resolution="coarse")  # doctest: +SKIP
        >>> RidgeSolution.load(sol.save(tempfile.mkdtemp() + "/ridge")).ridge_height  # doctest: +SKIP
        0.0866...
        """
        if not hasattr(path, "write"):
            path = Path(path)
            if path.suffix != ".npz":
                path = path.with_suffix(".npz")
        meta = self.summary() | {
            "format_version": FORMAT_VERSION,
            "scene": self.scene.to_dict(),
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
        """Read a solution written by `save` (formats 1 and 2).

        Parameters
        ----------
        path : str, os.PathLike or binary file
            The ``.npz`` file.

        Returns
        -------
        RidgeSolution

        Raises
        ------
        FileNotFoundError
            When there is no such file.
        ValueError
            Naming the file, when it is not a softridge solution: not an npz archive,
            an npz without softridge's arrays or header, an unsupported format version.

        Example
        -------
        >>> RidgeSolution.load("out/ridge.npz").ridge_height  # doctest: +SKIP
        0.0866...
        """
        def oneline(err):
            return " ".join(str(err).split())

        name = getattr(path, "name", None) if hasattr(path, "read") else os.fspath(path)
        where = f"{name or 'the file'}: not a softridge solution (an .npz written by RidgeSolution.save)"
        try:
            f = np.load(path if hasattr(path, "read") else Path(path), allow_pickle=False)
        except (FileNotFoundError, IsADirectoryError, PermissionError):
            raise
        except (ValueError, OSError, EOFError, zipfile.BadZipFile) as err:
            raise ValueError(f"{where}: {type(err).__name__}: {oneline(err)}") from None
        if not isinstance(f, np.lib.npyio.NpzFile):
            raise ValueError(f"{where}: a single .npy array, not an .npz archive")
        with f:
            missing = [k for k in ("meta", "nodes", "elements", "surface_edges", "displacement", "pressure")
                       if k not in f.files]
            if missing:
                raise ValueError(f"{where}: missing {', '.join(missing)} (it holds {', '.join(f.files) or 'nothing'})")
            try:
                meta = json.loads(str(f["meta"]))
                if not isinstance(meta, dict):
                    raise ValueError(f"a JSON {type(meta).__name__}, not an object")
            except ValueError as err:
                raise ValueError(f"{where}: its header 'meta' is not JSON: {oneline(err)}") from None
            version = meta.get("format_version")
            if version not in (1, FORMAT_VERSION):
                raise ValueError(f"{name}: unsupported softridge file format {version!r} "
                                 f"(this version reads 1 and {FORMAT_VERSION})")
            try:
                # format 1 held model, I_m and, from 0.2 on, the formulation beside them
                spec = meta["scene"] if version == FORMAT_VERSION else meta["parameters"] | {
                    "formulation": meta.get("formulation", "paper")}
                mesh = Mesh(f["nodes"], f["elements"], int(meta["n_vertices"]), f["surface_edges"],
                            float(meta["domain_width"]), int(meta["level"]))
                return cls(
                    scene=Scene.from_dict(spec),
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
                )
            except (KeyError, TypeError, ValueError, IndexError) as err:
                raise ValueError(f"{where}: a damaged header or array ({type(err).__name__}: "
                                 f"{oneline(err)})") from None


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
