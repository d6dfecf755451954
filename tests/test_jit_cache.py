"""The kernel cache folder follows the sources: any edit anywhere in the package selects a new one.

Numba's own cache checks only the file that defines a kernel, so an edited helper in another
module (a reflection model inlined into a shading kernel) would leave stale machine code in use.
These tests work on a temporary copy of the package, so the real sources are never touched.
"""

import importlib.util
import shutil
from pathlib import Path

import pytest

import raster_edu

PACKAGE = Path(raster_edu.__file__).resolve().parent


@pytest.fixture
def package_copy(tmp_path, monkeypatch):
    """A copy of the package and its jit_cache module loaded from there (under another name)."""
    copy = tmp_path / "raster_edu"
    shutil.copytree(PACKAGE, copy, ignore=shutil.ignore_patterns("__pycache__"))
    spec = importlib.util.spec_from_file_location("raster_edu_copy_jit_cache", copy / "jit_cache.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    monkeypatch.setenv("NUMBA_CACHE_DIR", str(tmp_path / "cache"))
    return copy, module


def test_an_identical_copy_selects_the_same_folder(package_copy):
    copy, module = package_copy
    assert module.PACKAGE_DIR == copy
    assert module.cache_folder() == module.cache_folder()
    # Same file names and contents as the real package, so the same hash.
    assert module.source_hash() == raster_edu.jit_cache.source_hash()


@pytest.mark.parametrize("edited", ["reflection.py", "shading.py", "rasterize.py"])
def test_editing_any_source_file_selects_a_new_folder(package_copy, edited):
    copy, module = package_copy
    before = module.cache_folder()
    path = copy / edited
    path.write_text(path.read_text(encoding="utf-8") + "\n# an edit\n", encoding="utf-8")
    after = module.cache_folder()
    assert after != before
    assert after.parent == before.parent  # same root, only the hashed name differs


def test_a_new_source_file_selects_a_new_folder(package_copy):
    copy, module = package_copy
    before = module.cache_folder()
    (copy / "new_helper.py").write_text("X = 1\n", encoding="utf-8")
    assert module.cache_folder() != before


def test_non_python_files_do_not_matter(package_copy):
    copy, module = package_copy
    before = module.cache_folder()
    (copy / "notes.txt").write_text("not code\n", encoding="utf-8")
    assert module.cache_folder() == before


def test_the_folder_lives_under_numba_cache_dir(package_copy, tmp_path):
    _, module = package_copy
    folder = module.cache_folder()
    assert folder.parent == tmp_path / "cache" / "raster_edu"
    assert folder.name == f"numba-{module.source_hash()}"
