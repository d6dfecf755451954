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

from raster_edu.core.prefetch import prefetch
from raster_edu.core.scalars import larger, smaller
from raster_edu.core.workers import helper, kernel, run_chunks
from raster_edu.raster.binning import BAND, Bins
from raster_edu.raster.edges import (
    FIXED_LIMIT,
    HALF,
    SUBPIXEL,
    WindowVertices,
    ceil_div,
    edge_bias,
    edge_value,
    floor_div,
)
from raster_edu.raster.setup import Triangles

BAND_CHUNK = 4  # bands per unit of parallel work in drawing (each call of a kernel costs ~20 µs)
PIXEL_CENTRE = np.zeros((1, 2), dtype=np.int64)  # one sample, at the pixel centre: no anti-aliasing
# How much nearer than its nearest corner a triangle's early depth test takes it to be, relative
# to its depths' size: sample depths are a few float64 roundings (2^-53 each) from exact.
EARLY_DEPTH_MARGIN = 2.0**-40
SCRATCH_PAD = 8  # rows (of 3 int64) after each chunk's scratch: no two chunks share a cache line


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


class PixelSamples(NamedTuple):
    """The z-buffer while it is drawn: each pixel's samples side by side (row 0 = the buffer's
    top window row). The rasterizer walks a triangle pixel by pixel and tests all of a pixel's
    samples at once, so they share a cache line; :class:`SampleBuffer`, a plane per sample, is
    what the later stages read (with one sample the two are the same memory).

    depth : (rows, W, S) float64; clipped_tri_id : (rows, W, S) int32; face_id : (rows, W, S)
        int32 (or empty, where the faces are looked up later)
    farthest : (rows, W) float64 each pixel's farthest sample depth, for the early depth test of
        :func:`rasterize_band`; empty (0, 0): no early test (one sample, where it would be the
        depth test itself)
    """

    depth: np.ndarray
    clipped_tri_id: np.ndarray
    face_id: np.ndarray
    farthest: np.ndarray


class BandDrawing(NamedTuple):
    """What every band-drawing kernel reads besides its output: the binned triangles and how to
    draw them (:func:`band_drawing` builds it).

    bins : :class:`raster_edu.raster.binning.Bins`; triangles : :class:`raster_edu.raster.setup.Triangles`
    window : :class:`raster_edu.raster.edges.WindowVertices`
    width, height : the image in pixels; scanline : True for the scanline rasterizer
    offsets : (S, 2) int64 the samples, fixed point from the pixel centre, y up
    depth_clear : what the z-buffer is cleared to (1.0, the far plane)
    deltas : (chunks, S + SCRATCH_PAD, 3) int64, each chunk of bands' scratch for its
        triangles' sample constants
    """

    bins: Bins
    triangles: Triangles
    window: WindowVertices
    width: int
    height: int
    scanline: bool
    offsets: np.ndarray
    depth_clear: float
    deltas: np.ndarray


@helper(inline=True)
def sample_depth(w1, w2, inverse_area2, z0, z1, z2):
    """Window depth at a sample with edge values ``w1``, ``w2`` (opposite corners 1 and 2):
    ``z0 + (w1·(z1 − z0) + w2·(z2 − z0)) / area2``.

    The three edge values sum to ``area2`` exactly (integers), so this is the barycentric blend
    ``(w0·z0 + w1·z1 + w2·z2) / area2``, written from corner 0 so that a triangle whose corners
    share one depth gives that depth to the last bit (a mesh whose float32 depth rounds to the
    far plane draws nothing, as OpenGL's would not). ``inverse_area2`` is ``1 / area2``, worked
    out once per triangle: a multiplication per sample, not a division. The z-buffer
    (:func:`depth_test`) and the stencil pass (:mod:`raster_edu.raster.stencil`) both take their
    depth from here, so they agree bit for bit on the same triangle."""
    return z0 + (w1 * (z1 - z0) + w2 * (z2 - z0)) * inverse_area2


