"""render(): hand-worked pixels, the three shading modes against the numpy reference,
background and gamma, and bit-identical output for any thread count."""

import hashlib
import os
import subprocess
import sys

import numpy as np
import pytest

from raster_edu import load_scene, render
from raster_edu.checks import reference


def lit_plane(light, shading="phong", **material):
    """A square facing +z filling the view of an orthographic camera."""
    return load_scene(
        {
            "image": {"width": 32, "height": 24},
            "camera": {"eye": [0, 0, 2], "projection": "orthographic", "height": 1.0},
            "mesh": {"primitive": "plane", "size": 4.0, "subdivisions": 2},
            "material": {"color": [0.5, 0.5, 0.5], "ka": 0.0, "kd": 1.0, "ks": 0.0, **material},
            "lights": [light],
            "render": {"shading": shading},
        }
    )


@pytest.mark.parametrize("shading", ["lambert", "gouraud", "phong"])
def test_head_on_and_45_degree_directional_light(shading):
    head_on = render(lit_plane({"type": "directional", "direction": [0, 0, -1]}, shading))
    np.testing.assert_allclose(head_on.color, 0.5, atol=1e-6)
    tilted = render(lit_plane({"type": "directional", "direction": [0, -1, -1]}, shading))
    np.testing.assert_allclose(tilted.color, 0.5 / np.sqrt(2), atol=1e-6)  # cos 45° = 1/√2


def test_ambient_only():
    frame = render(lit_plane({"type": "ambient", "intensity": 0.5}, ka=0.4))
    np.testing.assert_allclose(frame.color, 0.4 * 0.5 * 0.5, atol=1e-6)


def test_point_light_attenuation_at_the_centre_pixel():
    # Light 2 units in front of the plane's centre; the centre pixels are ~2 away, N·L ≈ 1.
    light = {"type": "point", "position": [0, 0, 2], "attenuation": [1.0, 0.5, 0.25]}
    frame = render(lit_plane(light, color=[1, 1, 1]))
    expected = 1 / (1 + 0.5 * 2 + 0.25 * 4)
    centre = frame.color[11:13, 15:17]
    np.testing.assert_allclose(centre, expected, atol=2e-3)


def test_highlight_is_where_the_mirror_direction_meets_the_eye():
    light = {"type": "point", "position": [0, 0, 2]}
    scene = lit_plane(light, ks=1.0, kd=0.0, shininess=50.0)
    frame = render(
        scene.with_values({"camera.projection": "perspective", "camera.fov_y": 40.0}), model="phong"
    )
    peak = np.unravel_index(np.argmax(frame.color[..., 0]), frame.color.shape[:2])
    assert abs(peak[0] - 11.5) <= 1 and abs(peak[1] - 15.5) <= 1


@pytest.mark.parametrize("shading", ["lambert", "gouraud", "phong"])
@pytest.mark.parametrize("model", ["lambert", "phong", "blinn-phong"])
def test_shading_modes_match_the_numpy_reference(shading, model):
    scene = load_scene(
        {
            "image": {"width": 72, "height": 56, "background": [0.2, 0.1, 0.0]},
            "camera": {"eye": [1.5, 1.0, 3.0]},
            "mesh": {
                "primitive": "teapot",
                "subdivisions": 4,
                "rotate_deg": [0, 30, 0],
                "scale": [1.2, 1.0, 1.0],
            },
            "lights": [
                {"type": "ambient", "intensity": 0.5},
                {"type": "point", "position": [2, 3, 2], "attenuation": [1, 0.1, 0.02]},
                {"type": "directional", "direction": [-1, -0.5, -0.2], "color": [0.3, 0.4, 1.0]},
            ],
            "render": {"shading": shading, "model": model},
        }
    )
    ours, theirs = render(scene), reference.render(scene)
    np.testing.assert_array_equal(ours.face_id, theirs.face_id)
    np.testing.assert_allclose(ours.color, theirs.color, atol=1e-6)
    np.testing.assert_allclose(ours.depth, theirs.depth, atol=1e-7)


