"""Reflection models: how much light one point reflects towards the viewer.

This is the one place where reflection equations live. The renderer's kernels, the worked
examples, the explain-a-pixel trace and the lessons all call these functions.

Every vector argument is a unit ``(3,) float64`` array in world space:
``n`` the surface normal, ``l`` towards the light, ``v`` towards the viewer.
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
    """``a / |a|``; the zero vector stays zero (a degenerate input has no direction)."""
    length = np.sqrt(dot(a, a))
    if length == 0.0:
        return np.zeros(3)
    return a / length


@njit(cache=True)
def reflect(l, n):
    """Mirror direction of ``l`` about ``n``: ``R = 2 (N·L) N − L``."""
    return 2.0 * dot(n, l) * n - l


@njit(cache=True)
def halfway(l, v):
    """Blinn's half vector ``H = normalize(L + V)``, midway between light and viewer."""
    return normalize(l + v)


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


# Selectors of cook_torrance_brdf's terms (ints, so kernels can take them).
D_BECKMANN, D_GGX = 0, 1
G_COOK_TORRANCE, G_SMITH_GGX = 0, 1
DENOM_PI, DENOM_FOUR = 0, 1


@njit(cache=True)
def beckmann(n_dot_h, m):
    """Beckmann's facet-slope distribution ``D = exp(−tan²α / m²) / (π m² cos⁴α)``, ``cos α = N·H``.

    ``m`` is the RMS slope of the microfacets. With the ``1/π`` the lobe is normalised:
    ``∫ D (N·H) dω = 1`` over the hemisphere. Facets cannot face away: 0 for ``N·H ≤ 0``.
    """
    if n_dot_h <= 0.0:
        return 0.0
    cos2 = n_dot_h * n_dot_h
    return np.exp((cos2 - 1.0) / (cos2 * m * m)) / (np.pi * m * m * cos2 * cos2)


@njit(cache=True)
def ggx(n_dot_h, alpha):
    """The GGX (Trowbridge-Reitz) distribution ``D = α² / (π ((N·H)² (α² − 1) + 1)²)``.

    Normalised like :func:`beckmann`, with a longer tail; 0 for ``N·H ≤ 0``.
    """
    if n_dot_h <= 0.0:
        return 0.0
    a2 = alpha * alpha
    denominator = n_dot_h * n_dot_h * (a2 - 1.0) + 1.0
    return a2 / (np.pi * denominator * denominator)


@njit(cache=True)
def schlick_fresnel(cos_theta, f0):
    """Schlick's approximation of Fresnel reflectance, ``F = f0 + (1 − f0)(1 − cos θ)^5``.

    ``f0`` is the reflectance at normal incidence; towards grazing angles every surface becomes
    a mirror (F → 1). ``cos θ`` is clamped to [0, 1].
    """
    c = min(max(cos_theta, 0.0), 1.0)
    return f0 + (1.0 - f0) * (1.0 - c) ** 5


@njit(cache=True)
def cook_torrance_geometry(n_dot_l, n_dot_v, n_dot_h, v_dot_h):
    """Cook and Torrance's V-groove masking and shadowing,
    ``G = min(1, 2(N·H)(N·V)/(V·H), 2(N·H)(N·L)/(V·H))``.

    The second term is the share of a facet the viewer still sees past the neighbouring groove
    wall, the third the share the light still reaches. 0 when ``V·H ≤ 0``.
    """
    if v_dot_h <= 0.0:
        return 0.0
    masked = 2.0 * n_dot_h * n_dot_v / v_dot_h
    shadowed = 2.0 * n_dot_h * n_dot_l / v_dot_h
    return max(min(1.0, masked, shadowed), 0.0)


@njit(cache=True)
def _smith_ggx_g1(n_dot_x, alpha):
    """Smith's one-sided GGX term ``G1 = 2(N·X) / ((N·X) + √(α² + (1 − α²)(N·X)²))``."""
    if n_dot_x <= 0.0:
        return 0.0
    a2 = alpha * alpha
    return 2.0 * n_dot_x / (n_dot_x + np.sqrt(a2 + (1.0 - a2) * n_dot_x * n_dot_x))


@njit(cache=True)
def cook_torrance_brdf(n, l, v, roughness, f0, distribution, geometry, denominator):
    """The Cook-Torrance specular BRDF ``ρs = F·D·G / (k (N·V)(N·L))``.

    - ``F``: :func:`schlick_fresnel` at ``cos θ = V·H`` with ``f0``.
    - ``D``: ``distribution`` :data:`D_BECKMANN` (0, :func:`beckmann`, ``m = roughness``) or
      :data:`D_GGX` (1, :func:`ggx`, ``α = roughness``).
    - ``G``: ``geometry`` :data:`G_COOK_TORRANCE` (0, :func:`cook_torrance_geometry`) or
      :data:`G_SMITH_GGX` (1, Smith's ``G1(N·L)·G1(N·V)`` for GGX, ``α = roughness``).
    - ``k``: ``denominator`` :data:`DENOM_PI` (0, ``k = π``, the form document 000 prints) or
      :data:`DENOM_FOUR` (1, ``k = 4``, from the Jacobian ``dω_h = dω_l / (4 V·H)`` between
      half-vector and light directions, the form used today).

    0 when the light or the viewer is below the surface (``N·L ≤ 0`` or ``N·V ≤ 0``).
    """
    n_dot_l = dot(n, l)
    n_dot_v = dot(n, v)
    if n_dot_l <= 0.0 or n_dot_v <= 0.0:
        return 0.0
    h = halfway(l, v)
    n_dot_h = dot(n, h)
    v_dot_h = dot(v, h)
    d = ggx(n_dot_h, roughness) if distribution == D_GGX else beckmann(n_dot_h, roughness)
    if geometry == G_SMITH_GGX:
        g = _smith_ggx_g1(n_dot_l, roughness) * _smith_ggx_g1(n_dot_v, roughness)
    else:
        g = cook_torrance_geometry(n_dot_l, n_dot_v, n_dot_h, v_dot_h)
    k = np.pi if denominator == DENOM_PI else 4.0
    return schlick_fresnel(v_dot_h, f0) * d * g / (k * n_dot_v * n_dot_l)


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
