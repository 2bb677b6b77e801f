"""JAX's persistent compilation cache: compile softridge's kernels once per machine.

Every new process (a CLI call, a sweep worker, a figure script, a test module) would
otherwise compile the energy, residual, Hessian and β kernels again for each mesh size.
The command line, sweep workers and the figure runner switch the cache on; in a notebook
or script call `enable_compilation_cache()` once. The library itself never changes JAX's
configuration on import.

``SOFTRIDGE_COMPILATION_CACHE`` chooses: unset → the per-user directory
(``$XDG_CACHE_HOME/softridge/jax``, default ``~/.cache/softridge/jax``), a path → that
directory, ``off`` → no persistent cache.
"""

from __future__ import annotations

import os
from pathlib import Path

ENV = "SOFTRIDGE_COMPILATION_CACHE"
OFF = ("off", "0", "false", "no", "none")


def default_directory() -> Path:
    """The per-user cache directory: ``$XDG_CACHE_HOME/softridge/jax`` (``~/.cache/…``)."""
    base = os.environ.get("XDG_CACHE_HOME") or os.path.join(os.path.expanduser("~"), ".cache")
    return Path(base) / "softridge" / "jax"


def enable_compilation_cache(directory=None) -> Path | None:
    """Keep JAX's compiled kernels on disk, so later processes load instead of compile.

    Parameters
    ----------
    directory : str or Path, optional
        Where; default ``$SOFTRIDGE_COMPILATION_CACHE`` or `default_directory()`.

    Returns
    -------
    Path or None
        The directory in use, or None when ``SOFTRIDGE_COMPILATION_CACHE=off`` (and no
        directory was given) or the directory cannot be created (the cache is then
        simply not used: compilation still works).

    Example
    -------
    >>> import softridge
    >>> softridge.enable_compilation_cache("/tmp/softridge-jax")   # doctest: +SKIP
    PosixPath('/tmp/softridge-jax')
    """
    import jax

    env = os.environ.get(ENV)
    if directory is None and env is not None and env.strip().lower() in OFF:
        return None
    path = Path(directory or env or default_directory()).expanduser()
    try:
        path.mkdir(parents=True, exist_ok=True)
    except OSError:
        return None
    jax.config.update("jax_compilation_cache_dir", str(path))
    # every kernel counts: the small ones are the many (one per mesh size and level)
    jax.config.update("jax_persistent_cache_min_compile_time_secs", 0.0)
    jax.config.update("jax_persistent_cache_min_entry_size_bytes", -1)
    return path
