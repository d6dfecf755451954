"""raster_edu against a lean OpenGL program on Mesa's llvmpipe: same scene, same process, same run.

    python benchmarks/bench_vs_lean_gl.py            # the full table, start-up, memory, determinism
    python benchmarks/bench_vs_lean_gl.py --quick    # 20k and 320k Phong, fewer repeats, no probes
    python benchmarks/bench_vs_lean_gl.py --json benchmarks/results.json

The anchor (headline ratio) is what a user would otherwise write for this scene: a small OpenGL
program with one Blinn-Phong shader per shading mode (:mod:`lean_gl`). The scene
(:mod:`lean_gl_scene`): a unit icosphere of 20 480 / 327 680 / 1 310 720 triangles seen from 3
units away, one point light, no culling, 1024². Two more cameras check that the speed comes from
the pipeline, not from one view: *fill-bound* (eye at 1.25: the sphere fills the frame) and
*geometry-bound* (1.3M triangles, eye at 12: a small, far sphere).

What one timed frame includes (median of ``--repeats`` after a warm-up, the renderers alternating
so that both see the same machine load):

- raster_edu: one ``raster_edu.render(scene)``: model/view/projection of every vertex, clipping,
  window coordinates, triangle setup, binning, coverage and depth, resolve and shading, background,
  the float32 colour, depth and face-id arrays of the returned Frame. The mesh file is loaded once
  and cached (as scenes always do).
- lean OpenGL: clear + draw (vertex and fragment shaders, rasterization, depth test) + glFinish +
  glReadPixels of the float32 colour into numpy; the vertex data was uploaded once beforehand.
- ``ReferenceRenderer`` (second column, for reference only): raster_edu's OpenGL cross-check, a
  GLSL port of its whole feature set plus numpy post-processing — not what anyone would pick
  for speed.

Ratio = lean OpenGL ms / raster_edu ms (above 1: raster_edu is faster). The per-stage breakdown
(:mod:`stages`, ms per stage per mode and size) goes into the JSON file with the table. The
start-up figures are measured in fresh subprocesses (``--probe``): compile time with an empty
kernel cache, the first render with a warm cache (import included), peak RSS at 1.3M, and
whether the image is bit-identical with 1 and 2 threads.
"""

from __future__ import annotations

import argparse
import hashlib
import json
import os
import resource
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve()
sys.path.insert(0, str(HERE.parent))
from lean_gl import LeanGL, create_context  # noqa: E402
from lean_gl_scene import LIGHT_POSITION, TRIANGLE_COUNTS, raster_edu_scene  # noqa: E402
from stages import breakdown, print_breakdown  # noqa: E402

MODES = ("flat", "gouraud", "phong")
CAMERAS = {
    "standard": {},
    "fill-bound": {"eye": (0.0, 0.0, 1.25)},
    "geometry-bound": {"eye": (0.0, 0.0, 12.0)},
}


def median_ms(call, repeats: int) -> float:
    times = []
    for _ in range(repeats):
        start = time.perf_counter()
        call()
        times.append(time.perf_counter() - start)
    return 1000 * float(np.median(times))


