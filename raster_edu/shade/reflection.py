"""Reflection models: how much light one point reflects towards the viewer.

This is the one place where reflection equations live. The renderer's kernels, the worked
examples, the explain-a-pixel trace and the lessons all call these functions.

Every vector argument is a unit vector in world space, a ``(3,) float64`` array or a 3-tuple:
``n`` the surface normal, ``l`` towards the light, ``v`` towards the viewer. The vector helpers
(``dot``, ``normalize``, ``reflect``, ``halfway``) live in :mod:`raster_edu.core.vec` and return
3-tuples, not arrays (see there why).
Each model returns two dimensionless factors that the lighting equation
(:func:`raster_edu.shade.lighting.light_terms`) multiplies by ``kd · C`` and ``ks · S``::

    c = ka·I_a·C + Σ_l att_l · spot_l · I_l · (kd·C·diffuse_l + ks·S·specular_l)

**From a BRDF to the two factors.** A physically based model is a BRDF ``f`` (per steradian).
Lambert's BRDF is ``kd·C/π`` and its factor is ``max(N·L, 0)``, so the renderer reads a light's
``I_l`` as ``π ×`` the irradiance it delivers at normal incidence, and every BRDF here becomes a
factor the same way::

    factor = π · f · max(N·L, 0)        (f without its kd·C or ks·S scale)

The empirical models (Phong, Blinn-Phong, Gaussian) are factors already; their BRDF is
``factor / (π N·L)`` (:mod:`raster_edu.teaching.energy` integrates that).

The functions are Numba-compiled but callable from plain Python with numpy arrays.
"""

from __future__ import annotations

import numpy as np

from raster_edu.core.scalars import clamp, larger, smaller
from raster_edu.core.vec import cross, dot, halfway, normalize, reflect
from raster_edu.core.workers import helper
from raster_edu.scene.choices import DENOMINATORS, DISTRIBUTIONS, GEOMETRIES, MODEL_KEYS, MODELS
from raster_edu.scene.materials import MAX_LOBES, MIN_ROUGHNESS
from raster_edu.shade.microfacet import (
    D_GGX,
    DENOM_PI,
    G_SMITH_GGX,
    beckmann,
    cook_torrance_geometry,
    f0_from_ior,
    fresnel_dielectric,
    gaussian_facets,
    gaussian_facets_norm,
    ggx,
    ior_from_f0,
    schlick_fresnel,
    smith_ggx_geometry,
)

# Model identifiers passed into the kernels (strings stay in the Python layer; the names and the
# keys each model reads are in raster_edu.scene.choices).
LAMBERT, PHONG, BLINN_PHONG, GAUSSIAN = (MODELS[m] for m in ("lambert", "phong", "blinn-phong", "gaussian"))
PHONG_NORMALIZED, BLINN_PHONG_NORMALIZED = MODELS["phong-normalized"], MODELS["blinn-phong-normalized"]
COOK_TORRANCE, OREN_NAYAR, WARD = MODELS["cook-torrance"], MODELS["oren-nayar"], MODELS["ward"]
LAFORTUNE, TORRANCE_SPARROW = MODELS["lafortune"], MODELS["torrance-sparrow"]

# Layout of the material parameter vector handed to kernels (one slot per key, so a lesson can
# read any value back by name).
P_SHININESS = 0
P_M = 1
P_ROUGHNESS = 2
P_F0 = 3  # after ior and metallic were applied (see material_params)
P_DISTRIBUTION = 4
P_GEOMETRY = 5
P_DENOMINATOR = 6
P_SIGMA = 7
P_ALPHA_X = 8
P_ALPHA_Y = 9
P_TANGENT_AXIS = 10  # 3 values
P_IOR = 13  # Torrance-Sparrow's refractive index (from f0 where f0 was given)
P_FACET_NORM = 14  # the normalisation K of Torrance-Sparrow's Gaussian facets
P_N_LOBES = 15
P_LOBES = 16  # MAX_LOBES × (Cx, Cy, Cz, n)
N_PARAMS = P_LOBES + 4 * MAX_LOBES


