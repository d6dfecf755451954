"""A stencil buffer: counting, at every pixel, the shadow-volume faces in front of or behind the
visible surface.

A shadow volume is a closed mesh around the space a caster hides from one light
(:mod:`raster_edu.shade.shadows.volumes`). Draw its faces into an integer buffer, after the
scene's own depth buffer is filled, without writing depth: each face adds +1 or −1 at the pixels
it covers. A ray from the eye that ends at a surface point crosses the closed volume's boundary
an even number of times in all, front faces (entering) and back faces (leaving); the point is
inside the volume — in shadow — when the crossings on one side of it do not cancel.

- **z-pass** (depth test passes: the volume face is nearer than the surface): front faces +1,
  back faces −1. It counts the volumes entered between the eye and the point, which is right
  only if the eye itself is outside every volume: a volume around the eye has lost its entry,
  cut away by the near plane, and every count along those rays is off by one.
- **z-fail** (Carmack's reverse; depth test fails: the face is behind the surface): back faces
  +1, front faces −1. It counts the volumes the rest of the ray leaves *after* the point, which
  nothing between the eye and the point can disturb, so it stays right with the eye inside a
  volume. It needs the far end of every volume: faces beyond the far plane are kept with their
  depth clamped to 1 (OpenGL's ``GL_DEPTH_CLAMP``) instead of being clipped away.

For a closed volume both give the same count wherever the eye is outside every volume (the
crossings in front and behind sum to zero). Coverage is the rasterizer's own (fixed point, the
top-left rule, so a volume's shared edges are crossed exactly once), and so is each fragment's
depth: a volume face that lies on the visible surface gets the surface's own depth, bit for bit,
and counts as *behind* it (``LESS`` fails on equal depths).
"""

from __future__ import annotations

import numpy as np

from raster_edu.core.scalars import clamp, larger, smaller
from raster_edu.core.workers import helper, kernel, run_chunks
from raster_edu.raster.binning import BAND, bin_triangles
from raster_edu.raster.clipping import clip_mesh
from raster_edu.raster.coverage import BAND_CHUNK, _span, sample_depth
from raster_edu.raster.edges import HALF, SUBPIXEL, edge_bias, edge_value, window_coordinates
from raster_edu.raster.setup import setup_triangles

COUNTING = ("zpass", "zfail")


@helper
def count_triangle(t, band_row_lo, band_row_hi, triangles, window, delta, z_fail, depth, out):
    """Add ``delta`` to ``out`` at every pixel of window rows ``[band_row_lo, band_row_hi]`` that
    triangle ``t`` covers and whose depth test (the fragment LESS than ``depth``) passes
    (z-pass) or fails (z-fail).

    Each row's covered columns come from the three edge functions as one exact span (the
    scanline rasterizer's way, :func:`raster_edu.raster.coverage.rasterize_band`): a volume's
    walls are long, thin triangles whose boxes are mostly empty."""
    a, b, c = triangles.corners[t, 0], triangles.corners[t, 1], triangles.corners[t, 2]
    x, y, z = window.x_fixed, window.y_fixed, window.z_window
    inverse_area2 = 1.0 / triangles.area2[t]  # as the z-buffer takes it (sample_depth)
    height = depth.shape[0]
    # Edge k is opposite corner k; one pixel to the right adds step_k to its value.
    bias0, bias1, bias2 = (
        edge_bias(x[b], y[b], x[c], y[c]),
        edge_bias(x[c], y[c], x[a], y[a]),
        edge_bias(x[a], y[a], x[b], y[b]),
    )
    step0, step1, step2 = (y[b] - y[c]) * SUBPIXEL, (y[c] - y[a]) * SUBPIXEL, (y[a] - y[b]) * SUBPIXEL
    for j in range(larger(triangles.box[t, 2], band_row_lo), smaller(triangles.box[t, 3], band_row_hi) + 1):
        py = j * SUBPIXEL + HALF
        e0 = edge_value(x[b], y[b], x[c], y[c], HALF, py)  # at the centre of column 0
        e1 = edge_value(x[c], y[c], x[a], y[a], HALF, py)
        e2 = edge_value(x[a], y[a], x[b], y[b], HALF, py)
        lo, hi = _span(e0 + bias0, step0, triangles.box[t, 0], triangles.box[t, 1])
        lo, hi = _span(e1 + bias1, step1, lo, hi)
        lo, hi = _span(e2 + bias2, step2, lo, hi)
        image_row = height - 1 - j
        for i in range(lo, hi + 1):
            # The z-buffer's own depth, then clamped.
            w1, w2 = e1 + step1 * i, e2 + step2 * i
            fragment_z = clamp(sample_depth(w1, w2, inverse_area2, z[a], z[b], z[c]), 0.0, 1.0)
            if (fragment_z < depth[image_row, i]) != z_fail:
                out[image_row, i] += delta


