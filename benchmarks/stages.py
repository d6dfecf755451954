"""Where a frame's time goes: each stage of :func:`raster_edu.render`, timed on its own.

    python benchmarks/stages.py                 # 20k / 320k / 1.3M triangles, three modes, 1024²
    python benchmarks/stages.py --quick         # 20k and 320k, Phong only
    python benchmarks/stages.py --json out.json

The stages are called exactly as ``render()`` calls them, one after the other, each timed with
``perf_counter``; a stage's figure is the median over the repeats. "render" is one whole
``render()`` call, timed separately: render minus the sum of the stages is the time
``render()`` spends outside them (Python work, validation, small arrays).

On a loaded machine wall-clock figures swing by 2x from one run to the next. ``--clock thread``
with ``NUMBA_NUM_THREADS=1`` counts only the CPU time of the one thread doing all the work,
which other processes barely disturb: the right clock for comparing two versions of a stage.
"""

from __future__ import annotations

import argparse
import json
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
from lean_gl_scene import TRIANGLE_COUNTS, raster_edu_scene  # noqa: E402

MODES = ("flat", "gouraud", "phong")


def stage_times(scene, repeats: int, clock=time.perf_counter) -> dict[str, float]:
    """Median ms of every stage of one render of ``scene`` (a loaded Scene)."""
    import raster_edu
    from raster_edu.raster.binning import bin_triangles
    from raster_edu.raster.clipping import clip_mesh
    from raster_edu.raster.coverage import coverage_and_depth
    from raster_edu.raster.edges import window_coordinates
    from raster_edu.raster.rasterize import Visibility, check_clip_input
    from raster_edu.raster.setup import setup_triangles
    from raster_edu.render import framebuffer, scene_lighting, transform_mesh
    from raster_edu.shade.shading import shade_fragments

    width, height = scene.size
    options = scene.render
    samples: dict[str, list[float]] = {}

    def timed(name, call, *args, **kwargs):
        start = clock()
        result = call(*args, **kwargs)
        samples.setdefault(name, []).append(1e3 * (clock() - start))
        return result

    for repeat in range(repeats + 1):
        geometry = timed("transform", transform_mesh, scene)
        vertices_clip, faces = check_clip_input(geometry.vertices_clip, geometry.faces)
        clipped = timed("clip", clip_mesh, vertices_clip, faces)
        window = timed("window coordinates", window_coordinates, clipped.vertices_clip, width, height)
        triangles = timed(
            "triangle setup", setup_triangles, clipped, window, width, height, options["cull_backfaces"]
        )
        bins = timed("binning", bin_triangles, triangles, height)
        buffer = timed(
            "coverage and depth",
            coverage_and_depth,
            triangles,
            bins,
            window,
            width,
            height,
            options["rasterizer"] == "scanline",
        )
        visibility = Visibility(buffer, triangles, window, options["interpolation"] == "perspective")
        lighting = timed("lighting setup", scene_lighting, scene, geometry)
        color = timed(
            "resolve and shade",
            shade_fragments,
            options["shading"],
            visibility,
            *geometry.shading_args(),
            lighting,
        )
        timed("framebuffer", framebuffer, color, buffer, scene)
        timed("render", raster_edu.render, scene)
        if repeat == 0:  # the warm-up
            samples.clear()
    medians = {name: float(np.median(values)) for name, values in samples.items()}
    total = medians.pop("render")
    medians["outside the stages"] = total - sum(medians.values())
    medians["render"] = total
    return medians


def breakdown(triangle_counts, modes, size: int, repeats: int, clock=time.perf_counter) -> list[dict]:
    import raster_edu

    rows = []
    for label in triangle_counts:
        for mode in modes:
            scene = raster_edu.load_scene(raster_edu_scene(label, mode, size))
            rows.append(
                {"triangles": label, "mode": mode, "size": size, "ms": stage_times(scene, repeats, clock)}
            )
    return rows


def print_breakdown(rows: list[dict]) -> None:
    names = list(rows[0]["ms"])
    print(f"{'stage (ms)':>22} " + " ".join(f"{r['mode'][:7]:>7}/{r['triangles']:<5}" for r in rows))
    for name in names:
        print(f"{name:>22} " + " ".join(f"{r['ms'][name]:13.2f}" for r in rows))


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(
        description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter
    )
    parser.add_argument("--quick", action="store_true", help="20k and 320k, Phong only, fewer repeats")
    parser.add_argument("--size", type=int, default=1024)
    parser.add_argument("--repeats", type=int, default=None)
    parser.add_argument("--clock", choices=("wall", "thread"), default="wall")
    parser.add_argument("--json", type=Path, default=None, help="write the breakdown here")
    args = parser.parse_args(argv)
    counts = ("20k", "320k") if args.quick else tuple(TRIANGLE_COUNTS)
    modes = ("phong",) if args.quick else MODES
    clock = time.perf_counter if args.clock == "wall" else time.thread_time
    rows = breakdown(counts, modes, args.size, args.repeats or (3 if args.quick else 7), clock)
    print_breakdown(rows)
    if args.json:
        args.json.write_text(json.dumps(rows, indent=1))
        print(f"written: {args.json}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
