"""Scene checks that used to answer wrongly: the field an error names, scenes changed after
load_scene, caches that served stale or shared arrays, and empty frames without a word."""

import os

import numpy as np
import pytest

from raster_edu import SceneError, load_scene, render
from raster_edu.scene import schema

SMALL = {"image": {"width": 16, "height": 16}}


@pytest.mark.parametrize(
    "scene, field, message",
    [
        ({"camera": {"up": [0, 0, 0]}}, "camera.up", "must not be the zero vector"),
        (
            {"camera": {"eye": [0, 0, 3], "target": [0, 0, 3 + 4e-16]}},
            "camera.target",
            "by more than rounding",
        ),
        ({"material": {"shininess": -1.0}}, "material.shininess", "must be >= 0"),
        ({"lights": [{"type": "sun"}]}, "lights[0].type", "is not one of"),
        ({"render": {"pcf": 2}}, "render.pcf", "must be odd"),
        (
            {"render": {"shadows": "volume", "antialiasing": "msaa"}},
            "render.antialiasing",
            "does not combine",
        ),
        (
            {"render": {"ambient_occlusion": "screen-space", "antialiasing": "ssaa"}},
            "render.ambient_occlusion",
            "does not combine",
        ),
    ],
)
def test_a_scene_error_names_its_field(scene, field, message):
    with pytest.raises(SceneError, match=message) as caught:
        load_scene(scene)
    assert caught.value.field == field and str(caught.value).startswith(f"{field}: ")
    assert isinstance(caught.value, ValueError)


def test_a_long_message_keeps_its_field_and_its_rule():
    with pytest.raises(SceneError) as caught:
        load_scene({"material": {"color": [1.0] * 100_000}})
    text = str(caught.value)
    assert len(text) <= 400 and text.startswith("material.color: [1.0, 1.0") and " ... " in text
    assert text.endswith("must be a list of 3 numbers") and caught.value.field == "material.color"


def test_deeply_nested_toml_is_one_error(tmp_path):
    for body in ("value = " + "[" * 3000 + "]" * 3000, "value = " + "{a = " * 3000 + "1" + "}" * 3000):
        path = tmp_path / "deep.toml"
        path.write_text(f"[render]\n{body}\n")
        with pytest.raises(SceneError, match=r"^scene: .*deep\.toml' nests arrays or tables too deeply"):
            load_scene(path)


@pytest.mark.parametrize(
    "change, field",
    [
        (lambda s: s.render.__setitem__("pcf", 2), "render.pcf"),
        (lambda s: s.lights[1].__setitem__("type", "spot"), "lights[1].direction"),
        (lambda s: s.camera.__setitem__("height", 0), "camera.height"),
        (lambda s: s.camera.__setitem__("eye", [0.0, 0.0, 0.0]), "camera.target"),
        (lambda s: s.image.__setitem__("width", 0), "image.width"),
    ],
)
def test_a_scene_changed_after_loading_is_checked_again(change, field):
    from raster_edu.checks.reference import render as render_numpy

    scene = load_scene({**SMALL, "camera": {"projection": "orthographic"}, "render": {"shadows": True}})
    render(scene)
    change(scene)
    for renderer in (render, render_numpy):
        with pytest.raises(SceneError) as caught:
            renderer(scene)
        assert caught.value.field == field


def test_an_unchanged_scene_is_not_checked_again_and_a_changed_one_is():
    scene = load_scene(SMALL)
    assert scene.with_values({}) is scene  # nothing changed since load_scene checked it
    gouraud = scene.with_values({"render.shading": "gouraud"})
    assert scene.with_values({"render.shading": "gouraud"}) is gouraud  # remembered
    assert gouraud.render["shading"] == "gouraud" and scene.render["shading"] == "phong"
    gouraud.render["pcf"] = 2  # the remembered scene changed: it is not handed out again
    assert scene.with_values({"render.shading": "gouraud"}) is not gouraud
    scene.render["pcf"] = True  # True == 1, but it is not the 1 that was checked
    assert not scene.unchanged()
    with pytest.raises(SceneError) as caught:
        scene.with_values({})
    assert caught.value.field == "render.pcf"


