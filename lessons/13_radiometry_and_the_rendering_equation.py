# ---
# jupyter:
#   jupytext:
#     formats: py:percent
#     text_representation:
#       extension: .py
#       format_name: percent
# ---


# %% [markdown]
# # Lesson 13: radiometry and the rendering equation
#
# Lessons 04–09 multiplied a light's `I_l` by "factors" such as `max(N·L, 0)`. This lesson says
# what those numbers measure, and why Lambert's BRDF carries a `1/π` that the factor does not.
#
# **Solid angle** `ω` is the area a set of directions covers on the unit sphere, in steradians
# (sr): the whole sphere is 4π sr, a hemisphere 2π sr. A small patch of area A at distance r,
# tilted θ away from facing you, covers `dω ≈ A cos θ / r²`.
#
# **Radiance** `L` (W·m⁻²·sr⁻¹) is the power travelling along one direction, per unit area
# across the beam and per unit solid angle. It is what a camera pixel measures, and it does not
# fall off with distance along a ray in empty space.
#
# **Irradiance** `E` (W·m⁻²) is the power arriving per unit area of a surface, from all
# directions: `E = ∫ L_i(ω) cos θ dω` over the hemisphere above the surface. The cos θ is
# Lambert's cosine law: a beam arriving at a slant spreads over more of the surface.
#
# **The BRDF** `f(ω_i, ω_o)` (sr⁻¹) says how much of the irradiance from direction ω_i leaves as
# radiance towards ω_o: `dL_o = f · L_i cos θ_i dω_i`. Adding up every incoming direction (and
# what the surface emits, L_e) is the **rendering equation** (Kajiya 1986):
#
#     L_o(ω_o) = L_e(ω_o) + ∫ f(ω_i, ω_o) · L_i(ω_i) · cos θ_i dω_i
#
# A rasterizer with point and directional lights evaluates that integral only at the few
# directions where the lights are (each light a spike in L_i) and replaces all indirect light
# by the ambient term.

# %%
import numpy as np
from matplotlib.figure import Figure

from raster_edu import render
from raster_edu.teaching.course import predict, setup
from raster_edu.teaching.energy import directional_albedo

lesson = setup("13")

# %% [markdown]
# ## Projected solid angle
# A cone of directions of half-angle θ around the normal covers `2π(1 − cos θ)` sr. Weighted by
# cos θ (as irradiance weights them) it counts only `π sin²θ`: the whole hemisphere is 2π sr but
# weighs **π**. That π is where Lambert's 1/π comes from.

# %%
theta = np.linspace(0.0, np.pi / 2, 200)
figure = Figure(figsize=(6.4, 4.2), layout="constrained")
ax = figure.subplots()
ax.plot(np.degrees(theta), 2 * np.pi * (1 - np.cos(theta)), label="solid angle 2π(1 − cos θ)")
ax.plot(np.degrees(theta), np.pi * np.sin(theta) ** 2, label="cos-weighted: π sin²θ")
ax.axhline(np.pi, color="gray", linestyle=":", linewidth=1)
ax.axhline(2 * np.pi, color="gray", linestyle=":", linewidth=1)
ax.set_xlabel("half-angle θ of the cone around the normal (degrees)")
ax.set_ylabel("steradians")
ax.set_title("A hemisphere is 2π sr, but its cosine-weighted measure is π")
ax.legend()
lesson.save(figure, "solid_angle")

# %% [markdown]
# ## Exercise 1: irradiance under a uniform sky
# An overcast sky sends radiance L = 1 from every direction of the hemisphere. Predict the
# irradiance E on a horizontal floor (a number), then check it against a numerical integral.

# %%
my_irradiance = None

# %%
# Midpoint rule over θ (φ integrates to 2π): E = ∫∫ L cos θ sin θ dθ dφ.
n = 2000
theta_mid = (np.arange(n) + 0.5) * (np.pi / 2) / n
irradiance = 2 * np.pi * np.sum(np.cos(theta_mid) * np.sin(theta_mid)) * (np.pi / 2) / n
predict("irradiance under a uniform sky", my_irradiance, round(irradiance, 6))
assert abs(irradiance - np.pi) < 1e-6

