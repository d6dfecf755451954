"""Shared test set-up: a headless matplotlib backend, small scenes, the OpenGL reference."""

import os
import subprocess
import sys

import pytest

os.environ.setdefault("MPLBACKEND", "Agg")


@pytest.fixture(scope="module")
def gl():
    """The OpenGL reference's ``render_reference``; the test is skipped where no OpenGL 3.3
    context can be made."""
    from raster_edu.checks.opengl import OpenGLUnavailable, render_reference

    try:
        render_reference({"image": {"width": 8, "height": 8}})
    except OpenGLUnavailable as error:
        pytest.skip(f"no OpenGL 3.3 context for the reference renderer: {error}")
    return render_reference


@pytest.fixture
def output_with_threads():
    """``run(code, threads)``: what ``python -c code`` writes to its standard output (bytes) with
    ``NUMBA_NUM_THREADS = threads``, for the tests that compare frames across thread counts."""

    def run(code: str, threads: str) -> bytes:
        env = {**os.environ, "NUMBA_NUM_THREADS": threads}
        return subprocess.run([sys.executable, "-c", code], env=env, capture_output=True, check=True).stdout

    return run
