"""The memory a command needs is estimated first, and refused in one line past the limit."""

import numpy as np
import pytest

from raster_edu import SceneError, load_scene, render
from raster_edu.cli import main
from raster_edu.scene import budget

SMALL = {"image": {"width": 16, "height": 16}}


def test_a_thousand_shadowed_lights_are_refused_before_any_map_is_drawn():
    lights = [{"type": "point", "position": [1.0, 1.0, float(k)]} for k in range(1000)]
    scene = {**SMALL, "lights": lights, "render": {"shadows": True}}
    with pytest.raises(
        SceneError, match=r"^render\.shadows: 6,000 shadow maps of 512x512 .* 11\.7 GiB"
    ) as caught:
        render(scene)
    assert caught.value.field == "render.shadows"
    render({**scene, "render": {"shadows": False}, "lights": lights[:2]})  # without shadows: fine


def test_a_1024_sample_area_light_with_shadows_is_refused():
    light = {"type": "area", "position": [0, 2, 2], "normal": [0, -1, -1], "samples": 1024}
    with pytest.raises(SceneError, match=r"^render\.shadows: 6,144 shadow maps"):
        render({**SMALL, "lights": [light], "render": {"shadows": True}})


def test_the_limit_can_be_raised_and_is_checked(monkeypatch):
    lights = [{"type": "point", "position": [1.0, 1.0, 1.0]}] * 40
    scene = load_scene({**SMALL, "lights": lights, "render": {"shadows": True, "shadow_map_size": 4096}})
    with pytest.raises(SceneError, match="limit of 4.0 GiB"):
        budget.check_render(scene)
    monkeypatch.setenv(budget.LIMIT_VARIABLE, "64")
    budget.check_render(scene)  # 40 cube maps of 4096² need 30 GiB < 64
    monkeypatch.setenv(budget.LIMIT_VARIABLE, "lots")
    with pytest.raises(SceneError, match=r"^RASTER_EDU_MEMORY_LIMIT: 'lots' must be a positive number"):
        budget.check_render(scene)


def test_compare_with_twenty_large_frames_is_refused_up_front(tmp_path, capsys):
    from raster_edu.teaching.plotting import compare

    scene = {"image": {"width": 4096, "height": 4096}}
    values = [float(v) for v in range(1, 21)]
    with pytest.raises(SceneError, match=r"^compare\.values: 20 frames of 4096x4096 needs about"):
        compare(scene, vary="material.shininess", values=values)
    path = tmp_path / "s.toml"
    path.write_text("[image]\nwidth = 4096\nheight = 4096\n")
    argv = ["compare", str(path), "-o", str(tmp_path / "f.png"), "--vary", "material.shininess"]
    assert main([*argv, "--values", ";".join(map(str, values))]) == 2
    assert capsys.readouterr().err.startswith("raster-edu: error: compare.values: 20 frames")


def test_a_turntable_of_a_hundred_large_frames_is_refused_up_front(tmp_path, capsys):
    path = tmp_path / "s.toml"
    path.write_text("[mesh]\nprimitive = 'cube'\n")
    argv = ["turntable", str(path), "-o", str(tmp_path / "t.png"), "--frames", "100", "--size", "4096x4096"]
    assert main(argv) == 2
    assert capsys.readouterr().err.startswith("raster-edu: error: turntable.frames: 100 frames of 4096x4096")
    # Forty such frames fit now: each is kept as the 8-bit image it becomes (3 bytes a pixel, not
    # the 20 of a float frame with its depth and face ids).
    scene = load_scene({"image": {"width": 4096, "height": 4096}})
    budget.check_kept_frames(scene, 40, "turntable.frames", bytes_per_pixel=3)
    assert not (tmp_path / "t.png").exists()


def test_a_mesh_file_too_big_to_parse_is_refused(tmp_path, monkeypatch):
    from raster_edu.scene.mesh_files import load_mesh

    path = tmp_path / "big.obj"
    path.write_text("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n" + "# padding\n" * 20_000)
    monkeypatch.setenv(budget.LIMIT_VARIABLE, str(100_000 / 2**30))  # ~100 kB
    with pytest.raises(SceneError, match=r"^mesh\.file: reading .*big\.obj' .* needs about"):
        load_mesh(path)


def test_millions_of_screen_covering_triangles_are_refused_before_rasterizing():
    from raster_edu.render import transform_mesh

    # 40,000 copies of one screen-covering triangle: 1e10 pixel tests at 512² (over an hour at
    # the 2 million triangles of the report); refused in the time it takes to look.
    count = 40_000
    corners = np.array([[-10.0, -10.0, 0.0], [10.0, -10.0, 0.0], [0.0, 10.0, 0.0]])
    vertices = np.tile(corners, (count, 1))
    faces = np.arange(3 * count).reshape(-1, 3)
    scene = {"image": {"width": 512, "height": 512}, "mesh": {"vertices": vertices, "faces": faces}}
    with pytest.raises(SceneError, match=r"^mesh: its 40,000 triangles cover 1\.\d+e\+10 pixels in all"):
        render(scene)
    geometry = transform_mesh(load_scene(scene))
    estimate = budget.raster_work(geometry.vertices_clip, geometry.faces, 512, 512)
    assert estimate == pytest.approx(count * 513 * 513, rel=1e-6)  # each box: the whole image
    # A million small triangles are fine: their boxes add up to a few screens.
    sphere = load_scene({"mesh": {"primitive": "icosphere", "subdivisions": 8}})
    geometry = transform_mesh(sphere)
    assert budget.raster_work(geometry.vertices_clip, geometry.faces, 512, 512) < 20 * 512 * 512
