"""Window coordinates in fixed point, and the edge functions that decide which pixels a
triangle covers: the integer arithmetic that binning and both rasterizers share.

Window coordinates are snapped to a grid of 1/256 pixel (as GPUs do), so every edge function is
an exact 64-bit integer: a pixel centre that lies exactly on an edge shared by two triangles is
decided by the *top-left rule* (:func:`edge_bias`) and drawn by exactly one of them.
"""

from __future__ import annotations

import numpy as np
from numba import njit

from raster_edu.core.workers import run_chunks

SUBPIXEL = 256  # fixed-point steps per pixel
HALF = SUBPIXEL // 2  # a pixel centre's offset
VERTEX_CHUNK = 32768  # vertices per unit of parallel work
# Fixed-point window coordinates are clamped to ±2^29 (2 million pixels, far beyond the guard
# band): edge functions multiply two coordinate differences, and 2·(2^30)² stays inside int64.
FIXED_LIMIT = 2**29


@njit(cache=True, no_cfunc_wrapper=True, nogil=True, _nrt=False)
def project_to_window(start, stop, vertices_clip, width, height, out_x, out_y, out_z, out_inv_w):
    """Perspective divide and viewport transform of vertices ``[start, stop)``, to fixed-point
    x, y and float depth.

    ``x_window = (x/w + 1)·W/2``, ``y_window = (y/w + 1)·H/2`` (y up) and ``z = (z/w + 1)/2``.
    Vertices with ``w ≤ 0`` are only ever used after clipping has replaced them, so they get zeros.
    Clipping keeps drawn vertices inside the guard band; the clamp to ±FIXED_LIMIT only makes
    overflow impossible should rounding in the clipper ever leave one far outside it.
    """
    for i in range(start, stop):
        w = vertices_clip[i, 3]
        if w <= 0.0:
            out_x[i] = 0
            out_y[i] = 0
            out_z[i] = 0.0
            out_inv_w[i] = 0.0
            continue
        inv_w = 1.0 / w
        x_window = (vertices_clip[i, 0] * inv_w + 1.0) * (0.5 * width)
        y_window = (vertices_clip[i, 1] * inv_w + 1.0) * (0.5 * height)
        out_x[i] = np.int64(np.rint(min(max(x_window * SUBPIXEL, -FIXED_LIMIT), FIXED_LIMIT)))
        out_y[i] = np.int64(np.rint(min(max(y_window * SUBPIXEL, -FIXED_LIMIT), FIXED_LIMIT)))
        out_z[i] = (vertices_clip[i, 2] * inv_w + 1.0) * 0.5
        out_inv_w[i] = inv_w


def window_coordinates(vertices_clip: np.ndarray, width: int, height: int):
    """``(x, y, z, inv_w)`` of ``(n, 4)`` clip-space points: fixed-point window x and y (int64,
    1/256 pixel), window depth and 1/w, exactly as the rasterizer computes them."""
    vertices_clip = np.ascontiguousarray(vertices_clip, dtype=np.float64)
    count = len(vertices_clip)
    x, y = np.empty(count, dtype=np.int64), np.empty(count, dtype=np.int64)
    z, inv_w = np.empty(count), np.empty(count)
    run_chunks(project_to_window, count, VERTEX_CHUNK, vertices_clip, width, height, x, y, z, inv_w)
    return x, y, z, inv_w


@njit(cache=True, no_cfunc_wrapper=True, inline="always")
def floor_div(a, b):
    """``floor(a / b)`` for integers with ``b > 0`` (exact, unlike float division)."""
    return a // b


@njit(cache=True, no_cfunc_wrapper=True, inline="always")
def ceil_div(a, b):
    """``ceil(a / b)`` for integers with ``b > 0``."""
    return -((-a) // b)


@njit(cache=True, no_cfunc_wrapper=True, _nrt=False, inline="always")
def triangle_setup(x, y, corners, cull_backfaces):
    """Fixed-point corners of one triangle, in counter-clockwise order, or None if not drawn.

    Returns ``(x0, y0, x1, y1, x2, y2, area2, swapped)`` where ``area2`` is twice the area in
    fixed-point units (0 when the triangle is not drawn: zero area, or a culled back face) and
    ``swapped`` says corners 1 and 2 were exchanged to make the order counter-clockwise.
    """
    a, b, c = corners[0], corners[1], corners[2]
    area2 = (x[b] - x[a]) * (y[c] - y[a]) - (x[c] - x[a]) * (y[b] - y[a])
    if area2 < 0:
        # Clockwise on screen: a back face (OpenGL's front faces are counter-clockwise).
        if cull_backfaces:
            area2 = 0
        return x[a], y[a], x[c], y[c], x[b], y[b], -area2, True
    return x[a], y[a], x[b], y[b], x[c], y[c], area2, False


@njit(cache=True, no_cfunc_wrapper=True, inline="always")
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


@njit(cache=True, no_cfunc_wrapper=True, inline="always")
def edge_value(xa, ya, xb, yb, px, py):
    """The edge function ``E_ab(p) = (b − a) × (p − a)``: > 0 left of a → b, 0 on the line."""
    return (xb - xa) * (py - ya) - (yb - ya) * (px - xa)


@njit(cache=True, no_cfunc_wrapper=True, inline="always")
def bounding_box(x0, y0, x1, y1, x2, y2, width, row_lo, row_hi):
    """Pixel columns and window rows whose centres can lie inside the triangle, clamped."""
    i0 = max(ceil_div(min(x0, x1, x2) - HALF, SUBPIXEL), 0)
    i1 = min(floor_div(max(x0, x1, x2) - HALF, SUBPIXEL), width - 1)
    j0 = max(ceil_div(min(y0, y1, y2) - HALF, SUBPIXEL), row_lo)
    j1 = min(floor_div(max(y0, y1, y2) - HALF, SUBPIXEL), row_hi)
    return i0, i1, j0, j1
