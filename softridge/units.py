"""Dimensional quantities ↔ the two numbers of a scene, in one tested place.

The library solves in the dimensionless numbers of eq. (definitionbeta):

* s = γ_s/(G H) — :func:`surface_number` (and its inverse :func:`thickness`);
* θ_S = 2 arccos(γ/(2γ_s)) in degrees, valid for 0 < γ < 2γ_s — :func:`theta_from_gamma`,
  :func:`gamma_from_theta`;
* U* = γ_s/(G λ) — :func:`characteristic_speed`;
* D = β γ U (U/U*)^n, the power dissipated per unit contact-line length [W/m] —
  :func:`dissipated_power`; F = D/U = β γ (U/U*)^n [N/m] — :func:`dissipative_force`.

Symbols and SI units: G shear modulus [Pa], γ_s solid surface energy [N/m], γ liquid
surface tension [N/m], H layer thickness [m], λ (``relaxation_time``) [s], U contact-line
speed [m/s], θ_S [degrees]; β and n are dimensionless.

Every input is a plain number in those SI units (floats or numpy arrays, except in
:class:`Experiment`, which holds scalars) **or** a pint quantity, detected by duck
typing (it has ``.to`` and ``.magnitude``) and converted with pint. Inputs are validated
before any compute: a non-finite value, a non-positive G, γ_s, H, U or λ, γ outside
(0, 2γ_s), θ_S outside (0°, 180°) or a quantity of the wrong dimension raise
``ValueError`` naming the parameter and its allowed range or unit.

:class:`Experiment` bundles one measurement; :func:`force_at` gives the dissipated power
and force of one experiment in one call (it runs :func:`softridge.beta.beta`).

For text (CSV headers, metadata) :func:`parse_quantity_string` reads "<number> <unit>"
with pint's application registry (:func:`pint.get_application_registry`);
:func:`parse_length` and :func:`from_si` convert the thickness-column units of
:data:`UNITS`. pint is imported only inside the functions that need it, so importing
this module does not import pint.
"""

from __future__ import annotations

import dataclasses
import decimal
import math
import re
from types import MappingProxyType

import numpy as np

from .angles import solid_angle, surface_energy_ratio
from .checks import N_RANGE, check_shapes

__all__ = [
    "UNITS",
    "Experiment",
    "characteristic_speed",
    "dissipated_power",
    "dissipative_force",
    "from_si",
    "gamma_from_theta",
    "parse_length",
    "parse_quantity_string",
    "surface_number",
    "theta_from_gamma",
    "thickness",
]

# The thickness-column units of the data file format (softridge.data): factor to metres.
UNITS = MappingProxyType({
    "length": MappingProxyType({"m": 1.0, "mm": 1e-3, "um": 1e-6, "µm": 1e-6, "μm": 1e-6, "nm": 1e-9}),  # µ, μ
})

# kind accepted by parse_quantity_string: (SI unit of the result, units to suggest)
_KINDS = MappingProxyType({
    "pressure": ("Pa", "Pa, kPa, MPa"),
    "surface energy": ("N/m", "N/m, mN/m, J/m^2, mJ/m^2"),
    "time": ("s", "s, ms"),
    "speed": ("m/s", "m/s, mm/s, um/s"),
    "length": ("m", "m, mm, um, nm"),
    "angle": ("deg", "deg, °, rad"),
})

# (pint unit string, description) of each named parameter
_PARAM = MappingProxyType({
    "G": ("Pa", "shear modulus"),
    "gamma_s": ("N/m", "solid surface energy"),
    "gamma": ("N/m", "liquid surface tension"),
    "H": ("m", "layer thickness"),
    "U": ("m/s", "contact-line speed"),
    "U_star": ("m/s", "characteristic speed"),
    "relaxation_time": ("s", "relaxation time"),
    "theta_s": ("degree", "solid angle"),
    "s": ("dimensionless", "surface number γ_s/(GH)"),
    "beta": ("dimensionless", "dissipation factor"),
    "n": ("dimensionless", "Chasset–Thirion exponent"),
})


