"""Resolution presets, and the mesh a scene needs from its own length scales.

Length scales (units of H): the elastocapillary length s = γ_s/(GH) and the layer
thickness 1 set the tip grading (the smallest element is 1e-4·min(s, 10) at the presets);
the ridge width ℓ ≈ max(1, (s/3)^{1/4}) (γ/γ_s ∨ 1) sets how far the ridge
reaches horizontally, hence the column widths and the domain width W.
"""

from __future__ import annotations

import dataclasses
import math
import numbers
from types import MappingProxyType

import numpy as np

from .checks import is_finite_real
from .mesh import Mesh, graded_mesh
from .scene import Scene


@dataclasses.dataclass(frozen=True)
class Resolution:
    """Mesh sizing of a scene: how finely every length scale is resolved.

    Parameters
    ----------
    name : str
        The preset's name; a solution records it, and the β sampling of the same name
        goes with it (`softridge.dissipation.sampling_for`).
    elements_per_arm : int
        Base-mesh elements along each arm of a tip ring (≥ 1).
    ring_ratio : float
        Geometric ratio between successive rings (> 1).
    column_growth : float
        Width ratio of successive columns beyond X = 1 (> 1).
    width_factor : float
        Domain width W = width_factor · ridge width (> 0).
    refinements : int
        Red refinements after the base level (≥ 1 gives the error estimate).
    tip_fraction : float
        Smallest final tip element / min(s, TIP_GRADING_S_MAX), in (0, 1): the one knob
        that refines the tip of every scene, thin layers included.

    Raises
    ------
    ValueError
        Naming the field out of range (a non-str name, a non-integer count, a growth
        factor ≤ 1, …).

    Example
    -------
    >>> Resolution("dense", 4, 2.0, 1.5, 16.0, 1).refinements
    1
    """

    name: str
    elements_per_arm: int  # base-mesh elements along each arm of a tip ring
    ring_ratio: float  # geometric ratio between successive rings
    column_growth: float  # width ratio of successive columns beyond X = 1
    width_factor: float  # W = width_factor · ℓ
    refinements: int  # red refinements after the base level (≥ 1: error estimate)
    tip_fraction: float = 1e-4  # smallest element at the tip / min(s, TIP_GRADING_S_MAX), final level

    def __post_init__(self):
        if not isinstance(self.name, str):
            raise ValueError(f"name must be a str, got {self.name!r}")
        for name, lo in (("elements_per_arm", 1), ("refinements", 0)):
            v = getattr(self, name)
            if isinstance(v, bool) or not isinstance(v, numbers.Integral) or v < lo:
                raise ValueError(f"{name} must be an integer ≥ {lo}, got {v!r}")
        # (name, lower bound (exclusive), upper bound (exclusive)): growth factors > 1 so that
        # the rings and columns reach their targets, tip_fraction a fraction
        for name, lo, hi in (("ring_ratio", 1.0, math.inf), ("column_growth", 1.0, math.inf),
                             ("width_factor", 0.0, math.inf), ("tip_fraction", 0.0, 1.0)):
            v = getattr(self, name)
            if not (is_finite_real(v) and lo < v < hi):
                raise ValueError(f"{name} must be a finite real number in ({lo:g}, {hi:g}), got {v!r}")


PRESETS = MappingProxyType({
    "coarse": Resolution("coarse", 2, 2.0, 1.5, 16.0, 1),
    "default": Resolution("default", 2, 2.0, 1.5, 16.0, 2),
    "fine": Resolution("fine", 2, 2.0, 1.5, 16.0, 3),
})
RESOLUTIONS = tuple(PRESETS)
TIP_GRADING_S_MAX = 10.0  # layers with a larger s grade their tip as s = 10 does


def get_resolution(resolution) -> Resolution:
    """A `Resolution`, or the preset of that name ("coarse", "default", "fine").

    Parameters
    ----------
    resolution : Resolution or str

    Returns
    -------
    Resolution

    Raises
    ------
    ValueError
        For a name that is not a preset.

    Example
    -------
    >>> get_resolution("fine").refinements
    3
    """
    if isinstance(resolution, Resolution):
        return resolution
    if not (isinstance(resolution, str) and resolution in PRESETS):
        raise ValueError(f"resolution must be one of {RESOLUTIONS}, got {resolution!r}")
    return PRESETS[resolution]