def time_case(
    context, label: str, mode: str, size: int, camera: str, repeats: int, with_reference: bool
) -> dict:
    """raster_edu, the lean program and (optionally) ReferenceRenderer on one scene, alternating."""
    import raster_edu

    scene = raster_edu.load_scene(raster_edu_scene(label, mode, size, **CAMERAS[camera]))
    lean = LeanGL(context, label, mode, size, **CAMERAS[camera])
    reference = None
    if with_reference:
        from raster_edu.checks.opengl import ReferenceRenderer

        reference = ReferenceRenderer(scene)
    try:
        frame, image = raster_edu.render(scene), lean.frame()  # warm-up
        if reference:
            reference.draw()
        ours, theirs, cross_check = [], [], []
        for _ in range(3):  # rounds, alternating
            ours.append(median_ms(lambda: raster_edu.render(scene), repeats))
            theirs.append(median_ms(lean.frame, repeats))
            if reference:
                cross_check.append(median_ms(reference.draw, max(1, repeats // 2)))
    finally:
        lean.release()
        if reference:
            reference.release()
    row = {
        "mode": mode,
        "triangles": label,
        "camera": camera,
        "size": size,
        "raster_edu_ms": float(np.median(ours)),
        "lean_gl_ms": float(np.median(theirs)),
        "reference_renderer_ms": float(np.median(cross_check)) if cross_check else None,
        # Both draw the same picture: the largest colour difference, and the share of pixels
        # differing by more than 1/255 (silhouette pixels where the two rasterizers' coverage
        # differs in the last bit of a coordinate).
        "max_difference": float(np.abs(frame.color - image).max()),
        "pixels_off": float(np.mean(np.abs(frame.color - image).max(axis=2) > 1 / 255)),
    }
    row["ratio"] = row["lean_gl_ms"] / row["raster_edu_ms"]
    return row


def print_row(row: dict) -> None:
    reference = row["reference_renderer_ms"]
    print(
        f"| {row['mode']} | {row['triangles']} | {row['camera']} | {row['size']}² | "
        f"{row['raster_edu_ms']:.1f} | {row['lean_gl_ms']:.1f} | **{row['ratio']:.2f}×** | "
        f"{'' if reference is None else f'{reference:.1f}'} | {row['pixels_off']:.2%} |",
        flush=True,
    )


TABLE_HEAD = (
    "| mode | triangles | camera | resolution | raster_edu ms | lean OpenGL ms | ratio to lean OpenGL "
    "| ReferenceRenderer ms (cross-check, not the anchor) | pixels differing > 1/255 |\n"
    "| --- | ---: | --- | ---: | ---: | ---: | ---: | ---: | ---: |"
)


# ------------------------------------------------------------------------------------------
# Probes: each runs in a fresh interpreter and prints one JSON line


def cpu_seconds() -> float:
    """User + system CPU time of this process so far: less sensitive than wall time to other work
    on the machine (the start-up probes are mostly single-threaded)."""
    usage = resource.getrusage(resource.RUSAGE_SELF)
    return usage.ru_utime + usage.ru_stime


def primitive_scene(label: str, mode: str, size: int) -> dict:
    """The benchmark scene with the icosphere built by raster_edu instead of read from a PLY file:
    the probes measure the renderer, not trimesh's import and parser (whose peak memory alone
    is above the renderer's; so the PLY file is not even written)."""
    return raster_edu_scene(
        label, mode, size, mesh={"primitive": "icosphere", "subdivisions": TRIANGLE_COUNTS[label]}
    )


def probe(kind: str) -> dict:
    start = time.perf_counter()
    import raster_edu

    imported = time.perf_counter()
    if kind == "compile":
        # Every kernel and flag combination the renderer has: all three modes, both rasterizers,
        # both interpolations, culling, orthographic, a near-plane cut (eye inside the mesh),
        # and shadow maps.
        for mode in MODES:
            for extra in (
                {},
                {"rasterizer": "scanline", "interpolation": "affine", "cull_backfaces": True, "gamma": 2.2},
            ):
                raster_edu.render(primitive_scene("20k", mode, 64), **extra)
        clipped = primitive_scene("20k", "phong", 64)
        clipped["camera"].update(eye=[0.0, 0.0, 1.05], near=0.2, projection="orthographic")
        raster_edu.render(clipped, gamma="srgb")
        raster_edu.render(primitive_scene("20k", "phong", 64), shadows=True)
        return {"import_s": imported - start, "total_s": time.perf_counter() - start, "cpu_s": cpu_seconds()}
    if kind == "warm":
        raster_edu.render(primitive_scene("20k", "phong", 1024))
        total = time.perf_counter() - start
        hashing = time.perf_counter()
        raster_edu.core.jit_cache.source_hash()
        return {
            "import_s": imported - start,
            "total_s": total,
            "hash_s": time.perf_counter() - hashing,
            "cpu_s": cpu_seconds(),
        }
    if kind == "rss":
        raster_edu.render(primitive_scene("1.3M", "phong", 1024))
        # VmHWM, not getrusage: ru_maxrss survives exec and would report the parent's peak.
        status = Path("/proc/self/status").read_text()
        peak_kb = next(int(line.split()[1]) for line in status.splitlines() if line.startswith("VmHWM:"))
        return {"peak_rss_mb": peak_kb / 1024}
    if kind == "image-hash":
        digest = hashlib.sha256()
        for mode in MODES:
            frame = raster_edu.render(primitive_scene("320k", mode, 512))
            for array in (frame.color, frame.depth, frame.face_id):
                digest.update(np.ascontiguousarray(array).tobytes())
        return {"sha256": digest.hexdigest()[:16]}
    raise ValueError(f"--probe: unknown probe {kind!r}")


def run_probe(kind: str, **env: str) -> dict:
    full_env = {**os.environ, **env}
    result = subprocess.run(
        [sys.executable, str(HERE), "--probe", kind], env=full_env, capture_output=True, text=True, check=True
    )
    return json.loads(result.stdout.strip().splitlines()[-1])


# ------------------------------------------------------------------------------------------


def load_average() -> str:
    return " ".join(f"{value:.2f}" for value in os.getloadavg())


def startup(runs: int) -> None:
    """Print the compile and warm-start figures: each run, then the medians."""
    cold, warm = [], []
    for run in range(runs):
        with tempfile.TemporaryDirectory() as cache:
            cold.append(run_probe("compile", NUMBA_CACHE_DIR=cache))
            warm.append(run_probe("warm", NUMBA_CACHE_DIR=cache))
        print(
            f"  start-up run {run + 1}: compile {cold[-1]['total_s']:.2f} s (CPU {cold[-1]['cpu_s']:.2f} s), "
            f"warm first render {warm[-1]['total_s']:.2f} s (CPU {warm[-1]['cpu_s']:.2f} s, "
            f"import {warm[-1]['import_s']:.2f} s); "
            f"load average {load_average()}",
            flush=True,
        )
    median = {key: float(np.median([probe[key] for probe in warm])) for key in warm[0]}
    print(
        f"first compile of all kernels (fresh process, empty cache): "
        f"{np.median([probe['total_s'] for probe in cold]):.1f} s "
        f"(CPU {np.median([probe['cpu_s'] for probe in cold]):.1f} s, "
        f"import {np.median([probe['import_s'] for probe in cold]):.2f} s), median of {runs}"
    )
    print(
        f"first render in a new process with a warm cache (20k phong at 1024², import included): "
        f"{median['total_s']:.2f} s (CPU {median['cpu_s']:.2f} s, import {median['import_s']:.2f} s, "
        f"of which hashing the package sources "
        f"for the cache folder {1000 * median['hash_s']:.1f} ms), median of {runs}"
    )


def overhead_ms(repeats: int) -> dict:
    """Per-call cost of render() beyond its kernels, on one thread: a 20-triangle icosahedron at
    16×16 (the kernels have next to nothing to do: what is left is render()'s Python work and
    the kernel calls), the 20k scene at 16×16 (the same plus the geometry stages of 20 480
    triangles); and the viewer's slider step (change the light, render the teapot at 640×480)."""
    import raster_edu
    from raster_edu.core import workers

    tiny = raster_edu.load_scene(raster_edu_scene("20k", "phong", 16))
    smallest = raster_edu.load_scene(
        {
            "image": {"width": 16, "height": 16},
            "mesh": {"primitive": "icosphere", "subdivisions": 0},
            "lights": [{"type": "point", "position": list(LIGHT_POSITION)}],
            "render": {"shading": "phong", "model": "blinn-phong"},
        }
    )
    all_threads = workers.thread_count
    workers.thread_count = lambda: 1
    try:
        raster_edu.render(tiny)
        overhead = median_ms(lambda: raster_edu.render(tiny), 5 * repeats)
        raster_edu.render(smallest)
        python_work = median_ms(lambda: raster_edu.render(smallest), 20 * repeats)
    finally:
        workers.thread_count = all_threads
    teapot = raster_edu.load_scene(
        {
            "image": {"width": 640, "height": 480},
            "mesh": {"primitive": "teapot", "subdivisions": 6, "scale": 0.45, "translate": [0.0, -0.3, 0.0]},
            "lights": [{"type": "ambient", "intensity": 0.2}, {"type": "point", "position": [2.0, 2.0, 3.0]}],
            "render": {"shading": "phong", "model": "blinn-phong"},
        }
    )
    raster_edu.render(teapot)
    positions = iter(np.linspace(-3.0, 3.0, 1000))

    def slider_step():
        raster_edu.render(teapot.with_values({"lights.1.position": [next(positions), 2.0, 3.0]}))

    return {
        "render_20_triangles_16px_1_thread_ms": python_work,
        "render_16px_1_thread_ms": overhead,
        "viewer_teapot_640x480_ms": median_ms(slider_step, 3 * repeats),
    }


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(
        description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter
    )
    parser.add_argument("--repeats", type=int, default=5, help="timed frames per round (median)")
    parser.add_argument("--quick", action="store_true", help="20k and 320k Phong, 3 repeats, no probes")
    parser.add_argument("--startup", action="store_true", help="only the start-up probes")
    parser.add_argument("--startup-runs", type=int, default=3, help="fresh-process pairs (median)")
    parser.add_argument("--json", type=Path, default=HERE.parent / "results.json")
    parser.add_argument("--probe", help=argparse.SUPPRESS)
    args = parser.parse_args(argv)
    if args.probe:
        print(json.dumps(probe(args.probe)))
        return 0
    if args.startup:
        print(f"load average at start: {load_average()}")
        startup(args.startup_runs)
        return 0
    repeats = 3 if args.quick else args.repeats

    import raster_edu
    from raster_edu.core.workers import thread_count

    context = create_context()
    print(
        f"raster_edu threads: {thread_count()}, OpenGL: {context.info['GL_RENDERER']}, "
        f"cores: {os.cpu_count()}"
    )
    load_at_start = load_average()
    print(f"load average at start (other work on this machine slows both renderers): {load_at_start}")
    raster_edu.render(raster_edu_scene("20k", "phong", 64))  # compile (or load) the kernels first
    cases = [(label, mode, "standard") for label in TRIANGLE_COUNTS for mode in MODES]
    cases += [("20k", mode, "fill-bound") for mode in MODES] + [
        ("1.3M", mode, "geometry-bound") for mode in MODES
    ]
    if args.quick:
        cases = [("20k", "phong", "standard"), ("320k", "phong", "standard")]
    print("\n" + TABLE_HEAD)
    rows = []
    for label, mode, camera in cases:
        rows.append(
            time_case(context, label, mode, 1024, camera, repeats, with_reference=camera == "standard")
        )
        print_row(rows[-1])
    print(f"load average after the table: {load_average()}")

    print("\nWhere the time goes (ms per stage, median, wall clock, same run):")
    counts = ("20k", "320k") if args.quick else tuple(TRIANGLE_COUNTS)
    stages = breakdown(counts, ("phong",) if args.quick else MODES, 1024, repeats)
    print_breakdown(stages)
    result = {"load_average_start": load_at_start, "cases": rows, "stages": stages}
    extra = overhead_ms(repeats)
    print(
        f"\nrender() at 16×16 on one thread: 20 triangles (render()'s Python work and kernel calls) "
        f"{extra['render_20_triangles_16px_1_thread_ms']:.2f} ms, the 20k scene (the same plus its "
        f"geometry stages) {extra['render_16px_1_thread_ms']:.2f} ms; viewer slider step, teapot 640×480: "
        f"{extra['viewer_teapot_640x480_ms']:.1f} ms"
    )
    result.update(extra)
    if not args.quick:
        startup(args.startup_runs)
        rss = run_probe("rss")
        print(
            f"peak RSS, 1.3M-triangle phong render at 1024² (fresh process, the icosphere primitive): "
            f"{rss['peak_rss_mb']:.0f} MB"
        )
        one = run_probe("image-hash", NUMBA_NUM_THREADS="1")["sha256"]
        two = run_probe("image-hash", NUMBA_NUM_THREADS="2")["sha256"]
        print(
            f"320k at 512², all modes, NUMBA_NUM_THREADS=1 vs 2: {one} vs {two}: "
            f"{'bit-identical' if one == two else 'DIFFERENT'}"
        )
        result.update(peak_rss_mb=rss["peak_rss_mb"], identical_1_2_threads=one == two)
    result["load_average_end"] = load_average()
    print(f"load average at the end: {result['load_average_end']}")
    args.json.write_text(json.dumps(result, indent=1))
    print(f"written: {args.json}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
