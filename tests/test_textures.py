"""Texture lookups against hand-worked texel values, mipmap levels, the level of detail, the
procedural patterns, corner UVs and tangent frames, and the material keys' checks."""

import numpy as np
import pytest

from raster_edu.core.errors import SceneError
from raster_edu.scene import meshes, uvs
from raster_edu.scene.choices import MODELS, ROUGHNESS_KEYS
from raster_edu.scene.materials import validate_material
from raster_edu.scene.schema import DEFAULTS
from raster_edu.scene.texture_images import pattern_image, srgb_to_linear, validate_map
from raster_edu.shade import textures
from raster_edu.shade.textures import BILINEAR, CLAMP, NEAREST, REPEAT, TRILINEAR

# A 2×2 image, row 0 at the top: A B over C D. In UV, C is the bottom-left texel.
A, B, C, D = (1.0, 0.0, 0.0), (0.0, 1.0, 0.0), (0.0, 0.0, 1.0), (1.0, 1.0, 1.0)
TWO_BY_TWO = np.array([[A, B], [C, D]])


def table_of(image):
    return textures.pack_textures([[image, None, None]], [(BILINEAR, REPEAT)])


def test_nearest_picks_the_texel_whose_square_holds_the_point():
    table = table_of(TWO_BY_TWO)
    assert textures.nearest(table, 0, 0.25, 0.25, REPEAT) == C
    assert textures.nearest(table, 0, 0.75, 0.75, REPEAT) == B
    assert textures.nearest(table, 0, 0.1, 0.9, REPEAT) == A
    assert textures.nearest(table, 0, 1.25, 0.25, REPEAT) == C  # one turn on: repeat
    assert textures.nearest(table, 0, -0.25, 0.25, REPEAT) == D  # texel −1 is texel 1
    assert textures.nearest(table, 0, 1.25, 0.25, CLAMP) == D  # past the right edge: the edge
    assert textures.nearest(table, 0, -3.0, -3.0, CLAMP) == C


def test_bilinear_weights_the_four_nearest_texel_centres():
    table = table_of(TWO_BY_TWO)
    assert textures.bilinear(table, 0, 0.25, 0.25, REPEAT) == pytest.approx(C)  # a texel centre
    assert textures.bilinear(table, 0, 0.5, 0.25, REPEAT) == pytest.approx((0.5, 0.5, 1.0))  # (C + D)/2
    # (0.5, 0.5) sits between all four centres: their mean.
    assert textures.bilinear(table, 0, 0.5, 0.5, REPEAT) == pytest.approx((0.5, 0.5, 0.5))
    # x = 0.375·2 − 0.5 = 0.25: 3/4 of C and 1/4 of D.
    assert textures.bilinear(table, 0, 0.375, 0.25, REPEAT) == pytest.approx((0.25, 0.25, 1.0))
    # At u = 0 repeat blends the left column with the right one (texel −1); clamp reads the edge.
    assert textures.bilinear(table, 0, 0.0, 0.25, REPEAT) == pytest.approx((0.5, 0.5, 1.0))
    assert textures.bilinear(table, 0, 0.0, 0.25, CLAMP) == pytest.approx(C)


def test_mip_levels_are_box_filtered_down_to_one_texel():
    image = np.arange(4 * 4 * 3, dtype=float).reshape(4, 4, 3)
    levels = textures.mip_pyramid(image)
    assert [level.shape[:2] for level in levels] == [(4, 4), (2, 2), (1, 1)]
    np.testing.assert_allclose(levels[1][0, 0], image[:2, :2].mean(axis=(0, 1)))
    np.testing.assert_allclose(levels[2][0, 0], image.mean(axis=(0, 1)))
    odd = textures.mip_pyramid(np.arange(3 * 5 * 3, dtype=float).reshape(3, 5, 3))
    assert [level.shape[:2] for level in odd] == [(3, 5), (1, 2), (1, 1)]
    # Level 1's right texel covers columns 2..4 of all three rows: a 3 × 3 block.
    np.testing.assert_allclose(odd[1][0, 1], odd[0][:, 2:].mean(axis=(0, 1)))


