"""What every hyperelastic law shares: the strain measure, the multiplier, admissibility.

A law is a frozen dataclass pytree: its parameters (e.g. Gent's I_m) are data fields,
so `jax.grad` differentiates the energy in them; ``formulation`` is a static field.
A law only defines its strain energy W(I) in units of G as a function of the
plane-strain invariant I = tr(F·Fᵀ) − 2, and optionally a bound on I. This base
adds the incompressibility multiplier −p (det F − 1) of eqs. (2) (W_Neo_Hookean) and
(36) (W_Gent) of the paper in one of two discrete formulations, identical in the
continuum where det F = 1:

* ``"isochoric"`` (default): W sees Ī = tr(F·Fᵀ)/det F − 2, the invariant of the
  volume-preserving part F/√det F. Taylor–Hood enforces det F = 1 only weakly; with Ī a
  lost volume earns nothing, so the weak constraint holds on strongly sheared thin
  layers. The stress-free multiplier is p = 0. Requires det F > 0.
* ``"paper"``: W sees I as printed. The undeformed state is stress-free for p = G.
"""

from __future__ import annotations

import dataclasses
import math
import numbers
from collections.abc import Mapping
from types import MappingProxyType

import jax
import jax.numpy as jnp

FORMULATIONS = ("isochoric", "paper")


def strain_invariant(F: jax.Array) -> jax.Array:
    """I = tr(F·Fᵀ) − 2, the plane-strain first invariant, zero at rest.

    Parameters
    ----------
    F : array (2, 2)
        Deformation gradient ∂x/∂X.

    Returns
    -------
    jax.Array
        A scalar.

    Example
    -------
    >>> import jax.numpy as jnp
    >>> float(strain_invariant(jnp.diag(jnp.array([2.0, 0.5]))))
    2.25
    """
    return jnp.sum(F * F) - 2.0


def isochoric_invariant(F: jax.Array, volume_shift=0.0) -> jax.Array:
    """Ī = tr(F·Fᵀ)/det F − 2: the first invariant of the volume-preserving part F/√det F.

    Equal to `strain_invariant` where det F = 1; a uniform dilation gives Ī = 0. With a
    ``volume_shift`` δ (`softridge.materials.VolumeShifted`), tr(F·Fᵀ)(1 + δ)/(det F + δ) − 2:
    the same where det F = 1, and defined down to det F = −δ.

    Parameters
    ----------
    F : array (2, 2)
        Deformation gradient ∂x/∂X, det F > −δ.
    volume_shift : float or jax.Array
        δ ≥ 0 (default 0: the invariant itself).

    Returns
    -------
    jax.Array
        A scalar.

    Example
    -------
    >>> import jax.numpy as jnp
    >>> float(isochoric_invariant(2.0 * jnp.eye(2)))
    0.0
    """
    if isinstance(volume_shift, float) and volume_shift == 0.0:  # the laws themselves: no shift traced
        return jnp.sum(F * F) / jnp.linalg.det(F) - 2.0
    return jnp.sum(F * F) * (1.0 + volume_shift) / (jnp.linalg.det(F) + volume_shift) - 2.0


def static_field(default):
    """A dataclass field that is pytree metadata (not differentiated, part of the treedef).

    Parameters
    ----------
    default : object
        The field's default value.

    Returns
    -------
    dataclasses.Field
        Marked ``metadata={"static": True}``, which `Material.parameters` leaves out.
    """
    return dataclasses.field(default=default, metadata={"static": True})


