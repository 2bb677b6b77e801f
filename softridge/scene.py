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
# rings, sized on s, underflow into degenerate triangles; above it the mesh needed across
# the ridge grows like s^{3/4}
S_RANGE = (1e-8, 1e5)
THETA_RANGE = (0.0, 180.0)  # open interval, degrees


def check_s(s) -> float:
    """s = γ_s/(GH) as a float in the closed interval S_RANGE = [1e-8, 1e5].

    Parameters
    ----------
    s : float
        The elastocapillary length γ_s/G over the layer thickness H.

    Returns
    -------
    float

    Raises
    ------
    ValueError
        Naming s when it is not a finite real number in S_RANGE.

    Example
    -------
    >>> check_s(10)
    10.0
    """
    s = finite_number("s (= γ_s/(GH))", s)
    if not (S_RANGE[0] <= s <= S_RANGE[1]):
        raise ValueError(f"s (= γ_s/(GH)) must lie in [{S_RANGE[0]:g}, {S_RANGE[1]:g}] (tested range 1e-3 … 1e4), "
                         f"got {s}")
    return s


def check_theta(theta_s) -> float:
    """θ_S in degrees as a float in the open interval (0°, 180°).

    Parameters
    ----------
    theta_s : float
        The solid opening angle in degrees.

    Returns
    -------
    float

    Raises
    ------
    ValueError
        Naming theta_s when it is not a finite real number in (0°, 180°).

    Example
    -------
    >>> check_theta(90)
    90.0
    """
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
        The hyperelastic law (default: Neo-Hookean, isochoric formulation); its
        parameters are checked (`Material.checked`).

    Raises
    ------
    ValueError
        Naming the first parameter out of range, or when ``material`` is not a
        softridge `Material`.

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
        """γ/γ_s = 2 cos(θ_S/2), eq. (4) of the paper (theta_s).

        Example
        -------
        >>> round(Scene(1.0, 90.0).gamma_ratio, 12)
        1.414213562373
        """
        return float(surface_energy_ratio(self.theta_s))

    @property
    def model(self) -> str:
        """The material's name ("neo-hookean", "gent", …).

        Example
        -------
        >>> Scene(1.0, 120.0).model
        'neo-hookean'
        """
        return self.material.name

    @property
    def I_m(self) -> float | None:
        """Gent's I_m, None for laws without it (a convenience of the sweep axis).

        Example
        -------
        >>> Scene(1.0, 120.0).I_m is None
        True
        """
        return self.material.parameters.get("I_m")

    def replace(self, **changes) -> "Scene":
        """A copy with some of s, theta_s, material changed, validated like a new scene.

        Parameters
        ----------
        **changes
            New values of ``s``, ``theta_s`` or ``material``.

        Returns
        -------
        Scene

        Raises
        ------
        ValueError
            Naming the first new value out of range.
        TypeError
            For a keyword that is not a field.

        Example
        -------
        >>> Scene(1.0, 120.0).replace(s=2.0).s
        2.0
        """
        return dataclasses.replace(self, **changes)

    def to_dict(self) -> dict:
        """A JSON-able description: s, theta_s, the material's (and model, I_m for readers).

        Returns
        -------
        dict

        Example
        -------
        >>> Scene(1.0, 120.0).to_dict()["material"]
        {'name': 'neo-hookean', 'formulation': 'isochoric'}
        """
        return {"s": self.s, "theta_s": self.theta_s, "model": self.model, "I_m": self.I_m,
                "material": self.material.to_dict()}

    @classmethod
    def from_dict(cls, spec: dict) -> "Scene":
        """The inverse of `to_dict`.

        Also reads descriptions written before materials had their own: ``model`` and
        ``I_m``, with ``formulation`` beside them (default "paper", the formulation of
        those files).

        Parameters
        ----------
        spec : dict
            Needs ``s`` and ``theta_s``, and ``material`` or ``model``.

        Returns
        -------
        Scene

        Raises
        ------
        ValueError
            For values out of range or an unknown material.
        KeyError
            When ``s`` or ``theta_s`` is missing.

        Example
        -------
        >>> scene = Scene(1.0, 120.0)
        >>> Scene.from_dict(scene.to_dict()) == scene
        True
        >>> Scene.from_dict({"s": 1.0, "theta_s": 120.0, "model": "gent", "I_m": 10.0}).material
        Gent(I_m=10.0, formulation='paper')
        """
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
        Naming the first parameter out of range or inconsistent: theta_s missing, or
        given together with a `Scene`.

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
    """`as_scene` with the positional (s, θ_S, model, I_m) of softridge 0.2.

    Parameters
    ----------
    s : float
        γ_s/(GH).
    theta_s : float
        θ_S in degrees.
    model : str
        The law's name.
    I_m : float, optional
        Gent's I_m.

    Returns
    -------
    Scene

    Raises
    ------
    ValueError
        As `as_scene`.

    Example
    -------
    >>> validate_parameters(1.0, 120.0, "gent", 10.0).model
    'gent'
    """
    return as_scene(s, theta_s, model=model, I_m=I_m)