@helper
def cosine_power(cosine, shininess):
    """``max(cosine, 0) ^ shininess``, the lobe of the Phong-type highlights.

    A whole exponent up to 1024 (the usual case: 8, 32, 128) is taken by repeated squaring —
    ten products at most, several times quicker than ``pow`` at every pixel — which differs
    from ``pow`` only in the last bits. ``0^0`` is 1."""
    base = larger(cosine, 0.0)
    if shininess != np.floor(shininess) or not 0.0 <= shininess <= 1024.0:
        return base**shininess
    result = 1.0
    k = np.int64(shininess)
    while k > 0:
        if k & 1:
            result *= base
        base *= base
        k >>= 1
    return result


@helper
def lambert(n, l):
    r"""Lambert's cosine law, the diffuse factor of every model here: ``max(N·L, 0)``.

    .. math::

       f_d = \max(N \cdot L,\ 0)

    A surface tilted away from the light intercepts less of it per unit area; light from
    behind (N·L < 0) does not reach it at all.

    Parameters
    ----------
    n, l : (3,) float64 ndarray or 3-tuple
        Unit vectors in world space: the surface normal and the direction towards the light.

    Returns
    -------
    float
        The diffuse factor in [0, 1], which the lighting equation multiplies by ``kd·C``.
    """
    return larger(dot(n, l), 0.0)


@helper
def phong(n, l, v, shininess):
    r"""Phong's specular factor (Bui Tuong Phong, 1975): ``max(R·V, 0)^n``, ``R = 2(N·L)N − L``.

    .. math::

       f_s = \max(R \cdot V,\ 0)^n, \qquad R = 2 (N \cdot L) N - L

    Zero where ``N·L ≤ 0``: a light behind the surface makes no highlight. ``0^0`` is taken as 1
    (shininess 0 makes the highlight cover the whole lit side).

    Parameters
    ----------
    n, l, v : (3,) float64 ndarray or 3-tuple
        Unit vectors in world space: the surface normal, towards the light, towards the viewer.
    shininess : float
        The exponent ``n`` (≥ 0).

    Returns
    -------
    float
        The specular factor (≥ 0), which the lighting equation multiplies by ``ks·S``.
    """
    if dot(n, l) <= 0.0:
        return 0.0
    return cosine_power(dot(reflect(l, n), v), shininess)


@helper
def blinn_phong(n, l, v, shininess):
    r"""Blinn's specular factor (Jim Blinn, 1977): ``max(N·H, 0)^n``, ``H = normalize(L + V)``.

    .. math::

       f_s = \max(N \cdot H,\ 0)^n, \qquad H = \frac{L + V}{\lVert L + V \rVert}

    Zero where ``N·L ≤ 0``. For the same highlight size as Phong's ``n`` it needs about ``4n``,
    because the angle between N and H is about half the angle between R and V.

    Parameters
    ----------
    n, l, v : (3,) float64 ndarray or 3-tuple
        Unit vectors in world space: the surface normal, towards the light, towards the viewer.
    shininess : float
        The exponent ``n`` (≥ 0).

    Returns
    -------
    float
        The specular factor (≥ 0), which the lighting equation multiplies by ``ks·S``.
    """
    if dot(n, l) <= 0.0:
        return 0.0
    return cosine_power(dot(n, halfway(l, v)), shininess)