@kernel
def stencil_bands(start, stop, bins, triangles, window, signs, z_fail, depth, out):
    """Bands ``[start, stop)`` of the stencil buffer ``out`` (H, W) int32: cleared to 0, then
    every triangle of the band counted in list order (a sum: the order does not matter, and no
    two bands share a pixel, so the buffer is the same for any number of threads).

    A triangle counts as a front face when it is counter-clockwise on screen in the winding its
    face has times ``signs[face]`` (−1: the face stands in the volume reversed)."""
    height = depth.shape[0]
    for band in range(start, stop):
        window_row_lo = band * BAND
        window_row_hi = smaller(window_row_lo + BAND, height)
        out[height - window_row_hi : height - window_row_lo] = 0
        for k in range(bins.offsets[band], bins.offsets[band + 1]):
            t = bins.members[k]
            front = signs[triangles.source[t]] * (-1 if triangles.swapped[t] else 1)
            # z-pass: front +1, back −1 in front of the surface; z-fail: back +1, front −1 behind it.
            delta = -front if z_fail else front
            count_triangle(t, window_row_lo, window_row_hi - 1, triangles, window, delta, z_fail, depth, out)


def stencil_counts(
    vertices_clip: np.ndarray,
    faces: np.ndarray,
    signs: np.ndarray,
    depth: np.ndarray,
    counting: str = "zfail",
) -> np.ndarray:
    """``(H, W) int32``: how many shadow volumes contain the surface seen at each pixel.

    Parameters
    ----------
    vertices_clip : (n, 4) float64 clip-space corners of the volumes (validated, finite)
    faces : (q, 3) int32 the volumes' triangles; signs : (q,) int8, +1 or −1 (the triangle
        stands in its volume with the opposite winding)
    depth : (H, W) float64 the scene's depth buffer (window depth, 1 where nothing was drawn)
    counting : ``"zfail"`` (right wherever the eye is) or ``"zpass"`` (right only with the eye
        outside every volume)

    The volumes go through the rasterizer's own stages — clip (near plane and guard band; the
    far plane clamps instead, see :func:`raster_edu.raster.clipping.classify`), window
    coordinates, setup (no culling: both sides count), binning — and are counted against
    ``depth`` by :func:`stencil_bands`. The count is a number of volumes for outward-facing
    ones (minus that for volumes turned inside out); 0 means lit.
    """
    if counting not in COUNTING:
        raise ValueError(f"counting: {counting!r} is not one of {', '.join(COUNTING)}")
    height, width = depth.shape
    depth = np.ascontiguousarray(depth, dtype=np.float64)
    clipped = clip_mesh(vertices_clip, faces, depth_clamp=True)
    window = window_coordinates(clipped.vertices_clip, width, height)
    triangles = setup_triangles(clipped, window, width, height, cull_backfaces=False)
    bins = bin_triangles(triangles, height)
    out = np.empty((height, width), dtype=np.int32)
    signs = np.ascontiguousarray(signs, dtype=np.int8)
    run_chunks(
        stencil_bands,
        len(bins.offsets) - 1,
        BAND_CHUNK,
        bins,
        triangles,
        window,
        signs,
        counting == "zfail",
        depth,
        out,
    )
    return out
