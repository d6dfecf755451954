"""The rasterizer and shading tests again, with every kernel compiled bounds-checked.

Numba does not check array indices: an index one past the end reads or writes whatever memory is
there. With ``NUMBA_BOUNDSCHECK=1`` every index is checked and a bad one raises IndexError, so
running the kernel tests that way proves that none of them ever indexes out of bounds. The
checked kernels go to a separate cache folder, so they never mix with the fast ones.
"""

import os
import re
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent

# A focused subset: the rasterizer (clipping, both rasterizers, the reference), every shading
# mode, reflection model, light type and output view, shadow maps, and the degenerate cases
# where an index is most likely to go wrong.
SUBSET = [
    "tests/test_rasterize.py",
    "tests/test_reference_stages.py",
    "tests/test_render.py::test_shading_modes_match_the_numpy_reference",
    "tests/test_render.py::test_camera_inside_the_view_of_a_big_floor_clips_at_the_near_plane",
    "tests/test_render.py::test_head_on_and_45_degree_directional_light",
    "tests/test_degenerate.py",
    "tests/test_properties.py::test_rasterize_any_clip_coordinates",
    "tests/test_watertight.py::test_random_convex_meshes",
    "tests/test_lighting.py",
    "tests/test_shadows.py",
    "tests/test_shadow_volumes.py::test_a_box_counts_one_where_the_surface_is_inside_it",
    "tests/test_shadow_volumes.py::test_z_pass_loses_a_volume_the_near_plane_cuts_and_z_fail_does_not",
    "tests/test_shadow_volumes.py::test_shadows_match_a_ray_cast_against_the_same_triangles",
    "tests/test_views.py",
    "tests/test_texture_shading.py",
    "tests/test_reflection.py::test_every_model_renders_in_every_shading_mode",
    # the ray tracer: the BVH build and traversal, mirrors, glass, shadow rays, several objects
    "tests/test_bvh.py",
    "tests/test_raytrace.py::test_a_mirror_shows_what_rasterizing_the_mirrored_object_shows",
    "tests/test_raytrace.py::test_total_internal_reflection_starts_at_the_critical_angle",
    "tests/test_raytrace.py::test_supersampling_is_deterministic_and_smooths_the_outline",
    "tests/test_raytrace.py::test_objects_may_be_analytic_shapes_with_materials_of_their_own",
]


def checked_env(tmp_path):
    env = {**os.environ, "NUMBA_BOUNDSCHECK": "1", "NUMBA_CACHE_DIR": str(tmp_path / "numba-boundscheck")}
    env.pop("NUMBA_DISABLE_JIT", None)
    return env


def test_boundscheck_is_in_force(tmp_path):
    # The switch itself, on one of the package's own kernels: the depth test called for a buffer
    # row outside the (rows, W, S) buffers raises instead of writing past them.
    probe = (
        "import numpy as np\nfrom raster_edu.raster.coverage import depth_test\n"
        "depth, tri = np.ones((1, 4, 4)), np.full((1, 4, 4), -1, dtype=np.int32)\n"
        "try:\n    depth_test(0, 1, 1, 1.0 / 3, 0.5, 0.5, 0.5, 0, 10, 2, depth, tri)\n"
        "except IndexError:\n    print('checked')\n"
    )
    result = subprocess.run(
        [sys.executable, "-c", probe], env=checked_env(tmp_path), capture_output=True, text=True, timeout=120
    )
    assert result.stdout.strip() == "checked", result.stderr


@pytest.mark.skipif(os.environ.get("NUMBA_DISABLE_JIT") == "1", reason="needs compiled kernels")
def test_kernel_tests_pass_with_bounds_checking(tmp_path):
    result = subprocess.run(
        [sys.executable, "-m", "pytest", "-o", "addopts=", "-q", "-x", "-p", "no:cacheprovider", *SUBSET],
        cwd=ROOT,
        env=checked_env(tmp_path),
        capture_output=True,
        text=True,
        timeout=1200,
    )
    tail = "\n".join(result.stdout.splitlines()[-30:])
    assert result.returncode == 0, tail + result.stderr[-3000:]
    summary = re.search(r"^(\d+) passed", result.stdout.splitlines()[-1])
    assert summary and int(summary.group(1)) >= 50, tail
    # Every kernel was compiled afresh, with the checks, into the separate folder.
    assert list((tmp_path / "numba-boundscheck").rglob("*.nbi"))
