# ---
# jupyter:
#   jupytext:
#     formats: py:percent
#     text_representation:
#       extension: .py
#       format_name: percent
# ---

# %% [markdown]
# # Lesson 02: the z-buffer and perspective-correct interpolation
#
# When several triangles cover a pixel, the nearest one wins. The **z-buffer** keeps, for every
# pixel, the depth of the nearest fragment drawn so far. It starts at the far plane (window
# depth 1); a new fragment is kept only if it is nearer (the test LESS). Triangles can then be
# drawn in any order.
#
# Window depth is *not* distance: it is `(z_ndc + 1)/2`, and with a perspective camera
# `z_ndc = (f + n)/(f − n) − 2fn / ((f − n)·d)` for a point at distance `d` in front of the eye.
# Most of the range [0, 1] is spent close to the near plane.
#
# Depth can be interpolated linearly on screen, but the surface's *attributes* (position,
# normal, colour) cannot: the divide by `w` bends straight lines in parameter space. The
# renderer weights each corner by `1/w` and renormalises — **perspective-correct**
# interpolation. Skipping that (the `affine` switch) is a classic mistake.

# %%
import numpy as np

from raster_edu import load_scene, render
from raster_edu.raster.clipping import DRAW
from raster_edu.raster.rasterize import classify
from raster_edu.render import transform_mesh
from raster_edu.teaching.course import predict, scene_path, setup
from raster_edu.teaching.explain import explain
from raster_edu.teaching.plotting import buffers_figure, compare

lesson = setup("02")
size = {"width": lesson.size, "height": lesson.size}

# %%
teapot = scene_path("teapot.toml")
frame = render(teapot, **size)
lesson.save(buffers_figure(frame, "teapot"), "buffers")

# %% [markdown]
# ## Exercise 1: the depth of a plane in front of the camera
# A square at z = 0, eye at (0, 0, 3), near 0.1, far 100. Predict the window depth of its
# centre pixel with the formula above (to 4 decimals), then check it against the render.

# %%
my_depth = None

# %%
n, f, d = 0.1, 100.0, 3.0
plane = {"image": size, "mesh": {"primitive": "plane"}}
centre = lesson.size // 2
measured = float(render(plane).depth[centre, centre])
predict("window depth at d = 3", my_depth, round(measured, 4), tolerance=1e-4)
z_ndc = (f + n) / (f - n) - 2 * f * n / ((f - n) * d)
assert abs(measured - (z_ndc + 1) / 2) < 1e-6
assert render(plane).depth[0, 0] == 1.0  # background keeps the cleared value, the far plane

# %% [markdown]
# ## Exercise 2: where is depth 0.5?
# "Most of the range is spent close to the near plane": at which distance d does the window depth
# reach 0.5, with near 0.1 and far 100? Solve `z_ndc = 0` for d and predict (it is not 50).
# (`raster-edu exercise check window-depth FILE.py` grades your own depth function.)

# %%
my_half_depth_distance = None

# %%
half = 2 * f * n / (f + n)  # z_ndc = 0  ⇔  (f + n)/(f − n) = 2fn / ((f − n)·d)
predict("distance of window depth 0.5", my_half_depth_distance, round(half, 4), tolerance=1e-3)
half_plane = {**plane, "camera": {"eye": [0.0, 0.0, half]}}
assert abs(render(half_plane).depth[centre, centre] - 0.5) < 1e-5
print(f"depth 0.5 at d = {half:.4f}: half the depth values lie within {half - n:.3f} of the near plane")

# %% [markdown]
# ## Exercise 3: affine versus perspective-correct
# A long floor tilted away from the camera, lit by a point light close to it. The highlight is
# computed from the interpolated *position*; interpolating it affinely puts the highlight in the
# wrong place, and the error grows with the depth range of each triangle.

# %%
floor = {
    "image": size,
    "camera": {"eye": [0.0, 0.6, 2.5], "target": [0.0, 0.0, -2.0]},
    "mesh": {"primitive": "plane", "size": 6.0, "subdivisions": 2, "rotate_deg": [-90.0, 0.0, 0.0]},
    "lights": [
        {"type": "ambient", "intensity": 0.3},
        {"type": "point", "position": [0.0, 0.4, 0.0], "attenuation": [0.2, 0.0, 1.0]},
    ],
    "material": {"shininess": 64.0},
}
lesson.save(
    compare(floor, vary="interpolation", values=["perspective", "affine"], differences=True), "affine"
)

# %% [markdown]
# Each corner's screen-space weight λ_k is divided by its w_k and the three renormalised.
# Check that on one pixel with the numbers `explain` reports:

# %%
# Faces cut by the near plane are clipped into new triangles; pick a pixel of a face drawn whole
# (the clipper's own verdict, one pass over the faces) and explain that one pixel.
geometry = transform_mesh(load_scene(floor))
verdict = classify(geometry.vertices_clip, geometry.faces)
face_id = render(floor).face_id
row, col = np.argwhere(np.isin(face_id, np.flatnonzero(verdict == DRAW)))[0]
cov = explain(floor, col, row).data["coverage"]
assert not cov["clipped"]
affine, w = np.array(cov["barycentric_affine"]), np.array(cov["w"])
by_hand = (affine / w) / (affine / w).sum()
assert np.allclose(by_hand, cov["barycentric_perspective"])
print("affine", affine.round(4), "w", w.round(3), "perspective", by_hand.round(4))

# %% [markdown]
# ## Exercise 4: the midpoint on screen is not the midpoint in the world
# An edge runs from a corner at w = 1 to one at w = 3. At the screen midpoint (λ = ½, ½), what
# fraction t of the way along the edge are we in the world? Predict, then check.
# (`raster-edu exercise check perspective-correct FILE.py` grades a whole interpolation.)

# %%
my_t = None

# %%
lam = np.array([0.5, 0.5])
weights = (lam / np.array([1.0, 3.0])) / (lam / np.array([1.0, 3.0])).sum()
predict("world fraction at the screen midpoint", my_t, float(weights[1]))
assert np.isclose(weights[1], 0.25)  # the far half of the edge is squeezed on screen