# --------------------------------------------------------------------------- input conversion


def _is_quantity(value) -> bool:
    return hasattr(value, "to") and hasattr(value, "magnitude")


def _is_complex(value) -> bool:
    """(like parameters.is_complex; that module imports JAX, which units must not)"""
    try:
        return np.iscomplexobj(value)
    except (TypeError, ValueError):  # e.g. a ragged sequence: the conversion that follows names it
        return False


def magnitude(name: str, value):
    """``value`` in the SI unit of parameter ``name`` as float (0-d) or float ndarray."""
    unit, desc = _PARAM[name]
    what, expected = f"{name} ({desc})", f"a real number (in {unit})"
    if _is_quantity(value):
        import pint  # a quantity was given, so pint is there

        try:
            factor = (1.0 * value.units).to(unit).magnitude
        except (pint.PintError, AttributeError, TypeError) as exc:  # wrong dimension, undefined unit, not pint's
            raise ValueError(f"{what} must be convertible to {unit}, got a quantity in "
                             f"{getattr(value, 'units', '?')} ({getattr(value, 'dimensionality', '?')})") from exc
        scaled = _scale(_finite_real(value.magnitude, what, expected), factor)
        if not np.all(np.isfinite(scaled)):
            raise ValueError(f"{what} must be finite, got {value!r} = {_fmt(scaled)} {unit}")
        value = scaled
    arr = _finite_real(value, what, expected)
    return float(arr) if arr.ndim == 0 else arr


def _scale(x, factor: float):
    """``x`` × ``factor``, correctly rounded when ``factor`` or 1/``factor`` is an integer
    (the k, M, m, µ, n prefixes): x/1000 rather than x × 0.001, so 36 mN/m gives 0.036."""
    with np.errstate(all="ignore"):  # an overflow is reported by the caller
        for f, op in ((factor, np.multiply), (1.0 / factor if factor else math.inf, np.divide)):
            if 1.0 <= f < 2.0**53 and abs(f - round(f)) <= 1e-12 * f:
                return op(x, float(round(f)))
        return np.multiply(x, factor)


def _finite_real(value, what: str, expected: str) -> np.ndarray:
    """``value`` as a float ndarray; ValueError naming ``what`` unless real and finite."""
    if _is_complex(value):  # np.asarray(…, float) would drop the imaginary part
        raise ValueError(f"{what} must be {expected}, got {value!r}")
    try:
        arr = np.asarray(value, dtype=float)
    except (TypeError, ValueError, OverflowError):
        raise ValueError(f"{what} must be {expected}, got {value!r}") from None
    if not np.all(np.isfinite(arr)):
        raise ValueError(f"{what} must be finite, got {value!r}")
    return arr


def positive(name: str, value):
    x = magnitude(name, value)
    if not np.all(np.asarray(x) > 0.0):
        unit, desc = _PARAM[name]
        raise ValueError(f"{name} ({desc}) must be > 0 {unit} (allowed range (0, inf)), got {value!r}")
    return x


def solid_angle_degrees(value):
    x = magnitude("theta_s", value)
    if not np.all((np.asarray(x) > 0.0) & (np.asarray(x) < 180.0)):
        raise ValueError(f"theta_s (solid angle) must lie in the open interval (0, 180) degrees, got {value!r}")
    return x


def _gamma(value, gamma_s):
    """γ checked against 0 < γ < 2γ_s (γ_s already converted)."""
    x = magnitude("gamma", value)
    check_shapes(gamma=x, gamma_s=gamma_s)
    with np.errstate(over="ignore"):  # 2 gamma_s = inf for gamma_s > 9e307: still a valid bound
        bound = 2.0 * np.asarray(gamma_s)
    if not np.all((np.asarray(x) > 0.0) & (np.asarray(x) < bound)):
        raise ValueError(f"gamma (liquid surface tension) must lie in the open interval (0, 2 gamma_s) = "
                         f"(0, {_fmt(bound)}) N/m so that theta_s = 2 arccos(gamma/(2 gamma_s)) "
                         f"exists, got {value!r}")
    return x


