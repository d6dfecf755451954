"""The kernel cache folder follows the kernel sources: an edit there selects a new one.

Numba's own cache checks only the file that defines a kernel, so an edited helper in another
module (a reflection model inlined into a shading kernel) would leave stale machine code in use.
An edit in the teaching layer, which compiles no kernel, must not throw the cache away.
These tests work on a temporary copy of the package, so the real sources are never touched.
"""

import importlib.util
import os
import shutil
import time
from pathlib import Path

import pytest

import raster_edu

PACKAGE = Path(raster_edu.__file__).resolve().parent


@pytest.fixture
def package_copy(tmp_path, monkeypatch):
    """A copy of the package and its jit_cache module loaded from there (under another name)."""
    copy = tmp_path / "raster_edu"
    shutil.copytree(PACKAGE, copy, ignore=shutil.ignore_patterns("__pycache__"))
    spec = importlib.util.spec_from_file_location("raster_edu_copy_jit_cache", copy / "core" / "jit_cache.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    monkeypatch.setenv("NUMBA_CACHE_DIR", str(tmp_path / "cache"))
    return copy, module


def test_an_identical_copy_selects_the_same_folder(package_copy):
    copy, module = package_copy
    assert module.PACKAGE_DIR == copy
    assert module.cache_folder() == module.cache_folder()
    # Same file names and contents as the real package, so the same hash.
    assert module.source_hash() == raster_edu.core.jit_cache.source_hash()


@pytest.mark.parametrize(
    "edited",
    ["shade/reflection.py", "shade/shading.py", "raster/rasterize.py", "core/workers.py", "render.py"],
)
def test_editing_a_kernel_source_selects_a_new_folder(package_copy, edited):
    copy, module = package_copy
    before = module.cache_folder()
    path = copy / edited
    path.write_text(path.read_text(encoding="utf-8") + "\n# an edit\n", encoding="utf-8")
    after = module.cache_folder()
    assert after != before
    assert after.parent == before.parent  # same root, only the hashed name differs


@pytest.mark.parametrize("edited", ["teaching/plotting.py", "checks/opengl.py", "cli.py"])
def test_editing_the_teaching_layer_keeps_the_folder(package_copy, edited):
    copy, module = package_copy
    before = module.cache_folder()
    path = copy / edited
    path.write_text(path.read_text(encoding="utf-8") + '\n"""a docstring edit"""\n', encoding="utf-8")
    assert module.cache_folder() == before


def test_a_new_kernel_source_file_selects_a_new_folder(package_copy):
    copy, module = package_copy
    before = module.cache_folder()
    (copy / "shade" / "new_helper.py").write_text("X = 1\n", encoding="utf-8")
    assert module.cache_folder() != before


def test_non_python_files_do_not_matter(package_copy):
    copy, module = package_copy
    before = module.cache_folder()
    (copy / "shade" / "notes.txt").write_text("not code\n", encoding="utf-8")
    assert module.cache_folder() == before


def test_the_folder_lives_under_numba_cache_dir(package_copy, tmp_path):
    _, module = package_copy
    folder = module.cache_folder()
    assert folder.parent == tmp_path / "cache" / "raster_edu"
    assert folder.name == f"numba-{module.source_hash()}"


def test_old_folders_are_pruned_and_recent_ones_kept(package_copy, tmp_path):
    _, module = package_copy
    root = tmp_path / "cache" / "raster_edu"
    old, recent = root / "numba-0000000000000000", root / "numba-1111111111111111"
    for folder in (old, recent):
        folder.mkdir(parents=True)
        (folder / "kernel.nbi").write_bytes(b"x")
    long_ago = time.time() - (module.PRUNE_AFTER_DAYS + 1) * 86400
    os.utime(old, (long_ago, long_ago))
    current = module.configure()
    assert current.is_dir()
    assert not old.exists()
    assert recent.exists()  # another checkout may still be using it
