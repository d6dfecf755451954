"""raster_edu's anti-aliasing against OpenGL's own MSAA (moderngl on Mesa's llvmpipe, 4 samples).

Per sample: the face every sample of every pixel keeps after the depth test, read back from a
multisampled texture (:mod:`raster_edu.checks.opengl_samples`) — the sample positions, the fill
rule at each sample and the per-sample depth test all have to agree. Resolved: the reference
renderer draws into a multisampled framebuffer and lets OpenGL resolve it; OpenGL, too, shades
each triangle once per pixel at the pixel centre (no ``centroid``) and averages the samples.
"""

import numpy as np
import pytest

import raster_edu
from raster_edu import load_scene
from raster_edu.raster.rasterize import visible_samples
from raster_edu.render import transform_mesh
from tests.test_opengl import MAX_OFF_FRACTION, TOLERANCE, _opengl_or_skip

W, H = 96, 80
MESHES = {
    "icosphere": {"primitive": "icosphere", "subdivisions": 3},
    "teapot": {"primitive": "teapot"},
    "torus_knot": {"primitive": "torus_knot"},
    # a grid seen at a slant: long shared edges that cross many samples
    "plane": {"primitive": "plane", "size": 2.0, "subdivisions": 7, "rotate_deg": [-60.0, 0.0, 30.0]},
}


def _scene(mesh: str, **render_keys) -> dict:
    return {
        "image": {"width": W, "height": H, "background": [0.1, 0.15, 0.2]},
        "mesh": MESHES[mesh],
        "camera": {"eye": [1.0, 1.5, 3.0]},
        "render": {"antialiasing": "msaa", "samples": 4, **render_keys},
    }


@pytest.mark.parametrize("mesh", MESHES)
def test_every_sample_keeps_the_face_opengl_keeps(mesh):
    _opengl_or_skip()
    from raster_edu.checks.opengl_samples import opengl_sample_faces

    geometry = transform_mesh(load_scene(_scene(mesh)))
    ours = visible_samples(geometry.vertices_clip, geometry.faces, W, H, samples=4)[0].face_id
    theirs = opengl_sample_faces(geometry.vertices_clip, geometry.faces, W, H, samples=4)
    assert np.array_equal(ours >= 0, theirs >= 0)  # coverage: exactly
    # Which face: two faces at (nearly) one depth may go either way in float32 versus float64.
    assert np.count_nonzero(ours != theirs) <= 2
    partly = np.any(ours >= 0, axis=0) & np.any(ours < 0, axis=0)
    assert partly.sum() > 20  # the silhouette's pixels are covered by some samples only


def test_opengl_sample_positions_are_direct3ds():
    # A right edge at window x = 10.3 reaches only sample 2 (x = 10.125) of column 10; a top
    # edge at y = 12.3 only sample 3 (y = 12.125 in the window, 0.875 down from the pixel top).
    _opengl_or_skip()
    from raster_edu.checks.opengl_samples import opengl_sample_faces
    from tests.test_rasterize import window_to_clip

    clip = window_to_clip([[2, 2], [10.3, 2], [10.3, 12.3], [2, 12.3]], 20, 16)
    faces = np.array([[0, 1, 2], [0, 2, 3]])
    covered = opengl_sample_faces(clip, faces, 20, 16, samples=4) >= 0
    row = 16 - 1 - 12
    assert covered[:, row + 1, 10].tolist() == [False, False, True, False]
    assert covered[:, row, 5].tolist() == [False, False, False, True]


@pytest.mark.parametrize("mesh", ["icosphere", "teapot", "torus_knot"])
@pytest.mark.parametrize("shading", ["flat", "gouraud", "phong"])
def test_resolved_colours_match_opengls_msaa(mesh, shading):
    _opengl_or_skip()
    from raster_edu.checks.opengl import render_reference

    scene = _scene(mesh, shading=shading, gamma="srgb")
    ours = raster_edu.render(scene)
    theirs, _ = render_reference(scene)
    off = np.abs(ours.color - theirs).max(axis=2) > TOLERANCE
    assert off.mean() < MAX_OFF_FRACTION
    # Anti-aliasing changed the silhouette: against the plain frame the difference is large.
    plain = raster_edu.render(scene, antialiasing="none")
    assert np.abs(plain.color - theirs).max() > 0.1
