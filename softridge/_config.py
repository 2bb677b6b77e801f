"""The one explicit place where softridge asks JAX for float64."""

from __future__ import annotations


def enable_x64() -> None:
    """Switch JAX to float64 (process-wide). Call once, before creating arrays."""
    import jax

    jax.config.update("jax_enable_x64", True)