def _exponent(value):
    x = magnitude("n", value)
    lo, hi = N_RANGE  # n = 0 allowed here: D = β γ U, the elastic limit
    if not np.all((np.asarray(x) >= lo) & (np.asarray(x) < hi)):
        raise ValueError(f"n (Chasset–Thirion exponent) must lie in [{lo:g}, {hi:g}), got {value!r}")
    return x


def _fmt(x) -> str:
    x = np.asarray(x)
    return f"{float(x):.6g}" if x.ndim == 0 else np.array2string(x, precision=6)


def checked_result(name: str, formula: str, compute, positive: bool = True):
    """``compute()`` in float64 (no ZeroDivisionError, no warnings) as a float (0-d) or array;
    ValueError naming the quantity when it over- or underflows (not finite, or not > 0
    where it must be)."""
    with np.errstate(all="ignore"):
        out = compute()
    v = np.asarray(out, dtype=float)
    if not np.all(np.isfinite(v) & ((v > 0.0) if positive else True)):
        raise ValueError(f"{name} = {formula} is not representable in float64 for these inputs "
                         f"(over- or underflow, got {_fmt(v)}); give values closer to the physical range")
    return float(v) if v.ndim == 0 else v


def scalar(name: str, x):
    if np.ndim(x) != 0:
        raise ValueError(f"{name} must be a scalar here, got an array of shape {np.shape(x)}")
    return float(x)


# --------------------------------------------------------------------------- conversions


def surface_number(G, gamma_s, H):
    """The surface number s = γ_s/(G H) of eq. (definitionbeta).

    Parameters
    ----------
    G : float, array or pint quantity
        Shear modulus [Pa], > 0.
    gamma_s : float, array or pint quantity
        Solid surface energy [N/m], > 0.
    H : float, array or pint quantity
        Layer thickness [m], > 0.

    Returns
    -------
    float or ndarray
        s (dimensionless); the inputs broadcast against each other.

    Raises
    ------
    ValueError
        If an input is not finite, not > 0, of the wrong dimension, the shapes do not
        broadcast, or s is not representable in float64.

    Example
    -------
    >>> round(surface_number(1e3, 0.036, 36e-6), 12)
    1.0
    """
    G, gamma_s, H = positive("G", G), positive("gamma_s", gamma_s), positive("H", H)
    check_shapes(G=G, gamma_s=gamma_s, H=H)
    return checked_result("s", "gamma_s/(G H)", lambda: np.divide(gamma_s, np.multiply(G, H)))


def thickness(G, gamma_s, s):
    """The layer thickness H = γ_s/(G s), the inverse of :func:`surface_number`.

    Parameters
    ----------
    G : float, array or pint quantity
        Shear modulus [Pa], > 0.
    gamma_s : float, array or pint quantity
        Solid surface energy [N/m], > 0.
    s : float or array
        Surface number, > 0.

    Returns
    -------
    float or ndarray
        H [m].

    Raises
    ------
    ValueError
        If an input is not finite, not > 0, of the wrong dimension, or H is not
        representable in float64.

    Example
    -------
    >>> round(thickness(1e3, 0.036, 1.0), 15)
    3.6e-05
    """
    G, gamma_s, s = positive("G", G), positive("gamma_s", gamma_s), positive("s", s)
    check_shapes(G=G, gamma_s=gamma_s, s=s)
    return checked_result("H", "gamma_s/(G s)", lambda: np.divide(gamma_s, np.multiply(G, s)))