def check_parameter(law: str, name: str, value, lo: float, hi: float = math.inf, lo_closed: bool = False) -> float:
    """``value`` as a float in the interval (lo, hi), or [lo, hi) with ``lo_closed``.

    Traced values (inside `jax.grad` of a material parameter) pass unchecked and are
    returned as they are.

    Parameters
    ----------
    law : str
        The law's name, for the message.
    name : str
        The parameter's name, for the message.
    value : float
        A real number or a 0-d numpy/JAX array of one.
    lo, hi : float
        The interval's ends (``hi`` is always excluded).
    lo_closed : bool
        Whether ``lo`` itself is allowed.

    Returns
    -------
    float

    Raises
    ------
    ValueError
        Naming the law and the parameter when ``value`` is not a finite real number in
        the interval.

    Example
    -------
    >>> check_parameter("gent", "I_m", 10, 0.0)
    10.0
    """
    if isinstance(value, jax.core.Tracer):
        return value
    if isinstance(value, bool) or not isinstance(value, numbers.Real):
        try:  # 0-d numpy / jax arrays
            import numpy as np

            arr = np.asarray(value)
            if arr.ndim != 0 or arr.dtype.kind not in "iuf":
                raise TypeError
            value = float(arr)
        except (TypeError, ValueError):
            raise ValueError(f"{law}: {name} must be a real number, got {value!r}") from None
    try:
        x = float(value)
    except OverflowError:  # an integer beyond the float range
        raise ValueError(f"{law}: {name} must be a finite number, got {value!r}") from None
    if not (math.isfinite(x) and (lo <= x if lo_closed else lo < x) and x < hi):
        interval = ("[" if lo_closed else "(") + f"{lo:g}, " + (f"{hi:g})" if math.isfinite(hi) else "∞)")
        raise ValueError(f"{law}: {name} must be a finite number in {interval}, got {value!r}")
    return x


