"""Tracing one ray through the BVH (:mod:`raster_edu.raytrace.bvh`): its nearest hit, or how much
light a shadow ray lets through.

A loop with a small stack instead of recursion: at an inner node test both child boxes (the
slab test), go on into the nearer one and push the farther one with its entry distance; at a
leaf test its triangles (Möller & Trumbore 1997). A popped node that starts beyond the nearest
hit found so far is skipped, which is why visiting the nearer child first pays: most far
children are never opened. A primary ray opens about ``O(log n)`` nodes (on the benchmark
icosphere of 327 680 triangles, 21 inner nodes and 2.7 triangle tests a ray on average).

Two rules make the answer independent of the order the leaves are opened in (so that one ray
alone and the same ray in a tile of rays, :mod:`raster_edu.raytrace.packets`, agree):

- the nearest hit is the smallest ``(t, face)``: of two triangles hit at exactly the same
  distance (a ray through their shared edge) the lower face id wins, and a node entered at
  exactly the best distance so far is still opened;
- a shadow ray counts each surface it crosses once. Through a shared edge or vertex the ray
  hits two or more triangles of one surface at the same point; a hit at the distance of one
  already counted (within the triangles' float32 precision, ``1e-7`` of the distance) with the
  same clearance is that crossing again and is not multiplied in a second time.
"""

from __future__ import annotations

import numpy as np

from raster_edu.core.scalars import larger, smaller
from raster_edu.core.workers import helper
from raster_edu.raytrace.bvh import CROSSINGS

MISS = -1
SAME_CROSSING = 1e-7  # relative distance within which two hits are one crossing of a surface


@helper(inline=True)
def _box_entry(bounds, node, inv, o_inv, near_planes, t_max):
    """Where the ray ``o + t·d`` enters the node's box, or inf if it misses it or enters beyond
    ``t_max`` (the slab test: the overlap of three ``t`` intervals).

    ``inv = 1/d`` and ``o_inv = o/d`` make each plane's ``t = plane·inv − o_inv`` one fused
    multiply-add; ``near_planes`` are the box columns the ray meets first on each axis (the
    minimum where ``d`` is positive, the maximum where negative), so no min/max is needed to
    sort the two planes of a slab."""
    x, y, z = near_planes
    near = larger(
        larger(bounds[node, x] * inv[0] - o_inv[0], bounds[node, y] * inv[1] - o_inv[1]),
        bounds[node, z] * inv[2] - o_inv[2],
    )
    # the far planes are the other three columns: 0 <-> 3, 1 <-> 4, 2 <-> 5
    far = smaller(
        smaller(bounds[node, 3 - x] * inv[0] - o_inv[0], bounds[node, 5 - y] * inv[1] - o_inv[1]),
        bounds[node, 7 - z] * inv[2] - o_inv[2],
    )
    if far < larger(near, 0.0) or near > t_max:
        return np.inf
    return near


@helper(inline=True)
def ray_triangle(tri, slot, o, d, t_min, t_max):
    """Möller-Trumbore: ``(t, u, v)`` where ``o + t·d = v0 + u·e1 + v·e2`` with ``u, v ≥ 0,
    u + v ≤ 1`` and ``t_min < t < t_max``; ``t = inf`` otherwise. Both faces count as hits.

    Solves the 3×3 system by Cramer's rule with cross products: ``p = d × e2``,
    ``det = e1 · p`` (0 when the ray runs parallel to the triangle)."""
    e1 = (np.float64(tri[slot, 3]), np.float64(tri[slot, 4]), np.float64(tri[slot, 5]))
    e2 = (np.float64(tri[slot, 6]), np.float64(tri[slot, 7]), np.float64(tri[slot, 8]))
    p = (d[1] * e2[2] - d[2] * e2[1], d[2] * e2[0] - d[0] * e2[2], d[0] * e2[1] - d[1] * e2[0])
    det = e1[0] * p[0] + e1[1] * p[1] + e1[2] * p[2]
    if det == 0.0:
        return np.inf, 0.0, 0.0
    inv_det = 1.0 / det
    s = (o[0] - tri[slot, 0], o[1] - tri[slot, 1], o[2] - tri[slot, 2])
    u = (s[0] * p[0] + s[1] * p[1] + s[2] * p[2]) * inv_det
    if u < 0.0 or u > 1.0:
        return np.inf, 0.0, 0.0
    q = (s[1] * e1[2] - s[2] * e1[1], s[2] * e1[0] - s[0] * e1[2], s[0] * e1[1] - s[1] * e1[0])
    v = (d[0] * q[0] + d[1] * q[1] + d[2] * q[2]) * inv_det
    if v < 0.0 or u + v > 1.0:
        return np.inf, 0.0, 0.0
    t = (e2[0] * q[0] + e2[1] * q[1] + e2[2] * q[2]) * inv_det
    if t <= t_min or t >= t_max:
        return np.inf, 0.0, 0.0
    return t, u, v


