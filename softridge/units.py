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
typing (it has ``.to`` and ``.magnitude``) and converted with ``.to(unit).magnitude``;
pint itself is never imported here. Inputs are validated before any compute: a
non-finite value, a non-positive G, γ_s, H, U or λ, γ outside (0, 2γ_s), θ_S outside
(0°, 180°) or a quantity of the wrong dimension raise ``ValueError`` naming the
parameter and its allowed range or unit.

:class:`Experiment` bundles one measurement; :func:`force_at` answers "what force at
1 µm/s on a 5 µm film?" in one call (it runs :func:`softridge.beta.beta`).

For text (CSV headers, metadata) :func:`parse_length` and :func:`parse_quantity_string`
read values with units from the explicit factor table :data:`UNITS`.
"""

from __future__ import annotations

import dataclasses
import math
import re

import numpy as np

from .checks import check_shapes

__all__ = [
    "UNITS",
    "Experiment",
    "ForceResult",
    "characteristic_speed",
    "dissipated_power",
    "dissipative_force",
    "force_at",
    "from_si",
    "gamma_from_theta",
    "parse_length",
    "parse_quantity_string",
    "surface_number",
    "theta_from_gamma",
    "thickness",
    "to_si",
]

# Factors to SI (Pa, N/m, s, m/s, m, degrees), per kind of quantity. Case matters (mPa ≠ MPa).
UNITS: dict[str, dict[str, float]] = {
    "length": {"m": 1.0, "mm": 1e-3, "um": 1e-6, "µm": 1e-6, "μm": 1e-6, "nm": 1e-9},  # µ: micro sign, μ: mu
    "pressure": {"Pa": 1.0, "kPa": 1e3, "MPa": 1e6},
    "surface energy": {"N/m": 1.0, "mN/m": 1e-3, "J/m^2": 1.0, "mJ/m^2": 1e-3},
    "time": {"s": 1.0, "ms": 1e-3},
    "speed": {"m/s": 1.0, "mm/s": 1e-3, "um/s": 1e-6, "µm/s": 1e-6, "μm/s": 1e-6},
    "angle": {"deg": 1.0, "°": 1.0},
}
def to_si(value, factor: float):
    """``value`` × ``factor``, dividing by 1/factor for sub-units so "36 mN/m" gives 0.036 correctly rounded."""
    return value * factor if factor >= 1.0 else value / round(1.0 / factor)


def from_si(value, factor: float):
    """The inverse of :func:`to_si`."""
    return value / factor if factor >= 1.0 else value * round(1.0 / factor)


_SI_UNIT = {"length": "m", "pressure": "Pa", "surface energy": "N/m", "time": "s", "speed": "m/s", "angle": "deg"}

# (pint unit string, description) of each named parameter
_PARAM = {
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
}


# --------------------------------------------------------------------------- input conversion


def _is_quantity(value) -> bool:
    return hasattr(value, "to") and hasattr(value, "magnitude")


def _is_complex(value) -> bool:
    """(like parameters.is_complex; that module imports JAX, which units must not)"""
    try:
        return np.iscomplexobj(value)
    except (TypeError, ValueError):  # e.g. a ragged sequence: the conversion that follows names it
        return False


def _magnitude(name: str, value):
    """``value`` in the SI unit of parameter ``name`` as float (0-d) or float ndarray."""
    unit, desc = _PARAM[name]
    if _is_quantity(value):
        try:
            value = value.to(unit).magnitude
        except Exception as exc:  # pint's DimensionalityError (or an undefined unit)
            units = getattr(value, "units", "?")
            raise ValueError(f"{name} ({desc}) must be convertible to {unit}, got a quantity in {units}") from exc
    arr = _finite_real(value, f"{name} ({desc})", f"a real number (in {unit})")
    return float(arr) if arr.ndim == 0 else arr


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


def _positive(name: str, value):
    x = _magnitude(name, value)
    if not np.all(np.asarray(x) > 0.0):
        unit, desc = _PARAM[name]
        raise ValueError(f"{name} ({desc}) must be > 0 {unit} (allowed range (0, inf)), got {value!r}")
    return x


def _theta(value):
    x = _magnitude("theta_s", value)
    if not np.all((np.asarray(x) > 0.0) & (np.asarray(x) < 180.0)):
        raise ValueError(f"theta_s (solid angle) must lie in the open interval (0, 180) degrees, got {value!r}")
    return x


def _gamma(value, gamma_s):
    """γ checked against 0 < γ < 2γ_s (γ_s already converted)."""
    x = _magnitude("gamma", value)
    check_shapes(gamma=x, gamma_s=gamma_s)
    with np.errstate(over="ignore"):  # 2 gamma_s = inf for gamma_s > 9e307: still a valid bound
        bound = 2.0 * np.asarray(gamma_s)
    if not np.all((np.asarray(x) > 0.0) & (np.asarray(x) < bound)):
        raise ValueError(f"gamma (liquid surface tension) must lie in the open interval (0, 2 gamma_s) = "
                         f"(0, {_fmt(bound)}) N/m so that theta_s = 2 arccos(gamma/(2 gamma_s)) "
                         f"exists, got {value!r}")
    return x


def _exponent(value):
    x = _magnitude("n", value)
    if not np.all((np.asarray(x) >= 0.0) & (np.asarray(x) < 1.0)):
        raise ValueError(f"n (Chasset–Thirion exponent) must lie in [0, 1), got {value!r}")
    return x


def _fmt(x) -> str:
    x = np.asarray(x)
    return f"{float(x):.6g}" if x.ndim == 0 else np.array2string(x, precision=6)


def _result(name: str, formula: str, compute, positive: bool = True):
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


def _scalar(name: str, x):
    if np.ndim(x) != 0:
        raise ValueError(f"{name} must be a scalar here, got an array of shape {np.shape(x)}")
    return float(x)


# --------------------------------------------------------------------------- conversions


def surface_number(G, gamma_s, H):
    """s = γ_s/(G H) (dimensionless), eq. (definitionbeta); floats or arrays (broadcast)."""
    G, gamma_s, H = _positive("G", G), _positive("gamma_s", gamma_s), _positive("H", H)
    check_shapes(G=G, gamma_s=gamma_s, H=H)
    return _result("s", "gamma_s/(G H)", lambda: np.divide(gamma_s, np.multiply(G, H)))


def thickness(G, gamma_s, s):
    """H = γ_s/(G s) [m], the inverse of :func:`surface_number`."""
    G, gamma_s, s = _positive("G", G), _positive("gamma_s", gamma_s), _positive("s", s)
    check_shapes(G=G, gamma_s=gamma_s, s=s)
    return _result("H", "gamma_s/(G s)", lambda: np.divide(gamma_s, np.multiply(G, s)))


def theta_from_gamma(gamma, gamma_s):
    """θ_S = 2 arccos(γ/(2γ_s)) in degrees, for 0 < γ < 2γ_s (so θ_S ∈ (0°, 180°))."""
    gamma_s = _positive("gamma_s", gamma_s)
    gamma = _gamma(gamma, gamma_s)
    out = _result("theta_s", "2 arccos(gamma/(2 gamma_s))",
                  lambda: 2.0 * np.degrees(np.arccos(np.divide(gamma, np.multiply(2.0, gamma_s)))))
    if not np.all(np.asarray(out) < 180.0):  # gamma/gamma_s underflows: θ_S would round to 180°
        raise ValueError(f"gamma (liquid surface tension) = {gamma!r} N/m is too small against gamma_s = "
                         f"{gamma_s!r} N/m: theta_s = 2 arccos(gamma/(2 gamma_s)) rounds to 180 degrees")
    return out


def gamma_from_theta(theta_s_deg, gamma_s):
    """γ = 2γ_s cos(θ_S/2) [N/m], θ_S in degrees (or an angle quantity) in (0°, 180°)."""
    gamma_s = _positive("gamma_s", gamma_s)
    theta = _theta(theta_s_deg)
    check_shapes(theta_s=theta, gamma_s=gamma_s)
    return _result("gamma", "2 gamma_s cos(theta_s/2)",
                   lambda: 2.0 * np.asarray(gamma_s) * np.cos(np.radians(theta) / 2.0))


def characteristic_speed(G, gamma_s, relaxation_time):
    """U* = γ_s/(G λ) [m/s]."""
    G, gamma_s = _positive("G", G), _positive("gamma_s", gamma_s)
    lam = _positive("relaxation_time", relaxation_time)
    check_shapes(G=G, gamma_s=gamma_s, relaxation_time=lam)
    return _result("U_star", "gamma_s/(G relaxation_time)", lambda: np.divide(gamma_s, np.multiply(G, lam)))


def _power_inputs(beta, gamma, U, U_star, n):
    b = _magnitude("beta", beta)
    if not np.all(np.asarray(b) >= 0.0):
        raise ValueError(f"beta (dissipation factor) must be >= 0, got {beta!r}")
    out = b, _positive("gamma", gamma), _positive("U", U), _positive("U_star", U_star), _exponent(n)
    check_shapes(**dict(zip(("beta", "gamma", "U", "U_star", "n"), out, strict=True)))
    return out


def dissipated_power(beta, gamma, U, U_star, n):
    """D = β γ U (U/U*)^n [W/m]: power dissipated per unit length of contact line."""
    b, gamma, U, U_star, n = _power_inputs(beta, gamma, U, U_star, n)
    return _result("D", "beta gamma U (U/U_star)^n", lambda: np.asarray(b) * gamma * U * np.divide(U, U_star) ** n,
                   positive=False)


def dissipative_force(beta, gamma, U, U_star, n):
    """F = D/U = β γ (U/U*)^n [N/m]: the dissipative force per unit length of contact line."""
    b, gamma, U, U_star, n = _power_inputs(beta, gamma, U, U_star, n)
    return _result("F", "beta gamma (U/U_star)^n", lambda: np.asarray(b) * gamma * np.divide(U, U_star) ** n,
                   positive=False)


# --------------------------------------------------------------------------- one experiment


@dataclasses.dataclass(frozen=True)
class Experiment:
    """One measurement, stored in SI floats: G [Pa], γ_s [N/m], H [m], U [m/s], λ [s], and
    exactly one of γ [N/m] or θ_S [deg] (the other is derived, so both read back).

    Inputs may be floats or pint quantities; everything is validated on construction.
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
            object.__setattr__(self, name, _scalar(name, _positive(name, getattr(self, name))))
        if self.gamma is not None:
            gamma = _scalar("gamma", _gamma(self.gamma, self.gamma_s))
            object.__setattr__(self, "gamma", gamma)
            object.__setattr__(self, "theta_s", theta_from_gamma(gamma, self.gamma_s))
        else:
            theta = _scalar("theta_s", _theta(self.theta_s))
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
        """D = β γ U (U/U*)^n [W/m] for this experiment."""
        return dissipated_power(beta, self.gamma, self.U, self.U_star, n)

    def force(self, beta, n) -> float:
        """F = β γ (U/U*)^n [N/m] for this experiment."""
        return dissipative_force(beta, self.gamma, self.U, self.U_star, n)


