"""Texture maps in the ray tracer (raster_edu/raytrace/texturing.py) against the rasterizer's:
the same maps at the same texture coordinates wherever both see the same face and the
rasterizer reads the base level (bilinear), trilinear read as base-level bilinear, and a map on
an exact shape refused."""

import os

import numpy as np
import pytest

from raster_edu import load_scene, render
from raster_edu.core.errors import SceneError

HERE = os.path.dirname(os.path.abspath(__file__))
FLOOR_SCENE = os.path.join(HERE, "..", "scenes", "textured_floor.toml")


def textured_floor(texture_filter):
    """scenes/textured_floor.toml at 128 × 96 without shadows (shadow rays and shadow maps
    differ along every shadow edge), the floor's filter set."""
    scene = load_scene(FLOOR_SCENE)
    data = scene.as_dict()
    data["objects"][0]["material"]["texture_filter"] = texture_filter
    data["image"] = {**data["image"], "width": 128, "height": 96}
    data["render"] = {**data["render"], "shadows": False}
    return load_scene(data, base_dir=scene.base_dir), data


def compared(scene, obj):
    """``(difference (n,), traced frame)`` on the pixels where the rasterizer and the ray tracer
    see the same face of object ``obj``."""
    rastered, traced = render(scene), render(scene, method="raytrace")
    same = (rastered.object_id == obj) & (traced.object_id == obj) & (rastered.face_id == traced.face_id)
    assert same.mean() > 0.2
    return np.abs(rastered.color - traced.color).max(axis=2)[same], traced, same


def test_the_traced_floor_shows_the_rasterizers_bilinear_texels():
    scene, data = textured_floor("bilinear")
    difference, traced, same = compared(scene, 0)
    # The two find the hit's barycentrics in different precision (the BVH's triangles are
    # float32): across a checker edge a texel apart that moves the bilinear blend by up to a
    # few thousandths, and nowhere else.
    assert difference.max() < 0.01 and np.median(difference) < 1e-4
    data["objects"][0]["material"].pop("color_map")
    plain = render(load_scene(data, base_dir=scene.base_dir), method="raytrace")
    assert np.abs(plain.color - traced.color).max(axis=2)[same].max() > 0.5  # the map is seen


def test_trilinear_reads_the_base_level_bilinearly_in_the_ray_tracer():
    trilinear = render(textured_floor("trilinear")[0], method="raytrace").color
    bilinear = render(textured_floor("bilinear")[0], method="raytrace").color
    nearest = render(textured_floor("nearest")[0], method="raytrace").color
    assert np.array_equal(trilinear, bilinear)
    assert not np.array_equal(nearest, bilinear)


def slanted_square(material, **render_keys):
    """A square of side 2 seen at a slant in perspective, lit by a point light, every map on."""
    return load_scene(
        {
            "image": {"width": 48, "height": 48},
            "camera": {"eye": [0.3, -1.5, 1.2], "target": [0.0, 0.0, 0.0]},
            "mesh": {"primitive": "plane", "size": 2.0, "subdivisions": 2},
            "material": {"color": [1.0, 1.0, 1.0], "ka": 0.3, "kd": 0.6, "ks": 0.6, **material},
            "lights": [{"type": "ambient", "intensity": 0.2}, {"type": "point", "position": [0.5, 1.0, 1.5]}],
            "render": {"shading": "phong", "model": "cook-torrance", "shadows": False, **render_keys},
        }
    )


MAPS = {
    "color_map": {"pattern": "uv-test", "size": [16, 16]},
    "normal_map": {"pattern": "uv-test", "squares": [2, 2], "size": [16, 16]},
    "specular_map": {"pattern": "grid", "lines": [2, 2], "size": [16, 16]},
    "roughness_map": {"pattern": "checker", "squares": [3, 3], "size": [16, 16]},
    "texture_filter": "bilinear",
}