class Material:
    """Base of the hyperelastic laws (subclasses are frozen dataclass pytrees).

    Subclasses define ``name`` (the string used by the CLI and the data files),
    ``strain_energy(I)`` (W/G as a function of the invariant, zero at I = 0 with
    dW/dI = ½ there, so that G is the shear modulus) and, when the law bounds the
    strain, ``strain_bound(I)`` (positive while admissible), and the ``ranges`` of its
    parameters. Construction does not validate (JAX rebuilds pytrees with placeholder
    leaves); `checked` does, at the boundary (`as_material`, `Scene`).

    Example
    -------
    >>> from softridge.materials import NeoHookean
    >>> NeoHookean().to_dict()
    {'name': 'neo-hookean', 'formulation': 'isochoric'}
    """

    name: str = ""
    formulation: str = "isochoric"
    bounds_strain: bool = False  # the law has a strain_bound
    # δ of `VolumeShifted`: the isochoric invariant and its admissibility see det F + δ
    volume_shift = 0.0
    # interval (lo, hi[, lo_closed]) of each parameter (data field), checked by `checked`
    ranges: Mapping = MappingProxyType({})

    # ---- what a law defines
    def strain_energy(self, I: jax.Array) -> jax.Array:  # pragma: no cover - abstract
        """W/G as a function of the invariant I; defined by each law.

        Parameters
        ----------
        I : jax.Array
            The invariant the law sees (see `invariant`).

        Returns
        -------
        jax.Array
            Zero at I = 0, with dW/dI = ½ there.

        Raises
        ------
        NotImplementedError
            On the base class.
        """
        raise NotImplementedError

    def strain_bound(self, I: jax.Array) -> jax.Array:
        """Positive while the invariant is admissible (laws without a bound: 1).

        Parameters
        ----------
        I : jax.Array

        Returns
        -------
        jax.Array
            Of the shape of ``I``.
        """
        return jnp.ones_like(I)

    # ---- validation (not in __init__: JAX rebuilds pytrees with placeholder leaves)
    def checked(self) -> "Material":
        """This material with its parameters checked against ``ranges`` and made floats.

        Returns
        -------
        Material
            A copy (or ``self`` for a law without parameters).

        Raises
        ------
        ValueError
            Naming the law and the parameter out of range, or an unknown formulation.

        Example
        -------
        >>> from softridge.materials import Gent
        >>> Gent(10).checked()
        Gent(I_m=10.0, formulation='isochoric')
        >>> Gent(-1.0).checked()
        Traceback (most recent call last):
        ...
        ValueError: gent: I_m must be a finite number in (0, ∞), got -1.0
        """
        if not (isinstance(self.formulation, str) and self.formulation in FORMULATIONS):
            raise ValueError(f"{self.name}: formulation must be one of {FORMULATIONS}, got {self.formulation!r}")
        values = {k: check_parameter(self.name, k, v, *self.ranges.get(k, (-math.inf, math.inf)))
                  for k, v in self.parameters.items()}
        return dataclasses.replace(self, **values) if values else self

    # ---- shared
    @property
    def isochoric(self) -> bool:
        """Whether the law sees the isochoric invariant Ī (else the printed I)."""
        return self.formulation == "isochoric"

    @property
    def parameters(self) -> dict:
        """The law's parameters by name (its data fields), e.g. ``{"I_m": 10.0}``.

        Returns
        -------
        dict
            Empty for Neo-Hookean.

        Example
        -------
        >>> from softridge.materials import Gent
        >>> Gent(10.0).parameters
        {'I_m': 10.0}
        """
        return {f.name: getattr(self, f.name) for f in dataclasses.fields(self) if not f.metadata.get("static")}

    def to_dict(self) -> dict:
        """A JSON-able description: name, formulation, parameters (floats).

        Returns
        -------
        dict
            What `softridge.materials.material_from_dict` reads back.
        """
        return {"name": self.name, "formulation": self.formulation} | {
            k: float(v) for k, v in self.parameters.items()}

    def invariant(self, F: jax.Array) -> jax.Array:
        """The strain measure the law sees: Ī (isochoric) or I (paper).

        Parameters
        ----------
        F : array (2, 2)
            Deformation gradient.

        Returns
        -------
        jax.Array

        Example
        -------
        >>> import jax.numpy as jnp
        >>> from softridge.materials import NeoHookean
        >>> F = jnp.diag(jnp.array([2.0, 1.0]))  # det F = 2
        >>> float(NeoHookean().invariant(F)), float(NeoHookean(formulation="paper").invariant(F))
        (0.5, 3.0)
        """
        return isochoric_invariant(F, self.volume_shift) if self.isochoric else strain_invariant(F)

    @property
    def rest_pressure(self) -> float:
        """The multiplier p that makes the undeformed state stress-free, in units of G.

        0 for the isochoric formulation, 1 (p = G) for the paper's.
        """
        return 0.0 if self.isochoric else 1.0

    @property
    def checks_admissibility(self) -> bool:
        """Whether a state can be inadmissible (det F ≤ 0 for the isochoric form, a strain bound).

        When False the solver skips the admissibility check of trial states.
        """
        return self.isochoric or self.bounds_strain

    def energy_density(self, F: jax.Array, p: jax.Array) -> jax.Array:
        """The energy density W(F) − p (det F − 1) in units of G; +inf outside the admissible set.

        The solver never accepts such a state (see `strain_margin`); the `where` keeps
        gradients finite for the trial states it is about to reject.

        Parameters
        ----------
        F : array (2, 2)
            Deformation gradient.
        p : array ()
            The incompressibility multiplier, units of G.

        Returns
        -------
        jax.Array
            A scalar.

        Example
        -------
        >>> import jax.numpy as jnp
        >>> from softridge.materials import NeoHookean
        >>> float(NeoHookean().energy_density(jnp.eye(2), 0.0))
        0.0
        """
        J = jnp.linalg.det(F)
        I = self.invariant(F)
        ok = jnp.ones((), bool)
        if self.bounds_strain:
            ok = self.strain_bound(I) > 0.0
        if self.isochoric:
            ok = ok & (J + self.volume_shift > 0.0)
        W = jnp.where(ok, self.strain_energy(jnp.where(ok, I, 0.0)), jnp.inf)
        return W - p * (J - 1.0)

    def strain_margin(self, F: jax.Array) -> jax.Array:
        """A margin that is positive while the state is admissible.

        The strain bound and, for the isochoric form, det F (their minimum when both
        apply).

        Parameters
        ----------
        F : array (..., 2, 2)
            Deformation gradients.

        Returns
        -------
        jax.Array
            Of shape ``F.shape[:-2]`` (ones for a law that cannot be inadmissible).
        """
        volume = jnp.linalg.det(F) + self.volume_shift
        if self.bounds_strain:
            margin = self.strain_bound(self.invariant(F))
            return jnp.minimum(margin, volume) if self.isochoric else margin
        return volume if self.isochoric else jnp.ones(F.shape[:-2])
