"""What a validated scene looked like when it was checked, so that it need not be checked again.

``render()`` checks the scene it is given every time: a :class:`~raster_edu.scene.schema.Scene`'s
dicts can be changed after they were validated (``scene.render["pcf"] = 2``), and no renderer may
draw a value that was never checked. Validating the whole scene again costs milliseconds of
Python, more than rendering a small image takes. Instead, a Scene keeps a deep copy of its values
as validated (:func:`snapshot`) and compares them with its values now (:func:`same`): the
comparison is exact (types included, so ``True`` does not pass for ``1``) and takes microseconds.
"""

from __future__ import annotations

import copy

import numpy as np

# The plain values a scene file can hold; anything else in a scene's dicts is compared by
# identity of type and ``==`` after these.
_SCALARS = (str, int, float, bool, type(None))


def snapshot(values):
    """A deep copy of ``values`` that later changes to ``values`` cannot reach."""
    return copy.deepcopy(values)


def same(now, then) -> bool:
    """True when ``now`` holds exactly the values of ``then``: the same types, keys, lengths and
    values all the way down (floats by ``==``, arrays by shape, dtype and values)."""
    kind = type(now)
    if kind is not type(then):
        return False
    if kind is float or kind is str:  # most of a scene's values: the short way
        return now == then
    if kind is dict:
        return now.keys() == then.keys() and all(same(now[key], then[key]) for key in now)
    if kind is list or kind is tuple:
        return len(now) == len(then) and all(same(a, b) for a, b in zip(now, then))
    if kind is np.ndarray:
        return now.shape == then.shape and now.dtype == then.dtype and bool(np.array_equal(now, then))
    return bool(now == then)


def changes_key(changes) -> tuple | None:
    """A hashable key for a dict of dotted-key changes whose values are plain (strings, numbers,
    booleans, lists of them), types included; None when some value is not plain (such changes
    are not remembered)."""
    items = []
    for dotted, value in changes.items():
        frozen = _frozen(value)
        if frozen is None or not isinstance(dotted, str):
            return None
        items.append((dotted, frozen))
    return tuple(sorted(items))


def _frozen(value):
    if isinstance(value, _SCALARS):
        return (type(value).__name__, value)
    if isinstance(value, (list, tuple)):
        parts = [_frozen(v) for v in value]
        return None if any(p is None for p in parts) else (type(value).__name__, tuple(parts))
    return None