def test_frame_layout_background_and_row_zero_on_top():
    # A triangle in the upper half of the view: it must land in the first rows of the image.
    scene = load_scene(
        {
            "image": {"width": 20, "height": 20, "background": [0.0, 0.0, 1.0]},
            "camera": {"projection": "orthographic", "height": 2.0, "eye": [0, 0, 1]},
            "mesh": {"vertices": [[-0.5, 0.2, 0], [0.5, 0.2, 0], [0, 0.9, 0]]},
            "lights": [{"type": "ambient"}],
            "material": {"ka": 1.0, "color": [1, 0, 0]},
        }
    )
    frame = render(scene)
    assert frame.color.shape == (20, 20, 3) and frame.color.dtype == np.float32
    assert frame.face_id.dtype == np.int32 and frame.depth.shape == (20, 20)
    covered_rows = np.flatnonzero((frame.face_id >= 0).any(axis=1))
    assert covered_rows.min() >= 1 and covered_rows.max() <= 8
    np.testing.assert_array_equal(
        frame.color[frame.face_id < 0], [[0, 0, 1]] * int((frame.face_id < 0).sum())
    )
    np.testing.assert_array_equal(frame.color[frame.face_id >= 0][:, 0], 1.0)
    assert np.all(frame.depth[frame.face_id < 0] == 1.0)


@pytest.mark.parametrize(
    "gamma, expected", [(2.2, 0.25 ** (1 / 2.2)), ("srgb", 1.055 * 0.25 ** (1 / 2.4) - 0.055)]
)
def test_gamma(gamma, expected):
    frame = render(lit_plane({"type": "directional", "direction": [0, 0, -1]}, color=[0.25] * 3), gamma=gamma)
    np.testing.assert_allclose(frame.color, expected, atol=1e-6)


def test_overrides_are_validated():
    with pytest.raises(ValueError, match="unknown override 'shadnig'"):
        render(load_scene({}), shadnig="phong")
    with pytest.raises(ValueError, match=r"render\.shading"):
        render(load_scene({}), shading="toon")


def test_camera_inside_the_view_of_a_big_floor_clips_at_the_near_plane():
    scene = load_scene(
        {
            "image": {"width": 48, "height": 32},
            "camera": {"eye": [0, 0.5, 0], "target": [0, 0.3, -1], "near": 0.2},
            "mesh": {"primitive": "plane", "size": 200, "subdivisions": 1, "rotate_deg": [-90, 0, 0]},
        }
    )
    ours, theirs = render(scene), reference.render(scene)
    covered = ours.face_id >= 0
    assert covered[-1].all() and not covered[0].any()  # floor below the horizon, sky above
    np.testing.assert_array_equal(ours.face_id, theirs.face_id)
    np.testing.assert_allclose(ours.color, theirs.color, atol=1e-6)


SCRIPT = """
import hashlib, sys
import raster_edu
scene = raster_edu.load_scene({"image": {"width": 96, "height": 80}, "mesh": {"primitive": "teapot"},
                               "camera": {"eye": [1, 1.5, 3]}})
for shading in ("lambert", "gouraud", "phong"):
    for rasterizer in ("barycentric", "scanline"):
        frame = raster_edu.render(scene, shading=shading, rasterizer=rasterizer)
        digest = hashlib.sha256(frame.color.tobytes() + frame.depth.tobytes() + frame.face_id.tobytes())
        print(digest.hexdigest())
"""


def test_bit_identical_for_one_and_two_threads():
    digests = []
    for threads in ("1", "2"):
        env = {**os.environ, "NUMBA_NUM_THREADS": threads}
        result = subprocess.run(
            [sys.executable, "-c", SCRIPT], env=env, capture_output=True, text=True, check=True
        )
        digests.append(result.stdout.split())
    assert len(digests[0]) == 6
    assert digests[0] == digests[1]
    assert digests[0][0::2] == digests[0][1::2]  # scanline and barycentric images are identical too
    # and repeated runs in one process agree
    scene = load_scene({"image": {"width": 40, "height": 30}})
    first, second = render(scene), render(scene)
    assert hashlib.sha256(first.color.tobytes()).digest() == hashlib.sha256(second.color.tobytes()).digest()