def theta_from_gamma(gamma, gamma_s):
    """The solid angle θ_S = 2 arccos(γ/(2γ_s)).

    Parameters
    ----------
    gamma : float, array or pint quantity
        Liquid surface tension [N/m], 0 < γ < 2γ_s.
    gamma_s : float, array or pint quantity
        Solid surface energy [N/m], > 0.

    Returns
    -------
    float or ndarray
        θ_S in degrees, in (0, 180).

    Raises
    ------
    ValueError
        If γ lies outside (0, 2γ_s), γ_s is not > 0, an input is not finite or of the
        wrong dimension, or θ_S rounds to 180°.

    Example
    -------
    >>> round(theta_from_gamma(0.036, 0.036), 12)
    120.0
    """
    gamma_s = positive("gamma_s", gamma_s)
    gamma = _gamma(gamma, gamma_s)
    out = checked_result("theta_s", "2 arccos(gamma/(2 gamma_s))",
                  lambda: solid_angle(np.divide(gamma, gamma_s)))
    if not np.all(np.asarray(out) < 180.0):  # gamma/gamma_s underflows: θ_S would round to 180°
        raise ValueError(f"gamma (liquid surface tension) = {gamma!r} N/m is too small against gamma_s = "
                         f"{gamma_s!r} N/m: theta_s = 2 arccos(gamma/(2 gamma_s)) rounds to 180 degrees")
    return out


def gamma_from_theta(theta_s_deg, gamma_s):
    """The liquid surface tension γ = 2γ_s cos(θ_S/2), the inverse of :func:`theta_from_gamma`.

    Parameters
    ----------
    theta_s_deg : float, array or pint quantity
        Solid angle θ_S in degrees (or an angle quantity), in (0, 180).
    gamma_s : float, array or pint quantity
        Solid surface energy [N/m], > 0.

    Returns
    -------
    float or ndarray
        γ [N/m].

    Raises
    ------
    ValueError
        If θ_S lies outside (0°, 180°), γ_s is not > 0, or an input is not finite or of
        the wrong dimension.

    Example
    -------
    >>> round(gamma_from_theta(120.0, 0.036), 15)
    0.036
    """
    gamma_s = positive("gamma_s", gamma_s)
    theta = solid_angle_degrees(theta_s_deg)
    check_shapes(theta_s=theta, gamma_s=gamma_s)
    return checked_result("gamma", "2 gamma_s cos(theta_s/2)",
                   lambda: np.asarray(gamma_s) * surface_energy_ratio(np.asarray(theta, float)))


def characteristic_speed(G, gamma_s, relaxation_time):
    """The characteristic speed U* = γ_s/(G λ).

    Parameters
    ----------
    G : float, array or pint quantity
        Shear modulus [Pa], > 0.
    gamma_s : float, array or pint quantity
        Solid surface energy [N/m], > 0.
    relaxation_time : float, array or pint quantity
        Relaxation time λ [s], > 0.

    Returns
    -------
    float or ndarray
        U* [m/s].

    Raises
    ------
    ValueError
        If an input is not finite, not > 0, of the wrong dimension, or U* is not
        representable in float64.

    Example
    -------
    >>> characteristic_speed(1e3, 0.036, 1e-3)
    0.036
    """
    G, gamma_s = positive("G", G), positive("gamma_s", gamma_s)
    lam = positive("relaxation_time", relaxation_time)
    check_shapes(G=G, gamma_s=gamma_s, relaxation_time=lam)
    return checked_result("U_star", "gamma_s/(G relaxation_time)", lambda: np.divide(gamma_s, np.multiply(G, lam)))


def _power_inputs(beta, gamma, U, U_star, n):
    b = magnitude("beta", beta)
    if not np.all(np.asarray(b) >= 0.0):
        raise ValueError(f"beta (dissipation factor) must be >= 0, got {beta!r}")
    out = b, positive("gamma", gamma), positive("U", U), positive("U_star", U_star), _exponent(n)
    check_shapes(**dict(zip(("beta", "gamma", "U", "U_star", "n"), out, strict=True)))
    return out


