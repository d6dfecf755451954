"""Watertightness: closed meshes at random sub-pixel offsets and rotations leave no pixel
uncovered or doubly covered, and the scanline rasterizer draws exactly what the barycentric one
draws.

Coverage is counted per triangle (each triangle rasterized on its own, so the depth test hides
nothing). For a closed surface seen from outside every ray through a pixel centre enters it as
often as it leaves it, so each pixel has as many front-facing as back-facing triangles; for a
convex surface that is exactly one of each inside the silhouette and none outside. An edge shared
by two triangles, a vertex shared by a fan, a silhouette edge: the top-left rule must decide each
of them so that these counts come out exactly."""

import numpy as np
import pytest

from raster_edu import load_scene
from raster_edu.checks import reference
from raster_edu.raster.rasterize import rasterize
from raster_edu.render import transform_mesh
from raster_edu.scene import meshes

W, H = 64, 48


def per_triangle_coverage(clip, faces, rasterizer, width=W, height=H):
    """``(front, back)`` counts per pixel (image rows, row 0 = top), each triangle drawn alone."""
    ndc = clip[:, :2] / clip[:, 3:]
    a, b, c = (ndc[faces[:, k]] for k in range(3))
    signed_area = (b[:, 0] - a[:, 0]) * (c[:, 1] - a[:, 1]) - (c[:, 0] - a[:, 0]) * (b[:, 1] - a[:, 1])
    front = np.zeros((height, width), dtype=int)
    back = np.zeros((height, width), dtype=int)
    for face, area in zip(faces, signed_area):
        covered = rasterize(clip, face[None, :], width, height, rasterizer=rasterizer).face_id >= 0
        if area > 0:
            front += covered
        else:
            back += covered
    return front, back


def clip_of(mesh_spec, rng, projection="perspective"):
    """Clip coordinates of a mesh turned by a random rotation and moved by a random sub-pixel
    offset, seen from outside."""
    offset_px = rng.uniform(-0.5, 0.5, size=2)
    scene = load_scene(
        {
            "image": {"width": W, "height": H},
            "camera": {"eye": [0.0, 0.0, 4.0], "fov_y": 40.0, "projection": projection, "height": 2.8},
            "mesh": {
                **mesh_spec,
                "rotate_deg": rng.uniform(0, 360, size=3).tolist(),
                # a world offset worth a fraction of a pixel at the object's distance
                "translate": [*(offset_px * 2 * 4.0 * np.tan(np.radians(20)) / H), 0.0],
            },
        }
    )
    geometry = transform_mesh(scene)
    return geometry.vertices_clip, geometry.faces


def random_convex_mesh(rng):
    """A closed convex surface of irregular triangles: an icosphere under a random linear map
    (a linear map takes a convex solid to a convex solid, and keeps the mesh closed), its
    triangles stretched and sheared differently in each direction."""
    sphere = meshes.icosphere(int(rng.integers(0, 3)))
    while True:
        matrix = rng.normal(size=(3, 3))
        if np.linalg.cond(matrix) < 6.0:  # not so flat that it is seen edge-on
            break
    if np.linalg.det(matrix) < 0:  # keep the faces counter-clockwise seen from outside
        matrix[:, 0] *= -1.0
    vertices = sphere.vertices @ matrix.T
    vertices /= np.linalg.norm(vertices, axis=1).mean()
    return {"vertices": vertices.tolist(), "faces": sphere.faces.tolist()}


def random_star_mesh(rng):
    """A closed, non-convex surface: an icosphere with every vertex pushed in or out."""
    sphere = meshes.icosphere(2)
    radius = rng.uniform(0.6, 1.2, size=len(sphere.vertices))
    return {"vertices": (sphere.vertices * radius[:, None]).tolist(), "faces": sphere.faces.tolist()}


def assert_closed_coverage(front, back, convex):
    assert front.sum() > 200
    np.testing.assert_array_equal(front, back)  # in as often as out, at every pixel
    if convex:
        assert front.max() == 1  # nothing drawn twice ...
        # ... and no hole: the covered pixels are exactly the silhouette, with no gap inside it
        rows = front.any(axis=1)
        for row in np.flatnonzero(rows):
            cols = np.flatnonzero(front[row])
            assert np.all(front[row, cols.min() : cols.max() + 1] == 1), f"a gap in row {row}"


