"""The course where students use it: bundled scenes by name, lesson copies, short reprs, a
render as a PNG in Jupyter, the one-line look at a render, predict-then-check."""

import io

import numpy as np
import pytest
from PIL import Image

import raster_edu
from raster_edu.cli import main
from raster_edu.scene.bundled import bundled_scene, bundled_scenes
from raster_edu.teaching import course

TINY = {"image": {"width": 24, "height": 16}}


def test_an_example_scene_loads_by_name_from_any_folder(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    assert "teapot" in bundled_scenes()
    assert raster_edu.load_scene("teapot").mesh["primitive"] == "teapot"
    # A mesh file named by an example scene is found beside the scene, not in the current folder.
    assert (
        raster_edu.render(raster_edu.load_scene("area_light_shadows"), width=16, height=12).face_id.max() > 0
    )
    assert (
        main(["render", "teapot", "-o", "t.png", "--size", "32x24"]) == 0 and (tmp_path / "t.png").is_file()
    )


def test_a_file_in_the_current_folder_comes_before_an_example_scene(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    (tmp_path / "teapot").write_text("[mesh]\nprimitive = 'cube'\n")
    with pytest.raises(ValueError, match="not a scene file"):  # the local file is read, and has no .toml
        raster_edu.load_scene("teapot")
    assert bundled_scene("teapot.toml") is None and bundled_scene("../teapot") is None


def test_a_missing_scene_names_the_example_scenes():
    with pytest.raises(ValueError, match="example scenes: area_light_shadows, .*teapot"):
        raster_edu.load_scene("teapott")


def test_lesson_copy_writes_scripts_and_notebooks_and_keeps_a_students_edits(tmp_path, capsys):
    folder = tmp_path / "course"
    assert main(["lesson", "copy", str(folder), "--ipynb"]) == 0
    scripts, notebooks = sorted(folder.glob("*.py")), sorted(folder.glob("*.ipynb"))
    assert len(scripts) == len(notebooks) == len(course.lessons())
    edited = folder / course.lessons()[0].path.name
    edited.write_text("# my answers\n")
    capsys.readouterr()
    assert main(["lesson", "copy", str(folder)]) == 0
    assert edited.read_text() == "# my answers\n"
    assert f"kept {len(scripts)} file(s)" in capsys.readouterr().err
    assert main(["lesson", "copy", str(edited)]) == 2  # a file, not a folder


def test_frame_shows_itself_as_a_png_and_a_one_line_repr():
    frame = raster_edu.render(TINY)
    text = repr(frame)
    assert text.startswith("Frame(24×16, ") and "pixels covered" in text and "\n" not in text
    covered = int((frame.face_id >= 0).sum())
    assert f"{covered} of 384" in text
    with Image.open(io.BytesIO(frame._repr_png_())) as image:
        assert image.size == (24, 16)
        np.testing.assert_array_equal(np.asarray(image), np.round(frame.color * 255).astype(np.uint8))


def test_scene_repr_is_one_line():
    text = repr(raster_edu.load_scene("teapot"))
    assert text == "Scene(512×384, mesh teapot, phong shading, blinn-phong model, lights: ambient, point)"


def test_show_draws_a_render_or_a_frame():
    figure = raster_edu.show(TINY, shading="gouraud")
    (ax,) = figure.axes
    assert ax.images[0].get_array().shape == (16, 24, 3) and ax.get_xlabel() == "column"
    frame = raster_edu.render(TINY)
    np.testing.assert_array_equal(frame.show().axes[0].images[0].get_array(), frame.color)


def test_predict_then_check(capsys):
    assert course.predict("E", None, 11) is None
    assert "write your prediction" in capsys.readouterr().out
    assert course.predict("E", 11, 11) is True
    assert course.predict("E", 12, 11) is False
    assert "not quite, the renderer gives 11" in capsys.readouterr().out
    assert course.predict("edges", [True, False], [True, False]) is True


def test_outside_a_notebook_nothing_is_displayed():
    from raster_edu.teaching.plotting import register_notebook_display

    assert register_notebook_display() is False
