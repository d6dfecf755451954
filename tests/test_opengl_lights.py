"""OpenGL cross-check of spot and area lights and of shadow maps, one light's or several at once.

raster_edu.checks.opengl draws the same float32 clip vertices with GLSL written independently of
raster_edu's kernels (cone smoothstep, area-light samples with their emission cosine, and shadow
maps that OpenGL rasterizes itself from each light at the same resolution: one orthographic
map, one perspective map, or the six faces of a cube for a point light and for every area-light
sample, turned back into distances by unprojecting each texel centre and looked up with the same
bias, PCF and choice of cube face). Both must cover the same pixels, and fewer than 0.1 % of
pixels may differ by more than 2/255.

Shadow-map edges. Beyond the 0.1 % bound, every pixel off by more than 2/255 must be explained
by one of two stated effects at the edge of a shadow, each of which flips one PCF tap
(1/pcf² of one light row), for one of the shadowed lights (or area samples) at one of the
points whose lookups coloured the pixel (the pixel's point for Phong, the face's corners for
Gouraud, its centroid for flat):

1. A tap decides lit or not by which texel a point falls in (and, for a cube, which face), and
   the point is computed in float64 here but in float32 (interpolated) by OpenGL. A point within
   a rounding error of a texel boundary (or of a cube edge) may land in neighbouring texels.
   Test: raster_edu's visibility changes when the evaluation point moves by ε = 1e-4 world units
   (a few hundredths of a texel here, some 500 times float32 rounding at these coordinates).
2. OpenGL's viewport transform is float32, ours float64. A light-space vertex within float32
   rounding of a half 1/256-pixel step snaps to neighbouring fixed-point positions, moving an
   edge by 1/256 texel; a texel centre closer than that to the edge is covered by one map and
   not the other (found here: a corner of the lid at y = 27333.499 subpixels in the
   directional map). Test: the PCF block touches a texel where the two depth maps differ, and
   such texels are at most 0.01 % of the maps.
"""

import numpy as np
import pytest
from test_shadows import stage_mesh  # tests/ is on sys.path (pytest rootdir imports)

from raster_edu.checks.opengl import MAX_LIGHTS, OpenGLUnavailable, ReferenceRenderer, render_reference
from raster_edu.raster.rasterize import rasterize
from raster_edu.render import render, shadow_pass, transform_mesh
from raster_edu.scene.schema import load_scene
from raster_edu.shade.lighting import L_SHADOW, light_direction, pack_lights
from raster_edu.shade.shading import centroid_and_normal, interpolated_point
from raster_edu.shade.shadows import visibility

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

# A sun from the side; a spot light whose cone ends on the ground, so that the lid's shadow and
# the cone's rim are both in the picture; and a point light low over the stage, whose cube faces
# +x, −y and −z see the mesh, with the lid and its shadow across the edge between +x and −z.
SHADOW_LIGHTS = {
    "directional": {"type": "directional", "direction": [1, 0.4, -1]},
    "spot": {
        "type": "spot",
        "position": [-2.0, 0.8, 3.0],
        "direction": [2.3, -0.8, -3.0],
        "inner_deg": 30,
        "outer_deg": 45,
    },
    "point": {"type": "point", "position": [-1.2, 0.7, 2.2], "attenuation": [0.6, 0.1, 0.05]},
}
# A 2 × 2-sample panel up to the left, facing the lid: four offset copies of the lid's shadow,
# whose overlaps make the penumbra's steps.
AREA = {
    "type": "area",
    "position": [-1.6, 0.6, 2.6],
    "normal": [1.6, -0.6, -2.3],
    "size": [1.5, 1.5],
    "samples": 4,
    "intensity": 1.2,
}
# The shadowed scenes: the light(s) besides ambient, and the side of their maps.
SHADOW_SCENES = {
    **{kind: ([light], 256) for kind, light in SHADOW_LIGHTS.items()},
    "area": ([AREA], 128),
    "area 4x4": ([{**AREA, "samples": 16}], 128),  # 16 samples: 96 maps, the default sampling
    "directional+spot": ([SHADOW_LIGHTS["directional"], SHADOW_LIGHTS["spot"]], 128),
}
MAP_COUNTS = {
    "directional": 1,
    "spot": 1,
    "point": 6,
    "area": 4 * 6,
    "area 4x4": 16 * 6,
    "directional+spot": 2,
}


def stage_scene(lights, **render_keys):
    """The stage of tests/test_shadows.py seen at a slant, lit by ambient and ``lights``."""
    return load_scene(
        {
            "image": {"width": 128, "height": 128},
            "camera": {"eye": [0.5, -4.0, 3.5], "target": [0, 0, 0.3], "up": [0, 0, 1], "fov_y": 50},
            "mesh": stage_mesh(),
            "lights": [{"type": "ambient", "intensity": 0.3}, *lights],
            "render": {"shadows": True, "pcf": 3, **render_keys},
        }
    )


