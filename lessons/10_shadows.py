# ---
# jupyter:
#   jupytext:
#     formats: py:percent
#     text_representation:
#       extension: .py
#       format_name: percent
# ---

# %% [markdown]
# # Lesson 10: shadows
#
# There are two kinds of shadow. An **attached** shadow is the side of an object that faces away
# from the light: `N·L ≤ 0`, so the diffuse and specular terms vanish and only ambient light is
# left. The lighting equation produces it by itself. A **cast** shadow falls on a surface because
# *another* surface blocks the light; to draw it the renderer must ask, for every point, whether
# the light can see it — with a *shadow map*, a depth image rendered from the light by the same
# rasterizer (`[render] shadows = true`, `raster_edu/shade/shadows.py`). The first half of this lesson
# is about attached shadows, the second about cast shadows, their bias and shadow acne.

# %%
import numpy as np
from matplotlib.figure import Figure

from raster_edu import render
from raster_edu.scene.meshes import plane
from raster_edu.teaching.course import predict, setup
from raster_edu.teaching.explain import explain
from raster_edu.teaching.plotting import compare, component_grid, image_grid, render_component
from raster_edu.teaching.shadow_views import shadow_acne, shadow_map_image

lesson = setup("10")
side_lit = {
    "image": {"width": lesson.size, "height": lesson.size},
    "lights": [{"type": "ambient", "intensity": 0.6}, {"type": "directional", "direction": [-1.0, 0.0, 0.0]}],
}

# %%
lesson.save(component_grid(side_lit, shadings=("phong",)), "attached_shadow")

# %% [markdown]
# ## Exercise 1: in the attached shadow only ambient light is left
# The light travels towards −x, so the left half of the sphere faces away from it. Wherever the
# diffuse term is zero, the pixel must equal the ambient term alone.

