import os

import jax
import pytest

# The command-line tests run `softridge.cli.main` in this process, and the CLI switches on JAX's
# persistent compilation cache: it would then stay on for every later test (each compilation
# written to disk; in a clean-checkout run JAX crashed serialising one). Tests run without it;
# tests/test_notebooks.py gives its kernels a cache of their own for the session.
os.environ["SOFTRIDGE_COMPILATION_CACHE"] = "off"

# Tests compute in float64, set here explicitly (the library never flips it on import).
jax.config.update("jax_enable_x64", True)


MAPPING_LIMIT = 30_000  # of the kernel's vm.max_map_count = 65,530


@pytest.fixture(scope="module", autouse=True)
def _release_compiled_code():
    """Drop JAX's compiled executables after a test module once the process holds many memory
    mappings. Every XLA CPU executable keeps some: two modules left 14,213 (measured), and the
    whole suite ran past the kernel's limit of 65,530 (vm.max_map_count), where XLA crashed
    compiling (a segmentation fault in the last module, twice on a clean checkout). Dropping
    them after every module instead costs a recompilation per module."""
    yield
    try:
        with open("/proc/self/maps") as maps:
            mappings = sum(1 for _ in maps)
    except OSError:  # not Linux: no such limit to watch
        return
    if mappings > MAPPING_LIMIT:
        import gc

        jax.clear_caches()
        gc.collect()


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