def shadow_scene(kind):
    """The stage lit by ambient and the shadowing light(s) of SHADOW_SCENES[kind]."""
    lights, size = SHADOW_SCENES[kind]
    return stage_scene(lights, shadow_map_size=size)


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


def opengl_with_shadow_maps(scene, shading):
    """OpenGL's ``(color, covered, depth maps (M, S, S))``; texel row r = our image row r."""
    try:
        renderer = ReferenceRenderer(scene, shading=shading)
    except OpenGLUnavailable as error:
        pytest.skip(str(error))
    try:
        color, covered = renderer.draw()
    finally:
        renderer.release()
    return color, covered, renderer.shadow_depth


def cube_face_of(d) -> int:
    """The cube face (+x −x +y −y +z −z) a direction leaves by: its largest |component|, the first
    of equals (np.argmax), on the positive or negative side."""
    axis = int(np.argmax(np.abs(d)))
    return 2 * axis + int(d[axis] < 0)


def vertices_of(geometry, fragments, shading, row, col):
    """The points whose shadow lookups give pixel (row, col) its colour, with their normals:
    the pixel's own point (Phong), its face's three corners (Gouraud) or its centroid (flat)."""
    if shading != "gouraud":
        return [evaluation_point(geometry, fragments, shading, row, col)]
    face = geometry.faces[fragments.face_id[row, col]]
    return list(zip(geometry.vertices_world[face], geometry.normals_world[face]))


def our_shadow_maps(scene):
    """``(packed lights with their L_SHADOW columns, ShadowMaps)`` as raster_edu renders them."""
    geometry = transform_mesh(scene)
    _, lights = pack_lights(scene.lights)
    return lights, shadow_pass(scene, geometry, lights)


def explained(scene, shading, pixels, maps_differ) -> list[bool]:
    """For each (row, col): is it effect 1 or 2 of the module docstring, for one of the light
    rows at one of the points whose lookups lit it?"""
    geometry = transform_mesh(scene)
    fragments = rasterize(geometry.vertices_clip, geometry.faces, *scene.size)
    lights, maps = our_shadow_maps(scene)
    shadows = maps.kernel_args()
    nudges = EPSILON * np.concatenate([np.eye(3), -np.eye(3)])
    size, radius = maps.distance.shape[1], (scene.render["pcf"] - 1) // 2
    answers = []
    for row, col in pixels:
        answer = False
        for p, n in vertices_of(geometry, fragments, shading, row, col):
            for light in lights:
                first, count = int(light[L_SHADOW]), int(light[L_SHADOW + 1])
                l = light_direction(light, p)[0]
                values = {visibility(shadows, first, count, p + d, n, l) for d in [np.zeros(3), *nudges]}
                m = first + (cube_face_of(p - maps.centre[first]) if count == 6 else 0)
                clip = maps.clip_from_world[m] @ np.append(p, 1.0)
                texel_col = int(np.floor((clip[0] / clip[3] + 1) * size / 2))
                texel_row = size - 1 - int(np.floor((clip[1] / clip[3] + 1) * size / 2))
                block = maps_differ[
                    m,
                    max(texel_row - radius, 0) : texel_row + radius + 1,
                    max(texel_col - radius, 0) : texel_col + radius + 1,
                ]
                answer |= len(values) > 1 or bool(block.any())
        answers.append(answer)
    return answers


@pytest.mark.parametrize("shading", MODES)
@pytest.mark.parametrize("kind", SHADOW_SCENES)
def test_shadow_maps_match_opengl(kind, shading):
    scene = shadow_scene(kind)
    ours = render(scene, shading=shading)
    theirs, covered, gl_depth = opengl_with_shadow_maps(scene, shading)
    np.testing.assert_array_equal(covered, ours.face_id >= 0)  # no coverage differences
    off = np.abs(ours.color.astype(np.float64) - theirs).max(axis=-1) > TOLERANCE
    assert off.mean() < 0.001
    # The two depth maps agree to 1e-4 in window depth except at rare snapping ties (effect 2).
    maps_differ = np.abs(gl_depth - our_shadow_maps(scene)[1].window_depth) > 1e-4
    assert gl_depth.shape[0] == MAP_COUNTS[kind]
    assert maps_differ.mean() <= 1e-4
    assert all(explained(scene, shading, np.argwhere(off), maps_differ))


@pytest.mark.parametrize("kind", SHADOW_SCENES)
def test_both_renderers_really_draw_the_shadow(kind):
    """The comparison is not vacuous: the lid darkens the same part of the ground in both."""
    scene = shadow_scene(kind)
    ours = render(scene).color
    ours_dark = np.abs(render(scene, shadows=False).color - ours).max(axis=-1) > TOLERANCE
    theirs = reference(scene)[0]
    theirs_dark = np.abs(reference(scene, shadows=False)[0] - theirs).max(axis=-1) > TOLERANCE
    assert np.mean(ours_dark & theirs_dark) > 0.02
    assert np.mean(ours_dark != theirs_dark) < 0.001
    # And the bar is sharp: OpenGL without PCF softening (one tap instead of 3 × 3) is caught.
    hard = reference(scene, pcf=1)[0]
    assert np.mean(np.abs(hard - ours).max(axis=-1) > TOLERANCE) > 0.005


