"""Without moderngl the OpenGL cross-checks skip (they do not fail)."""

import os
import subprocess
import sys
from pathlib import Path

import pytest

from raster_edu.checks import opengl

TESTS = Path(__file__).resolve().parent


@pytest.fixture
def no_moderngl(monkeypatch):
    """``import moderngl`` fails, as on a machine without it; the cached context is forgotten."""
    monkeypatch.setitem(sys.modules, "moderngl", None)  # None in sys.modules: ImportError
    opengl.context.cache_clear()
    yield
    opengl.context.cache_clear()


def test_the_reference_renderer_says_opengl_is_unavailable(no_moderngl):
    with pytest.raises(opengl.OpenGLUnavailable, match="moderngl is not installed"):
        opengl.ReferenceRenderer({"image": {"width": 8, "height": 8}})
    with pytest.raises(opengl.OpenGLUnavailable):
        opengl.render_reference({"image": {"width": 8, "height": 8}})


def test_the_cross_check_files_skip_without_moderngl(tmp_path):
    # A moderngl that cannot be imported, first on the path of a fresh pytest.
    (tmp_path / "moderngl.py").write_text("raise ImportError('moderngl is not installed here')\n")
    env = {**os.environ, "PYTHONPATH": os.pathsep.join([str(tmp_path), os.environ.get("PYTHONPATH", "")])}
    files = [str(TESTS / "test_opengl_lights.py"), str(TESTS / "test_opengl_models.py")]
    result = subprocess.run(
        [sys.executable, "-m", "pytest", "-o", "addopts=", "-q", "-p", "no:cacheprovider", *files],
        capture_output=True,
        text=True,
        env=env,
        cwd=tmp_path,
    )
    summary = result.stdout.strip().splitlines()[-1]
    assert result.returncode == 0, result.stdout[-2000:]
    # Every test that needs a context skips (one checks only raster_edu's side and passes).
    assert "skipped" in summary and "failed" not in summary and "error" not in summary, summary
    assert int(summary.split(" skipped")[0].split()[-1]) >= 40, summary
