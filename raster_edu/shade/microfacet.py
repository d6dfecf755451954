"""The pieces of the Cook-Torrance microfacet model, and the material values behind them.

A rough surface is modelled as tiny mirror facets. The specular BRDF
(:func:`raster_edu.shade.reflection.cook_torrance_brdf`) multiplies three terms, each a function of
cosines between N, L, V and the halfway vector H:

- ``D``, the *distribution*: how many facets face along H (:func:`beckmann`, :func:`ggx`);
- ``F``, the *Fresnel* reflectance of one facet (:func:`schlick_fresnel`), set by ``f0``, its
  reflectance at normal incidence (:func:`f0_from_ior`; metals: :func:`metallic_material`);
- ``G``, the *geometry* (masking-shadowing) term: the share of those facets that neither
  hides from the viewer nor lies in another facet's shadow (:func:`cook_torrance_geometry`,
  :func:`smith_ggx_geometry`).
"""

from __future__ import annotations

import numpy as np

from raster_edu.core.scalars import clamp, larger, smaller
from raster_edu.core.workers import helper
from raster_edu.scene.choices import DENOMINATORS, DISTRIBUTIONS, GEOMETRIES

# Selectors of the Cook-Torrance terms (see :func:`raster_edu.shade.reflection.cook_torrance_brdf`).
# (the names a scene file uses live in raster_edu.scene.choices).
D_BECKMANN, D_GGX = DISTRIBUTIONS["beckmann"], DISTRIBUTIONS["ggx"]
G_COOK_TORRANCE, G_SMITH_GGX = GEOMETRIES["cook-torrance"], GEOMETRIES["smith-ggx"]
DENOM_PI, DENOM_FOUR = DENOMINATORS["pi"], DENOMINATORS["four"]


@helper
def beckmann(n_dot_h, m):
    """Beckmann's microfacet distribution ``D = exp(−tan²α / m²) / (π m² cos⁴α)``.

    ``α`` is the angle between N and H (``cos α = n_dot_h``), ``m`` the RMS slope of the
    facets (Beckmann & Spizzichino 1963, as used by Cook & Torrance 1982, eq. in §3). Normalised so that
    ``∫ D cos α dω = 1`` over the hemisphere; zero for ``n_dot_h ≤ 0`` (facets facing away).
    """
    if n_dot_h <= 0.0:
        return 0.0
    cos2 = n_dot_h * n_dot_h
    tan2 = (1.0 - cos2) / cos2
    return np.exp(-tan2 / (m * m)) / (np.pi * m * m * cos2 * cos2)


@helper
def ggx(n_dot_h, alpha):
    """GGX / Trowbridge-Reitz distribution ``D = α² / (π ((N·H)²(α² − 1) + 1)²)``.

    Trowbridge & Reitz 1975; named GGX by Walter et al. 2007, "Microfacet Models for Refraction
    through Rough Surfaces", eq. 33. Normalised like :func:`beckmann`; zero for ``n_dot_h ≤ 0``.
    """
    if n_dot_h <= 0.0:
        return 0.0
    a2 = alpha * alpha
    t = n_dot_h * n_dot_h * (a2 - 1.0) + 1.0
    return a2 / (np.pi * t * t)


@helper
def schlick_fresnel(cos_theta, f0):
    """Schlick's Fresnel approximation ``F = f0 + (1 − f0)(1 − cos θ)^5``.

    Schlick 1994, "An Inexpensive BRDF Model for Physically-based Rendering". ``f0`` is the
    reflectance at normal incidence; ``cos θ`` is clamped to [0, 1].
    """
    c = clamp(cos_theta, 0.0, 1.0)
    return f0 + (1.0 - f0) * (1.0 - c) ** 5


