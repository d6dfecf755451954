"""raster_edu against OpenGL (moderngl on Mesa's EGL, llvmpipe where there is no GPU).

Both renderers draw the same float32 clip-space vertices (see :mod:`raster_edu.checks.opengl`), so the
coverage must agree exactly — same fixed-point snap, same top-left rule — and the colours may
differ only by float32 versus float64 rounding in the lighting equation. The bar, per scene:
no pixel differs in coverage, and fewer than 0.05 % of pixels differ by more than 2/255.
"""

import itertools

import numpy as np
import pytest

import raster_edu
from raster_edu.checks.opengl import OpenGLUnavailable, render_reference

WIDTH, HEIGHT = 160, 120
TOLERANCE = 2.0 / 255.0
MAX_OFF_FRACTION = 0.0005  # 0.05 % of the pixels


def _opengl_or_skip():
    from raster_edu.checks.opengl import context

    try:
        context()
    except OpenGLUnavailable as error:
        pytest.skip(f"no OpenGL reference on this machine: {error}")


# The plane spans 99 x 99 world units in 11 steps of 9, seen so that one world unit is one pixel
# and (0, 0) lies on a pixel corner: every vertex sits exactly on a pixel centre (x = i − 79.5),
# and the grid's diagonals pass through pixel centres too, so the fill rule decides many pixels.
PLANE_HALF_HEIGHT = HEIGHT / 2
PLANE_EYE_DISTANCE = PLANE_HALF_HEIGHT / np.tan(np.radians(45.0) / 2)

MESHES = {
    "icosphere": ({"primitive": "icosphere", "subdivisions": 3}, [0.0, 0.4, 3.0], 2.4),
    "teapot": ({"primitive": "teapot", "subdivisions": 6}, [0.0, 1.6, 4.2], 2.8),
    "cube": ({"primitive": "cube", "size": 1.2, "rotate_deg": [30.0, 40.0, 0.0]}, [0.0, 0.0, 3.5], 2.6),
    "torus_knot": ({"primitive": "torus_knot", "segments": 96, "sides": 12}, [0.0, 0.0, 3.0], 2.4),
    "plane_on_pixel_centres": (
        {"primitive": "plane", "size": 99.0, "subdivisions": 11},
        [0.0, 0.0, PLANE_EYE_DISTANCE],
        float(HEIGHT),
    ),
}


def _scene(mesh: str, projection: str, model: str) -> dict:
    spec, eye, ortho_height = MESHES[mesh]
    far_light = mesh == "plane_on_pixel_centres"
    return {
        "image": {"width": WIDTH, "height": HEIGHT, "background": [0.1, 0.15, 0.2]},
        "camera": {
            "eye": eye,
            "target": [0.0, 0.0, 0.0],
            "projection": projection,
            "fov_y": 45.0,
            "height": ortho_height,
            "near": 0.5,
            "far": 400.0 if far_light else 20.0,
        },
        "mesh": dict(spec),
        "material": {"color": [0.8, 0.35, 0.2], "ks": 0.6, "shininess": 24.0},
        "lights": [
            {"type": "ambient", "intensity": 0.3},
            {
                "type": "point",
                "position": [40.0, 50.0, 120.0] if far_light else [2.0, 2.0, 3.0],
                "attenuation": [1.0, 0.0, 0.0] if far_light else [0.8, 0.1, 0.02],
            },
            {"type": "directional", "direction": [-1.0, -0.3, -0.5], "color": [0.4, 0.5, 0.9]},
        ],
        "render": {"model": model},
    }


CASES = list(
    itertools.product(
        ("lambert", "gouraud", "phong"),
        ("phong", "blinn-phong"),
        MESHES,
        (False, True),
        ("perspective", "orthographic"),
        ("perspective", "affine"),
    )
)


@pytest.mark.parametrize(("shading", "model", "mesh", "cull", "projection", "interpolation"), CASES)
def test_matches_opengl(shading, model, mesh, cull, projection, interpolation):
    _opengl_or_skip()
    scene = raster_edu.load_scene(_scene(mesh, projection, model))
    # Gamma alternates with the interpolation so that both encodings meet every other axis.
    gamma = 1.0 if interpolation == "perspective" else "srgb"
    settings = {"shading": shading, "cull_backfaces": cull, "interpolation": interpolation, "gamma": gamma}
    frame = raster_edu.render(scene, **settings)
    color_gl, covered_gl = render_reference(scene, **settings)

    covered = frame.face_id >= 0
    assert covered.any(), "the scene must show the mesh"
    mismatch = np.argwhere(covered != covered_gl)
    assert len(mismatch) == 0, f"{len(mismatch)} pixels differ in coverage, first (row, col): {mismatch[:5]}"

    off = np.abs(frame.color.astype(np.float64) - color_gl).max(axis=2) > TOLERANCE
    assert off.sum() < MAX_OFF_FRACTION * WIDTH * HEIGHT, (
        f"{off.sum()} pixels differ by more than 2/255 (max {np.abs(frame.color - color_gl).max():.4f})"
    )


def test_plane_vertices_lie_on_pixel_centres():
    """The tie-breaking scene really puts its vertices on pixel centres (else it tests nothing)."""
    scene = raster_edu.load_scene(_scene("plane_on_pixel_centres", "orthographic", "phong"))
    from raster_edu.render import transform_mesh

    clip = transform_mesh(scene).vertices_clip
    x_window = (clip[:, 0] / clip[:, 3] + 1.0) * WIDTH / 2
    y_window = (clip[:, 1] / clip[:, 3] + 1.0) * HEIGHT / 2
    np.testing.assert_allclose(x_window % 1.0, 0.5, atol=1e-4)
    np.testing.assert_allclose(y_window % 1.0, 0.5, atol=1e-4)


def test_cross_check_detects_a_coverage_error():
    """The comparison is sharp: one pixel's worth of shift shows up as coverage differences."""
    _opengl_or_skip()
    scene = raster_edu.load_scene(_scene("cube", "perspective", "phong"))
    frame = raster_edu.render(scene)
    _, covered_gl = render_reference(scene)
    shifted = np.roll(frame.face_id >= 0, 1, axis=1)
    assert (shifted != covered_gl).sum() > 10
