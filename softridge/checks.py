"""Input checks shared by every entry point: name the offending input and its allowed
range before any compute. No JAX at import (units uses these without it)."""

from __future__ import annotations

import math
import numbers
import sys

import numpy as np


def is_concrete(x) -> bool:
    """False for values traced by jit/grad: those cannot be inspected (and are not checked)."""
    import jax  # units.py uses these checks without needing JAX otherwise

    return not isinstance(x, jax.core.Tracer)


def check_range(name, x, lo, hi, lo_closed=False, hi_closed=False) -> bool:
    """ValueError unless lo < x < hi everywhere (≤ at a closed end), naming ``name``.
    Traced values are skipped; returns whether ``x`` was checked."""
    if not is_concrete(x):
        return False
    try:
        v = np.asarray(x)
    except ValueError:  # a ragged sequence
        v = None
    if v is None or v.dtype.kind not in "biuf":  # complex, str, objects: not real numbers for jnp
        raise ValueError(f"{name} must be a real number or an array of real numbers, got {x!r}")
    v = v.astype(float)
    ok = ((v >= lo) if lo_closed else (v > lo)) & ((v <= hi) if hi_closed else (v < hi))
    if not np.all(ok):
        interval = f"{'[' if lo_closed else '('}{lo:g}, {hi:g}{']' if hi_closed else ')'}"
        raise ValueError(f"{name} must lie in {interval}; got {v[~ok].ravel()[0]:g}")
    return True


def check_shapes(**arrays) -> None:
    """ValueError naming the inputs when their shapes do not broadcast against each other."""
    shapes = {name: np.shape(x) for name, x in arrays.items()}
    try:
        np.broadcast_shapes(*shapes.values())
    except ValueError:
        raise ValueError("the shapes of " + ", ".join(f"{k} {v}" for k, v in shapes.items())
                         + " do not broadcast against each other") from None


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
    """``value`` as a finite, normal float; ValueError naming ``name`` otherwise (booleans
    and strings are not numbers)."""
    if isinstance(value, (bool, str, bytes)) or is_complex(value):
        raise ValueError(f"{name} must be a real number, got {value!r}")
    try:
        x = float(value)
    except (TypeError, ValueError, OverflowError):
        raise ValueError(f"{name} must be a real number, got {value!r}") from None
    if not math.isfinite(x):
        raise ValueError(f"{name} must be finite, got {value!r}")
    check_normal(name, x)
    return x


N_RANGE = (0.0, 1.0)  # the Chasset–Thirion exponent n, eq. (18): open interval


def validate_n(n, allow_zero: bool = False) -> float:
    """The Chasset–Thirion exponent as a float in (0, 1) — [0, 1) with ``allow_zero``
    (n = 0: the purely elastic power density). ValueError naming n otherwise."""
    x = finite_number("n (Chasset–Thirion exponent)", n)
    if not ((0.0 <= x < 1.0) if allow_zero else (0.0 < x < 1.0)):
        rng = "[0, 1) (n = 0: elastic power density only)" if allow_zero else "the open interval (0, 1)"
        raise ValueError(f"n must lie in {rng}, got {n!r}")
    return x
