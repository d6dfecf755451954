"""Bad input at every public entry point is a ValueError naming the field, the value and what was
expected: scene dicts and TOML files, mesh arrays and files, keyword overrides, the rasterizer,
the image writers and the command line (one line on stderr, exit code 2, no file written)."""

import os
import subprocess
import sys

import numpy as np
import pytest

from raster_edu import SceneError, load_mesh, load_scene, make_mesh, render
from raster_edu.cli import main
from raster_edu.core.images import save_image, save_npy
from raster_edu.raster.rasterize import rasterize
from raster_edu.scene.meshes import plane, torus_knot, uv_sphere
from raster_edu.scene.validation import (
    MAX_FACES,
    MAX_PIXELS,
    as_bool,
    as_choice,
    as_direction,
    as_int,
    as_number,
    as_vector,
    check_image_size,
    check_keys,
    check_mesh_size,
)

NAN, INF = float("nan"), float("inf")
TINY = {"image": {"width": 8, "height": 8}}


def scene_with(section, key, value):
    if section == "lights":
        return {**TINY, "lights": [{"type": "point", "position": [1, 1, 1], key: value}]}
    return {**TINY, section: {key: value}}


# --------------------------------------------------------------------------------------------
# The building blocks


def test_helpers_name_the_field_the_value_and_the_expectation():
    with pytest.raises(ValueError, match=r"^f: '1' is not a number$"):
        as_number("1", "f")
    with pytest.raises(ValueError, match=r"^f: True is not a number$"):
        as_number(True, "f")
    with pytest.raises(ValueError, match=r"^f: nan must be finite$"):
        as_number(NAN, "f")
    with pytest.raises(ValueError, match=r"^f: -0\.5 must be >= 0$"):
        as_number(-0.5, "f", minimum=0.0)
    with pytest.raises(ValueError, match=r"^f: 0\.0 must be > 0$"):
        as_number(0.0, "f", minimum=0.0, exclusive_minimum=True)
    with pytest.raises(ValueError, match=r"^f: 2000000000000\.0 must be <= 1e\+12$"):
        as_number(2e12, "f")  # every scene number has a stated bound
    with pytest.raises(ValueError, match=r"^f: -2000000000000\.0 must be >= -1e\+12$"):
        as_number(-2e12, "f")
    assert as_number(np.float32(0.5), "f") == 0.5 and as_number(3, "f") == 3.0
    with pytest.raises(ValueError, match=r"^n: 2\.0 is not a whole number$"):
        as_int(2.0, "n", 0, 5)
    with pytest.raises(ValueError, match=r"^n: False is not a whole number$"):
        as_int(False, "n", 0, 5)
    with pytest.raises(ValueError, match=r"^n: 6 must be between 0 and 5$"):
        as_int(6, "n", 0, 5)
    assert as_int(np.int64(5), "n", 0, 5) == 5
    with pytest.raises(ValueError, match=r"^b: 1 must be true or false$"):
        as_bool(1, "b")
    with pytest.raises(ValueError, match=r"^b: 'true' must be true or false$"):
        as_bool("true", "b")
    with pytest.raises(
        ValueError, match=r"^c: 'gouruad' is not one of phong, gouraud \(did you mean 'gouraud'\?\)$"
    ):
        as_choice("gouruad", ["phong", "gouraud"], "c")
    with pytest.raises(ValueError, match=r"^c: 3 is not one of phong, gouraud$"):
        as_choice(3, ["phong", "gouraud"], "c")
    with pytest.raises(
        ValueError, match=r"^s\.colr: unknown key \(did you mean 'color'\?\); allowed keys: color, ka$"
    ):
        check_keys({"colr": 1}, ["color", "ka"], "s")
    with pytest.raises(ValueError, match=r"^s: expected a table of keys, got list$"):
        check_keys([1, 2], ["color"], "s")


@pytest.mark.parametrize(
    "value, message",
    [
        ([1, 2], r"must be a list of 3 numbers"),
        ([[1, 2, 3]], r"must be a list of 3 numbers"),
        ("abc", r"is not a list of 3 numbers"),
        ([1, "2", 3], r"is not a list of 3 numbers"),
        ([True, 0, 0], r"is not a list of 3 numbers"),
        ({"x": 1}, r"is not a list of 3 numbers"),
        ([1, NAN, 3], r"must be finite"),
        ([1, 2, -INF], r"must be finite"),
        ([1, 2, 1e13], r"within ±1e\+12"),
        (None, r"must be a list of 3 numbers"),
    ],
)
def test_as_vector_rejects(value, message):
    with pytest.raises(ValueError, match=r"^v: .*" + message):
        as_vector(value, 3, "v")


def test_as_direction_needs_a_length_that_normalises():
    np.testing.assert_array_equal(as_direction([0, 0, -2], "d"), [0, 0, -2])
    for value in ([0, 0, 0], [1e-200, 0, 0]):
        with pytest.raises(ValueError, match=r"^d: must not be the zero vector \(\[.*\] has no direction\)$"):
            as_direction(value, "d")


