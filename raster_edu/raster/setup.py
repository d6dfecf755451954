"""Triangle setup: one record per triangle, computed once, read by every band it touches.

After clipping and the projection to window coordinates, each triangle is examined once: its
corners are put in counter-clockwise order (OpenGL's front faces), twice its area is worked out
in exact fixed point (0 means it draws nothing: zero area, a culled back face, a corner behind
the eye), and so is the box of pixel centres it can cover. Binning reads the box; coverage reads
the corners and the area; resolving a pixel reads the corners again. This is llvmpipe's setup
stage (its ``lp_rast_triangle``): work done per triangle, not per band or per pixel.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from raster_edu.core.workers import kernel, run_chunks
from raster_edu.raster.clipping import ClippedMesh
from raster_edu.raster.edges import WindowVertices, bounding_box, triangle_setup

TRIANGLE_CHUNK = 32768  # triangles per unit of parallel work in setup and binning


class Triangles(NamedTuple):
    """The setup record: what the later stages know about each (clipped) triangle.

    corners : (t, 3) int32 vertex indices (into :class:`raster_edu.raster.edges.WindowVertices`)
        in counter-clockwise window order
    source : (t,) int32 the mesh face the triangle comes from
    swapped : (t,) bool corners 1 and 2 were exchanged to make the order counter-clockwise
    area2 : (t,) int64 twice the window area in fixed-point units; 0: the triangle draws nothing
    box : (t, 4) int32 ``[first column, last column, first window row, last window row]`` whose
        pixel centres (or samples, see ``reach``) the triangle can cover (empty when first > last)
    clip_weights : (k, 3) float64 barycentric weights, in the source face, of the vertices the
        clipper made: vertex ``first_clipped + i`` has weights ``clip_weights[i]``
    first_clipped : int the index of the first vertex the clipper made
    """

    corners: np.ndarray
    source: np.ndarray
    swapped: np.ndarray
    area2: np.ndarray
    box: np.ndarray
    clip_weights: np.ndarray
    first_clipped: int


@kernel
def setup_kernel(start, stop, tri_corners, window, width, height, cull_backfaces, reach, out):
    """Triangles ``[start, stop)`` of ``tri_corners``: fill their rows of ``out`` (a
    :class:`Triangles`; ``source`` and the clip weights are already there)."""
    for t in range(start, stop):
        corners = tri_corners[t]
        x0, y0, x1, y1, x2, y2, area2, swapped = triangle_setup(
            window.x_fixed, window.y_fixed, corners, cull_backfaces
        )
        a, b, c = corners[0], corners[1], corners[2]
        if swapped:
            b, c = c, b
        # A corner with w <= 0 left after clipping (possible only for hand-made clip coordinates
        # such as w = 0 at the origin, which no plane cuts away) has no place on screen.
        if window.inv_w[a] <= 0.0 or window.inv_w[b] <= 0.0 or window.inv_w[c] <= 0.0:
            area2 = 0
        i0, i1, j0, j1 = bounding_box(x0, y0, x1, y1, x2, y2, width, 0, height - 1, reach)
        if i0 > i1 or j0 > j1:
            area2 = 0  # no pixel centre (or sample) inside its box: nothing to draw
        out.corners[t, 0], out.corners[t, 1], out.corners[t, 2] = a, b, c
        out.swapped[t] = swapped
        out.area2[t] = area2
        out.box[t, 0], out.box[t, 1], out.box[t, 2], out.box[t, 3] = i0, i1, j0, j1


def setup_triangles(
    clipped: ClippedMesh,
    window: WindowVertices,
    width: int,
    height: int,
    cull_backfaces: bool,
    reach: int = 0,
) -> Triangles:
    """The :class:`Triangles` record of every triangle of ``clipped``, in its order.

    ``reach`` (fixed point) widens each box to the pixels that have a sample within ``reach``
    of their centre inside the triangle (multisampling,
    :func:`raster_edu.raster.samples.sample_reach`); 0: pixel centres only."""
    count = len(clipped.tri_corners)
    out = Triangles(
        np.empty((count, 3), dtype=np.int32),
        clipped.tri_source,
        np.empty(count, dtype=np.bool_),
        np.empty(count, dtype=np.int64),
        np.empty((count, 4), dtype=np.int32),
        clipped.clip_weights,
        clipped.first_clipped,
    )
    run_chunks(
        setup_kernel,
        count,
        TRIANGLE_CHUNK,
        clipped.tri_corners,
        window,
        width,
        height,
        cull_backfaces,
        int(reach),
        out,
    )
    return out
