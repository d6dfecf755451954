"""What happens to a ray where it meets a surface: the mirror direction, Snell's law, the
Fresnel weight, absorption on the way through, and the analytic shapes it can hit.

Directions are unit 3-tuples; ``n`` is a unit normal on the side the ray comes from
(``d · n < 0``). ``eta = n1 / n2`` is the ratio of refractive indices, near side over far side.
"""

from __future__ import annotations

import numpy as np

from raster_edu.core.scalars import larger, smaller
from raster_edu.core.workers import helper
from raster_edu.shade.microfacet import fresnel_dielectric, schlick_fresnel
from raster_edu.shade.reflection import dot

FRESNEL_EXACT, FRESNEL_SCHLICK = 0, 1  # the order of raster_edu.scene.choices.FRESNEL


@helper
def mirror(d, n):
    """The mirror direction of a ray travelling along ``d``: ``r = d − 2 (d·n) n``.

    (:func:`raster_edu.shade.reflection.reflect` mirrors a vector pointing *away* from the
    surface, the light direction L; a ray's direction points *into* it, hence the sign.)"""
    twice = 2.0 * dot(d, n)
    return (d[0] - twice * n[0], d[1] - twice * n[1], d[2] - twice * n[2])


@helper
def refract(d, n, eta):
    """Snell's law ``n1 sin θi = n2 sin θt`` as vectors: ``(t, cos θt)``.

    With ``cos θi = −d·n`` and ``sin²θt = η² (1 − cos²θi)``, the refracted direction is
    ``t = η d + (η cos θi − cos θt) n``, a unit vector. ``sin²θt > 1`` has no solution: total
    internal reflection, returned as ``cos θt = −1`` (and ``t = 0``).
    """
    cos_i = -dot(d, n)
    sin2_t = eta * eta * (1.0 - cos_i * cos_i)
    if sin2_t > 1.0:
        return (0.0, 0.0, 0.0), -1.0
    cos_t = np.sqrt(1.0 - sin2_t)
    k = eta * cos_i - cos_t
    return (eta * d[0] + k * n[0], eta * d[1] + k * n[1], eta * d[2] + k * n[2]), cos_t


@helper
def fresnel_weight(mode, cos_i, cos_t, eta, f0):
    """The share ``F`` of light reflected at a dielectric boundary (``1 − F`` is transmitted).

    ``FRESNEL_EXACT``: Fresnel's equations for unpolarised light
    (:func:`raster_edu.shade.microfacet.fresnel_dielectric`, with the far-over-near ratio 1/η).
    ``FRESNEL_SCHLICK``: Schlick's approximation with the material's ``f0``, evaluated at the
    angle on the *less dense* side (θt when leaving the denser medium: the curve is symmetric in
    the two angles only that way). Total internal reflection (``cos θt < 0``) reflects all.
    """
    if cos_t < 0.0:
        return 1.0
    if mode == FRESNEL_EXACT:
        return fresnel_dielectric(cos_i, 1.0 / eta)
    return schlick_fresnel(cos_i if eta <= 1.0 else cos_t, f0)


@helper
def hit_sphere(spheres, k, o, d, t_min, t_max):
    """Distance along the unit ray ``o + t d`` to sphere ``k`` (row ``centre xyz, radius``) in
    ``(t_min, t_max)``, or inf.

    ``|o + t d − c|² = r²`` is the quadratic ``t² + 2 b t + c = 0`` with ``b = (o − c)·d`` and
    ``c = |o − c|² − r²``. Its roots are computed as ``q = −b − sign(b)·√(b² − c)``, ``t = q`` and
    ``t = c/q``: the textbook ``−b ± √…`` subtracts nearly equal numbers for a far-away ray.
    """
    oc = (o[0] - spheres[k, 0], o[1] - spheres[k, 1], o[2] - spheres[k, 2])
    b = dot(oc, d)
    c = dot(oc, oc) - spheres[k, 3] * spheres[k, 3]
    disc = b * b - c
    if disc < 0.0:
        return np.inf
    q = -b - np.sqrt(disc) if b > 0.0 else -b + np.sqrt(disc)
    t0, t1 = q, c / q if q != 0.0 else q
    near, far = smaller(t0, t1), larger(t0, t1)
    if t_min < near < t_max:
        return near
    if t_min < far < t_max:
        return far
    return np.inf


@helper
def hit_plane(planes, k, o, d, t_min, t_max):
    """Distance along ``o + t d`` to plane ``k`` in ``(t_min, t_max)``, or inf.

    A plane row is ``point, normal, u, v`` (3 each) and the half side of its square (inf: an
    infinite plane): ``t = (p0 − o)·n / (d·n)``, then the hit must lie within the square."""
    denom = d[0] * planes[k, 3] + d[1] * planes[k, 4] + d[2] * planes[k, 5]
    if denom == 0.0:
        return np.inf
    to_plane = (planes[k, 0] - o[0], planes[k, 1] - o[1], planes[k, 2] - o[2])
    t = (to_plane[0] * planes[k, 3] + to_plane[1] * planes[k, 4] + to_plane[2] * planes[k, 5]) / denom
    if not t_min < t < t_max:
        return np.inf
    half = planes[k, 12]
    if half != np.inf:
        local = (t * d[0] - to_plane[0], t * d[1] - to_plane[1], t * d[2] - to_plane[2])
        if abs(local[0] * planes[k, 6] + local[1] * planes[k, 7] + local[2] * planes[k, 8]) > half:
            return np.inf
        if abs(local[0] * planes[k, 9] + local[1] * planes[k, 10] + local[2] * planes[k, 11]) > half:
            return np.inf
    return t
