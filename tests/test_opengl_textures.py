"""raster_edu's texture sampling against OpenGL's texture unit (moderngl on llvmpipe).

The same pyramid (raster_edu's, uploaded level by level as float32), the same texture
coordinates (computed in float32 from the pixel centre by one projective map, as the shader
does), OpenGL's filter and wrap set to the material's. Nearest and bilinear agree to float32
rounding; trilinear within TRILINEAR_TOLERANCE, because the level of detail is partly left to
the implementation (measured on llvmpipe: median 0.005, largest 0.022 on a texture of uniform
random values in [0, 1]). Through a whole scene, OpenGL also interpolates the UVs itself (in
float32): bilinear lookups there agree within 2/255, as the other OpenGL cross-checks' colours do.
"""

import numpy as np
import pytest

from raster_edu.checks.opengl import OpenGLUnavailable
from raster_edu.shade import textures
from raster_edu.shade.textures import BILINEAR, CLAMP, NEAREST, REPEAT, TRILINEAR

SIZE = 48
ROUNDING = 5e-5  # float32 u·w of a coordinate a few turns out: about 1e-5 of a texel
TRILINEAR_TOLERANCE = 0.05
TRILINEAR_MEDIAN = 0.01
# Minifies by 2 to 6 texels per pixel across the window, the texture repeated a few times.
UV_OF_WINDOW = np.array([[0.05, 0.01, 0.1], [0.002, 0.04, -0.2], [0.006, 0.012, 1.0]])
IMAGE = np.random.default_rng(3).random((64, 64, 3))


@pytest.fixture(scope="module")
def gl_textures():
    try:
        from raster_edu.checks import opengl_textures

        opengl_textures.context()
    except OpenGLUnavailable as error:
        pytest.skip(f"no OpenGL reference on this machine: {error}")
    return opengl_textures


def ours(table, filter_mode, wrap):
    """raster_edu's lookups at the same float32 coordinates, with 2×2-quad derivatives."""
    x, y = np.meshgrid(np.arange(SIZE) + 0.5, np.arange(SIZE) + 0.5)
    q = np.einsum(
        "ij,jhw->ihw", UV_OF_WINDOW.astype(np.float32), np.stack([x, y, np.ones_like(x)]).astype(np.float32)
    )
    u, v = (q[:2] / q[2]).astype(np.float64)
    out = np.empty((SIZE, SIZE, 3))
    for row in range(SIZE):
        for col in range(SIZE):
            left, bottom = col - col % 2, row - row % 2
            dudx, dvdx = u[row, left + 1] - u[row, left], v[row, left + 1] - v[row, left]
            dudy, dvdy = u[bottom + 1, col] - u[bottom, col], v[bottom + 1, col] - v[bottom, col]
            out[row, col] = textures.sample(
                table, 0, filter_mode, wrap, u[row, col], v[row, col], dudx, dvdx, dudy, dvdy
            )
    return out, u * 64, v * 64


@pytest.mark.parametrize("wrap", [REPEAT, CLAMP], ids=["repeat", "clamp"])
@pytest.mark.parametrize(
    "filter_mode", [NEAREST, BILINEAR, TRILINEAR], ids=["nearest", "bilinear", "trilinear"]
)
def test_lookups_match_opengl(gl_textures, filter_mode, wrap):
    table = textures.pack_textures([[IMAGE, None, None]], [(filter_mode, wrap)])
    reference = gl_textures.gl_lookups(table, 0, filter_mode, wrap, UV_OF_WINDOW, SIZE, SIZE)
    mine, x_texels, y_texels = ours(table, filter_mode, wrap)
    difference = np.abs(mine - reference).max(axis=2)
    if filter_mode == TRILINEAR:
        assert difference.max() < TRILINEAR_TOLERANCE and np.median(difference) < TRILINEAR_MEDIAN
        return
    if filter_mode == NEAREST:
        # A coordinate within rounding of a texel edge may land in either texel: only there.
        on_edge = (
            np.minimum(np.abs(x_texels - np.round(x_texels)), np.abs(y_texels - np.round(y_texels)))
            < ROUNDING * 64
        )
        assert np.all(difference[~on_edge] < 1e-6) and on_edge.mean() < 0.01
    else:
        assert difference.max() < ROUNDING


def _floor_scene(tmp_path, filter_name):
    """A plane seen at a slant, lit so that its colour is the texel itself (ka = 1 under a white
    ambient light, no diffuse or specular), textured with a random image file."""
    from PIL import Image

    pixels = (np.random.default_rng(7).random((32, 32, 3)) * 255).astype(np.uint8)
    Image.fromarray(pixels).save(tmp_path / "noise.png")
    return {
        "image": {"width": 96, "height": 64},
        "camera": {"eye": [0.0, 1.2, 3.0], "target": [0.0, -0.4, 0.0], "fov_y": 50.0},
        "mesh": {
            "primitive": "plane",
            "size": 6.0,
            "rotate_deg": [-80.0, 10.0, 0.0],
            "translate": [0, -0.5, 0],
        },
        "material": {
            "color": [1.0, 1.0, 1.0],
            "ka": 1.0,
            "kd": 0.0,
            "ks": 0.0,
            "color_map": "noise.png",
            "texture_filter": filter_name,
        },
        "lights": [{"type": "ambient", "intensity": 1.0}],
        "render": {"shading": "phong", "model": "lambert", "gamma": 1.0},
    }


@pytest.mark.parametrize("filter_name", ["nearest", "bilinear", "trilinear"])
def test_a_textured_plane_matches_opengl(gl_textures, tmp_path, filter_name):
    import raster_edu
    from raster_edu.render import scene_textures

    scene = raster_edu.load_scene(_floor_scene(tmp_path, filter_name), base_dir=tmp_path)
    frame = raster_edu.render(scene)
    reference = gl_textures.gl_textured_scene(scene, scene_textures(scene).table)
    drawn = frame.face_id >= 0
    assert np.array_equal(drawn, reference[..., 0] >= 0)  # the same coverage
    difference = np.abs(frame.color - reference).max(axis=2)[drawn]
    if filter_name == "trilinear":
        assert difference.max() < TRILINEAR_TOLERANCE * 2 and np.median(difference) < TRILINEAR_MEDIAN
    elif filter_name == "bilinear":
        # OpenGL interpolates the UVs in float32 from its own plane equations: the lookups
        # differ by that rounding times the texture's contrast, well inside the 2/255 of the
        # other OpenGL cross-checks.
        assert difference.max() < 2.0 / 255.0 and np.median(difference) < 1e-3
    else:  # a UV within float32 rounding of a texel edge may pick the neighbour
        assert np.mean(difference > 1e-6) < 0.005