def test_a_remembered_scene_matches_one_made_afresh():
    scene = load_scene({**SMALL, "render": {"shadows": True}})
    overrides = {"render.model": "cook-torrance", "image.width": 24}
    remembered = scene.with_values(overrides)
    assert scene.with_values(overrides) is remembered
    afresh = load_scene(scene.as_dict()).with_values(overrides)
    assert remembered.as_dict() == afresh.as_dict()
    assert np.array_equal(render(remembered).color, render(afresh).color)


def test_cached_meshes_are_read_only():
    scene = load_scene({**SMALL, "mesh": {"primitive": "icosphere", "subdivisions": 1}})
    before = render(scene).color
    mesh = scene.build_mesh()
    with pytest.raises(ValueError, match="read-only"):
        mesh.vertices *= 2.0
    np.testing.assert_array_equal(render(scene).color, before)


def test_a_mesh_file_replaced_within_the_same_mtime_is_read_again(tmp_path):
    path = tmp_path / "m.obj"
    path.write_text("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n")
    scene = load_scene({"mesh": {"file": "m.obj"}}, base_dir=tmp_path)
    first = scene.build_mesh()
    stamp = os.stat(path).st_mtime_ns
    path.write_text("v 0 0 0\nv 2 0 0\nv 0 2 0\nf 1 2 3\n")
    os.utime(path, ns=(stamp, stamp))  # same modification time as the old file
    assert scene.build_mesh().vertices.max() == 2.0 and first.vertices.max() == 1.0
    replacement = tmp_path / "new.obj"
    replacement.write_text("v 0 0 0\nv 3 0 0\nv 0 3 0\nf 1 2 3\n")
    os.utime(replacement, ns=(stamp, stamp))
    os.replace(replacement, path)
    assert scene.build_mesh().vertices.max() == 3.0


def test_a_cached_value_does_not_answer_for_one_of_another_type():
    schema._cached_primitive.cache_clear()
    load_scene({"mesh": {"primitive": "icosphere", "subdivisions": 1}}).build_mesh()
    with pytest.raises(SceneError, match=r"^mesh\.subdivisions: True is not a whole number"):
        load_scene({"mesh": {"primitive": "icosphere", "subdivisions": True}}).build_mesh()


def test_a_mesh_lost_to_the_depth_buffer_is_an_error_not_a_black_frame():
    far_away = {"fov_y": 1e-3, "far": 1e12, "eye": [0.0, 0.0, 1e11]}
    with pytest.raises(SceneError, match=r"^camera\.near: the mesh is in view but its float32 depth rounds"):
        render({**SMALL, "mesh": {"primitive": "icosphere", "scale": 1e6}, "camera": far_away})
    # Looking away from the mesh is an empty frame, and that is right.
    frame = render({**SMALL, "camera": {"eye": [0, 0, 3], "target": [0, 0, 6]}})
    assert np.all(frame.face_id == -1)


def test_compare_takes_one_string_as_one_value():
    from raster_edu.teaching.plotting import compare

    figure = compare(SMALL, vary="shading", values="phong")
    assert [axes.get_title() for axes in figure.axes] == ["shading = phong"]


def test_every_lesson_holds_at_the_smallest_size_it_accepts(tmp_path):
    from raster_edu.teaching import course

    for number in ("05", "12"):  # the two that failed an assertion at 16
        assert course.run(course.find(number), tmp_path, size=course.MIN_SIZE)


def test_torrance_sparrow_refuses_a_perfect_mirror():
    # f0 = 1 meant ior = 2/0: an infinite index, and NaN in every lit pixel (fuzz case 1441).
    scene = {**SMALL, "render": {"model": "torrance-sparrow"}, "material": {"f0": 1.0}}
    with pytest.raises(SceneError, match=r"^material\.f0: 1\.0 must be < 1 for torrance-sparrow") as caught:
        render(scene)
    assert caught.value.field == "material.f0"
    frame = render({**scene, "material": {"f0": 0.99}})
    assert np.all(np.isfinite(frame.color))
