"""Reflection models: how much light one point reflects towards the viewer.

This is the one place where reflection equations live. The renderer's kernels, the worked
examples, the explain-a-pixel trace and the lessons all call these functions.

Every vector argument is a unit vector in world space, a ``(3,) float64`` array or a 3-tuple:
``n`` the surface normal, ``l`` towards the light, ``v`` towards the viewer. The vector helpers
return 3-tuples, not arrays: inside a compiled kernel a tuple lives in registers, while every new
array is a heap allocation — at a million pixels that is the difference between 60 ms and 700 ms.
Each model returns two dimensionless factors that the lighting equation
(:func:`raster_edu.lighting.light_terms`) multiplies by ``kd · C`` and ``ks · S``::

    c = ka·I_a·C + Σ_l att_l · spot_l · I_l · (kd·C·diffuse_l + ks·S·specular_l)

The functions are Numba-compiled but callable from plain Python with numpy arrays.
"""

from __future__ import annotations

import numpy as np
from numba import njit

# Model identifiers passed into the kernels (strings stay in the Python layer).
LAMBERT, PHONG, BLINN_PHONG = 0, 1, 2
MODELS = {"lambert": LAMBERT, "phong": PHONG, "blinn-phong": BLINN_PHONG}

# Layout of the material parameter vector handed to kernels.
P_SHININESS = 0
N_PARAMS = 1


@njit(cache=True)
def dot(a, b):
    """``a · b`` of two ``(3,)`` vectors."""
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]


@njit(cache=True)
def normalize(a):
    """``a / |a|`` as a 3-tuple; the zero vector stays zero (a degenerate input has no direction)."""
    length = np.sqrt(dot(a, a))
    if length == 0.0:
        return (0.0, 0.0, 0.0)
    return (a[0] / length, a[1] / length, a[2] / length)


@njit(cache=True)
def reflect(l, n):
    """Mirror direction of ``l`` about ``n``, as a 3-tuple: ``R = 2 (N·L) N − L``."""
    twice = 2.0 * dot(n, l)
    return (twice * n[0] - l[0], twice * n[1] - l[1], twice * n[2] - l[2])


@njit(cache=True)
def halfway(l, v):
    """Blinn's half vector ``H = normalize(L + V)`` (a 3-tuple), midway between light and viewer."""
    return normalize((l[0] + v[0], l[1] + v[1], l[2] + v[2]))


@njit(cache=True)
def lambert(n, l):
    """Lambert's cosine law, the diffuse factor of every model here: ``max(N·L, 0)``.

    A surface tilted away from the light intercepts less of it per unit area; light from
    behind (N·L < 0) does not reach it at all.
    """
    return max(dot(n, l), 0.0)


@njit(cache=True)
def phong(n, l, v, shininess):
    """Phong's specular factor (Bui Tuong Phong, 1975): ``max(R·V, 0)^n``, ``R = 2(N·L)N − L``.

    Zero where ``N·L ≤ 0``: a light behind the surface makes no highlight. ``0^0`` is taken as 1
    (shininess 0 makes the highlight cover the whole lit side).
    """
    if dot(n, l) <= 0.0:
        return 0.0
    return max(dot(reflect(l, n), v), 0.0) ** shininess


@njit(cache=True)
def blinn_phong(n, l, v, shininess):
    """Blinn's specular factor (Jim Blinn, 1977): ``max(N·H, 0)^n``, ``H = normalize(L + V)``.

    Zero where ``N·L ≤ 0``. For the same highlight size as Phong's ``n`` it needs about ``4n``,
    because the angle between N and H is about half the angle between R and V.
    """
    if dot(n, l) <= 0.0:
        return 0.0
    return max(dot(n, halfway(l, v)), 0.0) ** shininess


@njit(cache=True)
def reflection_factors(model, n, l, v, params):
    """``(diffuse, specular)`` factors of ``model`` (an id from :data:`MODELS`).

    ``params`` is the material parameter vector (layout ``P_*`` above).
    """
    diffuse = lambert(n, l)
    if model == PHONG:
        return diffuse, phong(n, l, v, params[P_SHININESS])
    if model == BLINN_PHONG:
        return diffuse, blinn_phong(n, l, v, params[P_SHININESS])
    return diffuse, 0.0
