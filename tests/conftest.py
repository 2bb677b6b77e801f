import jax
import pytest

# Tests compute in float64, set here explicitly (the library never flips it on import).
jax.config.update("jax_enable_x64", True)


@pytest.fixture(scope="session")
def solve():
    """Memoised solve_ridge: scenes shared between tests are solved once."""
    import softridge

    cache = {}

    def _solve(s, theta, resolution="coarse", **kw):
        key = (s, theta, resolution, tuple(sorted(kw.items())))
        if key not in cache:
            cache[key] = softridge.solve_ridge(s, theta, resolution=resolution, **kw)
        return cache[key]

    return _solve