@helper
def cook_torrance_brdf(n, l, v, roughness, f0, distribution, geometry, denominator):
    r"""The Cook-Torrance specular BRDF ``ρs = F · D · G / (k (N·V)(N·L))``.

    .. math::

       \rho_s = \frac{F\,D\,G}{k\,(N \cdot V)(N \cdot L)}, \qquad k = \pi \text{ or } 4

    Cook & Torrance 1982, "A Reflectance Model for Computer Graphics"; document 000 prints it as
    ``ρs = F D G / π[(N·V)(N·L)]``.

    - ``distribution``: :data:`D_BECKMANN` (0, :func:`beckmann` with ``m = roughness``) or
      :data:`D_GGX` (1, :func:`ggx` with ``α = roughness``). Roughness is used directly as
      Beckmann's RMS slope ``m`` and as GGX's ``α``: with the same value both lobes have the
      same peak ``D(N·H = 1) = 1 / (π roughness²)`` and nearly the same width near the peak.
    - ``geometry``: :data:`G_COOK_TORRANCE` (0, :func:`cook_torrance_geometry`) or
      :data:`G_SMITH_GGX` (1, :func:`smith_ggx_geometry` with ``α = roughness``).
    - ``denominator``: :data:`DENOM_PI` (0, ``k = π``, as printed in the document) or
      :data:`DENOM_FOUR` (1, ``k = 4``, the modern form that follows from the microfacet
      Jacobian, Walter et al. 2007 eq. 20).
    - Fresnel: :func:`schlick_fresnel` at ``cos θ = V·H`` with reflectance ``f0``.

    Returns 0 where ``N·L ≤ 0`` or ``N·V ≤ 0`` (light or viewer below the surface).

    Parameters
    ----------
    n, l, v : (3,) float64 ndarray or 3-tuple
        Unit vectors in world space: the surface normal, towards the light, towards the viewer.
    roughness : float
        Beckmann's ``m`` or GGX's ``α``, in [0.01, 1].
    f0 : float
        Reflectance at normal incidence, in [0, 1].
    distribution, geometry, denominator : int
        The selectors above.

    Returns
    -------
    float
        The BRDF ``ρs`` (per steradian, ≥ 0).
    """
    n_dot_l = dot(n, l)
    n_dot_v = dot(n, v)
    if n_dot_l <= 0.0 or n_dot_v <= 0.0:
        return 0.0
    h = halfway(l, v)
    n_dot_h = dot(n, h)
    v_dot_h = dot(v, h)
    if distribution == D_GGX:
        d = ggx(n_dot_h, roughness)
    else:
        d = beckmann(n_dot_h, roughness)
    if geometry == G_SMITH_GGX:
        g = smith_ggx_geometry(n_dot_l, n_dot_v, roughness)
    else:
        g = cook_torrance_geometry(n_dot_l, n_dot_v, n_dot_h, v_dot_h)
    k = np.pi if denominator == DENOM_PI else 4.0
    return schlick_fresnel(v_dot_h, f0) * d * g / (k * n_dot_v * n_dot_l)


@helper
def gaussian(n, l, v, m):
    r"""Gaussian specular factor ``exp(−(∠(N, H) / m)²)``, ``m`` in (0, 1] (radians).

    .. math::

       f_s = \exp\!\left(-\left(\frac{\angle(N, H)}{m}\right)^2\right)

    The highlight falls off with the angle between N and Blinn's H as a Gaussian of width ``m``
    (larger ``m``: rougher, wider highlight); document 000, "Gaussian specular model", after the
    facet distribution of Torrance & Sparrow 1967. Zero where ``N·L ≤ 0``; exactly 1 at ``N = H``.

    Parameters
    ----------
    n, l, v : (3,) float64 ndarray or 3-tuple
        Unit vectors in world space: the surface normal, towards the light, towards the viewer.
    m : float
        The lobe's width in radians, in (0, 1].

    Returns
    -------
    float
        The specular factor (≥ 0), which the lighting equation multiplies by ``ks·S``.
    """
    if dot(n, l) <= 0.0:
        return 0.0
    angle = np.arccos(clamp(dot(n, halfway(l, v)), -1.0, 1.0))
    return np.exp(-((angle / m) ** 2))


