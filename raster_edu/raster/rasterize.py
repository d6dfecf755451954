"""Rasterization: which pixels each triangle covers, and which triangle is nearest at each pixel.

The stages, each in its own module: clipping (:mod:`raster_edu.raster.clipping`), window coordinates
in 1/256-pixel fixed point and the edge functions with the top-left rule
(:mod:`raster_edu.raster.edges`), sorting triangles into bands of rows (:mod:`raster_edu.raster.binning`);
here, the two ways of walking a triangle, the z-buffer, and the barycentric weights per pixel.

Two rasterizers give identical coverage:

- ``barycentric`` walks each triangle's bounding box and tests the three edge functions;
- ``scanline`` works out, row by row, the exact span between the left and right edges and
  fills it. Both use the same integer edge values, so they agree pixel for pixel.

The output is a small per-pixel record (:class:`Fragments`): the source face, window depth and
barycentric weights with respect to the face's corners. Shading reads only that record.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numba import njit

from raster_edu.core.workers import helper, run_chunks
from raster_edu.raster import clipping
from raster_edu.raster.binning import BAND, TRIANGLE_CHUNK, bin_triangles
from raster_edu.raster.clipping import classify_faces, vertex_outcodes
from raster_edu.raster.edges import (
    HALF,
    SUBPIXEL,
    VERTEX_CHUNK,
    bounding_box,
    ceil_div,
    edge_bias,
    edge_value,
    floor_div,
    triangle_setup,
    window_coordinates,
)
from raster_edu.scene.choices import INTERPOLATIONS, RASTERIZERS
from raster_edu.scene.validation import as_number, check_image_size

BAND_CHUNK = 2  # bands per unit of parallel work in drawing
# The largest clip coordinate accepted: float32's range, the precision of a GPU vertex stage.
MAX_CLIP = float(np.finfo(np.float32).max)


@dataclass(frozen=True)
class Fragments:
    """What the rasterizer hands to shading, one entry per pixel (row 0 = top).

    face_id : (H, W) int32, the covering source face or −1
    depth : (H, W) float64, window depth in [0, 1] (1 where uncovered: the far plane)
    bary : (H, W, 3) float64, weights of the face's three corners (sum 1; 0 where uncovered)
    """

    face_id: np.ndarray
    depth: np.ndarray
    bary: np.ndarray


@njit(cache=True, no_cfunc_wrapper=True, inline="always")
def _depth_test(t, w0, w1, w2, area2, z0, z1, z2, j, i, height, depth, tri_buf):
    """Window depth is affine in screen space; keep the fragment if it is nearer (LESS) and not
    beyond the far plane.

    Clipping at the near plane makes z ≥ 0 in exact arithmetic. In floating point a crossing
    computed between clip coordinates of very different size (w = 1e30 and w = 1) can land off
    the plane, so depth is clamped at 0, as a depth buffer clamps what it stores."""
    z = max((w0 * z0 + w1 * z1 + w2 * z2) / area2, 0.0)
    row = height - 1 - j
    if z < depth[row, i] and z <= 1.0:
        depth[row, i] = z
        tri_buf[row, i] = t


@njit(cache=True, no_cfunc_wrapper=True, inline="always")
def _span(e_at_0, step, lo, hi):
    """Columns ``i`` in ``[lo, hi]`` with ``e_at_0 + step·i ≥ 0`` (exact integer arithmetic)."""
    if step > 0:
        lo = max(lo, ceil_div(-e_at_0, step))
    elif step < 0:
        hi = min(hi, floor_div(e_at_0, -step))
    elif e_at_0 < 0:
        return lo, lo - 1
    return lo, hi


@helper(_nrt=False)
def rasterize_band(band, tris, tri_corners, x, y, z, width, height, cull_backfaces, scanline, depth, tri_buf):
    """Rasterize the listed triangles into the rows of one band, in list order."""
    row_lo = band * BAND
    row_hi = min(row_lo + BAND, height) - 1
    for t in tris:
        c = tri_corners[t]
        x0, y0, x1, y1, x2, y2, area2, swapped = triangle_setup(x, y, c, cull_backfaces)
        if area2 == 0:
            continue
        z0, z1, z2 = z[c[0]], z[c[1]], z[c[2]]
        if swapped:
            z1, z2 = z2, z1
        i0, i1, j0, j1 = bounding_box(x0, y0, x1, y1, x2, y2, width, row_lo, row_hi)
        if i0 > i1 or j0 > j1:
            continue
        # w_k is the edge opposite corner k; stepping one pixel right adds step_k.
        bias0 = edge_bias(x1, y1, x2, y2)
        bias1 = edge_bias(x2, y2, x0, y0)
        bias2 = edge_bias(x0, y0, x1, y1)
        step0 = -(y2 - y1) * SUBPIXEL
        step1 = -(y0 - y2) * SUBPIXEL
        step2 = -(y1 - y0) * SUBPIXEL
        for j in range(j0, j1 + 1):
            py = j * SUBPIXEL + HALF
            px = HALF  # the centre of column 0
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
                    _depth_test(t, w0, w1, w2, area2, z0, z1, z2, j, i, height, depth, tri_buf)


@helper(_nrt=False)
def resolve_rows(
    row_lo,
    row_hi,
    tri_buf,
    tri_corners,
    tri_source,
    weights,
    n_original,
    x,
    y,
    inv_w,
    perspective,
    out_face,
    out_bary,
):
    """Barycentric weights of the source face at every pixel centre of image rows
    ``[row_lo, row_hi)`` (0 and face −1 where nothing was drawn).

    Screen-space weights ``λ_k = w_k / area`` are affine in the window. Attributes are affine in
    *world* space, which the divide by w has bent; ``λ_k / w_k`` renormalised undoes that (the
    ``affine`` switch skips it, to show what goes wrong)."""
    height, width = tri_buf.shape
    for row in range(row_lo, row_hi):
        j = height - 1 - row
        py = j * SUBPIXEL + HALF
        for i in range(width):
            t = tri_buf[row, i]
            if t < 0:
                out_face[row, i] = -1
                out_bary[row, i, 0], out_bary[row, i, 1], out_bary[row, i, 2] = 0.0, 0.0, 0.0
                continue
            c = tri_corners[t]
            px = i * SUBPIXEL + HALF
            w0 = edge_value(x[c[1]], y[c[1]], x[c[2]], y[c[2]], px, py)
            w1 = edge_value(x[c[2]], y[c[2]], x[c[0]], y[c[0]], px, py)
            w2 = edge_value(x[c[0]], y[c[0]], x[c[1]], y[c[1]], px, py)
            # Reciprocals, then products: one division instead of three (each is several times
            # the cost of a product), at the price of the last bit.
            inverse = 1.0 / (w0 + w1 + w2)
            b0, b1, b2 = w0 * inverse, w1 * inverse, w2 * inverse
            if perspective:
                b0, b1, b2 = b0 * inv_w[c[0]], b1 * inv_w[c[1]], b2 * inv_w[c[2]]
                inverse = 1.0 / (b0 + b1 + b2)
                b0, b1, b2 = b0 * inverse, b1 * inverse, b2 * inverse
            out_face[row, i] = tri_source[t]
            if c[0] < n_original:
                out_bary[row, i, 0], out_bary[row, i, 1], out_bary[row, i, 2] = b0, b1, b2
            else:
                # A clipped triangle: its corners are mixtures of the source face's corners.
                for k in range(3):
                    out_bary[row, i, k] = (
                        b0 * weights[c[0] - n_original, k]
                        + b1 * weights[c[1] - n_original, k]
                        + b2 * weights[c[2] - n_original, k]
                    )


@njit(cache=True, no_cfunc_wrapper=True, nogil=True, _nrt=False)
def draw_bands(
    start,
    stop,
    offsets,
    members,
    tri_corners,
    tri_source,
    weights,
    n_original,
    x,
    y,
    z,
    inv_w,
    width,
    height,
    cull_backfaces,
    scanline,
    perspective,
    depth_clear,
    depth,
    tri_buf,
    out_face,
    out_bary,
):
    """Bands ``[start, stop)``: clear, rasterize each band's triangles in list order, then resolve
    its rows. No two bands share a pixel, so the image is the same for any number of threads.
    (Clearing here rather than with np.ones/np.full keeps that work parallel and the rows hot
    in cache.)"""
    for band in range(start, stop):
        # Window rows [row_lo, row_hi) of the band are image rows [H - row_hi, H - row_lo).
        row_lo = band * BAND
        row_hi = min(row_lo + BAND, height)
        depth[height - row_hi : height - row_lo] = depth_clear  # the far plane, 1.0
        tri_buf[height - row_hi : height - row_lo] = -1
        rasterize_band(
            band,
            members[offsets[band] : offsets[band + 1]],
            tri_corners,
            x,
            y,
            z,
            width,
            height,
            cull_backfaces,
            scanline,
            depth,
            tri_buf,
        )
        resolve_rows(
            height - row_hi,
            height - row_lo,
            tri_buf,
            tri_corners,
            tri_source,
            weights,
            n_original,
            x,
            y,
            inv_w,
            perspective,
            out_face,
            out_bary,
        )


def classify(vertices_clip: np.ndarray, faces: np.ndarray) -> np.ndarray:
    """``(m,) int8`` verdict per face: ``clipping.DRAW``, ``REJECT`` or ``CLIP`` (validated inputs)."""
    code_view = np.empty(len(vertices_clip), dtype=np.int32)
    code_clip = np.empty(len(vertices_clip), dtype=np.int32)
    run_chunks(
        vertex_outcodes,
        len(vertices_clip),
        VERTEX_CHUNK,
        vertices_clip,
        clipping.VIEW_VOLUME,
        clipping.NEAR_AND_GUARD,
        code_view,
        code_clip,
    )
    verdict = np.empty(len(faces), dtype=np.int8)
    run_chunks(classify_faces, len(faces), TRIANGLE_CHUNK, faces, code_view, code_clip, verdict)
    return verdict


def rasterize(
    vertices_clip: np.ndarray,
    faces: np.ndarray,
    width: int,
    height: int,
    rasterizer: str = "barycentric",
    interpolation: str = "perspective",
    cull_backfaces: bool = False,
    depth_clear: float = 1.0,
    divide_by_w: bool = True,
) -> Fragments:
    """Clip, project and rasterize a mesh given in clip space; returns the per-pixel record.

    Parameters
    ----------
    vertices_clip : (n, 4) float64, ``P · V · M · v`` for each vertex
    faces : (m, 3) int32, counter-clockwise corner indices
    width, height : image size in pixels
    rasterizer : ``"barycentric"`` or ``"scanline"`` (identical coverage)
    interpolation : ``"perspective"`` or ``"affine"``
    cull_backfaces : skip triangles that are clockwise on screen
    depth_clear, divide_by_w : leave at 1.0 and True; anything else is a deliberate mistake
        for teaching (:mod:`raster_edu.core.mistakes`)
    """
    vertices_clip = np.ascontiguousarray(vertices_clip, dtype=np.float64)
    faces = np.asarray(faces)
    if vertices_clip.ndim != 2 or vertices_clip.shape[1] != 4:
        raise ValueError(f"vertices_clip: shape {vertices_clip.shape} must be (n, 4)")
    if not np.all(np.abs(vertices_clip) <= MAX_CLIP):  # one pass: NaN fails the comparison too
        if not np.all(np.isfinite(vertices_clip)):
            raise ValueError("vertices_clip: contains NaN or infinite values")
        raise ValueError(f"vertices_clip: values must be within float32's range (±{MAX_CLIP:.3g})")
    if faces.ndim != 2 or faces.shape[1] != 3 or (faces.size and faces.dtype.kind not in "iu"):
        raise ValueError(f"faces: shape {faces.shape} of {faces.dtype} must be (m, 3) integers")
    if faces.size and (faces.min() < 0 or faces.max() >= len(vertices_clip)):
        raise ValueError("faces: index out of range of vertices_clip")
    faces = np.ascontiguousarray(faces, dtype=np.int32)
    width, height = check_image_size(width, height, "rasterize")
    depth_clear = as_number(depth_clear, "rasterize.depth_clear")
    if rasterizer not in RASTERIZERS:
        raise ValueError(f"render.rasterizer: {rasterizer!r} is not one of {', '.join(RASTERIZERS)}")
    if interpolation not in INTERPOLATIONS:
        raise ValueError(f"render.interpolation: {interpolation!r} is not perspective or affine")

    # Clip: keep faces that need nothing, drop invisible ones, cut the rest into new triangles.
    n_original = len(vertices_clip)
    verdict = classify(vertices_clip, faces)
    if clipping.DRAW == 0 and not verdict.any():  # all DRAW, the usual case: no index lists
        drawn, cut = np.arange(len(faces), dtype=np.int32), np.empty(0, dtype=np.int32)
    else:
        drawn = np.flatnonzero(verdict == clipping.DRAW).astype(np.int32)
        cut = np.flatnonzero(verdict == clipping.CLIP).astype(np.int32)
    if len(cut):
        new_clip, new_weights, new_source = clipping.clip_faces(
            vertices_clip, faces, cut, clipping.NEAR_AND_GUARD
        )
    else:  # nothing crosses the near plane or the guard band (the usual case)
        new_clip, new_weights, new_source = np.empty((0, 4)), np.empty((0, 3)), np.empty(0, dtype=np.int32)
    all_clip = np.concatenate([vertices_clip, new_clip]) if len(new_clip) else vertices_clip
    new_corners = (n_original + np.arange(len(new_clip), dtype=np.int32)).reshape(-1, 3)
    if len(drawn) == len(faces):  # the common case: nothing to cut or drop, so no copy either
        tri_corners, tri_source = faces, drawn
    else:
        tri_corners = np.concatenate([faces[drawn], new_corners])
        tri_source = np.concatenate([drawn, new_source])

    # Project every vertex to the window, in 1/256-pixel fixed point.
    if not divide_by_w:
        # The mistake: x and y multiplied by w first, so the divide leaves them as they were.
        all_clip = all_clip.copy()
        all_clip[:, :2] *= all_clip[:, 3:4]
    x, y, z, inv_w = window_coordinates(all_clip, width, height)
    # A corner with w <= 0 left after clipping (possible only for hand-made clip coordinates such
    # as w = 0 at the origin, which no plane cuts away) has no place on screen: skip its triangle.
    if np.any(inv_w <= 0.0):
        on_screen = np.all(inv_w[tri_corners] > 0.0, axis=1)
        tri_corners, tri_source = tri_corners[on_screen], tri_source[on_screen]

    # Depth test LESS against a buffer cleared to the far plane; then the per-pixel record.
    offsets, members = bin_triangles(tri_corners, x, y, width, height, cull_backfaces)
    depth = np.empty((height, width))  # cleared to depth_clear band by band in draw_bands
    tri_buf = np.empty((height, width), dtype=np.int32)
    face_id = np.empty((height, width), dtype=np.int32)
    bary = np.empty((height, width, 3))
    run_chunks(
        draw_bands,
        len(offsets) - 1,
        BAND_CHUNK,
        offsets,
        members,
        tri_corners,
        tri_source,
        new_weights,
        n_original,
        x,
        y,
        z,
        inv_w,
        width,
        height,
        cull_backfaces,
        rasterizer == "scanline",
        interpolation == "perspective",
        float(depth_clear),
        depth,
        tri_buf,
        face_id,
        bary,
    )
    return Fragments(face_id, depth, bary)