def test_image_size_and_mesh_size_limits_are_stated():
    assert check_image_size(4096, 4096) == (4096, 4096)
    assert check_image_size(8192, 2048) == (8192, 2048)  # the side limit and the pixel budget
    with pytest.raises(ValueError, match=r"^image: 8192x8192 is 67,108,864 pixels; at most 16,777,216"):
        check_image_size(8192, 8192)
    with pytest.raises(ValueError, match=r"^image\.height: 8193 must be between 1 and 8192$"):
        check_image_size(16, 8193)
    assert MAX_PIXELS == 4096 * 4096
    with pytest.raises(ValueError, match=r"^mesh: 8,000,001 triangles; at most 8,000,000"):
        check_mesh_size(3, MAX_FACES + 1)


# --------------------------------------------------------------------------------------------
# Scene dicts: every section, every kind of mistake

NUMBER_FIELDS = [
    ("camera", "fov_y"),
    ("camera", "near"),
    ("camera", "far"),
    ("camera", "height"),
    ("material", "ka"),
    ("material", "kd"),
    ("material", "ks"),
    ("material", "shininess"),
    ("lights", "intensity"),
    ("render", "gamma"),
    ("mesh", "scale"),
]
VECTOR_FIELDS = [
    ("image", "background"),
    ("camera", "eye"),
    ("camera", "target"),
    ("camera", "up"),
    ("mesh", "translate"),
    ("mesh", "rotate_deg"),
    ("material", "color"),
    ("material", "specular_color"),
    ("lights", "color"),
    ("lights", "position"),
    ("lights", "attenuation"),
]


@pytest.mark.parametrize("section, key", NUMBER_FIELDS)
@pytest.mark.parametrize(
    "value, expected",
    [
        ("0.5", r"'0\.5' is not a number"),
        (True, r"True is not a number"),
        (NAN, r"nan must be finite"),
        (INF, r"inf must be finite"),
        (1e300, r"1e\+300 must be <="),
        ([1.0], r"is not a number|must be a list of 3"),
    ],
)
def test_scene_numbers(section, key, value, expected):
    field = "lights\\[0\\]" if section == "lights" else section
    with pytest.raises(ValueError, match=rf"^{field}\.{key}: .*({expected})"):
        load_scene(scene_with(section, key, value))


@pytest.mark.parametrize("section, key", VECTOR_FIELDS)
@pytest.mark.parametrize(
    "value, expected",
    [
        ([1.0, 2.0], r"must be a list of 3 numbers"),
        ("red", r"is not a list of 3 numbers|'red' is not one of inverse-square"),
        ([0.5, "1", 0.5], r"is not a list of 3 numbers"),
        ([True, False, True], r"is not a list of 3 numbers"),
        ([0.5, NAN, 0.5], r"must be finite"),
        ([0.5, INF, 0.5], r"must be finite"),
        ([1e13, 0.5, 0.5], r"within ±1e\+12"),
    ],
)
def test_scene_vectors(section, key, value, expected):
    field = "lights\\[0\\]" if section == "lights" else section
    with pytest.raises(ValueError, match=rf"^{field}\.{key}: .*({expected})"):
        load_scene(scene_with(section, key, value))


