# ---
# jupyter:
#   jupytext:
#     formats: py:percent
#     text_representation:
#       extension: .py
#       format_name: percent
# ---

# %% [markdown]
# # Lesson 10: shadows
#
# There are two kinds of shadow. An **attached** shadow is the side of an object that faces away
# from the light: `N·L ≤ 0`, so the diffuse and specular terms vanish and only ambient light is
# left. The lighting equation produces it by itself. A **cast** shadow falls on a surface because
# *another* surface blocks the light; to draw it the renderer must ask, for every point, whether
# the light can see it — typically with a *shadow map*, a depth image rendered from the light.
#
# *Cast shadows (shadow maps with bias and PCF) arrive with the lights work on another branch.
# Until then `explain` reports "no shadows" for every light, and this lesson covers attached
# shadows; the shadow-map part is added when the renderer has it.*

# %%
import numpy as np

from raster_edu import render
from raster_edu.course import setup
from raster_edu.explain import explain
from raster_edu.plotting import component_grid, render_component

lesson = setup("10")
side_lit = {
    "image": {"width": lesson.size, "height": lesson.size},
    "lights": [{"type": "ambient", "intensity": 0.6}, {"type": "directional", "direction": [-1.0, 0.0, 0.0]}],
}

# %%
lesson.save(component_grid(side_lit, shadings=("phong",)), "attached_shadow")

# %% [markdown]
# ## Exercise 1: in the attached shadow only ambient light is left
# The light travels towards −x, so the left half of the sphere faces away from it. Wherever the
# diffuse term is zero, the pixel must equal the ambient term alone.

# %%
frame = render(side_lit)
diffuse = render_component(side_lit, "diffuse")
ambient = render_component(side_lit, "ambient")
shadowed = (frame.face_id >= 0) & (diffuse.max(axis=2) == 0.0)
assert shadowed.sum() > 0.3 * (frame.face_id >= 0).sum()
assert np.allclose(frame.color[shadowed], ambient[shadowed])
assert shadowed[:, : lesson.size // 2].sum() > 10 * shadowed[:, lesson.size // 2 :].sum()

# %% [markdown]
# ## Exercise 2: explain agrees
# At a pixel on the dark side, N·L is negative and the light's terms are zero.

# %%
row, col = np.argwhere(shadowed)[len(np.argwhere(shadowed)) // 2]
light = explain(side_lit, col, row).data["points"][0]["lights"][0]
assert light["N.L"] <= 0 and light["diffuse_factor"] == 0 and light["specular_factor"] == 0
print(f"N.L = {light['N.L']:.3f}; shadow test: {light['shadow']}")
