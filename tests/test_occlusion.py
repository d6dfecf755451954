"""Ambient occlusion: the closed form under a sphere, exactly 1 in the open, the view in a
frame, and screen-space AO against rays (it cannot see what the camera does not)."""

import numpy as np
import pytest

from raster_edu import load_scene, render
from raster_edu.gi import occlusion as occ
from raster_edu.raytrace.bvh import traversal_stack
from raster_edu.raytrace.world import build_world, scene_objects


def sphere_over_floor(radius=0.5, height=1.5, **extra):
    return load_scene(
        {
            "objects": [
                {"shape": "sphere", "radius": radius, "translate": [0.0, height, 0.0], "material": {}},
                {"shape": "plane", "size": 40.0, "material": {}},
            ],
            **extra,
        }
    )


def ao_at(scene, points, normal, samples, distance):
    """The ray-traced AO kernel at the given world points, all with one normal."""
    world = build_world(scene_objects(scene), scene.render["model"])
    points = np.asarray(points, dtype=float)[None]
    normals = np.broadcast_to(np.asarray(normal, dtype=float), points.shape).copy()
    out = np.zeros(points.shape[:2])
    drawn = np.ones(points.shape[:2], dtype=bool)
    args = (world.kernel_args(), points, normals, drawn, samples, distance, world.offset, out)
    occ._ao_rows(0, 1, *args, traversal_stack(world.bvh, 1))
    return out[0]


@pytest.mark.parametrize(("radius", "height"), [(0.5, 1.5), (1.0, 1.2), (0.3, 2.0)])
def test_under_a_sphere_ao_is_one_minus_sin_squared(radius, height):
    """A sphere seen from below fills a cone of half-angle θ, sin θ = r/d; its cosine-weighted
    share of the hemisphere is sin² θ, so AO = 1 − (r/d)²."""
    scene = sphere_over_floor(radius, height)
    ao = ao_at(scene, [[0.0, 0.0, 0.0]], [0.0, 1.0, 0.0], 40000, 100.0)[0]
    assert ao == pytest.approx(1.0 - (radius / height) ** 2, rel=0.01)


def test_in_the_open_ao_is_exactly_one():
    scene = sphere_over_floor()
    ao = ao_at(scene, [[4.0, 0.0, 0.0], [-6.0, 0.0, 3.0]], [0.0, 1.0, 0.0], 512, 1.0)
    assert np.all(ao == 1.0)


def test_the_ambient_occlusion_view():
    scene = sphere_over_floor(
        0.5,
        0.52,  # resting on the floor, a hair above it
        camera={"eye": [0.0, 3.0, 4.0], "target": [0.0, 0.5, 0.0]},
        image={"width": 48, "height": 40},
        render={"ao_samples": 64, "ao_distance": 2.0},
    )
    frame = render(scene, output="ambient_occlusion")
    ao = frame.color[..., 0]
    assert np.all((ao >= 0.0) & (ao <= 1.0)) and np.array_equal(ao, frame.color[..., 2])
    floor = frame.object_id == 1
    # the floor darkens towards the sphere's foot, and is open far from it
    rows, cols = np.nonzero(floor)
    assert ao[floor].min() < 0.6 and ao[floor].max() == 1.0
    sphere = frame.object_id == 0
    assert sphere.sum() > 20 and np.median(ao[sphere]) > ao[floor].min()


def test_screen_space_ao_follows_rays_where_the_camera_sees_the_occluder():
    scene = sphere_over_floor(
        0.5,
        0.52,
        camera={"eye": [0.0, 3.0, 4.0], "target": [0.0, 0.5, 0.0]},
        image={"width": 48, "height": 40},
        render={"ao_samples": 128, "ao_distance": 1.0},
    )
    rays, screen = occ.ray_traced_ao(scene), occ.screen_space_ao(scene)
    points, _, fragments = occ.visible_points(scene)
    floor = (fragments.face_id >= 0) & (np.abs(points[..., 1]) < 1e-6)
    near_foot = floor & (np.linalg.norm(points[..., [0, 2]], axis=2) < 0.6)
    far = floor & (np.linalg.norm(points[..., [0, 2]], axis=2) > 2.5)
    assert near_foot.sum() > 5 and far.sum() > 20
    assert screen[near_foot].mean() < 0.9 and rays[near_foot].mean() < 0.9  # both see the crease
    assert np.all(screen[far] == 1.0) and np.all(rays[far] == 1.0)


def test_screen_space_ao_misses_what_the_camera_cannot_see():
    """Looking at the floor past the sphere's foot with the sphere behind the camera: rays still
    find it, the depth buffer holds nothing of it."""
    scene = sphere_over_floor(
        radius=0.5,
        height=0.6,
        camera={"eye": [0.0, 0.5, 0.3], "target": [0.0, 0.0, -1.0], "fov_y": 60.0},
        image={"width": 32, "height": 24},
        render={"ao_samples": 256, "ao_distance": 1.0},
    )
    rays, screen = occ.ray_traced_ao(scene), occ.screen_space_ao(scene)
    points, _, fragments = occ.visible_points(scene)
    close = (fragments.face_id >= 0) & (np.linalg.norm(points[..., [0, 2]], axis=2) < 0.4)
    assert close.sum() > 3
    assert rays[close].mean() < 0.85
    assert screen[close].mean() > rays[close].mean() + 0.1