def dissipated_power(beta, gamma, U, U_star, n):
    """The power dissipated per unit length of contact line, D = β γ U (U/U*)^n.

    Parameters
    ----------
    beta : float, array or pint quantity
        Dissipation factor β (dimensionless), >= 0.
    gamma : float, array or pint quantity
        Liquid surface tension γ [N/m], > 0.
    U : float, array or pint quantity
        Contact-line speed [m/s], > 0.
    U_star : float, array or pint quantity
        Characteristic speed U* [m/s], > 0 (see :func:`characteristic_speed`).
    n : float or array
        Chasset–Thirion exponent, in [0, 1).

    Returns
    -------
    float or ndarray
        D [W/m].

    Raises
    ------
    ValueError
        If an input is out of its range, not finite or of the wrong dimension, or D is
        not representable in float64.

    Example
    -------
    >>> dissipated_power(0.5, 0.05, 1e-6, 1e-6, 0.5)
    2.5e-08
    """
    b, gamma, U, U_star, n = _power_inputs(beta, gamma, U, U_star, n)
    return checked_result("D", "beta gamma U (U/U_star)^n",
                          lambda: np.asarray(b) * gamma * U * np.divide(U, U_star) ** n, positive=False)


def dissipative_force(beta, gamma, U, U_star, n):
    """The dissipative force per unit length of contact line, F = D/U = β γ (U/U*)^n.

    Parameters, Raises and units of the inputs as for :func:`dissipated_power`.

    Returns
    -------
    float or ndarray
        F [N/m].

    Example
    -------
    >>> dissipative_force(0.5, 0.05, 1e-6, 1e-6, 0.5)
    0.025
    """
    b, gamma, U, U_star, n = _power_inputs(beta, gamma, U, U_star, n)
    return checked_result("F", "beta gamma (U/U_star)^n", lambda: np.asarray(b) * gamma * np.divide(U, U_star) ** n,
                   positive=False)


# --------------------------------------------------------------------------- one experiment


@dataclasses.dataclass(frozen=True)
class Experiment:
    """One experiment, stored in SI floats; validated on construction.

    Parameters
    ----------
    G, gamma_s, H, U, relaxation_time : float or pint quantity
        Shear modulus [Pa], solid surface energy [N/m], layer thickness [m], contact-line
        speed [m/s] and relaxation time λ [s], each > 0.
    gamma, theta_s : float or pint quantity, optional
        Exactly one of the liquid surface tension γ [N/m] (0 < γ < 2γ_s) or the solid
        angle θ_S [degrees] (in (0, 180)); the other is derived, so both read back.

    Raises
    ------
    ValueError
        If an input is out of its range, not a finite scalar or of the wrong dimension,
        if not exactly one of ``gamma`` and ``theta_s`` is given, or if s or U* is not
        representable in float64.

    Example
    -------
    >>> e = Experiment(1e3, 0.036, 36e-6, 1e-6, 1e-3, theta_s=120.0)
    >>> round(e.s, 12), e.U_star
    (1.0, 0.036)
    """

    G: float
    gamma_s: float
    H: float
    U: float
    relaxation_time: float
    gamma: float | None = None
    theta_s: float | None = None

    def __post_init__(self):
        if (self.gamma is None) == (self.theta_s is None):
            raise ValueError("give exactly one of gamma (liquid surface tension, N/m) or theta_s (degrees), "
                             f"got gamma={self.gamma!r}, theta_s={self.theta_s!r}")
        for name in ("G", "gamma_s", "H", "U", "relaxation_time"):
            object.__setattr__(self, name, scalar(name, positive(name, getattr(self, name))))
        if self.gamma is not None:
            gamma = scalar("gamma", _gamma(self.gamma, self.gamma_s))
            object.__setattr__(self, "gamma", gamma)
            object.__setattr__(self, "theta_s", theta_from_gamma(gamma, self.gamma_s))
        else:
            theta = scalar("theta_s", solid_angle_degrees(self.theta_s))
            object.__setattr__(self, "theta_s", theta)
            object.__setattr__(self, "gamma", gamma_from_theta(theta, self.gamma_s))
        # s and U* must be representable in float64: fail here, not on first use
        surface_number(self.G, self.gamma_s, self.H)
        characteristic_speed(self.G, self.gamma_s, self.relaxation_time)

    @property
    def s(self) -> float:
        """s = γ_s/(G H)."""
        return surface_number(self.G, self.gamma_s, self.H)

    @property
    def U_star(self) -> float:
        """U* = γ_s/(G λ) [m/s]."""
        return characteristic_speed(self.G, self.gamma_s, self.relaxation_time)

    def power(self, beta, n) -> float:
        """D = β γ U (U/U*)^n [W/m] for this experiment (see :func:`dissipated_power`).

        Parameters
        ----------
        beta : float
            Dissipation factor β, >= 0.
        n : float
            Chasset–Thirion exponent, in [0, 1).

        Returns
        -------
        float
            D [W/m].
        """
        return dissipated_power(beta, self.gamma, self.U, self.U_star, n)

    def force(self, beta, n) -> float:
        """F = β γ (U/U*)^n [N/m] for this experiment (see :func:`dissipative_force`).

        Parameters
        ----------
        beta : float
            Dissipation factor β, >= 0.
        n : float
            Chasset–Thirion exponent, in [0, 1).

        Returns
        -------
        float
            F [N/m].
        """
        return dissipative_force(beta, self.gamma, self.U, self.U_star, n)