def test_level_of_detail_counts_base_texels_per_pixel():
    # 64 texels across, u moving 1/32 per pixel: two texels per pixel, λ = 1.
    assert textures.level_of_detail(64, 64, 1 / 32, 0.0, 0.0, 1 / 128) == pytest.approx(1.0)
    # The longer step wins: (3, 4) texels is 5.
    assert textures.level_of_detail(64, 64, 3 / 64, 4 / 64, 0.0, 1 / 64) == pytest.approx(np.log2(5.0))
    assert textures.level_of_detail(64, 64, 0.0, 0.0, 0.0, 0.0) == -np.inf


def test_trilinear_blends_the_two_levels_around_lambda():
    image = np.random.default_rng(1).random((8, 8, 3))
    table = textures.pack_textures([[image, None, None]], [(TRILINEAR, REPEAT)])
    levels = textures.mip_pyramid(image[::-1])
    u, v = 0.3, 0.6

    def trilinear(rho):  # a pixel step of rho base texels along u
        return np.array(textures.sample(table, 0, TRILINEAR, REPEAT, u, v, rho / 8, 0.0, 0.0, 0.0))

    def level(index):
        return np.array(textures.bilinear(table, index, u, v, REPEAT))

    np.testing.assert_allclose(trilinear(0.5), level(0))  # magnification: the base level
    np.testing.assert_allclose(trilinear(2.0), level(1))  # λ = 1 exactly
    np.testing.assert_allclose(trilinear(2.0**1.25), 0.75 * level(1) + 0.25 * level(2))
    np.testing.assert_allclose(trilinear(1e6), levels[-1][0, 0])  # past the last level: 1 × 1
    assert textures.sample(table, 0, NEAREST, REPEAT, u, v, 1.0, 0, 0, 0) == textures.nearest(
        table, 0, u, v, REPEAT
    )


def test_a_shared_image_is_stored_once():
    table = textures.pack_textures(
        [[TWO_BY_TWO, None, TWO_BY_TWO, None], [TWO_BY_TWO, None, None, TWO_BY_TWO]], [(0, 0), (1, 1)]
    )
    assert len(table.textures) == 1 and table.maps.tolist() == [[0, -1, 0, -1], [0, -1, -1, 0]]
    assert len(table.texels) == 4 + 1


def test_checker_pattern_starts_with_the_first_colour_bottom_left():
    image = pattern_image(validate_map({"pattern": "checker", "squares": [2, 2], "size": [4, 4]}, "m"))
    light, dark = 0.9, 0.1
    assert image.shape == (4, 4, 3)
    assert image[3, 0, 0] == light and image[3, 2, 0] == dark  # bottom row (last row of the image)
    assert image[0, 0, 0] == dark and image[0, 3, 0] == light


def test_srgb_decoding_matches_the_transfer_curve():
    assert srgb_to_linear(np.array([0.0, 1.0]))[1] == pytest.approx(1.0)
    assert srgb_to_linear(np.array([0.5]))[0] == pytest.approx(0.21404, abs=1e-5)
    assert srgb_to_linear(np.array([0.04]))[0] == pytest.approx(0.04 / 12.92)


def test_plane_uvs_and_tangents_follow_x_and_y():
    plane = meshes.plane(2.0, 2)
    positions = plane.vertices[plane.faces][..., :2]
    np.testing.assert_allclose(plane.uvs, positions / 2.0 + 0.5)
    frames = uvs.tangent_frames(plane.vertices, plane.faces, plane.normals, plane.uvs)
    np.testing.assert_allclose(
        frames[..., :3].reshape(-1, 3), np.tile([1.0, 0.0, 0.0], (len(plane.faces) * 3, 1))
    )
    assert np.all(frames[..., 3] == 1.0)


def test_tangent_of_a_hand_worked_triangle_and_its_mirror():
    vertices = np.array([[0.0, 0.0, 0.0], [2.0, 0.0, 0.0], [0.0, 1.0, 0.0]])
    faces = np.array([[0, 1, 2]])
    normals = np.tile([0.0, 0.0, 1.0], (3, 1))
    # u grows along +y, v along +x: T = +y, and N × T = −x points against +v: left-handed.
    uv = np.array([[[0.0, 0.0], [0.0, 0.5], [0.3, 0.0]]])
    frame = uvs.tangent_frames(vertices, faces, normals, uv)
    np.testing.assert_allclose(frame[0, :, :3], np.tile([0.0, 1.0, 0.0], (3, 1)), atol=1e-12)
    assert np.all(frame[0, :, 3] == -1.0)
    # u along +x, v along +y (scaled unevenly): T = +x, right-handed.
    frame = uvs.tangent_frames(vertices, faces, normals, np.array([[[0.0, 0.0], [5.0, 0.0], [0.0, 0.1]]]))
    np.testing.assert_allclose(frame[0, :, :3], np.tile([1.0, 0.0, 0.0], (3, 1)), atol=1e-12)
    assert np.all(frame[0, :, 3] == 1.0)


