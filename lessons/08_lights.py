# ---
# jupyter:
#   jupytext:
#     formats: py:percent
#     text_representation:
#       extension: .py
#       format_name: percent
# ---

# %% [markdown]
# # Lesson 08: lights — directional, point, spot, area, attenuation
#
# * An **ambient** light adds `ka·I_a·C` everywhere: a crude stand-in for light bounced around
#   the room.
# * A **directional** light is infinitely far away (the sun): one direction L = −direction for
#   every point, no falloff.
# * A **point** light sits at a position: L points from the surface to it, and its strength falls
#   with distance d as `1/(c + l·d + q·d²)`; the physical law is the inverse square (q only,
#   `attenuation = "inverse-square"`).
# * A **spot** light is a point light with a cone: full strength within `inner_deg` of its axis,
#   nothing beyond `outer_deg`, and a smooth step between them.
# * An **area** light is a glowing rectangle. The renderer replaces it by k × k point lights at
#   the centres of a grid of cells, each carrying 1/k² of its power; with shadows on, every
#   sample casts its own shadow, and where only some samples are hidden the shadow is *soft*.
#
# Lights add: each contributes its own diffuse and specular terms. All of this is one function
# per idea in `raster_edu/shade/lighting.py` (`attenuation`, `cone_falloff`, `spot_factor`,
# `area_samples`).

# %%
import numpy as np

from raster_edu import render
from raster_edu.scene.schema import load_scene
from raster_edu.shade.lighting import area_samples, attenuation, cone_falloff, pack_lights
from raster_edu.teaching.course import predict, scene_path, setup
from raster_edu.teaching.explain import explain
from raster_edu.teaching.plotting import compare, light_grid

lesson = setup("08")
size = {"width": lesson.size, "height": lesson.size}
scene = {
    "image": size,
    "lights": [
        {"type": "ambient", "intensity": 0.3},
        {"type": "point", "position": [2.0, 2.0, 2.0], "attenuation": [1.0, 0.0, 0.2], "intensity": 2.5},
        {"type": "directional", "direction": [1.0, 0.2, -0.4], "color": [0.3, 0.5, 1.0], "intensity": 1.5},
    ],
}
lesson.save(light_grid(scene), "each_light")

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
first, last = (
    explain(scene, col, row).data["points"][0]["lights"][1] for row, col in (covered[0], covered[-1])
)
assert np.allclose(first["L"], last["L"]) and first["attenuation"] == 1.0
assert np.allclose(first["L"], -np.array([1.0, 0.2, -0.4]) / np.linalg.norm([1.0, 0.2, -0.4]))

# %% [markdown]
# ## Constant, linear, inverse-square
# A lamp one unit above a large floor, seen from above. The three falloffs are chosen to agree at
# d = 1, straight below the lamp: `[1, 0, 0]` (no falloff), `[0, 1, 0]` (1/d) and the physical
# `"inverse-square"` (1/d²). Farther out they part: the inverse square makes a pool of light.
# To judge by eye how a real bulb near a floor looks, the linear values must be encoded for the
# screen (`gamma = "srgb"`, lesson 14): shown linear, the pool one unit from the lamp's foot
# (1/(2·√2) ≈ 0.35 of the peak) would look about 3.5× darker than it is, and the falloff far
# harsher than a real one.

# %%
floor = {
    "image": size,
    "camera": {"eye": [0.0, -3.0, 3.5], "target": [0.0, 0.0, 0.0], "fov_y": 50.0},
    "mesh": {"primitive": "plane", "size": 6.0, "subdivisions": 24},
    "material": {"color": [0.9, 0.9, 0.85], "ka": 0.0, "kd": 0.9, "ks": 0.0},
    "lights": [{"type": "point", "position": [0.0, 0.0, 1.0], "attenuation": [1.0, 0.0, 0.0]}],
    "render": {"gamma": "srgb"},  # encoded for the display: the falloff as the eye would see it
}
falloffs = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], "inverse-square"]
lesson.save(compare(floor, vary="lights.0.attenuation", values=falloffs), "attenuation")

