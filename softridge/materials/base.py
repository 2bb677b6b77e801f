"""What every hyperelastic law shares: the strain measure, the multiplier, admissibility.

A law is a frozen dataclass pytree: its parameters (e.g. Gent's I_m) are data fields,
so `jax.grad` differentiates the energy in them; ``formulation`` is a static field.
A law only defines its strain energy W(I) in units of G as a function of the
plane-strain invariant I = tr(F·Fᵀ) − 2, and optionally a bound on I. This base
adds the incompressibility multiplier −p (det F − 1) of eqs. (2) and (10) of the paper
(W_Neo_Hookean, W_Gent) in one of two discrete formulations, identical in the continuum
where det F = 1:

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
    """I = tr(F·Fᵀ) − 2, the plane-strain first invariant, zero at rest."""
    return jnp.sum(F * F) - 2.0


def isochoric_invariant(F: jax.Array) -> jax.Array:
    """Ī = tr(F·Fᵀ)/det F − 2: the first invariant of F/√det F (plane strain)."""
    return jnp.sum(F * F) / jnp.linalg.det(F) - 2.0


def static_field(default):
    """A dataclass field that is pytree metadata (not differentiated, part of the treedef)."""
    return dataclasses.field(default=default, metadata={"static": True})


def check_parameter(law: str, name: str, value, lo: float, hi: float = math.inf, lo_closed: bool = False) -> float:
    """``value`` as a float in the interval (lo, hi) — [lo, hi) with ``lo_closed`` —;
    ValueError naming the law and parameter.

    Traced values (inside `jax.grad` of a material parameter) pass unchecked.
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
    """

    name: str = ""
    formulation: str = "isochoric"
    bounds_strain: bool = False  # the law has a strain_bound
    # interval (lo, hi[, lo_closed]) of each parameter (data field), checked by `checked`
    ranges: Mapping = MappingProxyType({})

    # ---- what a law defines
    def strain_energy(self, I: jax.Array) -> jax.Array:  # pragma: no cover - abstract
        raise NotImplementedError

    def strain_bound(self, I: jax.Array) -> jax.Array:
        """Positive while the invariant is admissible (laws without a bound: 1)."""
        return jnp.ones_like(I)

    # ---- validation (not in __init__: JAX rebuilds pytrees with placeholder leaves)
    def checked(self) -> "Material":
        """This material with its parameters checked against ``ranges`` and made floats.

        Raises
        ------
        ValueError
            Naming the law and the parameter out of range, or an unknown formulation.
        """
        if not (isinstance(self.formulation, str) and self.formulation in FORMULATIONS):
            raise ValueError(f"{self.name}: formulation must be one of {FORMULATIONS}, got {self.formulation!r}")
        values = {k: check_parameter(self.name, k, v, *self.ranges.get(k, (-math.inf, math.inf)))
                  for k, v in self.parameters.items()}
        return dataclasses.replace(self, **values) if values else self

    # ---- shared
    @property
    def isochoric(self) -> bool:
        return self.formulation == "isochoric"

    @property
    def parameters(self) -> dict:
        """The law's parameters by name (its data fields), e.g. ``{"I_m": 10.0}``."""
        return {f.name: getattr(self, f.name) for f in dataclasses.fields(self) if not f.metadata.get("static")}

    def to_dict(self) -> dict:
        """JSON-able description: name, formulation, parameters (floats)."""
        return {"name": self.name, "formulation": self.formulation} | {
            k: float(v) for k, v in self.parameters.items()}

    def invariant(self, F: jax.Array) -> jax.Array:
        """The strain measure the law sees: Ī (isochoric) or I (paper)."""
        return isochoric_invariant(F) if self.isochoric else strain_invariant(F)

    @property
    def rest_pressure(self) -> float:
        """The multiplier that makes the undeformed state stress-free (units of G)."""
        return 0.0 if self.isochoric else 1.0

    @property
    def checks_admissibility(self) -> bool:
        """Whether a state can be inadmissible (det F ≤ 0 for the isochoric form, a strain bound)."""
        return self.isochoric or self.bounds_strain

    def energy_density(self, F: jax.Array, p: jax.Array) -> jax.Array:
        """W(F) − p (det F − 1) in units of G; +inf outside the admissible set.

        The solver never accepts such a state (see `strain_margin`); the `where` keeps
        gradients finite for the trial states it is about to reject.
        """
        J = jnp.linalg.det(F)
        I = self.invariant(F)
        ok = jnp.ones((), bool)
        if self.bounds_strain:
            ok = self.strain_bound(I) > 0.0
        if self.isochoric:
            ok = ok & (J > 0.0)
        W = jnp.where(ok, self.strain_energy(jnp.where(ok, I, 0.0)), jnp.inf)
        return W - p * (J - 1.0)

    def strain_margin(self, F: jax.Array) -> jax.Array:
        """Positive while the state is admissible: the strain bound and, for the
        isochoric form, det F."""
        if self.bounds_strain:
            margin = self.strain_bound(self.invariant(F))
            return jnp.minimum(margin, jnp.linalg.det(F)) if self.isochoric else margin
        return jnp.linalg.det(F) if self.isochoric else jnp.ones(F.shape[:-2])
