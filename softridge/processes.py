"""Local worker processes for the workflows that run independent work side by side.

`softridge.sweep` runs chains of scenes and `softridge.figures.run_figures` runs figures
on such processes. They are spawned, not forked (JAX is multithreaded, so a fork is
unsafe), and each computes in float64 and loads the kernels others compiled from JAX's
persistent compilation cache (``SOFTRIDGE_COMPILATION_CACHE``).
"""

from __future__ import annotations

import concurrent.futures as cf
import multiprocessing
import numbers
import os
import sys


def check_workers(workers) -> int | None:
    """A number of worker processes: an integer ≥ 1, or None for one per CPU core.

    Parameters
    ----------
    workers : int or None

    Returns
    -------
    int or None

    Raises
    ------
    ValueError
        Naming ``workers``, for anything else (a bool, a float, 0).
    """
    if workers is None:
        return None
    if isinstance(workers, bool) or not isinstance(workers, numbers.Integral) or workers < 1:
        raise ValueError(f"workers must be an integer ≥ 1 or None (one per CPU core), got {workers!r}")
    return int(workers)


def init_worker() -> None:
    """Prepare a worker process: float64 and the persistent compilation cache.

    The user asked for the parallel workflow, so its processes compute in float64 like
    the entry point that started them; the library itself still sets no flag on import.
    """
    from ._config import enable_x64
    from .compilation import enable_compilation_cache

    enable_x64()
    enable_compilation_cache()


def pool_unavailable() -> str | None:
    """Why spawned worker processes cannot start in this process, or None.

    A spawned worker imports the caller's ``__main__`` by name (``python -m``) or by its
    file; without a file (``python -c``, a notebook, the REPL) it does not import it at
    all. A ``__file__`` that is not a file (``<stdin>``) cannot be imported.

    Returns
    -------
    str or None
        The reason, in words, or None when a pool can start.
    """
    main = sys.modules.get("__main__")
    if getattr(getattr(main, "__spec__", None), "name", None):
        return None
    path = getattr(main, "__file__", None)
    if path is None:
        return None
    full = os.path.join(multiprocessing.process.ORIGINAL_DIR or os.getcwd(), path)
    if not os.path.isfile(full):
        return (f"the main script {path!r} is not a file (read from standard input?), so a spawned worker "
                "cannot import it")
    return None


def spawn_pool(workers: int, initializer=init_worker) -> cf.ProcessPoolExecutor:
    """A pool of ``workers`` spawned processes, each prepared by ``initializer``.

    Parameters
    ----------
    workers : int
    initializer : callable, optional
        Run once in each process before its first task (default: `init_worker`).

    Returns
    -------
    concurrent.futures.ProcessPoolExecutor
    """
    return cf.ProcessPoolExecutor(max_workers=workers, mp_context=multiprocessing.get_context("spawn"),
                                  initializer=initializer)