@dataclasses.dataclass(frozen=True)
class ForceResult:
    """β at the experiment's (s, θ_S, n) and the dissipated power [W/m] and force [N/m]."""

    beta: float
    power: float
    force: float
    s: float
    theta_s: float
    U_star: float
    n: float
    experiment: Experiment
    beta_result: object = dataclasses.field(default=None, repr=False, compare=False)  # the full BetaResult


def force_at(G, gamma_s, H, U, relaxation_time, n, *, gamma=None, theta_s=None, model="neo-hookean", I_m=None,
             resolution="default") -> ForceResult:
    """Dissipated power and force per unit contact-line length for one experiment, in one call.

    Builds the :class:`Experiment` (validating every input), solves the ridge and computes β
    with :func:`softridge.beta.beta` at s = γ_s/(GH), θ_S and n ∈ (0, 1), then
    D = β γ U (U/U*)^n and F = D/U. Example (5 µm film, 1 µm/s)::

        force_at(1e3, 0.036, 5e-6, 1e-6, 1e-3, 0.5, theta_s=120.0).force   # N/m
    """
    exp = Experiment(G, gamma_s, H, U, relaxation_time, gamma=gamma, theta_s=theta_s)
    n = _scalar("n", _exponent(n))
    if n == 0.0:
        raise ValueError("n (Chasset–Thirion exponent) must lie in the open interval (0, 1) for beta, got 0.0")
    from .beta import beta as compute_beta  # lazy: JAX and the solver load only when needed
    from .parameters import validate_parameters

    validate_parameters(exp.s, exp.theta_s, model=model, I_m=I_m)
    res = compute_beta(exp.s, exp.theta_s, n, model=model, I_m=I_m, resolution=resolution)
    b = float(res.beta[0])
    return ForceResult(beta=b, power=exp.power(b, n), force=exp.force(b, n), s=exp.s, theta_s=exp.theta_s,
                       U_star=exp.U_star, n=n, experiment=exp, beta_result=res)


