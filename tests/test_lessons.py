"""Every lesson runs as a notebook at a small size, checks its own exercises, writes its figures
and shows every one of them in the notebook."""

import json
import re

import numpy as np
import pytest
from PIL import Image

from raster_edu import render
from raster_edu.cli import main
from raster_edu.core.mistakes import check_mistakes
from raster_edu.teaching import course
from raster_edu.teaching.animation import turntable, turntable_frames

LESSONS = course.lessons()


def test_the_lessons_are_numbered_in_order():
    numbers = [int(lesson.number) for lesson in LESSONS]
    assert numbers == sorted(set(numbers)) and numbers[0] == 1
    assert set(range(1, 15)) | {15, 16, 17} <= set(numbers)  # 13, 14: radiometry, HDR; 15-17: ray tracing
    assert all(lesson.title.startswith(f"Lesson {lesson.number}:") for lesson in LESSONS)


def _saves(lesson) -> int:
    """How many figures the lesson's source saves (one ``lesson.save(`` call each)."""
    return len(re.findall(r"^\s*lesson\.save\(", lesson.path.read_text(encoding="utf-8"), flags=re.MULTILINE))


def _execute(notebook_path, out, monkeypatch):
    """Run a notebook in a fresh kernel (which inherits this process's environment)."""
    nbclient = pytest.importorskip("nbclient")
    nbformat = pytest.importorskip("nbformat")
    monkeypatch.setenv(course.SIZE_VARIABLE, "48")
    monkeypatch.setenv(course.OUT_VARIABLE, str(out))
    notebook = nbformat.read(notebook_path, as_version=4)
    client = nbclient.NotebookClient(notebook, timeout=600, resources={"metadata": {"path": str(out)}})
    client.execute()
    return [output for cell in notebook.cells if cell.cell_type == "code" for output in cell.outputs]


@pytest.mark.parametrize("lesson", LESSONS, ids=[lesson.path.stem for lesson in LESSONS])
def test_lesson_as_a_notebook_shows_and_writes_every_figure(lesson, tmp_path, monkeypatch):
    outputs = _execute(course.export_ipynb(lesson, tmp_path), tmp_path, monkeypatch)
    shown = [output for output in outputs if "image/png" in output.get("data", {})]
    assert _saves(lesson) >= 1, "a lesson must save at least one figure"
    assert len(shown) >= _saves(lesson)
    assert not [output for output in outputs if output.output_type == "error"]
    stderr = "".join(output.get("text", "") for output in outputs if output.get("name") == "stderr")
    assert "Warning" not in stderr and "Traceback" not in stderr, stderr
    written = sorted(tmp_path.glob(f"{lesson.number}_*.png"))
    assert len(written) == _saves(lesson)
    for path in written:
        with Image.open(path) as image:
            pixels = np.asarray(image.convert("L"))
        assert image.size[0] >= 200 and image.size[1] >= 150
        assert pixels.std() > 5, f"{path.name} looks blank"


def test_export_ipynb_keeps_the_cells(tmp_path):
    path = course.export_ipynb(course.find(5), tmp_path)
    notebook = json.loads(path.read_text())
    kinds = [cell["cell_type"] for cell in notebook["cells"]]
    assert kinds.count("markdown") >= 4 and kinds.count("code") >= 4
    assert "Gouraud" in "".join(notebook["cells"][0]["source"])


def test_cli_lesson_list_run_and_unknown(tmp_path, capsys):
    assert main(["lesson", "list"]) == 0
    listing = capsys.readouterr().out.splitlines()
    assert len(listing) == len(LESSONS) and listing[4].startswith("05  Lesson 05")
    assert main(["lesson", "run", "4", "--out", str(tmp_path), "--size", "48"]) == 0
    assert (tmp_path / "04_facets.png").is_file()
    assert main(["lesson", "run", "42"]) == 2
    assert "lesson: '42' not found" in capsys.readouterr().err


def test_turntable_turns_the_object(tmp_path):
    scene = {
        "image": {"width": 32, "height": 32},
        "mesh": {"primitive": "cube", "size": 1.0, "rotate_deg": [20, 0, 0]},
    }
    frames = turntable_frames(scene, frames=8)
    assert not np.array_equal(frames[0], frames[1])
    # Frame k is the scene turned by k·45° about y; frame 0 is the scene itself.
    turned = {**scene, "mesh": {**scene["mesh"], "rotate_deg": [20, 90, 0]}}
    np.testing.assert_array_equal(frames[0], render(scene).color)
    np.testing.assert_array_equal(frames[2], render(turned).color)
    path = tmp_path / "spin.gif"
    turntable(scene, path, frames=4, fps=10)  # GIF stores centiseconds
    with Image.open(path) as gif:
        assert gif.n_frames == 4 and gif.info["duration"] == 100
    with pytest.raises(ValueError, match="must end in .gif"):
        turntable(scene, tmp_path / "spin.png", frames=2)
    assert main(["turntable", "missing.toml", "-o", str(tmp_path / "x.gif")]) == 2


def test_mistake_names_are_checked():
    assert check_mistakes("no_clamp") == {"no_clamp"}
    with pytest.raises(ValueError, match="render.mistakes: typo"):
        render({"image": {"width": 8, "height": 8}}, mistakes=("typo",))


def test_no_clamp_keeps_the_sum_of_the_terms():
    # ks·S + kd·C·(N·L) + ka·C exceeds 1 at the highlight, while no term alone does.
    scene = {"image": {"width": 32, "height": 32}, "material": {"ks": 0.9, "kd": 0.8}}
    for shading in ("lambert", "gouraud", "phong"):
        wrong = render(scene, shading=shading, mistakes=("no_clamp",)).color
        terms = sum(
            render(scene, shading=shading, output=o).color for o in ("ambient", "diffuse", "specular")
        )
        np.testing.assert_allclose(wrong, terms, atol=2e-7)
        assert wrong.max() > 1.05
        if shading != "gouraud":  # Gouraud clamps at the vertices, before blending
            np.testing.assert_allclose(render(scene, shading=shading).color, np.clip(wrong, 0, 1), atol=1e-7)


def test_in_a_notebook_a_figure_a_frame_and_show_each_draw_a_png(tmp_path, monkeypatch):
    nbformat = pytest.importorskip("nbformat")
    tiny = '{"image": {"width": 24, "height": 16}}'
    cells = [
        f"from raster_edu.teaching.plotting import compare\ncompare({tiny}, values=['flat', 'phong'])",
        f"import raster_edu\nraster_edu.render({tiny})",
        f"raster_edu.show({tiny}, shading='gouraud')",
    ]
    notebook = nbformat.v4.new_notebook(cells=[nbformat.v4.new_code_cell(source) for source in cells])
    path = tmp_path / "look.ipynb"
    nbformat.write(notebook, path)
    outputs = _execute(path, tmp_path, monkeypatch)
    results = [output for output in outputs if output.output_type == "execute_result"]
    assert len(results) == 3 and all("image/png" in output["data"] for output in results)
    assert results[1]["data"]["text/plain"].startswith("Frame(24×16, ")
