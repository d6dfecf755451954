"""A tile of primary rays through the BVH at once: the first hit of each of up to 8×8 rays.

Rays through neighbouring pixels start at nearly the same point and leave in nearly the same
direction, so they open nearly the same nodes. Traced one by one (:mod:`raster_edu.raytrace.traversal`),
each of them reads those nodes again; traced as a *packet* (Wald et al. 2001), a node is read
once and its box tested against all the tile's rays in one loop. That loop has no branches and
keeps the rays' values in rows (all origins' x, then all y, ...), so the compiler runs it on
four rays per instruction (SIMD); the triangle test of a leaf runs the same way. The packet
descends into a node when any of its rays enters the box before its own nearest hit so far,
nearer child first as the tile's middle ray sees them.

Each ray's answer is the one it gets alone: the same box test and the same Möller-Trumbore
arithmetic on the same float64 values (:func:`raster_edu.raytrace.traversal.ray_triangle`),
and the nearest hit is the smallest ``(t, face)``, whatever order the leaves come in. The
packet only opens more nodes than one ray needs (its rays' union); for primary rays on a
detailed mesh that costs far less than it saves.

On the benchmark icosphere (327 680 triangles, 1024²) a ray alone opens 21 inner nodes and
1.5 leaves on average (64 rays: some 1,400 node visits); an 8×8 packet makes 75 box passes and
17 triangle passes for all its rays together, 19 of its 64 rays entering an opened box on
average. Tried and dropped: shrinking each pass to the range of rays that entered the parent
(slower: the loop loses its fixed start), 4×4 and 16×16 tiles (both slower than 8×8).
"""

from __future__ import annotations

import numpy as np

from raster_edu.core.scalars import larger, smaller
from raster_edu.core.workers import helper
from raster_edu.raytrace.traversal import MISS, _safe_inverse

TILE = 8  # a packet is a TILE × TILE block of pixels
PACKET = TILE * TILE
# Rows of a packet's scratch (one column per ray): the ray, then its nearest hit so far.
P_O, P_D, P_INV, P_O_INV = 0, 3, 6, 9  # 3 rows each
P_T_MAX, P_ENTRY, P_FACE, P_T, P_U, P_V = 12, 13, 14, 15, 16, 17
P_ROWS = 18


def packet_scratch(chunks: int) -> np.ndarray:
    """``(chunks, P_ROWS, PACKET)`` float64: one packet's rows per chunk of work."""
    return np.zeros((chunks, P_ROWS, PACKET))


@helper(inline=True)
def set_ray(rays, i, o, d, t_max):
    """Put the ray ``o + t·d``, ``0 < t < t_max``, in column ``i``, with no hit yet."""
    for k in range(3):
        inv = _safe_inverse(d[k])
        rays[P_O + k, i], rays[P_D + k, i] = o[k], d[k]
        rays[P_INV + k, i], rays[P_O_INV + k, i] = inv, o[k] * inv
    rays[P_T_MAX, i], rays[P_FACE, i], rays[P_T, i] = t_max, MISS, t_max
    rays[P_U, i], rays[P_V, i] = 0.0, 0.0


@helper(inline=True)
def _enter_box(bounds, node, rays, n):
    """Row ``P_ENTRY``: where each ray enters the node's box, inf if it misses it or enters it
    beyond its nearest hit so far; returns how many enter. The planes of each slab are sorted
    by min/max instead of by the direction's sign (the same values: rounding keeps order)."""
    lo_x, lo_y, lo_z = np.float64(bounds[node, 0]), np.float64(bounds[node, 1]), np.float64(bounds[node, 2])
    hi_x, hi_y, hi_z = np.float64(bounds[node, 3]), np.float64(bounds[node, 4]), np.float64(bounds[node, 5])
    entering = 0
    for i in range(n):
        ax, bx = lo_x * rays[P_INV, i] - rays[P_O_INV, i], hi_x * rays[P_INV, i] - rays[P_O_INV, i]
        ay, by = (
            lo_y * rays[P_INV + 1, i] - rays[P_O_INV + 1, i],
            hi_y * rays[P_INV + 1, i] - rays[P_O_INV + 1, i],
        )
        az, bz = (
            lo_z * rays[P_INV + 2, i] - rays[P_O_INV + 2, i],
            hi_z * rays[P_INV + 2, i] - rays[P_O_INV + 2, i],
        )
        near = larger(larger(smaller(ax, bx), smaller(ay, by)), smaller(az, bz))
        far = smaller(smaller(larger(ax, bx), larger(ay, by)), larger(az, bz))
        inside = far >= larger(near, 0.0) and near <= rays[P_T, i]
        rays[P_ENTRY, i] = near if inside else np.inf
        entering += inside
    return entering


