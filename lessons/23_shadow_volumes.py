# ---
# jupyter:
#   jupytext:
#     formats: py:percent
#     text_representation:
#       extension: .py
#       format_name: percent
# ---

# %% [markdown]
# # Lesson 23: shadow volumes
#
# Lesson 10 drew cast shadows with a *shadow map*: a depth image from the light, looked up at
# every point. Its answer is only as fine as its texels, so its edges are staircases. A
# **shadow volume** (Crow, 1977) draws the shadow as geometry instead: the closed region of
# space that a caster hides from the light. A point is in shadow exactly when it lies inside
# such a region — a question the rasterizer answers per pixel, exactly, with a *stencil buffer*.
# `[render] shadows = "volume"` (`raster_edu/shade/shadows/volumes.py`,
# `raster_edu/raster/stencil.py`, `raster_edu/shade/light_passes.py`).
#
# 1. **Silhouette.** A face is lit when it faces the light. On a closed mesh the silhouette is
#    the set of edges between a lit and an unlit face.
# 2. **The volume.** The unlit faces (the *near cap*), a copy of them pushed away from the light
#    (the *far cap*), and each silhouette edge swept away from the light (the *walls*) close up
#    into one watertight mesh around the shadowed space.
# 3. **Counting.** Rasterize the volume against the scene's depth buffer without drawing it:
#    each covered pixel adds +1 or −1 to a stencil count depending on whether the volume face
#    is a front or a back face, and whether it lies in front of or behind the visible surface.
#    A count of 0 means lit.

# %%
import time

import numpy as np
from matplotlib.figure import Figure

from raster_edu import render
from raster_edu.teaching.course import predict, setup
from raster_edu.teaching.shadow_views import volume_view

lesson = setup("23")
size = lesson.size
# One material for all three (the rasterizer shades one material per image so far).
clay = {"color": [0.8, 0.55, 0.4], "ks": 0.2}
floor = {"primitive": "plane", "size": 10.0, "subdivisions": 4, "material": clay}
ball = {
    "primitive": "icosphere",
    "subdivisions": 2,
    "scale": 0.55,
    "translate": [-0.7, 0.0, 0.9],
    "material": clay,
}
box = {
    "primitive": "cube",
    "size": 0.9,
    "rotate_deg": [0.0, 0.0, 30.0],
    "translate": [0.9, 0.4, 0.7],
    "material": clay,
}
scene = {
    "image": {"width": size, "height": size, "background": [0.6, 0.7, 0.85]},
    "camera": {"eye": [0.3, -4.4, 2.6], "target": [0.3, 0.6, 0.4], "up": [0.0, 0.0, 1.0], "fov_y": 45.0},
    "objects": [floor, ball, box],
    "lights": [{"type": "ambient", "intensity": 0.25}, {"type": "point", "position": [-2.5, -1.0, 4.0]}],
    "render": {"shadows": "volume"},
}

# %% [markdown]
# ## The silhouette and the volume it makes
# The yellow edges are the silhouettes of the ball and the box as the point light sees them.
# The right panel is the stencil count at every pixel: 1 where the visible surface lies inside
# one volume. The floor is an *open* mesh (it has no inside), so it casts no volume; it only
# receives shadows. The Utah teapot is open too (the lid's hole, the spout's ends): with
# `shadows = "volume"` it casts nothing, and shadow maps are the tool for it.

# %%
view = volume_view(scene, light=1)
frame = render(scene)
figure = Figure(figsize=(9.0, 4.4), layout="constrained")
axes = figure.subplots(1, 2)
axes[0].imshow(frame.color, interpolation="nearest")
for (x0, y0), (x1, y1) in view.silhouette_xy:
    axes[0].plot([x0 - 0.5, x1 - 0.5], [y0 - 0.5, y1 - 0.5], color="yellow", linewidth=1.2)
axes[0].set_xlim(-0.5, size - 0.5)
axes[0].set_ylim(size - 0.5, -0.5)
axes[0].set_title(f"silhouette edges: {len(view.silhouette_xy)}")
shown = axes[1].imshow(view.counts, cmap="magma", vmin=0, vmax=2, interpolation="nearest")
axes[1].set_title(f"stencil count (z-fail), {view.volume_triangles} volume triangles")
figure.colorbar(shown, ax=axes[1], shrink=0.8, ticks=[0, 1, 2])
for ax in axes:
    ax.set_axis_off()
lesson.save(figure, "silhouettes_and_counts")

# %% [markdown]
# ## Exercise 1: two shadows on top of each other
# Shrink the box and move it under the ball, so that its shadow overlaps the ball's. Each light
# has its own volumes and its own stencil pass; within one light, overlapping volumes add up.
# Predict: what is the largest stencil count on the floor for one light where the ball's
# and the box's shadows overlap?

# %%
my_overlap_count = None

# %%
overlap = {
    **scene,
    "objects": [floor, ball, {**box, "size": 0.5, "translate": [-0.2, 0.6, 0.3]}],
}
counts = volume_view(overlap, light=1).counts
floor_pixels = render(overlap).object_id == 0
predict("the largest count on the floor", my_overlap_count, int(counts[floor_pixels].max()))
assert counts[floor_pixels].max() == 2 and counts.min() >= 0