@helper
def fresnel_dielectric(cos_theta, eta):
    """The exact Fresnel reflectance of unpolarised light at a dielectric boundary.

    ``cos θ`` is the cosine of the angle of incidence (clamped to [0, 1]) and ``eta`` the ratio of
    the refractive indices, far side over near side. With ``g² = η² − 1 + cos²θ``::

        F = ½ · (g − c)²/(g + c)² · (1 + (c(g + c) − 1)² / (c(g − c) + 1)²),   c = cos θ

    (Fresnel's equations averaged over both polarisations, in the form Cook & Torrance 1982 print).
    ``g² < 0`` is total internal reflection (light inside the denser medium): ``F = 1``. At normal
    incidence ``F = ((η − 1)/(η + 1))²``, :func:`f0_from_ior`.
    """
    c = clamp(cos_theta, 0.0, 1.0)
    g2 = eta * eta - 1.0 + c * c
    if g2 < 0.0:
        return 1.0
    g = np.sqrt(g2)
    if g + c == 0.0:
        return 1.0  # grazing light on a boundary of equal indices: nothing to divide by
    a = (g - c) / (g + c)
    b = (c * (g + c) - 1.0) / (c * (g - c) + 1.0)
    return 0.5 * a * a * (1.0 + b * b)


@helper
def gaussian_facets(n_dot_h, m, norm):
    """Torrance & Sparrow's facet distribution: facet slope angles Gaussian about the normal,
    ``D = exp(−(α/m)²) / K``, ``α = ∠(N, H)`` in radians, ``m`` its width (``roughness``).

    Torrance & Sparrow 1967 took the facets' angles to the mean surface as normally distributed;
    ``K = 2π ∫₀^{π/2} exp(−(α/m)²) cos α sin α dα`` (:func:`gaussian_facets_norm`) makes
    ``∫ D (N·H) dω = 1`` over the hemisphere, as every microfacet distribution here must.
    """
    if n_dot_h <= 0.0:
        return 0.0
    angle = np.arccos(smaller(n_dot_h, 1.0))
    return np.exp(-((angle / m) ** 2)) / norm


