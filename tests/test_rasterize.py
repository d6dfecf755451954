"""The rasterizers: coverage, the top-left rule, watertightness, z-buffer, interpolation."""

import numpy as np
import pytest

from raster_edu.checks import reference
from raster_edu.raster.edges import edge_bias, edge_value
from raster_edu.raster.rasterize import rasterize
from raster_edu.scene import meshes, transforms


def window_to_clip(xy, width, height, z=0.0):
    """Clip coordinates (w = 1) of window positions in pixels (y up)."""
    xy = np.asarray(xy, dtype=float)
    ndc = xy / np.array([width / 2, height / 2]) - 1
    return np.column_stack([ndc, np.full(len(xy), z), np.ones(len(xy))])


def coverage_count(clip, faces, width, height, rasterizer="barycentric"):
    """How many triangles cover each pixel, drawing every triangle on its own."""
    count = np.zeros((height, width), dtype=int)
    for face in faces:
        fragments = rasterize(clip, face[None, :], width, height, rasterizer=rasterizer)
        count += fragments.face_id >= 0
    return count


def test_edge_function_sign_and_top_left_cases():
    # Counter-clockwise triangle (0,0) (4,0) (0,4): the interior is left of each edge.
    assert edge_value(0, 0, 4, 0, 1, 1) > 0
    assert edge_value(0, 0, 4, 0, 1, -1) < 0
    assert edge_value(0, 0, 4, 0, 2, 0) == 0
    assert edge_bias(0, 4, 0, 0) == 0  # runs down: a left edge
    assert edge_bias(4, 4, 0, 4) == 0  # horizontal towards -x with the interior below: a top edge
    assert edge_bias(0, 0, 4, 0) == -1  # bottom edge
    assert edge_bias(4, 0, 4, 4) == -1  # runs up: a right edge


def test_square_of_two_triangles_covers_each_pixel_once():
    # Corners exactly on pixel centres: the shared diagonal and the outline all hit centres.
    w = h = 16
    square = np.array([[2.5, 2.5], [12.5, 2.5], [12.5, 12.5], [2.5, 12.5]])
    faces = np.array([[0, 1, 2], [0, 2, 3]])
    count = coverage_count(window_to_clip(square, w, h), faces, w, h)
    assert count.max() == 1
    # Top-left: the left column (x = 2.5) and top row (y = 12.5) are in, right and bottom out.
    covered_cols = np.flatnonzero(count.any(axis=0))
    covered_rows_window = h - 1 - np.flatnonzero(count.any(axis=1))
    assert covered_cols.min() == 2 and covered_cols.max() == 11
    assert covered_rows_window.max() == 12 and covered_rows_window.min() == 3
    assert count.sum() == 10 * 10


@pytest.mark.parametrize("seed", range(6))
def test_closed_fan_is_watertight(seed):
    rng = np.random.default_rng(seed)
    w = h = 48
    centre = rng.uniform(20, 28, size=2)
    k = int(rng.integers(5, 14))
    # Jittered even spacing keeps every gap under 180 degrees, so the fan is a simple polygon.
    angles = (np.arange(k) + rng.uniform(-0.4, 0.4, size=k)) * 2 * np.pi / k
    radius = rng.uniform(10, 19, size=k)
    rim = centre + np.column_stack([np.cos(angles), np.sin(angles)]) * radius[:, None]
    points = np.vstack([centre, rim])
    faces = np.array([[0, 1 + i, 1 + (i + 1) % k] for i in range(k)])
    clip = window_to_clip(points, w, h)
    for rasterizer in ("barycentric", "scanline"):
        count = coverage_count(clip, faces, w, h, rasterizer)
        assert count.max() == 1, "a pixel was drawn twice"
        # Every pixel centre strictly inside the fan's outline is covered.
        cx, cy = np.meshgrid(np.arange(w) + 0.5, np.arange(h) + 0.5)
        inside = np.zeros((h, w), dtype=bool)
        for i in range(k):
            a, b = rim[i], rim[(i + 1) % k]
            e_ab = (b[0] - a[0]) * (cy - a[1]) - (b[1] - a[1]) * (cx - a[0])
            e_bc = (centre[0] - b[0]) * (cy - b[1]) - (centre[1] - b[1]) * (cx - b[0])
            e_ca = (a[0] - centre[0]) * (cy - centre[1]) - (a[1] - centre[1]) * (cx - centre[0])
            inside |= (e_ab > 1e-3) & (e_bc > 1e-3) & (e_ca > 1e-3)
        assert np.all(count[::-1][inside] == 1), "a gap inside the fan"


def random_mesh(rng, n_vertices=40, n_faces=60):
    vertices = rng.uniform(-1.2, 1.2, size=(n_vertices, 3))
    faces = rng.integers(0, n_vertices, size=(n_faces, 3))
    return vertices, faces


