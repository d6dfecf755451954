"""Coverage and depth: which pixels each triangle covers, and which triangle is nearest at each.

Two rasterizers give identical coverage:

- ``barycentric`` walks each triangle's box of pixel centres and tests the three edge functions;
- ``scanline`` works out, row by row, the exact span between the left and right edges and
  fills it. Both use the same integer edge values, so they agree pixel for pixel.

The output is a *visibility buffer*: per pixel only the window depth and the id of the nearest
(clipped) triangle. Nothing else is interpolated here; barycentric weights are worked out later,
once per visible pixel, by whoever needs them (:mod:`raster_edu.raster.rasterize`), instead of
for every fragment that a nearer one later overwrites.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from raster_edu.core.scalars import larger, smaller
from raster_edu.core.workers import helper, kernel, run_chunks
from raster_edu.raster.binning import BAND, Bins
from raster_edu.raster.edges import (
    HALF,
    SUBPIXEL,
    WindowVertices,
    bounding_box,
    ceil_div,
    edge_bias,
    edge_value,
    floor_div,
)
from raster_edu.raster.setup import Triangles

BAND_CHUNK = 4  # bands per unit of parallel work in drawing (each call of a kernel costs ~20 µs)
PIXEL_CENTRE = np.zeros((1, 2), dtype=np.int64)  # one sample, at the pixel centre: no anti-aliasing


class VisibilityBuffer(NamedTuple):
    """The z-buffer and what it kept, one entry per pixel (row 0 = top).

    depth : (H, W) float64 window depth in [0, 1] of the nearest fragment (the clear value where
        nothing was drawn: 1, the far plane)
    clipped_tri_id : (H, W) int32 its triangle in :class:`raster_edu.raster.setup.Triangles`, or −1
    face_id : (H, W) int32 that triangle's source face (the mesh's face), or −1
    """

    depth: np.ndarray
    clipped_tri_id: np.ndarray
    face_id: np.ndarray


class SampleBuffer(NamedTuple):
    """The z-buffer at several samples per pixel (multisampling): one plane per sample, each
    what :class:`VisibilityBuffer` holds for that sample (row 0 = top).

    depth : (S, H, W) float64; clipped_tri_id : (S, H, W) int32; face_id : (S, H, W) int32
    """

    depth: np.ndarray
    clipped_tri_id: np.ndarray
    face_id: np.ndarray

    @staticmethod
    def empty(count: int, height: int, width: int) -> SampleBuffer:
        """An unfilled buffer of ``count`` planes."""
        planes = (count, height, width)
        return SampleBuffer(
            np.empty(planes), np.empty(planes, dtype=np.int32), np.empty(planes, dtype=np.int32)
        )

    def sample(self, s: int) -> VisibilityBuffer:
        """Sample ``s``'s plane as a :class:`VisibilityBuffer` (views, not copies)."""
        return VisibilityBuffer(self.depth[s], self.clipped_tri_id[s], self.face_id[s])


@helper(inline=True)
def depth_test(t, w0, w1, w2, area2, z0, z1, z2, s, window_row, col, height, depth, clipped_tri_id):
    """Window depth is affine in screen space; keep the fragment at sample ``s`` (a plane of the
    ``(S, H, W)`` buffers) if it is nearer (LESS) and not beyond the far plane.

    Clipping at the near plane makes z ≥ 0 in exact arithmetic. In floating point a crossing
    computed between clip coordinates of very different size (w = 1e30 and w = 1) can land off
    the plane, so depth is clamped at 0, as a depth buffer clamps what it stores."""
    z = larger((w0 * z0 + w1 * z1 + w2 * z2) / area2, 0.0)
    image_row = height - 1 - window_row
    if z < depth[s, image_row, col] and z <= 1.0:
        depth[s, image_row, col] = z
        clipped_tri_id[s, image_row, col] = t


@helper
def _span(e_at_0, step, lo, hi):
    """Columns ``i`` in ``[lo, hi]`` with ``e_at_0 + step·i ≥ 0`` (exact integer arithmetic)."""
    if step > 0:
        lo = larger(lo, ceil_div(-e_at_0, step))
    elif step < 0:
        hi = smaller(hi, floor_div(e_at_0, -step))
    elif e_at_0 < 0:
        return lo, lo - 1
    return lo, hi


