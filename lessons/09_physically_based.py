# ---
# jupyter:
#   jupytext:
#     formats: py:percent
#     text_representation:
#       extension: .py
#       format_name: percent
# ---

# %% [markdown]
# # Lesson 09: physically based reflection — Cook-Torrance, Oren-Nayar, energy conservation
#
# Phong's highlight is a good-looking guess. **Physically based** models start from a picture of
# the surface: a rough surface is a crowd of tiny mirror facets (*microfacets*) tilted at random.
#
# A **BRDF** `f(L, V)` says how much of the light arriving from L leaves towards V: the radiance
# reflected towards V per unit irradiance arriving from L. Its unit is 1/sr (per steradian);
# lesson 13 builds it up from radiance and irradiance.
#
# **Cook-Torrance** (1982) writes the specular BRDF as
# `ρs = F · D · G / (k (N·V)(N·L))`:
#
# * `D` — how many facets face along the half vector H (facets that mirror L into V), as a
#   function of `θh`, the angle between N and H: **Beckmann** `exp(−tan²θh/m²)/(π m² cos⁴θh)`
#   with `m` the RMS slope of the facets, or **GGX** `α²/(π((N·H)²(α² − 1) + 1)²)` with `α` its
#   roughness (here α always means the GGX roughness, never an angle). GGX has longer tails (a
#   glow around the highlight).
# * `F` — Fresnel: how much a facet reflects at that angle. **Schlick**:
#   `F = f0 + (1 − f0)(1 − V·H)⁵`, `f0 = ((ior − 1)/(ior + 1))²` (0.04 for glass).
# * `G` — masking and shadowing: the fraction of facets neither hidden from the viewer nor
#   shadowed from the light by other facets. Cook and Torrance's V-groove form is
#   `G = min(1, 2(N·H)(N·V)/(V·H), 2(N·H)(N·L)/(V·H))`; `geometry = "smith-ggx"` chooses Smith's.
# * `k` — **4**, from the microfacet picture: with D normalised so that `∫ D cos θh dω = 1` (as
#   here), turning a density of half vectors into a density of outgoing directions costs a factor
#   `dω_h/dω_o = 1/(4 V·H)`, and the 4 lands in the denominator (Walter et al. 2007 derive it).
#   The course document prints `π`, as Cook and Torrance's paper did with a D normalised
#   differently; paired with the normalised D used here, the π form is 4/π ≈ 1.27 times too
#   bright. `[material] denominator` chooses, so the difference can be seen.
#
# **Oren-Nayar** (1994) does the same for *diffuse* facets: a rough matte surface (clay, the
# moon) looks flatter than Lambert predicts. Its roughness `σ` is the spread of facet slopes in
# radians; `σ = 0` is exactly Lambert.
#
# And the rule both are built around: a surface cannot reflect more light than reaches it.

# %%
import numpy as np

from raster_edu import render
from raster_edu.scene.schema import load_scene
from raster_edu.shade.microfacet import (
    D_BECKMANN,
    D_GGX,
    DENOM_FOUR,
    DENOM_PI,
    G_COOK_TORRANCE,
    f0_from_ior,
    schlick_fresnel,
)
from raster_edu.shade.reflection import cook_torrance_brdf
from raster_edu.teaching.course import predict, scene_path, setup
from raster_edu.teaching.energy import directional_albedo
from raster_edu.teaching.matching import match_parameter
from raster_edu.teaching.plotting import albedo_figure, brdf_figure, compare

lesson = setup("09")
size = {"width": lesson.size, "height": lesson.size}
sphere = {
    "image": size,
    "material": {"ks": 1.0},
    "lights": [{"type": "ambient", "intensity": 0.5}, {"type": "point", "position": [2.0, 2.0, 3.0]}],
}

# %% [markdown]
# ## Lobes next to renders
# Each polar plot is the light reflected into each direction in the plane of incidence, for light
# arriving 45° from the normal (the gold line); below it, the same model on a sphere. Lambert
# reflects the same amount everywhere; Phong's lobe is centred on the mirror direction; Cook-
# Torrance's highlight is dimmer (f0 = 0.04: a plastic reflects 4 % head-on) and grows towards
# grazing angles, where Fresnel takes over.

# %%
models = ("lambert", "phong", "cook-torrance", "oren-nayar")
lesson.save(brdf_figure(sphere, models=models, part="both"), "lobes")

