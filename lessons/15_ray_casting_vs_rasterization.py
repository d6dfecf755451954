# ---
# jupyter:
#   jupytext:
#     formats: py:percent
#     text_representation:
#       extension: .py
#       format_name: percent
# ---

# %% [markdown]
# # Lesson 15: ray casting vs rasterization
#
# There are two ways to find what a pixel sees. The **rasterizer** (lessons 1–3) loops over
# triangles: project each one, find the pixels it covers, keep the nearest by the z-buffer. A
# **ray caster** loops over pixels: send a ray from the eye through the pixel centre and ask
# which triangle it meets first. Both answer the same question — so on the same scene they must
# find the same face at (nearly) every pixel. `[render] method = "raytrace"` switches the renderer
# to rays (`raster_edu/raytrace/`); the lighting at the visible point is the very same code.

# %%
import time

import numpy as np

from raster_edu import load_scene, render
from raster_edu.raytrace.bvh import build_bvh
from raster_edu.scene.meshes import icosphere
from raster_edu.teaching.course import setup
from raster_edu.teaching.plotting import image_grid

lesson = setup("15")
scene = load_scene(
    {
        "image": {"width": lesson.size, "height": lesson.size},
        "camera": {"eye": [0.6, 0.8, 3.2]},
        "mesh": {"primitive": "teapot", "scale": 0.9, "translate": [0.0, 0.2, 0.0]},
        "material": {"color": [0.3, 0.55, 0.8], "ks": 0.4},
    }
)
rastered = render(scene)
traced = render(scene, method="raytrace")

# %% [markdown]
# ## Exercise 1: the same faces, the same depths
# Count the pixels where the two disagree about the visible face. They differ only where a pixel
# centre falls (nearly) on an edge: the rasterizer snaps vertices to 1/256 pixel, the ray caster
# does not, so a centre within 1/256 of a pixel of an edge may land on the other triangle.

# %%
same = rastered.face_id == traced.face_id
print(f"same face on {100 * same.mean():.3f} % of the pixels")
assert same.mean() > 0.99
depth_gap = np.abs(rastered.depth - traced.depth)[same & (rastered.face_id >= 0)]
assert depth_gap.max() < 1e-4  # window depth: the rasterizer interpolates z/w, the ray finds t
difference = np.abs(rastered.color - traced.color).max(axis=2)
lesson.save(
    image_grid(
        [[rastered.color, traced.color, difference / max(difference.max(), 1e-12)]],
        [["rasterized", "ray traced", f"|difference|, scaled (max {difference.max():.1e})"]],
    ),
    "raster_vs_rays",
)

# %% [markdown]
# ## How a ray finds its triangle quickly: the BVH
# Testing every triangle per ray would cost `pixels × triangles`. The tracer builds a *bounding
# volume hierarchy* once per geometry: boxes inside boxes, split where the surface area heuristic
# says a ray is least likely to have to look into both halves. A ray then opens about
# `2·log₂(triangles)` boxes. The tree's depth grows by one each time the mesh doubles:

# %%
for subdivisions in (3, 4, 5):
    sphere = icosphere(subdivisions)
    bvh = build_bvh(sphere.vertices, sphere.faces)
    print(f"{len(sphere.faces):6d} triangles: {len(bvh.count):6d} nodes, depth {bvh.depth}")
    assert bvh.depth <= 2 * np.log2(len(sphere.faces))

# %% [markdown]
# ## Exercise 2: where each spends its time
# The rasterizer's cost grows with the triangles it must set up and the pixels they cover; the
# ray caster's with the pixels (one ray each) times the depth of the tree. Time both on the
# same frame (figures, not a race: the machine is shared).

# %%
timings = {}
for method in ("raster", "raytrace"):
    start = time.perf_counter()
    render(scene, method=method)
    timings[method] = time.perf_counter() - start
print({method: f"{1e3 * seconds:.1f} ms" for method, seconds in timings.items()})

# %% [markdown]
# ## What each can do that the other cannot
# - Rays can start anywhere and go anywhere: a mirror or a glass asks "what does this reflected
#   ray see?" (lesson 16), a shadow asks "does a ray to the light get through?" (lesson 17). A
#   rasterizer can only look from one eye through one image plane at a time, so it fakes these
#   with extra passes (shadow maps, environment maps).
# - Rays meet curved surfaces exactly: `[mesh] shape = "sphere"` is a quadratic equation per ray,
#   not a tessellation (the rasterizer draws it as 20 480 triangles). The outline below is the
#   only place where the two differ.
# - The rasterizer touches each triangle once and then walks pixels in order, with integer edge
#   functions and no tree: for the primary view, the work a GPU is built for.

# %%
sphere_scene = scene.with_values({"mesh": {"shape": "sphere", "radius": 0.8}})
exact, faceted = render(sphere_scene, method="raytrace"), render(sphere_scene)
outline = (exact.face_id >= 0) != (faceted.face_id >= 0)
assert outline.mean() < 0.01
facets = np.abs(exact.color - faceted.color).max(axis=2)
lesson.save(
    image_grid(
        [[exact.color, faceted.color, facets / max(facets.max(), 1e-12)]],
        [
            [
                "analytic sphere (rays)",
                "tessellated (rasterizer)",
                f"|difference|, scaled (max {facets.max():.1e}); {outline.sum()} pixels' coverage differs",
            ]
        ],
    ),
    "analytic_sphere",
)