def gauss_legendre(count: int) -> tuple[np.ndarray, np.ndarray]:
    """``(nodes, weights)`` of ``count``-point Gauss-Legendre quadrature on [−1, 1], nodes rising.

    The nodes are the roots of the Legendre polynomial ``P_n``, found by Newton's method from
    Tricomi's estimates ``cos(π(k − ¼)/(n + ½))`` (only the upper half: the rule is symmetric);
    ``P_j`` and ``P_j′`` come from the recurrences ``j P_j = (2j − 1) x P_{j−1} − (j − 1) P_{j−2}``
    and ``P_j′ = P_{j−2}′ + (2j − 1) P_{j−1}``, and the weights are ``2 / (n P_{n−1}(x) P_n′(x))``
    (equal to ``2 / ((1 − x²) P_n′²)`` at a root, without the cancellation in ``1 − x²`` near the
    ends). What ``numpy.polynomial.legendre.leggauss`` gives, to rounding, without its
    eigenvalues of an n×n matrix: milliseconds for 512 nodes instead of a seventh of a second
    (LAPACK's start-up included) at every ``import raster_edu``."""

    def legendre(x):  # P_n(x), P_{n-1}(x), P_n'(x)
        before, value = np.ones_like(x), x.copy()
        slope_before, slope = np.zeros_like(x), np.ones_like(x)
        for j in range(2, count + 1):
            slope_before, slope = slope, slope_before + (2 * j - 1) * value
            before, value = value, ((2 * j - 1) * x * value - (j - 1) * before) / j
        return value, before, slope

    upper = np.cos(np.pi * (np.arange(1, (count + 1) // 2 + 1) - 0.25) / (count + 0.5))  # falling
    for _ in range(100):
        value, before, slope = legendre(upper)
        step = value / slope
        upper = upper - step
        if np.max(np.abs(step)) < 1e-15:  # the weights from this last evaluation: a step this
            break  # small changes them by less than their rounding
    weights = 2.0 / (count * before * slope)
    if count % 2:  # the smallest of them is the middle root, 0 exactly
        upper[-1] = 0.0
        lower, lower_weights = -upper[:-1], weights[:-1]
    else:
        lower, lower_weights = -upper, weights
    return np.concatenate([lower, upper[::-1]]), np.concatenate([lower_weights, weights[::-1]])


# Gauss-Legendre nodes over α in [0, π/2] for gaussian_facets_norm, each weight times the rest of
# the integrand (2π · the interval's half-width · cos α sin α), so that K is one sum of exponentials.
_FACET_NODES, _FACET_WEIGHTS = gauss_legendre(512)
FACET_ANGLES = 0.25 * np.pi * (_FACET_NODES + 1.0)
FACET_WEIGHTS = 2.0 * np.pi * 0.25 * np.pi * _FACET_WEIGHTS * np.cos(FACET_ANGLES) * np.sin(FACET_ANGLES)


@helper
def gaussian_facets_norm(m):
    """The normalisation ``K`` of :func:`gaussian_facets` for width ``m``, by 512-node
    Gauss-Legendre quadrature over α in [0, π/2] (the integral has no closed form on the
    hemisphere; for small ``m`` it tends to ``π m²``). Compiled: a roughness map changes ``m``
    at every pixel (:func:`raster_edu.shade.reflection.roughen`)."""
    total = 0.0
    for k in range(FACET_ANGLES.shape[0]):
        x = FACET_ANGLES[k] / m
        total += FACET_WEIGHTS[k] * np.exp(-x * x)
    return total


def ior_from_f0(f0: float) -> float:
    """The refractive index whose normal-incidence reflectance is ``f0`` (inverse of
    :func:`f0_from_ior`): ``ior = (1 + √f0)/(1 − √f0)``; ``f0`` below 1."""
    root = np.sqrt(f0)
    return float((1.0 + root) / (1.0 - root))


@helper
def cook_torrance_geometry(n_dot_l, n_dot_v, n_dot_h, v_dot_h):
    """Cook-Torrance masking/shadowing ``G = min(1, 2(N·H)(N·V)/(V·H), 2(N·H)(N·L)/(V·H))``.

    Cook & Torrance 1982 (after Blinn 1977), V-groove facets: the share of a facet that is
    neither hidden from the viewer nor shadowed from the light. Zero when ``V·H ≤ 0``.
    """
    if v_dot_h <= 0.0:
        return 0.0
    masking = 2.0 * n_dot_h * n_dot_v / v_dot_h
    shadowing = 2.0 * n_dot_h * n_dot_l / v_dot_h
    return larger(smaller(smaller(1.0, masking), shadowing), 0.0)


@helper
def smith_ggx_g1(n_dot_x, alpha):
    """Smith's one-direction GGX term ``G1 = 2 (N·X) / ((N·X) + sqrt(α² + (1 − α²)(N·X)²))``
    (Walter et al. 2007, eq. 34); zero for ``N·X ≤ 0``."""
    if n_dot_x <= 0.0:
        return 0.0
    a2 = alpha * alpha
    return 2.0 * n_dot_x / (n_dot_x + np.sqrt(a2 + (1.0 - a2) * n_dot_x * n_dot_x))


@helper
def smith_ggx_geometry(n_dot_l, n_dot_v, alpha):
    """Separable Smith masking-shadowing for GGX: ``G = G1(N·L) · G1(N·V)``
    (Walter et al. 2007, eqs. 23 and 34), see :func:`smith_ggx_g1`."""
    return smith_ggx_g1(n_dot_l, alpha) * smith_ggx_g1(n_dot_v, alpha)


def f0_from_ior(ior: float) -> float:
    """Reflectance at normal incidence of a dielectric in air, ``f0 = ((ior − 1)/(ior + 1))²``
    (Fresnel's equations at θ = 0; ior 1.5, glass, gives 0.04)."""
    return ((ior - 1.0) / (ior + 1.0)) ** 2


def metallic_material(material: dict) -> dict:
    """The lighting-equation coefficients of a (partly) metallic material.

    ``metallic`` in [0, 1] blends a dielectric into a metal: a metal has no diffuse term and a
    specular tinted by its own colour, so ``kd → kd · (1 − metallic)``,
    ``S → mix(S, C, metallic)``, and ``f0 → mix(f0, 1, metallic)`` (in
    :func:`raster_edu.shade.reflection.material_params`).
    At normal incidence a full metal thus reflects ``ks · C``, as an RGB ``f0 = C`` would; the
    whitening of RGB Fresnel towards grazing angles is not modelled (the factors are scalars).
    Materials without ``metallic`` are returned unchanged.
    """
    metallic = material.get("metallic", 0.0)
    if metallic == 0.0:
        return material
    color = np.asarray(material["color"], dtype=float)
    specular = np.asarray(material["specular_color"], dtype=float)
    return {
        **material,
        "kd": material["kd"] * (1.0 - metallic),
        "specular_color": (specular + (color - specular) * metallic).tolist(),
    }
