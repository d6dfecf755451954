"""A bounding volume hierarchy (BVH) over triangles: how a ray finds its first hit among a
million triangles by testing a few dozen.

Build (:func:`build_bvh`)
-------------------------
Every node is an axis-aligned box around some triangles. The root holds all of them; a node is
split in two by a plane across one axis, each triangle going to the side its *centroid* lies
on, until a node holds few triangles (a *leaf*). Which plane? The *surface area heuristic*
(SAH; Goldsmith & Salmon 1987, MacDonald & Booth 1990): a ray that hits a box hits a child box
with probability ``area(child) / area(box)`` (for rays from all directions), so the expected cost
of a split is

    C_split = C_box + (A_left · n_left + A_right · n_right) / A_node        (in triangle tests)

against ``n`` triangle tests for a leaf. Trying every triangle as a plane would cost O(n²);
*binning* (Wald 2007) drops the centroids into ``BINS`` equal slabs per axis and tries only the
``BINS − 1`` slab boundaries, one pass over the node's triangles per level: O(n log n) in all.

Nodes are numbered so that an inner node's two children sit next to each other; each node is a
box and two integers: ``first`` (a leaf: its first triangle slot; an inner node: its left
child, the right one is ``first + 1``) and ``count`` (a leaf: its triangles, > 0; inner: 0).
Triangles are reordered so that each leaf's are consecutive; ``triangles`` stores each one as
``v0, e1 = v1 − v0, e2 = v2 − v0`` (float32: half the memory traffic), the form the ray test
reads.

Traversal: :mod:`raster_edu.raytrace.traversal` (one ray) and :mod:`raster_edu.raytrace.packets`
(a tile of primary rays at once).
"""

from __future__ import annotations

import hashlib
from dataclasses import dataclass

import numpy as np

from raster_edu.core.scalars import larger, smaller
from raster_edu.core.workers import helper

BINS = 16  # candidate split planes per axis: 15
MAX_LEAF = 8  # a node with more triangles is always split
BOX_COST = 1.0  # cost of a box test, in triangle tests


@dataclass(frozen=True)
class Bvh:
    """The hierarchy over ``n`` triangles (``N ≤ 2n − 1`` nodes).

    bounds : (N, 6) float32, each node's box ``(min xyz, max xyz)``
    first : (N,) int32, leaf: first triangle slot; inner node: left child (right = first + 1)
    count : (N,) int32, leaf: its number of triangles (> 0); inner node: 0
    triangles : (n, 9) float32, triangle slot → ``v0, e1, e2`` (world space)
    face_of_slot : (n,) int32, triangle slot → the face it is
    depth : levels from the root to the deepest leaf (1: the root is a leaf); a traversal
        stack of ``depth`` entries never overflows (:func:`traversal_stack`)
    """

    bounds: np.ndarray
    first: np.ndarray
    count: np.ndarray
    triangles: np.ndarray
    face_of_slot: np.ndarray
    depth: int

    def kernel_args(self) -> tuple:
        return self.bounds, self.first, self.count, self.triangles, self.face_of_slot


# Rows at the end of a traversal stack where a shadow ray notes the surfaces it has crossed.
CROSSINGS = 16


def traversal_stack(bvh: Bvh, chunks: int = 1) -> np.ndarray:
    """``(chunks, depth + 1 + CROSSINGS, 2)`` float64 scratch for
    :func:`raster_edu.raytrace.traversal.traverse`, one per chunk of work.

    The traversal pushes at most one node per level it descends, so ``depth + 1`` rows always
    suffice, whatever shape the tree took (a kernel does not check array bounds); the last
    :data:`CROSSINGS` rows list the crossings a shadow ray has counted."""
    return np.zeros((chunks, bvh.depth + 1 + CROSSINGS, 2))


_CACHE: dict = {}


def build_bvh(vertices: np.ndarray, faces: np.ndarray) -> Bvh:
    """The BVH of a triangle mesh, built once per geometry and then reused.

    vertices : (n, 3) float, world space; faces : (m, 3) int, indices into ``vertices``.
    A later call with the same arrays' contents returns the stored hierarchy (the key is a
    hash of the bytes: a few milliseconds for a million triangles, against a second to build).
    """
    vertices = np.ascontiguousarray(vertices, dtype=np.float64)
    faces = np.ascontiguousarray(faces, dtype=np.int32)
    if vertices.ndim != 2 or vertices.shape[1] != 3 or faces.ndim != 2 or faces.shape[1] != 3:
        raise ValueError(f"bvh: vertices {vertices.shape} and faces {faces.shape} must both be (k, 3)")
    if len(faces) and (faces.min() < 0 or faces.max() >= len(vertices)):
        raise ValueError(f"bvh: face indices must lie in [0, {len(vertices)})")
    if not np.all(np.isfinite(vertices)):
        raise ValueError("bvh: vertices contain NaN or infinite coordinates")
    digest = hashlib.blake2b(digest_size=16)
    digest.update(vertices)  # the arrays' own buffers: no copy of their bytes
    digest.update(faces)
    key = digest.digest() + bytes(str(vertices.shape), "ascii")
    if key not in _CACHE:
        if len(_CACHE) >= 4:
            _CACHE.pop(next(iter(_CACHE)))
        _CACHE[key] = _build(vertices, faces)
    return _CACHE[key]