@helper
def phong_normalized(n, l, v, shininess):
    r"""Energy-conserving Phong: BRDF ``(n + 2)/(2π) · max(R·V, 0)^n``, factor ``π f (N·L)``
    ``= (n + 2)/2 · max(R·V, 0)^n · (N·L)``.

    .. math::

       f = \frac{n + 2}{2\pi} \max(R \cdot V,\ 0)^n, \qquad f_s = \pi f\,(N \cdot L)

    Lewis 1994, "Making Shaders More Physically Plausible": ``(n + 2)/2π`` makes the directional
    albedo exactly 1 at normal incidence and less elsewhere (the lobe is cut by the horizon).

    Parameters
    ----------
    n, l, v : (3,) float64 ndarray or 3-tuple
        Unit vectors in world space: the surface normal, towards the light, towards the viewer.
    shininess : float
        The exponent ``n`` (≥ 0).

    Returns
    -------
    float
        The specular factor (≥ 0), which the lighting equation multiplies by ``ks·S``.
    """
    n_dot_l = dot(n, l)
    if n_dot_l <= 0.0:
        return 0.0
    return 0.5 * (shininess + 2.0) * cosine_power(dot(reflect(l, n), v), shininess) * n_dot_l


@helper
def blinn_phong_normalized(n, l, v, shininess):
    r"""Energy-conserving Blinn-Phong: BRDF ``(n + 8)/(8π) · max(N·H, 0)^n``, factor
    ``(n + 8)/8 · max(N·H, 0)^n · (N·L)``.

    .. math::

       f = \frac{n + 8}{8\pi} \max(N \cdot H,\ 0)^n, \qquad f_s = \pi f\,(N \cdot L)

    Akenine-Möller, Haines & Hoffman, *Real-Time Rendering* 3rd ed. (2008) §7.6. The constant
    is an approximation: the albedo stays below 1 away from the normal but overshoots it at normal
    incidence, by up to 7.5 % near n = 9 (tests/test_energy.py works out the closed form).

    Parameters
    ----------
    n, l, v : (3,) float64 ndarray or 3-tuple
        Unit vectors in world space: the surface normal, towards the light, towards the viewer.
    shininess : float
        The exponent ``n`` (≥ 0).

    Returns
    -------
    float
        The specular factor (≥ 0), which the lighting equation multiplies by ``ks·S``.
    """
    n_dot_l = dot(n, l)
    if n_dot_l <= 0.0:
        return 0.0
    return 0.125 * (shininess + 8.0) * cosine_power(dot(n, halfway(l, v)), shininess) * n_dot_l