# %% [markdown]
# ## z-pass and z-fail
# There are two ways to count. **z-pass** counts the volume faces *in front of* the visible
# surface: +1 for a front face (the ray from the eye enters a volume), −1 for a back face (it
# leaves). Whatever is left is the number of volumes the ray is inside when it reaches the
# surface — provided it started outside all of them. **z-fail** (Carmack's reverse) counts the
# faces *behind* the surface instead: +1 for a back face, −1 for a front face, the volumes the
# ray leaves after the surface. For a closed volume both are the same number: the crossings in
# front and behind cancel in total.
#
# Until the eye is inside a volume. The near plane then cuts the volume open right in front of
# the eye, the entry is never drawn, and every z-pass count is off by one: lit and shadow swap.
# z-fail never looks in front of the surface, so the near plane cannot hurt it; it needs the
# far end instead, which is why the volume is closed by a far cap and drawn with its depth
# clamped at the far plane rather than clipped. Below, the eye sits in the ball's shadow,
# between the ball and the floor (red: count 1 or more, in shadow; grey: 0, lit; blue: −1).

# %%
inside = {
    **scene,
    "camera": {"eye": [0.2, 0.2, 0.4], "target": [1.6, 0.7, 0.0], "up": [0.0, 0.0, 1.0], "fov_y": 80.0,
               "near": 0.01},
}  # fmt: skip
z_pass, z_fail = volume_view(inside, 1, "zpass"), volume_view(inside, 1, "zfail")
figure = Figure(figsize=(10.5, 3.8), layout="constrained")
axes = figure.subplots(1, 3)
for ax, image, title in zip(
    axes,
    (render(inside, shadows="map").color, z_pass.counts, z_fail.counts),
    ("shadow map (for reference)", "z-pass count: off by one", "z-fail count: right"),
):
    ax.imshow(image, cmap="coolwarm", vmin=-1, vmax=1, interpolation="nearest")
    ax.set_title(title)
    ax.set_axis_off()
lesson.save(figure, "zpass_vs_zfail")

# %% [markdown]
# ## Exercise 2: z-pass is off by exactly one
# With the eye inside one volume, where is z-pass's count different from z-fail's, and by how
# much?

# %%
seen = z_fail.face_id >= 0
difference = (z_pass.counts - z_fail.counts)[seen]
print("z-pass − z-fail over the pixels that show a surface:", np.unique(difference))
assert np.all(difference == -1)

# %% [markdown]
# ## Volumes against maps: the same scene both ways
# A shadow map of 128² texels and no filtering (`pcf = 1`) beside the shadow volumes. They
# agree everywhere but along the shadow's edges, where the map's texels show as steps; the
# volume's edge is the caster's silhouette, projected exactly. Where they differ, the volume is
# right: a point is lit or not, and the map can only answer to within a texel.
#
# The cost is of another kind. A map costs one depth render per light (six for a point light's
# cube) at the map's size, whatever the camera sees. A volume costs one stencil pass per light
# at the *screen's* size, filling every pixel that any wall or cap covers — and the walls of a
# large caster near the camera cover much of the screen — plus one lighting pass per light
# (each light's share is masked separately). The timings below are this machine's, at this
# lesson's image size.

# %%
maps = {**scene, "render": {"shadows": "map", "shadow_map_size": 128, "pcf": 1}}
images = {}
seconds = {}
for name, settings in (("map", maps), ("volume", scene)):
    render(settings)  # compile and cache once
    start = time.perf_counter()
    images[name] = render(settings).color
    seconds[name] = time.perf_counter() - start
differ = np.abs(images["map"] - images["volume"]).max(axis=2)
figure = Figure(figsize=(10.5, 3.8), layout="constrained")
axes = figure.subplots(1, 3)
axes[0].imshow(images["map"], interpolation="nearest")
axes[0].set_title(f"shadow map 128², {seconds['map'] * 1e3:.0f} ms")
axes[1].imshow(images["volume"], interpolation="nearest")
axes[1].set_title(f"shadow volumes, {seconds['volume'] * 1e3:.0f} ms")
axes[2].imshow(differ, cmap="gray", vmin=0.0, vmax=max(float(differ.max()), 1e-6), interpolation="nearest")
axes[2].set_title(f"|difference|: {int((differ > 1e-6).sum())} pixels")
for ax in axes:
    ax.set_axis_off()
lesson.save(figure, "maps_vs_volumes")
print(f"volumes / maps time: {seconds['volume'] / seconds['map']:.2f}")

# %% [markdown]
# ## Exercise 3: they differ only along edges
# Every pixel where the two images differ must have a pixel that the volumes shadow and one
# they light within a couple of pixels: the edge of a shadow.

# %%
shadowed = volume_view(scene, light=1).counts != 0
near_edge = np.zeros_like(shadowed)
for dy in range(-2, 3):
    for dx in range(-2, 3):
        near_edge |= np.roll(shadowed, (dy, dx), axis=(0, 1)) != shadowed
assert (differ > 1e-6).sum() > 0
assert not ((differ > 1e-6) & ~near_edge).any()