def ridge_width(scene: Scene) -> float:
    """Horizontal extent ℓ of the ridge in units of H: max(1, (s/3)^{1/4}) · max(1, γ/γ_s).

    Thin layers widen with the same s^{1/4} as the ridge height of eq. (5) of the paper
    (lin_ridgeheight).

    Parameters
    ----------
    scene : Scene

    Returns
    -------
    float

    Example
    -------
    >>> from softridge.scene import Scene
    >>> round(ridge_width(Scene(300.0, 150.0)), 12)
    3.162277660168
    """
    return max(1.0, (scene.s / 3.0) ** 0.25) * max(1.0, scene.gamma_ratio)


def tip_element_size(scene: Scene, res: Resolution) -> float:
    """Smallest element at the contact line on the final level, in units of H.

    The tip region is self-similar below the elastocapillary length γ_s/G = s H, so
    the grading reaches tip_fraction·s. Thinner layers (s > TIP_GRADING_S_MAX) stop at
    tip_fraction·TIP_GRADING_S_MAX H: there the tip lies far below the elastocapillary
    length, finer tip rings barely change h_r, and they make the surface-tension-dominated
    tip elements (s/h ≫ 1) stiff for Newton. β at n → 1 does see them (CHANGELOG): a
    smaller tip_fraction refines the tip of every scene alike.

    Parameters
    ----------
    scene : Scene
    res : Resolution

    Returns
    -------
    float
        res.tip_fraction · min(s, TIP_GRADING_S_MAX).

    Example
    -------
    >>> from softridge.scene import Scene
    >>> tip_element_size(Scene(1.0, 120.0), PRESETS["default"])
    0.0001
    >>> tip_element_size(Scene(100.0, 120.0), PRESETS["default"])
    0.001
    """
    return res.tip_fraction * min(scene.s, TIP_GRADING_S_MAX)


def elements_across(scene: Scene, res: Resolution) -> int:
    """Elements across the layer thickness in the base mesh.

    elements_per_arm · max(1, (s/100)^{1/4}), rounded up: thin layers shear strongly
    (the ridge's volume is drawn in sideways, u_X ≫ H at large s), which needs more of
    them.

    Parameters
    ----------
    scene : Scene
    res : Resolution

    Returns
    -------
    int

    Example
    -------
    >>> from softridge.scene import Scene
    >>> [elements_across(Scene(s, 120.0), PRESETS["default"]) for s in (1.0, 1e4)]
    [2, 7]
    """
    return math.ceil(res.elements_per_arm * max(1.0, (scene.s / 100.0) ** 0.25))


def mesh_key(scene: Scene, res: Resolution) -> tuple:
    """Everything `scene_mesh` depends on: two scenes with equal keys get the same mesh.

    So one can be warm-started from the other without changing the discretisation
    (`softridge.ridge.solution_for`).

    Parameters
    ----------
    scene : Scene
    res : Resolution

    Returns
    -------
    tuple
        (res, tip element size, elements across, ridge width).

    Example
    -------
    >>> from softridge.scene import Scene
    >>> mesh_key(Scene(1.0, 150.0), PRESETS["default"]) == mesh_key(Scene(1.0, 170.0), PRESETS["default"])
    True
    """
    return (res, tip_element_size(scene, res), elements_across(scene, res), ridge_width(scene))


def scene_mesh(scene: Scene, res: Resolution) -> Mesh:
    """The base (level-0) mesh of a scene, sized by its length scales.

    The innermost ring is sized so that ``res.refinements`` red refinements bring the
    tip element to `tip_element_size` (the ring at most 0.05 H); the columns beyond X = 1
    stay near-square across the ridge (X < 3ℓ) and then grow by ``res.column_growth``
    up to the wall W = width_factor · ℓ.

    Parameters
    ----------
    scene : Scene
    res : Resolution

    Returns
    -------
    Mesh

    Example
    -------
    >>> from softridge.scene import Scene
    >>> scene_mesh(Scene(1.0, 150.0), PRESETS["coarse"]).width > 16.0
    True
    """
    # The final level has elements 2^refinements smaller than the base.
    rho_min = tip_element_size(scene, res) * 2.0**res.refinements / math.sqrt(2.0)
    rho_min = min(rho_min, 0.05)
    ell = ridge_width(scene)
    W = res.width_factor * ell
    dx = 1.0 - 1.0 / res.ring_ratio  # continue from the last ring's radial spacing
    M = elements_across(scene, res)
    # Across the ridge (X < 3ℓ) the columns stay as wide as the layer's elements are
    # tall (near-square elements), then grow freely towards the clamped wall.
    cap = 1.0 / M
    widths, x = [], 1.0
    while x < W:
        far = x > 3.0 * ell
        dx = dx * res.column_growth if far else min(dx * res.column_growth, cap)
        widths.append(dx)
        x += dx
    return graded_mesh(rho_min, res.ring_ratio, M, np.array(widths))