# %% [markdown]
# ## Beckmann or GGX, π or 4
# The same roughness (0.25) in both distributions: equal peaks, but GGX's tails spread a haze
# around the highlight. The document's π in the denominator makes the highlight 4/π ≈ 1.27 times
# brighter than the modern 4 — not a different shape, a different scale. The panels show the
# specular term alone (`output = "specular"`), with ks chosen so that no pixel reaches 1: a
# clamped pixel would hide exactly the difference being measured, at the peak.

# %%
ct = load_scene(sphere).with_values(
    {
        "render.model": "cook-torrance",
        "render.output": "specular",
        "material.roughness": 0.25,
        "material.f0": 0.2,
        "material.ks": 0.6,
    }
)
for variant in ("ggx", "beckmann"):
    brightest = render(ct.with_values({"material.distribution": variant, "material.denominator": "pi"}))
    assert brightest.color.max() < 1.0  # nothing clamps, so the differences are the models'
lesson.save(
    compare(ct, vary="material.distribution", values=["beckmann", "ggx"], differences=True), "beckmann_ggx"
)
lesson.save(compare(ct, vary="material.denominator", values=["four", "pi"], differences=True), "denominator")

# %% [markdown]
# ## Exercise 1: Cook-Torrance at normal incidence, by hand
# With N = L = V, H = N too: θh = 0, every G term is 1, and F = f0 (V·H = 1). Work out D, then
# ρs with the modern 4, for m = 0.3 and f0 = 0.04 (4 decimals), and predict the ratio of the
# document's π form to it.

# %%
my_rho_four, my_ratio_pi_to_four = None, None

# %%
n = np.array([0.0, 0.0, 1.0])
m, f0 = 0.3, 0.04
four = cook_torrance_brdf(n, n, n, m, f0, D_BECKMANN, G_COOK_TORRANCE, DENOM_FOUR)
pi_form = cook_torrance_brdf(n, n, n, m, f0, D_BECKMANN, G_COOK_TORRANCE, DENOM_PI)
predict("ρs with the 4", my_rho_four, round(float(four), 4), 1e-4)
predict("π form / 4 form", my_ratio_pi_to_four, round(float(pi_form / four), 4), 1e-3)
assert np.isclose(four, f0 / (4 * np.pi * m * m)) and abs(four - 0.03537) < 1e-5
assert np.isclose(pi_form, f0 / (np.pi**2 * m * m)) and abs(pi_form - 0.04503) < 1e-5
assert np.isclose(pi_form / four, 4 / np.pi)
# GGX has the same peak for α = m: D(0) = 1/(π α²).
assert np.isclose(cook_torrance_brdf(n, n, n, m, f0, D_GGX, G_COOK_TORRANCE, DENOM_FOUR), four)

# %% [markdown]
# ## Exercise 2: Fresnel
# Glass has ior 1.5. Predict how much it reflects head-on (f0), and with Schlick at 60° from the
# normal (cos θ = 0.5). At grazing incidence, every surface becomes a mirror (F → 1).
# (`raster-edu exercise check schlick FILE.py` grades your own Fresnel function.)

# %%
my_f0_glass, my_fresnel_60 = None, None

# %%
predict("f0 of glass", my_f0_glass, round(f0_from_ior(1.5), 4))
predict("Schlick at 60°", my_fresnel_60, round(float(schlick_fresnel(0.5, 0.04)), 4), 1e-3)
assert np.isclose(f0_from_ior(1.5), 0.04)
assert schlick_fresnel(1.0, 0.04) == 0.04 and schlick_fresnel(0.0, 0.04) == 1.0
assert np.isclose(schlick_fresnel(0.5, 0.04), 0.04 + 0.96 / 32)

# %% [markdown]
# ## Oren-Nayar: rough diffuse
# `scenes/oren_nayar.toml`: a clay sphere lit from near the camera. As σ grows the disc looks
# flatter: at σ = 1 the rim is as bright as the centre, the flat look of the full moon. Two
# things in the figure are the model's, not the moon's: the whole disc gets *darker* as σ grows,
# and at σ = 1 the centre is even a little darker than the ring around it. The model here is
# Oren and Nayar's *qualitative* one, without the light the facets pass to each other
# (interreflection), which would give some of that energy back.

# %%
clay = load_scene(scene_path("oren_nayar.toml")).with_values(
    {"image.width": lesson.size, "image.height": lesson.size}
)
lesson.save(compare(clay, vary="material.sigma", values=[0.0, 0.4, 1.0]), "oren_nayar_sigma")

