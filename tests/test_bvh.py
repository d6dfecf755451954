"""The BVH (raster_edu/raytrace/bvh.py): the build keeps every triangle in exactly one leaf inside
boxes that contain it, and traversal finds exactly the hit a test of every triangle finds."""

import numpy as np
import pytest

from raster_edu.raytrace.bvh import build_bvh, traversal_stack
from raster_edu.raytrace.traversal import traverse
from raster_edu.scene.meshes import icosphere, torus_knot


def naive_nearest(vertices, faces, o, d):
    """Möller-Trumbore against every triangle in numpy (float64): ``(face, t)`` or ``(-1, inf)``."""
    v0, v1, v2 = (vertices[faces[:, k]] for k in range(3))
    e1, e2 = v1 - v0, v2 - v0
    p = np.cross(d, e2)
    det = np.einsum("ij,ij->i", e1, p)
    with np.errstate(divide="ignore", invalid="ignore"):
        s = o - v0
        u = np.einsum("ij,ij->i", s, p) / det
        q = np.cross(s, e1)
        v = q @ d / det
        t = np.einsum("ij,ij->i", e2, q) / det
    ok = (det != 0) & (u >= 0) & (v >= 0) & (u + v <= 1) & (t > 0)
    if not ok.any():
        return -1, np.inf
    face = int(np.flatnonzero(ok)[np.argmin(t[ok])])
    return face, float(t[face])


@pytest.fixture(scope="module")
def knot():
    mesh = torus_knot(segments=96, sides=12)
    return mesh.vertices, mesh.faces


def test_every_triangle_sits_in_exactly_one_leaf_inside_its_boxes(knot):
    vertices, faces = knot
    bvh = build_bvh(vertices, faces)
    assert sorted(bvh.face_of_slot.tolist()) == list(range(len(faces)))
    leaves = np.flatnonzero(bvh.count > 0)
    covered = np.zeros(len(faces), dtype=int)
    for leaf in leaves:
        slots = range(bvh.first[leaf], bvh.first[leaf] + bvh.count[leaf])
        covered[list(slots)] += 1
        corners = vertices[faces[bvh.face_of_slot[list(slots)]]].reshape(-1, 3)
        assert np.all(corners >= bvh.bounds[leaf, :3]) and np.all(corners <= bvh.bounds[leaf, 3:])
    assert np.all(covered == 1)
    for node in np.flatnonzero(bvh.count == 0):  # a parent's box holds both children's boxes
        for child in (bvh.first[node], bvh.first[node] + 1):
            assert child > node
            assert np.all(bvh.bounds[child, :3] >= bvh.bounds[node, :3])
            assert np.all(bvh.bounds[child, 3:] <= bvh.bounds[node, 3:])


def test_traversal_finds_the_same_hit_as_testing_every_triangle(knot):
    vertices, faces = knot
    bvh = build_bvh(vertices, faces)
    stack = traversal_stack(bvh)[0]
    rng = np.random.default_rng(7)
    hits = 0
    for _ in range(300):
        o = rng.uniform(-3, 3, 3)
        d = rng.uniform(-0.3, 0.3, 3) - o  # towards the knot, roughly
        d /= np.linalg.norm(d)
        face, t, u, v, passed = traverse(*bvh.kernel_args(), o, d, 0.0, np.inf, False, np.zeros(0), stack)
        want_face, want_t = naive_nearest(vertices, faces, o, d)
        assert face == want_face
        if face >= 0:
            hits += 1
            assert t == pytest.approx(want_t, rel=1e-5)
            w = 1 - u - v
            p = w * vertices[faces[face, 0]] + u * vertices[faces[face, 1]] + v * vertices[faces[face, 2]]
            np.testing.assert_allclose(p, o + t * d, atol=1e-5)
            assert passed == 1.0
    assert hits > 100  # the rays were not all misses


