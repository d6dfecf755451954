"""Degenerate geometry is not an error: zero-area and needle triangles, duplicate vertices,
zero-length normals, vertices at or behind the eye, triangles through the near plane, huge
coordinates, an empty view and a camera inside an object all give a correct image.

"Correct" is checked against the plain numpy renderer (:mod:`raster_edu.checks.reference`) where it
applies, and against what the geometry makes obvious (all background, every pixel covered)."""

import numpy as np
import pytest

from raster_edu import load_scene, render
from raster_edu.checks import reference
from raster_edu.raster.rasterize import rasterize

SIZE = {"width": 32, "height": 24}
LIGHTS = [
    {"type": "ambient", "intensity": 0.2},
    {"type": "point", "position": [1.0, 2.0, 3.0], "attenuation": [1.0, 0.1, 0.0]},
]


def scene(mesh, camera=None, shading="phong", **render_keys):
    return load_scene(
        {
            "image": {**SIZE, "background": [0.1, 0.2, 0.3]},
            "camera": camera or {"eye": [0.0, 0.0, 3.0]},
            "mesh": mesh,
            "lights": LIGHTS,
            "render": {"shading": shading, **render_keys},
        }
    )


def assert_matches_reference(scene_):
    ours, theirs = render(scene_), reference.render(scene_)
    np.testing.assert_array_equal(ours.face_id, theirs.face_id)
    np.testing.assert_allclose(ours.color, theirs.color, atol=1e-6)
    covered = ours.face_id >= 0
    np.testing.assert_allclose(ours.depth[covered], theirs.depth[covered], atol=1e-7)
    assert_sane(ours)
    return ours


def assert_sane(frame):
    assert np.all(np.isfinite(frame.color)) and frame.color.min() >= 0 and frame.color.max() <= 1
    covered = frame.face_id >= 0
    assert np.all((frame.depth[covered] >= 0) & (frame.depth[covered] <= 1))
    assert np.all(frame.depth[~covered] == 1)


def assert_background(frame):
    assert np.all(frame.face_id == -1)
    np.testing.assert_array_equal(
        frame.color, np.broadcast_to(np.float32([0.1, 0.2, 0.3]), frame.color.shape)
    )
    assert np.all(frame.depth == 1)


QUAD = [[-1, -1, 0], [1, -1, 0], [1, 1, 0], [-1, 1, 0]]
QUAD_FACES = [[0, 1, 2], [0, 2, 3]]


@pytest.mark.parametrize("shading", ["lambert", "gouraud", "phong"])
def test_zero_area_triangles_change_nothing(shading):
    # Extra faces: all three corners equal, two equal, three collinear. None covers a pixel, so
    # the image equals the quad's; the kept faces keep their ids.
    extra = [[0, 0, 0], [1, 1, 2], [0, 1, 4]]
    vertices = QUAD + [[0.0, -1.0, 0.0]]  # vertex 4 on the edge 0-1
    plain = render(scene({"vertices": QUAD, "faces": QUAD_FACES}, shading=shading))
    with_degenerate = assert_matches_reference(
        scene({"vertices": vertices, "faces": extra + QUAD_FACES}, shading=shading)
    )
    covered = plain.face_id >= 0
    np.testing.assert_array_equal(with_degenerate.face_id[covered], plain.face_id[covered] + 3)
    np.testing.assert_array_equal(with_degenerate.face_id >= 0, covered)
    # Gouraud/phong normals are area weighted: zero-area faces add nothing to them.
    np.testing.assert_allclose(with_degenerate.color, plain.color, atol=1e-6)


def test_needle_triangles_match_the_reference_and_never_overlap():
    # A fan of slivers a fraction of a pixel wide around a centre: each pixel at most once.
    k = 400
    angles = np.linspace(0, 2 * np.pi, k, endpoint=False)
    rim = np.column_stack([np.cos(angles), np.sin(angles), np.zeros(k)])
    vertices = np.vstack([[0, 0, 0], rim]).tolist()
    faces = [[0, 1 + i, 1 + (i + 1) % k] for i in range(k)]
    frame = assert_matches_reference(scene({"vertices": vertices, "faces": faces}, shading="gouraud"))
    assert (frame.face_id >= 0).sum() > 100
    # One very long needle across the whole view, thinner than a pixel.
    needle = [[-5, -0.001, 0], [5, 0.0, 0], [-5, 0.001, 0]]
    assert_matches_reference(scene({"vertices": needle}, camera={"eye": [0.0, 0.01, 3.0]}))


