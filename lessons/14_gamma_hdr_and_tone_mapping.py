# ---
# jupyter:
#   jupytext:
#     formats: py:percent
#     text_representation:
#       extension: .py
#       format_name: percent
# ---


# %% [markdown]
# # Lesson 14: gamma, the linear workflow, HDR and tone mapping
#
# The renderer computes **linear** values: a pixel of 0.5 stands for half the light of a pixel of
# 1.0 (lesson 13: it is a radiance). A display does not show values linearly. An sRGB screen
# shows the stored value v as light of about `v^2.2` (precisely: the sRGB transfer curve), so a
# linear 0.5 sent unchanged appears as 0.22 — much too dark — and every soft gradient (a
# diffuse falloff, an inverse-square pool of light) looks harsher than it is.
#
# The **linear workflow**: light, blend and filter in linear values; only at the very end
# encode for the display (`render.gamma = "srgb"`, the inverse of the screen's curve). Until
# lesson 13 the lesson figures were mostly shown with `gamma = 1.0`, i.e. linear values sent
# straight to the screen: right for reading numbers, too dark to judge by eye. From here on
# every lesson figure of a lit scene says which encoding it uses, on purpose.
#
# **HDR**: light is not bounded by 1. A bright lamp near a surface gives values of 3 or 10; the
# framebuffer clamps them to 1, and a highlight becomes a flat disc of white (or of one colour,
# where only some channels reach 1). **Tone mapping** squeezes [0, ∞) into [0, 1) smoothly
# before the encoding; Reinhard's operator is `c / (1 + c)`.

# %%
import numpy as np
from matplotlib.figure import Figure

from raster_edu.render import encode_gamma
from raster_edu.teaching.course import predict, setup
from raster_edu.teaching.plotting import compare

lesson = setup("14")
size = {"width": lesson.size, "height": lesson.size}

# %% [markdown]
# ## The transfer curves

# %%
linear = np.linspace(0.0, 1.0, 256)
figure = Figure(figsize=(6.4, 4.4), layout="constrained")
ax = figure.subplots()
ax.plot(linear, linear, color="gray", label="gamma 1.0: stored = linear")
ax.plot(linear, encode_gamma(linear, "srgb"), label="sRGB encoding (render.gamma = 'srgb')")
ax.plot(linear, encode_gamma(linear, 2.2), linestyle="--", label="power 1/2.2")
ax.plot(linear, linear**2.2, color="black", linestyle=":", label="screen: light for a stored v (x read as v)")
ax.set_xlabel("linear value (light)")
ax.set_ylabel("stored 8-bit value / 255")
ax.set_title("Encoding undoes the screen's curve")
ax.legend(fontsize="small")
lesson.save(figure, "curves")

# %% [markdown]
# ## Exercise 1: middle grey
# A surface reflects half the light of a white one: its linear value is 0.5. Predict the value
# the sRGB encoding stores (to 3 decimals), then check.

# %%
my_encoded_half = None

# %%
encoded_half = float(encode_gamma(np.array(0.5), "srgb"))
predict("sRGB of linear 0.5", my_encoded_half, round(encoded_half, 3), tolerance=2e-3)
assert abs(encoded_half - 0.7354) < 1e-3

# %% [markdown]
# ## The same render, linear and encoded
# A sphere under one point light. Left: linear values sent to the screen (gamma 1.0). Right: the
# same values sRGB-encoded. The terminator (where N·L falls to 0) is soft on the right, as a real
# matte ball's is; on the left the shadow side swallows half the ball.

# %%
sphere = {
    "image": size,
    "material": {"color": [0.8, 0.8, 0.8], "ka": 0.02, "ks": 0.3},
    "lights": [{"type": "ambient", "intensity": 1.0}, {"type": "point", "position": [3.0, 2.0, 3.0]}],
}
lesson.save(compare(sphere, vary="gamma", values=[1.0, "srgb"]), "linear_vs_srgb")

# %% [markdown]
# ## Exercise 2: blending belongs in linear values
# A pixel half covered by a white triangle (1.0) on black (0.0). Averaged in linear values it is
# 0.5 of the light, stored as sRGB 0.735. Predict what a screen shows if instead the two *stored*
# values 1.0 and 0.0 were averaged to 0.5 and sent as is (as light: 0.5^2.2).

# %%
my_wrong_blend = None

# %%
shown_light = 0.5**2.2
predict("light shown for the stored 0.5", my_wrong_blend, round(shown_light, 3), tolerance=2e-3)
# 0.218 instead of 0.5: edges averaged in stored values look dark and jagged ("roping").

# %% [markdown]
# ## HDR: clamping versus tone mapping
# The same sphere under a lamp of intensity 4: most of the lit side is above 1. Clamped (left),
# each channel stops at 1 separately, so the lit side is one flat colour; Reinhard (right) keeps
# the gradient, at the price of a dimmer image overall. Both are sRGB-encoded.

# %%
bright = {
    **sphere,
    "material": {"color": [0.9, 0.6, 0.3], "ka": 0.02, "ks": 0.5},
    "lights": [
        {"type": "ambient", "intensity": 1.0},
        {"type": "point", "position": [3.0, 2.0, 3.0], "intensity": 4.0},
    ],
    "render": {"gamma": "srgb"},
}
lesson.save(compare(bright, vary="tone_mapping", values=["none", "reinhard"]), "tone_mapping")

# %% [markdown]
# ## Exercise 3: Reinhard's operator
# Predict the tone-mapped value of a linear 3.0 under `c / (1 + c)`; which linear value maps to
# 0.5?

# %%
my_reinhard_of_3 = None

# %%
predict("Reinhard of 3", my_reinhard_of_3, 3.0 / (1.0 + 3.0))  # and 1.0 maps to 0.5
