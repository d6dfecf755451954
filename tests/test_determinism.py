"""Same scene, same image, bit for bit: for 1 and 2 threads, and across repeated runs in one
process, over every shading mode, both rasterizers, meshes big enough to be split into several chunks
of parallel work (triangle binning, bands, shading rows) and a scene of several objects."""

import json
import os
import subprocess
import sys

import pytest

SCRIPT = r"""
import hashlib, itertools, json, sys
import numpy as np
import raster_edu

rng = np.random.default_rng(7)
soup = {"vertices": rng.uniform(-1, 1, (300, 3)).tolist(), "faces": rng.integers(0, 300, (500, 3)).tolist()}
scenes = {
    "teapot": {"mesh": {"primitive": "teapot", "subdivisions": 6}, "camera": {"eye": [1, 1.5, 3]}},
    # 81,920 triangles: more than one binning chunk (32,768)
    "big_sphere": {"mesh": {"primitive": "icosphere", "subdivisions": 6}},
    "knot_ortho": {"mesh": {"primitive": "torus_knot"},
                   "camera": {"projection": "orthographic", "eye": [0.5, 0.5, 3]}},
    # the camera inside the soup: many faces cut at the near plane
    "soup_near": {"mesh": soup, "camera": {"eye": [0.1, 0.2, 0.3], "near": 0.05}},
    # objects of three materials and models, casting shadows on each other
    "objects": {"objects": [
        {"primitive": "teapot", "subdivisions": 4, "scale": 0.5, "translate": [-0.7, 0, 0],
         "material": {"model": "cook-torrance", "metallic": 0.5}},
        {"primitive": "icosphere", "radius": 0.4, "translate": [0.7, 0, 0], "material": {"model": "phong"}},
        {"primitive": "plane", "size": 4, "rotate_deg": [-90, 0, 0], "translate": [0, -0.5, 0],
         "material": {"model": "oren-nayar"}}],
        "camera": {"eye": [0, 1.5, 3]}, "render": {"shadows": True, "shadow_map_size": 128}},
    # colour and normal maps: per-pixel lookups with quad derivatives
    "textured": {"mesh": {"primitive": "teapot", "subdivisions": 6}, "camera": {"eye": [1, 1.5, 3]},
                 "material": {"color_map": {"pattern": "uv-test"},
                              "normal_map": {"pattern": "checker",
                                             "colors": [[0.7, 0.5, 0.9], [0.3, 0.6, 0.9]]}}},
}
variants = list(itertools.product(("lambert", "gouraud", "phong"), ("barycentric", "scanline")))
out = {}
for name, data in scenes.items():
    scene = raster_edu.load_scene({"image": {"width": 96, "height": 80}, **data})
    for shading, rasterizer in variants:
        digests = []
        for repeat in range(2):
            frame = raster_edu.render(scene, shading=shading, rasterizer=rasterizer,
                                      cull_backfaces=(name == "teapot" and shading == "phong"))
            digests.append(hashlib.sha256(
                frame.color.tobytes() + frame.depth.tobytes() + frame.face_id.tobytes()
                + frame.object_id.tobytes()).hexdigest())
            covered = int((frame.face_id >= 0).sum())
        out[f"{name}/{shading}/{rasterizer}"] = [*digests, covered]
# Anti-aliasing: per-sample coverage, the pixels' fragments and the resolve, in both rasterizers.
for name, method, samples in (("big_sphere", "msaa", 4), ("teapot", "ssaa", 4), ("knot_ortho", "msaa", 16)):
    scene = raster_edu.load_scene({"image": {"width": 96, "height": 80}, **scenes[name]})
    for rasterizer in ("barycentric", "scanline"):
        frame = raster_edu.render(scene, antialiasing=method, samples=samples, rasterizer=rasterizer)
        digest = hashlib.sha256(frame.color.tobytes() + frame.depth.tobytes() + frame.face_id.tobytes())
        covered = int((frame.face_id >= 0).sum())
        out[f"{name}/{method}{samples}/{rasterizer}"] = [digest.hexdigest()] * 2 + [covered]
json.dump(out, sys.stdout)
"""


def run(threads: str) -> dict:
    env = {**os.environ, "NUMBA_NUM_THREADS": threads}
    result = subprocess.run(
        [sys.executable, "-c", SCRIPT], env=env, capture_output=True, text=True, check=True, timeout=600
    )
    return json.loads(result.stdout)


@pytest.mark.skipif(os.environ.get("NUMBA_DISABLE_JIT") == "1", reason="about the compiled kernels' threads")
def test_bit_identical_for_one_and_two_threads_and_repeated_runs():
    one, two = run("1"), run("2")
    assert len(one) == 6 * 6 + 3 * 2
    assert one == two
    for key, (first, second, covered) in one.items():
        assert first == second, f"{key}: a second render in the same process differs"
        assert covered > 200, f"{key}: the scene shows too little to test anything"
    # The two rasterizers draw the same pixels with the same values.
    for key in one:
        if key.endswith("/barycentric"):
            assert one[key] == one[key.replace("barycentric", "scanline")]
    # The digests do depend on the scene (a broken hash or an empty frame would not).
    assert len({value[0] for value in one.values()}) >= 12
