"""How long radiosity takes on the Cornell box: the hemicube pass (one hemicube of 64² pixels a face
per patch, drawn by raster_edu's rasterizer), the form factors to the lamp by rays
(raster_edu.gi.emitters), balancing, and each solver, at several patch counts.

    python benchmarks/bench_radiosity.py            # 500, 1000, 2000 patches
    python benchmarks/bench_radiosity.py --patches 2000

There is no peer program to compare with here (no library a student would pick draws hemicubes),
so this prints seconds; the target is 2,000 patches in 20 s on 2 cores. The first run compiles
the solvers' kernels; the timings below come from a second, warm run.
"""

from __future__ import annotations

import argparse
import os
import time
from pathlib import Path

from raster_edu import load_scene
from raster_edu.gi import radiosity as rad
from raster_edu.gi.emitters import with_emitter_form_factors
from raster_edu.gi.hemicube import form_factors
from raster_edu.gi.patches import make_patches

SCENE = Path(__file__).resolve().parent.parent / "scenes" / "cornell_box.toml"


def timed(function, *args, **kwargs):
    start = time.perf_counter()
    result = function(*args, **kwargs)
    return result, time.perf_counter() - start


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--patches", type=int, nargs="+", default=[500, 1000, 2000])
    args = parser.parse_args()
    base = load_scene(SCENE)
    rad.radiosity(base.with_values({"radiosity.patches": 50}), progress=False)  # compile
    print(f"load average {os.getloadavg()[0]:.2f}, hemicube {base.radiosity['hemicube']}² a face")
    print(
        "| patches | hemicubes s | lamp rays s | balance s | Gauss-Seidel s (sweeps) | progressive s (iter.) "
        "| total s |"
    )
    print("| ---: | ---: | ---: | ---: | ---: | ---: | ---: |")
    for wanted in args.patches:
        scene = base.with_values({"radiosity.patches": wanted})
        patches = make_patches(scene)
        measured, t_form = timed(form_factors, patches, scene.radiosity["hemicube"], progress=False)
        measured, t_lamp = timed(with_emitter_form_factors, measured, scene, patches)
        form, t_balance = timed(rad.make_reciprocal, measured, patches.areas)
        settings = scene.radiosity
        (_, gs_res, _), t_gs = timed(rad.gauss_seidel, form, patches, settings["tolerance"], 1000, False)
        (_, pr_res, _), t_pr = timed(rad.progressive, form, patches, settings["tolerance"], 1000, False)
        total = t_form + t_lamp + t_balance + t_gs
        print(
            f"| {len(patches):,} | {t_form:.2f} | {t_lamp:.2f} | {t_balance:.2f} "
            f"| {t_gs:.2f} ({len(gs_res)}) | {t_pr:.2f} ({len(pr_res)}) | {total:.2f} |"
        )


if __name__ == "__main__":
    main()