@helper
def oren_nayar(n, l, v, sigma):
    r"""Oren-Nayar rough diffuse factor ``(N·L) · (A + B · max(0, cos(φi − φr)) · sin α · tan β)``.

    .. math::

       f_d = (N \cdot L) \left(A + B \max(0, \cos(\phi_i - \phi_r)) \sin\alpha \tan\beta\right),
       A = 1 - \frac{0.5\,\sigma^2}{\sigma^2 + 0.33}, \qquad B = \frac{0.45\,\sigma^2}{\sigma^2 + 0.09}

    Oren & Nayar 1994, "Generalization of Lambert's Reflectance Model" (the qualitative model):
    ``A = 1 − 0.5 σ²/(σ² + 0.33)``, ``B = 0.45 σ²/(σ² + 0.09)``, ``α = max(θi, θr)``,
    ``β = min(θi, θr)``, ``σ`` the standard deviation of the facet slope angle in radians, and
    ``φi − φr`` the azimuth between L and V about N. ``σ = 0`` gives ``A = 1, B = 0``: exactly
    Lambert. A viewer below the surface (interpolated normals near a silhouette) counts as grazing.

    Parameters
    ----------
    n, l, v : (3,) float64 ndarray or 3-tuple
        Unit vectors in world space: the surface normal, towards the light, towards the viewer.
    sigma : float
        The standard deviation of the facet slope angle, radians, in [0, π/2].

    Returns
    -------
    float
        The diffuse factor (≥ 0), which the lighting equation multiplies by ``kd·C``.
    """
    n_dot_l = dot(n, l)
    if n_dot_l <= 0.0:
        return 0.0
    n_dot_v = dot(n, v)
    s2 = sigma * sigma
    a = 1.0 - 0.5 * s2 / (s2 + 0.33)
    b = 0.45 * s2 / (s2 + 0.09)
    # Azimuth between L and V: the angle of their projections onto the tangent plane.
    l_t = (l[0] - n_dot_l * n[0], l[1] - n_dot_l * n[1], l[2] - n_dot_l * n[2])
    v_t = (v[0] - n_dot_v * n[0], v[1] - n_dot_v * n[1], v[2] - n_dot_v * n[2])
    length = np.sqrt(dot(l_t, l_t) * dot(v_t, v_t))
    cos_phi = dot(l_t, v_t) / length if length > 1e-12 else 0.0
    # α = max(θi, θr) has the smaller cosine, β = min(θi, θr) the larger (which is > 0 here).
    cos_alpha = smaller(n_dot_l, larger(n_dot_v, 0.0))
    cos_beta = larger(n_dot_l, n_dot_v)
    sin_alpha = np.sqrt(larger(1.0 - cos_alpha * cos_alpha, 0.0))
    tan_beta = np.sqrt(larger(1.0 - cos_beta * cos_beta, 0.0)) / cos_beta
    return n_dot_l * (a + b * larger(cos_phi, 0.0) * sin_alpha * tan_beta)


@helper
def ward_tangent(n, axis):
    """The tangent frame ``(T, B)`` of a mesh without UVs: ``T = normalize(axis × N)``,
    ``B = N × T``.

    With ``axis`` the world y axis, T runs along the circles of latitude about y (a lathe-turned
    or spun-metal look). Where ``axis`` is parallel to N, the coordinate axis least aligned with N
    stands in for it, so every normal gets a frame and the same normal always the same frame.
    """
    t = cross((axis[0], axis[1], axis[2]), n)  # a tuple, like the other calls: one compilation
    if dot(t, t) < 1e-12:
        ax, ay, az = abs(n[0]), abs(n[1]), abs(n[2])
        if ax <= ay and ax <= az:
            fallback = (1.0, 0.0, 0.0)
        elif ay <= az:
            fallback = (0.0, 1.0, 0.0)
        else:
            fallback = (0.0, 0.0, 1.0)
        t = cross(fallback, n)
    t = normalize(t)
    return t, cross(n, t)


@helper
def ward(n, l, v, alpha_x, alpha_y, axis):
    r"""Ward's anisotropic specular factor (Ward 1992, "Measuring and Modeling Anisotropic
    Reflection", eq. 5), BRDF ``exp(−((H·T/αx)² + (H·B/αy)²) / (H·N)²) / (4π αx αy √((N·L)(N·V)))``.

    .. math::

       f = \frac{\exp\!\left(-\left((H \cdot T/\alpha_x)^2 + (H \cdot B/\alpha_y)^2\right)
                 / (H \cdot N)^2\right)}{4\pi\,\alpha_x \alpha_y \sqrt{(N \cdot L)(N \cdot V)}}

    ``αx`` is the slope roughness along T, ``αy`` along B (:func:`ward_tangent` with ``axis``).
    As a factor ``π f (N·L)``: ``exp(...) · √((N·L)/(N·V)) / (4 αx αy)``; zero where
    ``N·L ≤ 0`` or ``N·V ≤ 0``. The ``1/√(N·V)`` makes silhouettes seen edge-on flare: that is
    Ward's model, not an artefact of the renderer.

    Parameters
    ----------
    n, l, v : (3,) float64 ndarray or 3-tuple
        Unit vectors in world space: the surface normal, towards the light, towards the viewer.
    alpha_x, alpha_y : float
        Slope roughness along T and along B, in [0.01, 1].
    axis : (3,) float64 ndarray
        The axis the tangents run around (:func:`ward_tangent`).

    Returns
    -------
    float
        The specular factor (≥ 0), which the lighting equation multiplies by ``ks·S``.
    """
    n_dot_l = dot(n, l)
    n_dot_v = dot(n, v)
    if n_dot_l <= 0.0 or n_dot_v <= 0.0:
        return 0.0
    h = halfway(l, v)
    n_dot_h = dot(n, h)
    if n_dot_h <= 0.0:
        return 0.0
    t, b = ward_tangent(n, axis)
    x = dot(h, t) / alpha_x
    y = dot(h, b) / alpha_y
    return (
        np.exp(-(x * x + y * y) / (n_dot_h * n_dot_h))
        * np.sqrt(n_dot_l / n_dot_v)
        / (4.0 * alpha_x * alpha_y)
    )