def _length_factor(unit) -> float:
    factors = UNITS["length"]
    key = unit.strip() if isinstance(unit, str) else None
    if key not in factors:
        raise ValueError(f"unknown length unit {unit!r}; known: {', '.join(factors)}")
    return factors[key]


def parse_length(value, unit: str):
    """A length given in one of the thickness-column units of :data:`UNITS`, in metres.

    Parameters
    ----------
    value : float or array_like
        The length(s) in ``unit``; real and finite.
    unit : str
        "m", "mm", "um", "µm" (micro sign), "μm" (Greek mu) or "nm"; surrounding blanks
        are ignored.

    Returns
    -------
    float or ndarray
        The length in metres, correctly rounded for the sub-units (36 um gives 36e-6).

    Raises
    ------
    ValueError
        If ``unit`` is not one of those units, or ``value`` is not a finite real number
        (or array of them).

    Example
    -------
    >>> parse_length(36.0, "um")
    3.6e-05
    """
    factor = _length_factor(unit)
    arr = np.asarray(_scale(_finite_real(value, "length value", "a real number or array"), factor), dtype=float)
    return float(arr) if arr.ndim == 0 else arr


def from_si(value, factor: float):
    """A value in SI units expressed in a unit of SI factor ``factor``: the inverse of
    :func:`parse_length`, e.g. metres in the thickness-column unit ``UNITS["length"][unit]``.

    Parameters
    ----------
    value : float or array_like
        The value(s) in SI units.
    factor : float
        The unit's factor to SI (1e-6 for um); > 0.

    Returns
    -------
    float or ndarray
        ``value`` / ``factor``, correctly rounded when ``factor`` or 1/``factor`` is an
        integer (3.6e-05 m gives 36.0 um).

    Example
    -------
    >>> from_si(3.6e-05, UNITS["length"]["um"])
    36.0
    """
    out = _scale(value, 1.0 / factor)
    return float(out) if np.ndim(out) == 0 else out


# "<number> <unit>": the number as Python reads it (nan and inf too, reported as not finite)
_NUMBER = re.compile(r"\s*([-+]?(?:(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?|(?i:nan|inf(?:inity)?)(?![^\W\d_])))"
                     r"\s*(.*?)\s*$", re.DOTALL)


def _kind_of(registry, unit) -> str | None:
    """The key of :data:`_KINDS` whose dimension ``unit`` has (angles: those in radian), or None."""
    if unit.dimensionless:  # pint counts angles as dimensionless: only radian multiples are angles
        return "angle" if registry.get_root_units(unit)[1] == registry.radian else None
    return next((k for k, (si, _) in _KINDS.items()
                 if k != "angle" and registry.parse_units(si).dimensionality == unit.dimensionality), None)


def _a(kind: str) -> str:
    return f"{'an' if kind[0] in 'aeiou' else 'a'} {kind}"


