"""Shadow volumes: closed parts, the volume mesh, stencil counting (z-pass and z-fail), and the
shadows they make, against the exact geometry, shadow maps and a ray cast."""

import os
import subprocess
import sys

import numpy as np
import pytest

from raster_edu.core.errors import SceneError
from raster_edu.raster.rasterize import resolve, visible_surfaces
from raster_edu.raster.stencil import stencil_counts
from raster_edu.render import render, scene_lighting, transform_mesh
from raster_edu.scene import budget, meshes
from raster_edu.scene.schema import load_scene
from raster_edu.scene.teapot import teapot
from raster_edu.scene.transforms import transform_points
from raster_edu.shade.light_passes import volume_masks
from raster_edu.shade.shadows import bounding_sphere
from raster_edu.shade.shadows.volumes import (
    _directed_edges,
    check_volume_work,
    closed_faces,
    shadow_volume,
    weld,
)

SIZE = 64
HALF = 2.0  # the floor spans [−2, 2]² in z = 0; the orthographic camera looks straight down at it
RADIUS, HEIGHT = 0.5, 1.2  # the ball: centre (0, 0, HEIGHT)
SUN = {"type": "directional", "direction": [1.0, 0.0, -1.0]}  # the ball's shadow lands at x ≈ 1.2
POINT = {"type": "point", "position": [-1.5, 0.4, 3.0]}
SPOT = {"type": "spot", "position": [-1.5, 0.4, 3.0], "direction": [1.5, -0.4, -3.0], "outer_deg": 50}


def ball_over_floor(light, **render_keys):
    """A ball (icosphere, 1,280 faces) hovering over a floor, seen from above, ambient + ``light``."""
    return load_scene(
        {
            "image": {"width": SIZE, "height": SIZE},
            "camera": {"projection": "orthographic", "height": 2 * HALF, "eye": [0, 0, 5]},
            "objects": [
                {"primitive": "plane", "size": 2 * HALF, "subdivisions": 8, "material": {"ks": 0.0}},
                {
                    "primitive": "icosphere",
                    "subdivisions": 3,
                    "scale": RADIUS,
                    "translate": [0.0, 0.0, HEIGHT],
                    "material": {"ks": 0.0},
                },
            ],
            "lights": [{"type": "ambient", "intensity": 0.3}, light],
            "render": {"shadows": "volume", **render_keys},
        }
    )


def lit_masks(scene, counting="zfail"):
    """``(lit (k, H, W), points (H, W, 3), face_id)``: the renderer's per-light masks, and the world
    point and face seen at each pixel."""
    geometry = transform_mesh(scene)
    fragments = resolve(visible_surfaces(geometry.vertices_clip, geometry.faces, *scene.size))
    lights = scene_lighting(scene, geometry).lights
    clip_from_world = scene.projection_matrix() @ scene.view_matrix()
    _, radius = bounding_sphere(geometry.vertices_world)
    lit = volume_masks(
        lights,
        geometry.vertices_world,
        geometry.vertices_clip,
        geometry.faces,
        clip_from_world,
        fragments.depth,
        radius,
        counting,
    )
    corners = geometry.vertices_world[geometry.faces[np.maximum(fragments.face_id, 0)]]
    points = np.einsum("hwk,hwkc->hwc", fragments.bary, corners)
    return lit, points, fragments.face_id


def ray_cast(points, light, triangles, margin=1e-3):
    """``(shadowed, unsure)`` per point: does the segment to the light (the ray against a sun)
    hit one of ``triangles`` (m, 3, 3)? Möller–Trumbore in numpy; ``unsure`` where it passes
    within ``margin`` (barycentric) of an edge without surely hitting."""
    a, e1, e2 = triangles[:, 0], triangles[:, 1] - triangles[:, 0], triangles[:, 2] - triangles[:, 0]
    shadowed, unsure = np.zeros(len(points), bool), np.zeros(len(points), bool)
    for k, p in enumerate(points):
        if light["type"] == "directional":
            d, t_max = -np.asarray(light["direction"], float), np.inf
        else:
            d, t_max = np.asarray(light["position"], float) - p, 1.0
        h = np.cross(d, e2)
        det = np.einsum("ij,ij->i", e1, h)
        s = p - a
        u = np.einsum("ij,ij->i", s, h) / det
        q = np.cross(s, e1)
        v = (q @ d) / det
        t = np.einsum("ij,ij->i", e2, q) / det
        ahead = (t > 1e-9) & (t < t_max)
        sure = ahead & (u > margin) & (v > margin) & (1 - u - v > margin)
        near = ahead & (u > -margin) & (v > -margin) & (1 - u - v > -margin)
        shadowed[k], unsure[k] = sure.any(), near.any() and not sure.any()
    return shadowed, unsure