@pytest.mark.parametrize("seed", range(5))
def test_scanline_equals_barycentric_on_random_meshes(seed):
    rng = np.random.default_rng(seed)
    vertices, faces = random_mesh(rng)
    eye = rng.normal(size=3)
    eye = 3 * eye / np.linalg.norm(eye)
    clip = transforms.transform_points(
        transforms.perspective(50, 1.3, 0.1, 20) @ transforms.look_at(eye, [0, 0, 0], [0, 1, 0]), vertices
    )
    for cull in (False, True):
        a = rasterize(clip, faces, 83, 64, "barycentric", cull_backfaces=cull)
        b = rasterize(clip, faces, 83, 64, "scanline", cull_backfaces=cull)
        assert (a.face_id >= 0).any()
        np.testing.assert_array_equal(a.face_id, b.face_id)
        np.testing.assert_array_equal(a.depth, b.depth)
        np.testing.assert_array_equal(a.bary, b.bary)


@pytest.mark.parametrize("seed", range(3))
def test_kernel_matches_numpy_reference_on_random_meshes(seed):
    rng = np.random.default_rng(10 + seed)
    vertices, faces = random_mesh(rng)
    clip = transforms.transform_points(
        transforms.perspective(60, 1.0, 0.5, 10) @ transforms.look_at([0, 0.3, 1.5], [0, 0, 0], [0, 1, 0]),
        vertices,
    )  # eye close: many triangles cross the near plane
    fast = rasterize(clip, faces, 64, 64)
    face_id, depth, bary = reference.rasterize(clip, faces, 64, 64)
    np.testing.assert_array_equal(fast.face_id, face_id)
    np.testing.assert_allclose(fast.depth, depth, atol=1e-12)
    np.testing.assert_allclose(fast.bary, bary, atol=1e-9)


def test_barycentrics_sum_to_one_and_depth_in_range():
    sphere = meshes.icosphere(2)
    clip = transforms.transform_points(
        transforms.perspective(45, 1, 0.1, 10) @ transforms.look_at([0, 0, 3], [0, 0, 0], [0, 1, 0]),
        sphere.vertices,
    )
    fragments = rasterize(clip, sphere.faces, 64, 64)
    covered = fragments.face_id >= 0
    np.testing.assert_allclose(fragments.bary[covered].sum(axis=1), 1.0, atol=1e-12)
    assert np.all(fragments.bary[covered] >= -1e-12)
    assert np.all((fragments.depth[covered] >= 0) & (fragments.depth[covered] <= 1))
    assert np.all(fragments.depth[~covered] == 1.0)


def test_depth_test_keeps_the_nearer_triangle_whatever_the_order():
    w = h = 16
    square = [[1, 1], [15, 1], [8, 15]]
    near = window_to_clip(square, w, h, z=-0.5)
    far = window_to_clip(square, w, h, z=0.5)
    clip = np.vstack([far, near])
    for faces in ([[0, 1, 2], [3, 4, 5]], [[3, 4, 5], [0, 1, 2]]):
        fragments = rasterize(clip, np.array(faces), w, h)
        nearer = 1 if faces[0][0] == 0 else 0
        covered = fragments.face_id >= 0
        assert np.all(fragments.face_id[covered] == nearer)
        np.testing.assert_allclose(fragments.depth[covered], 0.25)  # z_ndc -0.5 -> (−0.5 + 1) / 2


def test_perspective_correct_interpolation_of_a_receding_quad():
    # A floor quad from z = -1 to z = -9 under a perspective camera. The barycentric weights of the
    # far corner must grow slowly near the bottom of the image and fast near the horizon.
    vertices = np.array([[-1, -1, -1], [1, -1, -1], [1, -1, -9], [-1, -1, -9]], dtype=float)
    faces = np.array([[0, 1, 2], [0, 2, 3]])
    clip = transforms.transform_points(transforms.perspective(90, 1, 0.5, 20), vertices)
    perspective = rasterize(clip, faces, 64, 64, interpolation="perspective")
    affine = rasterize(clip, faces, 64, 64, interpolation="affine")
    col = 32
    rows = np.flatnonzero(perspective.face_id[:, col] >= 0)

    # World z at each pixel from the perspective weights: corners' z mixed by bary.
    def z_world(fragments):
        return np.array(
            [fragments.bary[r, col] @ vertices[faces[fragments.face_id[r, col]], 2] for r in rows]
        )

    # The ray through the centre of image row r hits the floor y = -1 at z = 1 / y_ndc (fov 90°).
    y_ndc = 1 - (rows + 0.5) / 32
    z_expected = 1 / y_ndc
    # Corners snap to 1/256 pixel, which moves the far corners' screen positions a little.
    np.testing.assert_allclose(z_world(perspective), z_expected, rtol=1e-3)
    assert np.max(np.abs(z_world(affine) - z_expected)) > 1.0  # affine is visibly wrong
