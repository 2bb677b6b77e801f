"""JAX's persistent compilation cache: compile softridge's kernels once per machine.

Every new process (a CLI call, a sweep worker, a figure script, a test module) would
otherwise compile the energy, residual, Hessian and β kernels again for each mesh size.
The command line, sweep workers and the figure runner switch the cache on; in a notebook
or script call `enable_compilation_cache()` once. The library itself never changes JAX's
configuration on import.

The persistent cache keeps compiled code, but each process would still trace and lower
every kernel again for each mesh size (most of a cold solve once compilation is cached):
`traced_once` keeps the lowered module of the Newton kernels beside it (`jax.export`).

``SOFTRIDGE_COMPILATION_CACHE`` chooses: unset → the per-user directory
(``$XDG_CACHE_HOME/softridge/jax``, default ``~/.cache/softridge/jax``), a path → that
directory, ``off`` → no persistent cache.
"""

from __future__ import annotations

import contextlib
import functools
import hashlib
import math
import os
import threading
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


def to_device(x, dtype=None):
    """A numpy array (or scalar) as a JAX array, by a plain transfer.

    ``jnp.asarray`` of a numpy array compiles a copy kernel for each new shape and dtype
    (one XLA executable each, traced and lowered even when the persistent cache holds it);
    `jax.device_put` of the numpy array compiles nothing.

    Parameters
    ----------
    x : array_like
    dtype : numpy dtype, optional
        Converted in numpy, before the transfer.

    Returns
    -------
    jax.Array

    Example
    -------
    >>> import numpy as np
    >>> to_device(np.arange(3), np.int32).dtype
    dtype('int32')
    """
    import jax
    import numpy as np

    return jax.device_put(np.asarray(x, dtype=dtype))


EXPORTED = "softridge-exported"  # the sub-directory of traced and lowered modules


def exported_directory() -> Path | None:
    """Where `traced_once` keeps its modules: beside JAX's persistent cache, None when it is off."""
    import jax

    directory = jax.config.jax_compilation_cache_dir
    return Path(directory) / EXPORTED if directory else None


@functools.cache
def _source_digest() -> str:
    """sha256 of softridge's sources and JAX's version: a changed kernel is traced anew."""
    import jax

    digest = hashlib.sha256(jax.__version__.encode())
    for path in sorted(Path(__file__).parent.rglob("*.py")):
        digest.update(path.read_bytes())
    return digest.hexdigest()


def traced_once(fun, *, static_argnames: tuple[str, ...] = ()):
    """`jax.jit` of ``fun``, whose traced and lowered module lives in the persistent cache.

    With the persistent compilation cache on (`enable_compilation_cache`), the first call
    for each structure, shape, dtype and static arguments exports the module
    (`jax.export`) into ``<cache>/softridge-exported``; later processes load it instead
    of tracing and lowering ``fun`` again, and find its compiled code in the cache. The
    wrapper is for evaluation only (its exported module is not differentiated): keep
    ``fun`` itself for `jax.grad` and friends. With the cache off, or where ``fun``
    cannot be exported, it is ``jax.jit(fun)``; a damaged file is exported again, and
    where none can be written the module serves this process only.

    Parameters
    ----------
    fun : callable
        Arrays (and pytrees of arrays) in, one pytree of arrays out.
    static_argnames : tuple of str
        Keyword arguments that are compile-time constants (as for `jax.jit`).

    Returns
    -------
    callable
        Same signature and values as ``jax.jit(fun, static_argnames=…)``.

    Example
    -------
    >>> import jax.numpy as jnp
    >>> square = traced_once(lambda x: x * x)
    >>> float(square(jnp.float32(3.0)))
    9.0
    """
    import jax
    import numpy as np

    # an already jitted ``fun`` is called as it is: its compiled code is shared with every
    # other caller (a jit around it would compile the same kernel a second time)
    jitted = fun if hasattr(fun, "lower") else jax.jit(fun, static_argnames=static_argnames)
    loaded: dict = {}  # (structure, shapes, statics) → the callable of its exported module
    name = f"{getattr(fun, '__module__', '')}.{getattr(fun, '__qualname__', repr(fun))}"

    @functools.wraps(fun)
    def call(*args, **kwargs):
        directory = exported_directory()
        if directory is None:
            return jitted(*args, **kwargs)
        statics = tuple(sorted((k, kwargs.pop(k)) for k in static_argnames if k in kwargs))
        leaves, tree = jax.tree_util.tree_flatten((args, kwargs))
        leaves = [x if isinstance(x, jax.Array) else np.asarray(x) for x in leaves]  # floats → float64
        key = (tree, tuple((x.shape, x.dtype) for x in leaves), statics)
        target = loaded.get(key)
        if target is None:
            target = loaded[key] = _exported(jitted, name, tree, leaves, dict(statics), directory)
        return target(*leaves)

    return call


