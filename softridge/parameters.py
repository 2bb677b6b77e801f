"""Scene parameters and their validation (before any compute)."""

from __future__ import annotations

import dataclasses
import math
import numbers
import sys

import numpy as np

from .material import MODELS

# closed interval the solver accepts (the tested range is 1e-3 … 1e4): below it the tip
# rings underflow (degenerate triangles below s ~ 1e-13), above it the mesh needed across
# the ridge grows like s^{3/4} (s = 1e6: ~1e6 triangles at resolution "default")
S_RANGE = (1e-8, 1e5)


@dataclasses.dataclass(frozen=True)
class RidgeParameters:
    """s = γ_s/(GH); θ_S in degrees (eq. theta_s); model; Gent's I_m."""

    s: float
    theta_s: float
    model: str = "neo-hookean"
    I_m: float | None = None

    @property
    def gamma_ratio(self) -> float:
        """γ/γ_s = 2 cos(θ_S/2), eq. (theta_s)."""
        return 2.0 * math.cos(math.radians(self.theta_s) / 2.0)

    def to_dict(self) -> dict:
        return dataclasses.asdict(self)


def is_finite_real(x) -> bool:
    """A real number (not bool, not complex) that is finite as a float."""
    if isinstance(x, bool) or not isinstance(x, numbers.Real):
        return False
    try:
        return math.isfinite(x)
    except OverflowError:  # an int beyond the float range
        return False


def is_complex(x) -> bool:
    """Complex numbers or arrays (float() and np.asarray(…, float) would drop the imaginary
    part of numpy ones); False for what numpy cannot read (the conversion then says so)."""
    try:
        return np.iscomplexobj(x)
    except (TypeError, ValueError):  # e.g. a ragged sequence
        return False


def check_normal(name: str, x: float) -> None:
    """JAX (XLA on CPU) flushes subnormal floats to zero: reject them before they reach it."""
    if x != 0.0 and abs(x) < sys.float_info.min:
        raise ValueError(f"{name} = {x!r} is below the smallest normal float {sys.float_info.min:.4g} "
                         "(JAX would flush it to zero)")


def finite_number(name: str, value) -> float:
    if is_complex(value):
        raise ValueError(f"{name} must be a real number, got {value!r}")
    try:
        x = float(value)
    except (TypeError, ValueError, OverflowError):
        raise ValueError(f"{name} must be a real number, got {value!r}") from None
    if not math.isfinite(x):
        raise ValueError(f"{name} must be finite, got {value!r}")
    check_normal(name, x)
    return x


def validate_parameters(s, theta_s, model="neo-hookean", I_m=None) -> RidgeParameters:
    """Check every parameter and name the first one out of range."""
    s = finite_number("s (= γ_s/(GH))", s)
    if not (S_RANGE[0] <= s <= S_RANGE[1]):
        raise ValueError(f"s (= γ_s/(GH)) must lie in [{S_RANGE[0]:g}, {S_RANGE[1]:g}] (tested range 1e-3 … 1e4), "
                         f"got {s}")
    theta = finite_number("theta_s (degrees)", theta_s)
    if not (0.0 < theta < 180.0):
        raise ValueError(f"theta_s must lie in the open interval (0°, 180°), got {theta}°")
    if not (isinstance(model, str) and model in MODELS):
        raise ValueError(f"model must be one of {MODELS}, got {model!r}")
    if model == "gent":
        if I_m is None:
            raise ValueError("I_m is required for model='gent' (allowed range I_m > 0)")
        I_m = finite_number("I_m", I_m)
        if I_m <= 0.0:
            raise ValueError(f"I_m must be > 0, got {I_m}")
    elif I_m is not None:
        raise ValueError("I_m applies only to model='gent'; leave it None for 'neo-hookean'")
    return RidgeParameters(s=s, theta_s=theta, model=model, I_m=I_m)
