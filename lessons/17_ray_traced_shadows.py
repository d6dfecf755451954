# ---
# jupyter:
#   jupytext:
#     formats: py:percent
#     text_representation:
#       extension: .py
#       format_name: percent
# ---

# %% [markdown]
# # Lesson 17: ray-traced shadows vs shadow maps
#
# Lesson 10 found cast shadows with a *shadow map*: a depth image from the light, looked up per
# point, with a bias against acne and a resolution that blurs or jags the edge. A ray tracer asks
# the question directly: from the point, send a **shadow ray** towards the light; if it meets
# anything before the light, the point is in shadow. No map, no texels, no bias beyond a hair's
# offset off the surface. An area light is sampled on a k×k grid, one shadow ray per sample: the
# share of samples that get through is the **penumbra**.

# %%
import time

import numpy as np

from raster_edu import load_scene, render
from raster_edu.teaching.course import scene_path, setup
from raster_edu.teaching.plotting import image_grid

lesson = setup("17")
width, height = lesson.size, lesson.size * 3 // 4
base = {"image.width": width, "image.height": height}


def frame(**changes):
    scene = load_scene(scene_path("area_light_shadows.toml"))
    return render(scene.with_values({**base, **changes}))


# %% [markdown]
# ## Exercise 1: one point light, both ways
# With one sample the area light is a point light at its centre. The shadow map (2048² texels)
# and the shadow rays must agree everywhere except along the shadow's edge, where a texel covers
# several pixels, and where the light grazes the sphere (the shadow ray may clip the sphere's own
# flat facets there, which the map's slope bias hides).

# %%
hard = {"lights.1.samples": 1, "render.shadow_map_size": 2048}
mapped = frame(**hard)
traced = frame(**hard, **{"render.method": "raytrace"})
unshadowed = frame(**hard, **{"render.shadows": False})
shadow = np.abs(unshadowed.color - mapped.color).max(axis=2) > 0.05
disagree = np.abs(traced.color - mapped.color).max(axis=2) > 0.02
print(
    f"in shadow: {100 * shadow.mean():.1f} % of the pixels; the two disagree on {100 * disagree.mean():.2f} %"
)
assert shadow.mean() > 0.02 and disagree.mean() < 0.02
lesson.save(
    image_grid(
        [[mapped.color, traced.color, disagree.astype(float)]],
        [["shadow map 2048²", "shadow rays", "where they differ"]],
    ),
    "map_vs_rays",
)

# %% [markdown]
# ## Exercise 2: a coarse map, and the price of each
# A 64² shadow map has texels larger than the pixels: the shadow's edge turns into steps. The
# shadow rays do not change. Their price is one ray per light per lit point instead of one
# render per light; time both (figures only: the machine is shared).

# %%
coarse = frame(**{**hard, "render.shadow_map_size": 64})
coarse_wrong = np.abs(coarse.color - traced.color).max(axis=2) > 0.02
assert coarse_wrong.sum() > disagree.sum()
timings = {}
for name, changes in (("shadow map", hard), ("shadow rays", {**hard, "render.method": "raytrace"})):
    start = time.perf_counter()
    frame(**changes)
    timings[name] = f"{1e3 * (time.perf_counter() - start):.0f} ms"
print(timings)

# %% [markdown]
# ## Exercise 3: soft shadows from an area light
# The scene's own light is a 1.5 × 1.5 panel with 16 samples. Where all 16 shadow rays are blocked
# the floor is in the *umbra*; where some get through, in the penumbra, lit in steps of 1/16. The
# penumbra reaches beyond the hard shadow's outline.

# %%
soft = frame(**{"render.method": "raytrace"})
lit = frame(**{"render.method": "raytrace", "render.shadows": False})
hard_rays = frame(**{"render.method": "raytrace", "lights.1.samples": 1})
hard_shadow = np.abs(lit.color - hard_rays.color).max(axis=2) > 0.05
penumbra = (soft.color.max(axis=2) < lit.color.max(axis=2) - 0.02) & ~hard_shadow
assert penumbra.mean() > 0.005
lesson.save(
    image_grid(
        [[hard_rays.color, soft.color, penumbra.astype(float)]],
        [["1 sample: hard", "16 samples: soft", "penumbra outside the hard shadow"]],
    ),
    "soft_shadows",
)