# %% [markdown]
# ## Why Lambert has 1/π
# A Lambertian surface reflects the same radiance in every direction: `f` is a constant. For it
# to reflect a fraction ρ (its albedo, ≤ 1) of the arriving power, the radiance it sends out,
# integrated with the cosine over the hemisphere, must give ρ·E. That integral is `f · E · π`,
# so **f = ρ / π**. The reflected radiance is constant; the reflected *intensity* (power per sr
# from the whole patch) falls with cos θ_o — both statements describe the same surface.
#
# ## Where "I_l = π × irradiance" comes from
# Write Lambert's BRDF with ρ = kd·C. A light that delivers irradiance E⊥ to a surface facing it
# delivers `E⊥ cos θ_i` to one tilted by θ_i, and the surface reflects the radiance
# `L_o = (kd·C/π) · E⊥ · cos θ_i`. The renderer's lighting equation computes
# `c = kd·C·I_l·max(N·L, 0)`. The two are the same number when **E⊥ = π · I_l**: a light of
# intensity 1 delivers an irradiance of π, and then the pixel value c *is* the reflected
# radiance. That is the convention `raster_edu.shade.reflection` describes as reading I_l as
# "π × the irradiance" — read it as "the irradiance is π times I_l". With it every BRDF
# becomes a factor the same way: `factor = π · f · max(N·L, 0)` (f without its kd·C or ks·S).

# %% [markdown]
# ## Exercise 2: a white Lambertian card facing the light
# kd = 0.8, colour white, a directional light of intensity 1 straight on, no ambient light.
# Predict the (linear) pixel value in the middle of the card.

# %%
card = {
    "image": {"width": lesson.size, "height": lesson.size},
    "camera": {"projection": "orthographic"},
    "mesh": {"primitive": "plane"},
    "material": {"color": [1.0, 1.0, 1.0], "kd": 0.8, "ka": 0.0, "ks": 0.0},
    "lights": [{"type": "directional", "direction": [0.0, 0.0, -1.0], "intensity": 1.0}],
    "render": {"model": "lambert"},
}
my_card_value = None

# %%
centre = render(card).color[lesson.size // 2, lesson.size // 2, 0]
predict("card value", my_card_value, round(float(centre), 4))
assert abs(centre - 0.8) < 1e-6  # kd · I_l · cos 0: the π of the BRDF and the π of I_l cancel

# %% [markdown]
# ## Energy: the directional albedo
# The albedo for light from one direction is the fraction of it reflected in all directions,
# `∫ f cos θ_o dω_o`. For Lambert with kd = 1 it is exactly 1 at every angle — the 1/π at work.
# A BRDF whose curve rises above 1 creates energy (lesson 09 shows which models do).

# %%
angles = np.arange(0, 90, 10)
figure = Figure(figsize=(6.4, 4.2), layout="constrained")
ax = figure.subplots()
for kd in (1.0, 0.5):
    values = [
        directional_albedo("lambert", a, {"kd": kd, "ks": 0.0}, n_theta=32, n_phi=64).total for a in angles
    ]
    ax.plot(angles, values, marker="o", label=f"Lambert, kd = {kd}")
ax.axhline(1.0, color="black", linestyle="--", linewidth=1, label="energy in = energy out")
ax.set_ylim(0, 1.2)
ax.set_xlabel("light's angle from the normal (degrees)")
ax.set_ylabel("directional albedo (dimensionless)")
ax.set_title("Lambert's kd/π reflects exactly kd of the arriving power")
ax.legend()
lesson.save(figure, "albedo")
lambert_albedo = directional_albedo("lambert", 30.0, {"kd": 1.0, "ks": 0.0}, n_theta=64, n_phi=128).total
assert abs(lambert_albedo - 1.0) < 1e-2