@pytest.mark.parametrize(
    "data, message",
    [
        # image
        ({"image": {"width": 0}}, r"image\.width: 0 must be between 1 and 8192"),
        ({"image": {"height": -3}}, r"image\.height: -3 must be between 1 and 8192"),
        ({"image": {"width": 9000}}, r"image\.width: 9000 must be between 1 and 8192"),
        ({"image": {"width": "64"}}, r"image\.width: '64' is not a whole number"),
        ({"image": {"width": 64.0}}, r"image\.width: 64\.0 is not a whole number"),
        ({"image": {"width": True}}, r"image\.width: True is not a whole number"),
        ({"image": {"width": 8192, "height": 8192}}, r"image: 8192x8192 is 67,108,864 pixels"),
        ({"image": {"background": [0, -1, 0]}}, r"image\.background: .* no negative channel"),
        ({"image": 5}, r"image: expected a table of keys, got int"),
        ({"image": {"widht": 3}}, r"image\.widht: unknown key \(did you mean 'width'\?\)"),
        # camera
        ({"camera": {"fov_y": 0.0}}, r"camera\.fov_y: 0\.0 must be >= 0\.001"),
        ({"camera": {"fov_y": 180.0}}, r"camera\.fov_y: 180\.0 is not an angle in \(0, 180\)"),
        ({"camera": {"near": 0.0}}, r"camera\.near: 0\.0 must be > 0"),
        ({"camera": {"near": 5.0, "far": 1.0}}, r"camera\.far: 1\.0 must be greater than camera\.near"),
        ({"camera": {"projection": "orthographic", "height": 0.0}}, r"camera\.height: 0\.0 must be >= 1e-06"),
        ({"camera": {"up": [0, 0, 1]}}, r"camera\.up: must not be parallel"),
        ({"camera": {"eye": [1, 2, 3], "target": [1, 2, 3]}}, r"camera\.target.*must differ"),
        (
            {"camera": {"projection": "orthographc"}},
            r"camera\.projection: 'orthographc'.*did you mean 'orthographic'",
        ),
        ({"camera": {"fovy": 30}}, r"camera\.fovy: unknown key \(did you mean 'fov_y'\?\)"),
        # mesh
        ({"mesh": {"primitive": "sphere"}}, r"mesh\.primitive: 'sphere'.*did you mean"),
        ({"mesh": {"primitive": "icosphere", "subdivisons": 2}}, r"did you mean 'subdivisions'"),
        (
            {"mesh": {"primitive": "icosphere", "subdivisions": 2.5}},
            r"mesh\.subdivisions: 2\.5 is not a whole",
        ),
        ({"mesh": {"primitive": "icosphere", "radius": -1}}, r"mesh\.radius: -1 must be > 0"),
        (
            {"mesh": {"primitive": "icosphere", "radius": [1, 2]}},
            r"mesh\.radius: \[1, 2\] must be a single number",
        ),
        (
            {"mesh": {"primitive": "cube", "size": {"x": 1}}},
            r"mesh\.size: \{'x': 1\} must be a single number",
        ),
        ({"mesh": {"primitive": "icosphere", "radius": 1e20}}, r"mesh\.radius: 1e\+20 must be <= 1e\+12"),
        ({"mesh": {"primitive": "uv_sphere", "rows": 4096, "columns": 4096}}, r"mesh: 16,777,216 vertices"),
        (
            {"mesh": {"primitive": "torus_knot", "segments": 100000, "sides": 1024}},
            r"mesh: 102,400,000 vertices",
        ),
        (
            {"mesh": {"scale": 0.0}},
            r"mesh\.scale: 0\.0 must have every factor's size within \[1e-06, 1e\+06\]",
        ),
        ({"mesh": {"scale": [1, 1e7, 1]}}, r"mesh\.scale: .* within \[1e-06, 1e\+06\]"),
        ({"mesh": {"scale": "big"}}, r"mesh\.scale: 'big' is not a number"),
        ({"mesh": {"scale": True}}, r"mesh\.scale: True is not a number"),
        ({"mesh": {"scale": [None, []]}}, r"mesh\.scale: \[None, \[\]\] is not a list of 3 numbers"),
        ({"mesh": {"file": 3}}, r"mesh\.file: 3 must be a path string"),
        (
            {"mesh": {"vertices": [[0, 0, 0], [1, 0, 0], [0, 1, 0]], "faces": [[0, 1, 3]]}},
            r"mesh\.faces: index",
        ),
        ({"mesh": {"vertices": [[0, 0, 0], [1, 0]]}}, r"mesh\.vertices: not an array of numbers"),
        ({"mesh": {"vertices": [[0, 0, 0], [1, 0, 0], [0, 1, 1e30]]}}, r"mesh\.vertices: .* within ±1e\+12"),
        ({"mesh": 3}, r"mesh: expected a table of keys"),
        # material
        ({"material": {"ka": -0.1}}, r"material\.ka: -0\.1 must be >= 0"),
        ({"material": {"shininess": -1}}, r"material\.shininess: -1 must be >= 0"),
        ({"material": {"colour": [1, 1, 1]}}, r"material\.colour: unknown key \(did you mean 'color'\?\)"),
        # lights
        ({"lights": {"type": "point"}}, r"lights: expected a list of \[\[lights\]\] tables"),
        ({"lights": [3]}, r"lights\[0\]\.type: every light needs a type"),
        (
            {"lights": [{"type": "pont", "position": [0, 0, 1]}]},
            r"lights\[0\]\.type: 'pont'.*did you mean 'point'",
        ),
        (
            {"lights": [{"type": "directional", "direction": [0, 0, 1e-200]}]},
            r"lights\[0\]\.direction: .*zero",
        ),
        ({"lights": [{"type": "directional"}]}, r"lights\[0\]\.direction: a directional light needs"),
        ({"lights": [{"type": "point", "position": [0, 0, 1], "intensty": 2}]}, r"did you mean 'intensity'"),
        ({"lights": [{"type": "point", "position": [0, 0, 1], "attenuation": [1, -1, 0]}]}, r"attenuation"),
        ({"lights": [{"type": "ambient", "intensity": -1}]}, r"lights\[0\]\.intensity: -1 must be >= 0"),
        # render
        ({"render": {"shading": "gourad"}}, r"render\.shading: 'gourad'.*did you mean 'gouraud'"),
        ({"render": {"cull_backfaces": 0}}, r"render\.cull_backfaces: 0 must be true or false"),
        ({"render": {"gamma": -2.2}}, r"render\.gamma: -2\.2 must be > 0"),
        ({"render": {"gamma": "sRGB"}}, r"render\.gamma: 'sRGB' is not a number"),
        ({"render": {"interpolation": "linear"}}, r"render\.interpolation: 'linear' is not one of"),
        ({"rendr": {}}, r"scene\.rendr: unknown key \(did you mean 'render'\?\)"),
        ({"render": {"shadows": 1}}, r"render\.shadows: 1 must be true or false"),
        ({"render": {"shadow_map_size": 8}}, r"render\.shadow_map_size: 8 must be between 16 and 4096"),
        ({"render": {"pcf": 4}}, r"render\.pcf: 4 must be odd"),
        ({"render": {"shadow_bias": [-1, 0]}}, r"render\.shadow_bias: .* must be >= 0"),
        ({"render": {"output": "normal"}}, r"render\.output: 'normal' is not one of"),
        (
            {"render": {"tone_mapping": "reinhardt"}},
            r"render\.tone_mapping: 'reinhardt'.*did you mean 'reinhard'",
        ),
        # spot and area lights
        (
            {
                "lights": [
                    {
                        "type": "spot",
                        "position": [0, 0, 2],
                        "direction": [0, 0, -1],
                        "inner_deg": 30,
                        "outer_deg": 20,
                    }
                ]
            },
            r"lights\[0\]\.outer_deg: 20(\.0)? must be >= inner_deg",
        ),
        (
            {"lights": [{"type": "spot", "position": [0, 0, 2], "direction": [0, 0, 0]}]},
            r"lights\[0\]\.direction: must not",
        ),
        (
            {"lights": [{"type": "spot", "position": [0, 0, 2], "direction": [0, 0, -1], "outer_deg": 95}]},
            r"outer_deg: 95",
        ),
        ({"lights": [{"type": "area", "position": [0, 2, 0]}]}, r"lights\[0\]\.normal: an area light needs"),
        (
            {"lights": [{"type": "area", "position": [0, 2, 0], "normal": [0, 0, -1], "samples": 5}]},
            r"lights\[0\]\.samples: 5 must be a square number",
        ),
        (
            {"lights": [{"type": "area", "position": [0, 2, 0], "normal": [0, -1, 0], "up": [0, 2, 0]}]},
            r"lights\[0\]\.up: .* must not be parallel to normal",
        ),
        (
            {"lights": [{"type": "area", "position": [0, 2, 0], "normal": [0, 0, -1], "size": [1, 0]}]},
            r"lights\[0\]\.size: .* must be two positive numbers",
        ),
        (
            {"lights": [{"type": "point", "position": [0, 2, 0], "attenuation": "inverse-squared"}]},
            r"lights\[0\]\.attenuation: 'inverse-squared'.*did you mean 'inverse-square'",
        ),
    ],
)
def test_scene_mistakes_name_the_key(data, message):
    # Mesh parameters are checked when the mesh is built (render time), the rest at load time.
    with pytest.raises(ValueError, match=message):
        load_scene(data).build_mesh()


