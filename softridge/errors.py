"""Exceptions raised by softridge."""

from __future__ import annotations


class SolverError(RuntimeError):
    """A solve did not converge (or a matrix could not be factorised).

    ``diagnostics`` holds what happened and what to try: residual history, Newton
    iterations, the continuation load reached, the scene, and a ``"suggestion"`` that
    ``str()`` appends to the message.

    Parameters
    ----------
    message : str
        What failed.
    diagnostics : dict, optional
        Copied into the ``diagnostics`` attribute (a plain, mutable dict: callers that
        catch the error may add to it before re-raising).
    last_state : ndarray, optional
        The last equilibrium the solver reached (the ``last_state`` attribute), for a
        caller to say what the state was when it stopped; kept out of ``diagnostics``,
        which are printed.

    Example
    -------
    >>> err = SolverError("continuation in γ/γ_s stalled", {"suggestion": "try a finer resolution"})
    >>> str(err)
    'continuation in γ/γ_s stalled Suggestion: try a finer resolution'
    """

    def __init__(self, message: str, diagnostics: dict | None = None, last_state=None):
        self.message = message
        self.diagnostics = dict(diagnostics or {})
        self.last_state = last_state
        super().__init__(message)

    def __str__(self) -> str:  # the suggestion as it stands (callers may refine it)
        hint = self.diagnostics.get("suggestion")
        return self.message + (f" Suggestion: {hint}" if hint else "")


class CacheWriteError(OSError):
    """A sweep's cache directory cannot be written (read-only, not creatable, disk full).

    An ``OSError`` (the command line exits with code 2); the message starts with
    ``cache_dir`` and names the directory. Entries written before stay valid: every
    file is written under a temporary name and renamed.

    Parameters
    ----------
    message : str
        What failed, naming the directory.

    Example
    -------
    >>> str(CacheWriteError("cache_dir: cannot write to '/ro': Read-only file system"))
    "cache_dir: cannot write to '/ro': Read-only file system"
    """


class ParallelFallbackWarning(RuntimeWarning):
    """`softridge.sweep` could not start worker processes and ran in the calling process.

    Spawned workers import the caller's main script; that fails for a script read from
    standard input, and for a script that calls the sweep outside
    ``if __name__ == "__main__":``. Pass ``workers=1`` to run in one process silently.

    Example
    -------
    >>> import warnings
    >>> with warnings.catch_warnings(record=True) as w:
    ...     warnings.simplefilter("always")
    ...     warnings.warn("running in one process", ParallelFallbackWarning)
    >>> w[0].category.__name__
    'ParallelFallbackWarning'
    """
