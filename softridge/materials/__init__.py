"""Hyperelastic laws of the substrate, one per module, and the registry of their names.

Adding a law is one module here (a frozen dataclass pytree deriving from `Material`)
and one line in :data:`MATERIALS`; nothing else in softridge branches on the law.
"""

from __future__ import annotations

import dataclasses
from types import MappingProxyType

from .base import FORMULATIONS, Material, isochoric_invariant, strain_invariant
from .gent import Gent
from .neo_hookean import NeoHookean
from .shifted import VolumeShifted
from .yeoh import Yeoh

MATERIALS = MappingProxyType({cls.name: cls for cls in (NeoHookean, Gent, Yeoh)})
MODELS = tuple(MATERIALS)

__all__ = ["FORMULATIONS", "MATERIALS", "MODELS", "Gent", "Material", "NeoHookean", "VolumeShifted", "Yeoh",
           "as_material", "isochoric_invariant", "material_from_dict", "strain_invariant"]


def _required(cls) -> list[str]:
    return [f.name for f in dataclasses.fields(cls)
            if not f.metadata.get("static") and f.default is dataclasses.MISSING
            and f.default_factory is dataclasses.MISSING]


def as_material(material=None, *, model=None, I_m=None, formulation=None) -> Material:
    """The material a caller means, from a `Material` or the conveniences.

    Parameters
    ----------
    material : Material or str, optional
        A material value, or a law's name (as ``model``).
    model : str, optional
        A name from :data:`MODELS`. Default: ``"gent"`` when ``I_m`` is given, else
        ``"neo-hookean"``.
    I_m : float, optional
        Gent's bound of the invariant (only for laws that have this parameter).
    formulation : {"isochoric", "paper"}, optional
        The discrete strain measure (default: the law's default, ``"isochoric"``).

    Returns
    -------
    Material

    Raises
    ------
    ValueError
        For an unknown name, a parameter the law does not have or lacks, or a value out
        of range; also when a `Material` is given together with ``model``/``I_m``.

    Example
    -------
    >>> as_material(I_m=10.0)
    Gent(I_m=10.0, formulation='isochoric')
    """
    for name, value in (("model", model), ("formulation", formulation)):
        if value is not None and not isinstance(value, str):
            raise ValueError(f"{name} must be a string, got {value!r}")
    if isinstance(material, Material):
        if model is not None or I_m is not None:
            raise ValueError(f"material is already {material!r}: do not give model or I_m as well")
        if formulation is not None and formulation != material.formulation:
            material = dataclasses.replace(material, formulation=formulation)
        return material.checked()
    if material is not None:
        if not isinstance(material, str):
            raise ValueError(f"material must be a softridge Material or one of {MODELS}, got {material!r}")
        if model is not None and model != material:
            raise ValueError(f"material={material!r} and model={model!r} disagree")
        model = material
    if model is None:
        model = "gent" if I_m is not None else "neo-hookean"
    if not (isinstance(model, str) and model in MATERIALS):
        raise ValueError(f"model must be one of {MODELS}, got {model!r}")
    cls = MATERIALS[model]
    names = {f.name for f in dataclasses.fields(cls) if not f.metadata.get("static")}
    params = {}
    if I_m is not None:
        if "I_m" not in names:
            raise ValueError(f"I_m applies only to model='gent'; leave it None for {model!r}")
        params["I_m"] = I_m
    missing = [k for k in _required(cls) if k not in params]
    if missing:
        raise ValueError(f"model {model!r} needs {', '.join(missing)}")
    if formulation is not None:
        params["formulation"] = formulation
    return cls(**params).checked()


def material_from_dict(spec: dict) -> Material:
    """The inverse of `Material.to_dict` (files and caches).

    Raises
    ------
    ValueError
        When the name is unknown or the parameters do not fit the law.
    """
    spec = dict(spec)
    name = spec.pop("name", None)
    if name not in MATERIALS:
        raise ValueError(f"unknown material {name!r}; known: {MODELS}")
    try:
        return MATERIALS[name](**spec).checked()
    except TypeError as err:
        raise ValueError(f"material {name!r}: {err}") from None
