"""raster_edu's ray tracer against Embree (through trimesh's ray API and ``embreex``), same run.

    pip install -e ".[bench]"                       # embreex: only this benchmark needs it
    python benchmarks/bench_raytrace.py              # everything (a minute or two)
    python benchmarks/bench_raytrace.py --quick      # fewer repeats

Primary-ray throughput, first hit only: the 327 680-triangle benchmark icosphere (subdivisions 7)
seen from 3 units away at 1024² (one ray per pixel centre, 1 048 576 rays).

- raster_edu: :func:`raster_edu.raytrace.trace.trace_scene` with ``output = "face_id"`` (the
  view that needs the first hit and nothing else): the camera's rays, the BVH traversal and
  the triangle tests, writing face id, window depth and barycentrics per pixel. The BVH is
  built once beforehand and reused, as renders of one geometry do.
- Embree: ``trimesh.ray.ray_pyembree.RayMeshIntersector.intersects_location(..., multiple_hits=False)``
  on the same rays (origins and directions made beforehand, not timed), which returns the
  hit points and the face ids; its scene was built once beforehand too.

Both are timed alternately (``--repeats`` pairs after one warm-up each) so that they see the
same machine load; ratio = Embree ms / raster_edu ms (above 1: raster_edu is faster), of the
medians, of the minima, and each pair's own (min and median printed). Both give
the same faces on nearly every pixel (printed). The CPU time per ray (all threads summed) is
printed too: on a shared, loaded machine it says more about the work each does than the wall
clock, which depends on how many cores each gets.

Also measured, each in a fresh process with an empty kernel cache (``--probe``): the first
compile of the ray kernels (the first ``trace_scene`` minus the same call warm; wall clock and
the process's CPU time), and the BVH build for 1 310 720 triangles (subdivisions 8; median of
three, compiled beforehand). The compile is measured twice: into an empty cache, and into a
cache where one rasterizer render ran first (a course renders with the rasterizer before it
traces rays; the lighting and reflection helpers the two share are then cached already).
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve()


def bench_scene(size: int, subdivisions: int = 7) -> dict:
    return {
        "image": {"width": size, "height": size},
        "camera": {"eye": [0.0, 0.0, 3.0], "fov_y": 45.0, "near": 0.1, "far": 100.0},
        "mesh": {"primitive": "icosphere", "subdivisions": subdivisions},
        "render": {"method": "raytrace", "output": "face_id"},
    }


def pixel_rays(scene) -> tuple[np.ndarray, np.ndarray]:
    """``(origins, directions)`` (W·H, 3) of the pixel-centre rays, image row 0 first — the same
    rays as the tracer's (:func:`raster_edu.raytrace.rays.camera_ray`), in numpy."""
    width, height = scene.size
    world_from_clip = np.linalg.inv(scene.projection_matrix() @ scene.view_matrix())
    col, row = np.meshgrid(np.arange(width), np.arange(height))
    x = 2.0 * (col + 0.5) / width - 1.0
    y = 2.0 * (height - 1 - row + 0.5) / height - 1.0
    ends = []
    for z in (-1.0, 1.0):
        h = np.stack([x, y, np.full_like(x, z), np.ones_like(x)], axis=-1).reshape(-1, 4) @ world_from_clip.T
        ends.append(h[:, :3] / h[:, 3:])
    span = ends[1] - ends[0]
    return ends[0], span / np.linalg.norm(span, axis=1, keepdims=True)


def time_pair(size: int, repeats: int) -> dict:
    import trimesh
    from trimesh.ray.ray_pyembree import RayMeshIntersector

    import raster_edu
    from raster_edu.raytrace.trace import trace_scene

    scene = raster_edu.load_scene(bench_scene(size))
    mesh = scene.build_mesh()
    intersector = RayMeshIntersector(trimesh.Trimesh(mesh.vertices, mesh.faces, process=False))
    origins, directions = pixel_rays(scene)
    ours_faces = trace_scene(scene)[1].face_id.ravel()
    _, rays_hit, faces_hit = intersector.intersects_location(origins, directions, multiple_hits=False)
    theirs_faces = np.full(len(origins), -1)
    theirs_faces[rays_hit] = faces_hit
    ours, theirs, ours_cpu, theirs_cpu = [], [], [], []
    for _ in range(repeats):
        start, cpu = time.perf_counter(), time.process_time()
        trace_scene(scene)
        ours.append(time.perf_counter() - start)
        ours_cpu.append(time.process_time() - cpu)
        start, cpu = time.perf_counter(), time.process_time()
        intersector.intersects_location(origins, directions, multiple_hits=False)
        theirs.append(time.perf_counter() - start)
        theirs_cpu.append(time.process_time() - cpu)
    rays = len(origins)
    ms_ours, ms_theirs = 1e3 * float(np.median(ours)), 1e3 * float(np.median(theirs))
    return {
        "rays": rays,
        "raster_edu_ms": ms_ours,
        "embree_ms": ms_theirs,
        "raster_edu_min_ms": 1e3 * min(ours),
        "embree_min_ms": 1e3 * min(theirs),
        "raster_edu_mrays_s": rays / ms_ours / 1e3,
        "embree_mrays_s": rays / ms_theirs / 1e3,
        "ratio": ms_theirs / ms_ours,
        "ratio_of_minima": min(theirs) / min(ours),
        # each pair's own ratio (the two timed back to back see about the same load)
        "pair_ratios": sorted(b / a for a, b in zip(ours, theirs)),
        "same_face": float(np.mean(ours_faces == theirs_faces)),
        # CPU seconds per million rays, all threads summed: the work done, less blurred by load
        "raster_edu_cpu_s_per_mray": float(np.median(ours_cpu)) / rays * 1e6,
        "embree_cpu_s_per_mray": float(np.median(theirs_cpu)) / rays * 1e6,
    }


