"""Explain a pixel: the explanation reports exactly what the renderer drew."""

import json

import numpy as np
import pytest

from raster_edu import render
from raster_edu.cli import main
from raster_edu.render import transform_mesh
from raster_edu.scene.schema import load_scene
from raster_edu.teaching.explain import coverage, explain

SPHERE = {"image": {"width": 48, "height": 40}}
TEAPOT_TWO_LIGHTS = {
    "image": {"width": 56, "height": 44, "background": [0.1, 0.2, 0.3]},
    "camera": {"eye": [0.0, 1.6, 4.2]},
    "mesh": {"primitive": "teapot", "subdivisions": 3},
    "lights": [
        {"type": "ambient", "intensity": 0.5},
        {"type": "point", "position": [3.0, 4.0, 5.0], "attenuation": [1.0, 0.1, 0.01]},
        {"type": "directional", "direction": [1.0, -0.5, -1.0], "color": [0.3, 0.6, 1.0]},
    ],
    "render": {"model": "phong", "gamma": "srgb"},
}
# Orthographic view straight down −z at a square facing +z, lit head-on: every vector is (0, 0, 1).
HEAD_ON = {
    "image": {"width": 8, "height": 8},
    "camera": {"projection": "orthographic", "height": 2.0},
    "mesh": {"primitive": "plane"},
    "material": {"color": [0.5, 0.2, 0.1], "ka": 0.1, "kd": 0.5, "ks": 0.2, "shininess": 7.0},
    "lights": [{"type": "ambient"}, {"type": "directional", "direction": [0.0, 0.0, -1.0]}],
}


@pytest.mark.parametrize("shading", ["lambert", "gouraud", "phong"])
@pytest.mark.parametrize("scene", [SPHERE, TEAPOT_TWO_LIGHTS], ids=["sphere", "teapot"])
def test_explained_color_is_the_rendered_pixel(scene, shading):
    frame = render(scene, shading=shading)
    height, width = frame.face_id.shape
    rng = np.random.default_rng(5)
    covered = np.argwhere(frame.face_id >= 0)
    picks = covered[rng.choice(len(covered), 6, replace=False)].tolist() + [[0, 0], [height - 1, width - 1]]
    for row, col in picks:
        explanation = explain(scene, col, row, shading=shading)
        assert np.array_equal(explanation.color, frame.color[row, col]), (row, col)
        assert explanation.data["face"] == (frame.face_id[row, col] if frame.face_id[row, col] >= 0 else None)


def test_head_on_numbers_by_hand():
    data = explain(HEAD_ON, 3, 5, shading="phong").data
    point = data["points"][0]
    light = point["lights"][0]
    for key in ("L", "R", "H"):
        np.testing.assert_allclose(light[key], [0, 0, 1], atol=1e-12)
    np.testing.assert_allclose(point["V"], [0, 0, 1], atol=1e-12)
    assert light["N.L"] == pytest.approx(1.0) and light["N.H"] == pytest.approx(1.0)
    # ka·C + kd·C·1 + ks·S·1^7 with C = (0.5, 0.2, 0.1), S = 1.
    np.testing.assert_allclose(point["ambient_term"], [0.05, 0.02, 0.01])
    np.testing.assert_allclose(light["diffuse_term"], [0.25, 0.10, 0.05])
    np.testing.assert_allclose(light["specular_term"], [0.2, 0.2, 0.2])
    np.testing.assert_allclose(data["color"], [0.5, 0.32, 0.26], rtol=1e-6)


def test_shared_edge_is_claimed_by_exactly_one_face():
    # The square's diagonal runs through the centres of pixels (i, 7 − i) (row 0 = top).
    scene = load_scene(HEAD_ON)
    geometry = transform_mesh(scene)
    col, row = 2, 5
    verdicts = [coverage(geometry, face, col, row, scene) for face in (0, 1)]
    on_edge = [next(e for e in v["edges"] if e["value"] == 0) for v in verdicts]
    assert sorted(e["top_or_left"] for e in on_edge) == [False, True]
    assert [v["inside"] for v in verdicts].count(True) == 1
    drawn = explain(scene, col, row).data["face"]
    assert verdicts[drawn]["inside"] and on_edge[drawn]["top_or_left"]


