"""Scene parameters and their validation (before any compute)."""

from __future__ import annotations

import dataclasses
import math

from .material import MODELS

S_RANGE = (0.0, math.inf)  # open interval; the tested range is 1e-3 … 1e4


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


def _finite_number(name: str, value) -> float:
    try:
        x = float(value)
    except (TypeError, ValueError):
        raise ValueError(f"{name} must be a real number, got {value!r}") from None
    if not math.isfinite(x):
        raise ValueError(f"{name} must be finite, got {value!r}")
    return x


def validate_parameters(s, theta_s, model="neo-hookean", I_m=None) -> RidgeParameters:
    """Check every parameter and name the first one out of range."""
    s = _finite_number("s (= γ_s/(GH))", s)
    if s <= 0.0:
        raise ValueError(f"s (= γ_s/(GH)) must be > 0 (tested range 1e-3 … 1e4), got {s}")
    theta = _finite_number("theta_s (degrees)", theta_s)
    if not (0.0 < theta < 180.0):
        raise ValueError(f"theta_s must lie in the open interval (0°, 180°), got {theta}°")
    if model not in MODELS:
        raise ValueError(f"model must be one of {MODELS}, got {model!r}")
    if model == "gent":
        if I_m is None:
            raise ValueError("I_m is required for model='gent' (allowed range I_m > 0)")
        I_m = _finite_number("I_m", I_m)
        if I_m <= 0.0:
            raise ValueError(f"I_m must be > 0, got {I_m}")
    elif I_m is not None:
        raise ValueError("I_m applies only to model='gent'; leave it None for 'neo-hookean'")
    return RidgeParameters(s=s, theta_s=theta, model=model, I_m=I_m)