@pytest.mark.parametrize(
    "mistakes, message",
    [
        ("forget_to_divide", r"^render\.mistakes: forget_to_divide not one of"),
        ([["nested"]], r"^render\.mistakes: \[\['nested'\]\] must be a list of names"),
        (5, r"^render\.mistakes: 5 must be a list of names"),
    ],
)
def test_render_mistakes_are_checked(mistakes, message):
    with pytest.raises(ValueError, match=message):
        render(TINY, mistakes=mistakes)


def test_explain_pixel_is_inside_the_image():
    from raster_edu.teaching.explain import explain

    for x, y, message in (
        (8, 0, r"pixel\.x: 8 must be between 0 and 7"),
        (0, -1, r"pixel\.y: -1 must be"),
        (1.5, 0, r"pixel\.x: 1\.5 is not a whole number"),
        (True, 0, r"is not a whole number"),
    ):
        with pytest.raises(ValueError, match=message):
            explain(TINY, x, y)


def test_turntable_checks_frames_fps_and_writes_atomically(tmp_path):
    from raster_edu.teaching.animation import turntable

    path = tmp_path / "spin.gif"
    path.write_bytes(b"precious")
    for kwargs, message in (
        ({"frames": 0}, r"^turntable\.frames: 0 must be between 1 and 3600"),
        ({"fps": 1e-6}, r"^turntable\.fps: 1e-06 must be >= 0\.1"),
        ({"fps": 1e9}, r"^turntable\.fps: 1000000000\.0 must be <= 100"),
        ({"fps": "fast"}, r"^turntable\.fps: 'fast' is not a number"),
    ):
        with pytest.raises(ValueError, match=message):
            turntable(TINY, path, **kwargs)
    with pytest.raises(ValueError, match=r"must end in \.gif"):
        turntable(TINY, tmp_path / "spin.jpg", frames=2)
    assert path.read_bytes() == b"precious" and leftovers(tmp_path) == []
    turntable(TINY, path, frames=2)
    assert path.read_bytes()[:6] == b"GIF89a"


def test_a_scene_that_is_not_a_table():
    for source in (42, 3.5, ["image"], None, b"[image]"):
        with pytest.raises(ValueError, match=r"^scene: expected a TOML path or a dict, got"):
            load_scene(source)


def test_with_values_validates_like_the_file():
    scene = load_scene(TINY)
    with pytest.raises(ValueError, match=r"^material\.kd: 'x' is not a number"):
        scene.with_values({"material.kd": "x"})
    with pytest.raises(ValueError, match=r"^scene\.materal: unknown key \(did you mean 'material'\?\)"):
        scene.with_values({"materal.kd": 1.0})
    with pytest.raises(ValueError, match=r"^lights\.7\.intensity: name a light as lights\.N\.key with N < 2"):
        scene.with_values({"lights.7.intensity": 1.0})


# --------------------------------------------------------------------------------------------
# Scene files


