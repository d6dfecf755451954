"""Texture maps in the renderer: where a pixel looks in the texture, what each shading mode does
with a colour map, and a normal map's bent normal by hand."""

import numpy as np
import pytest

from raster_edu import load_scene, render
from raster_edu.core.errors import SceneError
from raster_edu.scene.texture_images import pattern_image, validate_map

SIDE = 32
CHECKER = {
    "pattern": "checker",
    "squares": [4, 4],
    "size": [SIDE, SIDE],
    "colors": [[0.9, 0.6, 0.3], [0.1, 0.2, 0.4]],
}


def facing_square(material, shading="phong", lights=None, **render_keys):
    """A plane of side 2 filling an orthographic view of height 2, SIDE pixels across: pixel
    (row, col) sees exactly the centre of texel (row, col) of a SIDE × SIDE texture."""
    return load_scene(
        {
            "image": {"width": SIDE, "height": SIDE},
            "camera": {
                "eye": [0.0, 0.0, 3.0],
                "target": [0.0, 0.0, 0.0],
                "projection": "orthographic",
                "height": 2.0,
            },
            "mesh": {"primitive": "plane", "size": 2.0, "subdivisions": 2},
            "material": {"color": [1.0, 1.0, 1.0], "ka": 1.0, "kd": 0.0, "ks": 0.0, **material},
            "lights": lights or [{"type": "ambient", "intensity": 1.0}],
            "render": {"shading": shading, "model": "lambert", **render_keys},
        }
    )


@pytest.mark.parametrize("texture_filter", ["nearest", "bilinear", "trilinear"])
def test_a_pixel_on_a_texel_centre_shows_that_texel(texture_filter):
    frame = render(facing_square({"color_map": CHECKER, "texture_filter": texture_filter}))
    # Row 0 of the image is the top of the square, v = 1: the texture image's row 0 too.
    np.testing.assert_allclose(frame.color, pattern_image(validate_map(CHECKER, "m")), atol=1e-6)


@pytest.mark.parametrize("shading", ["flat", "gouraud", "phong"])
def test_every_mode_multiplies_its_lit_colour_by_the_colour_map(shading):
    lights = [{"type": "ambient", "intensity": 0.3}, {"type": "point", "position": [1.0, 1.5, 1.0]}]
    material = {"ka": 0.5, "kd": 0.7}
    plain = render(facing_square(material, shading, lights)).color
    textured = render(facing_square({**material, "color_map": CHECKER}, shading, lights)).color
    texels = pattern_image(validate_map(CHECKER, "m"))
    np.testing.assert_allclose(textured, plain * texels, atol=1e-6)
    assert not np.allclose(plain, plain[0, 0])  # the light varies across the square