@helper(inline=True)
def depth_test(t, w1, w2, inverse_area2, z0, z1, z2, s, buffer_row, col, depth, clipped_tri_id):
    """Window depth is affine in screen space (:func:`sample_depth`); keep the fragment at sample
    ``s`` of the pixel (in the ``(rows, W, S)`` buffers) if it is nearer (LESS) and not beyond the
    far plane; returns whether it did.

    Clipping at the near plane makes z ≥ 0 in exact arithmetic. In floating point a crossing
    computed between clip coordinates of very different size (w = 1e30 and w = 1) can land off
    the plane, so depth is clamped at 0, as a depth buffer clamps what it stores."""
    z = larger(sample_depth(w1, w2, inverse_area2, z0, z1, z2), 0.0)
    if z < depth[buffer_row, col, s] and z <= 1.0:
        depth[buffer_row, col, s] = z
        clipped_tri_id[buffer_row, col, s] = t
        return True
    return False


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
def band_rows(band, height):
    """The window rows ``[lo, hi)`` of a band (the last band may be short)."""
    lo = band * BAND
    return lo, (lo + BAND if lo + BAND < height else height)


@helper
def rasterize_band(band, tris, drawing, deltas, top_row, out):
    """Rasterize the listed triangles into the window rows of one band, in list order, at every
    sample of ``drawing.offsets`` (``drawing`` a :class:`BandDrawing`; ``out`` is a
    :class:`PixelSamples` whose row 0 holds window row ``top_row``: ``height − 1`` for the whole
    image; ``deltas`` (S, 3) int64 is scratch).

    Sample ``s`` sits ``offsets[s]`` (fixed point, y up) from each pixel centre, so an edge
    function there is its value at the centre plus a constant of the edge and the sample,
    ``E(p + d) = E(p) + (b − a) × d``, worked out once per triangle. So one setup per triangle
    (its box from triangle setup, which reaches every sample), one walk over its pixels, and at
    each pixel every sample tested with the same exact integers as a centre: the top-left rule
    decides every sample that lies exactly on an edge, and a shared edge stays watertight at
    every sample. (The standard patterns are multiples of 1/16 pixel, so the offsets are exact in
    1/256-pixel fixed point.) A pixel none of whose samples can pass an edge (its value at the
    centre plus the edge's largest constant is negative) is skipped at once, and so is one whose
    every sample already holds something nearer than the triangle can be anywhere (an early,
    per-pixel depth test, as GPUs keep a coarse depth per tile: a triangle behind the surface
    drawn before it costs one comparison per pixel instead of S). Each sample still meets the
    triangles in list order and the skipped tests could not have passed, so the depth test
    keeps the same fragment as one pass per sample would. The triangles' corners and window
    coordinates lie scattered in arrays larger than the caches, so the loop prefetches them a
    few triangles ahead (:func:`raster_edu.core.prefetch.prefetch`)."""
    triangles, window, offsets, scanline = (
        drawing.triangles,
        drawing.window,
        drawing.offsets,
        drawing.scanline,
    )
    band_row_lo, band_row_end = band_rows(band, drawing.height)
    x, y, z = window.x_fixed, window.y_fixed, window.z_window
    count = offsets.shape[0]
    early = out.farthest.shape[0] > 0
    listed = len(tris)
    for k in range(listed):
        # Two triangles ahead, their corners' coordinates; four ahead, their corner indices.
        if k + 4 < listed:
            prefetch(triangles.corners, tris[k + 4])
        if k + 2 < listed:
            ahead = tris[k + 2]
            for corner in range(3):
                v = triangles.corners[ahead, corner]
                prefetch(x, v)
                prefetch(y, v)
                prefetch(z, v)
        t = tris[k]
        a, b, c = triangles.corners[t, 0], triangles.corners[t, 1], triangles.corners[t, 2]
        x0, y0, x1, y1, x2, y2 = x[a], y[a], x[b], y[b], x[c], y[c]
        z0, z1, z2 = z[a], z[b], z[c]
        inverse_area2 = 1.0 / triangles.area2[t]
        # w_k is the edge opposite corner k, from (xa, ya) along (ex_k, ey_k); stepping one pixel
        # right adds step_k. The biases make "w_k + bias_k ≥ 0" the top-left inclusion test.
        bias0 = edge_bias(x1, y1, x2, y2)
        bias1 = edge_bias(x2, y2, x0, y0)
        bias2 = edge_bias(x0, y0, x1, y1)
        ex0, ey0, ex1, ey1, ex2, ey2 = x2 - x1, y2 - y1, x0 - x2, y0 - y2, x1 - x0, y1 - y0
        step0, step1, step2 = -ey0 * SUBPIXEL, -ey1 * SUBPIXEL, -ey2 * SUBPIXEL
        # Each sample's constants, and each edge's largest: a pixel whose centre value plus it
        # fails the test has no sample on the inner side of that edge.
        far0 = far1 = far2 = -FIXED_LIMIT * FIXED_LIMIT
        for s in range(count):
            dx, dy = offsets[s, 0], offsets[s, 1]
            d0, d1, d2 = ex0 * dy - ey0 * dx, ex1 * dy - ey1 * dx, ex2 * dy - ey2 * dx
            deltas[s, 0], deltas[s, 1], deltas[s, 2] = d0, d1, d2
            far0 = d0 if d0 > far0 else far0
            far1 = d1 if d1 > far1 else far1
            far2 = d2 if d2 > far2 else far2
        # The nearest the triangle's depth can be computed anywhere, a hair nearer than its
        # nearest corner: the rounding of a sample's depth stays far inside that margin.
        nearest = 0.0
        if early:
            nearest = z0 if z0 < z1 else z1
            nearest = nearest if nearest < z2 else z2
            size = z0 if z0 > -z0 else -z0  # the largest |z_k|
            size = z1 if z1 > size else (-z1 if -z1 > size else size)
            size = z2 if z2 > size else (-z2 if -z2 > size else size)
            nearest -= (1.0 + size) * EARLY_DEPTH_MARGIN
        i0, i1 = triangles.box[t, 0], triangles.box[t, 1]
        j0 = triangles.box[t, 2] if triangles.box[t, 2] > band_row_lo else band_row_lo
        j1 = triangles.box[t, 3] if triangles.box[t, 3] < band_row_end - 1 else band_row_end - 1
        for j in range(j0, j1 + 1):
            # The biased edge values at the centre of column 0 of window row j.
            e0 = edge_value(x1, y1, x2, y2, HALF, j * SUBPIXEL + HALF) + bias0
            e1 = edge_value(x2, y2, x0, y0, HALF, j * SUBPIXEL + HALF) + bias1
            e2 = edge_value(x0, y0, x1, y1, HALF, j * SUBPIXEL + HALF) + bias2
            row = top_row - j
            if scanline:
                # Each sample's span is where all three edge tests pass along its row: no test
                # per pixel.
                for s in range(count):
                    s0, s1, s2 = e0 + deltas[s, 0], e1 + deltas[s, 1], e2 + deltas[s, 2]
                    lo, hi = _span(s0, step0, i0, i1)
                    lo, hi = _span(s1, step1, lo, hi)
                    lo, hi = _span(s2, step2, lo, hi)
                    for i in range(lo, hi + 1):
                        w1, w2 = s1 - bias1 + step1 * i, s2 - bias2 + step2 * i
                        depth_test(
                            t, w1, w2, inverse_area2, z0, z1, z2, s, row, i, out.depth, out.clipped_tri_id
                        )
                continue
            for i in range(i0, i1 + 1):
                w0, w1, w2 = e0 + step0 * i, e1 + step1 * i, e2 + step2 * i
                # All three tests at once: the OR of the values is negative if any of them is.
                if ((w0 + far0) | (w1 + far1) | (w2 + far2)) < 0:
                    continue
                if count == 1:  # then that was the sample's own test (the plain frame)
                    w1s, w2s = w1 + far1 - bias1, w2 + far2 - bias2
                    depth_test(
                        t, w1s, w2s, inverse_area2, z0, z1, z2, 0, row, i, out.depth, out.clipped_tri_id
                    )
                    continue
                if early and nearest > out.farthest[row, i]:
                    continue
                kept = False
                for s in range(count):
                    s0, s1, s2 = w0 + deltas[s, 0], w1 + deltas[s, 1], w2 + deltas[s, 2]
                    if (s0 | s1 | s2) >= 0:
                        w1s, w2s = s1 - bias1, s2 - bias2  # the edge values (w0's is not needed)
                        kept |= depth_test(
                            t,
                            w1s,
                            w2s,
                            inverse_area2,
                            z0,
                            z1,
                            z2,
                            s,
                            row,
                            i,
                            out.depth,
                            out.clipped_tri_id,
                        )
                if early and kept:
                    farthest = out.depth[row, i, 0]
                    for s in range(1, count):
                        farthest = out.depth[row, i, s] if out.depth[row, i, s] > farthest else farthest
                    out.farthest[row, i] = farthest