def ball_triangles(scene):
    ball = scene.object_mesh(1)
    return ball.vertices[ball.faces]


# --- closed parts and the volume mesh ------------------------------------------------------


def test_closed_parts_cast_and_open_ones_do_not():
    assert closed_faces(*_mesh(meshes.icosphere())).all()
    assert closed_faces(*_mesh(meshes.cube())).all()  # 24 vertices (a normal per side), welded: closed
    assert not closed_faces(*_mesh(meshes.plane())).any()
    assert not closed_faces(*_mesh(teapot(4))).any()  # the lid's hole, the open spout
    sphere = meshes.icosphere(1)
    holed = sphere.faces[1:]  # one face missing: the whole part is open, not just its neighbours
    assert not closed_faces(sphere.vertices, holed).any()
    # Two parts in one mesh: a closed ball beside an open sheet.
    floor = meshes.plane()
    vertices = np.concatenate([sphere.vertices, floor.vertices + [3.0, 0, 0]])
    faces = np.concatenate([sphere.faces, floor.faces + len(sphere.vertices)])
    closed = closed_faces(vertices, faces)
    assert closed[: len(sphere.faces)].all() and not closed[len(sphere.faces) :].any()


def _mesh(mesh):
    return mesh.vertices, mesh.faces


@pytest.mark.parametrize(
    "position, direction",
    [((3.0, 4.0, 5.0), None), (None, (0.3, -0.9, 0.3)), ((0.1, 0.05, 0.0), None)],
    ids=["point", "directional", "light-inside"],
)
def test_the_volume_is_closed_and_faces_outwards(position, direction):
    knot = meshes.torus_knot()  # silhouette vertices where four silhouette edges meet
    for mesh in (meshes.icosphere(), knot):
        points, faces, signs = shadow_volume(
            mesh.vertices,
            mesh.faces,
            np.ones(len(mesh.faces), bool),
            position,
            direction and np.array(direction) / np.linalg.norm(direction),
            8.0,
        )
        faces = np.where(signs[:, None] < 0, faces[:, [0, 2, 1]], faces)  # as the volume's own winding
        edges = _directed_edges(weld(points)[faces]).astype(np.int64)
        n = len(points)
        # Closed and oriented: every edge is run as often one way as the other.
        forward, backward = edges[:, 0] * n + edges[:, 1], edges[:, 1] * n + edges[:, 0]
        keys, inverse = np.unique(np.concatenate([forward, backward]), return_inverse=True)
        balance = np.bincount(inverse, weights=np.repeat([1, -1], len(forward)), minlength=len(keys))
        assert not balance.any()
        a, b, c = (points[faces[:, k]] for k in range(3))
        assert np.einsum("ij,ij->i", a, np.cross(b, c)).sum() / 6 > 0  # positive volume: outward


# --- the stencil buffer, hand-worked --------------------------------------------------------


def box_clip(z_near, z_far):
    """A box ``|x|, |y| ≤ 0.5``, ``z_ndc`` from ``z_near`` to ``z_far``, in clip space (w = 1)."""
    cube = meshes.cube(size=1.0)
    vertices = cube.vertices.copy()
    vertices[:, 2] = np.where(vertices[:, 2] > 0, z_near, z_far)  # +z is towards the eye: nearer
    return np.column_stack([vertices, np.ones(len(vertices))]), cube.faces


@pytest.mark.parametrize("counting", ["zpass", "zfail"])
def test_a_box_counts_one_where_the_surface_is_inside_it(counting):
    vertices_clip, faces = box_clip(-0.5, 0.5)  # window depth 0.25 to 0.75
    signs = np.ones(len(faces), np.int8)
    # x_ndc = ±0.5 is window x = 4 and 12 on 16 pixels: columns 4..11, rows 4..11 (no centre on an edge)
    inside = np.zeros((16, 16), np.int32)
    inside[4:12, 4:12] = 1
    for depth, expected in ((0.5, inside), (0.9, 0 * inside), (0.1, 0 * inside)):
        counts = stencil_counts(vertices_clip, faces, signs, np.full((16, 16), depth), counting)
        assert np.array_equal(counts, expected), (depth, counting)
    # Reversed winding (signs −1) is an inside-out box: −1 inside.
    assert np.array_equal(
        stencil_counts(vertices_clip, faces, -signs, np.full((16, 16), 0.5), counting), -inside
    )