def test_tangents_are_unit_and_perpendicular_to_the_normal_on_curved_meshes():
    for mesh in (meshes.icosphere(2), meshes.torus_knot(segments=32, sides=8), meshes.cube()):
        frames = uvs.tangent_frames(mesh.vertices, mesh.faces, mesh.normals, mesh.uvs)
        t = frames[..., :3].reshape(-1, 3)
        np.testing.assert_allclose(np.linalg.norm(t, axis=1), 1.0)
        np.testing.assert_allclose(
            np.einsum("ij,ij->i", t, mesh.normals[mesh.faces].reshape(-1, 3)), 0.0, atol=1e-12
        )


def test_sphere_uvs_have_no_face_across_the_seam():
    sphere = meshes.icosphere(3)
    span = sphere.uvs.max(axis=1) - sphere.uvs.min(axis=1)
    assert span.max() < 0.25  # around the poles a face spans more longitude
    away_from_poles = np.abs(sphere.uvs[:, :, 1] - 0.5).max(axis=1) < 0.4
    assert span[away_from_poles].max() < 0.1
    # At +z the longitude is 0.5; at the equator v is 0.5.
    front = np.argmin(np.linalg.norm(sphere.vertices - [0.0, 0.0, 1.0], axis=1))
    corner = np.argwhere(sphere.faces == front)[0]
    np.testing.assert_allclose(sphere.uvs[corner[0], corner[1]], [0.5, 0.5], atol=1e-9)


def test_the_material_names_a_bad_texture_key():
    def material(**keys):
        return validate_material(keys, "phong", DEFAULTS["material"], section="objects[1].material")

    checked = material(color_map={"pattern": "checker"}, texture_filter="nearest", texture_wrap="clamp")
    assert checked["color_map"]["squares"] == [8, 8] and checked["texture_filter"] == "nearest"
    for keys, field in [
        ({"texture_filter": "linear"}, "objects[1].material.texture_filter"),
        ({"texture_wrap": "mirror"}, "objects[1].material.texture_wrap"),
        ({"color_map": {"pattern": "stripes"}}, "objects[1].material.color_map.pattern"),
        (
            {"normal_map": {"pattern": "checker", "squares": [0, 8]}},
            "objects[1].material.normal_map.squares[0]",
        ),
        ({"color_map": {"pattern": "grid", "squares": [2, 2]}}, "objects[1].material.color_map.squares"),
        ({"specular_map": 3}, "objects[1].material.specular_map"),
        ({"roughness_map": {"pattern": "checker"}}, "objects[1].material.roughness_map"),  # phong has none
    ]:
        with pytest.raises(SceneError) as error:
            material(**keys)
        assert str(error.value).startswith(field + ":"), error.value


def test_a_roughness_map_is_checked_like_the_other_maps_and_needs_a_roughness():
    def material(model, **keys):
        return validate_material(keys, model, DEFAULTS["material"], section="objects[1].material")

    for model in ROUGHNESS_KEYS:
        assert material(model, roughness_map={"pattern": "grid"})["roughness_map"]["lines"] == [8, 8]
    for model in set(MODELS) - set(ROUGHNESS_KEYS):
        with pytest.raises(SceneError, match=rf"^objects\[1\]\.material\.roughness_map: .*{model!r} has no"):
            material(model, roughness_map={"pattern": "grid"})
    for value, field in [
        (3, "objects[1].material.roughness_map"),
        ("", "objects[1].material.roughness_map"),
        ({"pattern": "checker", "size": [0, 4]}, "objects[1].material.roughness_map.size[0]"),
    ]:
        with pytest.raises(SceneError) as error:
            material("cook-torrance", roughness_map=value)
        assert str(error.value).startswith(field + ":"), error.value
