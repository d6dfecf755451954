"""What shadow volumes cost against shadow maps, on the same scene in the same run.

    python benchmarks/bench_shadow_volumes.py              # 256², 512², 1024²
    python benchmarks/bench_shadow_volumes.py --sizes 512

The scene is ``scenes/shadow_volumes.toml`` (a ball, a box and a torus knot on a floor, a point
light and a sun). For each image size it renders the frame three ways, each warm (compiled
once before), best of ``--repeats``: no shadows, shadow maps (``shadow_map_size`` 1024: a cube of
six for the point light, one for the sun) and shadow volumes, and prints the milliseconds and
the ratio volumes / maps. A map's cost is set by its own size, whatever the image; a volume's
grows with the image (a stencil pass and a lighting pass per light, at screen size).
"""

from __future__ import annotations

import argparse
import os
import time
from pathlib import Path

from raster_edu import load_scene, render

SCENE = Path(__file__).resolve().parent.parent / "scenes" / "shadow_volumes.toml"


def best_ms(scene, repeats: int, **overrides) -> float:
    times = []
    for _ in range(repeats):
        start = time.perf_counter()
        render(scene, **overrides)
        times.append(time.perf_counter() - start)
    return 1e3 * min(times)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--sizes", type=int, nargs="+", default=[256, 512, 1024])
    parser.add_argument("--repeats", type=int, default=3)
    args = parser.parse_args()
    base = load_scene(SCENE).with_values({"render.shadow_map_size": 1024})
    for shadows in (False, "map", "volume"):  # compile every kernel first
        render(base, width=64, height=48, shadows=shadows)
    print(f"load average {os.getloadavg()[0]:.2f}")
    print("| image | no shadows ms | maps 1024² ms | volumes ms | volumes / maps |")
    print("| ---: | ---: | ---: | ---: | ---: |")
    for side in args.sizes:
        size = {"width": side, "height": side * 3 // 4}
        plain = best_ms(base, args.repeats, shadows=False, **size)
        maps = best_ms(base, args.repeats, shadows="map", **size)
        volumes = best_ms(base, args.repeats, shadows="volume", **size)
        print(f"| {side}x{side * 3 // 4} | {plain:.0f} | {maps:.0f} | {volumes:.0f} | {volumes / maps:.2f} |")


if __name__ == "__main__":
    main()