def test_z_pass_loses_a_volume_the_near_plane_cuts_and_z_fail_does_not():
    vertices_clip, faces = box_clip(-3.0, 0.5)  # starts in front of the near plane: the eye is inside
    signs = np.ones(len(faces), np.int8)
    depth = np.full((16, 16), 0.5)
    z_fail = stencil_counts(vertices_clip, faces, signs, depth, "zfail")
    z_pass = stencil_counts(vertices_clip, faces, signs, depth, "zpass")
    assert z_fail[4:12, 4:12].tolist() == np.ones((8, 8)).tolist() and z_fail.sum() == 64
    assert not z_pass.any()  # the entry was clipped away: the count misses the volume
    # Beyond the far plane the box is kept (depth clamped), so z-fail still finds its far end.
    vertices_clip, faces = box_clip(0.0, 3.0)
    assert stencil_counts(vertices_clip, faces, signs, np.full((16, 16), 0.75), "zfail").sum() == 64
    with pytest.raises(ValueError, match="counting: 'zfial' is not one of zpass, zfail"):
        stencil_counts(vertices_clip, faces, signs, depth, "zfial")


# --- shadows against the exact geometry -----------------------------------------------------


def test_the_suns_shadow_of_a_ball_is_the_analytic_one():
    scene = ball_over_floor(SUN)
    lit, points, face_id = lit_masks(scene)
    floor = (face_id >= 0) & (face_id < len(scene.object_mesh(0).faces))
    # The distance from the ball's centre to the sun's ray through each floor point.
    u = -np.array(SUN["direction"]) / np.sqrt(2.0)
    offset = points - [0.0, 0.0, HEIGHT]
    distance = np.sqrt(np.maximum((offset**2).sum(-1) - (offset @ u) ** 2, 0.0))
    # The icosphere's silhouette lies between 0.997 r and r from the centre.
    assert (~lit[0][floor & (distance < 0.99 * RADIUS)]).all()
    assert lit[0][floor & (distance > RADIUS)].all()
    assert (floor & (distance < 0.99 * RADIUS)).sum() > 150  # the shadow is there to see
    frame = render(scene)
    ambient = render(scene, output="ambient").color
    umbra = floor & (distance < 0.99 * RADIUS)
    assert np.array_equal(frame.color[umbra], ambient[umbra])


@pytest.mark.parametrize("light", [SUN, POINT, SPOT], ids=["directional", "point", "spot"])
def test_shadows_match_a_ray_cast_against_the_same_triangles(light):
    scene = ball_over_floor(light)
    lit, points, face_id = lit_masks(scene)
    floor = np.flatnonzero(((face_id >= 0) & (face_id < len(scene.object_mesh(0).faces))).ravel())
    shadowed, unsure = ray_cast(points.reshape(-1, 3)[floor], light, ball_triangles(scene))
    volume_shadowed = ~lit[0].ravel()[floor]
    assert shadowed.sum() > 100
    assert np.array_equal(volume_shadowed[~unsure], shadowed[~unsure])
    assert unsure.sum() <= 2


def test_a_far_plane_that_cuts_the_volume_changes_nothing():
    # The floor is 5 from the eye and the volumes reach about 20 further: their far ends lie
    # beyond a far plane at 5.5 and are drawn with their depth clamped, not clipped away.
    scene = ball_over_floor(POINT)
    near_far = scene.with_values({"camera.far": 5.5})
    assert np.array_equal(lit_masks(near_far)[0], lit_masks(scene)[0])
    assert (~lit_masks(near_far)[0]).sum() > 100


def test_an_area_light_gives_a_soft_shadow_of_hard_ones():
    panel = {
        "type": "area",
        "position": [-1.0, 0.0, 3.0],
        "normal": [0.3, 0.0, -1.0],
        "size": [1.5, 1.5],
        "samples": 4,
    }
    scene = ball_over_floor(panel)
    lit = lit_masks(scene)[0]
    assert len(lit) == 4 and not np.array_equal(lit[0], lit[3])  # each sample its own hard shadow
    frame = render(scene)
    floor = frame.object_id == 0
    ambient, unshadowed = render(scene, output="ambient").color, render(scene, shadows=False).color
    partly = floor & (frame.color > ambient + 1e-6).all(-1) & (frame.color < unshadowed - 1e-6).all(-1)
    umbra = floor & (lit.sum(axis=0) == 0)  # no sample sees these points: ambient alone
    assert partly.sum() > 20 and umbra.sum() > 20
    assert np.allclose(frame.color[umbra], ambient[umbra])