@pytest.mark.parametrize("key", ["color_map", "normal_map", "specular_map", "roughness_map"])
def test_each_map_does_in_the_ray_tracer_what_it_does_in_the_rasterizer(key):
    scene = slanted_square({key: MAPS[key], "texture_filter": "bilinear"})
    difference, traced, same = compared(scene, 0)
    assert difference.max() < 0.01 and np.median(difference) < 1e-4
    plain = render(slanted_square({}), method="raytrace")
    assert np.abs(plain.color - traced.color).max(axis=2)[same].max() > 0.02  # the map is seen


def test_flat_tracing_keeps_the_face_normal_under_a_normal_map():
    flat = {"shading": "flat"}
    mapped = render(slanted_square({"normal_map": MAPS["normal_map"]}, **flat), method="raytrace")
    plain = render(slanted_square({}, **flat), method="raytrace")
    assert np.array_equal(mapped.color, plain.color)
    coloured = render(slanted_square({"color_map": MAPS["color_map"]}, **flat), method="raytrace")
    assert not np.array_equal(coloured.color, plain.color)


def test_a_map_on_an_exact_shape_is_refused_by_the_ray_tracer():
    scene = load_scene(
        {
            "objects": [
                {"primitive": "plane", "material": {"color_map": {"pattern": "checker"}}},
                {"shape": "sphere", "radius": 0.5, "material": {"color_map": {"pattern": "checker"}}},
            ],
            "render": {"method": "raytrace"},
        }
    )
    with pytest.raises(SceneError, match=r"^objects\[1\]\.material\.color_map: the ray tracer intersects"):
        render(scene)


@pytest.mark.skipif(os.environ.get("NUMBA_DISABLE_JIT") == "1", reason="about the compiled kernels' threads")
def test_a_textured_trace_does_not_depend_on_the_thread_count(frame_bytes_per_thread_count):
    code = (
        "import sys\n"
        f"sys.path.insert(0, {HERE!r})\n"
        "from test_raytrace_texturing import MAPS, render, slanted_square\n"
        "f = render(slanted_square(MAPS, samples=4), method='raytrace')\n"
    )
    outputs = frame_bytes_per_thread_count(code)
    assert outputs[0] == outputs[1] and len(outputs[0]) > 0


def test_the_path_tracer_multiplies_the_colour_by_the_colour_map():
    # A checker of one colour k is k everywhere: the path-traced floor is the floor of colour
    # color·k, path for path (the same random numbers), and a real checker shows its squares.
    scene, data = textured_floor("nearest")
    data["image"] = {**data["image"], "width": 32, "height": 24}
    data["render"] = {**data["render"], "samples": 1}
    floor = data["objects"][0]["material"]
    k = [0.5, 0.25, 0.75]
    mapped = {
        **data,
        "objects": [
            {
                **data["objects"][0],
                "material": {**floor, "color_map": {"pattern": "checker", "colors": [k, k]}},
            },
            *data["objects"][1:],
        ],
    }
    plain_floor = {key: value for key, value in floor.items() if key != "color_map"}
    plain_floor["color"] = [c * kc for c, kc in zip(floor.get("color", [1.0, 1.0, 1.0]), k)]
    plain = {**data, "objects": [{**data["objects"][0], "material": plain_floor}, *data["objects"][1:]]}
    base = scene.base_dir
    one_colour = render(load_scene(mapped, base_dir=base), method="pathtrace").color
    recoloured = render(load_scene(plain, base_dir=base), method="pathtrace").color
    assert np.allclose(one_colour, recoloured, atol=1e-6)
    checker = render(load_scene(data, base_dir=base), method="pathtrace").color
    assert np.abs(checker - one_colour).max() > 0.2


def test_radiosity_refuses_texture_maps_naming_the_map():
    scene, data = textured_floor("bilinear")
    with pytest.raises(SceneError) as caught:
        render(load_scene(data, base_dir=scene.base_dir), method="radiosity")
    assert caught.value.field == "objects[0].material.color_map"