@helper
def lafortune(n, l, v, params):
    r"""Lafortune's generalised cosine lobes (Lafortune, Foo, Torrance & Greenberg 1997, "Non-Linear
    Approximation of Reflectance Functions", eq. 5), BRDF ``f = Σᵢ max(Cx,i Lx Vx + Cy,i Ly Vy +
    Cz,i Lz Vz, 0)^nᵢ`` in the local frame (x = T, y = B, z = N; :func:`ward_tangent`).

    .. math::

       f = \sum_i \max\!\left(C_{x,i} L_x V_x + C_{y,i} L_y V_y + C_{z,i} L_z V_z,\ 0\right)^{n_i}

    Each lobe ``[Cx, Cy, Cz, n]`` weighs the products of L's and V's local coordinates: with
    ``−Cx = −Cy = Cz = c`` the base is ``c (R·V)`` (Phong's mirror lobe, scaled), with all three equal
    it is ``c (L·V)`` (a retro-reflective lobe), with ``|Cx| ≠ |Cy|`` it is anisotropic and with
    ``Cz < −Cx`` it leans off-specular towards grazing angles. The lobes' scale is in the C's:
    ``c^n = (n + 2)/(2π)`` is normalised Phong. Factor ``π f (N·L)``; zero where ``N·L ≤ 0``.
    The lobes are ``params[P_LOBES:]``, ``params[P_N_LOBES]`` of them.

    Parameters
    ----------
    n, l, v : (3,) float64 ndarray or 3-tuple
        Unit vectors in world space: the surface normal, towards the light, towards the viewer.
    params : (N_PARAMS,) float64 ndarray
        The material parameter vector (:func:`material_params`) holding the lobes.

    Returns
    -------
    float
        The specular factor (≥ 0), which the lighting equation multiplies by ``ks·S``.
    """
    n_dot_l = dot(n, l)
    if n_dot_l <= 0.0:
        return 0.0
    t, b = ward_tangent(n, params[P_TANGENT_AXIS : P_TANGENT_AXIS + 3])
    lx, ly, lz = dot(l, t), dot(l, b), n_dot_l
    vx, vy, vz = dot(v, t), dot(v, b), dot(v, n)
    f = 0.0
    for i in range(np.int64(params[P_N_LOBES])):
        k = P_LOBES + 4 * i
        base = params[k] * lx * vx + params[k + 1] * ly * vy + params[k + 2] * lz * vz
        if base > 0.0:
            f += base ** params[k + 3]
    return np.pi * f * n_dot_l


