"""What anti-aliasing costs: 4x MSAA (and SSAA) against a plain frame, same scene, same run.

    python benchmarks/bench_antialiasing.py                 # 320k triangles at 1024², three modes
    python benchmarks/bench_antialiasing.py --quick         # Phong only, fewer repeats
    python benchmarks/bench_antialiasing.py --json out.json

The scene is the lean-OpenGL benchmark's (:mod:`lean_gl_scene`: a unit icosphere of 327,680
triangles, one point light, no culling). Each timed frame is one ``raster_edu.render(scene)``;
the plain, MSAA and SSAA frames alternate within every repeat, so all three see the same load,
and the figure is the median. The goal (issue 14): 4x MSAA costs at most 2x a plain frame.

On a loaded machine wall-clock figures swing; ``--clock thread`` with ``NUMBA_NUM_THREADS=1``
counts only the CPU time of the one thread doing the work, which other processes barely disturb.

The per-stage breakdown of one MSAA frame (median ms per stage, each stage called as
``rasterize_and_shade`` calls it) goes into the JSON file with the ratios, beside the load
average before and after the run.
"""

from __future__ import annotations

import argparse
import json
import os
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
from lean_gl_scene import raster_edu_scene  # noqa: E402

MODES = ("flat", "gouraud", "phong")
VARIANTS = {"plain": {}, "msaa": {"antialiasing": "msaa"}, "ssaa": {"antialiasing": "ssaa"}}


def frame_times(scene, samples: int, repeats: int, clock=time.perf_counter) -> dict[str, float]:
    """Median ms of one render per variant, the variants alternating in every repeat."""
    import raster_edu

    times: dict[str, list[float]] = {name: [] for name in VARIANTS}
    for repeat in range(repeats + 1):
        for name, keys in VARIANTS.items():
            keys = {**keys, "samples": samples} if keys else keys
            start = clock()
            raster_edu.render(scene, **keys)
            if repeat:  # the first round warms up
                times[name].append(1e3 * (clock() - start))
    return {name: float(np.median(values)) for name, values in times.items()}


def msaa_stage_times(scene, samples: int, repeats: int, clock=time.perf_counter) -> dict[str, float]:
    """Median ms of each stage of one MSAA frame."""
    from raster_edu.raster.binning import bin_triangles
    from raster_edu.raster.clipping import clip_mesh
    from raster_edu.raster.edges import window_coordinates
    from raster_edu.raster.samples import sample_fragments, sample_offsets, sample_reach
    from raster_edu.raster.setup import setup_triangles
    from raster_edu.render import scene_lighting, transform_mesh
    from raster_edu.shade.antialiasing import antialiased_color

    width, height = scene.size
    offsets = sample_offsets(samples)
    found: dict[str, list[float]] = {}

    def timed(name, call, *args):
        start = clock()
        result = call(*args)
        found.setdefault(name, []).append(1e3 * (clock() - start))
        return result

    for _ in range(repeats + 1):
        geometry = timed("transform", transform_mesh, scene)
        clipped = timed("clip", clip_mesh, geometry.vertices_clip, geometry.faces)
        window = timed("window coordinates", window_coordinates, clipped.vertices_clip, width, height)
        reach = sample_reach(offsets)
        triangles = timed("triangle setup", setup_triangles, clipped, window, width, height, False, reach)
        bins = timed("binning", bin_triangles, triangles, height)
        buffer, fragments = timed(
            "coverage, depth and fragments",
            sample_fragments,
            triangles,
            bins,
            window,
            width,
            height,
            offsets,
            False,
            1.0,
            False,
        )
        lighting = timed("lighting setup", scene_lighting, scene, geometry)
        shading = (scene.render["shading"], *geometry.shading_args())
        timed(
            "shade fragments and resolve",
            antialiased_color,
            "msaa",
            buffer,
            offsets,
            fragments,
            triangles,
            window,
            True,
            shading,
            lighting,
            "none",
            scene.image["background"],
        )
        found.setdefault("fragment layers", []).append(fragments.layers)
    return {name: float(np.median(values[1:])) for name, values in found.items()}


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(
        description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter
    )
    parser.add_argument("--quick", action="store_true", help="Phong only, 3 repeats")
    parser.add_argument("--size", type=int, default=1024)
    parser.add_argument("--samples", type=int, default=4)
    parser.add_argument("--triangles", default="320k", help="20k, 320k or 1.3M")
    parser.add_argument("--repeats", type=int, default=None)
    parser.add_argument("--clock", choices=("wall", "thread"), default="wall")
    parser.add_argument("--json", type=Path, default=None, help="write the figures here")
    args = parser.parse_args(argv)
    import raster_edu

    modes = ("phong",) if args.quick else MODES
    clock = time.perf_counter if args.clock == "wall" else time.thread_time
    repeats = args.repeats or (3 if args.quick else 5)
    rows = []
    load_before = os.getloadavg()
    for mode in modes:
        scene = raster_edu.load_scene(raster_edu_scene(args.triangles, mode, args.size))
        ms = frame_times(scene, args.samples, repeats, clock)
        stages = msaa_stage_times(scene, args.samples, repeats, clock) if mode == "phong" else None
        row = {
            "mode": mode,
            "triangles": args.triangles,
            "size": args.size,
            "samples": args.samples,
            "ms": ms,
        }
        row["msaa_ratio"] = ms["msaa"] / ms["plain"]
        row["ssaa_ratio"] = ms["ssaa"] / ms["plain"]
        if stages:
            row["msaa_stages_ms"] = stages
        rows.append(row)
        print(
            f"{mode:>8} {args.triangles} {args.size}²: plain {ms['plain']:7.1f} ms, "
            f"{args.samples}x MSAA {ms['msaa']:7.1f} ms ({row['msaa_ratio']:.2f}x), "
            f"{args.samples}x SSAA {ms['ssaa']:7.1f} ms ({row['ssaa_ratio']:.2f}x)"
        )
        for name, value in (stages or {}).items():
            print(f"{'':>12}{name:>32} {value:8.1f}")
    load_after = os.getloadavg()
    print(f"load average (1, 5, 15 min): before {load_before}, after {load_after}")
    if args.json:
        args.json.write_text(
            json.dumps({"rows": rows, "load_before": load_before, "load_after": load_after}, indent=1)
        )
        print(f"written: {args.json}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