def test_volumes_match_shadow_maps_except_within_a_texel_of_their_edges():
    scene = ball_over_floor(SUN, pcf=1, shadow_map_size=256)
    volume, mapped = render(scene).color, render(scene, shadows="map").color
    _, points, face_id = lit_masks(scene)
    floor = (face_id >= 0) & (face_id < len(scene.object_mesh(0).faces))
    u = -np.array(SUN["direction"]) / np.sqrt(2.0)
    offset = points - [0.0, 0.0, HEIGHT]
    distance = np.sqrt(np.maximum((offset**2).sum(-1) - (offset @ u) ** 2, 0.0))
    _, radius = bounding_sphere(transform_mesh(scene).vertices_world)
    texel = 2.0 * radius * 1.01 / 256  # the sun's orthographic map (raster_edu.shade.shadows.cameras)
    differ = floor & (np.abs(volume - mapped).max(axis=2) > 1e-6)
    assert differ.any()  # the map's staircase
    assert (np.abs(distance[differ] - RADIUS) < 1.5 * texel).all()
    assert differ.sum() < 0.1 * (floor & (distance < RADIUS)).sum()


# --- z-pass and z-fail in the renderer ------------------------------------------------------


def test_z_fail_equals_z_pass_with_the_eye_outside_every_volume():
    for light in (SUN, POINT):
        scene = ball_over_floor(light)
        assert np.array_equal(lit_masks(scene, "zpass")[0], lit_masks(scene, "zfail")[0])
    perspective = ball_over_floor(POINT).with_values(
        {"camera.projection": "perspective", "camera.eye": [3, -3, 4]}
    )
    assert np.array_equal(lit_masks(perspective, "zpass")[0], lit_masks(perspective, "zfail")[0])


def test_with_the_eye_inside_a_volume_z_fail_stays_right_and_z_pass_fails():
    # The eye sits in the ball's shadow, between the ball and the floor, looking down the floor.
    eye = np.array([0.0, 0.0, HEIGHT]) + 0.9 * np.array(SUN["direction"]) / np.sqrt(2.0)
    scene = ball_over_floor(SUN).with_values(
        {
            "camera.projection": "perspective",
            "camera.eye": eye.tolist(),
            "camera.target": [1.6, 0.0, 0.0],
            "camera.near": 0.01,
            "camera.fov_y": 90.0,
        }
    )
    floor_faces = len(scene.object_mesh(0).faces)
    results = {}
    for counting in ("zfail", "zpass"):
        lit, points, face_id = lit_masks(scene, counting)
        floor = np.flatnonzero(((face_id >= 0) & (face_id < floor_faces)).ravel())
        results[counting] = ~lit[0].ravel()[floor]
    shadowed, unsure = ray_cast(points.reshape(-1, 3)[floor], SUN, ball_triangles(scene))
    assert shadowed.sum() > 50 and (~shadowed).sum() > 50
    assert np.array_equal(results["zfail"][~unsure], shadowed[~unsure])
    # z-pass lost the volume's entry to the near plane: lit and shadowed come out swapped.
    assert np.array_equal(results["zpass"][~unsure], ~shadowed[~unsure])


# --- the lighting with masks ----------------------------------------------------------------


@pytest.mark.parametrize("shading", ["phong", "gouraud", "flat"])
@pytest.mark.parametrize("output", ["color", "diffuse", "specular", "ambient", "light:1", "normals"])
def test_nothing_closed_to_cast_is_the_image_without_shadows(shading, output):
    scene = load_scene(
        {
            "image": {"width": 32, "height": 32},
            "mesh": {"primitive": "plane"},
            "lights": [
                {"type": "ambient", "intensity": 0.2},
                {"type": "point", "position": [0.5, 0.3, 1.0]},
                {"type": "directional", "direction": [0.2, 0.1, -1.0]},
            ],
            "render": {"shadows": "volume", "shading": shading, "output": output},
        }
    )
    assert np.allclose(render(scene).color, render(scene, shadows=False).color, atol=1e-12)


@pytest.mark.parametrize("shading", ["phong", "gouraud", "flat"])
def test_every_shading_mode_darkens_the_shadow_to_ambient(shading):
    scene = ball_over_floor(SUN, shading=shading)
    lit, _, face_id = lit_masks(scene)
    frame = render(scene)
    shade = ~lit[0] & (face_id >= 0) & (face_id < len(scene.object_mesh(0).faces))
    assert shade.sum() > 150
    assert np.allclose(frame.color[shade], render(scene, output="ambient").color[shade])
    assert (
        frame.color[lit[0] & (face_id >= 0)].sum(-1)
        > render(scene, output="ambient").color[lit[0] & (face_id >= 0)].sum(-1)
    ).mean() > 0.5


