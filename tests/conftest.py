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
def frame_bytes_per_thread_count():
    """``run(code)``: for ``NUMBA_NUM_THREADS`` 1 and 2, the bytes of the Frame ``f`` that
    ``python -c code`` makes (colour, depth, face ids), for the tests that compare frames across
    thread counts."""
    write = (
        "\nimport sys\nsys.stdout.buffer.write(f.color.tobytes() + f.depth.tobytes() + f.face_id.tobytes())\n"
    )

    def run(code: str) -> list[bytes]:
        return [
            subprocess.run(
                [sys.executable, "-c", code + write],
                env={**os.environ, "NUMBA_NUM_THREADS": threads},
                capture_output=True,
                check=True,
            ).stdout
            for threads in ("1", "2")
        ]

    return run
