"""Shadow maps: what the light sees, the depth test with bias and PCF, cube maps, soft shadows."""

import numba
import numpy as np
import pytest

from raster_edu.render import render, shadow_pass, transform_mesh
from raster_edu.scene import meshes
from raster_edu.scene.schema import load_scene
from raster_edu.shade.lighting import pack_lights
from raster_edu.shade.shadows import map_visibility
from raster_edu.teaching.shadow_views import light_shadow_maps, shadow_acne, shadow_map_image

SIZE = 64
HALF = 2.0  # the ground spans [−2, 2]²; the camera looks straight down at it


def stage_mesh(occluder_centre=(0.0, 0.0), height=1.0):
    """A 4 × 4 ground plane at z = 0 and a 1 × 1 square hovering at ``height`` above it."""
    ground = meshes.plane(size=2 * HALF, subdivisions=16)
    lid = meshes.plane(size=1.0)
    lid_vertices = lid.vertices + [occluder_centre[0], occluder_centre[1], height]
    return {
        "vertices": np.concatenate([ground.vertices, lid_vertices]).tolist(),
        "faces": np.concatenate([ground.faces, lid.faces + len(ground.vertices)]).tolist(),
        "normals": np.concatenate([ground.normals, lid.normals]).tolist(),
    }


def stage(light, **render_keys):
    """The stage seen from above (orthographic, one pixel = 1/16 unit), ambient plus ``light``."""
    return load_scene(
        {
            "image": {"width": SIZE, "height": SIZE},
            "camera": {"projection": "orthographic", "height": 2 * HALF, "eye": [0, 0, 5]},
            "mesh": stage_mesh(),
            "material": {"ks": 0.0},
            "lights": [{"type": "ambient", "intensity": 0.5}, light],
            "render": {"shadows": True, "shadow_map_size": 256, **render_keys},
        }
    )


def pixel_xy():
    """World x and y of every pixel centre of the stage view (row 0 = top = +y)."""
    centres = (np.arange(SIZE) + 0.5) / SIZE * 2 * HALF - HALF
    return np.meshgrid(centres, -centres)


SLANTED_SUN = {"type": "directional", "direction": [1.0, 0.0, -1.0]}
# A light at (−2, 0, 3) throws the lid's shadow onto x ∈ [0.25, 1.75], y ∈ [−0.75, 0.75]
# (the ray through the lid at height 1 reaches the ground at 3/2 of its run).
SPOT = {"type": "spot", "position": [-2, 0, 3], "direction": [2, 0, -3], "inner_deg": 40, "outer_deg": 60}
POINT = {"type": "point", "position": [-2, 0, 3]}


@pytest.mark.parametrize("light", [SLANTED_SUN, SPOT, POINT], ids=["directional", "spot", "point-cube"])
@pytest.mark.parametrize("shading", ["phong", "gouraud", "lambert"])
def test_a_point_in_full_shadow_gets_only_ambient(light, shading):
    # The sun at 45° moves the lid's shadow by +1 in x: x ∈ [0.5, 1.5], |y| ≤ 0.5; the other two
    # throw it onto x ∈ [0.25, 1.75], |y| ≤ 0.75. The ground's vertices lie every 0.25, so below
    # every pixel tested here all three corners (Gouraud) and the centroid (flat) are deep in
    # the umbra, or fully lit.
    scene = stage(light, shading=shading)
    x, y = pixel_xy()
    in_umbra = (x > 0.76) & (x < 1.24) & (np.abs(y) < 0.24)
    in_light = (x > -1.74) & (x < -1.01) & (np.abs(y) < 0.49)
    shadowed = render(scene).color
    np.testing.assert_array_equal(shadowed[in_umbra], render(scene, output="ambient").color[in_umbra])
    np.testing.assert_array_equal(shadowed[in_light], render(scene, shadows=False).color[in_light])
    assert np.all(shadowed[in_light] > shadowed[in_umbra].max())


def test_the_map_of_a_sun_overhead_holds_the_lid_one_unit_nearer_than_the_ground():
    scene = stage({"type": "directional", "direction": [0, 0, -1]}, shadow_map_size=64)
    distance = light_shadow_maps(scene, 1).distance[0]
    seen = np.isfinite(distance)
    ground, lid = distance[seen].max(), distance[seen].min()
    assert ground - lid == pytest.approx(1.0, abs=1e-9)
    assert np.allclose(distance[seen][distance[seen] < ground - 0.5], lid, atol=1e-9)


def test_shadow_map_image_is_the_lights_window_depth_row_zero_at_the_top():
    # The lid at y = +1 must show in the top half. The map spans the bounding sphere's diameter:
    # radius √(2² + 2² + 0.5²) → texel = 2·1.01·√8.25 / 64 ≈ 0.0907, so the 1 × 1 lid covers
    # about 11 × 11 texels.
    scene = stage({"type": "directional", "direction": [0, 0, -1]}, shadow_map_size=64)
    scene = scene.with_values({"mesh": stage_mesh(occluder_centre=(0.0, 1.0))})
    image = shadow_map_image(scene, 1)
    assert image.shape == (64, 64) and image.min() >= 0.0 and image.max() <= 1.0
    lid = image < image[image < 1.0].max() - 1e-6
    rows = np.flatnonzero(lid.any(axis=1))
    assert rows.max() < 32
    assert 100 <= lid.sum() <= 144