def test_the_diffuse_views_add_up_to_the_colour():
    scene = ball_over_floor(POINT, shading="phong")
    terms = sum(render(scene, output=term).color for term in ("ambient", "diffuse", "specular"))
    assert np.allclose(terms, render(scene).color, atol=1e-6)


# --- input, threads ---------------------------------------------------------------------------


def test_bad_shadow_methods_name_the_field():
    with pytest.raises(
        SceneError,
        match=r"^render\.shadows: 'volumes' is not one of none, map, volume \(did you mean 'volume'\?\)",
    ) as caught:
        load_scene({"render": {"shadows": "volumes"}})
    assert caught.value.field == "render.shadows"
    with pytest.raises(SceneError, match=r"^render\.shadows: 1 must be true or false"):
        load_scene({"render": {"shadows": 1}})
    assert load_scene({"render": {"shadows": True}}).render["shadows"] == "map"
    assert load_scene({"render": {"shadows": "none"}}).render["shadows"] is False


THREADS_SCRIPT = r"""
import hashlib, sys
sys.path.insert(0, sys.argv[1])
from test_shadow_volumes import POINT, ball_over_floor
import raster_edu
scene = ball_over_floor(POINT, shading="phong").with_values({"image.width": 160, "image.height": 144})
frame = raster_edu.render(scene)
print(hashlib.sha256(frame.color.tobytes() + frame.depth.tobytes()).hexdigest())
"""


@pytest.mark.skipif(os.environ.get("NUMBA_DISABLE_JIT") == "1", reason="about the compiled kernels' threads")
def test_bit_identical_for_one_and_two_threads():
    digests = []
    for threads in ("1", "2"):
        result = subprocess.run(
            [sys.executable, "-c", THREADS_SCRIPT, os.path.dirname(__file__)],
            env={**os.environ, "NUMBA_NUM_THREADS": threads},
            capture_output=True,
            text=True,
            check=True,
            timeout=600,
        )
        digests.append(result.stdout.split()[-1])
    assert digests[0] == digests[1]


def test_a_volume_past_the_work_budget_is_refused(monkeypatch):
    scene = ball_over_floor(POINT)
    geometry = transform_mesh(scene)
    casting = closed_faces(geometry.vertices_world, geometry.faces)
    points, faces, _ = shadow_volume(
        geometry.vertices_world, geometry.faces, casting, POINT["position"], None, 20.0
    )
    far = transform_points(
        scene.projection_matrix() @ scene.view_matrix(), points[len(geometry.vertices_world) :]
    )
    volume_clip = np.concatenate([geometry.vertices_clip, far])
    work = budget.raster_work(volume_clip, faces, SIZE, SIZE)
    check_volume_work(volume_clip, faces, (SIZE, SIZE))  # within the budget
    monkeypatch.setattr(budget, "MAX_PIXEL_TESTS", work / 2)
    with pytest.raises(
        SceneError, match=r"^render\.shadows: a light's shadow volume of [\d,]+ triangles covers"
    ) as caught:
        check_volume_work(volume_clip, faces, (SIZE, SIZE))
    assert caught.value.field == "render.shadows"


def test_the_lit_masks_of_many_lights_count_in_the_memory_budget(monkeypatch):
    monkeypatch.setenv(budget.LIMIT_VARIABLE, "0.01")  # 10 MiB: the frame takes 6.6 MB, 64 masks 6 MB more
    panel = {"type": "area", "position": [0, 0, 3], "normal": [0, 0, -1], "size": [1, 1], "samples": 64}
    scene = load_scene(
        {"image": {"width": 256, "height": 256}, "lights": [panel], "render": {"shadows": "volume"}}
    )
    with pytest.raises(SceneError, match=r"^render\.shadows: the lit masks of 64 light\(s\) at 256x256"):
        budget.check_render(scene)
    budget.check_render(scene.with_values({"render.shadows": False}))  # the frame alone fits


@pytest.mark.parametrize("shading", ["phong", "gouraud", "flat"])
def test_explain_adds_the_light_passes_as_the_renderer_does(shading):
    from raster_edu.teaching.explain import explain

    scene = ball_over_floor(POINT, shading=shading)
    frame = render(scene)
    lit = lit_masks(scene)[0][0]
    floor = frame.object_id == 0
    for mask, verdict in ((floor & lit, "lit"), (floor & ~lit, "in shadow")):
        row, col = np.argwhere(mask)[len(np.argwhere(mask)) // 2]
        report = explain(scene, col, row).data
        assert report["color"] == frame.color[row, col].tolist()
        assert report["light_passes"][0]["lit"] == (verdict == "lit")
        assert report["points"][0]["lights"][0]["shadow_test"].startswith(verdict)