@helper
def torrance_sparrow(n, l, v, roughness, ior, norm):
    r"""Torrance-Sparrow specular factor (Torrance & Sparrow 1967, "Theory for Off-Specular
    Reflection From Roughened Surfaces"), BRDF ``f = F · D · G / (4 (N·L)(N·V))``:

    .. math::

       f = \frac{F\,D\,G}{4\,(N \cdot L)(N \cdot V)}, \qquad f_s = \pi f\,(N \cdot L)

    - ``D``: Gaussian facet angles, :func:`gaussian_facets` with width ``roughness`` (radians)
      and normalisation ``norm``;
    - ``G``: the V-cavity masking and shadowing of their paper,
      ``min(1, 2(N·H)(N·V)/(V·H), 2(N·H)(N·L)/(V·H))`` (:func:`cook_torrance_geometry`);
    - ``F``: the exact dielectric Fresnel term at ``cos θ = V·H`` with index ``ior``
      (:func:`fresnel_dielectric`), which is what pushes the lobe off-specular at grazing light.

    Factor ``π f (N·L) = π F D G / (4 N·V)``; zero where ``N·L ≤ 0`` or ``N·V ≤ 0``.

    Parameters
    ----------
    n, l, v : (3,) float64 ndarray or 3-tuple
        Unit vectors in world space: the surface normal, towards the light, towards the viewer.
    roughness : float
        The width of the Gaussian facet-angle distribution, radians.
    ior : float
        The dielectric's index of refraction (≥ 1).
    norm : float
        The normalisation of ``D`` (:func:`gaussian_facets`).

    Returns
    -------
    float
        The specular factor (≥ 0), which the lighting equation multiplies by ``ks·S``.
    """
    n_dot_l = dot(n, l)
    n_dot_v = dot(n, v)
    if n_dot_l <= 0.0 or n_dot_v <= 0.0:
        return 0.0
    h = halfway(l, v)
    n_dot_h = dot(n, h)
    v_dot_h = dot(v, h)
    d = gaussian_facets(n_dot_h, roughness, norm)
    g = cook_torrance_geometry(n_dot_l, n_dot_v, n_dot_h, v_dot_h)
    return np.pi * fresnel_dielectric(v_dot_h, ior) * d * g / (4.0 * n_dot_v)


@helper
def cook_torrance(n, l, v, params):
    """Cook-Torrance specular factor ``π · ρs · max(N·L, 0)`` with ``ρs`` from
    :func:`cook_torrance_brdf` and the selectors in ``params``."""
    rho_s = cook_torrance_brdf(
        n,
        l,
        v,
        params[P_ROUGHNESS],
        params[P_F0],
        np.int64(params[P_DISTRIBUTION]),
        np.int64(params[P_GEOMETRY]),
        np.int64(params[P_DENOMINATOR]),
    )
    return np.pi * rho_s * larger(dot(n, l), 0.0)


@helper(inline=True)
def reflection_factors(model, n, l, v, params):
    """``(diffuse, specular)`` factors of ``model`` (an id from :data:`MODELS`).

    ``params`` is the material parameter vector (layout ``P_*`` above). Every model but
    Oren-Nayar uses Lambert's diffuse factor; Lambert and Oren-Nayar have no specular term.
    """
    diffuse = lambert(n, l)
    if model == PHONG:
        return diffuse, phong(n, l, v, params[P_SHININESS])
    if model == BLINN_PHONG:
        return diffuse, blinn_phong(n, l, v, params[P_SHININESS])
    if model == GAUSSIAN:
        return diffuse, gaussian(n, l, v, params[P_M])
    if model == PHONG_NORMALIZED:
        return diffuse, phong_normalized(n, l, v, params[P_SHININESS])
    if model == BLINN_PHONG_NORMALIZED:
        return diffuse, blinn_phong_normalized(n, l, v, params[P_SHININESS])
    if model == COOK_TORRANCE:
        return diffuse, cook_torrance(n, l, v, params)
    if model == OREN_NAYAR:
        return oren_nayar(n, l, v, params[P_SIGMA]), 0.0
    if model == WARD:
        axis = params[P_TANGENT_AXIS : P_TANGENT_AXIS + 3]
        return diffuse, ward(n, l, v, params[P_ALPHA_X], params[P_ALPHA_Y], axis)
    if model == LAFORTUNE:
        return diffuse, lafortune(n, l, v, params)
    if model == TORRANCE_SPARROW:
        return diffuse, torrance_sparrow(n, l, v, params[P_ROUGHNESS], params[P_IOR], params[P_FACET_NORM])
    return diffuse, 0.0