# %% [markdown]
# ## Exercise 3: twice the distance, a quarter of the light
# A square lit head-on by an inverse-square point light, once from 0.8 and once from 1.6. Predict
# the ratio of the two pixel values (near over far), then check it with the library's own
# `attenuation` function and with a render.

# %%
my_ratio = None

# %%
_, rows = pack_lights(
    [
        {
            "type": "point",
            "position": [0, 0, 0],
            "color": [1, 1, 1],
            "intensity": 1.0,
            "attenuation": "inverse-square",
        }
    ]
)
assert attenuation(rows[0], 1.0) == 1.0 and attenuation(rows[0], 2.0) == 0.25


def lit(distance):
    square = {
        "image": {"width": 8, "height": 8},
        "camera": {"projection": "orthographic", "height": 0.1},
        "mesh": {"primitive": "plane", "size": 0.1},
        "material": {"ka": 0.0, "ks": 0.0, "kd": 1.0, "color": [1.0, 1.0, 1.0]},
        "lights": [
            {
                "type": "point",
                "position": [0.0, 0.0, distance],
                "intensity": 0.1,
                "attenuation": "inverse-square",
            }
        ],
    }
    return render(square).color[4, 4, 0]


predict("near / far", my_ratio, round(float(lit(0.8) / lit(1.6)), 2), tolerance=0.01)
assert np.isclose(lit(0.8) / lit(1.6), 4.0, rtol=0.01)

# %% [markdown]
# ## Spot lights: the cone
# The same floor under a spot pointing straight down from height 1.5. θ is the angle between the
# spot's axis and the direction to the lit point. The *spot factor* is 1 for θ ≤ inner, 0 for
# θ ≥ outer, and between them the smoothstep `t²(3 − 2t)` of
# `t = (cos θ − cos outer)/(cos inner − cos outer)` — it leaves both ends with zero slope, so
# the rim of the pool shows no edge. Inner = outer makes a hard-edged disc.

# %%
spot_floor = {
    **floor,
    "lights": [
        {"type": "ambient", "intensity": 0.05},
        {
            "type": "spot",
            "position": [0.0, 0.0, 1.5],
            "direction": [0.0, 0.0, -1.0],
            "inner_deg": 25.0,
            "outer_deg": 25.0,
            "attenuation": [1.0, 0.0, 0.0],
        },
    ],
}
lesson.save(compare(spot_floor, vary="lights.1.outer_deg", values=[25.0, 35.0, 45.0]), "spot_outer_cone")
lesson.save(
    compare(
        load_scene(spot_floor).with_values({"lights.1.outer_deg": 35.0}),
        vary="lights.1.inner_deg",
        values=[35.0, 20.0, 5.0],
    ),
    "spot_inner_cone",
)

# %% [markdown]
# ## Exercise 4: the spot factor by hand
# Inner 10°, outer 30°, a point 20° off the axis. Work out t and the spot factor with the formula
# above (is it 0.5, because 20° is halfway? less? more?) and check it against the library's
# `cone_falloff`.

# %%
my_spot_factor = None

# %%
cos_inner, cos_outer = np.cos(np.radians([10.0, 30.0]))
t = (np.cos(np.radians(20.0)) - cos_outer) / (cos_inner - cos_outer)
by_hand = t * t * (3 - 2 * t)
predict(
    "spot factor at 20°",
    my_spot_factor,
    round(float(cone_falloff(np.cos(np.radians(20.0)), cos_inner, cos_outer)), 4),
    1e-3,
)
assert abs(by_hand - 0.6768) < 1e-4  # not 0.5: the step is in cos θ, and smoothstep bends it
assert np.isclose(cone_falloff(np.cos(np.radians(20.0)), cos_inner, cos_outer), by_hand)
assert cone_falloff(np.cos(np.radians(9.0)), cos_inner, cos_outer) == 1.0
assert cone_falloff(np.cos(np.radians(31.0)), cos_inner, cos_outer) == 0.0

# %% [markdown]
# ## Exercise 5: the spot factor at a pixel
# `explain` reports the angle off the axis and the spot factor it used. Work the factor out from
# the geometry (the lit point's position and the light's) and compare.

