# ---
# jupyter:
#   jupytext:
#     formats: py:percent
#     text_representation:
#       extension: .py
#       format_name: percent
# ---

# %% [markdown]
# # Lesson 09: physically based reflection and energy conservation
#
# A surface cannot reflect more light than reaches it. The fraction it does reflect, for light
# from one direction, is its **directional albedo**: the reflected radiance integrated over the
# hemisphere of outgoing directions, each weighted by `cos θ_o`, divided by the irradiance.
#
# The classic equation of this course is empirical and breaks that rule. Its diffuse term
# `kd·C·(N·L)` has albedo `π·kd` (the physical Lambertian BRDF is `kd/π`), and Phong's lobe
# `ks·(R·V)^n` has albedo `2π·ks/(n + 2)` at normal incidence: large for low exponents, tiny
# for high ones. A *normalised* Phong multiplies by `(n + 2)/(2π)`; microfacet models such as
# **Cook-Torrance** and the rough-diffuse **Oren-Nayar** are built to conserve energy.
#
# *Cook-Torrance and Oren-Nayar arrive with the reflection-model work on another branch; when
# they are in `raster_edu.reflection` this lesson adds their lobes, renders and albedo tables.
# The albedo integral below already runs on whatever model it is given.*

# %%
import numpy as np

from raster_edu.course import setup
from raster_edu.plotting import brdf_figure, sweep_grid
from raster_edu.reflection import MODELS, reflection_factors

lesson = setup("09")
sphere = {"image": {"width": lesson.size, "height": lesson.size}}

# %%
lesson.save(brdf_figure(sphere, models=("lambert", "phong")), "lobes")
lesson.save(sweep_grid(sphere, "material.shininess", [2, 10, 50]), "shininess")

# %% [markdown]
# ## The albedo integral
# At normal incidence the lobe is symmetric about the normal, so the hemisphere integral is
# `2π ∫ f(θ) cos θ sin θ dθ`; a midpoint rule over θ is accurate enough. `f` is the renderer's
# own reflection function, called through `reflection_factors`.

# %%
def albedo_at_normal_incidence(model, kd, ks, shininess, samples=4000):
    n = np.array([0.0, 0.0, 1.0])
    params = np.array([float(shininess)])
    theta = (np.arange(samples) + 0.5) * (np.pi / 2) / samples
    total = 0.0
    for t in theta:
        v = np.array([np.sin(t), 0.0, np.cos(t)])
        diffuse, specular = reflection_factors(MODELS[model], n, n, v, params)
        total += (kd * diffuse + ks * specular) * np.cos(t) * np.sin(t)
    return 2 * np.pi * total * (np.pi / 2) / samples


# %% [markdown]
# ## Exercise 1: the missing π
# The diffuse term alone (kd = 0.7): albedo `π·0.7 ≈ 2.2` — more than twice the light that came in.

# %%
diffuse_albedo = albedo_at_normal_incidence("lambert", kd=0.7, ks=0.0, shininess=1)
assert np.isclose(diffuse_albedo, np.pi * 0.7, rtol=1e-4)
print(f"Lambert term with kd = 0.7 reflects {diffuse_albedo:.3f} of the incoming light")

# %% [markdown]
# ## Exercise 2: Phong's lobe loses energy as it sharpens
# With ks = 1 the albedo is `2π/(n + 2)`: above 1 for n < 4.3, about 0.12 for n = 50.

# %%
for shininess in (1, 4, 50):
    albedo = albedo_at_normal_incidence("phong", kd=0.0, ks=1.0, shininess=shininess)
    assert np.isclose(albedo, 2 * np.pi / (shininess + 2), rtol=1e-3), (shininess, albedo)
    print(f"n = {shininess:3d}: albedo {albedo:.3f}")

# %% [markdown]
# ## Exercise 3: normalising fixes it
# Multiplying the lobe by `(n + 2)/(2π)` makes its albedo 1 for every exponent: sharper
# highlights become brighter instead of merely smaller.

# %%
for shininess in (1, 10, 100):
    albedo = albedo_at_normal_incidence("phong", kd=0.0, ks=(shininess + 2) / (2 * np.pi), shininess=shininess)
    assert np.isclose(albedo, 1.0, rtol=1e-3)