@helper
def clear_band(band, height, depth_clear, top_row, out):
    """Clear the band's rows of ``out`` (a :class:`PixelSamples` whose row 0 holds window row
    ``top_row``)."""
    window_row_lo, window_row_end = band_rows(band, height)
    rows = slice(top_row + 1 - window_row_end, top_row + 1 - window_row_lo)
    out.depth[rows] = depth_clear  # the far plane, 1.0
    out.clipped_tri_id[rows] = -1
    if out.farthest.shape[0] > 0:
        out.farthest[rows] = depth_clear


@helper
def look_up_faces(band, height, source, out):
    """The source face of each sample's triangle in the band's rows of ``out`` (the whole
    image's :class:`PixelSamples`)."""
    window_row_lo, window_row_end = band_rows(band, height)
    for image_row in range(height - window_row_end, height - window_row_lo):
        for col in range(out.clipped_tri_id.shape[1]):
            for s in range(out.clipped_tri_id.shape[2]):
                t = out.clipped_tri_id[image_row, col, s]
                out.face_id[image_row, col, s] = source[t] if t >= 0 else -1


@helper
def draw_band(band, drawing, deltas, top_row, out):
    """One band: clear its rows of ``out`` (a :class:`PixelSamples`; row 0 holds window row
    ``top_row``), rasterize its triangles (``drawing``, a :class:`BandDrawing`) in list order."""
    clear_band(band, drawing.height, drawing.depth_clear, top_row, out)
    bins = drawing.bins
    tris = bins.members[bins.offsets[band] : bins.offsets[band + 1]]
    rasterize_band(band, tris, drawing, deltas, top_row, out)


