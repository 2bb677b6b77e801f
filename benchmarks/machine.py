"""The machine record every benchmark writes next to its numbers."""

import os
import platform


def machine() -> dict:
    import jax
    import numpy
    import scipy

    from softridge.linsolve import _pardiso_solver

    cpu = platform.processor()
    try:
        cpu = next(line.split(":", 1)[1].strip() for line in open("/proc/cpuinfo") if line.startswith("model name"))
    except (OSError, StopIteration):
        pass
    return {"cpu": cpu, "cores": os.cpu_count(), "python": platform.python_version(), "jax": jax.__version__,
            "numpy": numpy.__version__, "scipy": scipy.__version__,
            "factorization": "pardiso" if _pardiso_solver() is not None else "superlu"}
