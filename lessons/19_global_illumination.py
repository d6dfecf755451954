# ---
# jupyter:
#   jupytext:
#     formats: py:percent
#     text_representation:
#       extension: .py
#       format_name: percent
# ---

# %% [markdown]
# # Lesson 19: global illumination and the ambient hack
#
# "Ambient illumination — an approximation for global illumination … a total hack", say the
# course documents. Global illumination is all the light that reaches a point after bouncing off
# other surfaces. This lesson draws one scene, the Cornell box, five ways and measures each
# against the most faithful of them, a **path-traced reference**:
#
# 1. *local lighting + ambient*: the lamp as an area light with ray-traced shadows, plus a
#    constant ambient term — the lighting equation of lessons 04–10;
# 2. the same with **ambient occlusion** darkening the ambient term where the sky is hidden;
# 3. **radiosity** (lesson 18): diffuse interreflection solved on patches;
# 4. **path tracing**: Monte Carlo paths from the eye, the rendering equation itself.

# %%
import numpy as np

from raster_edu import load_scene, render
from raster_edu.gi.occlusion import ray_traced_ao, screen_space_ao
from raster_edu.gi.pathtrace import path_trace
from raster_edu.render import encode_gamma
from raster_edu.teaching.course import scene_path, setup
from raster_edu.teaching.plotting import image_grid
from raster_edu.teaching.plotting_gi import methods_figure

lesson = setup("19")
small = lesson.size < 200
box = load_scene(scene_path("cornell_box.toml")).with_values(
    {
        "image.width": lesson.size,
        "image.height": lesson.size,
        "radiosity.patches": 250 if small else 1500,
        "render.samples": 16 if small else 100,
        "render.ao_samples": 16 if small else 64,
        "render.ao_distance": 150.0,
    }
)


def display(radiance):
    """Linear radiance to display values, as the scene asks: Reinhard, then sRGB."""
    return encode_gamma(radiance / (1.0 + radiance), "srgb")


# %% [markdown]
# ## The reference: path tracing
# Each pixel averages `samples` paths. At every bounce a path looks straight at a random point of
# the lamp (*next-event estimation*), then carries on in a random direction drawn with the
# cosine's density, until Russian roulette ends it. The tracer also returns each pixel's
# standard error, its own error bar.

# %%
reference, error, _ = path_trace(box, progress=False)
relative = np.median(error / np.maximum(reference, 1e-9))
print(f"{box.render['samples']} paths a pixel; median relative error {relative:.1%}")

# %% [markdown]
# ## The local model, with its ambient hack
# The lamp becomes an area light of the same size and power (16 point samples, ray-traced
# shadows), and an ambient light stands in for everything that bounces. The ambient intensity
# is tuned by eye — there is no right value, which is the point.

# %%
lamp = {
    "type": "area",
    "position": [0.0, 548.6, 0.1],
    "normal": [0.0, -1.0, 0.0],
    "up": [0.0, 0.0, 1.0],
    "size": [130.0, 105.0],
    "samples": 16,
    # the lamp's radiance times its area, as a light's intensity (I = π · irradiance head-on)
    "color": [17.0 / 17.0, 12.0 / 17.0, 4.0 / 17.0],
    "intensity": 17.0 * 130.0 * 105.0 / np.pi,
    "attenuation": "inverse-square",
}
ambient = {"type": "ambient", "intensity": 0.08}
data = box.as_dict()
for obj in data["objects"]:
    obj["material"]["ka"] = 1.0  # the scene's surfaces take no ambient light of their own
data["lights"] = [ambient, lamp]
data["render"].update(method="raytrace", shadows=True, tone_mapping="none", gamma=1.0)
local = load_scene(data)
local_color = render(local).color.astype(float)

# %% [markdown]
# ## Ambient occlusion: the hack, refined
# The share of the hemisphere above each point that is open (cosine-weighted, within
# `ao_distance`), measured with rays — and, as real-time renderers do, with only the depth
# buffer (SSAO), which knows nothing of what the camera cannot see.
#
# `[render] ambient_occlusion = "ray-traced"` (or `"screen-space"`) multiplies the ambient term,
# and nothing else, by it: `c = AO · ka·I_a·C + Σ lights`. The check below takes the AO'd image
# apart again: what AO removed is `(1 − AO)` times the ambient term.

# %%
ao = ray_traced_ao(box)
ssao = screen_space_ao(box)
with_ao = render(local, ambient_occlusion="ray-traced").color.astype(float)
ambient_term = render(local, output="ambient").color.astype(float)
removed = local_color - with_ao  # what AO took away
predicted = (1.0 - ao[..., None]) * ambient_term
gap = np.abs(removed - predicted).max()
print(f"AO removed at most {removed.max():.4f}; (1 − AO)·ambient differs from that by {gap:.1e}")
lesson.save(image_grid([[ao, ssao]], [["ray-traced AO", "screen-space AO (SSAO)"]]), "occlusion")

# %% [markdown]
# ## Exercise 1: predict, then check — where is AO darkest?
# Before you look at the figure: which pixels have the smallest AO — the corners of the room, the
# feet of the blocks, or the middle of the floor? Then check with the numbers.

# %%
your_guess = None  # "corners", "feet" or "floor"
floor = render(box, output="ambient_occlusion").object_id == 0
print(f"median AO on the floor {np.median(ao[floor]):.2f}; darkest pixel {ao.min():.2f}")
assert ao.min() < np.median(ao[floor])

# %% [markdown]
# ## Radiosity, and all of them side by side
# Below each image: its luminance minus the reference's (red: too bright, blue: too dark).
# The ambient term lifts every surface alike — too much in the corners, too little where
# light really pools; AO puts the darkness back where it belongs, but neither can make the
# walls tint their neighbours. Radiosity does, for diffuse surfaces, as path tracing does for all.

# %%
solved = render(box, tone_mapping="none", gamma=1.0).color.astype(float)
images = {
    "local + ambient": display(local_color),
    "local + ambient · AO": display(with_ao),
    "radiosity": display(solved),
    "path traced": display(reference),
}
lesson.save(methods_figure(images, "path traced"), "methods")

# %% [markdown]
# ## Exercise 2: which is closest to the reference?
# Rank the three approximations by their mean difference from the path-traced image, and say
# why the ranking comes out as it does.

# %%
luminance = np.array([0.2126, 0.7152, 0.0722])
errors = {
    name: float(np.abs((image - images["path traced"]) @ luminance).mean()) for name, image in images.items()
}
for name, value in sorted(errors.items(), key=lambda item: item[1]):
    print(f"{name:>22}: {value:.4f}")
assert errors["radiosity"] < errors["local + ambient"]