@kernel
def draw_bands(start, stop, drawing, out):
    """Bands ``[start, stop)`` of ``drawing`` (a :class:`BandDrawing`): clear the band's rows of
    ``out`` (the whole image's :class:`PixelSamples`), then rasterize its triangles in list order
    and look up the source face of each sample's triangle. No two bands share a pixel, so the
    buffer is the same for any number of threads. (Clearing and looking up here rather than with
    numpy keeps that work parallel and the rows hot in cache.) ``drawing.deltas[start //
    BAND_CHUNK]`` is this chunk's scratch."""
    scratch = drawing.deltas[start // BAND_CHUNK]
    for band in range(start, stop):
        draw_band(band, drawing, scratch, drawing.height - 1, out)
        look_up_faces(band, drawing.height, drawing.triangles.source, out)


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
    count = len(offsets)
    pixels = PixelSamples(
        np.empty((height, width, count)),
        np.empty((height, width, count), dtype=np.int32),
        np.empty((height, width, count), dtype=np.int32),
        np.empty((0, 0)),  # rasterize_band's early depth test pays only with several samples
    )
    drawing = band_drawing(triangles, bins, window, width, height, offsets, scanline, depth_clear)
    run_chunks(draw_bands, len(bins.offsets) - 1, BAND_CHUNK, drawing, pixels)
    # One plane per sample: with one sample the same memory, otherwise a copy (only tests and
    # lessons draw several samples this way; MSAA sorts each band as it goes).
    planes = (pixels.depth, pixels.clipped_tri_id, pixels.face_id)
    return SampleBuffer(*(np.ascontiguousarray(np.moveaxis(plane, 2, 0)) for plane in planes))


def band_drawing(triangles, bins, window, width, height, offsets, scanline, depth_clear) -> BandDrawing:
    """The :class:`BandDrawing` of binned triangles, with a scratch for every chunk of bands."""
    offsets = np.ascontiguousarray(offsets, dtype=np.int64)
    chunks = max(1, -(-(len(bins.offsets) - 1) // BAND_CHUNK))
    # Each chunk's rows padded by a cache line's worth: neighbouring chunks run on different
    # threads and write their scratch for every triangle; in one line, each write would take the
    # line from the other core (false sharing, see raster_edu.shade.shading._scratch).
    deltas = np.empty((chunks, len(offsets) + SCRATCH_PAD, 3), dtype=np.int64)
    return BandDrawing(
        bins, triangles, window, int(width), int(height), bool(scanline), offsets, float(depth_clear), deltas
    )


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