@pytest.mark.parametrize("seed", range(4))
@pytest.mark.parametrize("projection", ["perspective", "orthographic"])
def test_random_convex_meshes(seed, projection):
    rng = np.random.default_rng(seed)
    clip, faces = clip_of(random_convex_mesh(rng), rng, projection)
    coverage = {name: per_triangle_coverage(clip, faces, name) for name in ("barycentric", "scanline")}
    assert_closed_coverage(*coverage["barycentric"], convex=True)
    np.testing.assert_array_equal(coverage["barycentric"], coverage["scanline"])


@pytest.mark.parametrize(
    "mesh_spec, convex",
    [
        ({"primitive": "icosphere", "subdivisions": 2}, True),
        ({"primitive": "cube"}, True),
        ({"primitive": "torus_knot", "segments": 64, "sides": 8}, False),
        ({"primitive": "hose", "segments": 48, "sides": 8}, False),
    ],
)
def test_closed_primitives_at_random_offsets(mesh_spec, convex):
    rng = np.random.default_rng(len(str(mesh_spec)))
    for _ in range(2):
        clip, faces = clip_of(mesh_spec, rng)
        front, back = per_triangle_coverage(clip, faces, "barycentric")
        assert_closed_coverage(front, back, convex)
        np.testing.assert_array_equal((front, back), per_triangle_coverage(clip, faces, "scanline"))


@pytest.mark.parametrize("seed", range(3))
def test_random_closed_star_shaped_meshes(seed):
    rng = np.random.default_rng(100 + seed)
    clip, faces = clip_of(random_star_mesh(rng), rng)
    front, back = per_triangle_coverage(clip, faces, "barycentric")
    assert_closed_coverage(front, back, convex=False)
    np.testing.assert_array_equal((front, back), per_triangle_coverage(clip, faces, "scanline"))


def test_vertices_exactly_on_pixel_centres():
    # An orthographic view in which the cube's corners and edges land exactly on pixel centres:
    # every tie is decided by the top-left rule, and the square face is still covered once.
    pixel = 2.0 / 31.0  # world units per pixel: x = ±1 falls on the centres of columns 0 and 31
    scene = load_scene(
        {
            "image": {"width": 32, "height": 32},
            "camera": {"eye": [0.0, 0.0, 4.0], "projection": "orthographic", "height": 32 * pixel},
            "mesh": {"primitive": "cube"},
        }
    )
    geometry = transform_mesh(scene)
    front, back = per_triangle_coverage(geometry.vertices_clip, geometry.faces, "barycentric", 32, 32)
    np.testing.assert_array_equal(front, back)
    # The front square spans centres 0..31; top-left: its left column and top row are in, its
    # right column and bottom row out, so 31 x 31 pixels.
    assert front.max() == 1 and front.sum() == 31 * 31
    assert front[:-1, :-1].all() and not front[-1].any() and not front[:, -1].any()


@pytest.mark.parametrize("seed", range(2))
def test_teapot_per_triangle_coverage_matches_the_reference(seed):
    # The teapot is not closed (its lid and spout meet the body without sharing edges), so the
    # in = out count does not apply; each triangle's pixels must still match the numpy reference.
    rng = np.random.default_rng(seed)
    clip, faces = clip_of({"primitive": "teapot", "subdivisions": 2}, rng)
    for face in faces[rng.choice(len(faces), 120, replace=False)]:
        ours = rasterize(clip, face[None, :], W, H).face_id
        theirs = reference.rasterize(clip, face[None, :], W, H)[0]
        np.testing.assert_array_equal(ours, theirs)
    full = [rasterize(clip, faces, W, H, rasterizer=name) for name in ("barycentric", "scanline")]
    np.testing.assert_array_equal(full[0].face_id, full[1].face_id)
    np.testing.assert_array_equal(full[0].depth, full[1].depth)
    np.testing.assert_array_equal(full[0].bary, full[1].bary)
