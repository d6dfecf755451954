"""Binning: sorting triangles into bands of rows, so that bands can be drawn in parallel.

Each band of :data:`BAND` window rows gets the list of triangles whose box of pixel centres
(from triangle setup, :mod:`raster_edu.raster.setup`) reaches into it, in the mesh's order (the
order matters: the depth test keeps the first of two equal depths). The box comes from the same
fixed-point corners the rasterizers use, so a band never misses a pixel the triangle covers.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from raster_edu.core.workers import kernel, run_chunks
from raster_edu.raster.setup import TRIANGLE_CHUNK, Triangles

BAND = 16  # window rows per band; bands are the unit of parallel work


class Bins(NamedTuple):
    """Band b's triangles (indices into :class:`raster_edu.raster.setup.Triangles`) are
    ``members[offsets[b] : offsets[b + 1]]``, in triangle order.

    offsets : (bands + 1,) int64; members : (entries,) int32
    """

    offsets: np.ndarray
    members: np.ndarray


@kernel
def count_bands(start, stop, chunk, area2, box, counts):
    """Binning, first pass over triangles ``[start, stop)``: ``counts[k, b]`` is how many
    triangles of chunk ``k`` touch band ``b`` (a triangle that draws nothing touches none)."""
    k = start // chunk
    for t in range(start, stop):
        if area2[t] == 0:
            continue
        for b in range(box[t, 2] // BAND, box[t, 3] // BAND + 1):
            counts[k, b] += 1


@kernel
def fill_bands(start, stop, chunk, area2, box, cursor, members):
    """Binning, second pass: write triangles ``[start, stop)`` into their bands' lists.

    ``cursor[k, b]`` is where chunk ``k``'s part of band ``b``'s list begins; chunks follow each
    other in triangle order, so every band lists its triangles in the mesh's order."""
    k = start // chunk
    for t in range(start, stop):
        if area2[t] == 0:
            continue
        for b in range(box[t, 2] // BAND, box[t, 3] // BAND + 1):
            members[cursor[k, b]] = t
            cursor[k, b] += 1


def bin_triangles(triangles: Triangles, height: int) -> Bins:
    """Sort the drawn triangles into bands of BAND window rows, keeping their order in each band.

    Both passes run in parallel over chunks of triangles; the merge is a prefix sum in
    (band, chunk) order, so the lists do not depend on the thread count.
    """
    count = len(triangles.area2)
    bands = (height + BAND - 1) // BAND
    chunks = max(1, -(-count // TRIANGLE_CHUNK))
    counts = np.zeros((chunks, bands), dtype=np.int64)
    run_chunks(count_bands, count, TRIANGLE_CHUNK, TRIANGLE_CHUNK, triangles.area2, triangles.box, counts)
    offsets = np.zeros(bands + 1, dtype=np.int64)
    np.cumsum(counts.sum(axis=0), out=offsets[1:])
    # Chunk k's part of band b starts after the earlier bands and after chunks 0..k-1 of band b.
    cursor = offsets[:-1][None, :] + np.cumsum(counts, axis=0) - counts
    members = np.empty(offsets[-1], dtype=np.int32)
    run_chunks(
        fill_bands, count, TRIANGLE_CHUNK, TRIANGLE_CHUNK, triangles.area2, triangles.box, cursor, members
    )
    return Bins(offsets, members)
