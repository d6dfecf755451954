# ---
# jupyter:
#   jupytext:
#     formats: py:percent
#     text_representation:
#       extension: .py
#       format_name: percent
# ---

# %% [markdown]
# # Lesson 05: Gouraud shading and the missed highlight
#
# **Gouraud shading** evaluates the lighting equation only at the vertices, with the vertex
# normals, and blends the three resulting *colours* across the triangle. It is cheap and smooth
# for diffuse light, because `max(N·L, 0)` changes slowly over a surface.
#
# A specular highlight is different: it is small and bright. If it falls in the middle of a large
# triangle, no vertex sees it, and blending three dull vertex colours cannot invent it. The
# highlight is **missed** — or, as the object turns, it flickers on and off as it passes over
# vertices.

# %%
import numpy as np

from raster_edu import render
from raster_edu.teaching.course import predict, setup
from raster_edu.teaching.explain import explain
from raster_edu.teaching.plotting import compare, tessellation_sweep

lesson = setup("05")

# %% [markdown]
# A square made of only two triangles, lit by a point light right above its centre, seen from
# straight in front: the mirror direction at the centre points at the eye.

# %%
square = {
    "image": {"width": lesson.size, "height": lesson.size},
    "camera": {"eye": [0.0, 0.0, 3.0]},
    "mesh": {"primitive": "plane", "subdivisions": 1},
    "material": {"ks": 0.8, "shininess": 64.0},
    "lights": [{"type": "ambient", "intensity": 0.5}, {"type": "point", "position": [0.0, 0.0, 2.0]}],
    "render": {"model": "phong"},
}
lesson.save(
    compare(square, vary="shading", values=["gouraud", "phong"], differences=True), "missed_highlight"
)

# %% [markdown]
# ## Exercise 1: the specular term at a corner, by hand
# At the corner (1, 1, 0): L points to (0, 0, 2), V to (0, 0, 3). With N = (0, 0, 1),
# `R = 2(N·L)N − L` and the Phong factor is `(R·V)^64`. Predict it (is it near 0, near 1, or in
# between?), then compare with the number `explain` reports for a corner pixel.

# %%
my_corner_specular = None

# %%
p = np.array([1.0, 1.0, 0.0])
n = np.array([0.0, 0.0, 1.0])
l = (np.array([0.0, 0.0, 2.0]) - p) / np.linalg.norm(np.array([0.0, 0.0, 2.0]) - p)
v = (np.array([0.0, 0.0, 3.0]) - p) / np.linalg.norm(np.array([0.0, 0.0, 3.0]) - p)
r = 2 * (n @ l) * n - l
by_hand = max(r @ v, 0.0) ** 64
centre = lesson.size // 2
data = explain(square, centre, centre, shading="gouraud").data
corner = next(point for point in data["points"] if np.allclose(point["position"], p))
predict("specular factor at the corner", my_corner_specular, corner["lights"][0]["specular_factor"], 1e-3)
assert np.isclose(corner["lights"][0]["specular_factor"], by_hand)
assert by_hand < 1e-3  # practically no highlight at any corner

# %% [markdown]
# ## Exercise 2: the centre pixel
# At the centre R = V exactly. Predict the specular factor Phong shading evaluates at the centre
# pixel, then compare the two modes' centre pixels.

# %%
my_centre_specular = None

# %%
centre_factor = explain(square, centre, centre, shading="phong").data["points"][0]["lights"][0][
    "specular_factor"
]
# (to ±0.05: the pixel's centre is half a pixel from the square's, where R = V exactly)
predict("Phong's specular factor at the centre", my_centre_specular, round(centre_factor, 3), 0.05)
# Phong gets the full ks there; Gouraud only blends the (dull) corner colours: the difference is
# about ks = 0.8 in every channel that is not clamped.
phong = render(square, shading="phong").color[centre, centre]
gouraud = render(square, shading="gouraud").color[centre, centre]
print("centre pixel, phong:", phong, "gouraud:", gouraud)
assert phong.min() > gouraud.max() + 0.3
assert np.allclose(gouraud, explain(square, centre, centre, shading="gouraud").color)

# %% [markdown]
# ## Exercise 3: more triangles find the highlight again
# The error of Gouraud (and of flat shading) against Phong falls as the mesh is refined; Gouraud
# falls faster, since it interpolates instead of using one value per face.

# %%
figure = tessellation_sweep(
    {"image": {"width": lesson.size, "height": lesson.size}}, subdivisions=range(0, 5)
)
lesson.save(figure, "tessellation")
gouraud_line, flat_line = figure.axes[0].lines[1], figure.axes[0].lines[0]
assert np.all(np.diff(gouraud_line.get_ydata()) < 0)
assert gouraud_line.get_ydata()[-1] < flat_line.get_ydata()[-1]
