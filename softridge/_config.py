"""The one explicit place where softridge asks JAX for float64."""

from __future__ import annotations


def enable_x64() -> None:
    """Switch JAX to float64, process-wide.

    softridge computes in float64 but never changes JAX's configuration on import; call
    this once, before the first JAX array is created (or set ``JAX_ENABLE_X64=1``). The
    solvers raise RuntimeError when it has not been done.

    Example
    -------
    >>> enable_x64()
    >>> import jax
    >>> jax.config.jax_enable_x64
    True
    """
    import jax

    jax.config.update("jax_enable_x64", True)
