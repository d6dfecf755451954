# ---
# jupyter:
#   jupytext:
#     formats: py:percent
#     text_representation:
#       extension: .py
#       format_name: percent
# ---

# %% [markdown]
# # Lesson 06: Phong interpolation
#
# **Phong shading** (Bui Tuong Phong, 1975 — not to be confused with his reflection *model*)
# interpolates the *normal* across the triangle and evaluates the lighting equation at every
# pixel. Any reflection model can be used with it; raster_edu's default scene uses Blinn-Phong.
#
# Interpolating unit vectors does not give a unit vector: halfway between two unit normals an
# angle θ apart, the blend has length `cos(θ/2)`. Phong shading therefore **renormalises** the
# interpolated normal before lighting with it. (Lesson 11 shows what forgetting to normalise does.)

# %%
import numpy as np

from raster_edu import render
from raster_edu.teaching.course import predict, setup
from raster_edu.teaching.explain import explain
from raster_edu.teaching.plotting import compare, normals_figure

lesson = setup("06")
size = {"width": lesson.size, "height": lesson.size}
coarse = {"image": size, "mesh": {"primitive": "icosphere", "subdivisions": 1}}

# %%
# Phong against Gouraud, the pair this lesson is about: same mesh, same lighting; Gouraud lights
# the corners and blends colours, Phong blends normals and lights every pixel.
lesson.save(compare(coarse, vary="shading", values=["gouraud", "phong"], differences=True), "coarse_sphere")
lesson.save(normals_figure(coarse), "normals")

# %% [markdown]
# ## Exercise 1: how short is the blended normal?
# Two unit normals 90° apart. Predict the length of their average, then check.

# %%
my_length = None

# %%
a, b = np.array([1.0, 0.0, 0.0]), np.array([0.0, 1.0, 0.0])
midpoint = 0.5 * a + 0.5 * b
predict("length of the blended normal", my_length, round(float(np.linalg.norm(midpoint)), 4), 1e-3)
assert np.isclose(np.linalg.norm(midpoint), np.cos(np.radians(45)))  # cos(θ/2)

# %% [markdown]
# ## Exercise 2: the renderer's normal is unit length at every pixel
# `explain` shows the normal Phong shading used; check its length at a handful of pixels.

# %%
frame = render(coarse)
covered = np.argwhere(frame.face_id >= 0)
for row, col in covered[:: max(len(covered) // 8, 1)]:
    data = explain(coarse, col, row).data
    assert np.isclose(np.linalg.norm(data["points"][0]["normal"]), 1.0)
    assert np.allclose(data["color"], frame.color[row, col])

# %% [markdown]
# ## Exercise 3: the silhouette stays polygonal
# Phong shading fixes the *shading* of a coarse mesh, not its outline: the silhouette of the
# 80-triangle sphere is the same in all three modes, because coverage does not depend on shading.

# %%
ids = [render(coarse, shading=s).face_id for s in ("flat", "gouraud", "phong")]
assert all(np.array_equal(ids[0], other) for other in ids[1:])
