"""A scene: s = γ_s/(GH), the solid angle θ_S and the substrate's material, as one value.

Every entry point takes a `Scene` or the conveniences that build one (`as_scene`), and
validates there, once, before any compute.
"""

from __future__ import annotations

import dataclasses

from .angles import surface_energy_ratio
from .checks import finite_number
from .materials import Material, NeoHookean, as_material, material_from_dict

# closed interval the solver accepts (the tested range is 1e-3 … 1e4): below it the tip
# rings underflow (degenerate triangles below s ~ 1e-13), above it the mesh needed across
# the ridge grows like s^{3/4} (s = 1e6: ~1e6 triangles at resolution "default")
S_RANGE = (1e-8, 1e5)
THETA_RANGE = (0.0, 180.0)  # open interval, degrees


def check_s(s) -> float:
    """s = γ_s/(GH) as a float in S_RANGE; ValueError naming it otherwise."""
    s = finite_number("s (= γ_s/(GH))", s)
    if not (S_RANGE[0] <= s <= S_RANGE[1]):
        raise ValueError(f"s (= γ_s/(GH)) must lie in [{S_RANGE[0]:g}, {S_RANGE[1]:g}] (tested range 1e-3 … 1e4), "
                         f"got {s}")
    return s


def check_theta(theta_s) -> float:
    """θ_S in degrees as a float in the open interval (0°, 180°)."""
    theta = finite_number("theta_s (degrees)", theta_s)
    if not (THETA_RANGE[0] < theta < THETA_RANGE[1]):
        raise ValueError(f"theta_s must lie in the open interval (0°, 180°), got {theta}°")
    return theta


@dataclasses.dataclass(frozen=True)
class Scene:
    """One static scene: s = γ_s/(GH), θ_S (degrees) and the material.

    Parameters
    ----------
    s : float
        γ_s/(GH), the elastocapillary length over the layer thickness, in [1e-8, 1e5].
    theta_s : float
        Solid opening angle θ_S in degrees, in (0, 180); γ/γ_s = 2 cos(θ_S/2).
    material : Material
        The hyperelastic law (default: Neo-Hookean, isochoric formulation).

    Raises
    ------
    ValueError
        Naming the first parameter out of range.

    Example
    -------
    >>> from softridge.materials import Gent
    >>> Scene(316.0, 120.0, Gent(10.0)).gamma_ratio
    1.0000000000000002
    """

    s: float
    theta_s: float
    material: Material = NeoHookean()

    def __post_init__(self):
        object.__setattr__(self, "s", check_s(self.s))
        object.__setattr__(self, "theta_s", check_theta(self.theta_s))
        if not isinstance(self.material, Material):
            raise ValueError(f"material must be a softridge Material, got {self.material!r}")
        object.__setattr__(self, "material", self.material.checked())

    @property
    def gamma_ratio(self) -> float:
        """γ/γ_s = 2 cos(θ_S/2), eq. (3)."""
        return float(surface_energy_ratio(self.theta_s))

    @property
    def model(self) -> str:
        """The material's name ("neo-hookean", "gent", …)."""
        return self.material.name

    @property
    def I_m(self) -> float | None:
        """Gent's I_m, None for laws without it (a convenience of the sweep axis)."""
        return self.material.parameters.get("I_m")

    def replace(self, **changes) -> "Scene":
        """A copy with some of s, theta_s, material changed (validated)."""
        return dataclasses.replace(self, **changes)

    def to_dict(self) -> dict:
        """JSON-able: s, theta_s, the material's description (and model, I_m for readers)."""
        return {"s": self.s, "theta_s": self.theta_s, "model": self.model, "I_m": self.I_m,
                "material": self.material.to_dict()}

    @classmethod
    def from_dict(cls, spec: dict) -> "Scene":
        """The inverse of `to_dict` (also reads files written before materials had a
        description: model and I_m, with the formulation given separately)."""
        if "material" in spec:
            material = material_from_dict(spec["material"])
        else:
            material = as_material(model=spec.get("model"), I_m=spec.get("I_m"),
                                   formulation=spec.get("formulation", "paper"))
        return cls(spec["s"], spec["theta_s"], material)


def as_scene(s, theta_s=None, material=None, *, model=None, I_m=None, formulation=None) -> Scene:
    """The scene a caller means: a `Scene`, or (s, θ_S) with a material or its conveniences.

    Parameters
    ----------
    s : float or Scene
        s = γ_s/(GH), or a whole scene (then nothing else may be given).
    theta_s : float
        θ_S in degrees.
    material : Material or str, optional
        The law, or its name.
    model, I_m, formulation : optional
        Conveniences that build the material (`softridge.materials.as_material`): a
        given I_m means Gent.

    Returns
    -------
    Scene

    Raises
    ------
    ValueError
        Naming the first parameter out of range or inconsistent.

    Example
    -------
    >>> as_scene(316.0, 120.0, I_m=10.0).model
    'gent'
    """
    if isinstance(s, Scene):
        if any(x is not None for x in (theta_s, material, model, I_m, formulation)):
            raise ValueError("a Scene was given: do not give theta_s, material, model, I_m or formulation as well")
        return s
    if theta_s is None:
        raise ValueError("theta_s (degrees) is required with s")
    s, theta_s = check_s(s), check_theta(theta_s)  # in the order of the signature
    return Scene(s, theta_s, as_material(material, model=model, I_m=I_m, formulation=formulation))


def validate_parameters(s, theta_s, model="neo-hookean", I_m=None) -> Scene:
    """`as_scene` with the positional (s, θ_S, model, I_m) of softridge 0.2."""
    return as_scene(s, theta_s, model=model, I_m=I_m)

