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
  distinct triangles of each pixel (its *fragments*) among its samples, band by band as
  coverage fills them (:class:`raster_edu.raster.coverage.PixelSamples`,
  :func:`sample_fragments`): each pixel's main fragment (the one of most samples) in
  image-sized arrays, the others, which only edge pixels have, in a compact list.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from raster_edu.core.workers import helper, kernel, run_chunks
from raster_edu.raster.binning import BAND, Bins
from raster_edu.raster.coverage import (
    BAND_CHUNK,
    SCRATCH_PAD,
    PixelSamples,
    SampleBuffer,
    VisibilityBuffer,
    band_drawing,
    band_rows,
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


class FragmentList(NamedTuple):
    """Fragments one entry each, in the order :func:`sample_fragments` sorted their pixels.

    clipped_tri_id : (n,) int32 the fragment's triangle in :class:`raster_edu.raster.setup.Triangles`
    face_id : (n,) int32 its source face
    depth : (n,) float64 its depth at its first sample
    count : (n,) int32 how many of its pixel's samples it covers
    pixel : (n, 2) int32 its pixel: ``(column, window row)`` (window rows count up from the bottom)
    """

    clipped_tri_id: np.ndarray
    face_id: np.ndarray
    depth: np.ndarray
    count: np.ndarray
    pixel: np.ndarray


class PixelFragments(NamedTuple):
    """The distinct triangles seen by the samples of each pixel (its *fragments*): the main one of
    every pixel in image-sized arrays, the others, which only pixels on an edge have, in a
    compact list.

    pixel : :class:`raster_edu.raster.coverage.VisibilityBuffer` each pixel's main fragment, what
        the frame's ``face_id`` and ``depth`` report: the fragment that covers the most samples
        (of two, the one whose first sample comes first in the pattern; its depth at that
        sample), or the background where more samples show it than any one triangle (its depth:
        the clear value); with one sample, that sample
    count : (H, W) int32 how many samples the main fragment covers (0 where it is the background)
    uncovered : (H, W) int32 how many samples show the background
    extra : :class:`FragmentList` every other fragment, a pixel's in the order of their first
        sample; with one sample, none
    starts : (chunks + 1,) int64 the list's entries from bands ``[k · BAND_CHUNK, (k + 1) ·
        BAND_CHUNK)`` are ``extra[starts[k] : starts[k + 1]]``, in the order
        :func:`draw_fragment_bands` visits their pixels
    layers : int the most fragments any pixel has
    """

    pixel: VisibilityBuffer
    count: np.ndarray
    uncovered: np.ndarray
    extra: FragmentList
    starts: np.ndarray
    layers: int

    def per_pixel(self) -> np.ndarray:
        """``(H, W) int64``: how many fragments each pixel has (how often MSAA shades it)."""
        height, width = self.count.shape
        shown = (self.pixel.clipped_tri_id >= 0).astype(np.int64)
        cols, window_rows = self.extra.pixel[:, 0], self.extra.pixel[:, 1]
        shown += np.bincount((height - 1 - window_rows) * width + cols, minlength=height * width).reshape(
            height, width
        )
        return shown


@helper(inline=True)
def sort_pixel(
    band, buffer_row, col, image_row, window_row, source, pixel, count, uncovered, extra, cursor, seen
):
    """Sort the samples of pixel ``buffer_row``, ``col`` of ``band`` (a
    :class:`raster_edu.raster.coverage.PixelSamples` of one band's rows; window row
    ``window_row``) into its distinct triangles: the main one into image row ``image_row`` of
    ``pixel`` (a :class:`raster_edu.raster.coverage.VisibilityBuffer`), ``count`` and
    ``uncovered``, the others into ``extra`` (a :class:`FragmentList`) from entry ``cursor`` on
    (``source``: each triangle's face; ``seen`` (2, S) int64 scratch). Returns ``(fragments,
    cursor)``: how many the pixel has, and where the list goes on."""
    ids, depth = band.clipped_tri_id, band.depth
    row = buffer_row
    first = ids[row, col, 0]
    same = 1
    while same < ids.shape[2] and ids[row, col, same] == first:
        same += 1
    if same == ids.shape[2]:  # one triangle, or the background, at every sample: most pixels
        pixel.clipped_tri_id[image_row, col] = first
        pixel.face_id[image_row, col] = source[first] if first >= 0 else -1
        pixel.depth[image_row, col] = depth[row, col, 0]
        count[image_row, col] = same if first >= 0 else 0
        uncovered[image_row, col] = 0 if first >= 0 else same
        return (1 if first >= 0 else 0), cursor
    # The distinct triangles in the order of their first sample: seen[0, k] is fragment k's
    # first sample, seen[1, k] how many samples it covers.
    found, empty, first_empty = 0, 0, -1
    for s in range(ids.shape[2]):
        t = ids[row, col, s]
        if t < 0:
            empty += 1
            first_empty = s if first_empty < 0 else first_empty
            continue
        k = 0
        while k < found and ids[row, col, seen[0, k]] != t:
            k += 1
        if k == found:
            seen[0, k], seen[1, k] = s, 0
            found += 1
        seen[1, k] += 1
    # The main fragment: most samples (the strict comparison keeps the earlier on a tie); the
    # background only if more samples show it than any one triangle.
    best, best_count = -1, empty
    for k in range(found):
        if seen[1, k] > best_count or (best < 0 and seen[1, k] == best_count):
            best, best_count = k, seen[1, k]
    main = seen[0, best] if best >= 0 else first_empty
    t = ids[row, col, main]
    pixel.clipped_tri_id[image_row, col] = t
    pixel.face_id[image_row, col] = source[t] if t >= 0 else -1
    pixel.depth[image_row, col] = depth[row, col, main]
    count[image_row, col] = best_count if best >= 0 else 0
    uncovered[image_row, col] = empty
    for k in range(found):
        if k != best:
            s = seen[0, k]
            t = ids[row, col, s]
            extra.clipped_tri_id[cursor] = t
            extra.face_id[cursor] = source[t]
            extra.depth[cursor] = depth[row, col, s]
            extra.count[cursor] = seen[1, k]
            extra.pixel[cursor, 0], extra.pixel[cursor, 1] = col, window_row
            cursor += 1
    return found, cursor


@helper
def store_band(band, height, source, buffer, out):
    """Copy one band's buffer (a :class:`raster_edu.raster.coverage.PixelSamples`, row 0 the
    band's top row) into its rows of ``out`` (the whole image's :class:`SampleBuffer`), with each
    sample's source face."""
    window_row_lo, window_row_end = band_rows(band, height)
    for s in range(buffer.depth.shape[2]):
        for row in range(window_row_end - window_row_lo):
            image_row = height - window_row_end + row
            for col in range(buffer.depth.shape[1]):
                t = buffer.clipped_tri_id[row, col, s]
                out.depth[s, image_row, col] = buffer.depth[row, col, s]
                out.clipped_tri_id[s, image_row, col] = t
                out.face_id[s, image_row, col] = source[t] if t >= 0 else -1


@kernel
def draw_fragment_bands(
    start,
    stop,
    drawing,
    buffers,
    keep,
    samples,
    pixel,
    count,
    uncovered,
    extra,
    capacity,
    used,
    most,
    seen,
):
    """Bands ``[start, stop)`` of ``drawing`` (a :class:`raster_edu.raster.coverage.BandDrawing`)
    as :func:`raster_edu.raster.coverage.draw_bands` draws them, each into this chunk's one-band
    buffer (``buffers`` holds one
    :class:`raster_edu.raster.coverage.PixelSamples` per chunk, ``(chunks, BAND, W, S)``), then
    each pixel's fragments sorted out of it while it is in cache: the main ones into ``pixel``,
    ``count`` and ``uncovered``, the others into ``extra`` from entry ``k · capacity`` on
    (``k = start // BAND_CHUNK``: every chunk has its own part of the list). If ``keep``, the
    band is also stored into ``samples`` (the whole image's buffer). ``used[k]``: how many
    entries chunk ``k`` wrote; ``most[k]``: the most fragments a pixel of these bands has;
    ``seen[k]``: the chunk's scratch for :func:`sort_pixel`."""
    k = start // BAND_CHUNK
    height, width, source = drawing.height, drawing.width, drawing.triangles.source
    band_buffer = PixelSamples(
        buffers.depth[k], buffers.clipped_tri_id[k], buffers.face_id[k], buffers.farthest[k]
    )
    pixel_scratch = seen[k]
    cursor = k * capacity
    layers = 0
    for band in range(start, stop):
        window_row_lo, window_row_end = band_rows(band, height)
        top_row = window_row_end - 1
        draw_band(band, drawing, drawing.deltas[k], top_row, band_buffer)
        if keep:
            store_band(band, height, source, band_buffer, samples)
        for row in range(window_row_end - window_row_lo):
            image_row = height - window_row_end + row
            for col in range(width):
                found, cursor = sort_pixel(
                    band_buffer,
                    row,
                    col,
                    image_row,
                    top_row - row,
                    source,
                    pixel,
                    count,
                    uncovered,
                    extra,
                    cursor,
                    pixel_scratch,
                )
                layers = found if found > layers else layers
    used[k] = cursor - k * capacity
    most[k] = layers


def _fragment_list(length: int) -> FragmentList:
    return FragmentList(
        np.empty(length, dtype=np.int32),
        np.empty(length, dtype=np.int32),
        np.empty(length),
        np.empty(length, dtype=np.int32),
        np.empty((length, 2), dtype=np.int32),
    )


def sample_fragments(
    triangles: Triangles,
    bins: Bins,
    window: WindowVertices,
    width: int,
    height: int,
    offsets: np.ndarray,
    scanline: bool = False,
    depth_clear: float = 1.0,
    keep_samples: bool = True,
) -> tuple[SampleBuffer | None, PixelFragments]:
    """The visibility buffer at every sample (as :func:`raster_edu.raster.coverage.sample_coverage`
    draws it; ``None`` unless ``keep_samples``: MSAA needs only the fragments) and the
    :class:`PixelFragments` sorted out of it, in one pass over the bands."""
    count = len(offsets)
    samples = SampleBuffer.empty(*((count, height, width) if keep_samples else (count, 0, 0)))
    pixel = VisibilityBuffer(
        np.empty((height, width)),
        np.empty((height, width), dtype=np.int32),
        np.empty((height, width), dtype=np.int32),
    )
    main_count = np.empty((height, width), dtype=np.int32)
    uncovered = np.empty((height, width), dtype=np.int32)
    bands = len(bins.offsets) - 1
    chunks = max(1, -(-bands // BAND_CHUNK))
    buffers = PixelSamples(
        np.empty((chunks, BAND, width, count)),
        np.empty((chunks, BAND, width, count), dtype=np.int32),
        np.empty((chunks, 0, 0, 0), dtype=np.int32),  # the faces are looked up as they are sorted
        np.empty((chunks, BAND, width) if count > 1 else (chunks, 0, 0)),
    )
    # Room for every pixel of a chunk to have count − 1 others (pages never written cost nothing).
    capacity = BAND_CHUNK * BAND * width * (count - 1)
    room = _fragment_list(chunks * capacity)
    used = np.zeros(chunks, dtype=np.int64)
    most = np.zeros(chunks, dtype=np.int64)
    drawing = band_drawing(triangles, bins, window, width, height, offsets, scanline, depth_clear)
    seen = np.empty((chunks, 2, count + SCRATCH_PAD), dtype=np.int64)  # padded as the drawing's scratch
    outputs = (samples, pixel, main_count, uncovered, room, capacity, used, most, seen)
    run_chunks(draw_fragment_bands, bands, BAND_CHUNK, drawing, buffers, keep_samples, *outputs)
    starts = np.zeros(chunks + 1, dtype=np.int64)
    np.cumsum(used, out=starts[1:])
    extra = _fragment_list(int(starts[-1]))
    for k in range(chunks):  # each chunk's part, one after the other
        for whole, part in zip(room, extra):
            part[starts[k] : starts[k + 1]] = whole[k * capacity : k * capacity + used[k]]
    fragments = PixelFragments(pixel, main_count, uncovered, extra, starts, int(most.max()))
    return (samples if keep_samples else None), fragments