def _exported(jitted, name, tree, leaves, statics, directory: Path):
    """The callable of ``jitted``'s exported module: loaded from ``directory``, else exported there."""
    import jax
    from jax import export

    def flat(*xs):
        args, kwargs = jax.tree_util.tree_unflatten(tree, xs)
        return jitted(*args, **kwargs, **statics)

    flat.__name__ = flat.__qualname__ = name.rsplit(".", 1)[-1]  # JAX's logs name the kernel
    shapes = [jax.ShapeDtypeStruct(x.shape, x.dtype) for x in leaves]
    spec = f"{name}|{tree}|{[(s.shape, str(s.dtype)) for s in shapes]}|{sorted(statics.items())}|{_source_digest()}"
    path = directory / (hashlib.sha256(spec.encode()).hexdigest() + ".bin")
    try:
        module = export.deserialize(bytearray(path.read_bytes()))
    except Exception:  # none yet, or a truncated or foreign file: export (again, over it)
        module = None
    if module is None:
        try:
            module = export.export(jax.jit(flat))(*shapes)
            data = module.serialize()
        except Exception:  # nothing to keep (or no flatbuffers): the plain jit
            return flat
        part = path.with_suffix(f".{os.getpid()}.{threading.get_ident()}.part")  # threads export side by side too
        try:
            path.parent.mkdir(parents=True, exist_ok=True)
            part.write_bytes(data)
            os.replace(part, path)  # a reader sees the whole file or none
        except OSError:  # read-only or full: nothing kept, nothing left half-written
            with contextlib.suppress(OSError):
                part.unlink()
    return jax.jit(module.call)


def bucket(size: int, per_octave: int = 4) -> int:
    """The size bucket of ``size``: the smallest m·2^k ≥ size with m in [per_octave, 2·per_octave).

    Arrays padded to their bucket let meshes of similar size share one compiled kernel
    (a new shape is a new compilation); the padding costs at most 1/per_octave of the
    size (25 % by default).

    Parameters
    ----------
    size : int
        ≥ 0.
    per_octave : int
        Buckets per factor 2.

    Returns
    -------
    int

    Example
    -------
    >>> [bucket(n) for n in (3, 9, 10, 1000, 1024, 1025)]
    [4, 10, 10, 1024, 1024, 1280]
    """
    if size <= per_octave:
        return per_octave if size > 0 else 0
    shift = max(int(size - 1).bit_length() - per_octave.bit_length(), 0)
    step = 1 << shift
    return -(-int(size) // step) * step


def bucket_following(size: int, leader: int, ratio: float) -> int:
    """A size bucket tied to another one: ⌈ratio · leader⌉, or ``bucket(size)`` beyond it.

    Sizes that grow in proportion with a leading one (the unknowns, Hessian slots or
    recovery entries of a mesh with its elements or nodes) padded this way change
    bucket only with the leader, so that meshes of one leading bucket share every
    padded shape rather than some of them. ``ratio`` is the largest ratio expected.

    Parameters
    ----------
    size : int
        ≥ 0.
    leader : int
        The leading size's bucket.
    ratio : float
        The largest size/leader expected.

    Returns
    -------
    int
        ≥ size.

    Example
    -------
    >>> bucket_following(450, 100, 4.9), bucket_following(500, 100, 4.9)
    (490, 512)
    """
    cap = math.ceil(ratio * leader)
    return cap if size <= cap else bucket(size)