def _times(number: str, factor: float) -> float:
    """float(``number``) × ``factor`` correctly rounded when ``factor`` or 1/``factor`` is a
    short decimal (0.001, 1e-06, 0.0254, 60, …): exact decimal arithmetic, then one rounding."""
    ctx = decimal.Context(prec=80)
    for f, op in ((factor, ctx.multiply), (1.0 / factor, ctx.divide)):
        short = decimal.Decimal(f"{f:.12g}")
        if abs(float(short) - f) <= 1e-15 * f:
            return float(op(decimal.Decimal(number), short))
    return float(number) * factor


def parse_quantity_string(text: str, kind: str | None = None) -> float:
    """A "<number> <unit>" text such as "1000 Pa", "36 mN/m", "120 deg" or "1 um/s", in SI.

    The unit is read by pint's application registry (:func:`pint.get_application_registry`),
    so any unit pint knows is accepted: "um", "µm" (micro sign) and "μm" (Greek mu) are
    micrometres, "deg" and "°" degrees, "J/m^2" equals "N/m".

    Parameters
    ----------
    text : str
        A number followed by a unit (blanks around and between them are optional).
    kind : str, optional
        "pressure", "surface energy", "time", "speed", "length" or "angle": the unit must
        have that dimension (an angle is a multiple of the radian). None accepts any of them.

    Returns
    -------
    float
        The value in the SI unit of its kind: Pa, N/m, s, m/s, m, or degrees for angles.
        Decimal prefixes are exact: "36 mN/m" gives 0.036, the float nearest 36/1000.

    Raises
    ------
    ValueError
        If ``text`` is not "<number> <unit>" or the unit is missing ("1000"), unknown or
        of another dimension than ``kind`` (the message names both), if the number or
        the SI value is not finite, or if ``kind`` is unknown.

    Example
    -------
    >>> parse_quantity_string("36 mN/m", "surface energy")
    0.036
    >>> parse_quantity_string("120°", "angle")
    120.0
    """
    if kind is not None and not (isinstance(kind, str) and kind in _KINDS):
        raise ValueError(f"unknown kind {kind!r}; known: {', '.join(_KINDS)}")
    m = _NUMBER.match(text) if isinstance(text, str) else None
    if m is None:
        raise ValueError(f"expected '<number> <unit>' (e.g. '1000 Pa'), got {text!r}")
    number, unit_text = m.groups()
    if not math.isfinite(float(number)):
        raise ValueError(f"{text!r} is not finite")
    if not unit_text:
        raise ValueError(f"{text!r} has no unit; write e.g. '{number} {_KINDS[kind or 'pressure'][0]}'")
    wanted = (f"{_a(kind)} unit ({_KINDS[kind][1]})" if kind is not None
              else "a unit of pressure, surface energy, time, speed, length or angle (e.g. Pa, mN/m, s, um/s, um, deg)")
    import pint

    registry = pint.get_application_registry()
    try:
        unit = registry.parse_units(unit_text)
    except pint.UndefinedUnitError as exc:
        raise ValueError(f"unknown unit {unit_text!r} in {text!r} ({exc}); expected {wanted}") from exc
    except Exception as exc:  # pint's parser raises many types (TokenError, ValueError, ZeroDivisionError…)
        raise ValueError(f"cannot read the unit {unit_text!r} in {text!r} ({type(exc).__name__}: {exc}); "
                         f"expected {wanted}") from exc
    found = _kind_of(registry, unit)
    if found is None or (kind is not None and found != kind):
        dim = "dimensionless" if unit.dimensionless else str(unit.dimensionality)
        what = f"is {_a(found)} unit ({dim})" if found else ("is dimensionless" if unit.dimensionless
                                                            else f"has dimension {dim}")
        raise ValueError(f"unit {unit_text!r} in {text!r} {what} and is not {wanted}")
    factor = registry.Quantity(1.0, unit).to(_KINDS[found][0]).magnitude
    value = _times(number, factor)
    if not math.isfinite(value):
        raise ValueError(f"{text!r} is not finite in {_KINDS[found][0]} (overflow)")
    return value