def test_shadow_mode_multiplies_the_clearance_of_every_face_in_the_way():
    sphere = icosphere(2)
    bvh = build_bvh(sphere.vertices, sphere.faces)
    stack = traversal_stack(bvh)[0]
    o, d = np.array([0.123, 0.0571, 3.0]), np.array([0.0, 0.0, -1.0])  # through no edge or vertex
    half = np.full(len(sphere.faces), 0.5)
    args = (*bvh.kernel_args(), o, d, 0.0, np.inf, True)
    assert traverse(*args, half, stack)[4] == pytest.approx(0.25)  # in and out: two faces
    assert traverse(*args, np.zeros(len(sphere.faces)), stack)[4] == 0.0
    short = (*bvh.kernel_args(), o, d, 0.0, 1.5, True)  # stops before the sphere
    assert traverse(*short, half, stack)[4] == 1.0


def test_the_bvh_is_built_once_per_geometry():
    sphere = icosphere(3)
    first = build_bvh(sphere.vertices, sphere.faces)
    assert build_bvh(sphere.vertices.copy(), sphere.faces.copy()) is first
    assert build_bvh(sphere.vertices * 2.0, sphere.faces) is not first


def test_a_sah_tree_is_shallow_and_its_leaves_small():
    sphere = icosphere(5)  # 20 480 triangles
    bvh = build_bvh(sphere.vertices, sphere.faces)
    assert bvh.depth <= 2 * np.log2(len(sphere.faces))
    assert bvh.count.max() <= 8


def test_bad_geometry_is_refused_before_the_build():
    with pytest.raises(ValueError, match="bvh: face indices"):
        build_bvh(np.zeros((3, 3)), np.array([[0, 1, 3]]))
    with pytest.raises(ValueError, match="NaN"):
        build_bvh(np.full((3, 3), np.nan), np.array([[0, 1, 2]]))


def test_a_shadow_ray_through_a_shared_edge_or_vertex_counts_the_surface_once():
    # a unit square of four triangles around its centre: the diagonals are shared edges, the
    # centre a vertex of all four; a ray straight down through a point on a diagonal hits two
    # triangles there, through the centre all four — each is one crossing of the surface
    vertices = np.array([[0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 1, 0], [0.5, 0.5, 0]], dtype=float)
    faces = np.array([[0, 1, 4], [1, 2, 4], [2, 3, 4], [3, 0, 4]])
    bvh = build_bvh(vertices, faces)
    stack = traversal_stack(bvh)[0]
    half = np.full(len(faces), 0.5)
    down = np.array([0.0, 0.0, -1.0])
    for x, y in [(0.25, 0.25), (0.75, 0.25), (0.5, 0.5), (0.3, 0.6)]:  # edge, edge, vertex, inside
        o = np.array([x, y, 1.0])
        face, t, _, _, _ = traverse(*bvh.kernel_args(), o, down, 0.0, np.inf, False, half, stack)
        assert face >= 0 and t == 1.0
        assert traverse(*bvh.kernel_args(), o, down, 0.0, np.inf, True, half, stack)[4] == 0.5
    # two sheets at different heights are two crossings, even through their shared edges
    two = np.vstack([vertices, vertices + [0.0, 0.0, 0.25]])
    bvh = build_bvh(two, np.vstack([faces, faces + 5]))
    stack = traversal_stack(bvh)[0]
    o = np.array([0.25, 0.25, 1.0])
    assert traverse(*bvh.kernel_args(), o, down, 0.0, np.inf, True, np.full(8, 0.5), stack)[4] == 0.25


def test_of_two_triangles_hit_at_the_same_distance_the_lower_face_wins():
    vertices = np.array([[0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 1, 0]], dtype=float)
    for faces in ([[0, 1, 2], [0, 2, 3]], [[0, 2, 3], [0, 1, 2]]):
        bvh = build_bvh(vertices, np.array(faces))
        stack = traversal_stack(bvh)[0]
        o, d = np.array([0.5, 0.5, 1.0]), np.array([0.0, 0.0, -1.0])  # through the shared diagonal
        assert traverse(*bvh.kernel_args(), o, d, 0.0, np.inf, False, np.zeros(2), stack)[0] == 0