@pytest.mark.parametrize(
    "name, content, message",
    [
        ("scene.toml", b"", r"is empty"),
        ("scene.toml", b"# only a comment\n\n", r"is empty"),
        ("scene.toml", b"[image\nwidth = 3\n", r"is not valid TOML"),
        ("scene.toml", b"\x89PNG\r\n\x1a\n\x00\x00\xff\xfe", r"is not valid TOML"),
        ("scene.toml", b"\xff\xfe[image]\n", r"is not valid TOML"),
        ("scene.toml", b"image = 5\n", r"image: expected a table of keys, got int"),
        ("scene.toml", b"[image]\nwidth = '64'\n", r"image\.width: '64' is not a whole number"),
        ("scene.toml", b"[image]\nwidth = 64.0\n", r"image\.width: 64\.0 is not a whole number"),
        ("scene.toml", b"[render]\ncull_backfaces = 1\n", r"render\.cull_backfaces: 1 must be true or false"),
        ("scene.toml", b"[material]\nka = nan\n", r"material\.ka: nan must be finite"),
        ("scene.toml", b"[camera]\neye = [0, 0, inf]\n", r"camera\.eye: .* must be finite"),
        ("scene.toml", b"[lights]\ntype = 'point'\n", r"lights: expected a list"),
        ("scene.obj", b"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n", r"expected a \.toml file"),
        ("scene", b"[image]\nwidth = 8\n", r"expected a \.toml file"),
    ],
)
def test_bad_scene_files(tmp_path, name, content, message):
    path = tmp_path / name
    path.write_bytes(content)
    with pytest.raises(ValueError, match=message):
        load_scene(path)


def test_a_scene_path_that_is_not_a_file_says_what_it_is(tmp_path):
    with pytest.raises(
        SceneError, match=r"^scene: file .*nope\.toml' does not exist \(example scenes"
    ) as caught:
        load_scene(tmp_path / "nope.toml")
    assert caught.value.field == "scene"
    (tmp_path / "dir.toml").mkdir()
    with pytest.raises(SceneError, match=r"^scene: .*dir\.toml' is a folder, not a file"):
        load_scene(tmp_path / "dir.toml")
    os.mkfifo(tmp_path / "pipe.toml")  # opening it would block until a writer came
    with pytest.raises(SceneError, match=r"^scene: .*pipe\.toml' is a FIFO \(named pipe\), not a file"):
        load_scene(tmp_path / "pipe.toml")
    os.symlink(tmp_path / "loop.toml", tmp_path / "loop.toml")
    with pytest.raises(SceneError, match=r"^scene: .*loop\.toml' is a symbolic link that leads nowhere"):
        load_scene(tmp_path / "loop.toml")


# --------------------------------------------------------------------------------------------
# Mesh arrays and files

TRIANGLE = [[0, 0, 0], [1, 0, 0], [0, 1, 0]]


@pytest.mark.parametrize(
    "vertices, faces, normals, message",
    [
        ([], [[0, 1, 2]], None, r"mesh\.vertices: shape \(0,\) must be \(n, 3\)"),
        ([[0, 0], [1, 0], [0, 1]], [[0, 1, 2]], None, r"mesh\.vertices: shape \(3, 2\)"),
        ([[0, 0, 0], [1, 0, 0], [0, 1]], [[0, 1, 2]], None, r"mesh\.vertices: not an array of numbers"),
        ([["a", 0, 0], [1, 0, 0], [0, 1, 0]], [[0, 1, 2]], None, r"mesh\.vertices: not an array"),
        ([[True, False, False]] * 3, [[0, 1, 2]], None, r"mesh\.vertices: not an array of numbers"),
        ([[0, 0, NAN], [1, 0, 0], [0, 1, 0]], [[0, 1, 2]], None, r"mesh\.vertices: contains NaN"),
        ([[0, 0, INF], [1, 0, 0], [0, 1, 0]], [[0, 1, 2]], None, r"mesh\.vertices: contains NaN or inf"),
        ([[0, 0, 1e15], [1, 0, 0], [0, 1, 0]], [[0, 1, 2]], None, r"mesh\.vertices: .* within ±1e\+12"),
        (TRIANGLE, [[0, 1, 3]], None, r"mesh\.faces: index out of range \(found 0\.\.3, 3 vertices\)"),
        (TRIANGLE, [[0, -1, 2]], None, r"mesh\.faces: index out of range \(found -1\.\.2"),
        (TRIANGLE, [[0, 1]], None, r"mesh\.faces: shape \(1, 2\) must be \(m, 3\)"),
        (TRIANGLE, [[0, 1, 2.5]], None, r"mesh\.faces: indices must be whole numbers"),
        (TRIANGLE, [["0", "1", "2"]], None, r"mesh\.faces: indices must be whole numbers"),
        (TRIANGLE, [[True, False, True]], None, r"mesh\.faces: indices must be whole numbers"),
        (TRIANGLE, [[0, 1, 2]], [[0, 0, 1]], r"mesh\.normals: shape \(1, 3\) must match vertices \(3, 3\)"),
        (TRIANGLE, [[0, 1, 2]], [[0, 0, NAN]] * 3, r"mesh\.normals: contains NaN"),
        (TRIANGLE, [[0, 1, 2]], [["up", 0, 0]] * 3, r"mesh\.normals: not an array of numbers"),
    ],
)
def test_mesh_arrays(vertices, faces, normals, message):
    with pytest.raises(ValueError, match=message):
        make_mesh(vertices, faces, normals)


def test_float_indices_that_are_whole_numbers_are_accepted():
    assert make_mesh(TRIANGLE, np.array([[0.0, 1.0, 2.0]])).faces.tolist() == [[0, 1, 2]]


def test_oversized_primitives_are_refused_before_they_are_built():
    with pytest.raises(ValueError, match=r"^mesh: 16,777,216 vertices; at most 8,000,000"):
        uv_sphere(4096, 4096)
    with pytest.raises(ValueError, match=r"^mesh: 102,400,000 vertices; at most"):
        torus_knot(segments=100_000, sides=1024)
    with pytest.raises(ValueError, match=r"^mesh: 8,388,608 triangles"):
        plane(subdivisions=2048)


