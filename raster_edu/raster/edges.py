"""Window coordinates in fixed point, and the edge functions that decide which pixels a
triangle covers: the integer arithmetic that binning and both rasterizers share.

Window coordinates are snapped to a grid of 1/256 pixel (as GPUs do), so every edge function is
an exact 64-bit integer: a pixel centre that lies exactly on an edge shared by two triangles is
decided by the *top-left rule* (:func:`edge_bias`) and drawn by exactly one of them.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from raster_edu.core.scalars import clamp, larger, smaller
from raster_edu.core.workers import helper, kernel, run_chunks

SUBPIXEL = 256  # fixed-point steps per pixel
HALF = SUBPIXEL // 2  # a pixel centre's offset
VERTEX_CHUNK = 32768  # vertices per unit of parallel work
# Fixed-point window coordinates are clamped to ±2^29 (2 million pixels, far beyond the guard
# band): edge functions multiply two coordinate differences, and 2·(2^30)² stays inside int64.
FIXED_LIMIT = 2**29


class WindowVertices(NamedTuple):
    """Every vertex in window coordinates, as the rasterizer sees it (y up, pixel centres at ½).

    x_fixed, y_fixed : (n,) int64 window position in 1/256 pixel (:data:`SUBPIXEL` steps)
    z_window : (n,) float64 window depth, 0 at the near plane and 1 at the far plane
    inv_w : (n,) float64 1/w of the clip coordinates (0 for a vertex with w ≤ 0)
    """

    x_fixed: np.ndarray
    y_fixed: np.ndarray
    z_window: np.ndarray
    inv_w: np.ndarray


@kernel
def project_to_window(start, stop, vertices_clip, width, height, divide_by_w, out):
    """Perspective divide and viewport transform of vertices ``[start, stop)``, to fixed-point
    x, y and float depth (``out`` is a :class:`WindowVertices`).

    ``x_window = (x/w + 1)·W/2``, ``y_window = (y/w + 1)·H/2`` (y up) and ``z = (z/w + 1)/2``.
    Vertices with ``w ≤ 0`` are only ever used after clipping has replaced them, so they get zeros.
    Clipping keeps drawn vertices inside the guard band; the clamp to ±FIXED_LIMIT only makes
    overflow impossible should rounding in the clipper ever leave one far outside it.

    ``divide_by_w=False`` is the ``no_divide_by_w`` mistake: x and y skip the divide (depth and
    the interpolation weights still use it).
    """
    for i in range(start, stop):
        w = vertices_clip[i, 3]
        if w <= 0.0:
            out.x_fixed[i] = 0
            out.y_fixed[i] = 0
            out.z_window[i] = 0.0
            out.inv_w[i] = 0.0
            continue
        inv_w = 1.0 / w
        xy_scale = inv_w if divide_by_w else 1.0
        x_window = (vertices_clip[i, 0] * xy_scale + 1.0) * (0.5 * width)
        y_window = (vertices_clip[i, 1] * xy_scale + 1.0) * (0.5 * height)
        out.x_fixed[i] = np.int64(np.rint(clamp(x_window * SUBPIXEL, -FIXED_LIMIT, FIXED_LIMIT)))
        out.y_fixed[i] = np.int64(np.rint(clamp(y_window * SUBPIXEL, -FIXED_LIMIT, FIXED_LIMIT)))
        out.z_window[i] = (vertices_clip[i, 2] * inv_w + 1.0) * 0.5
        out.inv_w[i] = inv_w


def window_coordinates(
    vertices_clip: np.ndarray, width: int, height: int, divide_by_w: bool = True
) -> WindowVertices:
    """:class:`WindowVertices` of ``(n, 4)`` clip-space points, exactly as the rasterizer computes
    them (it unpacks as ``x_fixed, y_fixed, z_window, inv_w``)."""
    vertices_clip = np.ascontiguousarray(vertices_clip, dtype=np.float64)
    count = len(vertices_clip)
    out = WindowVertices(
        np.empty(count, dtype=np.int64), np.empty(count, dtype=np.int64), np.empty(count), np.empty(count)
    )
    run_chunks(project_to_window, count, VERTEX_CHUNK, vertices_clip, width, height, divide_by_w, out)
    return out


@helper(inline=True)
def floor_div(a, b):
    """``floor(a / b)`` for integers with ``b > 0`` (exact, unlike float division)."""
    return a // b


@helper(inline=True)
def ceil_div(a, b):
    """``ceil(a / b)`` for integers with ``b > 0``."""
    return -((-a) // b)


@helper(inline=True)
def triangle_setup(x_fixed, y_fixed, corners, cull_backfaces):
    """Fixed-point corners of one triangle, in counter-clockwise order.

    Returns ``(x0, y0, x1, y1, x2, y2, area2, swapped)`` where ``area2`` is twice the area in
    fixed-point units (0 when the triangle is not drawn: zero area, or a culled back face) and
    ``swapped`` says corners 1 and 2 were exchanged to make the order counter-clockwise.
    """
    a, b, c = corners[0], corners[1], corners[2]
    area2 = (x_fixed[b] - x_fixed[a]) * (y_fixed[c] - y_fixed[a]) - (x_fixed[c] - x_fixed[a]) * (
        y_fixed[b] - y_fixed[a]
    )
    if area2 < 0:
        # Clockwise on screen: a back face (OpenGL's front faces are counter-clockwise).
        if cull_backfaces:
            area2 = 0
        return x_fixed[a], y_fixed[a], x_fixed[c], y_fixed[c], x_fixed[b], y_fixed[b], -area2, True
    return x_fixed[a], y_fixed[a], x_fixed[b], y_fixed[b], x_fixed[c], y_fixed[c], area2, False


@helper(inline=True)
def edge_bias(xa, ya, xb, yb):
    """0 for a top or left edge, −1 otherwise: ``E + bias ≥ 0`` is the top-left inclusion test.

    With y up and counter-clockwise corners the interior lies left of each edge a → b. A *left*
    edge runs downwards (dy < 0); a *top* edge is horizontal and runs towards −x. A pixel centre
    exactly on an edge belongs to the triangle only if that edge is top or left, so a centre on
    an edge shared by two triangles is drawn once: by the triangle for which the edge is top-left.
    """
    dx = xb - xa
    dy = yb - ya
    if dy < 0 or (dy == 0 and dx < 0):
        return 0
    return -1


@helper(inline=True)
def edge_value(xa, ya, xb, yb, px, py):
    """The edge function ``E_ab(p) = (b − a) × (p − a)``: > 0 left of a → b, 0 on the line."""
    return (xb - xa) * (py - ya) - (yb - ya) * (px - xa)


@helper(inline=True)
def bounding_box(x0, y0, x1, y1, x2, y2, width, window_row_lo, window_row_hi, reach):
    """Pixel columns and window rows whose centres, or a sample up to ``reach`` (fixed point)
    from them, can lie inside the triangle, clamped to the columns ``[0, width)`` and the window
    rows ``[window_row_lo, window_row_hi]``."""
    i0 = larger(ceil_div(smaller(smaller(x0, x1), x2) - HALF - reach, SUBPIXEL), 0)
    i1 = smaller(floor_div(larger(larger(x0, x1), x2) - HALF + reach, SUBPIXEL), width - 1)
    j0 = larger(ceil_div(smaller(smaller(y0, y1), y2) - HALF - reach, SUBPIXEL), window_row_lo)
    j1 = smaller(floor_div(larger(larger(y0, y1), y2) - HALF + reach, SUBPIXEL), window_row_hi)
    return i0, i1, j0, j1
