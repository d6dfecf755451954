# ---
# jupyter:
#   jupytext:
#     formats: py:percent
#     text_representation:
#       extension: .py
#       format_name: percent
# ---

# %% [markdown]
# # Lesson 08: lights — directional, point, attenuation
#
# * An **ambient** light adds `ka·I_a·C` everywhere: a crude stand-in for light bounced around
#   the room.
# * A **directional** light is infinitely far away (the sun): one direction L = −direction for
#   every point, no falloff.
# * A **point** light sits at a position: L points from the surface to it, and its strength falls
#   with distance d as `1/(c + l·d + q·d²)`; the physical law is the inverse square (q only).
#
# Lights add: each contributes its own diffuse and specular terms.
#
# *Spot and area lights arrive with the lights work on another branch; this lesson will gain a
# section for each when they are in the renderer.*

# %%
import numpy as np

from raster_edu import render
from raster_edu.course import setup
from raster_edu.explain import explain
from raster_edu.plotting import compare, light_grid

lesson = setup("08")
size = {"width": lesson.size, "height": lesson.size}
scene = {
    "image": size,
    "lights": [
        {"type": "ambient", "intensity": 0.3},
        {"type": "point", "position": [2.0, 2.0, 2.0], "attenuation": [1.0, 0.0, 0.2]},
        {"type": "directional", "direction": [1.0, 0.2, -0.4], "color": [0.3, 0.5, 1.0]},
    ],
}

# %%
lesson.save(light_grid(scene), "each_light")
falloff = [[1.0, 0.0, 0.0], [1.0, 0.5, 0.0], [0.0, 0.0, 1.0]]
lesson.save(compare(scene, vary="lights.1.attenuation", values=falloff), "attenuation")

# %% [markdown]
# ## Exercise 1: attenuation at one pixel
# `explain` reports the distance to the point light; compute `1/(c + l·d + q·d²)` from it.

# %%
centre = lesson.size // 2
light = explain(scene, centre, centre).data["points"][0]["lights"][0]
d = light["distance"]
assert np.isclose(light["attenuation"], 1.0 / (1.0 + 0.0 * d + 0.2 * d * d))
print(f"d = {d:.3f}, attenuation = {light['attenuation']:.4f}")

# %% [markdown]
# ## Exercise 2: directional light has the same L everywhere
# Two different pixels report the same L for the directional light, and attenuation 1.

# %%
frame = render(scene)
covered = np.argwhere(frame.face_id >= 0)
first, last = (explain(scene, col, row).data["points"][0]["lights"][1] for row, col in (covered[0], covered[-1]))
assert np.allclose(first["L"], last["L"]) and first["attenuation"] == 1.0
assert np.allclose(first["L"], -np.array([1.0, 0.2, -0.4]) / np.linalg.norm([1.0, 0.2, -0.4]))

# %% [markdown]
# ## Exercise 3: twice the distance, a quarter of the light
# With pure inverse-square falloff a surface twice as far from the light receives a quarter.

# %%
def lit(distance):
    square = {
        "image": {"width": 8, "height": 8},
        "camera": {"projection": "orthographic", "height": 0.1},
        "mesh": {"primitive": "plane", "size": 0.1},
        "material": {"ka": 0.0, "ks": 0.0, "kd": 1.0, "color": [1.0, 1.0, 1.0]},
        "lights": [{"type": "point", "position": [0.0, 0.0, distance], "intensity": 0.1, "attenuation": [0.0, 0.0, 1.0]}],
    }
    return render(square).color[4, 4, 0]


assert np.isclose(lit(0.8) / lit(1.6), 4.0, rtol=0.01)
