"""Samples per pixel for anti-aliasing: the standard patterns, and the fragments of each pixel.

A pixel is a square, not a point: an edge that crosses it covers part of it, and one test at its
centre (all or nothing) turns every sloping edge into a staircase — *aliasing*, the edge's
detail finer than the pixel grid can hold. Anti-aliasing tests several *samples* per pixel and
averages (a box filter over the pixel). The positions are the standard ones of Direct3D (and
Vulkan's standard sample locations, which OpenGL implementations such as Mesa's llvmpipe use),
in 1/16 pixel from the pixel centre with y down: rotated grids rather than a regular one, so
that a near-horizontal or near-vertical edge meets every sample at a different offset.

- **SSAA** (supersampling) shades every sample: S times the work of a plain frame.
- **MSAA** (multisampling) tests coverage and depth at every sample but shades each triangle
  once per pixel, at the pixel centre, and gives that colour to all the samples it covers: the
  edges are smooth for about the cost of the coverage test. :func:`sort_pixel` finds the
  distinct triangles of each pixel (its *fragments*) from the per-sample visibility buffer
  (:class:`raster_edu.raster.coverage.SampleBuffer`), band by band as coverage fills it
  (:func:`sample_fragments`).
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from raster_edu.core.scalars import larger, smaller
from raster_edu.core.workers import helper, kernel, run_chunks
from raster_edu.raster.binning import BAND, Bins
from raster_edu.raster.coverage import (
    BAND_CHUNK,
    SampleBuffer,
    VisibilityBuffer,
    band_args,
    draw_band,
)
from raster_edu.raster.edges import SUBPIXEL, WindowVertices
from raster_edu.raster.setup import Triangles

# The standard sample positions, in 1/16 pixel from the pixel centre, x right and y *down*
# (the way Direct3D's and Vulkan's tables give them): sample k of S is PATTERNS[S][k].
PATTERNS = {
    1: ((0, 0),),
    2: ((4, 4), (-4, -4)),
    4: ((-2, -6), (6, -2), (-6, 2), (2, 6)),
    8: ((1, -3), (-1, 3), (5, 1), (-3, -5), (-5, 5), (-7, -1), (3, 7), (7, -7)),
    16: (
        *((1, 1), (-1, -3), (-3, 2), (4, -1), (-5, -2), (2, 5), (5, 3), (3, -5)),
        *((-2, 6), (0, -7), (-4, -6), (-6, 4), (-8, 0), (7, -4), (6, 7), (-7, -8)),
    ),
}


def sample_positions(count: int) -> np.ndarray:
    """``(count, 2)`` float: the samples of a pixel measured from its top-left corner, y down, in
    pixels (4×: (0.375, 0.125), (0.875, 0.375), (0.125, 0.625), (0.625, 0.875))."""
    return 0.5 + np.asarray(_pattern(count), dtype=np.float64) / 16.0


def sample_offsets(count: int) -> np.ndarray:
    """``(count, 2)`` int64: the samples from the pixel centre in window fixed point (1/256 pixel,
    y *up*), as the rasterizer's coverage test takes them. Exact: 1/16 pixel is 16 units."""
    pattern = np.asarray(_pattern(count), dtype=np.int64) * (SUBPIXEL // 16)
    return np.stack([pattern[:, 0], -pattern[:, 1]], axis=1)


def sample_reach(offsets: np.ndarray) -> int:
    """How far (fixed point, either axis) the farthest sample lies from the pixel centre."""
    return int(np.abs(offsets).max(initial=0))


def _pattern(count: int) -> tuple:
    if count not in PATTERNS:
        raise ValueError(f"render.samples: {count!r} is not one of {', '.join(map(str, PATTERNS))}")
    return PATTERNS[count]


class PixelFragments(NamedTuple):
    """The distinct triangles seen by the samples of each pixel, in the order of their first
    sample (row 0 = top). Fragment ``k`` of every pixel forms one image-sized layer; a pixel has
    as many fragments as distinct triangles among its samples (``layers`` at most).

    clipped_tri_id : (S, H, W) int32 fragment k's triangle, or −1 (the pixel has fewer)
    face_id : (S, H, W) int32 its source face, or −1
    depth : (S, H, W) float64 its depth at its first sample
    count : (S, H, W) int32 how many of the pixel's samples it covers (0 where −1)
    uncovered : (H, W) int32 how many samples show the background
    pixel : :class:`raster_edu.raster.coverage.VisibilityBuffer` what the frame's ``face_id`` and
        ``depth`` report: the fragment that covers the most samples (of two, the one whose first
        sample comes first in the pattern), or the background where more samples show it than
        any one triangle (its depth: the clear value); with one sample, that sample
    layers : int the most fragments any pixel has
    """

    clipped_tri_id: np.ndarray
    face_id: np.ndarray
    depth: np.ndarray
    count: np.ndarray
    uncovered: np.ndarray
    pixel: VisibilityBuffer
    layers: int

    def layer(self, k: int) -> VisibilityBuffer:
        """Fragment ``k`` of every pixel as a visibility buffer, ready to shade."""
        return VisibilityBuffer(self.depth[k], self.clipped_tri_id[k], self.face_id[k])


@helper(inline=True)
def sort_pixel(samples, row, col, out):
    """Sort the samples of pixel ``row``, ``col`` (``samples`` a :class:`SampleBuffer`) into its
    distinct triangles, filling the pixel in ``out`` (a :class:`PixelFragments` whose layers are
    cleared there); returns how many there are."""
    found = 0
    uncovered = 0
    first_uncovered = -1
    count_samples = samples.clipped_tri_id.shape[0]
    for s in range(count_samples):
        t = samples.clipped_tri_id[s, row, col]
        if t < 0:
            uncovered += 1
            if first_uncovered < 0:
                first_uncovered = s
            continue
        k = 0
        while k < found and out.clipped_tri_id[k, row, col] != t:
            k += 1
        if k == found:  # a triangle not seen at an earlier sample: a new fragment
            out.clipped_tri_id[k, row, col] = t
            out.face_id[k, row, col] = samples.face_id[s, row, col]
            out.depth[k, row, col] = samples.depth[s, row, col]
            out.count[k, row, col] = 0
            found += 1
        out.count[k, row, col] += 1
    out.uncovered[row, col] = uncovered
    # The pixel's record: the fragment of most samples (fragments are in first-sample order, so
    # the strict comparison keeps the earlier one on a tie); the background only if more
    # samples show it than any one triangle.
    best, best_count = -1, uncovered
    for k in range(found):
        n = out.count[k, row, col]
        if n > best_count or (best < 0 and n == best_count):
            best, best_count = k, n
    if best < 0:
        out.pixel.clipped_tri_id[row, col] = -1
        out.pixel.face_id[row, col] = -1
        out.pixel.depth[row, col] = samples.depth[first_uncovered, row, col]
    else:
        out.pixel.clipped_tri_id[row, col] = out.clipped_tri_id[best, row, col]
        out.pixel.face_id[row, col] = out.face_id[best, row, col]
        out.pixel.depth[row, col] = out.depth[best, row, col]
    return found


@kernel
def draw_fragment_bands(
    start,
    stop,
    bins,
    triangles,
    window,
    width,
    height,
    scanline,
    offsets,
    depth_clear,
    samples,
    out,
    most,
):
    """Bands ``[start, stop)`` as :func:`raster_edu.raster.coverage.draw_bands` draws them into
    ``samples``, then each pixel's fragments into ``out`` while the band's rows are in cache;
    ``most[start // BAND_CHUNK]``: the most fragments a pixel of these bands has."""
    layers = 0
    for band in range(start, stop):
        draw_band(band, bins, triangles, window, width, height, scanline, offsets, depth_clear, samples)
        window_row_lo = band * BAND
        window_row_hi = smaller(window_row_lo + BAND, height)
        # Every layer cleared over the band's rows at once (memory in runs), then the pixels
        # fill in the fragments they have.
        rows = slice(height - window_row_hi, height - window_row_lo)
        out.clipped_tri_id[:, rows] = -1
        out.face_id[:, rows] = -1
        out.depth[:, rows] = 1.0
        out.count[:, rows] = 0
        for image_row in range(height - window_row_hi, height - window_row_lo):
            for col in range(width):
                layers = larger(layers, sort_pixel(samples, image_row, col, out))
    most[start // BAND_CHUNK] = layers


def sample_fragments(
    triangles: Triangles,
    bins: Bins,
    window: WindowVertices,
    width: int,
    height: int,
    offsets: np.ndarray,
    scanline: bool = False,
    depth_clear: float = 1.0,
) -> tuple[SampleBuffer, PixelFragments]:
    """The visibility buffer at every sample (as :func:`raster_edu.raster.coverage.sample_coverage`
    draws it) and the :class:`PixelFragments` sorted out of it, in one pass over the bands."""
    count = len(offsets)
    planes = (count, height, width)
    samples = SampleBuffer.empty(count, height, width)
    out = PixelFragments(
        np.empty(planes, dtype=np.int32),
        np.empty(planes, dtype=np.int32),
        np.empty(planes),
        np.empty(planes, dtype=np.int32),
        np.empty((height, width), dtype=np.int32),
        VisibilityBuffer(
            np.empty((height, width)),
            np.empty((height, width), dtype=np.int32),
            np.empty((height, width), dtype=np.int32),
        ),
        0,
    )
    bands = len(bins.offsets) - 1
    most = np.zeros(max(1, -(-bands // BAND_CHUNK)), dtype=np.int64)
    args = band_args(triangles, bins, window, width, height, offsets, scanline, depth_clear)
    run_chunks(draw_fragment_bands, bands, BAND_CHUNK, *args, samples, out, most)
    return samples, out._replace(layers=int(most.max()))
