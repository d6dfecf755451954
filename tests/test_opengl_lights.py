"""OpenGL cross-check of a spot light and of a directional light's shadow map.

raster_edu.opengl draws the same float32 clip vertices with GLSL written independently of
raster_edu's kernels (cone smoothstep, and a shadow map that OpenGL rasterizes itself from the
light at the same resolution, looked up with the same bias and PCF). Both must cover the same
pixels, and fewer than 0.1 % of pixels may differ by more than 2/255.

Shadow-map edges. Beyond the 0.1 % bound, every pixel off by more than 2/255 must be explained
by one of two stated effects at the edge of a shadow, each of which flips one PCF tap
(1/pcf² of the light):

1. A tap decides lit or not by which texel a point falls in, and the point is computed in
   float64 here but in float32 (interpolated) by OpenGL. A point within a rounding error of a
   texel boundary may land in neighbouring texels. Test: raster_edu's visibility changes when
   the evaluation point moves by ε = 1e-4 world units (about 1/200 of a texel here, some 500
   times float32 rounding at these coordinates).
2. OpenGL's viewport transform is float32, ours float64. A light-space vertex within float32
   rounding of a half 1/256-pixel step snaps to neighbouring fixed-point positions, moving an
   edge by 1/256 texel; a texel centre closer than that to the edge is covered by one map and
   not the other (found here: a corner of the lid at y = 27333.499 subpixels). Test: the PCF
   block touches a texel where the two depth maps differ, and such texels are at most 0.01 %
   of the map.
"""

import numpy as np
import pytest
from test_shadows import stage_mesh  # tests/ is on sys.path (pytest rootdir imports)

from raster_edu.lighting import L_SHADOW, pack_lights
from raster_edu.opengl import OpenGLUnavailable, ReferenceRenderer, render_reference
from raster_edu.rasterize import rasterize
from raster_edu.render import render, shadow_pass, transform_mesh
from raster_edu.scene import load_scene
from raster_edu.shading import centroid_and_normal, interpolated_point
from raster_edu.shadow_views import light_shadow_maps
from raster_edu.shadows import visibility

TOLERANCE = 2.0 / 255.0
EPSILON = 1e-4
MODES = ["phong", "gouraud", "lambert"]

SPOT_SCENE = {
    "image": {"width": 96, "height": 96},
    "mesh": {"primitive": "icosphere", "subdivisions": 3},
    "lights": [
        {"type": "ambient", "intensity": 0.3},
        {"type": "spot", "position": [1, 1, 3], "direction": [-1, -1, -3], "inner_deg": 10, "outer_deg": 20},
        {
            "type": "spot",
            "position": [-2, 0, 2],
            "direction": [2, 0, -2],
            "inner_deg": 25,
            "outer_deg": 30,
            "attenuation": "inverse-square",
            "intensity": 6.0,
            "color": [0.3, 0.6, 1.0],
        },
    ],
}

SHADOW_SCENE = {
    "image": {"width": 128, "height": 128},
    "camera": {"eye": [0.5, -4.0, 3.5], "target": [0, 0, 0.3], "up": [0, 0, 1], "fov_y": 50},
    "mesh": stage_mesh(),
    "lights": [{"type": "ambient", "intensity": 0.3}, {"type": "directional", "direction": [1, 0.4, -1]}],
    "render": {"shadows": True, "shadow_map_size": 256, "pcf": 3},
}


def reference(scene, **overrides):
    try:
        return render_reference(scene, **overrides)
    except OpenGLUnavailable as error:
        pytest.skip(str(error))


def compare(scene, shading):
    """``(ours, off)``: our frame, and the pixels off by more than 2/255 from OpenGL's."""
    ours = render(scene, shading=shading)
    theirs, covered = reference(scene, shading=shading)
    np.testing.assert_array_equal(covered, ours.face_id >= 0)  # no coverage differences
    off = np.abs(ours.color.astype(np.float64) - theirs).max(axis=-1) > TOLERANCE
    return ours, off


