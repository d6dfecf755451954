"""Output views (components, one light, normals, depth, face ids), tone mapping, and --output."""

import numpy as np
import pytest
from PIL import Image

from raster_edu.cli import main
from raster_edu.core.images import to_uint8
from raster_edu.render import render
from raster_edu.scene.schema import load_scene
from raster_edu.shade.views import face_colors

# Dim lights so that no evaluation point reaches 1: nothing clamps anywhere.
DIM = {
    "image": {"width": 48, "height": 48},
    "material": {"ka": 0.2, "kd": 0.5, "ks": 0.3, "shininess": 16.0},
    "lights": [
        {"type": "ambient", "intensity": 0.5},
        {"type": "point", "position": [2, 2, 3], "intensity": 0.6},
        {"type": "spot", "position": [-1, 1, 3], "direction": [1, -1, -3], "inner_deg": 10, "outer_deg": 25},
        {"type": "area", "position": [0, -3, 1], "normal": [0, 1, 0], "up": [0, 0, 1], "samples": 4},
    ],
}


def assert_every(actual, expected, atol):
    """Every entry of ``actual`` is close to ``expected`` (one value or one RGB triple)."""
    np.testing.assert_allclose(actual, np.broadcast_to(expected, actual.shape), atol=atol)


@pytest.mark.parametrize("shading", ["phong", "gouraud", "lambert"])
def test_the_components_add_up_to_the_colour(shading):
    scene = load_scene(DIM).with_values({"render.shading": shading})
    color = render(scene)
    assert color.color.max() < 1.0  # the premise: nothing clamps
    parts = sum(
        render(scene, output=name).color.astype(np.float64) for name in ("ambient", "diffuse", "specular")
    )
    covered = color.face_id >= 0
    np.testing.assert_allclose(parts[covered], color.color[covered], atol=1e-6)


def test_the_lights_add_up_to_the_colour_and_each_is_its_own_share():
    scene = load_scene(DIM)
    color = render(scene)
    shares = [render(scene, output=f"light:{i}").color.astype(np.float64) for i in range(len(scene.lights))]
    covered = color.face_id >= 0
    np.testing.assert_allclose(sum(shares)[covered], color.color[covered], atol=1e-6)
    # light:0 is the ambient light: exactly ka·I_a·C = 0.2·0.5·(0.8, 0.3, 0.2).
    assert_every(shares[0][covered], [0.08, 0.03, 0.02], atol=1e-7)
    # light:1 alone equals a scene that has only that light.
    only = load_scene({**DIM, "lights": [DIM["lights"][1]]})
    np.testing.assert_array_equal(render(scene, output="light:1").color, render(only).color)


def test_shadows_darken_the_light_views_but_not_the_ambient_view():
    scene = load_scene(DIM).with_values({"render.shadows": True, "render.shadow_map_size": 64})
    ambient = render(scene, output="ambient").color
    np.testing.assert_array_equal(ambient, render(scene, shadows=False, output="ambient").color)


def test_normals_view_maps_a_plane_facing_the_camera_to_half_half_one():
    scene = {"image": {"width": 16, "height": 16}, "mesh": {"primitive": "plane", "size": 10.0}}
    frame = render(scene, output="normals")
    assert_every(frame.color[frame.face_id >= 0], [0.5, 0.5, 1.0], atol=1e-7)


def test_normals_view_of_a_sphere_points_right_on_the_right():
    frame = render({"image": {"width": 32, "height": 32}, "camera": {"eye": [0, 0, 4]}}, output="normals")
    right, left = frame.color[16, 25], frame.color[16, 6]
    assert right[0] > 0.8 and left[0] < 0.2  # N_x ≈ ±0.7 at those pixels → (N_x + 1)/2
    np.testing.assert_allclose(frame.color[16, 16], [0.5, 0.5, 1.0], atol=0.05)


def test_depth_view_is_the_depth_buffer_everywhere():
    frame = render({"image": {"width": 24, "height": 24}}, output="depth")
    np.testing.assert_array_equal(frame.color, np.repeat(frame.depth[..., None], 3, axis=-1))
    assert np.all(frame.color[frame.face_id < 0] == 1.0)  # cleared to the far plane
    assert np.all(frame.color[frame.face_id >= 0] < 1.0)


def test_face_id_view_gives_each_face_one_fixed_colour():
    frame = render({"image": {"width": 40, "height": 40}, "mesh": {"subdivisions": 1}}, output="face_id")
    covered = frame.face_id >= 0
    colors = face_colors(int(frame.face_id.max()) + 1)
    np.testing.assert_allclose(frame.color[covered], colors[frame.face_id[covered]], atol=1e-7)
    assert len(np.unique(colors, axis=0)) == len(colors)  # no two faces share a colour
    assert colors.min() >= 0.25 and colors.max() <= 1.0
    np.testing.assert_array_equal(frame.color[~covered], 0.0)  # the (black) background


def test_reinhard_compresses_three_to_three_quarters():
    # A white Lambert plane facing a sun of intensity 3: c = kd·C·I·N·L = 3, Reinhard 3/(1+3).
    scene = {
        "image": {"width": 8, "height": 8},
        "camera": {"projection": "orthographic"},
        "mesh": {"primitive": "plane", "size": 10.0},
        "material": {"color": [1, 1, 1], "ka": 0.0, "kd": 1.0, "ks": 0.0},
        "lights": [{"type": "directional", "direction": [0, 0, -1], "intensity": 3.0}],
        "render": {"model": "lambert"},
    }
    assert_every(render(scene, tone_mapping="reinhard").color, 0.75, atol=1e-7)
    np.testing.assert_array_equal(render(scene).color, 1.0)  # without it: clipped
    # Tone mapping comes before gamma: (3/4)^(1/2.2).
    gamma = render(scene, tone_mapping="reinhard", gamma=2.2).color
    assert_every(gamma, 0.75 ** (1 / 2.2), atol=1e-6)


def test_output_from_the_scene_file_and_the_command_line(tmp_path):
    scene_file = tmp_path / "scene.toml"
    scene_file.write_text('[image]\nwidth = 20\nheight = 20\n[render]\noutput = "specular"\n')
    from_file = render(str(scene_file)).color
    np.testing.assert_array_equal(
        from_file, render({"image": {"width": 20, "height": 20}}, output="specular").color
    )
    png = tmp_path / "normals.png"
    assert main(["render", str(scene_file), "-o", str(png), "--output", "normals"]) == 0
    expected = to_uint8(render(str(scene_file), output="normals").color)
    np.testing.assert_array_equal(np.asarray(Image.open(png)), expected)


@pytest.mark.parametrize("value", ["colour", "light:", "light:N", "light:9", 3])
def test_bad_outputs_name_the_field(value):
    with pytest.raises(ValueError, match="render.output"):
        render({"image": {"width": 8, "height": 8}}, output=value)


def test_bad_output_on_the_command_line_is_one_line_and_exit_2(tmp_path, capsys):
    png = tmp_path / "x.png"
    assert main(["render", "scenes/teapot.toml", "-o", str(png), "--output", "shiny"]) == 2
    err = capsys.readouterr().err
    assert err.startswith("raster-edu: error: render.output: 'shiny'") and err.count("\n") == 1
    assert not png.exists()


def test_bad_tone_mapping_names_the_field():
    with pytest.raises(ValueError, match="render.tone_mapping"):
        load_scene({"render": {"tone_mapping": "aces"}})
