"""Input checks shared by every entry point: name the offending input and its allowed
range before any compute. No JAX at import (units uses these without it)."""

from __future__ import annotations

import math
import numbers
import sys

import numpy as np


def is_concrete(x) -> bool:
    """Whether ``x`` is a concrete value rather than a JAX tracer.

    Values traced by `jax.jit` or `jax.grad` cannot be inspected, so the range checks
    skip them.

    Parameters
    ----------
    x : object
        Any value.

    Returns
    -------
    bool
        False for a `jax.core.Tracer`, True otherwise.

    Example
    -------
    >>> is_concrete(0.5)
    True
    """
    import jax  # units.py uses these checks without needing JAX otherwise

    return not isinstance(x, jax.core.Tracer)


def check_range(name, x, lo, hi, lo_closed=False, hi_closed=False) -> bool:
    """Check that lo < x < hi everywhere (≤ at a closed end), naming ``name`` if not.

    Parameters
    ----------
    name : str
        The input's name, for the message.
    x : float or array_like
        A real number or an array of real numbers; traced values are not checked.
    lo, hi : float
        The interval's ends.
    lo_closed, hi_closed : bool
        Whether ``lo`` and ``hi`` themselves are allowed.

    Returns
    -------
    bool
        True when ``x`` was checked, False when it is traced (and was skipped).

    Raises
    ------
    ValueError
        When ``x`` is not real (complex, a string, a ragged sequence) or some element
        lies outside the interval (the message gives the first one).

    Example
    -------
    >>> check_range("n", 0.5, 0.0, 1.0)
    True
    >>> check_range("n", 1.5, 0.0, 1.0)
    Traceback (most recent call last):
    ...
    ValueError: n must lie in (0, 1); got 1.5
    """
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
    """Check that the keyword arrays broadcast against each other.

    Parameters
    ----------
    **arrays : array_like
        The inputs by name.

    Raises
    ------
    ValueError
        Naming every input and its shape when the shapes do not broadcast.

    Example
    -------
    >>> check_shapes(s=[1.0, 2.0], n=0.5)
    >>> check_shapes(s=[1.0, 2.0], n=[0.1, 0.2, 0.3])
    Traceback (most recent call last):
    ...
    ValueError: the shapes of s (2,), n (3,) do not broadcast against each other
    """
    shapes = {name: np.shape(x) for name, x in arrays.items()}
    try:
        np.broadcast_shapes(*shapes.values())
    except ValueError:
        raise ValueError("the shapes of " + ", ".join(f"{k} {v}" for k, v in shapes.items())
                         + " do not broadcast against each other") from None


def is_finite_real(x) -> bool:
    """Whether ``x`` is a real number (not a bool, not complex) that is finite as a float.

    Parameters
    ----------
    x : object

    Returns
    -------
    bool
        False also for integers beyond the float range.

    Example
    -------
    >>> is_finite_real(2.5), is_finite_real(True), is_finite_real(float("inf"))
    (True, False, False)
    """
    if isinstance(x, bool) or not isinstance(x, numbers.Real):
        return False
    try:
        return math.isfinite(x)
    except OverflowError:  # an int beyond the float range
        return False


def is_complex(x) -> bool:
    """Whether ``x`` is a complex number or array.

    ``float()`` and ``np.asarray(…, float)`` would silently drop the imaginary part of
    numpy complex values, so the checks test for them first.

    Parameters
    ----------
    x : object

    Returns
    -------
    bool
        False for what numpy cannot read (the later conversion then says so).

    Example
    -------
    >>> is_complex(1j), is_complex([1.0, 2.0])
    (True, False)
    """
    try:
        return np.iscomplexobj(x)
    except (TypeError, ValueError):  # e.g. a ragged sequence
        return False


def check_normal(name: str, x: float) -> None:
    """Reject a subnormal float before it reaches JAX (XLA on CPU flushes them to zero).

    Parameters
    ----------
    name : str
        The input's name, for the message.
    x : float

    Raises
    ------
    ValueError
        When 0 < |x| < the smallest normal float.

    Example
    -------
    >>> check_normal("s", 1e-300)
    >>> check_normal("s", 1e-310)
    Traceback (most recent call last):
    ...
    ValueError: s = 1e-310 is below the smallest normal float 2.225e-308 (JAX would flush it to zero)
    """
    if x != 0.0 and abs(x) < sys.float_info.min:
        raise ValueError(f"{name} = {x!r} is below the smallest normal float {sys.float_info.min:.4g} "
                         "(JAX would flush it to zero)")


def finite_number(name: str, value) -> float:
    """``value`` as a finite, normal float.

    Parameters
    ----------
    name : str
        The input's name, for the message.
    value : object
        A real number (booleans, strings and complex values are not).

    Returns
    -------
    float

    Raises
    ------
    ValueError
        Naming ``name`` when ``value`` is not a real number, not finite, or subnormal.

    Example
    -------
    >>> finite_number("s", 3)
    3.0
    """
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


N_RANGE = (0.0, 1.0)  # the Chasset–Thirion exponent n of eq. (23) (CT_fourier): open interval


def validate_n(n, allow_zero: bool = False) -> float:
    """The Chasset–Thirion exponent n as a float in the open interval (0, 1).

    Parameters
    ----------
    n : float
        The exponent of G* = G[1 + (iωλ)^n].
    allow_zero : bool
        Accept [0, 1) instead: n = 0 gives the purely elastic power density.

    Returns
    -------
    float

    Raises
    ------
    ValueError
        Naming n when it is not a finite real number in the interval.

    Example
    -------
    >>> validate_n(0.25), validate_n(0, allow_zero=True)
    (0.25, 0.0)
    """
    x = finite_number("n (Chasset–Thirion exponent)", n)
    if not ((0.0 <= x < 1.0) if allow_zero else (0.0 < x < 1.0)):
        rng = "[0, 1) (n = 0: elastic power density only)" if allow_zero else "the open interval (0, 1)"
        raise ValueError(f"n must lie in {rng}, got {n!r}")
    return x