@pytest.mark.parametrize("shading", MODES)
def test_spot_lights_match_opengl(shading):
    ours, off = compare(SPOT_SCENE, shading)
    # The premise: both cones light part of the sphere and leave part of it dark.
    assert 0.05 < np.mean(ours.color[ours.face_id >= 0].max(axis=-1) > 0.2) < 0.95
    assert off.mean() < 0.001


def evaluation_point(geometry, fragments, shading, row, col):
    """The point and normal where ``shading`` lit pixel (row, col): centroid (flat) or pixel."""
    f = fragments.face_id[row, col]
    if shading == "lambert":
        return centroid_and_normal(geometry.vertices_world, geometry.faces, f)
    return interpolated_point(
        geometry.vertices_world, geometry.normals_world, geometry.faces, f, fragments.bary[row, col]
    )


def opengl_with_shadow_map(scene, shading):
    """OpenGL's ``(color, covered, depth map (S, S))``; texel row r = our image row r (y-flipped)."""
    try:
        renderer = ReferenceRenderer(scene, shading=shading)
    except OpenGLUnavailable as error:
        pytest.skip(str(error))
    try:
        color, covered = renderer.draw()
        size = scene.render["shadow_map_size"]
        depth = np.frombuffer(renderer.shadow[0].read(), dtype=np.float32).reshape(size, size)
    finally:
        renderer.release()
    return color, covered, depth


def explained(scene, shading, pixels, maps_differ) -> list[bool]:
    """For each (row, col): is it effect 1 or 2 of the module docstring?"""
    geometry = transform_mesh(scene)
    fragments = rasterize(geometry.vertices_clip, geometry.faces, *scene.size)
    _, lights = pack_lights(scene.lights)
    maps = shadow_pass(scene, geometry, lights)
    shadows = maps.kernel_args()
    first, count = int(lights[0, L_SHADOW]), int(lights[0, L_SHADOW + 1])
    l = -np.asarray(scene.lights[1]["direction"]) / np.linalg.norm(scene.lights[1]["direction"])
    nudges = EPSILON * np.concatenate([np.eye(3), -np.eye(3)])
    size, radius = maps.distance.shape[1], (scene.render["pcf"] - 1) // 2
    answers = []
    for row, col in pixels:
        p, n = evaluation_point(geometry, fragments, shading, row, col)
        values = {visibility(shadows, first, count, p + d, n, l) for d in [np.zeros(3), *nudges]}
        clip = maps.clip_from_world[first] @ np.append(p, 1.0)
        texel_col = int(np.floor((clip[0] / clip[3] + 1) * size / 2))
        texel_row = size - 1 - int(np.floor((clip[1] / clip[3] + 1) * size / 2))
        block = maps_differ[
            max(texel_row - radius, 0) : texel_row + radius + 1,
            max(texel_col - radius, 0) : texel_col + radius + 1,
        ]
        answers.append(len(values) > 1 or bool(block.any()))
    return answers


@pytest.mark.parametrize("shading", MODES)
def test_a_directional_shadow_map_matches_opengl(shading):
    scene = load_scene(SHADOW_SCENE)
    ours = render(scene, shading=shading)
    theirs, covered, gl_depth = opengl_with_shadow_map(scene, shading)
    np.testing.assert_array_equal(covered, ours.face_id >= 0)  # no coverage differences
    off = np.abs(ours.color.astype(np.float64) - theirs).max(axis=-1) > TOLERANCE
    # The premise: the lid throws a real shadow into the picture.
    unshadowed = render(scene, shading=shading, shadows=False).color
    assert np.mean(np.abs(unshadowed - ours.color).max(axis=-1) > TOLERANCE) > 0.01
    assert off.mean() < 0.001
    # The two depth maps agree to 1e-4 in window depth except at rare snapping ties (effect 2).
    maps_differ = np.abs(gl_depth - light_shadow_maps(scene, 1).window_depth[0]) > 1e-4
    assert maps_differ.mean() <= 1e-4
    assert all(explained(scene, shading, np.argwhere(off), maps_differ))
