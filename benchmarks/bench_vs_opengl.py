"""raster_edu against Mesa's llvmpipe (OpenGL through moderngl/EGL) on the same scene, same run.

    python benchmarks/bench_vs_opengl.py            # everything (a few minutes)
    python benchmarks/bench_vs_opengl.py --quick    # fewer repeats, no 2048² sweep
    python benchmarks/bench_vs_opengl.py --startup  # only the compile and warm start-up probes

The scene: an icosphere (subdivisions 5 / 7 / 8 = 20 480 / 327 680 / 1 310 720 triangles) seen
from 3 units away, Blinn-Phong, an ambient light and one point light, no back-face culling.

What each timing includes (median of ``--repeats`` after one warm-up, the two renderers
alternating so that both see the same machine load):

- raster_edu: one ``raster_edu.render(scene)`` call: model/view/projection of every vertex,
  clipping, binning, rasterization with the z-buffer, shading, background, gamma, and the
  float32 colour, depth and face-id arrays of the returned Frame. The object-space mesh is
  built once and cached (as scenes always do), so mesh construction is not in it.
- llvmpipe: one ``ReferenceRenderer.draw()`` call: clear, draw (vertex and fragment shaders,
  rasterization, depth test), read the float32 RGBA framebuffer back into a numpy array, and
  background/gamma/float32 on it. The clip-space vertices were uploaded once beforehand.

Ratio = llvmpipe ms / raster_edu ms (above 1: raster_edu is faster).
The other figures are measured in fresh subprocesses (``--probe``): compile time with an empty
kernel cache, the first render with a warm cache (import included), peak RSS, and whether the
image is bit-identical with 1 and 2 threads. The two start-up figures are the median of
``--startup-runs`` pairs of fresh processes (each pair: one empty cache, compiled, then loaded).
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

SUBDIVISIONS = (5, 7, 8)
MODES = ("lambert", "gouraud", "phong")
HERE = Path(__file__).resolve()


def bench_scene(subdivisions: int, size: int, shading: str = "phong") -> dict:
    return {
        "image": {"width": size, "height": size, "background": [0.05, 0.05, 0.08]},
        "camera": {"eye": [0.0, 0.0, 3.0], "fov_y": 45.0, "near": 0.1, "far": 100.0},
        "mesh": {"primitive": "icosphere", "subdivisions": subdivisions},
        "material": {"color": [0.8, 0.3, 0.2], "ks": 0.5, "shininess": 32.0},
        "lights": [
            {"type": "ambient", "intensity": 0.2},
            {"type": "point", "position": [2.0, 2.0, 3.0]},
        ],
        "render": {"shading": shading, "model": "blinn-phong"},
    }


def triangles(subdivisions: int) -> int:
    return 20 * 4**subdivisions


# ------------------------------------------------------------------------------------------
# Timings in this process


def time_pair(subdivisions: int, size: int, shading: str, repeats: int) -> tuple[float, float]:
    """Median ms/frame of raster_edu and of llvmpipe, alternating, after one warm-up each."""
    import raster_edu
    from raster_edu.checks.opengl import ReferenceRenderer

    scene = raster_edu.load_scene(bench_scene(subdivisions, size, shading))
    reference = ReferenceRenderer(scene)
    try:
        raster_edu.render(scene)
        reference.draw()
        ours, theirs = [], []
        for _ in range(repeats):
            start = time.perf_counter()
            raster_edu.render(scene)
            ours.append(time.perf_counter() - start)
            start = time.perf_counter()
            reference.draw()
            theirs.append(time.perf_counter() - start)
    finally:
        reference.release()
    return 1000 * float(np.median(ours)), 1000 * float(np.median(theirs))


def time_numpy_reference(subdivisions: int, size: int, repeats: int) -> tuple[float, float | None]:
    """ms of the compiled render and of raster_edu.checks.reference.render (one run: it is slow)."""
    import raster_edu

    scene = raster_edu.load_scene(bench_scene(subdivisions, size, "phong"))
    raster_edu.render(scene)
    compiled = []
    for _ in range(repeats):
        start = time.perf_counter()
        raster_edu.render(scene)
        compiled.append(time.perf_counter() - start)
    try:
        from raster_edu.checks import reference
    except ImportError:
        return 1000 * float(np.median(compiled)), None
    start = time.perf_counter()
    reference.render(scene)
    return 1000 * float(np.median(compiled)), 1000 * (time.perf_counter() - start)


# ------------------------------------------------------------------------------------------
# Probes: each runs in a fresh interpreter and prints one JSON line


def cpu_seconds() -> float:
    """User + system CPU time of this process so far: less sensitive than wall time to other work
    on the machine (the start-up probes are mostly single-threaded)."""
    usage = resource.getrusage(resource.RUSAGE_SELF)
    return usage.ru_utime + usage.ru_stime


def probe(kind: str) -> dict:
    start = time.perf_counter()
    import raster_edu

    imported = time.perf_counter()
    if kind == "compile":
        # Every kernel and flag combination the renderer has: all three modes, both rasterizers,
        # both interpolations, culling, orthographic, a near-plane cut (eye inside the mesh),
        # and shadow maps.
        for shading in MODES:
            for extra in (
                {},
                {"rasterizer": "scanline", "interpolation": "affine", "cull_backfaces": True, "gamma": 2.2},
            ):
                raster_edu.render(bench_scene(1, 64, shading), **extra)
        clipped = bench_scene(1, 64)
        clipped["camera"].update(eye=[0.0, 0.0, 1.05], near=0.2, projection="orthographic")
        raster_edu.render(clipped, gamma="srgb")
        raster_edu.render(bench_scene(1, 64), shadows=True)
        return {"import_s": imported - start, "total_s": time.perf_counter() - start, "cpu_s": cpu_seconds()}
    if kind == "warm":
        raster_edu.render(bench_scene(5, 1024, "phong"))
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
        raster_edu.render(bench_scene(8, 1024, "phong"))
        # VmHWM, not getrusage: ru_maxrss survives exec and would report the parent's peak.
        status = Path("/proc/self/status").read_text()
        peak_kb = next(int(line.split()[1]) for line in status.splitlines() if line.startswith("VmHWM:"))
        return {"peak_rss_mb": peak_kb / 1024}
    if kind == "image-hash":
        digest = hashlib.sha256()
        for shading in MODES:
            frame = raster_edu.render(bench_scene(7, 512, shading))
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


def table(rows: list[tuple]) -> str:
    lines = [
        "| mode | triangles | resolution | raster_edu ms | llvmpipe ms | ratio |",
        "| --- | ---: | ---: | ---: | ---: | ---: |",
    ]
    for mode, tris, size, ours, theirs in rows:
        lines.append(f"| {mode} | {tris:,} | {size}² | {ours:.1f} | {theirs:.1f} | {theirs / ours:.2f}× |")
    return "\n".join(lines)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=5, help="timed frames per case (median)")
    parser.add_argument("--quick", action="store_true", help="3 repeats and no 2048² sweep")
    parser.add_argument("--startup", action="store_true", help="only the start-up probes")
    parser.add_argument("--startup-runs", type=int, default=3, help="fresh-process pairs (median)")
    parser.add_argument("--probe", help=argparse.SUPPRESS)
    args = parser.parse_args()
    if args.probe:
        print(json.dumps(probe(args.probe)))
        return
    repeats = 3 if args.quick else args.repeats
    if args.startup:
        print(f"load average at start: {load_average()}")
        startup(args.startup_runs)
        return

    import raster_edu
    from raster_edu.checks.opengl import renderer_name
    from raster_edu.core.workers import thread_count

    print(f"raster_edu threads: {thread_count()}, OpenGL: {renderer_name()}, cores: {os.cpu_count()}")
    print(f"load average at start (other work on this machine slows both renderers): {load_average()}")
    print(f"median of {repeats} frames after a warm-up; the two renderers alternate\n")
    raster_edu.render(bench_scene(1, 64))  # compile (or load) the kernels before timing

    rows = []
    for subdivisions in SUBDIVISIONS:
        for mode in MODES:
            rows.append((mode, triangles(subdivisions), 1024, *time_pair(subdivisions, 1024, mode, repeats)))
            print(table(rows[-1:]).splitlines()[-1], flush=True)
    print("\nAt 1024², every mode and size:\n" + table(rows))

    sizes = (256,) if args.quick else (256, 2048)
    sweep = [row for row in rows if row[0] == "phong"]
    for subdivisions in SUBDIVISIONS:
        for size in sizes:
            timing = time_pair(subdivisions, size, "phong", repeats)
            sweep.append(("phong", triangles(subdivisions), size, *timing))
    sweep.sort(key=lambda row: (row[1], row[2]))
    print("\nPhong, resolution sweep (cost should grow with pixels and with triangles):\n" + table(sweep))

    compiled, numpy_ms = time_numpy_reference(5, 1024, repeats)
    if numpy_ms is None:
        print(
            f"\ncompiled 20k phong at 1024²: {compiled:.1f} ms; raster_edu.checks.reference is not available"
        )
    else:
        print(
            f"\ncompiled vs numpy reference (raster_edu.checks.reference.render), 20k phong at 1024²: "
            f"{compiled:.1f} ms vs {numpy_ms:.0f} ms = {numpy_ms / compiled:.0f}×"
        )

    startup(args.startup_runs)
    rss = run_probe("rss")
    print(f"peak RSS, 1.3M-triangle phong render at 1024² (fresh process): {rss['peak_rss_mb']:.0f} MB")
    one = run_probe("image-hash", NUMBA_NUM_THREADS="1")["sha256"]
    two = run_probe("image-hash", NUMBA_NUM_THREADS="2")["sha256"]
    verdict = "bit-identical" if one == two else "DIFFERENT"
    print(f"320k at 512², all modes, NUMBA_NUM_THREADS=1 vs 2: {one} vs {two}: {verdict}")
    print(f"load average at the end: {load_average()}")


if __name__ == "__main__":
    main()