# %% [markdown]
# ## Exercise 3: σ = 0 is Lambert, exactly
# `A = 1 − 0.5 σ²/(σ² + 0.33) = 1` and `B = 0.45 σ²/(σ² + 0.09) = 0` at σ = 0, so the factor
# is `N·L` — the render is Lambert's, bit for bit. With σ = 1 the rim is brighter relative to the
# centre: about as bright as the centre (measured two pixels inside the lit edge of the middle row).

# %%
smooth_clay = render(clay.with_values({"material.sigma": 0.0})).color
lambert_clay = render(clay.with_values({"render.model": "lambert"})).color
assert np.array_equal(smooth_clay, lambert_clay)


def rim_to_centre(image):
    middle = image.shape[0] // 2
    row = image[middle, :, 0]
    lit = np.flatnonzero(row > 0.1)
    return row[lit[0] + 2] / row[middle]


rough_clay = render(clay.with_values({"material.sigma": 1.0})).color
print(f"rim/centre: Lambert {rim_to_centre(smooth_clay):.2f}, σ = 1 {rim_to_centre(rough_clay):.2f}")
assert rim_to_centre(rough_clay) > max(rim_to_centre(smooth_clay) + 0.3, 0.85)

# %% [markdown]
# ## Energy conservation: the directional albedo
# Shine light on a surface from one direction and catch everything it reflects, over the whole
# hemisphere: the fraction is the **directional albedo** (`raster_edu.teaching.energy.directional_albedo`,
# a deterministic quadrature over the hemisphere with the renderer's own reflection functions).
# It must never exceed 1. In this renderer's convention (a light's intensity is π × the
# irradiance it delivers head-on) the Lambert term's albedo is exactly `kd`.
#
# * **Plain Phong** has no `N·L` in its specular factor, so its BRDF grows like `1/(N·L)`
#   towards grazing light, where it reflects far more than arrives: it does **not** conserve
#   energy. At normal incidence its albedo is `2/(n + 2)`: sharp highlights lose energy instead.
# * **Normalised Phong** (`(n + 2)/2π`) reflects exactly 1 at normal incidence and less elsewhere.
# * **Normalised Blinn-Phong** (`(n + 8)/8π`) is an approximation: it overshoots 1 slightly (at most
#   7.5 %) near normal incidence — the stated exception.
# * **Cook-Torrance** with the modern 4 stays below 1; with the document's π it is 4/π larger and
#   can exceed 1 — the other stated exception.
# * **Oren-Nayar** stays at or below 1.

# %%
quick = {"n_theta": 96, "n_phi": 192}
entries = [
    ("phong n = 1", "phong", {"shininess": 1.0, "kd": 0.0, "ks": 1.0}),
    ("phong-normalized n = 32", "phong-normalized", {"shininess": 32.0, "kd": 0.0, "ks": 1.0}),
    ("blinn-phong-normalized n = 9", "blinn-phong-normalized", {"shininess": 9.0, "kd": 0.0, "ks": 1.0}),
    (
        "cook-torrance, 4, m = 0.3, f0 = 1",
        "cook-torrance",
        {"roughness": 0.3, "f0": 1.0, "kd": 0.0, "ks": 1.0},
    ),
    (
        "cook-torrance, π, m = 0.3, f0 = 1",
        "cook-torrance",
        {"roughness": 0.3, "f0": 1.0, "kd": 0.0, "ks": 1.0, "denominator": "pi"},
    ),
    ("oren-nayar σ = 0.5, kd = 1", "oren-nayar", {"sigma": 0.5, "kd": 1.0}),
]
lesson.save(albedo_figure(entries, angles_deg=range(0, 90, 10), **quick), "albedo")

# %% [markdown]
# ## Exercise 4: plain Phong breaks the rule, the normalised forms keep it
# Phong with n = 0 has specular factor 1 wherever the light is above the surface. Its BRDF is
# `factor / (π cos θ_i)` (lesson 13): predict its albedo for light at 60° — is it at most 1? — and,
# harder, its albedo at normal incidence for n = 8.

# %%
my_albedo_n0_60, my_albedo_n8_0 = None, None

