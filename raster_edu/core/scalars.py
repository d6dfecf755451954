"""``larger``, ``smaller`` and ``clamp``: the compiled code's ``max``, ``min`` and ``min(max(·))``.

Numba builds the built-in ``max``, ``min`` and ``int`` of compiled code as functions of their
own, once per argument types *and* per kind of caller — thirty small compiles, about two seconds
of the first compile. These two helpers are compiled once per argument types for every caller
(and LLVM pastes them into each caller); ``np.int64(x)`` stands for ``int(x)``, which Numba turns
into a single machine instruction. Both give what ``max``/``min`` give: the first argument
unless the second is strictly larger (smaller).
"""

from __future__ import annotations

from raster_edu.core.workers import helper


@helper
def larger(a, b):
    """``max(a, b)``."""
    return b if b > a else a


@helper
def smaller(a, b):
    """``min(a, b)``."""
    return b if b < a else a


@helper
def clamp(x, low, high):
    """``x`` held in ``[low, high]``: ``min(max(x, low), high)``."""
    return smaller(larger(x, low), high)