# --------------------------------------------------------------------------- text with units


def parse_length(value, unit: str):
    """``value`` given in ``unit`` ("m", "mm", "um", "µm", "μm", "nm") → metres (float or array)."""
    factors = UNITS["length"]
    key = unit.strip() if isinstance(unit, str) else None
    if key not in factors:
        raise ValueError(f"unknown length unit {unit!r}; known: {', '.join(factors)}")
    arr = to_si(_finite_real(value, "length value", "a real number or array"), factors[key])
    return float(arr) if arr.ndim == 0 else arr


_NUMBER = re.compile(r"\s*([-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?)\s*(.*?)\s*$")


def parse_quantity_string(text: str, kind: str | None = None) -> float:
    """"1000 Pa", "36 mN/m", "120 deg", "1 um/s" … → the value in SI (Pa, N/m, s, m/s, m; degrees).

    ``kind`` (a key of :data:`UNITS`: "pressure", "surface energy", "time", "speed", "length",
    "angle") restricts the accepted units; a unit is always required.
    """
    if kind is not None and not (isinstance(kind, str) and kind in UNITS):
        raise ValueError(f"unknown kind {kind!r}; known: {', '.join(UNITS)}")
    m = _NUMBER.match(text) if isinstance(text, str) else None
    if m is None:
        raise ValueError(f"expected '<number> <unit>' (e.g. '1000 Pa'), got {text!r}")
    number, unit = m.groups()
    kinds = [kind] if kind is not None else list(UNITS)
    if not unit:
        si = _SI_UNIT[kind] if kind is not None else "Pa"
        raise ValueError(f"{text!r} has no unit; write e.g. '{number} {si}'")
    for k in kinds:
        if unit in UNITS[k]:
            value = to_si(float(number), UNITS[k][unit])
            if not math.isfinite(value):
                raise ValueError(f"{text!r} is not finite")
            return value
    if kind is not None:
        other = [k for k in UNITS if unit in UNITS[k]]
        what = f" (a {other[0]} unit)" if other else ""
        raise ValueError(f"unit {unit!r}{what} in {text!r} is not a {kind} unit; known: {', '.join(UNITS[kind])}")
    known = "; ".join(f"{k}: {', '.join(v)}" for k, v in UNITS.items())
    raise ValueError(f"unknown unit {unit!r} in {text!r}; known units — {known}")