def test_duplicate_vertices_render_like_welded_ones():
    welded = scene({"vertices": QUAD, "faces": QUAD_FACES}, shading="lambert")
    split = scene(
        {"vertices": [QUAD[i] for i in (0, 1, 2, 0, 2, 3)], "faces": [[0, 1, 2], [3, 4, 5]]},
        shading="lambert",
    )
    a, b = render(welded), render(split)
    np.testing.assert_array_equal(a.face_id, b.face_id)
    np.testing.assert_array_equal(a.color, b.color)
    assert_matches_reference(split)


@pytest.mark.parametrize("shading", ["gouraud", "phong"])
def test_zero_length_normals_fall_back_to_the_surface_normal(shading):
    # A zero normal has no direction; the area-weighted normal (here the quad's +z) stands in,
    # so the image equals the one with no normals given at all.
    given = [[0, 0, 0], [0, 0, 1], [0, 0, 0], [0, 0, 1e-30]]
    with_zero = scene({"vertices": QUAD, "faces": QUAD_FACES, "normals": given}, shading=shading)
    without = scene({"vertices": QUAD, "faces": QUAD_FACES}, shading=shading)
    np.testing.assert_allclose(with_zero.build_mesh().normals, np.tile([0.0, 0.0, 1.0], (4, 1)))
    np.testing.assert_allclose(render(with_zero).color, render(without).color, atol=1e-7)


def test_vertex_exactly_at_the_eye_and_behind_it():
    eye = [0.0, 0.0, 3.0]
    # A plane through the eye is seen edge-on: a triangle with a corner at the eye covers nothing.
    at_eye = [eye, [0.5, -0.5, 0.0], [0.0, 0.8, 0.0]]
    assert_background(assert_matches_reference(scene({"vertices": at_eye}, camera={"eye": eye})))
    # One corner behind the eye, two in front: the near plane cuts off the part behind.
    behind_one = [[0.0, 0.3, 5.0], [-0.6, -0.5, 0.0], [0.6, -0.5, 0.0]]
    frame = assert_matches_reference(scene({"vertices": behind_one}, camera={"eye": eye}))
    assert (frame.face_id == 0).sum() > 50
    # Everything behind the camera: nothing drawn.
    behind = [[-1, -1, 4], [1, -1, 4], [0, 1, 5]]
    assert_background(render(scene({"vertices": behind}, camera={"eye": eye})))
    # A vertex exactly at a point light with no constant falloff: finite, lit elsewhere.
    at_light = scene(
        {"primitive": "cube"},
        camera={"eye": [2.0, 2.5, 3.0]},
        shading="gouraud",
    ).with_values({"lights.1.position": [1.0, 1.0, 1.0], "lights.1.attenuation": [0.0, 0.0, 1.0]})
    assert_matches_reference(at_light)


@pytest.mark.parametrize("shading", ["lambert", "gouraud", "phong"])
def test_triangles_crossing_the_near_plane(shading):
    # A floor through the camera's position: many faces straddle z = -near.
    floor = {
        "primitive": "plane",
        "size": 20.0,
        "subdivisions": 8,
        "rotate_deg": [-90, 0, 0],
        "translate": [0, -0.5, 0],
    }
    camera = {"eye": [0.1, 0.0, 0.0], "target": [0.1, -0.4, -1.0], "near": 0.5}
    frame = assert_matches_reference(scene(floor, camera, shading=shading))
    assert (frame.face_id >= 0).mean() > 0.5


def test_huge_coordinates_inside_and_outside_the_view():
    # A triangle a billion units across, spanning the view: every pixel is covered by it.
    giant = [[-1e9, -1e9, -1.0], [1e9, -1e9, -1.0], [0.0, 1e9, -1.0]]
    frame = assert_matches_reference(scene({"vertices": giant}))
    assert np.all(frame.face_id == 0)
    # The same under an orthographic camera, and one far off to the side: all background.
    ortho = {"eye": [0.0, 0.0, 3.0], "projection": "orthographic", "height": 2.0}
    assert np.all(assert_matches_reference(scene({"vertices": giant}, ortho)).face_id == 0)
    far_away = [[1e11, 0, -1], [1e11 + 1, 0, -1], [1e11, 1, -1]]
    assert_background(render(scene({"vertices": far_away})))
    assert_background(render(scene({"vertices": far_away}, ortho)))
    # Beyond the far plane: not drawn.
    beyond = [[-1e10, -1e10, -1e11], [1e10, -1e10, -1e11], [0, 1e10, -1e11]]
    assert_background(render(scene({"vertices": beyond})))