@pytest.mark.parametrize("interpolation", ["perspective", "affine"])
def test_barycentrics_used_are_the_ones_named(interpolation):
    scene = {**TEAPOT_TWO_LIGHTS, "render": {"interpolation": interpolation}}
    frame = render(scene)
    row, col = np.argwhere(frame.face_id >= 0)[len(np.argwhere(frame.face_id >= 0)) // 2]
    data = explain(scene, col, row).data
    cov = data["coverage"]
    assert sum(cov["barycentric_affine"]) == pytest.approx(1.0)
    assert sum(cov["barycentric_perspective"]) == pytest.approx(1.0)
    np.testing.assert_allclose(data["barycentric_used"], cov[f"barycentric_{interpolation}"], atol=1e-12)
    # Perspective makes the two differ on a surface slanted away from the camera.
    assert not np.allclose(cov["barycentric_affine"], cov["barycentric_perspective"], atol=1e-6)


def test_gouraud_blends_the_vertex_colours():
    data = explain(SPHERE, 24, 14, shading="gouraud").data
    blend = sum(w * np.array(p["shaded"]) for w, p in zip(data["barycentric_used"], data["points"]))
    np.testing.assert_allclose(data["color"], blend, rtol=1e-6)
    assert [p["at"] for p in data["points"]] == [f"vertex {i}" for i in data["corners"]]


def test_pixel_outside_the_image_names_the_field():
    with pytest.raises(ValueError, match="pixel.x"):
        explain(SPHERE, 48, 0)
    with pytest.raises(ValueError, match="pixel.y"):
        explain(SPHERE, 0, -1)


def test_cli_json_and_text(tmp_path, capsys):
    path = tmp_path / "scene.toml"
    path.write_text('[image]\nwidth = 32\nheight = 32\n[render]\nshading = "gouraud"\n')
    assert main(["explain", str(path), "--pixel", "16", "12", "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    frame = render(str(path))
    assert np.array_equal(np.float32(data["color"]), frame.color[12, 16])
    assert main(["explain", str(path), "--pixel", "0", "0"]) == 0
    assert "no triangle covers this pixel" in capsys.readouterr().out
    assert main(["explain", str(path), "--pixel", "99", "0"]) == 2
    assert "pixel.x" in capsys.readouterr().err


# A bright Cook-Torrance highlight (values above 1) and a spot light: Reinhard has work to do.
BRIGHT_SPOT = {
    "image": {"width": 40, "height": 40},
    "material": {"ks": 1.0, "kd": 0.9, "roughness": 0.15},
    "lights": [
        {"type": "ambient", "intensity": 0.2},
        {
            "type": "spot",
            "position": [1.0, 1.0, 3.0],
            "direction": [-1.0, -1.0, -3.0],
            "intensity": 6.0,
            "inner_deg": 8.0,
            "outer_deg": 14.0,
        },
    ],
    "render": {"model": "cook-torrance", "tone_mapping": "reinhard", "gamma": 2.2},
}


@pytest.mark.parametrize("shading", ["lambert", "gouraud", "phong"])
def test_tone_mapped_color_is_the_rendered_pixel(shading):
    frame = render(BRIGHT_SPOT, shading=shading)
    radiance = render(BRIGHT_SPOT, shading=shading, tone_mapping="none", gamma=1.0)
    covered = np.argwhere(frame.face_id >= 0)
    brightest = np.unravel_index(np.argmax(radiance.color.sum(axis=2)), frame.face_id.shape)
    for row, col in [brightest, *covered[:: len(covered) // 5]]:
        data = explain(BRIGHT_SPOT, col, row, shading=shading).data
        assert np.array_equal(np.float32(data["color"]), frame.color[row, col]), (row, col)
    # Reinhard by hand at one point: the kernel value c goes to (c / (1 + c))^(1/2.2).
    data = explain(BRIGHT_SPOT, brightest[1], brightest[0], shading="phong").data
    c = np.asarray(data["points"][0]["shaded"])
    assert c.max() > 1.0  # above 1: without tone mapping this pixel would clip
    np.testing.assert_allclose(data["color"], (c / (1 + c)) ** (1 / 2.2), rtol=1e-6)
    assert "Reinhard" in data["framebuffer"]


@pytest.mark.parametrize("output", ["diffuse", "specular", "light:1", "normals", "depth", "face_id"])
def test_explained_output_views_are_the_rendered_pixel(output):
    frame = render(BRIGHT_SPOT, output=output)
    for row, col in [(20, 20), (12, 25), (0, 0)]:
        assert np.array_equal(explain(BRIGHT_SPOT, col, row, output=output).color, frame.color[row, col])


def test_spot_factor_is_reported_with_its_angle():
    data = explain(BRIGHT_SPOT, 20, 20, tone_mapping="none").data
    spot = data["points"][0]["lights"][0]
    # The smoothstep of cos θ between the cone cosines, worked here from the reported angle.
    cos_inner, cos_outer = np.cos(np.radians([8.0, 14.0]))
    t = np.clip((np.cos(np.radians(spot["angle_from_axis_deg"])) - cos_outer) / (cos_inner - cos_outer), 0, 1)
    assert spot["spot"] == pytest.approx(t * t * (3 - 2 * t), abs=1e-9)
    assert (spot["inner_deg"], spot["outer_deg"]) == (8.0, 14.0)
    assert "deg off the axis" in str(explain(BRIGHT_SPOT, 20, 20))


AREA_OVER_FLOOR = {
    "image": {"width": 32, "height": 32},
    "camera": {"projection": "orthographic", "height": 2.0},
    "mesh": {"primitive": "plane", "size": 2.0},
    "material": {"ks": 0.0},
    "lights": [
        {
            "type": "area",
            "position": [0.0, 0.0, 1.0],
            "normal": [0.0, 0.0, -1.0],
            "size": [0.5, 0.5],
            "samples": 4,
            "intensity": 2.0,
        },
    ],
    "render": {"shadows": True, "shadow_map_size": 64},
}


def test_area_light_samples_are_reported_one_by_one():
    frame = render(AREA_OVER_FLOOR)
    explanation = explain(AREA_OVER_FLOOR, 16, 16)
    assert np.array_equal(explanation.color, frame.color[16, 16])
    samples = explanation.data["points"][0]["lights"]
    assert [s["sample"] for s in samples] == [0, 1, 2, 3] and all(s["samples"] == 4 for s in samples)
    # Each sample carries a quarter of the panel; its emission cosine is its spot factor, and the
    # four diffuse terms add up to the point's diffuse sum.
    for s in samples:
        np.testing.assert_allclose(s["radiance"], [0.5, 0.5, 0.5])
        assert s["spot"] == pytest.approx(s["emission_cos"]) and 0.9 < s["emission_cos"] < 1.0
        assert s["shadow"] == 1.0 and s["shadow_test"].startswith("lit")
    np.testing.assert_allclose(
        sum(np.array(s["diffuse_term"]) for s in samples), explanation.data["points"][0]["diffuse_sum"]
    )
    assert "sample 4/4" in str(explanation)


def test_shadow_test_per_light_in_and_out_of_shadow():
    # A small square lid 0.5 above the floor under the panel: the floor below it is in shadow.
    scene = {
        **AREA_OVER_FLOOR,
        "mesh": {
            "vertices": [
                [-1, -1, 0],
                [1, -1, 0],
                [1, 1, 0],
                [-1, 1, 0],
                [-0.2, -0.2, 0.5],
                [0.2, -0.2, 0.5],
                [0.2, 0.2, 0.5],
                [-0.2, 0.2, 0.5],
            ],
            "faces": [[0, 1, 2], [0, 2, 3], [4, 5, 6], [4, 6, 7]],
        },
        "lights": [
            {"type": "ambient", "intensity": 0.1},
            {"type": "directional", "direction": [0.0, 0.0, -1.0]},
        ],
    }
    frame = render(scene)
    lid = explain(scene, 16, 16).data  # the lid itself, lit
    floor = explain(scene, 2, 2).data  # the floor far from the lid, lit
    assert lid["face"] >= 2 and floor["face"] < 2
    for data in (lid, floor):
        sun = data["points"][0]["lights"][0]
        assert sun["shadow"] == 1.0 and sun["shadow_test"].startswith("lit")
    off = explain(scene, 16, 16, shadows=False).data["points"][0]["lights"][0]
    assert off["shadow_test"].startswith("no shadow map")
    # The camera's near plane (z = 0.4) cuts the lid out of the image but not out of the sun's
    # shadow map, so the pixel at the centre now shows the floor under the lid's shadow.
    hidden = {**scene, "camera": {"projection": "orthographic", "height": 2.0, "eye": [0, 0, 3], "near": 2.6}}
    shadowed = explain(hidden, 16, 16).data
    assert shadowed["face"] < 2  # the near plane at z = 0.4 cut the lid away
    sun = shadowed["points"][0]["lights"][0]
    assert sun["shadow"] == 0.0 and sun["shadow_test"].startswith("in shadow")
    assert np.array_equal(explain(hidden, 16, 16).color, render(hidden).color[16, 16])
    assert frame.face_id[16, 16] >= 2
