"""Vector helpers for 3-vectors: dot and cross products, normalising, mirroring, halfway vectors.

Arguments are ``(3,)`` float64 arrays or 3-tuples; results are 3-tuples (or a float), never new
arrays: inside a compiled kernel a tuple lives in registers, while every new array is a heap
allocation — at a million pixels that is the difference between 60 ms and 700 ms. Every
function here is a :func:`raster_edu.core.workers.helper`, callable from kernels and from Python.
"""

from __future__ import annotations

import numpy as np

from raster_edu.core.workers import helper


@helper
def dot(a, b):
    """``a · b`` of two 3-vectors."""
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]


@helper(inline=True)
def inverse_length(squared):
    """``1 / |a|`` from ``|a|² > 0``, as ``|a| · (1/|a|²)``: the square root and the division
    depend only on ``|a|²``, so the processor works on both at once instead of waiting for the
    root before it divides (a Phong pixel normalises four vectors in one chain). Near the
    smallest doubles, where ``1/|a|²`` would overflow, ``1 / |a|`` itself."""
    if squared > 1e-300:
        return np.sqrt(squared) * (1.0 / squared)
    return 1.0 / np.sqrt(squared)


@helper
def normalize(a):
    """``a / |a|`` as a 3-tuple; the zero vector stays zero (a degenerate input has no direction)."""
    squared = dot(a, a)
    if squared == 0.0:
        return (0.0, 0.0, 0.0)
    inverse = inverse_length(squared)
    return (a[0] * inverse, a[1] * inverse, a[2] * inverse)


@helper
def cross(a, b):
    """``a × b`` as a 3-tuple (right-handed: x × y = z)."""
    return (a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0])


@helper
def subtract(a, b):
    """``a − b`` as a 3-tuple."""
    return (a[0] - b[0], a[1] - b[1], a[2] - b[2])


@helper
def reflect(l, n):
    """Mirror direction of ``l`` about the unit vector ``n``, as a 3-tuple: ``R = 2 (N·L) N − L``."""
    twice = 2.0 * dot(n, l)
    return (twice * n[0] - l[0], twice * n[1] - l[1], twice * n[2] - l[2])


@helper
def halfway(l, v):
    """Blinn's half vector ``H = normalize(L + V)`` (a 3-tuple), midway between light and viewer."""
    return normalize((l[0] + v[0], l[1] + v[1], l[2] + v[2]))