# %%
mirror_white = {"kd": 0.0, "ks": 1.0}
phong_n0 = directional_albedo("phong", 60.0, {"shininess": 0.0, **mirror_white}, **quick).total
phong_n8 = directional_albedo("phong", 0.0, {"shininess": 8.0, **mirror_white}, **quick).total
predict("Phong n = 0 at 60°", my_albedo_n0_60, round(phong_n0, 3), 1e-2)  # 1/cos θ_i
predict("Phong n = 8 head-on", my_albedo_n8_0, round(phong_n8, 3), 1e-2)  # 2/(n + 2)
assert np.isclose(phong_n0, 2.0)
assert np.isclose(
    directional_albedo("phong", 0.0, {"shininess": 8.0, **mirror_white}, **quick).total, 0.2, rtol=1e-3
)
for angle in (0.0, 30.0, 60.0, 80.0):
    albedo = directional_albedo("phong-normalized", angle, {"shininess": 32.0, **mirror_white}, **quick).total
    assert albedo <= 1.0 + 1e-3, (angle, albedo)
assert np.isclose(
    directional_albedo("phong-normalized", 0.0, {"shininess": 32.0, **mirror_white}, **quick).total,
    1.0,
    rtol=1e-3,
)
blinn = directional_albedo("blinn-phong-normalized", 0.0, {"shininess": 9.0, **mirror_white}, **quick).total
assert 1.0 < blinn < 1.076  # the stated exception: (n + 8)/8π overshoots a little
print(f"normalised Blinn-Phong n = 9 at normal incidence: albedo {blinn:.4f}")

# %% [markdown]
# ## Exercise 5: Cook-Torrance, 4 against π, and Oren-Nayar
# A perfect reflector (f0 = 1): with 4 in the denominator the facets can only lose light to
# masking, never gain it; with π the same surface reflects 4/π as much — more than arrives.

# %%
for angle in (0.0, 45.0, 75.0):
    ct_four = directional_albedo(
        "cook-torrance", angle, {"roughness": 0.3, "f0": 1.0, **mirror_white}, **quick
    )
    ct_pi = directional_albedo(
        "cook-torrance", angle, {"roughness": 0.3, "f0": 1.0, "denominator": "pi", **mirror_white}, **quick
    )
    assert ct_four.total <= 1.0 + 1e-3 and np.isclose(ct_pi.total, ct_four.total * 4 / np.pi)
assert (
    directional_albedo(
        "cook-torrance", 0.0, {"roughness": 0.3, "f0": 1.0, "denominator": "pi", **mirror_white}, **quick
    ).total
    > 1.0
)
for angle in (0.0, 45.0, 80.0):
    assert directional_albedo("oren-nayar", angle, {"sigma": 0.5, "kd": 1.0}, **quick).total <= 1.0 + 1e-9

# %% [markdown]
# ## Parameter matching: a fair comparison
# A Phong exponent, a Blinn-Phong exponent and a Cook-Torrance roughness all set how wide the
# highlight is, each on its own scale. `raster_edu.teaching.matching` converts between them: by the rules
# of thumb (`n_blinn ≈ 4 n_phong`, `m ≈ √(2/(n_blinn + 2))`), or by making the lobes equally
# wide where they fall to half their peak. Here every model gets the parameter matched to
# Blinn-Phong n = 32, so the figure compares the *shapes* of the models, not arbitrary numbers.
# Matched in width, not in height: Cook-Torrance's highlight is dimmer because its Fresnel term
# with f0 = 0.04 reflects only 4 % head-on, as a plastic does.

# %%
shiny = load_scene(sphere).with_values({"material.shininess": 32.0})
lesson.save(
    compare(shiny, vary="model", values=["phong", "blinn-phong", "gaussian", "cook-torrance"], match=True),
    "matched_models",
)

# %% [markdown]
# ## Exercise 6: matching by hand
# Blinn-Phong's `cosⁿ δ` falls to ½ at `δ = acos(2^(−1/n))`. Phong's lobe is `cosⁿ ψ` with
# ψ ≈ 2δ, so the matching Phong exponent solves `cosⁿ(2δ) = ½`. Predict it for Blinn n = 32: is
# it exactly the rule of thumb's 32/4 = 8, a little less, or a little more?

# %%
my_phong_exponent = None

# %%
delta = np.arccos(2 ** (-1 / 32))
by_hand = -np.log(2) / np.log(np.cos(2 * delta))
predict("the matched Phong exponent", my_phong_exponent, round(float(by_hand), 2), 1e-2)
assert abs(np.degrees(delta) - 11.9) < 0.05
assert np.isclose(match_parameter(32.0, "blinn-phong", "phong").value, by_hand)
assert match_parameter(32.0, "blinn-phong", "phong", method="classic").value == 8.0
print(f"Blinn-Phong n = 32 matches Phong n = {by_hand:.2f} (rule of thumb: 8)")