def test_a_point_light_inside_a_box_sees_every_wall_at_the_distance_of_its_texel_ray():
    # Each cube face looks along one axis at the wall 1 away. The ray through texel (i, j) has
    # direction (u, v, 1) with u = 2(i + ½)/S − 1, so the wall is √(1 + u² + v²) from the light.
    scene = load_scene(
        {
            "mesh": {"primitive": "cube", "size": 2.0},
            "lights": [{"type": "point", "position": [0, 0, 0]}],
            "render": {"shadows": True, "shadow_map_size": 32},
        }
    )
    maps = light_shadow_maps(scene, 0)
    u = (np.arange(32) + 0.5) / 32 * 2 - 1
    expected = np.sqrt(1 + u[:, None] ** 2 + u[None, :] ** 2)
    assert maps.distance.shape == (6, 32, 32)
    # Clip coordinates are float32 (relative rounding 6e-8); perspective depth magnifies that by
    # about distance / near = 1 / (0.01 · √3) ≈ 58, hence 1e-5 rather than float64 precision.
    np.testing.assert_allclose(maps.distance, np.broadcast_to(expected, (6, 32, 32)), rtol=1e-5)


def test_acne_without_bias_and_its_cure():
    # A sphere cannot shadow itself where it faces the light, so every darkened pixel is acne.
    scene = {
        "image": {"width": 96, "height": 96},
        "lights": [{"type": "ambient", "intensity": 0.2}, {"type": "directional", "direction": [-1, -1, -1]}],
        "render": {"shadow_map_size": 128, "pcf": 1},
    }
    views = shadow_acne(scene, biases=[(0.0, 0.0), (0.002, 0.0), (0.005, 0.0), (0.02, 0.0), (0.005, 1.0)])
    fractions = [view.fraction for view in views]
    assert fractions[0] > 0.3  # no bias: the lit side compares itself with itself, about half loses
    assert all(a > b for a, b in zip(fractions[:4], fractions[1:4]))  # a growing constant bias helps
    assert fractions[3] > 0.01  # ... but leaves acne where the light grazes the surface
    assert fractions[4] < 0.002  # the slope term removes it


def test_pcf_softens_the_shadow_edge():
    # A sun overhead: the ground's diffuse term is the same everywhere, so a pixel's value is
    # that constant times its visibility, and the number of distinct values counts the levels.
    sun = {"type": "directional", "direction": [0.3, 0.0, -1.0]}
    levels = {}
    for pcf in (1, 5):
        image = render(stage(sun, pcf=pcf, shadow_map_size=64, output="diffuse")).color[..., 0]
        x, _ = pixel_xy()
        ground = np.abs(x) > 0.6  # outside the lid seen from above
        levels[pcf] = len(np.unique(image[ground]))
    assert levels[1] == 2  # lit or not
    assert levels[5] > 5  # 25 taps: partial visibilities at the rim


def test_an_area_light_casts_a_penumbra_a_point_light_does_not():
    area = {
        "type": "area",
        "position": [-2, 0, 3],
        "normal": [2, 0, -3],
        "size": [1.0, 1.0],
        "samples": 16,
        "intensity": 1.0,
    }
    ratios = {}
    for name, light in (("point", POINT), ("area", area)):
        scene = stage(light, pcf=1, output="diffuse")
        shadowed = render(scene).color[..., 0]
        unshadowed = render(scene, shadows=False).color[..., 0]
        ratio = shadowed[unshadowed > 0] / unshadowed[unshadowed > 0]
        ratios[name] = np.count_nonzero((ratio > 0.05) & (ratio < 0.95))
    assert ratios["point"] == 0
    assert ratios["area"] > 20


def test_shadows_are_the_same_bit_for_bit_on_any_number_of_threads(monkeypatch):
    # raster_edu.core.workers reads the thread count on every call.
    scene = stage(POINT, pcf=3)
    images = []
    for threads in (1, 2, 3):
        monkeypatch.setattr(numba.config, "NUMBA_NUM_THREADS", threads)
        images.append(render(scene).color)
    np.testing.assert_array_equal(images[0], images[1])
    np.testing.assert_array_equal(images[0], images[2])


def test_lookups_outside_the_map_stay_inside_the_array():
    scene = stage(SPOT, pcf=5, shadow_map_size=16)
    _, lights = pack_lights(scene.lights)
    shadows = shadow_pass(scene, transform_mesh(scene), lights).kernel_args()
    for p in ([1e6, -1e6, 0.0], [-1e6, 1e6, 50.0], [0.0, 0.0, 1e9], [-2.0, 0.0, 3.0]):
        value = map_visibility(shadows, 0, np.array(p), 1.0)
        assert 0.0 <= value <= 1.0


@pytest.mark.parametrize(
    ("keys", "field"),
    [
        ({"pcf": 4}, "render.pcf"),
        ({"pcf": 0}, "render.pcf"),
        ({"shadow_map_size": 8}, "render.shadow_map_size"),
        ({"shadow_bias": [-0.1, 0.0]}, "render.shadow_bias"),
        ({"shadow_bias": "big"}, "render.shadow_bias"),
        ({"shadows": "yes"}, "render.shadows"),
    ],
)
def test_bad_shadow_settings_name_the_field(keys, field):
    with pytest.raises(ValueError, match=field):
        load_scene({"render": keys})


def test_only_lights_cast_shadow_maps():
    with pytest.raises(ValueError, match="light: 0"):
        light_shadow_maps({}, 0)  # light 0 of the default scene is the ambient light


def test_the_spotlight_scene_file_casts_shadows():
    scene = load_scene("scenes/spotlight.toml").with_values({"image.width": 128, "image.height": 96})
    lit = render(scene, output="light:1", shadows=False).color
    shadowed = render(scene, output="light:1").color
    assert np.all(shadowed <= lit + 1e-7)  # a shadow only ever takes light away
    assert np.mean(lit.max(axis=-1) - shadowed.max(axis=-1) > 0.05) > 0.002  # the spout's shadow