def test_a_flat_normal_map_changes_nothing_and_a_tilted_one_tilts_the_normal():
    light = [{"type": "directional", "direction": [0.0, 0.0, -1.0]}]  # straight at the square
    flat_map = {"pattern": "checker", "colors": [[0.5, 0.5, 1.0], [0.5, 0.5, 1.0]]}
    lit = {"ka": 0.0, "kd": 1.0}
    plain = render(facing_square(lit, lights=light)).color
    mapped = render(facing_square({**lit, "normal_map": flat_map}, lights=light)).color
    np.testing.assert_allclose(mapped, plain, atol=1e-12)
    # (0.8, 0.5, 0.9) stores n = (0.6, 0, 0.8): tilted 36.87° towards +u = +x; N·L = 0.8.
    tilted = {"pattern": "checker", "colors": [[0.8, 0.5, 0.9], [0.8, 0.5, 0.9]]}
    frame = render(facing_square({**lit, "normal_map": tilted}, lights=light))
    np.testing.assert_allclose(frame.color, 0.8, atol=1e-6)
    normals = render(facing_square({**lit, "normal_map": tilted}, lights=light, output="normals")).color
    np.testing.assert_allclose(normals[SIDE // 2, SIDE // 2], [0.8, 0.5, 0.9], atol=1e-6)


def test_affine_and_perspective_uvs_agree_only_where_w_is_constant():
    square = facing_square({"color_map": {**CHECKER, "squares": [16, 16]}}, shading="phong")
    assert np.array_equal(render(square).color, render(square, interpolation="affine").color)
    slanted = square.with_values({"camera.projection": "perspective", "camera.eye": [0.0, -2.0, 1.0]})
    assert np.abs(render(slanted).color - render(slanted, interpolation="affine").color).max() > 0.2


def test_a_missing_texture_file_names_the_field(tmp_path):
    data = facing_square({"color_map": "nowhere.png"}).as_dict()
    scene = load_scene(data, base_dir=tmp_path)
    with pytest.raises(SceneError, match=r"^material.color_map: .*nowhere.png' does not exist"):
        render(scene)
    (tmp_path / "garbage.png").write_bytes(b"not an image")
    with pytest.raises(SceneError, match=r"^material.color_map: .* could not be read as an image"):
        render(scene.with_values({"material.color_map": "garbage.png"}))


def test_an_image_file_colour_map_is_decoded_from_srgb(tmp_path):
    from PIL import Image

    Image.fromarray(np.full((4, 4, 3), 128, dtype=np.uint8)).save(tmp_path / "grey.png")
    scene = load_scene(facing_square({"color_map": "grey.png"}).as_dict(), base_dir=tmp_path)
    expected = ((128 / 255 + 0.055) / 1.055) ** 2.4  # about 0.2158
    np.testing.assert_allclose(render(scene).color, expected, atol=1e-6)
    specular = load_scene(facing_square({"specular_map": "grey.png"}).as_dict(), base_dir=tmp_path)
    assert render(specular).color.max() == pytest.approx(1.0)  # ks = 0: a specular map changes nothing


@pytest.mark.parametrize("shading", ["flat", "gouraud", "phong"])
def test_explain_reports_the_texture_and_gives_the_rendered_pixel(shading):
    from raster_edu.teaching.explain import explain

    lights = [{"type": "ambient", "intensity": 0.2}, {"type": "point", "position": [0.5, 1.0, 1.5]}]
    maps = {
        "color_map": {"pattern": "uv-test"},
        "normal_map": {"pattern": "checker", "colors": [[0.7, 0.5, 0.9], [0.3, 0.6, 0.9]]},
        "specular_map": {"pattern": "grid"},
    }
    square = facing_square({**maps, "ka": 0.5, "kd": 0.6, "ks": 0.4}, shading, lights, model="phong")
    scene = square.with_values({"camera.projection": "perspective", "camera.eye": [0.3, -1.5, 1.2]})
    frame = render(scene)
    for x, y in [(5, 20), (16, 16), (27, 9), (12, 30)]:
        assert frame.face_id[y, x] >= 0
        explained = explain(scene, x, y)
        assert explained.data["color"] == frame.color[y, x].tolist()
        assert 0.0 <= explained.data["texture"]["uv"][0] <= 1.0
        assert "color_map_lambda" in explained.data["texture"]


# Each model with a roughness, its widths (the keys a roughness map scales) and a point light
# whose highlight the widths shape.
ROUGH_MATERIALS = {
    "cook-torrance": {"roughness": 0.4},
    "torrance-sparrow": {"roughness": 0.4},
    "gaussian": {"m": 0.4},
    "oren-nayar": {"sigma": 0.8},
    "ward": {"alpha_x": 0.4, "alpha_y": 0.6},
}


@pytest.mark.parametrize("model", sorted(ROUGH_MATERIALS))
def test_a_constant_roughness_map_of_a_half_renders_the_roughness_halved(model):
    lights = [{"type": "ambient", "intensity": 0.1}, {"type": "point", "position": [0.6, 0.4, 1.2]}]
    widths = ROUGH_MATERIALS[model]
    lit = {"ka": 0.2, "kd": 0.6, "ks": 0.8}
    half = {"pattern": "checker", "size": [4, 4], "colors": [[0.5, 0.5, 0.5], [0.5, 0.5, 0.5]]}
    mapped = render(facing_square({**lit, **widths, "roughness_map": half}, lights=lights, model=model))
    halved = {key: value / 2.0 for key, value in widths.items()}
    expected = render(facing_square({**lit, **halved}, lights=lights, model=model))
    np.testing.assert_allclose(mapped.color, expected.color, atol=1e-6)
    unmapped = render(facing_square({**lit, **widths}, lights=lights, model=model))
    assert np.abs(unmapped.color - expected.color).max() > 0.01  # halving the widths shows


def test_a_roughness_map_sharpens_the_highlight_where_it_is_dark():
    light = [{"type": "point", "position": [0.0, 0.0, 2.0]}]  # its highlight at the centre
    rough = {"ka": 0.0, "kd": 0.0, "ks": 1.0, "roughness": 0.5}
    stripes = {"pattern": "checker", "squares": [2, 1], "colors": [[0.2, 0.2, 0.2], [1.0, 1.0, 1.0]]}
    frame = render(facing_square({**rough, "roughness_map": stripes}, lights=light, model="cook-torrance"))
    plain = render(facing_square(rough, lights=light, model="cook-torrance"))
    left, right = frame.color[:, : SIDE // 2], frame.color[:, SIDE // 2 :]
    np.testing.assert_allclose(right, plain.color[:, SIDE // 2 :], atol=1e-6)  # grey 1: unchanged
    centre = SIDE // 2 - 1  # next to the highlight's peak, in the left (grey 0.2) half
    assert left[centre, centre, 0] > plain.color[centre, centre, 0]


@pytest.mark.parametrize("texture_filter", ["nearest", "bilinear"])
@pytest.mark.parametrize("shading", ["flat", "gouraud", "phong"])
def test_textured_shading_matches_the_numpy_twin(shading, texture_filter):
    from raster_edu.checks import reference

    lights = [{"type": "ambient", "intensity": 0.2}, {"type": "point", "position": [0.5, 1.0, 1.5]}]
    maps = {
        "color_map": {"pattern": "uv-test", "size": [16, 16]},
        "normal_map": {"pattern": "uv-test", "squares": [2, 2], "size": [16, 16]},
        "specular_map": {"pattern": "grid", "lines": [2, 2], "size": [16, 16]},
        "texture_filter": texture_filter,
        "texture_wrap": "clamp",
    }
    square = facing_square({**maps, "ka": 0.5, "kd": 0.6, "ks": 0.4}, shading, lights, model="phong")
    scene = square.with_values({"camera.projection": "perspective", "camera.eye": [0.3, -1.5, 1.2]})
    ours, theirs = render(scene), reference.render(scene)
    np.testing.assert_array_equal(ours.face_id, theirs.face_id)
    difference = np.abs(ours.color - theirs.color).max(axis=2)
    if texture_filter == "bilinear":
        assert difference.max() < 1e-5
    else:  # a UV within rounding of a texel edge may pick the neighbour: only a few pixels
        assert np.mean(difference > 1e-5) < 0.01
    plain = reference.render(
        facing_square({"ka": 0.5, "kd": 0.6, "ks": 0.4}, shading, lights, model="phong").with_values(
            {"camera.projection": "perspective", "camera.eye": [0.3, -1.5, 1.2]}
        )
    )
    assert np.abs(plain.color - theirs.color).max() > 0.1  # the twin's maps are seen


def test_the_numpy_twin_refuses_trilinear_maps_naming_the_field():
    from raster_edu.checks import reference

    with pytest.raises(ValueError, match=r"^material.texture_filter: 'trilinear'"):
        reference.render(facing_square({"color_map": CHECKER}))