PNG_BYTES = b"\x89PNG\r\n\x1a\n" + bytes(range(256)) * 2


@pytest.mark.parametrize(
    "name, content, message",
    [
        ("empty.obj", b"", r"holds no triangles"),
        ("empty.stl", b"", r"holds no triangles"),
        ("empty.ply", b"", r"could not be read as PLY"),
        ("empty.off", b"", r"could not be read as OFF"),
        ("empty.glb", b"", r"could not be read as GLB"),
        ("picture.obj", PNG_BYTES, r"holds no triangles"),
        ("picture.ply", PNG_BYTES, r"could not be read as PLY"),
        ("picture.glb", PNG_BYTES, r"could not be read as GLB"),
        ("text.stl", b"this is not a mesh\n", r"holds no triangles"),
        ("obj_text.off", b"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n", r"could not be read as OFF"),
        ("points.obj", b"v 0 0 0\nv 1 0 0\n", r"holds no triangles"),
        ("nan.obj", b"v nan 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n", r"mesh\.file\.vertices: contains NaN"),
        ("inf.off", b"OFF\n3 1 0\ninf 0 0\n1 0 0\n0 1 0\n3 0 1 2\n", r"mesh\.file\.vertices: contains NaN"),
        ("huge.obj", b"v 1e300 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n", r"mesh\.file\.vertices: .* within"),
        ("index.obj", b"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 9\n", r"could not be read as OBJ"),
        ("index.off", b"OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 7\n", r"could not be read as OFF"),
        ("normals.obj", b"v 0 0 0\nv 1 0 0\nv 0 1 0\nvn nan 0 1\nf 1//1 2//1 3//1\n", r"mesh\.file\.normals"),
        ("stl_count.stl", b"\0" * 80 + (10**6).to_bytes(4, "little") + b"\0" * 50, r"holds no triangles"),
        ("mesh.txt", b"v 0 0 0\n", r"has an extension trimesh cannot read \(txt\)"),
        ("mesh", b"v 0 0 0\n", r"has an extension trimesh cannot read \(none\)"),
    ],
)
def test_bad_mesh_files(tmp_path, name, content, message):
    path = tmp_path / name
    path.write_bytes(content)
    with pytest.raises(
        ValueError, match=("^" if message.startswith("mesh") else r"^mesh\.file: .*") + message
    ):
        load_mesh(path)
    # and through a scene, at load time of the mesh
    (tmp_path / "scene.toml").write_text(f'[mesh]\nfile = "{name}"\n')
    with pytest.raises(ValueError, match=r"^mesh\.file"):
        render(load_scene(tmp_path / "scene.toml"), width=8, height=8)


def test_mesh_file_that_is_a_folder_or_missing(tmp_path):
    (tmp_path / "model.obj").mkdir()
    with pytest.raises(ValueError, match=r"mesh\.file: .*model\.obj' is a folder, not a file"):
        load_mesh(tmp_path / "model.obj")
    with pytest.raises(ValueError, match=r"mesh\.file: .*gone\.obj' does not exist"):
        load_mesh(tmp_path / "gone.obj")


# --------------------------------------------------------------------------------------------
# Keyword overrides of render()


@pytest.mark.parametrize(
    "overrides, message",
    [
        ({"width": "64"}, r"^image\.width: '64' is not a whole number"),
        ({"width": 0}, r"^image\.width: 0 must be between 1 and 8192"),
        ({"height": 64.5}, r"^image\.height: 64\.5 is not a whole number"),
        ({"width": True}, r"^image\.width: True is not a whole number"),
        ({"width": 8192, "height": 8192}, r"^image: 8192x8192 is 67,108,864 pixels"),
        ({"background": [0, 0]}, r"^image\.background: .* must be a list of 3 numbers"),
        ({"background": [0, NAN, 0]}, r"^image\.background: .* must be finite"),
        ({"shading": 3}, r"^render\.shading: 3 is not one of"),
        ({"shading": "phnog"}, r"^render\.shading: 'phnog'.*did you mean 'phong'"),
        ({"model": "blinn"}, r"^render\.model: 'blinn' is not one of"),
        ({"model": ["phong"]}, r"^render\.model: \['phong'\] is not one of"),
        ({"model": {"name": "phong"}}, r"^render\.model: \{'name': 'phong'\} is not one of"),
        ({"rasterizer": "scan"}, r"^render\.rasterizer: 'scan'.*did you mean 'scanline'"),
        ({"cull_backfaces": "no"}, r"^render\.cull_backfaces: 'no' must be true or false"),
        ({"gamma": NAN}, r"^render\.gamma: nan must be finite"),
        ({"gamma": 0}, r"^render\.gamma: 0 must be > 0"),
        ({"shadnig": "phong"}, r"^render: unknown override 'shadnig' \(did you mean 'shading'\?\); allowed:"),
        ({"colour": [1, 0, 0]}, r"^render: unknown override 'colour'"),
    ],
)
def test_render_overrides(overrides, message):
    with pytest.raises(ValueError, match=message):
        render(TINY, **overrides)


# --------------------------------------------------------------------------------------------
# The rasterizer called directly (its kernels check nothing)

