"""The one place where solver state outlives a call: factorisations, discretisations,
patch recoveries, point locators, line samplings and solutions, bounded in size.

Functions that reuse work take ``cache=`` (default: `default_cache()`). Results never
hold such state: a `RidgeSolution` is a value, and what was built for it (its
discretisation, the last factorised Hessian at its state) is found here by the solution
or mesh it belongs to. Clearing the cache never changes a number, only what is recomputed.
"""

from __future__ import annotations

import collections
import threading

KINDS = ("discretization", "factorization", "coarse_mesh", "recovery", "locator", "sampling", "solution")


class SolverCache:
    """Bounded least-recently-used store of solver state, one section per kind.

    Parameters
    ----------
    max_entries : int
        The most entries kept in each section (the oldest go first). A discretisation
        or factorisation of a default mesh is a few MB.

    Example
    -------
    >>> cache = SolverCache(max_entries=8)
    >>> cache.get("sampling", "key", lambda: 42)
    42
    >>> cache.info()["sampling"]
    1
    >>> cache.clear()
    """

    def __init__(self, max_entries: int = 32):
        if isinstance(max_entries, bool) or not isinstance(max_entries, int) or max_entries < 1:
            raise ValueError(f"max_entries must be an integer ≥ 1, got {max_entries!r}")
        self.max_entries = max_entries
        self._sections = {k: collections.OrderedDict() for k in KINDS}
        self._lock = threading.Lock()

    def _section(self, kind: str):
        if kind not in self._sections:
            raise ValueError(f"kind must be one of {KINDS}, got {kind!r}")
        return self._sections[kind]

    def get(self, kind: str, key, build=None):
        """The entry of ``kind`` under ``key``; else ``build()`` stored there (or None)."""
        section = self._section(kind)
        with self._lock:
            if key in section:
                section.move_to_end(key)
                return section[key]
        if build is None:
            return None
        value = build()
        self.put(kind, key, value)
        return value

    def put(self, kind: str, key, value) -> None:
        """Store ``value`` (evicting the least recently used entry beyond the bound)."""
        section = self._section(kind)
        with self._lock:
            section[key] = value
            section.move_to_end(key)
            while len(section) > self.max_entries:
                section.popitem(last=False)

    def items(self, kind: str) -> list:
        """(key, value) pairs of one section, oldest first."""
        with self._lock:
            return list(self._section(kind).items())

    def clear(self, kind: str | None = None) -> None:
        """Forget everything (or one section)."""
        with self._lock:
            for k in (KINDS if kind is None else (kind,)):
                self._section(k).clear()

    def info(self) -> dict:
        """Entries per section."""
        return {k: len(v) for k, v in self._sections.items()}

    def __repr__(self) -> str:
        return f"SolverCache(max_entries={self.max_entries}, entries={self.info()})"


_DEFAULT = SolverCache()


def default_cache() -> SolverCache:
    """The cache used when a function is given none (clear it with ``default_cache().clear()``)."""
    return _DEFAULT


def resolve_cache(cache) -> SolverCache:
    """``cache``, or the default one for None; TypeError for anything else."""
    if cache is None:
        return _DEFAULT
    if not isinstance(cache, SolverCache):
        raise TypeError(f"cache must be a softridge.SolverCache or None, got {type(cache).__name__}")
    return cache
