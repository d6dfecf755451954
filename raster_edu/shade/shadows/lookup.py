"""Looking a point up in its light's shadow map: the depth test with slope-scaled bias, and
percentage-closer filtering over a block of texels."""

from __future__ import annotations

import numpy as np

from raster_edu.core.scalars import clamp, larger, smaller
from raster_edu.core.vec import dot
from raster_edu.core.workers import helper

MAX_SLOPE = 10.0  # tan θ is capped here: at grazing light the slope bias would grow without bound


@helper
def cube_face(d):
    """Index of the cube face (order of :data:`CUBE_FACES`) that direction ``d`` passes through."""
    ax = 0
    if abs(d[1]) > abs(d[ax]):
        ax = 1
    if abs(d[2]) > abs(d[ax]):
        ax = 2
    return 2 * ax + (1 if d[ax] < 0.0 else 0)


@helper
def map_visibility(shadows, m, p, tan_theta):
    """Fraction of the PCF block of map ``m`` that sees ``p`` (1 lit, 0 shadowed).

    Texel indices are clamped to the map (a point outside the light's frustum reads the edge
    texel), so the lookup can never leave the array.
    """
    distance, texel, centre, settings = shadows.distance, shadows.texel, shadows.centre, shadows.settings
    size = distance.shape[1]
    c = shadows.clip_from_world[m]
    x_clip = c[0, 0] * p[0] + c[0, 1] * p[1] + c[0, 2] * p[2] + c[0, 3]
    y_clip = c[1, 0] * p[0] + c[1, 1] * p[1] + c[1, 2] * p[2] + c[1, 3]
    w_clip = c[3, 0] * p[0] + c[3, 1] * p[1] + c[3, 2] * p[2] + c[3, 3]
    if w_clip <= 0.0:
        return 1.0  # behind the light's eye: outside every frustum, nothing there to block it
    # The same viewport transform as the rasterizer; texel (col, row) holds pixel centre (i+½, j+½).
    x_window = clamp((x_clip / w_clip + 1.0) * 0.5 * size, -1.0, size + 1.0)
    y_window = clamp((y_clip / w_clip + 1.0) * 0.5 * size, -1.0, size + 1.0)
    col = np.int64(np.floor(x_window))
    row = size - 1 - np.int64(np.floor(y_window))
    if shadows.radial[m]:
        d = np.sqrt((p[0] - centre[m, 0]) ** 2 + (p[1] - centre[m, 1]) ** 2 + (p[2] - centre[m, 2]) ** 2)
    else:
        axis_row = shadows.axis_row
        d = axis_row[m, 0] * p[0] + axis_row[m, 1] * p[1] + axis_row[m, 2] * p[2] + axis_row[m, 3]
    # texel[m, 1] · d bounds the texel's width anywhere in a perspective map: the width shrinks
    # off the axis (by cos α at a fixed radial distance), so the bias is never too small.
    bias = settings[0] + settings[1] * (texel[m, 0] + texel[m, 1] * d) * tan_theta
    radius = np.int64(settings[2])
    lit = 0
    for dr in range(-radius, radius + 1):
        r = clamp(row + dr, 0, size - 1)
        for dc in range(-radius, radius + 1):
            q = clamp(col + dc, 0, size - 1)
            if d - bias <= distance[m, r, q]:
                lit += 1
    side = 2 * radius + 1
    return lit / (side * side)


@helper
def visibility(shadows, first, count, p, n, l):
    """How much of one light reaches ``p`` past the mesh: 1 lit, 0 in full shadow.

    ``first`` is the light's first map (−1: the light casts no shadow) and ``count`` its number
    of maps (1, or 6 for a cube). Where ``N·L ≤ 0`` the reflection models return 0 anyway, so no
    lookup is made.
    """
    if first < 0:
        return 1.0
    cos_theta = dot(n, l)
    if cos_theta <= 0.0:
        return 1.0
    tan_theta = smaller(np.sqrt(larger(1.0 - cos_theta * cos_theta, 0.0)) / cos_theta, MAX_SLOPE)
    m = first
    if count == 6:
        centre = shadows.centre[first]
        m = first + cube_face((p[0] - centre[0], p[1] - centre[1], p[2] - centre[2]))
    return map_visibility(shadows, m, p, tan_theta)
