"""Explain a pixel: the explanation reports exactly what the renderer drew."""

import json

import numpy as np
import pytest

from raster_edu import render
from raster_edu.cli import main
from raster_edu.explain import coverage, explain
from raster_edu.render import transform_mesh
from raster_edu.scene import load_scene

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
    blend = sum(w * np.array(p["clamped"]) for w, p in zip(data["barycentric_used"], data["points"]))
    np.testing.assert_allclose(data["color"], blend, rtol=1e-6)
    assert [p["at"] for p in data["points"]] == [f"vertex {i}" for i in data["corners"]]


def test_pixel_outside_the_image_names_the_field():
    with pytest.raises(ValueError, match="pixel x"):
        explain(SPHERE, 48, 0)
    with pytest.raises(ValueError, match="pixel y"):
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
    assert "pixel x" in capsys.readouterr().err