def test_the_point_lights_shadow_spans_two_cube_faces():
    """The face choice is checked too: the shadowed pixels look up more than one cube face."""
    scene = shadow_scene("point")
    geometry = transform_mesh(scene)
    fragments = rasterize(geometry.vertices_clip, geometry.faces, *scene.size)
    dark = np.abs(render(scene, shadows=False).color - render(scene).color).max(axis=-1) > 0.1
    light = np.asarray(SHADOW_LIGHTS["point"]["position"])
    faces = {
        cube_face_of(evaluation_point(geometry, fragments, "phong", row, col)[0] - light)
        for row, col in np.argwhere(dark)
    }
    assert faces == {0, 5}  # +x and −z


def test_an_area_lights_penumbra_is_there_in_both():
    """Between the lid's full shadow and the fully lit ground lie pixels that see some of the
    four samples: strictly between the ground lit by ambient only and the unshadowed ground."""
    scene = shadow_scene("area")
    ours = render(scene)
    covered = ours.face_id >= 0
    unlit = render(scene.with_values({"lights": scene.lights[:1]})).color
    lit = render(scene, shadows=False).color
    between = {}
    for name, image in (("ours", ours.color), ("opengl", reference(scene)[0])):
        below = (image < lit - TOLERANCE).any(axis=-1)
        above = (image > unlit + TOLERANCE).any(axis=-1)
        between[name] = covered & below & above
    assert np.mean(between["ours"] & between["opengl"]) > 0.03
    assert np.mean(between["ours"] != between["opengl"]) < 0.001


def test_two_shadowed_lights_each_use_their_own_maps():
    """Both lights' shadows are in the image: removing either light's shadow changes other pixels."""
    scene = shadow_scene("directional+spot")
    directional, spot = SHADOW_SCENES["directional+spot"][0]
    both = reference(scene)[0]
    unshadowed = reference(scene, shadows=False)[0]
    dark = np.abs(both - unshadowed).max(axis=-1) > TOLERANCE
    for alone in (directional, spot):
        single = stage_scene([alone], shadow_map_size=128)
        one = np.abs(reference(single)[0] - reference(single, shadows=False)[0]).max(axis=-1) > TOLERANCE
        assert np.mean(one & dark) > 0.01  # this light's shadow is among the two lights' shadows
        assert np.mean(dark & ~one) > 0.01  # and the other light shadows elsewhere


# Close to the ground and tilted, so that the samples' directions spread and the ground left of
# the panel's plane (x < −1.4 at z = 0) lies behind it and gets no light from it.
LOW_PANEL = {
    "type": "area",
    "position": [-1.0, 0.0, 0.8],
    "normal": [1.0, 0.0, -0.5],
    "size": [1.2, 0.8],
    "samples": 16,
    "intensity": 2.0,
    "attenuation": "inverse-square",
}


@pytest.mark.parametrize("shading", ["phong", "gouraud"])
def test_area_light_matches_opengl(shading):
    scene = stage_scene([LOW_PANEL], shadows=False)
    ours = render(scene, shading=shading)
    theirs, covered = reference(scene, shading=shading)
    np.testing.assert_array_equal(covered, ours.face_id >= 0)
    assert np.abs(ours.color - theirs).max() < 1e-3
    # The premises: the 16 samples matter (one sample at the centre gives another image) and the
    # panel's back half-space is dark in both renderers (ambient only, as without the light).
    one = render(
        scene.with_values({"lights": [scene.lights[0], {**LOW_PANEL, "samples": 1}]}), shading=shading
    )
    assert np.mean(np.abs(one.color - ours.color).max(axis=-1) > 0.02) > 0.1
    ambient = render(scene.with_values({"lights": scene.lights[:1]}), shading=shading).color
    behind = (ours.face_id >= 0) & (np.abs(theirs - ambient).max(axis=-1) < 1e-6)
    assert np.mean(behind) > 0.02
    assert np.mean((ours.face_id >= 0) & ~behind) > 0.3


def test_the_reference_takes_at_most_max_lights_rows():
    big = {**AREA, "samples": 81}  # 81 sample rows
    assert MAX_LIGHTS < 81 and MAX_LIGHTS >= 16 + 2
    with pytest.raises(ValueError, match=rf"at most {MAX_LIGHTS} lights .*not 81"):
        reference(shadow_scene("spot").with_values({"lights": [{"type": "ambient"}, big]}))