CLIP = np.array([[-0.5, -0.5, 0, 1], [0.5, -0.5, 0, 1], [0, 0.5, 0, 1.0]])


@pytest.mark.parametrize(
    "vertices_clip, faces, size, message",
    [
        (CLIP[:, :3], [[0, 1, 2]], (8, 8), r"^vertices_clip: shape \(3, 3\) must be \(n, 4\)"),
        (np.where(CLIP == 1, NAN, CLIP), [[0, 1, 2]], (8, 8), r"^vertices_clip: contains NaN"),
        (CLIP * 1e39, [[0, 1, 2]], (8, 8), r"^vertices_clip: values must be within float32's range"),
        (CLIP, [[0, 1, 3]], (8, 8), r"^faces: index out of range"),
        (CLIP, [[0, -1, 2]], (8, 8), r"^faces: index out of range"),
        (CLIP, [[0, 1]], (8, 8), r"^faces: shape \(1, 2\)"),
        (CLIP, [[0.0, 1.0, 2.0]], (8, 8), r"^faces: shape \(1, 3\) of float64 must be \(m, 3\) integers"),
        (CLIP, [[0, 1, 2]], (0, 8), r"^rasterize\.width: 0 must be between 1 and 8192"),
        (CLIP, [[0, 1, 2]], (8, 8.0), r"^rasterize\.height: 8\.0 is not a whole number"),
        (CLIP, [[0, 1, 2]], (8192, 8192), r"^rasterize: 8192x8192 is 67,108,864 pixels"),
    ],
)
def test_rasterize_inputs(vertices_clip, faces, size, message):
    with pytest.raises(ValueError, match=message):
        rasterize(vertices_clip, np.array(faces), *size)


def test_rasterize_options():
    with pytest.raises(ValueError, match=r"^render\.rasterizer: 'zbuffer' is not one of"):
        rasterize(CLIP, np.array([[0, 1, 2]]), 8, 8, rasterizer="zbuffer")
    with pytest.raises(ValueError, match=r"^render\.interpolation: 'linear' is not"):
        rasterize(CLIP, np.array([[0, 1, 2]]), 8, 8, interpolation="linear")


# --------------------------------------------------------------------------------------------
# Writers: validated, atomic, never a partial file, never a good file replaced


def leftovers(folder):
    return [name for name in os.listdir(folder) if name.startswith(".raster_edu-")]


@pytest.mark.parametrize(
    "image, message",
    [
        (np.zeros((4, 4)), r"^image: shape \(4, 4\) of float64 must be \(H, W, 3\) floats"),
        (np.zeros((4, 4, 4)), r"^image: shape \(4, 4, 4\)"),
        (np.zeros((0, 4, 3)), r"^image: shape \(0, 4, 3\)"),
        (np.zeros((4, 4, 3), dtype=np.uint8), r"^image: shape \(4, 4, 3\) of uint8"),
        (np.full((4, 4, 3), NAN), r"^image: contains NaN"),
    ],
)
def test_save_image_refuses_bad_images_and_keeps_the_old_file(tmp_path, image, message):
    path = tmp_path / "good.png"
    save_image(path, np.full((2, 2, 3), 0.5))
    before = path.read_bytes()
    with pytest.raises(ValueError, match=message):
        save_image(path, image)
    assert path.read_bytes() == before and leftovers(tmp_path) == []


def test_a_writer_that_fails_midway_leaves_no_partial_file(tmp_path):
    path = tmp_path / "keep.npy"
    save_npy(path, np.arange(3.0))

    class Exploding:
        def __array__(self, *args, **kwargs):
            raise OSError("disk full")

    with pytest.raises(OSError, match="disk full"):
        save_npy(path, Exploding())
    np.testing.assert_array_equal(np.load(path), np.arange(3.0))
    assert leftovers(tmp_path) == []
    with pytest.raises(ValueError, match=r"^output: folder .* does not exist"):
        save_image(tmp_path / "missing" / "x.png", np.zeros((2, 2, 3)))


def test_written_files_have_ordinary_permissions(tmp_path):
    path = tmp_path / "shared.png"
    save_image(path, np.zeros((2, 2, 3)))
    mask = os.umask(0)
    os.umask(mask)
    assert os.stat(path).st_mode & 0o777 == 0o666 & ~mask


def test_figures_are_written_atomically(tmp_path):
    from raster_edu.teaching.plotting import compare, save_figure

    path = tmp_path / "figure.png"
    path.write_bytes(b"precious")
    figure = compare(TINY, vary="shading", values=["lambert"])
    with pytest.raises(ValueError, match=r"^output: .*figure\.nope' is not a figure format \(.*png"):
        save_figure(figure, tmp_path / "figure.nope")
    for dpi, message in (
        (0, r"^figure\.dpi: 0 must be between 10 and 1200"),
        (10**6, r"figure\.dpi: 1000000"),
    ):
        with pytest.raises(ValueError, match=message):
            save_figure(figure, path, dpi=dpi)
    assert path.read_bytes() == b"precious" and leftovers(tmp_path) == []
    assert not (tmp_path / "figure.nope").exists()
    save_figure(figure, path)
    assert path.read_bytes()[:4] == b"\x89PNG"


# --------------------------------------------------------------------------------------------
# The command line: one line, exit 2, no file

GOOD_SCENE = "[image]\nwidth = 16\nheight = 12\n[mesh]\nprimitive = 'icosphere'\nsubdivisions = 1\n"