@helper(inline=True)
def _safe_inverse(x):
    """``1/x``, a component nearer zero than 1e-30 taken as ±1e-30 (so the slab test gets ±1e30
    instead of a division by zero, and ``plane · inv`` stays far from overflow)."""
    if abs(x) < 1e-30:
        x = -1e-30 if x < 0.0 else 1e-30
    return 1.0 / x


@helper(inline=True)
def _crossed_before(stack, crossed, t, clearance):
    """Whether a shadow ray already counted a crossing at distance ``t`` with this clearance
    (the same surface hit again through a shared edge or vertex)."""
    for k in range(crossed):
        row = stack.shape[0] - 1 - k
        if stack[row, 1] == clearance and abs(stack[row, 0] - t) <= SAME_CROSSING * t:
            return True
    return False


@helper
def traverse(bounds, first, count, triangles, face_of_slot, o, d, t_min, t_max, shadow, clearance, stack):
    """The nearest hit of the ray ``o + t·d`` with ``t_min < t < t_max`` — or, for a shadow ray,
    how much light passes.

    shadow : False: find the nearest hit and return ``(face, t, u, v, 1.0)`` (``face = -1``,
        ``t = t_max`` for a miss). True: ``clearance`` (n_faces,) is the share of light each
        face lets through (its material's transparency); every surface crossed on the segment
        multiplies the returned last value once, and the search stops at 0 (an opaque
        blocker). The product does not depend on the order the hits are found in.
    stack : float64 scratch from :func:`raster_edu.raytrace.bvh.traversal_stack`: rows of
        (node, entry distance) from the top, the crossings counted from the bottom.
    Returns ``(face, t, u, v, passed)``; ``u, v`` weight corners 1 and 2 of the face.
    """
    inv = (_safe_inverse(d[0]), _safe_inverse(d[1]), _safe_inverse(d[2]))
    o_inv = (o[0] * inv[0], o[1] * inv[1], o[2] * inv[2])
    near_planes = (0 if inv[0] >= 0.0 else 3, 1 if inv[1] >= 0.0 else 4, 2 if inv[2] >= 0.0 else 5)
    best_face, best_t, best_u, best_v, passed = MISS, t_max, 0.0, 0.0, 1.0
    if bounds.shape[0] == 0 or _box_entry(bounds, 0, inv, o_inv, near_planes, t_max) == np.inf:
        return best_face, best_t, best_u, best_v, passed
    node, top, crossed = 0, 0, 0
    while True:
        n = count[node]
        if n > 0:
            start = first[node]
            for slot in range(start, start + n):
                t, u, v = ray_triangle(triangles, slot, o, d, t_min, t_max)
                face = face_of_slot[slot]
                if shadow:
                    if t == np.inf or _crossed_before(stack, crossed, t, clearance[face]):
                        continue
                    if crossed < CROSSINGS:
                        row = stack.shape[0] - 1 - crossed
                        stack[row, 0], stack[row, 1] = t, clearance[face]
                        crossed += 1
                    passed *= clearance[face]
                    if passed == 0.0:
                        return face, t, u, v, 0.0
                elif t < best_t or (t == best_t and face < best_face):
                    best_face, best_t, best_u, best_v = face, t, u, v
            node = -1
        else:
            left = first[node]
            t_left = _box_entry(bounds, left, inv, o_inv, near_planes, best_t)
            t_right = _box_entry(bounds, left + 1, inv, o_inv, near_planes, best_t)
            near, far, t_far = left, left + 1, t_right
            if t_right < t_left:
                near, far, t_far = left + 1, left, t_left
            if smaller(t_left, t_right) == np.inf:
                node = -1
            else:
                node = near
                if t_far != np.inf:
                    stack[top, 0], stack[top, 1] = far, t_far
                    top += 1
        while node < 0:
            if top == 0:
                return best_face, best_t, best_u, best_v, passed
            top -= 1
            if stack[top, 1] <= best_t:  # not beyond the nearest hit found since it was pushed
                node = np.int64(stack[top, 0])
