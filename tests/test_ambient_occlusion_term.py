"""``[render] ambient_occlusion``: AO as a factor on the ambient term alone, for the rasterizer's
three shading modes and the ray tracer. Where nothing occludes the image is the one without AO,
bit for bit; where something does, the change is −(1 − AO)·ka·I_a·C, computed here from the
material by hand and the AO view; explain reports the factor; radiosity and path tracing refuse."""

import numpy as np
import pytest

from raster_edu import load_scene, render
from raster_edu.cli import main
from raster_edu.core.errors import SceneError
from raster_edu.gi.occlusion import ray_traced_ao, screen_space_ao
from raster_edu.teaching.explain import explain

AMBIENT = 0.3
LIGHTS = [
    {"type": "ambient", "intensity": AMBIENT},
    {"type": "point", "position": [2.0, 3.0, 3.0], "intensity": 0.45},
]
MODES = [
    ("raster", "flat"),
    ("raster", "gouraud"),
    ("raster", "phong"),
    ("raytrace", "flat"),
    ("raytrace", "phong"),
]


def lone_sphere(intensity=0.45):
    """A convex icosphere alone: no ray from it meets anything, so its AO is exactly 1."""
    lights = [LIGHTS[0], {**LIGHTS[1], "intensity": intensity}]
    return load_scene(
        {
            "mesh": {"primitive": "icosphere", "subdivisions": 3},
            "lights": lights,
            "image": {"width": 40, "height": 32},
            "render": {"ao_samples": 32, "ao_distance": 5.0},
        }
    )


GREY = {"color": [0.8, 0.8, 0.8], "ka": 0.1}
GREY_AMBIENT = 0.1 * AMBIENT * 0.8  # ka · I_a · C of GREY in every channel


def sphere_on_floor(sphere=GREY, floor=GREY):
    """A sphere resting on a floor: AO falls towards 0 where they touch."""
    return load_scene(
        {
            "objects": [
                {"shape": "sphere", "radius": 0.5, "translate": [0.0, 0.52, 0.0], "material": dict(sphere)},
                {"shape": "plane", "size": 6.0, "material": dict(floor)},
            ],
            "camera": {"eye": [0.0, 2.0, 3.0], "target": [0.0, 0.4, 0.0]},
            "lights": LIGHTS,
            "image": {"width": 40, "height": 32},
            "render": {"ao_samples": 64, "ao_distance": 1.5},
        }
    )


@pytest.mark.parametrize(("method", "shading"), MODES)
def test_where_nothing_occludes_the_image_is_unchanged_bit_for_bit(method, shading):
    # a bright light: the lit side saturates, so the unclamped route must clamp the same way
    scene = lone_sphere(intensity=2.5)
    assert np.all(ray_traced_ao(scene) == 1.0)
    off = render(scene, method=method, shading=shading)
    on = render(scene, method=method, shading=shading, ambient_occlusion="ray-traced")
    assert np.count_nonzero(off.color == 1.0) > 20  # saturated pixels are part of the check
    np.testing.assert_array_equal(on.color, off.color)


@pytest.mark.parametrize(("method", "shading"), MODES)
def test_ao_takes_its_share_of_the_ambient_term_and_nothing_else(method, shading):
    scene = sphere_on_floor()
    ao = ray_traced_ao(scene)
    off = render(scene, method=method, shading=shading).color.astype(float)
    frame = render(scene, method=method, shading=shading, ambient_occlusion="ray-traced")
    drawn = frame.face_id >= 0
    assert np.count_nonzero(drawn & (ao < 0.6)) > 10  # the contact shadow is in the image
    ambient = GREY_AMBIENT
    expected = off - (1.0 - ao)[..., None] * ambient
    assert off[drawn].max() < 1.0  # nothing clamps, so the change is exactly the ambient share
    np.testing.assert_allclose(frame.color[drawn], expected[drawn], atol=1e-6)
    # the diffuse and specular views know nothing of AO
    for view in ("diffuse", "specular"):
        plain = render(scene, method=method, shading=shading, output=view).color
        weighed = render(scene, method=method, shading=shading, output=view, ambient_occlusion="ray-traced")
        np.testing.assert_array_equal(weighed.color, plain)
    # the ambient view is the weighed term itself
    seen = render(scene, method=method, shading=shading, output="ambient", ambient_occlusion="ray-traced")
    np.testing.assert_allclose(seen.color[drawn], (ao[..., None] * ambient * np.ones(3))[drawn], atol=1e-6)


def test_the_ray_tracer_weighs_each_object_s_own_ambient_at_the_primary_hit():
    """A red sphere on a half-mirror floor: the floor keeps 1 − 0.5 of its own light, so AO takes
    half of its ambient term there; the red sphere loses red ambient only."""
    scene = sphere_on_floor({"color": [0.9, 0.2, 0.1], "ka": 0.1}, {**GREY, "reflectivity": 0.5})
    ao = ray_traced_ao(scene)
    off = render(scene, method="raytrace").color.astype(float)
    frame = render(scene, method="raytrace", ambient_occlusion="ray-traced")
    per_object = np.array([[0.9, 0.2, 0.1], [0.5 * 0.8] * 3]) * 0.1 * AMBIENT
    ambient = np.where(frame.object_id[..., None] >= 0, per_object[np.maximum(frame.object_id, 0)], 0.0)
    drawn = frame.object_id >= 0
    assert np.count_nonzero((frame.object_id == 1) & (ao < 0.6)) > 5
    assert np.count_nonzero((frame.object_id == 0) & (ao < 0.9)) > 5
    np.testing.assert_allclose(frame.color[drawn], (off - (1.0 - ao)[..., None] * ambient)[drawn], atol=1e-6)