@pytest.fixture
def scene_file(tmp_path):
    path = tmp_path / "scene.toml"
    path.write_text(GOOD_SCENE)
    return path


@pytest.mark.parametrize(
    "flags, message",
    [
        (["--size", "0x0"], "--size: '0x0' must look like WIDTHxHEIGHT"),
        (["--size", "16x0"], "--size: '16x0' must look like WIDTHxHEIGHT"),
        (["--size", "8192x8192"], "image: 8192x8192 is 67,108,864 pixels"),
        (["--size", "99999x16"], "image.width: 99999 must be between 1 and 8192"),
        (["--size=-4x4"], "--size: '-4x4' must look like WIDTHxHEIGHT"),
        (["--size", "16"], "--size: '16' must look like WIDTHxHEIGHT"),
        (["--size", "1.5x2"], "--size: '1.5x2' must look like WIDTHxHEIGHT"),
        (
            ["--model", "blinn_phong"],
            "--model: invalid choice: 'blinn_phong' (choose from 'lambert', 'phong'",
        ),
        (["--shading", "toon"], "invalid choice: 'toon'"),
        (["--bogus"], "unrecognized arguments: --bogus"),
    ],
)
def test_cli_flags(scene_file, tmp_path, capsys, flags, message):
    out = tmp_path / "out.png"
    assert main(["render", str(scene_file), "-o", str(out), *flags]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and message in err and err.startswith("raster-edu: error: ")
    assert not out.exists() and leftovers(tmp_path) == []


@pytest.mark.parametrize(
    "content, message",
    [
        ("", "is empty"),
        ("[image]\nwidth = 'wide'\n", "image.width: 'wide' is not a whole number"),
        ("[camera]\nfov_y = nan\n", "camera.fov_y: nan must be finite"),
        ("[mesh]\nfile = 'missing.obj'\n", "mesh.file:"),
        ("not toml at all", "is not valid TOML"),
    ],
)
def test_cli_bad_scene_keeps_a_good_output(tmp_path, capsys, content, message):
    scene = tmp_path / "bad.toml"
    scene.write_text(content)
    out = tmp_path / "good.png"
    save_image(out, np.full((2, 2, 3), 0.25))
    before = out.read_bytes()
    assert main(["render", str(scene), "-o", str(out), "--npy", str(tmp_path / "x.npy")]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and message in err
    assert out.read_bytes() == before and not (tmp_path / "x.npy").exists() and leftovers(tmp_path) == []


def test_cli_output_folders_must_exist(scene_file, tmp_path, capsys):
    good = tmp_path / "good.png"
    code = main(["render", str(scene_file), "-o", str(good), "--npy", str(tmp_path / "no" / "x.npy")])
    assert code == 2 and "--npy: folder '" in capsys.readouterr().err
    assert not good.exists()  # checked before rendering: no half-written set of outputs
    assert main(["compare", str(scene_file), "-o", str(tmp_path / "no" / "fig.png")]) == 2
    assert "-o: folder '" in capsys.readouterr().err


def test_cli_output_that_is_a_folder(scene_file, tmp_path, capsys):
    (tmp_path / "out.png").mkdir()
    assert main(["render", str(scene_file), "-o", str(tmp_path / "out.png")]) == 2
    assert capsys.readouterr().err.startswith("raster-edu: error: ")
    assert leftovers(tmp_path) == []


def test_cli_in_a_subprocess_prints_no_traceback(tmp_path):
    scene = tmp_path / "scene.toml"
    scene.write_text("[material]\nshininess = 'shiny'\n")
    result = subprocess.run(
        [sys.executable, "-m", "raster_edu.cli", "render", str(scene), "-o", str(tmp_path / "o.png")],
        capture_output=True,
        text=True,
    )
    assert result.returncode == 2 and "Traceback" not in result.stderr
    assert result.stderr.strip() == "raster-edu: error: material.shininess: 'shiny' is not a number"


@pytest.mark.parametrize(
    "pixel, message",
    [
        (["99", "0"], "pixel.x: 99 must be between 0 and 15"),
        (["0", "12"], "pixel.y: 12 must be between 0 and 11"),
        (["1.5", "2"], "argument --pixel: invalid int value: '1.5'"),
        (["3"], "argument --pixel: expected 2 arguments"),
    ],
)
def test_cli_explain_pixel(scene_file, capsys, pixel, message):
    assert main(["explain", str(scene_file), "--pixel", *pixel]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and message in err and err.startswith("raster-edu: error: ")


def test_cli_turntable_and_compare_flags(scene_file, tmp_path, capsys):
    gif = tmp_path / "spin.gif"
    assert main(["turntable", str(scene_file), "-o", str(gif), "--fps", "1e-6", "--frames", "2"]) == 2
    assert "turntable.fps: 1e-06 must be >= 0.1" in capsys.readouterr().err and not gif.exists()
    assert main(["compare", str(scene_file), "-o", str(tmp_path / "c.png"), "--dpi", "0"]) == 2
    assert "figure.dpi: 0 must be between 10 and 1200" in capsys.readouterr().err
    assert main(["compare", str(scene_file), "-o", str(tmp_path / "c.xyz")]) == 2
    assert "is not a figure format" in capsys.readouterr().err
    assert leftovers(tmp_path) == []