def _build(vertices: np.ndarray, faces: np.ndarray) -> Bvh:
    m = len(faces)
    boxes = np.empty((m, 9))
    _triangle_boxes(vertices, faces, boxes)
    nodes = max(1, 2 * m - 1)
    bounds = np.zeros((nodes, 6))
    first = np.zeros(nodes, dtype=np.int32)
    count = np.zeros(nodes, dtype=np.int32)
    order = np.arange(m, dtype=np.int32)
    # Scratch for the builder (helpers run without reference counting: they allocate nothing).
    todo = np.empty((m + 2, 2), dtype=np.int64)  # never more pending nodes than leaves
    work = np.empty((FIRST_BIN + 3 * BINS, 6))  # bin b of axis a: row FIRST_BIN + a·BINS + b
    scratch = (todo, work, np.empty(3 * BINS, dtype=np.int64), np.empty(BINS), np.empty(3))
    used, depth = _build_nodes(boxes, order, bounds, first, count, *scratch) if m else (0, 0)  # no root
    triangles = np.empty((m, 9), dtype=np.float32)
    _slot_triangles(vertices, faces, order, triangles)
    return Bvh(
        _outward_float32(bounds[:used]), first[:used].copy(), count[:used].copy(), triangles, order, depth
    )


def _outward_float32(bounds: np.ndarray) -> np.ndarray:
    """float32 boxes that still contain the float64 ones: minima rounded down, maxima up (a box
    rounded inwards could lose a ray that grazes a triangle on its side)."""
    rounded = bounds.astype(np.float32)
    lo, hi = rounded[:, :3], rounded[:, 3:]
    lo[...] = np.where(lo > bounds[:, :3], np.nextafter(lo, np.float32(-np.inf)), lo)
    hi[...] = np.where(hi < bounds[:, 3:], np.nextafter(hi, np.float32(np.inf)), hi)
    return rounded


@helper
def _triangle_boxes(vertices, faces, boxes):
    """Each face's box and centroid, one row ``(min xyz, max xyz, centroid xyz)`` together: the
    build reads all three for a triangle at once."""
    for f in range(faces.shape[0]):
        for a in range(3):
            x, y, z = vertices[faces[f, 0], a], vertices[faces[f, 1], a], vertices[faces[f, 2], a]
            boxes[f, a], boxes[f, 3 + a] = smaller(smaller(x, y), z), larger(larger(x, y), z)
            boxes[f, 6 + a] = (x + y + z) / 3.0


@helper
def _slot_triangles(vertices, faces, order, triangles):
    """``v0, e1, e2`` of each triangle slot (the faces in leaf order)."""
    for slot in range(order.shape[0]):
        f = order[slot]
        for a in range(3):
            v0 = vertices[faces[f, 0], a]
            triangles[slot, a] = v0
            triangles[slot, 3 + a] = vertices[faces[f, 1], a] - v0
            triangles[slot, 6 + a] = vertices[faces[f, 2], a] - v0


@helper(inline=True)
def _empty(boxes, row):
    """Make ``boxes[row]`` the empty box (min +inf, max −inf), which any growth replaces."""
    for k in range(3):
        boxes[row, k], boxes[row, 3 + k] = np.inf, -np.inf


@helper(inline=True)
def _grow(boxes, row, other, other_row):
    """Grow the box ``boxes[row]`` (min xyz, max xyz) to contain the box ``other[other_row, :6]``."""
    for k in range(3):
        boxes[row, k] = smaller(boxes[row, k], other[other_row, k])
        boxes[row, 3 + k] = larger(boxes[row, 3 + k], other[other_row, 3 + k])


@helper(inline=True)
def _grow_to_centroid(boxes, row, triangle_boxes, t):
    """Grow the box ``boxes[row]`` to contain triangle ``t``'s centroid."""
    for k in range(3):
        boxes[row, k] = smaller(boxes[row, k], triangle_boxes[t, 6 + k])
        boxes[row, 3 + k] = larger(boxes[row, 3 + k], triangle_boxes[t, 6 + k])


