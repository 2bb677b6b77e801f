"""Resolution presets, and the mesh a scene needs from its own length scales.

Length scales (units of H): the elastocapillary length s = γ_s/(GH) and the layer
thickness 1 set the tip grading (the smallest element sits below 1e-4·min(s, 1));
the ridge width ℓ ≈ max(1, (s/3)^{1/4}) (γ/γ_s ∨ 1) sets how far the ridge
reaches horizontally, hence the column widths and the domain width W.
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np

from .mesh import Mesh, graded_mesh
from .parameters import RidgeParameters


@dataclasses.dataclass(frozen=True)
class Resolution:
    name: str
    elements_per_arm: int  # base-mesh elements along each arm of a tip ring
    ring_ratio: float  # geometric ratio between successive rings
    column_growth: float  # width ratio of successive columns beyond X = 1
    width_factor: float  # W = width_factor · ℓ
    refinements: int  # red refinements after the base level (≥ 1: error estimate)
    tip_fraction: float = 1e-4  # smallest element at the tip / min(s, 1), final level


PRESETS = {
    "coarse": Resolution("coarse", 2, 2.0, 1.5, 16.0, 1),
    "default": Resolution("default", 2, 2.0, 1.5, 16.0, 2),
    "fine": Resolution("fine", 2, 2.0, 1.5, 16.0, 3),
}
RESOLUTIONS = tuple(PRESETS)


def get_resolution(resolution) -> Resolution:
    if isinstance(resolution, Resolution):
        return resolution
    if resolution not in PRESETS:
        raise ValueError(f"resolution must be one of {RESOLUTIONS}, got {resolution!r}")
    return PRESETS[resolution]


def ridge_width(params: RidgeParameters) -> float:
    """Horizontal extent of the ridge in units of H (thin layers: ~ (s/3)^{1/4})."""
    return max(1.0, (params.s / 3.0) ** 0.25) * max(1.0, params.gamma_ratio)


def scene_mesh(params: RidgeParameters, res: Resolution) -> Mesh:
    """The base (level-0) mesh of a scene."""
    # The final level has elements 2^refinements smaller than the base.
    rho_min = res.tip_fraction * min(params.s, 1.0) * 2.0**res.refinements / math.sqrt(2.0)
    rho_min = min(rho_min, 0.05)
    ell = ridge_width(params)
    W = res.width_factor * ell
    dx = 1.0 - 1.0 / res.ring_ratio  # continue from the last ring's radial spacing
    # Across the ridge (X < 3ℓ) the columns stay as wide as the layer's elements are
    # tall (near-square elements), then grow freely towards the clamped wall.
    cap = 1.0 / res.elements_per_arm
    widths, x = [], 1.0
    while x < W:
        far = x > 3.0 * ell
        dx = dx * res.column_growth if far else min(dx * res.column_growth, cap)
        widths.append(dx)
        x += dx
    return graded_mesh(rho_min, res.ring_ratio, res.elements_per_arm, np.array(widths))