def test_screen_space_ao_weighs_the_ambient_term_the_same_way():
    scene = sphere_on_floor()
    ssao = screen_space_ao(scene)
    assert np.count_nonzero(ssao < 0.8) > 10
    off = render(scene).color.astype(float)
    frame = render(scene, ambient_occlusion="screen-space")
    drawn = frame.face_id >= 0
    expected = off - (1.0 - ssao)[..., None] * GREY_AMBIENT
    np.testing.assert_allclose(frame.color[drawn], expected[drawn], atol=1e-6)
    view = render(scene, output="ambient_occlusion", ambient_occlusion="screen-space").color[..., 0]
    np.testing.assert_array_equal(view[drawn], ssao.astype(np.float32)[drawn])  # the view shows it too


@pytest.mark.parametrize("method", ["raster", "raytrace"])
def test_explain_shows_the_ao_factor_and_the_rendered_pixel(method):
    scene = sphere_on_floor()
    frame = render(scene, method=method, ambient_occlusion="ray-traced")
    ao = ray_traced_ao(scene)
    row, col = np.unravel_index(np.argmin(np.where(frame.face_id >= 0, ao, 2.0)), ao.shape)
    explanation = explain(scene, int(col), int(row), method=method, ambient_occlusion="ray-traced")
    assert explanation.data["ambient_occlusion"]["ao"] == ao[row, col] < 0.5
    np.testing.assert_array_equal(explanation.color, frame.color[row, col])
    assert "ambient occlusion (ray-traced)" in str(explanation)
    assert "ambient_occlusion" not in explain(scene, int(col), int(row), method=method).data


def test_bad_values_and_methods_without_an_ambient_term_are_refused():
    with pytest.raises(SceneError) as bad:
        render(lone_sphere(), ambient_occlusion="yes")
    assert bad.value.field == "render.ambient_occlusion"
    for method in ("radiosity", "pathtrace"):
        with pytest.raises(SceneError, match="has none") as refused:
            load_scene({"render": {"method": method, "ambient_occlusion": "ray-traced"}})
        assert refused.value.field == "render.ambient_occlusion"
    # the AO view stays available to every method
    assert load_scene({"render": {"method": "pathtrace", "output": "ambient_occlusion"}})


def test_the_command_line_flag(tmp_path):
    path = tmp_path / "contact.toml"
    path.write_text(
        "[image]\nwidth = 24\nheight = 20\n[camera]\neye = [0.0, 2.0, 3.0]\ntarget = [0.0, 0.4, 0.0]\n"
        "[render]\nao_samples = 16\nao_distance = 1.5\n"
        '[[lights]]\ntype = "ambient"\nintensity = 0.3\n'
        '[[lights]]\ntype = "point"\nposition = [2.0, 3.0, 3.0]\nintensity = 0.45\n'
        '[[objects]]\nshape = "sphere"\nradius = 0.5\ntranslate = [0.0, 0.52, 0.0]\n[objects.material]\n'
        '[[objects]]\nshape = "plane"\nsize = 6.0\n[objects.material]\n'
    )
    png, npy = tmp_path / "ao.png", tmp_path / "ao.npy"
    assert (
        main(["render", str(path), "-o", str(png), "--npy", str(npy), "--ambient-occlusion", "ray-traced"])
        == 0
    )
    expected = render(load_scene(path), ambient_occlusion="ray-traced").color
    np.testing.assert_array_equal(np.load(npy), expected)
    assert not np.array_equal(expected, render(load_scene(path)).color)


def test_ao_weighs_the_ambient_pass_of_shadow_volumes_too():
    """With ``shadows = "volume"`` the image is an ambient pass plus one masked pass per light;
    AO still takes exactly its share of the ambient term (the ground is a closed, flat box)."""
    grey = {"color": [0.8, 0.8, 0.8], "ka": 0.1}
    scene = load_scene(
        {
            "objects": [
                {"primitive": "icosphere", "radius": 0.5, "translate": [0, 0.52, 0], "material": grey},
                {"primitive": "cube", "scale": [6, 0.02, 6], "translate": [0, -0.01, 0], "material": grey},
            ],
            "camera": {"eye": [0.0, 2.0, 3.0], "target": [0.0, 0.4, 0.0]},
            "lights": LIGHTS,
            "image": {"width": 32, "height": 24},
            "render": {"ao_samples": 32, "ao_distance": 1.5, "shadows": "volume"},
        }
    )
    ao = ray_traced_ao(scene)
    for shading in ("flat", "gouraud", "phong"):
        off = render(scene, shading=shading).color.astype(float)
        frame = render(scene, shading=shading, ambient_occlusion="ray-traced")
        drawn = frame.face_id >= 0
        assert np.count_nonzero(drawn & (ao < 0.6)) > 5
        expected = off - (1.0 - ao)[..., None] * GREY_AMBIENT
        np.testing.assert_allclose(frame.color[drawn], expected[drawn], atol=1e-6)
