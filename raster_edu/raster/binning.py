"""Binning: sorting triangles into bands of rows, so that bands can be drawn in parallel.

Each band of :data:`BAND` image rows gets the list of triangles whose bounding box reaches into
it, in the mesh's order (the order matters: the depth test keeps the first of two equal depths).
A triangle's bounding box comes from the same fixed-point setup the rasterizers use
(:mod:`raster_edu.raster.edges`), so a band never misses a pixel the triangle covers.
"""

from __future__ import annotations

import numpy as np
from numba import njit

from raster_edu.core.workers import run_chunks
from raster_edu.raster.edges import bounding_box, triangle_setup

BAND = 8  # rows per band; bands are the unit of parallel work
TRIANGLE_CHUNK = 32768  # triangles per unit of parallel work in binning


@njit(cache=True, no_cfunc_wrapper=True, nogil=True, _nrt=False)
def count_bands(start, stop, chunk, tri_corners, x, y, width, height, cull_backfaces, first, last, counts):
    """Binning, first pass over triangles ``[start, stop)``: the bands each one touches.

    A triangle that draws nothing (zero area, culled, or no pixel centre in its bounding box)
    gets an empty range. ``counts[k, b]`` is how many triangles of chunk ``k`` touch band ``b``.
    """
    k = start // chunk
    for t in range(start, stop):
        first[t], last[t] = 0, -1
        x0, y0, x1, y1, x2, y2, area2, _ = triangle_setup(x, y, tri_corners[t], cull_backfaces)
        if area2 == 0:
            continue
        i0, i1, j0, j1 = bounding_box(x0, y0, x1, y1, x2, y2, width, 0, height - 1)
        if i0 > i1 or j0 > j1:
            continue
        first[t], last[t] = j0 // BAND, j1 // BAND
        for b in range(first[t], last[t] + 1):
            counts[k, b] += 1


@njit(cache=True, no_cfunc_wrapper=True, nogil=True, _nrt=False)
def fill_bands(start, stop, chunk, first, last, cursor, members):
    """Binning, second pass: write triangles ``[start, stop)`` into their bands' lists.

    ``cursor[k, b]`` is where chunk ``k``'s part of band ``b``'s list begins; chunks follow each
    other in triangle order, so every band lists its triangles in the mesh's order."""
    k = start // chunk
    for t in range(start, stop):
        for b in range(first[t], last[t] + 1):
            members[cursor[k, b]] = t
            cursor[k, b] += 1


def bin_triangles(tri_corners, x, y, width, height, cull_backfaces):
    """Sort triangles into bands of BAND rows, keeping their order within each band.

    Returns ``(offsets, members)``: band b's triangles are ``members[offsets[b]:offsets[b+1]]``.
    Both passes run in parallel over chunks of triangles; the merge is a prefix sum in
    (band, chunk) order, so the lists do not depend on the thread count.
    """
    count = len(tri_corners)
    bands = (height + BAND - 1) // BAND
    chunks = max(1, -(-count // TRIANGLE_CHUNK))
    first = np.empty(count, dtype=np.int32)
    last = np.empty(count, dtype=np.int32)
    counts = np.zeros((chunks, bands), dtype=np.int64)
    run_chunks(
        count_bands,
        count,
        TRIANGLE_CHUNK,
        TRIANGLE_CHUNK,
        tri_corners,
        x,
        y,
        width,
        height,
        cull_backfaces,
        first,
        last,
        counts,
    )
    per_band = counts.sum(axis=0)
    offsets = np.zeros(bands + 1, dtype=np.int64)
    np.cumsum(per_band, out=offsets[1:])
    # Chunk k's part of band b starts after the earlier bands and after chunks 0..k-1 of band b.
    cursor = offsets[:-1][None, :] + np.cumsum(counts, axis=0) - counts
    members = np.empty(offsets[-1], dtype=np.int32)
    run_chunks(fill_bands, count, TRIANGLE_CHUNK, TRIANGLE_CHUNK, first, last, cursor, members)
    return offsets, members
