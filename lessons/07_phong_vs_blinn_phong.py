# ---
# jupyter:
#   jupytext:
#     formats: py:percent
#     text_representation:
#       extension: .py
#       format_name: percent
# ---

# %% [markdown]
# # Lesson 07: Phong versus Blinn-Phong
#
# Both models add a highlight to the diffuse term. **Phong** (1975) reflects L about the normal,
# `R = 2(N·L)N − L`, and raises `max(R·V, 0)` to the shininess `n`. **Blinn** (1977) uses the
# half vector `H = normalize(L + V)` and raises `max(N·H, 0)` to `n`. In the plane of incidence
# the angle between N and H is exactly half the angle between R and V, so Blinn-Phong needs an
# exponent about **4×** larger for a highlight of the same size.
#
# Each model has a place where its highlight is cut off, and they are different places:
#
# - **Blinn-Phong at the shadow line.** Both models set the highlight to zero where `N·L ≤ 0`
#   (light behind the surface). With a low exponent Blinn's `N·H` is still large there, so its
#   highlight ends abruptly on the shadow line — the **low-shininess cut-off** (Exercise 2).
#   Phong's `R·V` is already small near that line, so Phong hardly notices the gate.
# - **Phong where R turns away from V.** Phong's term is clamped where `R·V < 0`, which can lie
#   inside the lit region. For n ≥ 1 the term reaches 0 there with zero slope (no visible
#   edge); for n < 1 it falls with infinite slope, a hard edge on a plane. `N·H` stays positive
#   wherever L and V are both above the surface, so Blinn has no such edge. The worked example
#   `raster-edu example phong-vs-blinn` (part B) shows this second cut-off; this lesson's
#   Exercise 2 the first.

# %%
import numpy as np

from raster_edu.shade.reflection import blinn_phong, phong
from raster_edu.teaching.course import predict, setup
from raster_edu.teaching.plotting import brdf_figure, brdf_lobe, sweep_grid

lesson = setup("07")
sphere = {"image": {"width": lesson.size, "height": lesson.size}}

# %%
lesson.save(
    sweep_grid(sphere, "material.shininess", [1, 8, 32, 128], row_values=["phong", "blinn-phong"]),
    "shininess",
)
lesson.save(brdf_figure(sphere, models=("phong", "blinn-phong"), incidence_deg=45.0), "lobes")

# %% [markdown]
# ## Exercise 1: the exponent rule
# Measure the width of each lobe at half its peak (specular part only, light at 30°). Predict
# first: which Blinn-Phong exponent gives the highlight of Phong with n = 20?


# %%
def half_width(model, shininess):
    scene = {"material": {"kd": 0.0, "ks": 1.0, "shininess": shininess}}
    angles, values = brdf_lobe(scene, model, incidence_deg=30.0, samples=3601)
    wide = angles[values >= values.max() / 2]
    return np.degrees(wide.max() - wide.min())


my_matching_exponent = None

# %%
phong_width, blinn_width, blinn_same_n = (
    half_width("phong", 20),
    half_width("blinn-phong", 80),
    half_width("blinn-phong", 20),
)
print(
    f"half-maximum widths: phong n=20 {phong_width:.1f}°, blinn n=80 {blinn_width:.1f}°, "
    f"blinn n=20 {blinn_same_n:.1f}°"
)
predict("the matching Blinn exponent (to 25 %)", my_matching_exponent, 80, tolerance=0.25)
assert abs(blinn_width - phong_width) < 0.15 * phong_width
assert blinn_same_n > 1.5 * phong_width

# %% [markdown]
# ## Exercise 2: the cut-off
# Light just above the horizon (N·L = +0.02) and just below it (N·L = −0.02), viewer overhead,
# shininess 1. Predict Blinn-Phong's factor just above the horizon (roughly: 0, 0.3, 0.7 or 1?);
# the one below is 0 for both models. Then check. (`raster-edu exercise check blinn-phong
# FILE.py` grades your own `specular(n, l, v, shininess)`, this gate included.)

# %%
my_blinn_above = None

# %%
n = np.array([0.0, 0.0, 1.0])
v = np.array([0.0, 0.0, 1.0])
above = np.array([np.sqrt(1 - 0.02**2), 0.0, 0.02])
below = np.array([np.sqrt(1 - 0.02**2), 0.0, -0.02])
predict("Blinn-Phong just above the horizon", my_blinn_above, round(blinn_phong(n, above, v, 1.0), 1), 0.15)
print("blinn above/below:", blinn_phong(n, above, v, 1.0), blinn_phong(n, below, v, 1.0))
print("phong above/below:", phong(n, above, v, 1.0), phong(n, below, v, 1.0))
assert blinn_phong(n, above, v, 1.0) > 0.7 and blinn_phong(n, below, v, 1.0) == 0.0
assert phong(n, above, v, 1.0) < 0.05
