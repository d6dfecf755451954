"""Homogeneous clipping: which triangles can be drawn as they are, and cutting up the rest.

Clipping happens in clip space, before the divide by w. A vertex behind the eye has w < 0, and
dividing by it would fold the triangle through infinity onto the wrong side of the screen;
cutting the triangle at the near plane ``z = −w`` first keeps every drawn vertex at w ≥ near.
The same routine also cuts triangles at a *guard band* ``|x|, |y| ≤ GUARD · w`` (far outside the
viewport) so that screen coordinates stay small enough for exact fixed-point edge functions.

Every vertex the clipper makes remembers its barycentric weights with respect to the corners
of the original face, so attributes are interpolated from the original mesh, not from copies.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from raster_edu.core.workers import helper, kernel, run_chunks

GUARD = 8.0  # guard band, in multiples of the viewport half-size

DRAW, REJECT, CLIP = 0, 1, 2
FAR_BIT = 2  # the view-volume outcode bit of the far plane (see view_volume_bits)
VERTEX_CHUNK = 32768  # vertices per unit of parallel work
FACE_CHUNK = 32768  # faces per unit of parallel work

# Planes as dot((x, y, z, w), plane) >= 0 keeps a point.
NEAR_AND_GUARD = np.array(
    [
        [0.0, 0.0, 1.0, 1.0],  # near: z >= -w
        [-1.0, 0.0, 0.0, GUARD],  # x <= G w
        [1.0, 0.0, 0.0, GUARD],  # x >= -G w
        [0.0, -1.0, 0.0, GUARD],  # y <= G w
        [0.0, 1.0, 0.0, GUARD],  # y >= -G w
    ]
)
# The view volume itself: a face with all corners outside one of these is invisible.
VIEW_VOLUME = np.array(
    [
        [0.0, 0.0, 1.0, 1.0],
        [0.0, 0.0, -1.0, 1.0],
        [-1.0, 0.0, 0.0, 1.0],
        [1.0, 0.0, 0.0, 1.0],
        [0.0, -1.0, 0.0, 1.0],
        [0.0, 1.0, 0.0, 1.0],
    ]
)


@helper(inline=True)
def view_volume_bits(x, y, z, w):
    """One bit per plane of :data:`VIEW_VOLUME` that the point ``(x, y, z, w)`` is outside of.

    ``z + w < 0`` and ``z < −w`` are the same test in floating point (when z and −w are within a
    factor of two their sum is exact, otherwise the sign is plain), so the plane rows' dot
    products reduce to comparisons."""
    return (z < -w) | ((z > w) << 1) | ((x > w) << 2) | ((x < -w) << 3) | ((y > w) << 4) | ((y < -w) << 5)


@helper(inline=True)
def near_and_guard_bits(x, y, z, w):
    """One bit per plane of :data:`NEAR_AND_GUARD` that the point is outside of (``GUARD · w`` is
    exact: GUARD is a power of two)."""
    guard = GUARD * w
    return (z < -w) | ((x > guard) << 1) | ((x < -guard) << 2) | ((y > guard) << 3) | ((y < -guard) << 4)


@kernel
def vertex_outcodes(start, stop, vertices_clip, out_view, out_clip):
    """Cohen–Sutherland style outcodes of vertices ``[start, stop)``: one bit per plane that the
    vertex is outside of, for the view volume and for the near plane plus guard band.

    Each vertex is tested once, however many faces share it; faces then only combine bits."""
    for i in range(start, stop):
        x, y, z, w = vertices_clip[i, 0], vertices_clip[i, 1], vertices_clip[i, 2], vertices_clip[i, 3]
        out_view[i] = view_volume_bits(x, y, z, w)
        out_clip[i] = near_and_guard_bits(x, y, z, w)


@kernel
def classify_faces(start, stop, faces, code_view, code_clip, out_class):
    """Mark faces ``[start, stop)`` REJECT (all corners outside one view-volume plane: the AND of
    their outcodes is not 0), CLIP (some corner outside the near plane or the guard band: the OR
    is not 0) or DRAW (neither)."""
    for f in range(start, stop):
        a, b, c = faces[f, 0], faces[f, 1], faces[f, 2]
        if code_view[a] & code_view[b] & code_view[c]:
            out_class[f] = REJECT
        elif code_clip[a] | code_clip[b] | code_clip[c]:
            out_class[f] = CLIP
        else:
            out_class[f] = DRAW


@helper(inline=True)
def _clip_polygon(poly, count, plane, out):
    """One Sutherland–Hodgman pass of a polygon of ``count`` rows ``(x, y, z, w, b0, b1, b2)``
    against ``plane``; writes the kept polygon to ``out`` and returns its vertex count.

    The crossing point is always interpolated from the inside vertex towards the outside one,
    so two triangles sharing an edge compute bit-identical crossings and stay watertight.
    (Rows are copied element by element: whole-row assignments would make Numba compile its
    shape-mismatch error machinery, seconds of start-up for nothing.)"""
    kept = 0
    for i in range(count):
        a, b = i, (i + 1) % count
        da = poly[a, 0] * plane[0] + poly[a, 1] * plane[1] + poly[a, 2] * plane[2] + poly[a, 3] * plane[3]
        db = poly[b, 0] * plane[0] + poly[b, 1] * plane[1] + poly[b, 2] * plane[2] + poly[b, 3] * plane[3]
        if da >= 0.0:
            for k in range(7):
                out[kept, k] = poly[a, k]
            kept += 1
        if (da >= 0.0) != (db >= 0.0):
            inside, outside, t = (a, b, da / (da - db)) if da >= 0.0 else (b, a, db / (db - da))
            for k in range(7):
                out[kept, k] = poly[inside, k] + t * (poly[outside, k] - poly[inside, k])
            kept += 1
    return kept


def clip_faces(vertices_clip, faces, face_ids, planes):
    """Clip each listed face against every plane and fan-triangulate what is left.

    Returns ``(vertices, weights, source)``: ``(k, 4)`` clip-space corners, ``(k, 3)`` their
    barycentric weights in the source face, and the ``(k // 3,)`` source face of each triangle."""
    max_corners = 3 + len(planes)  # each plane can add one corner
    capacity = len(face_ids) * (max_corners - 2) * 3
    out_vertices = np.empty((capacity, 4))
    out_weights = np.empty((capacity, 3))
    out_source = np.empty(capacity // 3, dtype=np.int32)
    # Two polygons of up to max_corners rows of (x, y, z, w, three weights): one is cut into the
    # other, plane by plane. Only rows below the current corner count are ever read.
    polygons = np.empty((2, max_corners + 1, 7))
    written = _clip_and_fan(
        vertices_clip, faces, face_ids, planes, polygons, out_vertices, out_weights, out_source
    )
    return out_vertices[:written], out_weights[:written], out_source[: written // 3]


@helper
def _clip_and_fan(vertices_clip, faces, face_ids, planes, polygons, out_vertices, out_weights, out_source):
    """:func:`clip_faces` with its arrays given; returns how many output corners it wrote."""
    poly, scratch = polygons[0], polygons[1]
    written = 0
    for f in face_ids:
        for k in range(3):
            for c in range(4):
                poly[k, c] = vertices_clip[faces[f, k], c]
            for c in range(3):
                poly[k, 4 + c] = 1.0 if c == k else 0.0
        count = 3
        for p in range(planes.shape[0]):
            count = _clip_polygon(poly, count, planes[p], scratch)
            poly, scratch = scratch, poly
            if count == 0:
                break
        for k in range(1, count - 1):
            for corner in range(3):
                row = 0 if corner == 0 else k + corner - 1
                for c in range(4):
                    out_vertices[written + corner, c] = poly[row, c]
                for c in range(3):
                    out_weights[written + corner, c] = poly[row, 4 + c]
            out_source[written // 3] = f
            written += 3
    return written


class ClippedMesh(NamedTuple):
    """The triangles left to draw after clipping, and the vertices they use.

    vertices_clip : (n + k, 4) float64 the mesh's n clip-space vertices, then the k the clipper made
    tri_corners : (t, 3) int32 corner indices into ``vertices_clip``, mesh order, then the cut pieces
    tri_source : (t,) int32 the mesh face each triangle comes from
    clip_weights : (k, 3) float64 barycentric weights of each made vertex in its source face
    first_clipped : int n, the index of the first made vertex
    """

    vertices_clip: np.ndarray
    tri_corners: np.ndarray
    tri_source: np.ndarray
    clip_weights: np.ndarray
    first_clipped: int


def classify(vertices_clip: np.ndarray, faces: np.ndarray, depth_clamp: bool = False) -> np.ndarray:
    """``(m,) int8`` verdict per face: :data:`DRAW`, :data:`REJECT` or :data:`CLIP` (validated inputs).

    ``depth_clamp`` keeps faces beyond the far plane (OpenGL's ``GL_DEPTH_CLAMP``): their depth
    is clamped to 1 where they are drawn, as the shadow-volume pass needs
    (:mod:`raster_edu.raster.stencil`)."""
    code_view = np.empty(len(vertices_clip), dtype=np.int32)
    code_clip = np.empty(len(vertices_clip), dtype=np.int32)
    run_chunks(vertex_outcodes, len(vertices_clip), VERTEX_CHUNK, vertices_clip, code_view, code_clip)
    if depth_clamp:
        code_view &= ~FAR_BIT
    verdict = np.empty(len(faces), dtype=np.int8)
    run_chunks(classify_faces, len(faces), FACE_CHUNK, faces, code_view, code_clip, verdict)
    return verdict


def clip_mesh(vertices_clip: np.ndarray, faces: np.ndarray, depth_clamp: bool = False) -> ClippedMesh:
    """Keep the faces that need nothing, drop the invisible ones, cut the rest into new triangles.

    ``vertices_clip`` (n, 4) float64 and ``faces`` (m, 3) int32 are validated inputs
    (:func:`raster_edu.raster.rasterize.check_clip_input`); ``depth_clamp``: see :func:`classify`."""
    n_original = len(vertices_clip)
    verdict = classify(vertices_clip, faces, depth_clamp)
    if DRAW == 0 and not verdict.any():  # all DRAW, the usual case: no index lists, no copies
        return ClippedMesh(
            vertices_clip, faces, np.arange(len(faces), dtype=np.int32), np.empty((0, 3)), n_original
        )
    drawn = np.flatnonzero(verdict == DRAW).astype(np.int32)
    cut = np.flatnonzero(verdict == CLIP).astype(np.int32)
    new_clip, new_weights, new_source = clip_faces(vertices_clip, faces, cut, NEAR_AND_GUARD)
    new_corners = (n_original + np.arange(len(new_clip), dtype=np.int32)).reshape(-1, 3)
    return ClippedMesh(
        np.concatenate([vertices_clip, new_clip]),
        np.concatenate([faces[drawn], new_corners]),
        np.concatenate([drawn, new_source]),
        new_weights,
        n_original,
    )
