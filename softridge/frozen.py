"""An immutable, picklable mapping for the diagnostics that results carry."""

from __future__ import annotations

from collections.abc import Mapping


def freeze(value):
    """``value`` with every mapping turned into a `FrozenDict` and every list into a tuple.

    Recursive; other values are returned as they are.

    Parameters
    ----------
    value : object

    Returns
    -------
    object

    Example
    -------
    >>> freeze({"a": [1, {"b": 2}]})
    FrozenDict({'a': (1, FrozenDict({'b': 2}))})
    """
    if isinstance(value, Mapping):
        return FrozenDict({k: freeze(v) for k, v in value.items()})
    if isinstance(value, (list, tuple)):
        return tuple(freeze(v) for v in value)
    return value


def thaw(value):
    """The inverse of `freeze`, for JSON: mappings → dicts, tuples and lists → lists.

    Parameters
    ----------
    value : object

    Returns
    -------
    object

    Example
    -------
    >>> thaw(freeze({"a": [1, {"b": 2}]}))
    {'a': [1, {'b': 2}]}
    """
    if isinstance(value, Mapping):
        return {k: thaw(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [thaw(v) for v in value]
    return value


class FrozenDict(Mapping):
    """A read-only dict (results are values: nothing a caller does changes them).

    Hashable, picklable, equal to any mapping with the same items; ``d | other``
    returns a new FrozenDict.

    Parameters
    ----------
    data : mapping or iterable of pairs, optional
        The items (copied).

    Raises
    ------
    TypeError
        On item assignment (``d[key] = value``: there is no ``__setitem__``).
    AttributeError
        On attribute assignment.

    Example
    -------
    >>> d = FrozenDict({"a": 1})
    >>> d["a"], dict(d)
    (1, {'a': 1})
    """

    __slots__ = ("_data",)

    def __init__(self, data=()):
        object.__setattr__(self, "_data", dict(data))

    def __getitem__(self, key):
        return self._data[key]

    def __iter__(self):
        return iter(self._data)

    def __len__(self):
        return len(self._data)

    def __setattr__(self, name, value):
        raise AttributeError("FrozenDict is read-only")

    def __or__(self, other):
        return FrozenDict({**self._data, **dict(other)})

    def __repr__(self):
        return f"FrozenDict({self._data!r})"

    def __reduce__(self):
        return (FrozenDict, (self._data,))

    def __eq__(self, other):
        return isinstance(other, Mapping) and dict(self._data) == dict(other)

    def __hash__(self):
        return hash(tuple(sorted(self._data.items(), key=repr)))


def readonly(*arrays) -> None:
    """Make module-level constant tables read-only, so that a stray in-place write fails loudly.

    Parameters
    ----------
    *arrays : ndarray
        Set to ``writeable = False`` in place.

    Example
    -------
    >>> import numpy as np
    >>> table = np.zeros(3)
    >>> readonly(table)
    >>> table.flags.writeable
    False
    """
    for a in arrays:
        a.flags.writeable = False
