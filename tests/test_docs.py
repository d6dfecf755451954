"""The documentation's generated pages follow the code: every lesson, scene, model and key."""

import re
import sys
from pathlib import Path

import pytest

from raster_edu.scene.choices import MODELS
from raster_edu.scene.schema import DEFAULTS
from raster_edu.teaching.course import lessons

DOCS = Path(__file__).resolve().parent.parent / "docs"
sys.path.insert(0, str(DOCS / "_ext"))


def test_every_reflection_model_is_in_the_api_reference():
    api = (DOCS / "reference" / "api.md").read_text(encoding="utf-8")
    documented = set(re.findall(r"autofunction:: raster_edu\.shade\.reflection\.(\w+)", api))
    for model in MODELS:
        assert model.replace("-", "_") in documented or f"{model.replace('-', '_')}_brdf" in documented, model


def test_every_lesson_becomes_a_page_with_its_downloads(tmp_path, monkeypatch):
    lesson_pages = pytest.importorskip("lesson_pages")
    monkeypatch.setattr(lesson_pages, "OUT", tmp_path)
    lesson_pages.write_lesson_pages(None)
    found = lessons()
    assert found
    for lesson in found:
        page = (tmp_path / lesson.path.name).read_text(encoding="utf-8")
        original = lesson.path.read_text(encoding="utf-8")
        # The page is the lesson with two cells added (the downloads, the hidden inline switch).
        start = page.index("# %% [markdown]\n# Download this lesson")
        end = page.index('get_ipython().run_line_magic("matplotlib", "inline")\n\n') + 54
        assert page[:start] + page[end:] == original
        assert f"{{download}}`{lesson.path.stem}.py" in page and f"{lesson.path.stem}.ipynb" in page
        assert (tmp_path / "_files" / lesson.path.name).read_text(encoding="utf-8") == original
        assert (tmp_path / "_files" / f"{lesson.path.stem}.ipynb").is_file()
    index = (tmp_path / "index.rst").read_text(encoding="utf-8")
    assert all(f"   {lesson.path.stem}\n" in index for lesson in found)


def test_the_scene_reference_lists_every_key_with_what_load_scene_accepts(tmp_path, monkeypatch):
    scene_reference = pytest.importorskip("scene_reference")
    monkeypatch.setattr(scene_reference, "OUT", tmp_path / "scene_file.rst")
    scene_reference.write_scene_reference(None)
    page = (tmp_path / "scene_file.rst").read_text(encoding="utf-8")
    for section, keys in DEFAULTS.items():
        if isinstance(keys, dict):
            for key in keys:
                assert f"``{key}``" in page, f"{section}.{key}"
    # Ranges come from load_scene's own messages: image sides 1..8192, m in (0, 1].
    assert "between 1 and 8192" in page
    assert re.search(r"``m``\n     - number\n     - ``0.3``\n     - > 0, ≤ 1", page)
    assert "one of ``barycentric``, ``scanline``" in page