@helper(inline=True)
def _scaled_width(width, factor):
    """``width · factor``, but not below MIN_ROUGHNESS (nor below ``width`` itself if that is
    already less, as the Gaussian's ``m`` may be)."""
    low = width if width < MIN_ROUGHNESS else MIN_ROUGHNESS
    scaled = width * factor
    return scaled if scaled > low else low


@helper
def roughen(params, model, factor):
    """Scale the roughness of the material parameter vector ``params`` in place by ``factor`` (a
    roughness map's grey value, in [0, 1]), as :data:`raster_edu.scene.choices.ROUGHNESS_KEYS`
    lists: ``roughness`` (Cook-Torrance, Torrance-Sparrow, whose facet normalisation ``K`` is
    computed again for the new width), ``m`` (Gaussian), ``sigma`` (Oren-Nayar), ``αx`` and ``αy``
    (Ward). A scaled width stops at the least the scene file accepts for a roughness,
    :data:`raster_edu.scene.materials.MIN_ROUGHNESS` (``σ`` may reach 0: Lambert). Other models
    have no roughness and are left as they are."""
    if model == COOK_TORRANCE or model == TORRANCE_SPARROW:
        params[P_ROUGHNESS] = _scaled_width(params[P_ROUGHNESS], factor)
        if model == TORRANCE_SPARROW:
            params[P_FACET_NORM] = gaussian_facets_norm(params[P_ROUGHNESS])
    elif model == GAUSSIAN:
        params[P_M] = _scaled_width(params[P_M], factor)
    elif model == OREN_NAYAR:
        params[P_SIGMA] = params[P_SIGMA] * factor
    elif model == WARD:
        params[P_ALPHA_X] = _scaled_width(params[P_ALPHA_X], factor)
        params[P_ALPHA_Y] = _scaled_width(params[P_ALPHA_Y], factor)


def material_params(model: str, material: dict) -> np.ndarray:
    """The ``(N_PARAMS,) float64`` parameter vector of a validated material for ``model``.

    Slots the model does not read stay 0. ``f0`` is derived from ``ior`` when that was given
    (:func:`f0_from_ior`) and then moved towards 1 by ``metallic`` (:func:`metallic_material`).
    """
    params = np.zeros(N_PARAMS)
    keys = MODEL_KEYS[model]
    for key, slot in (("shininess", P_SHININESS), ("m", P_M), ("roughness", P_ROUGHNESS), ("sigma", P_SIGMA)):
        if key in keys:
            params[slot] = material[key]
    if model == "cook-torrance":
        f0 = f0_from_ior(material["ior"]) if "ior" in material else material["f0"]
        params[P_F0] = f0 + (1.0 - f0) * material["metallic"]
        params[P_DISTRIBUTION] = DISTRIBUTIONS[material["distribution"]]
        params[P_GEOMETRY] = GEOMETRIES[material["geometry"]]
        params[P_DENOMINATOR] = DENOMINATORS[material["denominator"]]
    if model == "ward":
        params[P_ALPHA_X] = material["alpha_x"]
        params[P_ALPHA_Y] = material["alpha_y"]
    if "tangent_axis" in keys:
        params[P_TANGENT_AXIS : P_TANGENT_AXIS + 3] = normalize(
            np.asarray(material["tangent_axis"], dtype=float)
        )
    if model == "torrance-sparrow":
        params[P_IOR] = material["ior"] if "ior" in material else ior_from_f0(material["f0"])
        params[P_FACET_NORM] = gaussian_facets_norm(material["roughness"])
    if model == "lafortune":
        lobes = np.asarray(material["lobes"], dtype=float)
        params[P_N_LOBES] = len(lobes)
        params[P_LOBES : P_LOBES + lobes.size] = lobes.ravel()
    return params
