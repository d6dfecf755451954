"""OpenGL cross-check of the physically based models: raster_edu against moderngl/llvmpipe
running GLSL written separately from the papers (raster_edu/checks/glsl/lighting.glsl), same float32 clip
vertices. No coverage differences; under 0.1 % of pixels off by more than 2/255."""

import numpy as np
import pytest

from raster_edu.checks.opengl import render_reference
from raster_edu.render import render

SCENE = {
    "image": {"width": 96, "height": 96, "background": [0.1, 0.1, 0.1]},
    "lights": [
        {"type": "ambient", "intensity": 0.3},
        {"type": "point", "position": [2.0, 2.0, 3.0]},
        {"type": "directional", "direction": [1.0, 0.5, -1.0], "color": [0.4, 0.5, 1.0]},
    ],
}
CASES = {
    "cook-torrance-ggx": (
        "cook-torrance",
        {"roughness": 0.25, "distribution": "ggx", "geometry": "smith-ggx", "ks": 1.0, "ior": 1.6},
    ),
    "cook-torrance-beckmann-pi-metal": (
        "cook-torrance",
        {"roughness": 0.4, "denominator": "pi", "metallic": 0.7, "color": [0.9, 0.7, 0.3]},
    ),
    "oren-nayar": ("oren-nayar", {"sigma": 0.8, "kd": 0.9}),
    "ward": ("ward", {"alpha_x": 0.08, "alpha_y": 0.35, "tangent_axis": [0.0, 1.0, 1.0]}),
    "lafortune-defaults": ("lafortune", {}),
    "lafortune-anisotropic-retro": (
        "lafortune",
        {"lobes": [[-1.2, -0.6, 1.0, 12.0], [0.9, 0.9, 0.9, 6.0]], "tangent_axis": [1, 1, 0], "ks": 0.8},
    ),
    "torrance-sparrow-defaults": ("torrance-sparrow", {}),
    "torrance-sparrow-rough-ior": ("torrance-sparrow", {"roughness": 0.6, "ior": 2.2, "ks": 1.0}),
}


@pytest.mark.parametrize("case", list(CASES))
@pytest.mark.parametrize("shading", ["lambert", "gouraud", "phong"])
def test_matches_opengl(gl, case, shading):
    model, material = CASES[case]
    scene = {**SCENE, "material": material, "render": {"model": model, "shading": shading}}
    ours = render(scene)
    theirs, covered = render_reference(scene)
    np.testing.assert_array_equal(ours.face_id >= 0, covered)
    off = np.abs(ours.color.astype(np.float64) - theirs).max(axis=2) > 2 / 255
    assert off.mean() < 0.001, f"{off.sum()} pixels off by more than 2/255"
    # the scene really exercises the model: a lit sphere, not a black disc
    assert ours.color[covered].max() > 0.5