# %%
frame = render(side_lit)
diffuse = render_component(side_lit, "diffuse")
ambient = render_component(side_lit, "ambient")
shadowed = (frame.face_id >= 0) & (diffuse.max(axis=2) == 0.0)
assert shadowed.sum() > 0.3 * (frame.face_id >= 0).sum()
assert np.allclose(frame.color[shadowed], ambient[shadowed])
assert shadowed[:, : lesson.size // 2].sum() > 10 * shadowed[:, lesson.size // 2 :].sum()

# %% [markdown]
# ## Exercise 2: explain agrees
# At a pixel on the dark side, N·L is negative and the light's terms are zero.

# %%
row, col = np.argwhere(shadowed)[len(np.argwhere(shadowed)) // 2]
light = explain(side_lit, col, row).data["points"][0]["lights"][0]
assert light["N.L"] <= 0 and light["diffuse_factor"] == 0 and light["specular_factor"] == 0
print(f"N.L = {light['N.L']:.3f}; shadow test: {light['shadow']}")

# %% [markdown]
# ## Cast shadows: a shadow map
# A square lid hovers one unit above a floor, tilted by 25° (its right edge higher, so it faces
# the sun more squarely and looks brighter than the floor), and the sun shines at 45° (travelling towards +x).
# First the renderer draws the scene *from the sun* and keeps only depth: the shadow map. Then,
# shading a floor point, it projects the point into that map: if the map holds something nearer
# the sun than the point, the point is in shadow. The lid's shadow lands about one unit to the
# right: a lid point at height z throws its shadow z to the right, here from x ≈ 0.34 to 1.66.

# %%
floor, lid = plane(size=4.0, subdivisions=16), plane(size=1.0)
tilt = np.radians(25.0)
lid_vertices = np.stack(
    [lid.vertices[:, 0] * np.cos(tilt), lid.vertices[:, 1], 1.0 + lid.vertices[:, 0] * np.sin(tilt)], 1
)
stage = {
    "image": {"width": lesson.size, "height": lesson.size},
    "camera": {"projection": "orthographic", "height": 4.0, "eye": [0.0, 0.0, 5.0]},
    "mesh": {
        "vertices": np.concatenate([floor.vertices, lid_vertices]).tolist(),
        "faces": np.concatenate([floor.faces, lid.faces + len(floor.vertices)]).tolist(),
    },
    "material": {"ks": 0.0},
    "lights": [{"type": "ambient", "intensity": 0.5}, {"type": "directional", "direction": [1.0, 0.0, -1.0]}],
    "render": {"shadows": True, "shadow_map_size": 256},
}
depth_seen_by_sun = shadow_map_image(stage, 1)
figure = Figure(figsize=(10.5, 3.8), layout="constrained")
axes = figure.subplots(1, 3)
for ax, image, title in zip(
    axes, (render(stage, shadows=False).color, render(stage).color), ("shadows off", "shadows on")
):
    ax.imshow(image, interpolation="nearest")
    ax.set_title(title)
shown = axes[2].imshow(depth_seen_by_sun, cmap="gray", vmin=0.0, vmax=1.0, interpolation="nearest")
axes[2].set_title("the shadow map: depth seen by the sun")
figure.colorbar(shown, ax=axes[2], shrink=0.85, label="light-space depth (0 = nearest the sun)")
for ax in axes:
    ax.set_axis_off()
lesson.save(figure, "shadow_map")

# %% [markdown]
# ## Exercise 3: a point in full shadow gets only ambient light
# Below the middle of the lid's shadow nothing of the sun arrives: the pixel
# equals the ambient term. `explain` shows the shadow factor the lighting equation used.

# %%
centres = (np.arange(lesson.size) + 0.5) / lesson.size * 4.0 - 2.0
x, y = np.meshgrid(centres, -centres)
umbra = (x > 0.7) & (x < 1.3) & (np.abs(y) < 0.3)
assert np.array_equal(render(stage).color[umbra], render(stage, output="ambient").color[umbra])
row, col = np.argwhere(umbra)[0]
sun = explain(stage, col, row).data["points"][0]["lights"][0]
print(f"at pixel ({col}, {row}): N.L = {sun['N.L']:.3f}, shadow factor = {sun['shadow']}")
assert sun["N.L"] > 0.7 and sun["shadow"] == 0.0

# %% [markdown]
# ## Exercise 4: shadow acne, and the bias that cures it
# A sphere cannot shadow the side that faces the light, so any shadow there is an error. Without
# a bias each point is compared with its own depth, rounded to the map's texel grid. Predict
# first: roughly what fraction of the lit side comes out wrongly shadowed — almost none, a
# quarter, about half, or all of it?

# %%
my_acne_fraction = None

# %%
sphere = {
    "image": {"width": lesson.size, "height": lesson.size},
    "lights": [{"type": "ambient", "intensity": 0.2}, {"type": "directional", "direction": [-1, -1, -1]}],
    "render": {"shadow_map_size": 128, "pcf": 1},
}
views = shadow_acne(sphere, biases=[(0.0, 0.0), (0.02, 0.0), (0.005, 1.0)])
lesson.save(
    image_grid([[v.color for v in views]], [[f"bias {v.bias}: {v.fraction:.0%} acne" for v in views]]), "acne"
)
predict("acne without a bias (to ±0.2)", my_acne_fraction, round(views[0].fraction, 2), tolerance=0.2)
# Stripes ("acne") where the rounding loses. A constant bias helps where the light hits the
# surface head-on; near the terminator the depth changes fast across one texel, which only the
# slope-scaled term `slope · texel · tan θ` follows.
assert views[0].fraction > 0.2 > views[1].fraction > views[2].fraction

# %% [markdown]
# ## Percentage-closer filtering: soft edges from a hard test
# The depth test is all or nothing, so a shadow map draws a staircase along the shadow's edge,
# one step per texel. PCF repeats the test over a `pcf × pcf` block of texels around the point
# and uses the fraction that passed: near the edge some texels see the lid and some do not, and
# the pixel is partly lit. (This softens the edge by a fixed number of texels; it is not a
# penumbra — an area light's soft shadow, lesson 08, comes from the light's size.)

# %%
# The block reaches (pcf − 1)/2 texels away, where a tilted floor is that many texels' slope
# deeper: the slope bias grows with it, to about (pcf + 1)/2 (4 for pcf = 7), or the block
# shadows the floor itself.
# The stage is turned 30° about the vertical so that the lid's edges cross the map's texel grid
# at a slant: an edge lined up with the grid casts a straight shadow edge and hides the staircase.
coarse = {
    **stage,
    "mesh": {**stage["mesh"], "rotate_deg": [0.0, 0.0, 30.0]},
    "render": {"shadows": True, "shadow_map_size": 64, "shadow_bias": [0.002, 4.0]},
}
pcf_values = [1, 3, 7]
lesson.save(compare(coarse, vary="pcf", values=pcf_values), "pcf")

# %% [markdown]
# ## Exercise 5: PCF makes partly lit pixels, in steps of 1/pcf²
# Count the floor pixels that are neither fully lit nor in full shadow. Predict first: how many
# are there with pcf = 1? And at such a pixel with pcf = 7, the fraction of the block that passed
# is a multiple of what?

# %%
my_partly_lit_at_pcf_1, my_step_at_pcf_7 = None, None

# %%
lit_floor = render(coarse, shadows=False).color
ambient_floor = render(coarse, output="ambient").color


def partly_lit(pcf):
    image = render(coarse, pcf=pcf).color
    between = (image > ambient_floor + 1e-4) & (image < lit_floor - 1e-4)
    return np.argwhere(between.any(axis=2))


counts = [len(partly_lit(pcf)) for pcf in pcf_values]
print("partly lit pixels for pcf 1, 3, 7:", counts)
predict("partly lit pixels at pcf = 1", my_partly_lit_at_pcf_1, counts[0])
predict("the step of the lit fraction at pcf = 7", my_step_at_pcf_7, 1 / 49, 1e-3)
assert counts[0] == 0 and counts[0] < counts[1] < counts[2]
row, col = partly_lit(7)[len(partly_lit(7)) // 2]
sun = explain(coarse, col, row, pcf=7).data["points"][0]["lights"][0]
assert 0.0 < sun["shadow"] < 1.0 and sun["shadow_test"].startswith("partly lit")
assert np.isclose(sun["shadow"] * 49, round(sun["shadow"] * 49))
print(f"pixel ({col}, {row}): {round(sun['shadow'] * 49)} of 49 texels see the sun")
