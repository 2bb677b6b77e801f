"""Input checks shared by the vectorised JAX functions (linear theory, asymptotics, units):
name the offending input and its allowed range before any compute."""

from __future__ import annotations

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