@helper
def rasterize_band(band, tris, triangles, window, width, height, scanline, offsets, out):
    """Rasterize the listed triangles into the window rows of one band, in list order, at every
    sample of ``offsets`` (``out`` is a :class:`SampleBuffer` with one plane per sample).

    Sample ``s`` sits ``offsets[s]`` (fixed point, y up) from each pixel centre. Testing the
    edge functions there is testing the pixel centres against the triangle moved by
    ``−offsets[s]``: the same integer arithmetic, so the top-left rule decides every sample that
    lies exactly on an edge, and a shared edge stays watertight at every sample. (The standard
    patterns are multiples of 1/16 pixel, so the move is exact in 1/256-pixel fixed point.)"""
    band_row_lo = band * BAND
    band_row_hi = smaller(band_row_lo + BAND, height) - 1
    x, y, z = window.x_fixed, window.y_fixed, window.z_window
    for t in tris:
        a, b, c = triangles.corners[t, 0], triangles.corners[t, 1], triangles.corners[t, 2]
        x0, y0, x1, y1, x2, y2 = x[a], y[a], x[b], y[b], x[c], y[c]
        z0, z1, z2 = z[a], z[b], z[c]
        area2 = triangles.area2[t]
        # w_k is the edge opposite corner k; stepping one pixel right adds step_k. Neither the
        # bias nor the steps change when the triangle moves.
        bias0 = edge_bias(x1, y1, x2, y2)
        bias1 = edge_bias(x2, y2, x0, y0)
        bias2 = edge_bias(x0, y0, x1, y1)
        step0 = -(y2 - y1) * SUBPIXEL
        step1 = -(y0 - y2) * SUBPIXEL
        step2 = -(y1 - y0) * SUBPIXEL
        for s in range(len(offsets)):
            dx, dy = offsets[s, 0], offsets[s, 1]
            i0, i1, j0, j1 = bounding_box(
                x0 - dx, y0 - dy, x1 - dx, y1 - dy, x2 - dx, y2 - dy, width, band_row_lo, band_row_hi, 0
            )
            for j in range(j0, j1 + 1):
                px, py = HALF + dx, j * SUBPIXEL + HALF + dy  # the sample of column 0
                e0 = edge_value(x1, y1, x2, y2, px, py)
                e1 = edge_value(x2, y2, x0, y0, px, py)
                e2 = edge_value(x0, y0, x1, y1, px, py)
                lo, hi = i0, i1
                if scanline:
                    # The span is where all three edge tests pass along this row: no test per pixel.
                    lo, hi = _span(e0 + bias0, step0, lo, hi)
                    lo, hi = _span(e1 + bias1, step1, lo, hi)
                    lo, hi = _span(e2 + bias2, step2, lo, hi)
                for i in range(lo, hi + 1):
                    w0 = e0 + step0 * i
                    w1 = e1 + step1 * i
                    w2 = e2 + step2 * i
                    if scanline or (w0 + bias0 >= 0 and w1 + bias1 >= 0 and w2 + bias2 >= 0):
                        depth_test(
                            t, w0, w1, w2, area2, z0, z1, z2, s, j, i, height, out.depth, out.clipped_tri_id
                        )


@helper
def clear_band(band, height, depth_clear, out):
    """Clear the band's rows of every plane of ``out`` (a :class:`SampleBuffer`)."""
    # Window rows [lo, hi) of the band are image rows [H - hi, H - lo).
    window_row_lo = band * BAND
    window_row_hi = smaller(window_row_lo + BAND, height)
    out.depth[:, height - window_row_hi : height - window_row_lo] = depth_clear  # the far plane, 1.0
    out.clipped_tri_id[:, height - window_row_hi : height - window_row_lo] = -1


@helper
def look_up_faces(band, height, source, out):
    """The source face of each sample's triangle in the band's rows of ``out``."""
    window_row_lo = band * BAND
    window_row_hi = smaller(window_row_lo + BAND, height)
    for s in range(out.clipped_tri_id.shape[0]):
        for image_row in range(height - window_row_hi, height - window_row_lo):
            for col in range(out.clipped_tri_id.shape[2]):
                t = out.clipped_tri_id[s, image_row, col]
                out.face_id[s, image_row, col] = source[t] if t >= 0 else -1


@helper
def draw_band(band, bins, triangles, window, width, height, scanline, offsets, depth_clear, out):
    """One band: clear its rows, rasterize its triangles in list order, look up their faces."""
    clear_band(band, height, depth_clear, out)
    tris = bins.members[bins.offsets[band] : bins.offsets[band + 1]]
    rasterize_band(band, tris, triangles, window, width, height, scanline, offsets, out)
    look_up_faces(band, height, triangles.source, out)


@kernel
def draw_bands(start, stop, bins, triangles, window, width, height, scanline, offsets, depth_clear, out):
    """Bands ``[start, stop)``: clear the band's rows of every sample plane of ``out`` (a
    :class:`SampleBuffer`), then rasterize its triangles in list order and look up the source
    face of each sample's triangle. No two bands share a pixel, so the buffer is the same for
    any number of threads. (Clearing and looking up here rather than with numpy keeps that work
    parallel and the rows hot in cache.)"""
    for band in range(start, stop):
        draw_band(band, bins, triangles, window, width, height, scanline, offsets, depth_clear, out)


def sample_coverage(
    triangles: Triangles,
    bins: Bins,
    window: WindowVertices,
    width: int,
    height: int,
    offsets: np.ndarray,
    scanline: bool = False,
    depth_clear: float = 1.0,
) -> SampleBuffer:
    """The :class:`SampleBuffer` of the binned triangles at the samples ``offsets`` ((S, 2) int64,
    fixed point from the pixel centre, y up; :func:`raster_edu.raster.samples.sample_offsets`).
    The triangles must have been set up with a box that reaches the samples
    (:func:`raster_edu.raster.setup.setup_triangles`' ``reach``)."""
    out = SampleBuffer.empty(len(offsets), height, width)
    args = band_args(triangles, bins, window, width, height, offsets, scanline, depth_clear)
    run_chunks(draw_bands, len(bins.offsets) - 1, BAND_CHUNK, *args, out)
    return out


def band_args(triangles, bins, window, width, height, offsets, scanline, depth_clear) -> tuple:
    """What every band-drawing kernel takes after ``start, stop``, in its order."""
    offsets = np.ascontiguousarray(offsets, dtype=np.int64)
    return bins, triangles, window, width, height, scanline, offsets, float(depth_clear)


def coverage_and_depth(
    triangles: Triangles,
    bins: Bins,
    window: WindowVertices,
    width: int,
    height: int,
    scanline: bool = False,
    depth_clear: float = 1.0,
) -> VisibilityBuffer:
    """The visibility buffer of the binned triangles: depth test LESS against a buffer cleared
    to ``depth_clear`` (1.0, the far plane; 0.0 is the ``depth_cleared_to_near`` mistake)."""
    samples = sample_coverage(triangles, bins, window, width, height, PIXEL_CENTRE, scanline, depth_clear)
    return samples.sample(0)
