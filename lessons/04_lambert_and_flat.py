# ---
# jupyter:
#   jupytext:
#     formats: py:percent
#     text_representation:
#       extension: .py
#       format_name: percent
# ---

# %% [markdown]
# # Lesson 04: Lambert's law and flat shading
#
# A matte (Lambertian) surface reflects the same *radiance* in every direction, so it looks equally
# bright from everywhere; the *intensity* it sends out (power per solid angle from the whole patch)
# does fall with the cosine of the viewing angle, because the patch looks smaller from the side
# (lesson 13 makes this precise). How much it receives depends on how squarely it faces the light: a beam of
# cross-section A spreads over an area A / cos θ of a surface tilted by θ. That is **Lambert's
# cosine law**: the diffuse factor is `max(N·L, 0)` (no light from behind).
#
# The full equation the renderer evaluates is
#
#     c = ka·I_a·C + Σ_lights att·spot·I_l·(kd·C·max(N·L, 0) + ks·S·specular)
#
# (The shading *mode* that evaluates it once per face is called `flat`; the older name `lambert`
# is still accepted, but it is not the Lambert *reflection model* — a flat-shaded face can carry
# a Blinn-Phong highlight.)
#
# **Flat shading** (`shading = "flat"`) evaluates it once per triangle, at the centroid, with
# the triangle's own geometric normal: every pixel of a face gets one colour. On a coarse sphere
# the facets show; refining the mesh hides them.

# %%
import numpy as np

from raster_edu import render
from raster_edu.teaching.course import predict, setup
from raster_edu.teaching.plotting import compare, component_grid

lesson = setup("04")
sphere = {"image": {"width": lesson.size, "height": lesson.size}, "render": {"shading": "flat"}}

# %%
lesson.save(compare(sphere, vary="mesh.subdivisions", values=[0, 1, 2, 4]), "facets")
lesson.save(component_grid(sphere, shadings=("flat",)), "components")

# %% [markdown]
# ## Exercise 1: a square lit at 60°
# A square facing +z, seen head-on by an orthographic camera, lit by a white directional light
# travelling at 60° to the normal; ka = 0.2, kd = 0.6, ks = 0, colour C = (0.2, 0.9, 0.3), one
# white ambient light of intensity 0.5. Predict the colour of every pixel (three numbers), then
# check.

# %%
my_square_colour = None  # e.g. [0.1, 0.2, 0.3]

# %%
angle = np.radians(60)
square = {
    "image": {"width": 16, "height": 16},
    "camera": {"projection": "orthographic"},
    "mesh": {"primitive": "plane"},
    "material": {"color": [0.2, 0.9, 0.3], "ka": 0.2, "kd": 0.6, "ks": 0.0},
    "lights": [
        {"type": "ambient", "intensity": 0.5},
        {"type": "directional", "direction": [np.sin(angle), 0.0, -np.cos(angle)]},
    ],
    "render": {"shading": "flat"},
}
image = render(square).color
predict("the square's colour", my_square_colour, image[0, 0].round(4).tolist(), tolerance=1e-3)
answer = (0.2 * 0.5 + 0.6 * 0.5) * np.array([0.2, 0.9, 0.3])  # ka·I_a·C + kd·cos 60°·C
assert np.allclose(image, answer, atol=1e-6), image[0, 0]

# %% [markdown]
# ## Exercise 2: flat means one colour per face
# Count the distinct colours inside each face of a flat-shaded sphere: always exactly one.

# %%
frame = render(sphere)
faces = np.unique(frame.face_id[frame.face_id >= 0])
distinct = [len(np.unique(frame.color[frame.face_id == f], axis=0)) for f in faces]
assert max(distinct) == 1
print(f"{len(faces)} visible faces, each a single colour")

# %% [markdown]
# ## Exercise 3: light from behind adds nothing
# Turn the light round (travelling towards −z becomes +z): only the ambient term is left.

# %%
behind = {
    **square,
    "lights": [{"type": "ambient", "intensity": 0.5}, {"type": "directional", "direction": [0.0, 0.0, 1.0]}],
}
assert np.allclose(render(behind).color, 0.2 * 0.5 * np.array([0.2, 0.9, 0.3]), atol=1e-6)