@helper(inline=True)
def _test_triangle(triangles, slot, face, rays, n):
    """Möller-Trumbore of triangle ``slot`` against every ray that entered its leaf, with the
    arithmetic of :func:`raster_edu.raytrace.traversal.ray_triangle`, keeping each ray's
    smallest ``(t, face)``."""
    v0 = (np.float64(triangles[slot, 0]), np.float64(triangles[slot, 1]), np.float64(triangles[slot, 2]))
    e1 = (np.float64(triangles[slot, 3]), np.float64(triangles[slot, 4]), np.float64(triangles[slot, 5]))
    e2 = (np.float64(triangles[slot, 6]), np.float64(triangles[slot, 7]), np.float64(triangles[slot, 8]))
    for i in range(n):
        d0, d1, d2 = rays[P_D, i], rays[P_D + 1, i], rays[P_D + 2, i]
        p0, p1, p2 = d1 * e2[2] - d2 * e2[1], d2 * e2[0] - d0 * e2[2], d0 * e2[1] - d1 * e2[0]
        det = e1[0] * p0 + e1[1] * p1 + e1[2] * p2
        inv_det = 1.0 / (det if det != 0.0 else 1.0)  # det = 0 is no hit (below)
        s0, s1, s2 = rays[P_O, i] - v0[0], rays[P_O + 1, i] - v0[1], rays[P_O + 2, i] - v0[2]
        u = (s0 * p0 + s1 * p1 + s2 * p2) * inv_det
        q0, q1, q2 = s1 * e1[2] - s2 * e1[1], s2 * e1[0] - s0 * e1[2], s0 * e1[1] - s1 * e1[0]
        v = (d0 * q0 + d1 * q1 + d2 * q2) * inv_det
        t = (e2[0] * q0 + e2[1] * q1 + e2[2] * q2) * inv_det
        hit = rays[P_ENTRY, i] < np.inf and det != 0.0 and u >= 0.0 and u <= 1.0 and v >= 0.0
        hit = hit and u + v <= 1.0 and t > 0.0 and t < rays[P_T_MAX, i]
        best = rays[P_T, i]
        take = hit and (t < best or (t == best and face < rays[P_FACE, i]))
        rays[P_T, i] = t if take else best
        rays[P_FACE, i] = face if take else rays[P_FACE, i]
        rays[P_U, i] = u if take else rays[P_U, i]
        rays[P_V, i] = v if take else rays[P_V, i]


@helper
def trace_packet(bounds, first, count, triangles, face_of_slot, rays, n, stack):
    """The nearest triangle hit of each of the ``n`` rays in ``rays`` (set by :func:`set_ray`):
    rows ``P_FACE`` (-1: none), ``P_T``, ``P_U``, ``P_V``, as
    :func:`raster_edu.raytrace.traversal.traverse` gives them one ray at a time.

    stack : float64 scratch of at least ``depth + 1`` rows (:func:`raster_edu.raytrace.bvh.traversal_stack`).
    """
    if bounds.shape[0] == 0 or n == 0:
        return
    middle = n // 2
    d = (rays[P_D, middle], rays[P_D + 1, middle], rays[P_D + 2, middle])
    node, top = 0, 0
    while True:
        if _enter_box(bounds, node, rays, n) > 0:
            if count[node] > 0:
                for slot in range(first[node], first[node] + count[node]):
                    _test_triangle(triangles, slot, face_of_slot[slot], rays, n)
                node = -1
            else:
                left = first[node]
                # along the middle ray, is the left child's centre beyond the right one's?
                ahead = 0.0
                for k in range(3):
                    ahead += d[k] * (
                        bounds[left, k] + bounds[left, 3 + k] - bounds[left + 1, k] - bounds[left + 1, 3 + k]
                    )
                near = left + 1 if ahead > 0.0 else left
                stack[top, 0] = 2 * left + 1 - near  # the other child
                top += 1
                node = near
        else:
            node = -1
        if node < 0:
            if top == 0:
                return
            top -= 1
            node = np.int64(stack[top, 0])