def test_a_scaled_up_mesh_far_away_at_the_largest_stated_magnitudes():
    mesh = {"primitive": "icosphere", "subdivisions": 1, "scale": 1e6, "translate": [0, 0, -1e12]}
    # In view, but 1e13 near-plane distances away: float32 depth rounds it to the far plane, and
    # that is said rather than drawn as an empty frame.
    with pytest.raises(ValueError, match=r"^camera\.near: the mesh is in view but its float32 depth"):
        render(scene(mesh, camera={"eye": [0, 0, 0], "target": [0, 0, -1], "far": 1e12}))
    nearer = {**mesh, "translate": [0, 0, -1e11]}
    camera = {"eye": [0, 0, 0], "target": [0, 0, -1], "near": 1e5, "far": 1e12, "fov_y": 1e-3}
    frame = render(scene(nearer, camera=camera))
    assert_sane(frame)
    assert np.any(frame.face_id >= 0)


def test_an_empty_view():
    sphere = {"primitive": "icosphere", "subdivisions": 2}
    assert_background(render(scene(sphere, camera={"eye": [0, 0, 3], "target": [0, 0, 6]})))
    # No faces at all.
    assert_background(render(scene({"vertices": [[0, 0, 0]], "faces": []})))
    # Edge-on: the quad is a line on screen.
    assert_background(render(scene({"vertices": QUAD, "faces": QUAD_FACES}, camera={"eye": [3, 0, 0]})))


@pytest.mark.parametrize("shading", ["lambert", "phong"])
def test_camera_inside_an_object(shading):
    # From inside a sphere every pixel sees its inner (back) faces; culling them leaves nothing.
    sphere = {"primitive": "icosphere", "subdivisions": 2, "radius": 2.0}
    camera = {"eye": [0.2, 0.1, 0.3], "target": [0.0, 0.0, -1.0]}
    frame = assert_matches_reference(scene(sphere, camera, shading=shading))
    assert np.all(frame.face_id >= 0)
    assert_background(render(scene(sphere, camera, shading=shading, cull_backfaces=True)))


def test_tiny_and_lopsided_images():
    sphere = {"primitive": "icosphere", "subdivisions": 1}
    for width, height in ((1, 1), (1, 17), (33, 1), (2, 3)):
        s = scene(sphere).with_values({"image.width": width, "image.height": height})
        frame = assert_matches_reference(s)
        assert frame.color.shape == (height, width, 3)


def test_clip_coordinates_with_w_zero_are_not_drawn():
    # A hand-made vertex at the projective point (0, 0, 0, 0), which no clip plane removes.
    clip = np.array([[0.0, 0.0, 0.0, 0.0], [0.5, 0.0, 0.0, 1.0], [0.0, 0.5, 0.0, 1.0], [0.5, 0.5, 0.0, 1.0]])
    fragments = rasterize(clip, np.array([[0, 1, 2], [1, 3, 2]]), 16, 16)
    assert set(np.unique(fragments.face_id)) == {-1, 1}  # only the proper triangle
    np.testing.assert_allclose(fragments.bary[fragments.face_id == 1].sum(axis=1), 1.0)


def test_clip_coordinates_of_wildly_different_sizes_keep_depth_in_range():
    # Found by the property test: with w = 1e30 beside w = 1, the near-plane crossing rounds to a
    # point off the plane, whose window depth came out near -250000. Depth is clamped at 0.
    clip = np.array([[0.0, 0.0, 0.0, 1e30], [1.0, 1e6, 0.0, 1.0], [0.0, -1.0, -1.0, 0.0]])
    fragments = rasterize(clip, np.array([[0, 1, 2]]), 2, 1)
    covered = fragments.face_id >= 0
    assert covered.any()
    assert np.all((fragments.depth[covered] >= 0) & (fragments.depth[covered] <= 1))