# %%
wide = load_scene(spot_floor).with_values({"lights.1.inner_deg": 15.0, "lights.1.outer_deg": 35.0})
frame = render(wide)
pool = render(wide, output="light:1").color.max(axis=2)
rim = np.argwhere((pool > 0.05) & (pool < 0.6 * pool.max()))  # in the smooth step, not the core
row, col = rim[len(rim) // 2]
spot = explain(wide, col, row).data["points"][0]["lights"][0]
p = np.array(explain(wide, col, row).data["points"][0]["position"])
theta = np.degrees(
    np.arccos((np.array([0.0, 0.0, 1.5]) - p)[2] / np.linalg.norm(np.array([0.0, 0.0, 1.5]) - p))
)
t = (np.cos(np.radians(theta)) - np.cos(np.radians(35.0))) / (
    np.cos(np.radians(15.0)) - np.cos(np.radians(35.0))
)
print(f"pixel ({col}, {row}): {theta:.2f}° off the axis, spot factor {spot['spot']:.4f}")
assert 15.0 < theta < 35.0 and np.isclose(spot["angle_from_axis_deg"], theta)
assert np.isclose(spot["spot"], t * t * (3 - 2 * t))

# %% [markdown]
# ## Area lights and soft shadows
# `scenes/area_light_shadows.toml`: a sphere on a floor under a 1.5 × 1.5 panel. With one sample
# the panel is a point light at its centre and the shadow is hard. With 4 and 16 samples each
# sample casts its own shadow; near the edge of the shadow some samples are hidden behind the
# sphere and others are not: the **penumbra**. (A real panel is the limit of infinitely many
# samples; 16 already shows the idea, and its 4 × 4 pattern is visible as faint steps.)

# %%
panel = load_scene(scene_path("area_light_shadows.toml")).with_values(
    {"image.width": lesson.size, "image.height": round(lesson.size * 0.75), "render.shadow_map_size": 256}
)
lesson.save(compare(panel, vary="lights.1.samples", values=[1, 4, 16]), "area_light_samples")

# %% [markdown]
# ## Exercise 6: where the samples are, and what each carries
# A 1 × 1 panel of intensity 2 with 4 samples, one at the centre of each cell. Predict where the
# samples sit (their offsets from the panel's centre) and the intensity each carries; `explain`
# lists them.

# %%
my_offset, my_sample_intensity = None, None

# %%
square_panel = {
    "type": "area",
    "position": [0.0, 0.0, 2.0],
    "normal": [0.0, 0.0, -1.0],
    "up": [0.0, 1.0, 0.0],
    "size": [1.0, 1.0],
    "samples": 4,
    "color": [1.0, 1.0, 1.0],
    "intensity": 2.0,
    "attenuation": [1.0, 0.0, 0.0],
}
points = area_samples(square_panel)
predict("offset of a sample along each axis", my_offset, float(np.abs(points[0, 0])))
assert np.allclose(
    sorted(map(tuple, points)), [(-0.25, -0.25, 2), (-0.25, 0.25, 2), (0.25, -0.25, 2), (0.25, 0.25, 2)]
)
under_panel = {**floor, "lights": [square_panel]}
samples = explain(under_panel, centre, centre).data["points"][0]["lights"]
predict("intensity per sample", my_sample_intensity, float(samples[0]["radiance"][0]))
assert len(samples) == 4 and all(np.allclose(s["radiance"], 0.5) for s in samples)

# %% [markdown]
# ## Exercise 7: the penumbra is partly lit
# In the 16-sample render some floor pixels are darker than with shadows off but brighter than
# the ambient term alone: only part of the panel sees them. With one sample there are (almost)
# none: the hard shadow is all or nothing.


# %%
def partly_lit(samples):
    variant = panel.with_values({"lights.1.samples": samples})
    shadowed, open_sky = render(variant).color.max(axis=2), render(variant, shadows=False).color.max(axis=2)
    ambient = render(variant, output="ambient").color.max(axis=2)
    return int(((shadowed < open_sky - 0.02) & (shadowed > ambient + 0.02)).sum())


soft, hard = partly_lit(16), partly_lit(1)
print(f"partly lit pixels: {soft} with 16 samples, {hard} with 1")
assert soft > 2 * max(hard, 1)