@helper(inline=True)
def _area(boxes, row):
    """Surface area of the box ``boxes[row]`` (0 for an empty one, min above max)."""
    dx = boxes[row, 3] - boxes[row, 0]
    dy, dz = boxes[row, 4] - boxes[row, 1], boxes[row, 5] - boxes[row, 2]
    if dx < 0.0:
        return 0.0
    return 2.0 * (dx * dy + dy * dz + dz * dx)


@helper(inline=True)
def _bin_of(boxes, t, a, c_lo, scale):
    """Which of the BINS slabs along axis ``a`` triangle ``t``'s centroid falls in."""
    return smaller(np.int64((boxes[t, 6 + a] - c_lo) * scale), BINS - 1)


# Rows of the build's scratch boxes: the node, its centroids, a running side, then the bins.
NODE, CENTROIDS, SIDE, FIRST_BIN = 0, 1, 2, 3


@helper
def _build_nodes(boxes, order, bounds, first, count, todo, work, bin_n, right_area, scale):
    """Split nodes top-down (a stack of nodes still to split, with their levels); returns the
    number of nodes and the tree's depth.

    boxes : (m, 9) per triangle ``(min xyz, max xyz, centroid xyz)``. ``order`` is permuted in
    place so that every node's triangles are ``order[first:first+count]``.
    """
    m = len(order)
    first[0], count[0] = 0, m
    todo[0, 0], todo[0, 1], top, used, depth = 0, 1, 1, 1, 1
    while top > 0:
        top -= 1
        node, level = todo[top, 0], todo[top, 1]
        depth = larger(depth, level)
        start, n = first[node], count[node]
        _empty(work, NODE)
        _empty(work, CENTROIDS)
        for i in range(start, start + n):
            _grow(work, NODE, boxes, order[i])
            _grow_to_centroid(work, CENTROIDS, boxes, order[i])
        for k in range(6):
            bounds[node, k] = work[NODE, k]
        if n <= 2:
            continue
        # Drop each centroid into its bin on every axis; grow the bin's box and count.
        for b in range(3 * BINS):
            bin_n[b] = 0
            _empty(work, FIRST_BIN + b)
        for a in range(3):
            extent = work[CENTROIDS, 3 + a] - work[CENTROIDS, a]
            scale[a] = BINS / extent if extent > 0.0 else 0.0
        for i in range(start, start + n):
            t = order[i]
            for a in range(3):
                b = a * BINS + _bin_of(boxes, t, a, work[CENTROIDS, a], scale[a])
                bin_n[b] += 1
                _grow(work, FIRST_BIN + b, boxes, t)
        # Sweep each axis from the right (areas of the right sides), then from the left,
        # pricing each of the BINS − 1 planes by the SAH.
        best_cost, best_axis, best_plane = np.inf, -1, 0
        for a in range(3):
            if scale[a] == 0.0:
                continue
            _empty(work, SIDE)
            for b in range(BINS - 1, 0, -1):
                _grow(work, SIDE, work, FIRST_BIN + a * BINS + b)
                right_area[b] = _area(work, SIDE)
            _empty(work, SIDE)
            left_n = 0
            for b in range(BINS - 1):
                left_n += bin_n[a * BINS + b]
                _grow(work, SIDE, work, FIRST_BIN + a * BINS + b)
                cost = _area(work, SIDE) * left_n + right_area[b + 1] * (n - left_n)
                if 0 < left_n < n and cost < best_cost:
                    best_cost, best_axis, best_plane = cost, a, b + 1
        node_area = _area(work, NODE)
        split_cost = BOX_COST + best_cost / node_area if node_area > 0.0 else np.inf
        if best_axis < 0 and n > MAX_LEAF:
            mid = n // 2  # all centroids coincide: split the list in half
        elif best_axis < 0 or (split_cost >= n and n <= MAX_LEAF):
            continue  # a leaf
        else:
            # Partition the node's slots: centroids in bins below the plane to the front.
            c_lo, c_scale = work[CENTROIDS, best_axis], scale[best_axis]
            i, j = start, start + n - 1
            while i <= j:
                if _bin_of(boxes, order[i], best_axis, c_lo, c_scale) < best_plane:
                    i += 1
                else:
                    order[i], order[j] = order[j], order[i]
                    j -= 1
            mid = i - start
        left = used
        used += 2
        first[left], count[left] = start, mid
        first[left + 1], count[left + 1] = start + mid, n - mid
        first[node], count[node] = left, 0
        todo[top, 0], todo[top, 1] = left + 1, level + 1
        todo[top + 1, 0], todo[top + 1, 1] = left, level + 1
        top += 2
    return used, depth