def probe() -> dict:
    """In a fresh process with an empty kernel cache: compile time, then the 1.3 M BVH build."""
    start = time.perf_counter()
    import raster_edu
    from raster_edu.raytrace.bvh import _build
    from raster_edu.raytrace.trace import trace_scene
    from raster_edu.scene.meshes import icosphere

    imported = time.perf_counter() - start
    scene = raster_edu.load_scene({**bench_scene(64, 3), "render": {"method": "raytrace"}})
    start, cpu = time.perf_counter(), time.process_time()
    trace_scene(scene)
    first, first_cpu = time.perf_counter() - start, time.process_time() - cpu
    start, cpu = time.perf_counter(), time.process_time()
    trace_scene(scene)
    warm, warm_cpu = time.perf_counter() - start, time.process_time() - cpu
    sphere = icosphere(8)
    builds = []
    for _ in range(3):
        start = time.perf_counter()
        _build(sphere.vertices, sphere.faces)  # not the cache: a build every time
        builds.append(time.perf_counter() - start)
    return {
        "import_s": imported,
        "compile_s": first - warm,
        "compile_cpu_s": first_cpu - warm_cpu,
        "bvh_build_1.3M_s": float(np.median(builds)),
        "triangles": len(sphere.faces),
    }


RASTER_FIRST = (
    "import raster_edu, sys; sys.path.insert(0, sys.argv[1]); from bench_raytrace import bench_scene; "
    "raster_edu.render({**bench_scene(64, 3), 'render': {'output': 'color'}})"
)


def run_probe(after_raster: bool = False) -> dict:
    with tempfile.TemporaryDirectory() as cache:
        env = {**os.environ, "NUMBA_CACHE_DIR": cache}
        if after_raster:
            subprocess.run([sys.executable, "-c", RASTER_FIRST, str(HERE.parent)], env=env, check=True)
        done = subprocess.run(
            [sys.executable, str(HERE), "--probe"], env=env, capture_output=True, text=True, check=True
        )
    return json.loads(done.stdout)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="3 repeats instead of 7")
    parser.add_argument("--repeats", type=int)
    parser.add_argument("--size", type=int, default=1024)
    parser.add_argument("--probe", action="store_true", help=argparse.SUPPRESS)
    args = parser.parse_args()
    if args.probe:
        print(json.dumps(probe()))
        return
    repeats = args.repeats or (3 if args.quick else 7)
    print(f"load average before: {os.getloadavg()[0]:.2f}")
    pair = time_pair(args.size, repeats)
    print(f"load average after the throughput runs: {os.getloadavg()[0]:.2f}")
    print(
        f"primary rays, first hit, {args.size}² on 327,680 triangles ({pair['rays']:,} rays):\n"
        f"  raster_edu {pair['raster_edu_ms']:8.1f} ms  {pair['raster_edu_mrays_s']:5.2f} Mrays/s\n"
        f"  Embree     {pair['embree_ms']:8.1f} ms  {pair['embree_mrays_s']:5.2f} Mrays/s"
        " (trimesh + embreex)\n"
        f"  ratio {pair['ratio']:.2f}x of the medians, {pair['ratio_of_minima']:.2f}x of the minima "
        f"(target >= 1.5x); per pair min {pair['pair_ratios'][0]:.2f}x, "
        f"median {float(np.median(pair['pair_ratios'])):.2f}x; "
        f"same face on {100 * pair['same_face']:.3f} % of pixels\n"
        f"  minima: raster_edu {pair['raster_edu_min_ms']:.1f} ms, Embree {pair['embree_min_ms']:.1f} ms\n"
        f"  CPU time per million rays (all threads): raster_edu {pair['raster_edu_cpu_s_per_mray']:.2f} s, "
        f"Embree {pair['embree_cpu_s_per_mray']:.2f} s"
    )
    start, after = run_probe(), run_probe(after_raster=True)
    print(
        f"first compile of the ray kernels (target <= 10 s): {start['compile_s']:.1f} s "
        f"(CPU {start['compile_cpu_s']:.1f} s) into an empty cache, {after['compile_s']:.1f} s "
        f"(CPU {after['compile_cpu_s']:.1f} s) after a rasterizer render\n"
        f"BVH build for {start['triangles']:,} triangles {start['bvh_build_1.3M_s']:.2f} s (target <= 3 s)"
    )
    print(f"load average after: {os.getloadavg()[0]:.2f}")


if __name__ == "__main__":
    main()
